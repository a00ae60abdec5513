#!/usr/bin/env python3
"""The tracker's core builds and links without Cyclone DDS or the wire types.

usage: core_alone_check.py BUILD_DIR

Reads the build's own lines for the core (als_tracker_core) and its test
suite (als_core_tests), compiled as they are built:
  - every header each translation unit includes (the compiler's -M list):
    none of Cyclone DDS (dds/..., ddsc), the generated wire types (als.h)
    or the DDS layer (als_dds/);
  - every include directory: none of the generated wire types;
  - the suite's link line (build.ninja) and the linked binary (ldd): no
    DDS library, no wire types, no DDS-using als library.
"""
import json
import os
import re
import shlex
import subprocess
import sys

TARGETS = ("als_tracker_core.dir", "als_core_tests.dir")
DDS_HEADER = re.compile(r"(/dds/|ddsc|als_dds/|/als\.h$|CycloneDDS|iceoryx)")
DDS_LIBRARY = re.compile(r"(ddsc|libals_wire|libals_dds|libals_runtime\.a|libals_tracker\.a|libals_tracker_wire)")


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    build = os.path.abspath(sys.argv[1])
    def output(e):
        args = shlex.split(e["command"]) if "command" in e else e["arguments"]
        return e.get("output") or next((args[i + 1] for i, a in enumerate(args[:-1]) if a == "-o"), "")
    entries = [e for e in json.load(open(os.path.join(build, "compile_commands.json")))
               if any(t in output(e) for t in TARGETS)]
    if not entries:
        fail("no compile command of the core or its suite in compile_commands.json")
    generated = os.path.join(build, "idl")
    for e in entries:
        args = shlex.split(e["command"]) if "command" in e else e["arguments"]
        includes = [a[2:] for a in args if a.startswith("-I")] + \
                   [args[i + 1] for i, a in enumerate(args) if a in ("-isystem", "-I") and i + 1 < len(args)]
        for inc in includes:
            if os.path.abspath(inc).startswith(generated) or DDS_HEADER.search(inc + "/"):
                fail(f"{e['file']}: include directory {inc} is DDS's or the wire types'")
        # The same command, listing the headers it includes instead of compiling.
        cmd, skip = [], False
        for a in args:
            if skip:
                skip = False
                continue
            if a in ("-o", "-MF", "-MT", "-MQ"):
                skip = True
                continue
            if a in ("-MD", "-MMD", "-c"):
                continue
            cmd.append(a)
        out = subprocess.run(cmd + ["-M"], cwd=e["directory"], capture_output=True, text=True)
        if out.returncode != 0:
            fail(f"{e['file']}: listing its headers failed: {out.stderr[-500:]}")
        headers = [h for h in out.stdout.replace("\\\n", " ").split()[1:] if not h.endswith(":")]
        bad = [h for h in headers if DDS_HEADER.search(h)]
        if bad:
            fail(f"{e['file']} includes DDS or wire-type headers: {bad[:5]}")
        print(f"ok: {os.path.relpath(e['file'], os.path.dirname(build))}: {len(headers)} headers, none of DDS")
    ninja = open(os.path.join(build, "build.ninja")).read()
    m = re.search(r"^build tests/als_core_tests[ :].*?\n((?:  .*\n)+)", ninja, re.M)
    if not m:
        fail("no link statement of tests/als_core_tests in build.ninja")
    link = next((l for l in m.group(1).splitlines() if l.strip().startswith("LINK_LIBRARIES")), "")
    if DDS_LIBRARY.search(link):
        fail(f"the core's suite links DDS or the wire types: {DDS_LIBRARY.findall(link)}")
    print("ok: the suite's link line has no DDS library and no wire types")
    binary = os.path.join(build, "tests", "als_core_tests")
    ldd = subprocess.run(["ldd", binary], capture_output=True, text=True).stdout
    if "ddsc" in ldd or "iceoryx" in ldd:
        fail(f"{binary} loads DDS: {ldd}")
    print("ok: the linked suite loads no DDS library")


if __name__ == "__main__":
    main()
