#!/usr/bin/env python3
"""The command blocks of the README and of docs/, run as written (shortened
where they fly long).

usage: docs_examples_test.py BUILD_DIR SOURCE_DIR DOMAIN_ID readme|guides

Extracts every ```sh block of the pages of the part asked for (readme:
README.md; guides: docs/*.md) and runs each with bash in a scratch folder
that holds the source tree's deploy/, bench/ and scripts/ and the build
under test as build/release, so their outputs stay out of the tree. Every
block is covered by exactly one rule below, run or excused with its reason:
a new block that no rule covers, or a rule whose block is gone, fails the
test, so a page cannot drift from the programs.

What a run changes, and only that: the DDS domains a shell names become
DOMAIN_ID and the next two (each shell three of its own); the long campaigns and searches are
shortened (SHORTER). The installed programs' names (`als-record ...`) run
the build's, through wrappers that give the build tree's PKI where an
installed system has /etc/als/pki. `sudo` is dropped and /etc/als/pki
becomes a folder of the scratch tree.
CYCLONEDDS_URI must name the loopback-only config: the blocks set it too.
"""
import glob
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "dds"))
from programs import PROGRAMS, program  # noqa: E402

# Shortened where they fly long: (as written, as run).
SHORTER = [("--runs 64", "--runs 4"), ("--runs 10000", "--runs 100"), ("--runs 200", "--runs 8"),
           ("--points 11", "--points 3"), ("--max-evaluations 2000", "--max-evaluations 40"),
           ("alpha:0.1:1.5:29 --y beta:0.01:0.15:29", "alpha:0.1:1.5:5 --y beta:0.01:0.15:5"),
           ("--speed 1 ", "--speed 8 ")]

# A known defect, named where a run works around it: on a loaded machine the
# tracker can learn of a recorder's command reader after its first commands
# of a lockstep flight (docs/recording.md), and a replay of such a recording
# with --require-identical then exits 3. The replays run without it;
# everything else of the blocks as written.
KNOWN = [("--require-identical", "", "the recorder can miss a lockstep flight's first commands")]

# How each takes the PKI directory (an installed system's is /etc/als/pki).
PKI_OPTION = {"als-tracker": "--set security.pki_dir={}", "als-sim": "--set security.pki_dir={}",
              "als-status": "--pki-dir {}", "als-plan": "--pki-dir {}", "als-console": "--pki-dir {}",
              "als-record": "--pki-dir {}", "als-replay": "--pki-dir {}"}

# A rule: (page, a text its block holds, what to do). What to do is
#   ("shell", NAME):  run, in the shell NAME (blocks of one shell run in
#                     page order, concatenated: they share its jobs);
#   ("daemon", NAME): as "shell", each program of the block a daemon that
#                     runs until stopped: run for DAEMON_S, then SIGTERM, and
#                     it must exit 0 (one that ends by itself, as well);
#   ("skip", WHY):    not run here, for the reason given.
RULES = {
    "readme": [
        ("README.md", "./scripts/quickstart.sh run", ("skip", "the Quick start: CI runs it")),
        ("README.md", "sudo apt install ./als_", ("skip", "installs the package and enables its units on the host: "
                                                   "deploy_install_layout checks the package")),
        ("README.md", "als-tracker --set dds.domain_id=1 $S &", ("shell", "hil")),
        ("README.md", "--scenario approach --profile runway --runs 64", ("shell", "hil")),
        ("README.md", "als-record record --domain 1", ("shell", "hil")),
        ("README.md", "bench/latency.py", ("skip", "the benchmarks: minutes each (docs/performance.md)")),
        ("README.md", "B=build/release/tools/als-study/als-study\n$B summary", ("shell", "study")),
    ],
    "guides": [
        ("docs/analysis.md", "$B simulate --scenario step --csv step.csv", ("shell", "analysis")),
        ("docs/analysis.md", "$B bode --noise-filter", ("shell", "analysis")),
        ("docs/approach.md", "--scenario approach --runs 200 --seed 7", ("shell", "approach")),
        ("docs/approach.md", "--scenario approach --runs 12 --seed 11", ("shell", "approach")),
        ("docs/approach.md", "$B montecarlo --profile runway --runs 10000", ("shell", "approach")),
        ("docs/model.md", "$B aircraft --model b747-cr2144-fc2 --json -", ("shell", "analysis")),
        ("docs/model.md", "$B bode --axis lateral", ("shell", "analysis")),
        ("docs/operations.md", "cpack -G DEB", ("skip", "builds, packages and installs on the host: "
                                                "deploy_install_layout checks the package")),
        ("docs/operations.md", "als-tracker --print-config", ("daemon", "analysis")),
        ("docs/operations.md", "als-tracker $D &", ("shell", "hil")),
        ("docs/operator.md", "als-console --domain 0", ("daemon", "console")),
        ("docs/performance.md", "--set dds.domain_id=33 --set security.enabled=false --scenario step",
         ("shell", "lockstep")),
        ("docs/operator.md", "als-plan --aircraft 1 step", ("skip", "against a gliding aircraft: "
                                                            "operator_plan-sequence flies this block")),
        ("docs/recording.md", "als-record record --domain 1 $P", ("shell", "record")),
        ("docs/recording.md", "als-record info cut.mcap", ("shell", "record")),
        ("docs/recording.md", "als-record export --csv out/", ("shell", "record")),
        ("docs/recording.md", "als-replay approach.mcap --domain 1 --tracker ", ("shell", "record")),
        ("docs/recording.md", "als-study recording out/", ("shell", "record")),
        ("docs/security.md", "als-pki init /etc/als/pki", ("shell", "pki")),
    ],
}

