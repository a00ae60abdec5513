#!/usr/bin/env python3
"""The loop across two hosts: als-tracker and als-sim in two network
namespaces joined by a veth pair, Cyclone configured for the interface
explicitly (deploy/dds/cyclonedds-two-hosts.xml), lockstep and real time.

usage: two_hosts_test.py BUILD_DIR SOURCE_DIR DOMAIN_ID

The namespaces, the veth pair and its addresses (10.231.x.1/2 on the veth
only) are created by this test and removed at its end; no traffic leaves
them. Exits 77 (ctest: skipped) with the reason where namespaces cannot be
made (not root, no CAP_NET_ADMIN, no iproute2).
"""
import csv
import io
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from netns import SKIP, bring_up, check, sh

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from as_deployed import REALTIME  # noqa: E402
from programs import program

TOL = 1e-9


class Hosts:
    def __init__(self):
        tag = os.getpid() % 100000
        self.a, self.b = f"als-a-{tag}", f"als-b-{tag}"
        self.va, self.vb = f"alsa{tag}", f"alsb{tag}"
        net = tag % 250
        self.ip_a, self.ip_b = f"10.231.{net}.1", f"10.231.{net}.2"

    def up(self):
        sh("ip", "netns", "add", self.a)
        sh("ip", "netns", "add", self.b)
        sh("ip", "link", "add", self.va, "netns", self.a, "type", "veth", "peer", "name", self.vb, "netns", self.b)
        for ns, dev, ip in ((self.a, self.va, self.ip_a), (self.b, self.vb, self.ip_b)):
            sh("ip", "-n", ns, "addr", "add", f"{ip}/24", "dev", dev)
            sh("ip", "-n", ns, "link", "set", dev, "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")

    def down(self):
        for ns in (self.a, self.b):
            sh("ip", "netns", "del", ns, check=False)

    def env(self, which, multicast):
        dev, peer = (self.va, self.ip_b) if which == "a" else (self.vb, self.ip_a)
        return {"ALS_DDS_INTERFACE": dev, "ALS_DDS_PEER": peer, "ALS_DDS_MULTICAST": multicast}

    def run_in(self, which, env, args, **kw):
        ns = self.a if which == "a" else self.b
        e = [f"{k}={v}" for k, v in env.items()]
        return ["ip", "netns", "exec", ns, "env", *e, *args]


def main():
    build, source, domain = sys.argv[1], sys.argv[2], sys.argv[3]
    hosts = Hosts()
    if bring_up(hosts) == SKIP:
        return SKIP
    uri = f"file://{source}/deploy/dds/cyclonedds-two-hosts.xml"
    tracker_exe, sim_exe, study_exe = (program(build, p) for p in ("als-tracker", "als-sim", "als-study"))
    failed = False
    with tempfile.TemporaryDirectory() as tmp:
        try:
            print(f"hosts: {hosts.a} ({hosts.va} {hosts.ip_a}) <-> {hosts.b} ({hosts.vb} {hosts.ip_b})")
            for mode, multicast, coast in (("lockstep", "false", "false"), ("realtime", "true", "true")):
                base = {"CYCLONEDDS_URI": uri}
                # In real time, the loop as deployed (tests/as_deployed.py: SCHED_FIFO 80
                # for both programs and mlockall):
                # the claim is the loop across hosts, not that a 2-core machine
                # shared with other tests never delays a normal thread by 45 ms.
                fifo = REALTIME if mode == "realtime" else []
                log_path = os.path.join(tmp, f"tracker-{mode}.log")
                log = open(log_path, "w")
                tracker = subprocess.Popen(
                    hosts.run_in("a", {**base, **hosts.env("a", multicast)},
                                 [tracker_exe, "--set", f"dds.domain_id={domain}", "--set", f"security.pki_dir={build}/pki",
                                  "--set", f"timing.coast_enabled={coast}",
                                  # 45 ms, not 25: VM wake-ups of the sim reach 15-35 ms (see loop_test.py)
                                  "--set", "timing.coast_margin_s=0.045", *fifo]),
                    stdout=log, stderr=subprocess.STDOUT)
                out = os.path.join(tmp, f"sim-{mode}.csv")
                summary = os.path.join(tmp, f"sim-{mode}.json")
                duration = "30" if mode == "lockstep" else "12"
                r = subprocess.run(
                    hosts.run_in("b", {**base, **hosts.env("b", multicast)},
                                 [sim_exe, "--set", f"dds.domain_id={domain}", "--set", f"security.pki_dir={build}/pki",
                                  "--mode", mode, "--scenario",
                                  "turbulence", "--duration", duration, "--seed", "4", "--csv", out,
                                  "--summary-json", summary, *fifo]),
                    capture_output=True, text=True, timeout=120)
                tracker.send_signal(signal.SIGTERM)
                tracker.wait(timeout=10)
                log.close()
                check(r.returncode == 0, f"{mode} (multicast {multicast}): als-sim in {hosts.b} exits 0 "
                                         f"({r.stderr.strip()[-300:]})")
                check(tracker.returncode == 0, f"{mode}: als-tracker in {hosts.a} exits 0")
                s = json.load(open(summary))
                a = s["aircraft"][0]
                check(a["missing_commands"] == 0 and a["late_commands"] == 0 and a["on_time"] == s["samples"],
                      f"{mode}: all {s['samples']} commands crossed the veth in time ({a['on_time']} on time, "
                      f"{a['late_commands']} late, {a['missing_commands']} missing, {s.get('sim_overruns', 0)} samples sent "
                      f"late; round trip p50 {a['round_trip']['p50_ns'] / 1e3:.0f} us, "
                      f"p99 {a['round_trip']['p99_ns'] / 1e3:.0f} us)")
                if mode == "lockstep":
                    study = subprocess.run([study_exe, "simulate", "--scenario", "turbulence", "--duration",
                                            duration, "--seed", "4", "--csv", "-"],
                                           capture_output=True, text=True, check=True)
                    want = list(csv.DictReader(io.StringIO(study.stdout)))
                    got = list(csv.DictReader(open(out)))
                    worst = max(abs(float(g[k]) - float(w[k])) for g, w in zip(got, want) for k in w)
                    check(len(got) == len(want) and worst <= TOL,
                          f"lockstep across hosts equals als-study (worst |difference| {worst:.3g})")
                else:
                    check(not a["left_tracking"], "realtime: the track never left tracking")
        except AssertionError as e:
            print("FAIL:", e)
            for f in sorted(os.listdir(tmp)):
                if f.endswith(".log"):
                    print(f"--- {f} ---\n" + open(os.path.join(tmp, f)).read()[-2000:])
            failed = True
        finally:
            hosts.down()
    # Nothing of ours is left behind.
    left = sh("ip", "netns", "list").stdout
    check(hosts.a not in left and hosts.b not in left, "the namespaces are gone")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
