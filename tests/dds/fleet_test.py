#!/usr/bin/env python3
"""A fleet of trackers across three hosts, on DDS itself: two shards, each
with its primary and its hot standby, 200 aircraft; the primary of shard 0
is killed (SIGKILL) mid-flight.

usage: fleet_test.py BUILD_DIR SOURCE_DIR DOMAIN_ID

Hosts (network namespaces on one bridge, in a namespace of their own):
  a  als-sim: 200 aircraft in real time, ids 1..100 shard 0, 101..200 shard 1
     (shard.by = range, range_size 100), each shard's samples, reports and
     plans in its partition als.shard.K
  b  shard 0's primary (strength 10) and shard 1's standby (strength 5)
  c  shard 1's primary and shard 0's standby
Checks: every tracker received its own shard's samples and none of the
other's; after the kill, shard 0's standby commands within two periods (the
arrival delays the sim measured aside) and no aircraft misses more than the
command in flight at the kill;
shard 1 does not notice (one writer, no gap beyond a period's jitter);
als-status shows the whole fleet. Membership, failure detection and
failover are DDS's: discovery, liveliness, exclusive ownership. The lease
is 35 ms here (deployed: 20 ms): with four trackers and the sim on two
CPUs a 20 ms lease is missed now and then and a live shard's ownership
flaps to its standby.

The namespaces, the bridge and the veth pairs (10.232.x.1..3 on them only)
are made by this test and removed at its end; no traffic leaves them. Exits
77 (ctest: skipped) where namespaces cannot be made.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from failover import two_period_gap_bound_s
from netns import SKIP, bring_up, check, sh
from programs import program

DT = 0.05
AIRCRAFT = 200
RANGE = 100


class Fleet:
    def __init__(self):
        tag = os.getpid() % 100000
        self.switch = f"als-sw-{tag}"
        self.hosts = {h: f"als-{h}{tag}" for h in "abc"}
        net = tag % 250
        self.ip = {h: f"10.232.{net}.{i + 1}" for i, h in enumerate("abc")}
        self.dev = {h: f"als{h}{tag}" for h in "abc"}

    def up(self):
        sh("ip", "netns", "add", self.switch)
        sh("ip", "-n", self.switch, "link", "add", "br0", "type", "bridge")
        sh("ip", "-n", self.switch, "link", "set", "br0", "up")
        for h, ns in self.hosts.items():
            sh("ip", "netns", "add", ns)
            port = f"p{h}{os.getpid() % 100000}"
            sh("ip", "link", "add", self.dev[h], "netns", ns, "type", "veth", "peer", "name", port, "netns", self.switch)
            sh("ip", "-n", self.switch, "link", "set", port, "master", "br0")
            sh("ip", "-n", self.switch, "link", "set", port, "up")
            sh("ip", "-n", ns, "addr", "add", f"{self.ip[h]}/24", "dev", self.dev[h])
            sh("ip", "-n", ns, "link", "set", self.dev[h], "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")

    def down(self):
        for ns in [*self.hosts.values(), self.switch]:
            sh("ip", "netns", "del", ns, check=False)

    def run_in(self, h, uri, args):
        # Multicast discovery on the bridge; the sim's host as the unicast peer.
        peer = self.ip["b"] if h == "a" else self.ip["a"]
        env = {"CYCLONEDDS_URI": uri, "ALS_DDS_INTERFACE": self.dev[h], "ALS_DDS_PEER": peer,
               "ALS_DDS_MULTICAST": "true"}
        return ["ip", "netns", "exec", self.hosts[h], "env", *[f"{k}={v}" for k, v in env.items()], *args]


def main():
    build, source, domain = sys.argv[1], sys.argv[2], sys.argv[3]
    fleet = Fleet()
    if bring_up(fleet) == SKIP:
        return SKIP
    uri = f"file://{source}/deploy/dds/cyclonedds-two-hosts.xml"
    tracker_exe, sim_exe, status_exe = (program(build, p) for p in ("als-tracker", "als-sim", "als-status"))
    shard = ["--set", "shard.count=2", "--set", "shard.by=range", "--set", f"shard.range_size={RANGE}"]
    common = ["--set", f"dds.domain_id={domain}", "--set", f"security.pki_dir={build}/pki",
              "--set", "dds.write_batch=true", *shard]
    failed = False
    procs = {}
    with tempfile.TemporaryDirectory() as tmp:
        try:
            print("fleet: " + ", ".join(f"{h} {fleet.hosts[h]} {fleet.ip[h]}" for h in "abc"))
            # (name, host, shard, strength, tracker id, identity)
            trackers = [("shard0-primary", "b", 0, 10, 1, "tracker-primary"),
                        ("shard1-standby", "b", 1, 5, 4, "tracker-standby"),
                        ("shard1-primary", "c", 1, 10, 3, "tracker-primary"),
                        ("shard0-standby", "c", 0, 5, 2, "tracker-standby")]
            for name, h, k, strength, tid, identity in trackers:
                log = open(os.path.join(tmp, f"{name}.log"), "w")
                procs[name] = subprocess.Popen(
                    fleet.run_in(h, uri, [tracker_exe, *common, "--set", f"shard.index={k}",
                                          "--set", f"dds.ownership_strength={strength}", "--set", f"daemon.id={tid}",
                                          "--set", f"security.identity={identity}",
                                          # 35 ms, not the deployed 20 ms: four trackers and the
                                          # sim on two CPUs miss a 20 ms lease now and then, and
                                          # the ownership of a live shard flaps to its standby
                                          "--set", "dds.offered_lease_s=0.035", "--set", "timing.coast_margin_s=0.045",
                                          "--set", f"daemon.timing_json={os.path.join(tmp, name + '.json')}"]),
                    stdout=log, stderr=subprocess.STDOUT)
            time.sleep(1.0)
            summary = os.path.join(tmp, "sim.json")
            sim = subprocess.Popen(
                fleet.run_in("a", uri, [sim_exe, *common, "--mode", "realtime", "--scenario", "turbulence",
                                        "--aircraft", str(AIRCRAFT), "--duration", "16",
                                        "--set", "sim.radar_slots=20", "--set", "sim.discovery_timeout_s=60",
                                        # each shard's primary and standby: both matched before sample 0
                                        "--set", "sim.radar_readers=2",
                                        "--set", "dds.peer_lease_s=0.1", "--summary-json", summary]),
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            # The whole fleet in one status view, while it flies.
            time.sleep(6.0)
            st = subprocess.run(fleet.run_in("a", uri, [status_exe, "--domain", domain, "--pki-dir", f"{build}/pki",
                                                        "--count", "12", "--timeout", "20"]),
                                capture_output=True, text=True, timeout=60)
            check(st.returncode == 0, f"als-status reads the fleet's status ({st.stderr.strip()[-200:]})")
            seen = {}
            for line in st.stdout.splitlines():
                j = json.loads(line)
                seen[j["tracker_id"]] = j
            check(sorted(seen) == [1, 2, 3, 4] and all(j["aircraft_total"] == RANGE for j in seen.values()),
                  f"als-status shows the fleet: trackers {sorted(seen)}, "
                  f"{[seen[t]['aircraft_total'] for t in sorted(seen)]} aircraft each")
            for tid, j in seen.items():
                ids = sorted(a["aircraft_id"] for a in j["aircraft"])
                k = 0 if tid in (1, 2) else 1
                check(ids == list(range(1 + k * RANGE, 1 + (k + 1) * RANGE)),
                      f"tracker {tid} tracks shard {k}'s aircraft {ids[0]}..{ids[-1]} only")
            # Kill shard 0's primary, about 9 s into the flight.
            time.sleep(1.0)
            procs["shard0-primary"].kill()
            procs["shard0-primary"].wait()
            so, se = sim.communicate(timeout=60)
            check(sim.returncode == 0, f"the sim flies to the end ({se.strip()[-300:]})")
            for name in ("shard1-primary", "shard0-standby", "shard1-standby"):
                procs[name].send_signal(signal.SIGTERM)
                check(procs[name].wait(timeout=15) == 0, f"{name} exits 0")
            s = json.load(open(summary))
            n = s["samples"]
            a = {x["aircraft_id"]: x for x in s["aircraft"]}
            shard0 = [a[i] for i in range(1, RANGE + 1)]
            shard1 = [a[i] for i in range(RANGE + 1, AIRCRAFT + 1)]
            print(f"sim: publish lateness max {s.get('publish_lateness', {}).get('max_ns', 0) / 1e6:.1f} ms, "
                  f"round trip max {s['round_trip']['max_ns'] / 1e6:.1f} ms, overruns {s.get('sim_overruns')}, "
                  f"command delivery max {s.get('command_delivery', {}).get('max_ns', 0) / 1e6:.1f} ms")
            for k, xs in ((0, shard0), (1, shard1)):
                print(f"shard {k}: missing {sorted({x['missing_commands'] for x in xs})}, lost "
                      f"{sum(x['lost_commands'] for x in xs)}, left tracking {sum(x['left_tracking'] for x in xs)}, "
                      f"writers seen {sorted({x['tracker_writers_seen'] for x in xs})}, "
                      f"coasting {sum(x['coasting_commands'] for x in xs)}")
            # No aircraft is lost: every one flew commands to the end, never a lost track's. The
            # command of the sample in flight at the kill may be missed (the standby's answer to
            # it can come before the primary's lease expires), never two in a row (the gap below).
            check(len(a) == AIRCRAFT and all(x["lost_commands"] == 0 and x["commands"] >= n - 1 for x in a.values()),
                  f"no aircraft of either shard lost: all {AIRCRAFT} commanded to the end over {n} samples")
            check(all(x["missing_commands"] <= 1 for x in shard0),
                  f"shard 0: at most the command in flight at the kill missed "
                  f"({sum(x['missing_commands'] for x in shard0)} over {RANGE} aircraft)")
            check(all(x["missing_commands"] == 0 for x in shard1), "shard 1: no command missed")
            gap0 = max(x["max_command_gap_s"] for x in shard0)
            gap1 = max(x["max_command_gap_s"] for x in shard1)
            # Two periods: the command of the sample in flight at the kill is lost, never two;
            # the gap's bound adds the run's own arrival delays (five processes on two CPUs).
            bound = two_period_gap_bound_s(s, DT)
            check(gap0 <= bound, f"shard 0: its standby's commands arrive within two periods and the run's "
                                 f"arrival delays (longest gap {gap0 * 1e3:.1f} ms, bound {bound * 1e3:.1f} ms)")
            check(all(x["tracker_writers_seen"] >= 2 for x in shard0),
                  "shard 0: every aircraft flew its standby's commands after the primary's")
            # Shard 1 flies on: none missed (above), never coasting, and no gap of a failover's
            # length (two periods) on a loaded two-CPU machine. (An instance's first command may
            # come from its standby: DDS gives it to the first writer until the stronger writes.)
            check(all(x["tracker_writers_seen"] <= 2 and not x["left_tracking"] for x in shard1) and gap1 < 2 * DT,
                  f"shard 1 did not notice: never coasting, no failover gap (longest {gap1 * 1e3:.1f} ms)")
            # A tracker never receives another shard's samples: DDS matched it to its shard's writer only.
            for name, _, k, _, _, _ in trackers:
                if name == "shard0-primary":
                    continue  # killed: no timing file
                t = json.load(open(os.path.join(tmp, name + ".json")))
                ids = sorted(x["aircraft_id"] for x in t["aircraft"])
                check(ids == list(range(1 + k * RANGE, 1 + (k + 1) * RANGE)) and t["samples_rejected"] == 0,
                      f"{name}: samples of its shard's {len(ids)} aircraft only, none rejected "
                      f"({t['samples_received']} received)")
        except (AssertionError, subprocess.TimeoutExpired) as e:
            print("FAIL:", e)
            for f in sorted(os.listdir(tmp)):
                if f.endswith(".log"):
                    print(f"--- {f} ---\n" + open(os.path.join(tmp, f)).read()[-1500:])
            failed = True
        finally:
            for p in procs.values():
                if p.poll() is None:
                    p.kill()
                    p.wait()
            fleet.down()
    left = sh("ip", "netns", "list").stdout
    check(all(ns not in left for ns in [*fleet.hosts.values(), fleet.switch]), "the namespaces are gone")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