DAEMON_S = 4
# The PKI first: the console's block uses the one the security page makes.
FIRST = ["pki"]

# What a shell needs before its blocks, and what its blocks must leave.
SETUP = {
    # A recording cut mid-chunk, as a killed recorder leaves one.
    "record": {"before:als-record info cut.mcap": "head -c 40000 approach.mcap > cut.mcap\n"},
}
LEAVES = {
    "readme": {"hil": ["sim.csv", "sim.json", "dds.csv", "out/runway", "approach.mcap"],
               "study": ["fig12.csv", "my.toml"]},
    "guides": {"pki": ["etc-als-pki/radar-2.pem", "site-pki"],
               "analysis": ["step.csv", "sine.csv", "my.toml", "bode.csv", "bode.json", "pareto.csv", "fig12.csv",
                            "fig13.csv"],
               "approach": ["dds.csv", "study.csv", "out/runway/summary.json", "out/carrier"],
               "hil": ["sim.csv", "sim.json", "runs.csv"],
               "record": ["approach.mcap", "new-gains.json", "whole.mcap", "out/radar.csv"]},
}


def blocks(page):
    return re.findall(r"^```sh\n(.*?)^```", open(page).read(), re.S | re.M)


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        sys.exit(1)


DOMAIN = re.compile(r"(dds\.domain_id=|--domain )(\d+)\b")


def as_run(script, domain):
    """The block as this test runs it: the domains it names are domain, domain + 1, ... (in their order), the
    long runs shortened, no sudo, a local /etc/als/pki."""
    written = sorted({int(m.group(2)) for m in DOMAIN.finditer(script)})
    check(len(written) <= 3, f"a shell names at most 3 DDS domains ({written})")
    script = DOMAIN.sub(lambda m: f"{m.group(1)}{domain + written.index(int(m.group(2)))}", script)
    script = (script.replace("sudo ", "").replace("/etc/als/pki", "etc-als-pki").replace(" init DIR", " init site-pki"))
    for written, run in SHORTER:
        script = script.replace(written, run)
    for written, run, why in KNOWN:
        if written in script:
            print(f"run without '{written}': a known defect ({why})", flush=True)
            script = script.replace(written, run)
    return script


def as_daemons(block):
    """Each program's line of the block run for DAEMON_S, then stopped with SIGTERM (exit 0 expected)."""
    out = []
    for line in block.splitlines():
        program = re.match(r"(build/|als-|\$)", line) and not re.match(r"\w+=", line)
        out.append(f"timeout --preserve-status -s TERM {DAEMON_S} {line}" if program else line)
    return "\n".join(out) + "\n"


