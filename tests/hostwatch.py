"""The hypervisor's share of a real-time test: steal time.

A virtual machine's CPUs are themselves scheduled by the host. While the host
runs something else, the guest's CPU stands still; the guest's kernel counts
that time as steal (/proc/stat, the eighth figure of each cpuN line). On a
2-CPU VM a host that holds a CPU for 100 ms (measured here: about once every
30 s under load) stalls a 20 Hz loop for two periods, whatever the loop's
code does.

StealWatch samples every CPU's steal every 10 ms in a thread while a run
flies, and reports the freezes (a CPU held by the host for at least min_ms
within any 100 ms) and the share of the CPUs' time the host took. Some hosts
hold a vCPU without the guest counting steal (the measured VM at a busy
hour: 100 ms, steal 0): beside the steal, a witness thread per CPU at
SCHED_FIFO 90 (bench/stall_witness.py, when the privilege is there) notes
every wake-up min_ms or more late, and such a stall is a freeze too.

judged_runs runs a real-time case up to `attempts` times: a run that failed
while the host froze a CPU (or took 10 % of the time or more) is void, and
is flown again; a run that failed on a host that left the CPUs alone fails
the test at once, as does a last attempt, void or not. The steal of every
run is printed, so a verdict always shows what the host did beside it. A
defect of the code fails every attempt, so it still fails the test.

As a program (the real-time ctests): judged_run the command, exit with its
code; 77 (ctest: skipped) passes through at once.
    hostwatch.py -- COMMAND [ARG ...]
"""
import os
import subprocess
import sys
import threading
import time

_TICK_S = 1.0 / os.sysconf("SC_CLK_TCK")  # /proc/stat's unit
_WINDOW_S = 0.1

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
try:
    from stall_witness import Witness
except ImportError:  # the source tree's bench/ is not beside tests/
    Witness = None


def _steal_per_cpu():
    out = []
    with open("/proc/stat") as f:
        for line in f:
            if line.startswith("cpu") and line[3] != " ":
                out.append(int(line.split()[8]) * _TICK_S)
    return out


class StealWatch:
    def __init__(self, period_s=0.01):
        self.period_s = period_s
        self.samples = []  # (monotonic s, [steal s per CPU])
        self.stalls = []  # (s since the start, cpu, ms) of the witness's stalls
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._witness = None

    def __enter__(self):
        self.samples.append((time.monotonic(), _steal_per_cpu()))
        self._start_wall = time.time()
        self._thread.start()
        if Witness is not None:
            self._witness = Witness().__enter__()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.samples.append((time.monotonic(), _steal_per_cpu()))
        if self._witness is not None:
            self._witness.__exit__(None, None, None)
            if self._witness.privileged:  # unprivileged, its lateness is our own scheduling's
                self.stalls = [(start - self._start_wall, cpu, length * 1e3)
                               for start, length, cpu in self._witness.stalls()]
        return False

    def _run(self):
        while not self._stop.wait(self.period_s):
            self.samples.append((time.monotonic(), _steal_per_cpu()))

    def freezes(self, min_ms):
        """[(seconds since the start, cpu, ms held)]: for each run of 100 ms
        windows in which the host held one CPU for min_ms or more, the worst;
        and each stall of min_ms or more the witness saw."""
        out = [x for x in self.stalls if x[2] >= min_ms]
        t0 = self.samples[0][0]
        for c in range(len(self.samples[0][1])):
            j, worst = 0, None
            for i in range(1, len(self.samples)):
                while self.samples[i][0] - self.samples[j + 1][0] > _WINDOW_S:
                    j += 1
                held_ms = (self.samples[i][1][c] - self.samples[j][1][c]) * 1e3
                if held_ms >= min_ms - 1e-6:
                    if worst is None or held_ms > worst[2]:
                        worst = (self.samples[i][0] - t0, c, held_ms)
                elif worst is not None:
                    out.append(worst)
                    worst = None
            if worst is not None:
                out.append(worst)
        return sorted(out)

    def share(self):
        """The host's share of the CPUs' time over the run [0, 1]."""
        (t0, s0), (t1, s1) = self.samples[0], self.samples[-1]
        return sum(b - a for a, b in zip(s0, s1)) / max((t1 - t0) * len(s0), 1e-9)

    def describe(self, min_ms):
        f = self.freezes(min_ms)
        worst = max(f, key=lambda x: x[2]) if f else None
        text = f"host steal {100 * self.share():.1f} % of the CPUs' time"
        if worst:
            text += (f"; {len(f)} freeze(s) of {min_ms:.0f} ms or more, the longest {worst[2]:.0f} ms "
                     f"on CPU {worst[1]} at {worst[0]:.1f} s")
        else:
            text += f"; no freeze of {min_ms:.0f} ms or more"
        return text

    def void(self, min_ms):
        """Whether the host, not the run, decides its timing."""
        return bool(self.freezes(min_ms)) or self.share() >= 0.10


def judged_runs(run, attempts=3, freeze_ms=30):
    """run() flies once and raises AssertionError on a failed check. Returns
    run()'s value; raises the last attempt's error, or a failed run's where
    the host froze nothing."""
    for k in range(1, attempts + 1):
        with StealWatch() as watch:
            try:
                result = run()
                error = None
            except AssertionError as e:
                error = e
        print(f"run {k} of at most {attempts}: {watch.describe(freeze_ms)}", flush=True)
        if error is None:
            return result
        if k == attempts or not watch.void(freeze_ms):
            raise error
        print(f"run {k} is void: it failed ({error}) while the host held the CPUs; flying it again", flush=True)
    raise AssertionError("unreachable")


def main(argv):
    if len(argv) < 3 or argv[1] != "--":
        print("usage: hostwatch.py -- COMMAND [ARG ...]", file=sys.stderr)
        return 2
    command = argv[2:]

    def run():
        rc = subprocess.call(command)
        if rc not in (0, 77):
            raise AssertionError(f"{' '.join(os.path.basename(a) for a in command[:2])} exited {rc}")
        return rc

    try:
        return judged_runs(run)
    except AssertionError as e:
        print(f"FAIL: {e}", flush=True)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
