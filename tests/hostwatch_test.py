#!/usr/bin/env python3
"""hostwatch.py's own checks: freezes found in a steal record and by the
witness, and the verdict of judged runs (void only on a failure beside a
freeze, the last attempt's failure always stands, a pass at once)."""
import sys
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hostwatch  # noqa: E402


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        sys.exit(1)


def watch_of(steps):
    """A StealWatch holding [(t s, [steal s per CPU])], as if sampled."""
    w = hostwatch.StealWatch()
    w.samples = steps
    return w


# 10 ms samples over 2 s, two CPUs; CPU 1 held 40 ms at 0.5 s, CPU 0 20 ms at 1.5 s.
steps, s0, s1 = [], 0.0, 0.0
for i in range(201):
    t = i * 0.01
    if i == 50:
        s1 += 0.04
    if i == 150:
        s0 += 0.02
    steps.append((t, [s0, s1]))
w = watch_of(steps)
f = w.freezes(30)
check(len(f) == 1 and f[0][1] == 1 and abs(f[0][2] - 40) < 1e-6 and abs(f[0][0] - 0.5) < 1e-6,
      f"one freeze of 30 ms or more: CPU 1, 40 ms at 0.5 s ({f})")
check(len(w.freezes(20)) == 2, "two of 20 ms or more")
check(abs(w.share() - 0.06 / 4.0) < 1e-9, f"the host's share: 60 ms of 4 CPU-seconds ({w.share()})")
check(w.void(30) and not w.void(50), "void beside a 40 ms freeze at 30 ms, not at 50 ms")
# Spread thinly (10 ms every 200 ms) it is no freeze, and under 10 % no void.
steps = [(i * 0.01, [0.01 * (i // 20), 0.0]) for i in range(201)]
check(not watch_of(steps).freezes(30) and not watch_of(steps).void(30), "10 ms every 200 ms: no freeze")

# The verdicts, with the host's part set by hand.
calls = []


# A CPU held without steal: the whole process stopped 150 ms (SIGSTOP from
# outside), as a host that takes the vCPU away stops it; the witness's
# threads (SCHED_FIFO 90, where privileged) see a wake-up that late.
import subprocess  # noqa: E402
import time  # noqa: E402
with hostwatch.StealWatch() as w:
    subprocess.Popen(["sh", "-c", f"sleep 0.2; kill -STOP {os.getpid()}; sleep 0.15; kill -CONT {os.getpid()}"])
    time.sleep(0.8)
if hostwatch.Witness is not None and w._witness.privileged:
    f = w.freezes(30)
    check(f and max(ms for _, _, ms in f) >= 100 and w.void(30),
          f"a stop of 150 ms without steal is a freeze, and voids a failed run ({w.describe(30)})")
else:
    print("skipped: the witness has no SCHED_FIFO here (its stalls are not counted)")


def fails():
    calls.append(1)
    raise AssertionError("a check failed")


for held, expected in ((True, 3), (False, 1)):
    hostwatch.StealWatch.void = lambda self, m, held=held: held
    calls.clear()
    try:
        hostwatch.judged_runs(fails)
        check(False, "a failing run fails the judged runs")
    except AssertionError:
        check(len(calls) == expected,
              f"a failure {'beside' if held else 'without'} a freeze: {expected} attempt(s), then it fails")
n = [0]


def second_passes():
    n[0] += 1
    if n[0] == 1:
        raise AssertionError("once")
    return "passed"


hostwatch.StealWatch.void = lambda self, m: True
check(hostwatch.judged_runs(second_passes) == "passed" and n[0] == 2, "a void run flown again passes")
hostwatch.StealWatch.void = lambda self, m: False
n[0] = 0
try:
    hostwatch.judged_runs(second_passes)
    check(False, "a failure without a freeze is not flown again")
except AssertionError:
    check(n[0] == 1, "a failure without a freeze is not flown again")