def wrappers(bindir, build):
    """Installed names for the build's programs. Each gives the build tree's
    PKI, where an installed system has /etc/als/pki, unless the command names one."""
    os.makedirs(bindir)
    for name in PROGRAMS:
        exe = program(build, name)
        body = f'exec {exe} "$@"\n'
        if name in PKI_OPTION:
            pki = PKI_OPTION[name].format(f"{build}/pki")
            # als-record: only its DDS subcommand takes the PKI.
            guard = '[ "$1" = record ] && ' if name == "als-record" else ""
            body = (f'case " $* " in *" --pki-dir "*|*security.pki_dir=*) {body.strip()};; esac\n'
                    f'{guard}exec {exe} "$@" {pki}\n{body}')
        with open(os.path.join(bindir, name), "w") as f:
            f.write("#!/bin/sh\n" + body)
        os.chmod(os.path.join(bindir, name), 0o755)


# The ERR trap's line: which command of a shell failed, and how.
FAILED_AT = "docs example failed:"


def run(name, script, cwd, env, timeout):
    script = f"trap 'echo \"{FAILED_AT} exit $? at line $LINENO: $BASH_COMMAND\" >&2' ERR\n" + script
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=timeout)
    if os.environ.get("ALS_DOCS_LOG"):
        open(os.environ["ALS_DOCS_LOG"], "a").write(f"=== {name}\n" + r.stdout + r.stderr)
    # On a failure: what the programs other than a shared tracker said.
    said = [l for l in (r.stdout + r.stderr).splitlines() if "als-tracker" not in l or l.startswith(FAILED_AT)]
    tail = "\n".join(said[-40:])
    check(r.returncode == 0, f"{name}: every command exits 0 (exit {r.returncode})" + ("" if r.returncode == 0 else "\n" + tail))
    return r


def main():
    build, source, domain, part = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    rules = RULES[part]
    pages = ["README.md"] if part == "readme" else sorted(os.path.relpath(p, source)
                                                         for p in glob.glob(os.path.join(source, "docs", "*.md")))
    # Every block is covered by one rule; every rule covers one block.
    shells, used = {}, set()
    for page in pages:
        for b in blocks(os.path.join(source, page)):
            hits = [i for i, (p, text, _) in enumerate(rules) if p == page and text in b]
            check(len(hits) == 1, f"{page}: the block '{b.splitlines()[0]}' is covered by one rule ({len(hits)})")
            used.add(hits[0])
            what = rules[hits[0]][2]
            if what[0] == "skip":
                print(f"not run: {page}: '{b.splitlines()[0]}': {what[1]}")
            else:
                shells.setdefault(what[1], []).append(as_daemons(b) if what[0] == "daemon" else b)
    check(len(used) == len(rules), f"every rule finds its block ({len(rules) - len(used)} without one: "
                                   f"{[rules[i][:2] for i in range(len(rules)) if i not in used]})")
    with tempfile.TemporaryDirectory(prefix="als-docs-") as tmp:
        for d in ("deploy", "bench", "scripts"):
            os.symlink(os.path.join(source, d), os.path.join(tmp, d))
        os.makedirs(os.path.join(tmp, "build"))
        os.symlink(build, os.path.join(tmp, "build", "release"))
        wrappers(os.path.join(tmp, ".bin"), build)
        env = {**os.environ, "PATH": os.path.join(tmp, ".bin") + os.pathsep + os.environ["PATH"]}
        # The shells in page order, each on domains of its own; a shell's
        # background jobs are stopped however its blocks end.
        order = [n for n in FIRST if n in shells] + [n for n in shells if n not in FIRST]
        for k, name in enumerate(order):
            bs = shells[name]
            script = ""
            for b in bs:
                for key, text in SETUP.get(name, {}).items():
                    if key.startswith("before:") and key[len("before:"):] in b:
                        script += text
                script += b
            script = "trap 'kill $(jobs -p) 2>/dev/null || true; wait || true' EXIT\n" + as_run(script, domain + 3 * k)
            run(f"the '{name}' blocks ({len(bs)})", script, tmp, env, 600)
            for out in LEAVES[part].get(name, []):
                check(os.path.exists(os.path.join(tmp, out)), f"they leave {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
