#!/usr/bin/env python3
"""Process faults on loopback, in real time: kill -9 of the tracker, of the sim,
and of the primary of two hot-standby trackers.

usage: process_faults_test.py BUILD_DIR DOMAIN_ID CASE
cases:
  kill-tracker   the tracker dies (SIGKILL) mid-flight and is restarted 1 s later:
                 commands resume within 1 s of the restart; the sim reports the gap
  kill-sim       the sim dies mid-flight: the tracker's track goes lost, DDS
                 liveliness reports the radar gone; a new sim is re-acquired
  hot-standby    two trackers on one feed, exclusive ownership (strength 10 and 5):
                 SIGKILL of the primary, the standby's commands arrive within two
                 periods and the trajectory stays within 0.05 m of the undisturbed run

CYCLONEDDS_URI must name the loopback-only config (ctest sets it).
"""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from failover import two_period_gap_bound_s
from programs import program

DT = 0.05


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what, flush=True)
    if not cond:
        raise AssertionError(what)


class Procs:
    def __init__(self, build, domain, tmp):
        self.build, self.domain, self.tmp = build, domain, tmp
        self.running = []

    def exe(self, name):
        return program(self.build, name)

    def tracker(self, name, *extra):
        log = open(os.path.join(self.tmp, f"{name}.log"), "w")
        p = subprocess.Popen([self.exe("als-tracker"), "--set", f"dds.domain_id={self.domain}", "--set", f"security.pki_dir={self.build}/pki",
                              "--set", "timing.coast_margin_s=0.045",
                              "--set", f"daemon.timing_json={os.path.join(self.tmp, name + '.json')}", *extra],
                             stdout=log, stderr=subprocess.STDOUT)
        self.running.append(p)
        return p

    def sim(self, name, duration, *extra):
        p = subprocess.Popen([self.exe("als-sim"), "--set", f"dds.domain_id={self.domain}",
                              "--set", f"security.pki_dir={self.build}/pki", "--mode", "realtime",
                              "--scenario", "glide", "--duration", str(duration),
                              "--summary-json", os.path.join(self.tmp, name + ".json"),
                              "--csv", os.path.join(self.tmp, name + ".csv"), *extra],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.running.append(p)
        return p

    def log(self, name):
        return open(os.path.join(self.tmp, f"{name}.log")).read()

    def summary(self, name):
        return json.load(open(os.path.join(self.tmp, name + ".json")))

    def stop(self, p):
        p.send_signal(signal.SIGTERM)
        return p.wait(timeout=10)

    def cleanup(self):
        for p in self.running:
            if p.poll() is None:
                p.kill()
                p.wait()


def case_kill_tracker(pr):
    t1 = pr.tracker("tracker1")
    time.sleep(0.5)
    sim = pr.sim("sim", 14, "--set", "dds.peer_lease_s=1.0")
    time.sleep(5.0)
    t1.kill()                      # SIGKILL: no dispose, no goodbye
    t1.wait()
    killed = time.monotonic()
    time.sleep(1.0)
    t2 = pr.tracker("tracker2")
    restarted = time.monotonic()
    so, se = sim.communicate(timeout=30)
    check(sim.returncode == 0, f"the sim flies through the tracker's death ({se.strip()[-200:]})")
    check(pr.stop(t2) == 0, "the restarted tracker exits 0")
    a = pr.summary("sim")["aircraft"][0]
    down = restarted - killed
    print(f"tracker down {down:.2f} s; sim: max command gap {a['max_command_gap_s']:.3f} s, "
          f"missing {a['missing_commands']} intervals, writers seen {a['tracker_writers_seen']}")
    check(a["tracker_writers_seen"] == 2, "commands came from the first tracker, then from the restarted one")
    check(pr.summary("sim")["tracker_writers_lost_liveliness"] == 1, "DDS liveliness told the sim the tracker died")
    check(pr.summary("sim")["tracker_deadline_misses"] >= 1, "and the command deadline passed (DDS)")
    check(a["max_command_gap_s"] <= down + 1.0,
          f"the loop re-acquired within 1 s of the restart (gap {a['max_command_gap_s']:.3f} s, down {down:.2f} s)")
    check(a["missing_commands"] >= int(down / DT) - 2, f"the sim reports the gap ({a['missing_commands']} intervals)")
    log = pr.log("tracker2")
    check("track created" in log and "tracking at radar slot" in log, "the restarted tracker acquires the aircraft")
    # The restarted tracker's filters start from zero mid-glide (its
    # integrators must rebuild the descent's pitch), so the error at the end
    # is larger than undisturbed; bounded, and reported.
    check(abs(a["final_altitude_m"] - a["final_reference_m"]) < 10.0,
          f"and flies it on (final {a['final_altitude_m']:.2f} m, reference {a['final_reference_m']:.2f} m)")


def case_kill_sim(pr):
    t = pr.tracker("tracker", "--set", "dds.peer_lease_s=0.5", "--set", "daemon.status_period_s=0.2")
    time.sleep(0.5)
    sim1 = pr.sim("sim1", 60, "--set", "dds.offered_lease_s=0.2")
    time.sleep(4.0)
    sim1.kill()
    sim1.wait()
    time.sleep(2.0)                # past lost_after_s = 1 s
    sim2 = pr.sim("sim2", 5, "--set", "dds.offered_lease_s=0.2")  # a lease the tracker's 0.5 s request accepts
    so, se = sim2.communicate(timeout=30)
    check(sim2.returncode == 0, f"a new sim flies against the same tracker ({se.strip()[-200:]})")
    check(pr.stop(t) == 0, "the tracker exits 0")
    log = pr.log("tracker")
    check("aircraft 1: coasting at radar slot" in log and "aircraft 1: lost at radar slot" in log,
          "the dead radar's track coasts, then goes lost")
    check("radar writers alive: 0 (was 1" in log, "DDS liveliness reports the radar writer gone")
    check("radar silent past its DDS deadline" in log, "and the requested deadline passed")
    a = pr.summary("sim2")["aircraft"][0]
    st = json.load(open(os.path.join(pr.tmp, "tracker.json")))["aircraft"][0]
    check(st["reacquisitions"] >= 1 and st["balanced"], f"the track re-acquired on the new sim ({st['reacquisitions']})")
    check(a["on_time"] >= 0.9 * pr.summary("sim2")["samples"] and a["commands_by_state"]["tracking"] > 0,
          f"the new sim is answered ({a['on_time']} on time)")


def altitudes(path):
    with open(path) as f:
        return [float(r["altitude_m"]) for r in csv.DictReader(f) if r["aircraft_id"] == "1"]


def case_hot_standby(pr):
    lease = ["--set", "dds.offered_lease_s=0.02"]
    runs = {}
    for name, kill in (("undisturbed", False), ("failover", True)):
        p = pr.tracker(f"primary-{name}", "--set", "dds.ownership_strength=10", "--set", "daemon.id=1", *lease)
        s = pr.tracker(f"standby-{name}", "--set", "dds.ownership_strength=5", "--set", "daemon.id=2", "--set", "security.identity=tracker-standby", *lease)
        time.sleep(0.5)
        sim = pr.sim(name, 10, "--set", "dds.peer_lease_s=0.1")
        time.sleep(5.0)
        if kill:
            p.kill()
            p.wait()
        so, se = sim.communicate(timeout=30)
        check(sim.returncode == 0, f"{name}: the sim flies ({se.strip()[-200:]})")
        if not kill:
            check(pr.stop(p) == 0, "the primary exits 0")
        check(pr.stop(s) == 0, f"{name}: the standby exits 0")
        runs[name] = pr.summary(name)["aircraft"][0]
    a = runs["failover"]
    print(f"failover: max command gap {a['max_command_gap_s'] * 1e3:.1f} ms, missing {a['missing_commands']}, "
          f"writers seen {a['tracker_writers_seen']}")
    # Two periods: the command of the sample in flight at the kill may be
    # lost (the standby's answer to it can arrive before the primary's lease
    # expires), never two; the gap's bound adds the run's own arrival delays.
    check(a["missing_commands"] <= 1, f"at most the command in flight at the kill missed ({a['missing_commands']})")
    bound = two_period_gap_bound_s(pr.summary("failover"), DT)
    check(a["max_command_gap_s"] <= bound, f"the standby's commands arrive within two periods and the run's "
                                           f"arrival delays (longest gap {a['max_command_gap_s'] * 1e3:.1f} ms, "
                                           f"bound {bound * 1e3:.1f} ms)")
    check(a["tracker_writers_seen"] >= 2, "the sim flew the standby's commands after the primary's")
    check(pr.summary("failover")["tracker_writers_lost_liveliness"] >= 1, "DDS liveliness told the sim the primary died")
    x, y = altitudes(os.path.join(pr.tmp, "undisturbed.csv")), altitudes(os.path.join(pr.tmp, "failover.csv"))
    worst = max(abs(u - v) for u, v in zip(x, y))
    print(f"trajectory: worst |failover - undisturbed| = {worst:.2e} m over {min(len(x), len(y))} samples")
    check(len(x) == len(y) and worst < 0.05, f"the trajectory stays within 0.05 m of the undisturbed run ({worst:.2e} m)")


def main():
    build, domain, case = sys.argv[1], sys.argv[2], sys.argv[3]
    if "loopback" not in os.environ.get("CYCLONEDDS_URI", ""):
        print("CYCLONEDDS_URI must name the loopback-only config (deploy/dds/cyclonedds-loopback.xml)")
        return 1
    cases = {"kill-tracker": case_kill_tracker, "kill-sim": case_kill_sim, "hot-standby": case_hot_standby}
    with tempfile.TemporaryDirectory() as tmp:
        pr = Procs(build, domain, tmp)
        try:
            cases[case](pr)
        except AssertionError:
            for f in sorted(os.listdir(tmp)):
                if f.endswith(".log"):
                    print(f"--- {f} ---\n" + open(os.path.join(tmp, f)).read()[-2000:])
            return 1
        finally:
            pr.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
