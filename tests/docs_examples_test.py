#!/usr/bin/env python3
"""The README's command blocks, run as written (shortened where they fly long).

usage: docs_examples_test.py BUILD_DIR SOURCE_DIR DOMAIN_ID

Extracts the ```sh blocks of README.md and runs them with bash in a scratch
folder that holds the source tree's deploy/, bench/ and scripts/ and the
build under test as build/release, so their outputs stay out of the tree:
  - the hardware-in-the-loop, approach and record/replay blocks, in one
    shell (they share the tracker the first starts), on DOMAIN_ID instead of
    1 (and the replays' domains 2 and 3 on the next two), the campaigns
    shortened (--runs 64 -> 4, 10000 -> 100);
  - the offline study's block.
A block's failure (any command's exit status) fails the test, with the
block's output. Not run here, each for its reason: the Quick start (it is
CI itself), the deployment block (sudo, apt and systemd on the host: the
package is checked by deploy_install_layout) and the benchmarks (minutes
each).
CYCLONEDDS_URI must name the loopback-only config: the blocks set it too.
"""
import os
import re
import subprocess
import sys
import tempfile


def blocks(readme):
    return re.findall(r"^```sh\n(.*?)^```", open(readme).read(), re.S | re.M)


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        sys.exit(1)


def run(name, script, cwd, timeout):
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    if os.environ.get("ALS_DOCS_LOG"):
        open(os.environ["ALS_DOCS_LOG"], "a").write(r.stdout + r.stderr)
    # On a failure: what the programs other than the shared tracker said.
    said = [l for l in (r.stdout + r.stderr).splitlines() if "als-tracker" not in l]
    tail = "\n".join(said[-40:])
    check(r.returncode == 0, f"{name}: every command exits 0 (exit {r.returncode})" + ("" if r.returncode == 0 else "\n" + tail))
    return r


def main():
    build, source, domain = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3])
    found = blocks(os.path.join(source, "README.md"))
    by_first = {b.splitlines()[0]: b for b in found}
    hil = next((b for b in found if "als-tracker --set dds.domain_id=1" in b), None)
    approach = next((b for b in found if "--scenario approach" in b and "--runs" in b), None)
    record = next((b for b in found if "als-record record" in b), None)
    study = next((b for b in found if b.startswith("B=build/release/tools/als-study/als-study")), None)
    check(all([hil, approach, record, study]), f"the README's blocks are found ({len(found)} blocks, {len(by_first)} distinct)")
    with tempfile.TemporaryDirectory(prefix="als-docs-") as tmp:
        for d in ("deploy", "bench", "scripts"):
            os.symlink(os.path.join(source, d), os.path.join(tmp, d))
        os.makedirs(os.path.join(tmp, "build"))
        os.symlink(build, os.path.join(tmp, "build", "release"))
        # The shared tracker is stopped however the blocks end.
        script = "trap 'kill $(jobs -p) 2>/dev/null || true; wait || true' EXIT\n" + "\n".join([hil, approach, record])
        script = (script.replace("dds.domain_id=1", f"dds.domain_id={domain}")
                  .replace("--domain 1 ", f"--domain {domain} ").replace("--domain 2 ", f"--domain {domain + 1} ")
                  .replace("--domain 3 ", f"--domain {domain + 2} ")
                  .replace("--runs 64", "--runs 4").replace("--runs 10000", "--runs 100"))
        run("the HIL, approach and record/replay blocks", script, tmp, 600)
        for out in ("sim.csv", "sim.json", "dds.csv", "out/runway", "approach.mcap"):
            check(os.path.exists(os.path.join(tmp, out)), f"they leave {out}")
        r = run("the offline study's block", study, tmp, 600)
        check("turbulence cost ratio" in r.stdout and os.path.getsize(os.path.join(tmp, "fig12.csv")) > 0
              and "[controller]" in open(os.path.join(tmp, "my.toml")).read(),
              "it prints the summary and writes fig12.csv and my.toml")
    return 0


if __name__ == "__main__":
    sys.exit(main())
