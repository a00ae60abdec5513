#!/usr/bin/env python3
"""Soak (not in CI): simulated flight in lockstep, then in real time, with every
radar fault on; the tracker's resident memory sampled throughout.

usage: soak.py BUILD_DIR LOCKSTEP_SECONDS REALTIME_SECONDS
(defaults from ./scripts/quickstart.sh soak: one hour of simulated time in
lockstep, ten minutes in real time). Prints the figures and exits non-zero if
a process crashed, a sample went unaccounted, a bad sample was answered, or
the tracker's RSS grew by more than 10 % after its first minute.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from loop_test import FAULTS  # noqa: E402  the same fault mix as the CI case


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def main():
    build, lockstep_s, realtime_s = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    os.environ.setdefault("CYCLONEDDS_URI", "file://" + os.path.abspath(
        os.path.join(os.path.dirname(__file__), "../../deploy/dds/cyclonedds-loopback.xml")))
    subprocess.run([f"{build}/bin/als-pki", "ensure", f"{build}/pki"],
                   check=True)
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        tj = os.path.join(tmp, "tracker.json")
        tracker = subprocess.Popen([f"{build}/services/als-tracker/als-tracker", "--set", "dds.domain_id=190", "--set", f"security.pki_dir={build}/pki",
                                    "--set", "timing.coast_margin_s=0.045", "--set", f"daemon.timing_json={tj}"],
                                   stdout=open(os.path.join(tmp, "tracker.log"), "w"), stderr=subprocess.STDOUT)
        samples, stop = [], threading.Event()

        def sample_rss():
            t0 = time.monotonic()
            while not stop.is_set() and tracker.poll() is None:
                samples.append((time.monotonic() - t0, rss_kib(tracker.pid)))
                stop.wait(5.0)
        threading.Thread(target=sample_rss, daemon=True).start()
        time.sleep(0.5)
        sent = 0
        for mode, duration in (("lockstep", lockstep_s), ("realtime", realtime_s)):
            summary = os.path.join(tmp, f"{mode}.json")
            t0 = time.monotonic()
            r = subprocess.run([f"{build}/sim/als-sim", "--set", "dds.domain_id=190", "--set", f"security.pki_dir={build}/pki", "--mode", mode,
                                "--scenario", "turbulence", "--aircraft", "2", "--duration", str(duration),
                                "--summary-json", summary, *FAULTS], capture_output=True, text=True)
            wall = time.monotonic() - t0
            if r.returncode != 0:
                failures.append(f"{mode}: als-sim exited {r.returncode}: {r.stderr[-300:]}")
                continue
            s = json.load(open(summary))
            for a in s["aircraft"]:
                sent += a["radar_messages_sent"]
                print(f"{mode}: aircraft {a['aircraft_id']}: {s['samples']} samples in {wall:.0f} s wall, "
                      f"{a['radar_messages_sent']} messages, faults {a['faults']}, bad samples used "
                      f"{a['bad_samples_used']}, lost commands {a['lost_commands']}")
                if a["bad_samples_used"]:
                    failures.append(f"{mode}: aircraft {a['aircraft_id']}: a bad sample was answered")
        stop.set()
        tracker.send_signal(signal.SIGTERM)
        rc = tracker.wait(timeout=20)
        if rc != 0:
            failures.append(f"tracker exited {rc}")
        t = json.load(open(tj))
        print(f"tracker: received {t['samples']['received']} (sim sent {sent}), balanced {t['samples']['balanced']}, "
              f"by fate {t['samples']['by_fate']}, ticks {t['ticks']}, overruns {t['overruns']}")
        if t["samples"]["received"] != sent or not t["samples"]["balanced"]:
            failures.append("samples unaccounted")
        after_1min = [kib for ts, kib in samples if ts >= 60.0]
        if after_1min:
            first, last, peak = after_1min[0], after_1min[-1], max(after_1min)
            print(f"tracker RSS: {first} KiB after 1 min, {last} KiB at the end, peak {peak} KiB "
                  f"({len(samples)} samples every 5 s)")
            if last > 1.1 * first:
                failures.append(f"RSS grew from {first} to {last} KiB")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
