#!/usr/bin/env python3
"""A witness of the machine standing still: one thread per CPU, pinned to it
at SCHED_FIFO 90 (above the loop's 80), sleeps 2 ms at a time and notes every
wake-up that comes STALL_MS or more late: the CPU did not run it, so it ran
nothing of ours either (a hypervisor that took the vCPU away, an interrupt
storm, a kernel section that does not preempt).

usage: stall_witness.py [SECONDS] [--busy N] [--until-stall]
  prints the stalls it saw, one JSON object; --busy N: beside N busy loops
  at idle priority (SCHED_IDLE, as the test suite's background compile), and
  how many iterations each loop made (the CPU each got); --until-stall: ends
  at the first stall (exit 0, the stall printed) or after SECONDS without
  one (exit 1)
As a module: `with Witness() as w: ...; w.stalls()`.

Without the privilege for SCHED_FIFO it runs at the default priority, and its
stalls then also count other work's turns ("privileged": false).
"""
import json
import os
import sys
import threading
import time

STALL_MS = 20.0
PERIOD_S = 0.002


class Witness:
    def __init__(self, stall_ms=STALL_MS):
        self.stall_s = stall_ms / 1000.0
        self.privileged = True
        self._stop = threading.Event()
        self._found = []
        self._lock = threading.Lock()
        self._threads = []

    def _watch(self, cpu):
        try:
            os.sched_setaffinity(0, {cpu})
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(90))
        except (PermissionError, OSError):
            self.privileged = False
        last = time.monotonic()
        while not self._stop.is_set():
            time.sleep(PERIOD_S)
            now = time.monotonic()
            late = now - last - PERIOD_S
            if late >= self.stall_s:
                with self._lock:
                    self._found.append((time.time() - (now - last), now - last, cpu))
            last = now

    def __enter__(self):
        for cpu in sorted(os.sched_getaffinity(0)):
            t = threading.Thread(target=self._watch, args=(cpu,), daemon=True)
            t.start()
            self._threads.append(t)
        return self

    def __exit__(self, *exc):
        self._stop.set()
        for t in self._threads:
            t.join(timeout=1.0)
        return False

    def stalls(self):
        """(start [time.time() s], length [s], cpu) of each stall seen, in order."""
        with self._lock:
            return sorted(self._found)


def busy_loop(seconds, out):
    """Counts for `seconds` at SCHED_IDLE; puts the count in out."""
    try:
        os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
    except (PermissionError, OSError):
        pass
    n, until = 0, time.monotonic() + seconds
    while time.monotonic() < until:
        n += 1
    out.put(n)


if __name__ == "__main__":
    import argparse
    import multiprocessing
    ap = argparse.ArgumentParser(description="a witness of the machine standing still")
    ap.add_argument("seconds", type=float, nargs="?", default=10.0)
    ap.add_argument("--busy", type=int, default=0, help="busy loops at idle priority beside the witness")
    ap.add_argument("--until-stall", action="store_true", help="end at the first stall (exit 0), else exit 1")
    args = ap.parse_args()
    if args.until_stall:
        with Witness() as w:
            until = time.monotonic() + args.seconds
            while not w.stalls() and time.monotonic() < until:
                time.sleep(0.1)
            first = w.stalls()[:1]
        for s, l, c in first:
            print(json.dumps({"privileged": w.privileged, "start": s, "length_ms": round(l * 1e3, 1), "cpu": c}),
                  flush=True)
        sys.exit(0 if first else 1)
    results = multiprocessing.Queue()
    loops = [multiprocessing.Process(target=busy_loop, args=(args.seconds, results)) for _ in range(args.busy)]
    with Witness() as w:
        for p in loops:
            p.start()
        time.sleep(args.seconds)
        counts = sorted(results.get() for _ in loops)
    for p in loops:
        p.join()
    print(json.dumps({"privileged": w.privileged, "seconds": args.seconds, "busy_loops": args.busy,
                      "busy_iterations": counts,
                      "stalls": [{"start": s, "length_ms": round(l * 1e3, 1), "cpu": c} for s, l, c in w.stalls()]}))
