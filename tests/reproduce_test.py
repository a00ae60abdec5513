#!/usr/bin/env python3
"""Runs the reproduction into a temporary folder and checks that every figure
exists as PNG and SVG, that the report holds each table with numbers, and
that it is the committed copy (docs/reproduction/reproduction.md) line for line.

usage: reproduce_test.py als-study COMMITTED_DIR   (runs `als-study reproduce --out TMP`)
"""
import difflib
import os
import subprocess
import sys
import tempfile

FIGURES = ["figure5-bode-regular", "figure6-bode-filter", "figure7-turbulence-regular", "figures9-10-control-noise",
           "figure11-turbulence-filter", "figure12-surface", "figure13-surface", "figure14-turbulence-filter-optimal",
           "figure15-step", "pareto"]


def main():
    study, committed = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run([study, "reproduce", "--out", out], capture_output=True, text=True)
        print(r.stderr[-2000:])
        failures = 0 if r.returncode == 0 else 1
        for f in FIGURES:
            for ext in ("png", "svg"):
                p = os.path.join(out, f"{f}.{ext}")
                ok = os.path.exists(p) and os.path.getsize(p) > 2000
                print(("ok: " if ok else "FAIL: ") + f"{f}.{ext}")
                failures += 0 if ok else 1
        report = (open(os.path.join(out, "reproduction.md")).read()
                  if os.path.exists(os.path.join(out, "reproduction.md")) else "")
        for needle in ("## Table 1", "## Table 2", "## Table 3", "## Tables 4–5", "ratio 0.",
                       "| cl_gain_margin_db | 4.2 | 4.2"):
            ok = needle in report
            print(("ok: " if ok else "FAIL: ") + f"report has '{needle}'")
            failures += 0 if ok else 1
        kept = open(os.path.join(committed, "reproduction.md")).read()
        ok = report == kept
        print(("ok: " if ok else "FAIL: ") + "the report is the committed docs/reproduction/reproduction.md")
        if not ok:
            print("".join(list(difflib.unified_diff(kept.splitlines(True), report.splitlines(True),
                                                    "committed", "regenerated"))[:80]))
        failures += 0 if ok else 1
    total = len(FIGURES) * 2 + 6 + 2
    print(f"{total - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
