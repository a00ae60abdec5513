#!/usr/bin/env python3
"""The loop's round trip beside its bare transport, in one run, at 20 Hz and
back to back, with the deployed real-time settings.

Legs, one after the other, each on the same two CPUs (the answering side on
--peer-cpu, every thread of it; the asking side on --sim-cpu):
  1. cyclictest at the loop's rate on the answering CPU: the machine's own
     timer wake-up latency from idle, the floor no process can go below;
  2. for each rate (20 Hz, then back to back):
     a. Cyclone's ddsperf ping/pong on a waitset (open; it prints half the
        round trip: doubled here);
     b. bench/dds_echo: the tracker's types, QoS and waitset loop, no
        control code (secured as deployed);
     c. als-tracker: the loop itself (secured as deployed).
     With --listener-echo, first a dds_echo that answers in Cyclone's
     receive thread (a data-available listener): what delivery without the
     second thread hop would give. With --shared-memory, then b and c again
     over Cyclone's shared-memory transport (iceoryx: iox-roudi is started
     if it is not running; deploy/dds/cyclonedds-shm.xml and
     dds.shared_memory = true on every side); each leg shows the loopback
     packets per round trip, which says whether the samples really left UDP.
     Against b and c, als-sim flies one aircraft (turbulence): --mode
     realtime at 20 Hz, --mode lockstep back to back (the next sample as
     soon as the answer is in).

The deployed settings: SCHED_FIFO (--fifo, 80), memory locked, the
answering process pinned, dds.write_batch on, secured. With
--rounds K the echo and loop legs take turns K times (each 1/K of the
duration), their round trips pooled, so that the host's drift falls on both
alike; the verdict on the medians is the median of the rounds' paired
differences (each shown), the one on tick compute the worst round's p99. With
--cpu-latency-us N the run holds a PM QoS CPU wake-up latency of N µs
(/dev/cpu_dma_latency; 0: idle CPUs poll instead of halting) for every leg,
and every program is given realtime.cpu_latency_us = N as well.

For the loop it prints its stages per wake (delivery, take, compute, write,
tick, from the tracker's timing JSON), the return leg (the sim's command
delivery), and the context switches of the tracker's threads
(/proc/PID/task/*/status), then the targets:
  - loop median within 15 µs of the echo's, p99 within 1.3x;
  - tick compute p99 under 100 µs; no deadline miss;
  - the 20 Hz median against twice the back-to-back one.

  bench/latency.py [--duration 60] [--fifo 80] [--b2b-samples 20000]
                   [--set KEY=VALUE ...] [--sim-set KEY=VALUE ...] [--listener-echo]
                   [--shared-memory] [--rounds K] [--cpu-latency-us N] [--out DIR]

--set passes a tracker setting (say realtime.spin_s=0.0003) to the loop
legs, --sim-set an als-sim setting to every leg.
Writes latency.json and latency.md into DIR.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

from benchlib import (cpu_s, hold_cpu_latency, lo_packets, read_cpu_latency, shared_memory_uri, start, start_roudi,
                      stop_pair, wait_for_line)

RATES = ("20 Hz", "back to back")


def chrt(fifo):
    return ["chrt", "-f", str(fifo)] if fifo > 0 else []


def cyclictest(a, out):
    """Timer wake-ups at the loop's period on the answering CPU."""
    if shutil.which("cyclictest") is None:
        print("  cyclictest: not installed (Debian rt-tests); leg skipped", flush=True)
        return None
    d = int(min(a.duration, 60))
    # cyclictest asks for a CPU latency of 0 unless told otherwise, which
    # would measure polling CPUs: --laptop leaves the machine's idle states,
    # --latency holds the run's own.
    qos = ["--laptop"] if a.cpu_latency_us is None else [f"--latency={a.cpu_latency_us}"]
    r = subprocess.run(["cyclictest", "-m", *qos, "-p", str(max(a.fifo, 1)), "-i", "50000", "-a", str(a.peer_cpu),
                        "-t", "1", "-D", f"{d}", "-q", "-h", "20000"], capture_output=True, text=True, check=True)
    open(os.path.join(out, "cyclictest.txt"), "w").write(r.stdout)
    counts = []
    for line in r.stdout.splitlines():
        m = re.match(r"^(\d+)\s+(\d+)$", line)
        if m and int(m.group(2)) > 0:
            counts.append((int(m.group(1)), int(m.group(2))))
    total = sum(c for _, c in counts)
    mx = re.search(r"# Max Latencies: (\d+)", r.stdout)

    def pct(q):
        acc = 0
        for v, c in counts:
            acc += c
            if acc >= q * total:
                return v * 1e3
        return 0.0
    return {"name": "cyclictest (timer wake-up, 20 Hz)", "p50_ns": pct(0.5), "p90_ns": pct(0.9), "p99_ns": pct(0.99),
            "p99_9_ns": pct(0.999), "max_ns": float(mx.group(1)) * 1e3 if mx else 0.0, "count": total}


def ddsperf(a, rate, domain, out):
    d = int(min(a.duration, 60))
    tag = "20hz" if rate == RATES[0] else "b2b"
    pong = subprocess.Popen(["taskset", "-c", str(a.peer_cpu), *chrt(a.fifo), "ddsperf", "-i", str(domain), "-D",
                             str(d + 3), "pong", "waitset"], stdout=open(os.path.join(out, f"pong-{tag}.txt"), "w"),
                            stderr=subprocess.STDOUT)
    time.sleep(0.5)
    ping = ["ping", "20Hz"] if rate == RATES[0] else ["ping"]
    r = subprocess.run(["taskset", "-c", str(a.sim_cpu), *chrt(a.fifo), "ddsperf", "-i", str(domain), "-D", str(d),
                        *ping, "size", "100", "waitset"], capture_output=True, text=True)
    pong.terminate()
    pong.wait(timeout=10)
    open(os.path.join(out, f"ping-{tag}.txt"), "w").write(r.stdout)
    w = re.findall(r"50% ([\d.]+)us 90% ([\d.]+)us 99% ([\d.]+)us max ([\d.]+)us cnt (\d+)", r.stdout)
    if not w:
        return None
    # Per-second windows of half round trips: the median window, doubled;
    # the max over every window.
    mid = sorted(w, key=lambda x: float(x[0]))[len(w) // 2]
    return {"name": "ddsperf ping/pong x2 (median window, open)", "p50_ns": 2e3 * float(mid[0]),
            "p90_ns": 2e3 * float(mid[1]), "p99_ns": 2e3 * float(mid[2]), "p99_9_ns": None,
            "max_ns": 2e3 * max(float(x[3]) for x in w), "count": sum(int(x[4]) for x in w)}


def thread_switches(pid):
    """Voluntary and involuntary context switches of each thread of pid."""
    rows = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            status = open(f"/proc/{pid}/task/{tid}/status").read()
        except OSError:
            continue
        name = re.search(r"^Name:\s+(.*)$", status, re.M).group(1)
        v = int(re.search(r"^voluntary_ctxt_switches:\s+(\d+)", status, re.M).group(1))
        nv = int(re.search(r"^nonvoluntary_ctxt_switches:\s+(\d+)", status, re.M).group(1))
        key = name if name not in rows else f"{name} ({tid})"
        rows[key] = {"voluntary": v, "involuntary": nv}
    return rows


def shm_lines(*paths):
    """What the programs said about shared memory."""
    lines = []
    for path in paths:
        with open(path, errors="replace") as f:
            lines += [l.strip() for l in f if "shared memory" in l]
    return lines


def loop_leg(a, rate, peer, domain, out, k=0):
    """als-sim against dds_echo or als-tracker (peer ends in -shm: over shared memory); k: the round."""
    tag = ("20hz" if rate == RATES[0] else "b2b") + "-" + peer + (f"-{k + 1}" if a.rounds > 1 else "")
    shm = peer.endswith("-shm")
    peer = peer.removesuffix("-shm")
    env = dict(os.environ)
    sec = ["--set", "security.enabled=false"] if a.open else ["--set", f"security.pki_dir={a.pki}"]
    if shm:
        env["CYCLONEDDS_URI"] = shared_memory_uri()
        sec += ["--set", "dds.shared_memory=true"]
    rt = ["--set", f"realtime.fifo_priority={a.fifo}"] if a.fifo > 0 else []
    if a.cpu_latency_us is not None:
        rt += ["--set", f"realtime.cpu_latency_us={a.cpu_latency_us}"]
    if peer in ("echo", "echo-listener"):
        cmd = [f"{a.build}/bench/dds_echo", "--domain", str(domain), "--fifo-priority", str(a.fifo), "--lock-memory",
               "--write-batch", *(["--open"] if a.open else ["--pki-dir", a.pki]),
               *(["--cpu-latency-us", str(a.cpu_latency_us)] if a.cpu_latency_us is not None else []),
               *(["--listener"] if peer == "echo-listener" else [])]
    else:
        cmd = [f"{a.build}/services/als-tracker/als-tracker", "--set", f"dds.domain_id={domain}", *sec, *rt,
               "--set", "realtime.lock_memory=true", "--set", "dds.write_batch=true",
               "--set", f"daemon.timing_json={out}/timing-{tag}.json"]
        for kv in a.set:
            cmd += ["--set", kv]
    peer_log = open(os.path.join(out, f"{tag}.log"), "w")
    p = subprocess.Popen(["taskset", "-c", str(a.peer_cpu), *cmd], stdout=peer_log, stderr=subprocess.STDOUT, env=env)
    mode = ["--mode", "realtime", "--duration", str(a.duration / a.rounds)] if rate == RATES[0] else \
        ["--mode", "lockstep", "--duration", str(a.b2b_samples / a.rounds * 0.05)]
    sim_log_path = os.path.join(out, f"{tag}-sim.log")
    sim_set = [x for kv in a.sim_set for x in ("--set", kv)]
    sim = subprocess.Popen(["taskset", "-c", str(a.sim_cpu), f"{a.build}/sim/als-sim", "--set", f"dds.domain_id={domain}",
                            *sec, *rt, *sim_set, *mode, "--scenario", "turbulence", "--set", "sim.publish_truth=false",
                            "--summary-json", f"{out}/sim-{tag}.json", "--csv", f"{out}/sim-{tag}.csv"],
                           stdout=subprocess.DEVNULL, stderr=open(sim_log_path, "w"), env=env)
    try:
        started = wait_for_line(sim_log_path, "t = ", sim, 120)
        t0, c0, k0 = time.monotonic(), cpu_s(p.pid), lo_packets()
        if sim.wait(timeout=a.duration + 300) != 0:
            raise RuntimeError(f"{tag}: als-sim failed (see {sim_log_path})")
        t1, c1, k1 = time.monotonic(), cpu_s(p.pid), lo_packets()
        switches = thread_switches(p.pid) if peer == "tracker" else None
    finally:
        stop_pair(sim, p)
    s = json.load(open(f"{out}/sim-{tag}.json"))
    ac = s["aircraft"][0]
    r = dict(s["round_trip"])
    names = {"tracker": "als-tracker (the loop)", "echo": "dds_echo (bare, same pattern)",
             "echo-listener": "dds_echo, answering in the receive thread (listener)"}
    r.update({"name": names[peer] + (", shared memory" if shm else ""), "peer": peer + ("-shm" if shm else ""),
              "lo_packets_per_round_trip": (k1 - k0) / r["count"] if r["count"] else None,
              "shared_memory_log": shm_lines(peer_log.name, sim_log_path),
              "cpu_share": (c1 - c0) / (t1 - t0) if started and t1 > t0 else None,
              "late": ac["late_commands"], "missing": ac["missing_commands"], "coasting": ac["coasting_commands"],
              "command_delivery": s.get("command_delivery"), "csv": f"{out}/sim-{tag}.csv"})
    if peer == "tracker":
        t = json.load(open(f"{out}/timing-{tag}.json"))
        r.update({"stages": t["stages"], "send_within": t["send_within"], "deadline_misses": t["deadline_misses"],
                  "overruns": t["overruns"],
                  "sample_age": t["sample_age"], "switches": switches})
    return r


def nearest_rank(sorted_ns, q):
    return sorted_ns[min(len(sorted_ns) - 1, max(0, int(math.ceil(q * len(sorted_ns))) - 1))]


def pooled(rounds):
    """One leg's rounds as one row: round trips pooled from the sims' CSVs,
    counts summed, the tracker's stage figures the median over the rounds,
    its tick compute p99 the worst round's."""
    if len(rounds) == 1:
        return rounds[0]
    rtt = []
    for r in rounds:
        with open(r["csv"]) as f:
            for row in csv.DictReader(f):
                v = float(row["round_trip_ns"]) if row["round_trip_ns"] not in ("", "nan") else math.nan
                if math.isfinite(v):
                    rtt.append(v)
    rtt.sort()
    row = dict(rounds[0])
    row.update({f"p{n}_ns": nearest_rank(rtt, q) for n, q in (("50", 0.5), ("90", 0.9), ("99", 0.99),
                                                                 ("99_9", 0.999))})
    row.update({"max_ns": rtt[-1], "count": len(rtt), "rounds": [r["p50_ns"] for r in rounds]})
    for key in ("late", "missing", "coasting"):
        row[key] = sum(r[key] for r in rounds)
    for key in ("lo_packets_per_round_trip", "cpu_share"):
        vals = [r[key] for r in rounds if r.get(key) is not None]
        row[key] = statistics.fmean(vals) if vals else None
    if "stages" in row:
        # Percentiles: the median over the rounds; counts and the spin's
        # totals: summed.
        row["stages"] = {name: {q: (sum if q == "count" or name == "spin" else statistics.median)(
                                    [r["stages"][name][q] for r in rounds])
                                for q in rounds[0]["stages"][name]} for name in rounds[0]["stages"]}
        row["stages"]["compute"]["p99_ns"] = max(r["stages"]["compute"]["p99_ns"] for r in rounds)
        row["deadline_misses"] = sum(r["deadline_misses"] for r in rounds)
        row["overruns"] = sum(r["overruns"] for r in rounds)
    if row.get("command_delivery"):
        row["command_delivery"] = {q: (sum if q == "count" else statistics.median)([r["command_delivery"][q]
                                                                                   for r in rounds])
                                   for q in rounds[0]["command_delivery"]}
    return row


def us(x):
    return "-" if x is None else f"{x / 1e3:.1f}"


def report(a, floor, rows):
    lines = [f"| rate | round trip [µs] | p50 | p90 | p99 | p99.9 | max | count | answering CPU [%] | lo packets / round trip |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    if floor:
        lines.append(f"| 20 Hz | {floor['name']} | {us(floor['p50_ns'])} | {us(floor['p90_ns'])} | {us(floor['p99_ns'])} "
                     f"| {us(floor['p99_9_ns'])} | {us(floor['max_ns'])} | {floor['count']} | |")
    for rate in RATES:
        for r in rows[rate]:
            if r is None:
                continue
            cpu = "" if r.get("cpu_share") is None else f"{100 * r['cpu_share']:.1f}"
            pk = "" if r.get("lo_packets_per_round_trip") is None else f"{r['lo_packets_per_round_trip']:.1f}"
            lines.append(f"| {rate} | {r['name']} | {us(r['p50_ns'])} | {us(r['p90_ns'])} | {us(r['p99_ns'])} "
                         f"| {us(r.get('p99_9_ns'))} | {us(r['max_ns'])} | {r['count']} | {cpu} | {pk} |")
    lines += ["", "| rate | loop stage [µs] | p50 | p90 | p99 | p99.9 | max | count |", "|---|---|---:|---:|---:|---:|---:|---:|"]
    for rate in RATES:
        loop = leg(rows[rate], "tracker")
        named = [(k, loop["stages"][k]) for k in ("delivery", "take", "compute", "write", "tick")]
        if "send" in loop["stages"]:  # each command's DDS write, inside the stage that sent it
            within = loop["send_within"]
            named.insert(3 if within == "compute" else 4, (f"{within}: of it the commands' sends", loop["stages"]["send"]))
        if loop.get("command_delivery"):
            named.append(("return (sim's command delivery)", loop["command_delivery"]))
        for k, v in named:
            lines.append(f"| {rate} | {k} | {us(v['p50_ns'])} | {us(v['p90_ns'])} | {us(v['p99_ns'])} | "
                         f"{us(v['p99_9_ns'])} | {us(v['max_ns'])} | {v['count']} |")
    sw = leg(rows[RATES[0]], "tracker")["switches"]
    lines += ["", "tracker threads at 20 Hz, context switches (voluntary / involuntary): " +
              ", ".join(f"{k} {v['voluntary']}/{v['involuntary']}" for k, v in sorted(sw.items()))]
    return "\n".join(lines)


def leg(rate_rows, peer):
    return next(r for r in rate_rows if r is not None and r.get("peer") == peer)


def verdicts(rows):
    out = []
    e20, l20 = leg(rows[RATES[0]], "echo"), leg(rows[RATES[0]], "tracker")
    lb2b = leg(rows[RATES[1]], "tracker")
    d = (l20["p50_ns"] - e20["p50_ns"]) / 1e3
    detail = f"{d:+.1f} µs"
    if "rounds" in l20:
        # Paired round by round, so that the host's drift between rounds
        # cancels: the verdict is the median of the differences.
        diffs = [(lr - er) / 1e3 for lr, er in zip(l20["rounds"], e20["rounds"])]
        d = statistics.median(diffs)
        detail = (f"pooled {detail}; round by round {', '.join(f'{x:+.0f}' for x in diffs)} µs, "
                  f"their median {d:+.1f} µs")
    out.append((abs(d) <= 15 or d < 0, f"20 Hz median: loop {us(l20['p50_ns'])} µs, echo {us(e20['p50_ns'])} µs "
                                        f"({detail}; target within 15 µs)"))
    out.append((l20["p99_ns"] <= 1.3 * e20["p99_ns"], f"20 Hz p99: loop {us(l20['p99_ns'])} µs, echo "
                f"{us(e20['p99_ns'])} µs ({l20['p99_ns'] / e20['p99_ns']:.2f}x; target 1.3x)"))
    tc = l20["stages"]["compute"]["p99_ns"]
    worst = f", the worst of {len(l20['rounds'])} rounds" if "rounds" in l20 else ""
    out.append((tc < 100e3, f"tick compute p99 {us(tc)} µs{worst} (target under 100 µs)"))
    out.append((l20["deadline_misses"] == 0, f"deadline misses {l20['deadline_misses']} (target 0)"))
    ratio = l20["p50_ns"] / lb2b["p50_ns"]
    out.append((ratio <= 2.0, f"20 Hz median / back-to-back median: {us(l20['p50_ns'])} / {us(lb2b['p50_ns'])} µs = "
                f"{ratio:.2f} (goal at most 2)"))
    if any(r is not None and r.get("peer") == "tracker-shm" for r in rows[RATES[0]]):
        s20, sb2b = leg(rows[RATES[0]], "tracker-shm"), leg(rows[RATES[1]], "tracker-shm")
        ratio = s20["p50_ns"] / sb2b["p50_ns"]
        out.append((ratio <= 2.0, f"over shared memory, 20 Hz median / back-to-back median: {us(s20['p50_ns'])} / "
                    f"{us(sb2b['p50_ns'])} µs = {ratio:.2f} (goal at most 2)"))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build/release")
    p.add_argument("--duration", type=float, default=60.0, help="each 20 Hz leg [s]")
    p.add_argument("--b2b-samples", type=int, default=20000, help="round trips of each back-to-back leg")
    p.add_argument("--fifo", type=int, default=80, help="SCHED_FIFO priority of every real-time thread (0: off)")
    p.add_argument("--open", action="store_true", help="the echo and the loop without DDS Security")
    p.add_argument("--peer-cpu", type=int, default=1, help="the answering side's CPU (ddsperf pong, echo, tracker)")
    p.add_argument("--sim-cpu", type=int, default=0)
    p.add_argument("--set", action="append", default=[], help="a tracker setting for the loop legs, KEY=VALUE")
    p.add_argument("--sim-set", action="append", default=[], help="an als-sim setting for every leg, KEY=VALUE")
    p.add_argument("--listener-echo", action="store_true",
                   help="also a dds_echo that answers in Cyclone's receive thread (a listener: one thread hop less)")
    p.add_argument("--shared-memory", action="store_true",
                   help="then the echo and the loop over Cyclone's shared-memory transport (iceoryx)")
    p.add_argument("--rounds", type=int, default=1,
                   help="the echo and loop legs take turns this many times, each a share of the duration; "
                        "the rows pool their round trips")
    p.add_argument("--cpu-latency-us", type=int, default=None,
                   help="hold this PM QoS CPU wake-up latency for the whole run (0: idle CPUs poll), and give it to "
                        "every program as realtime.cpu_latency_us")
    p.add_argument("--out", default=None)
    a = p.parse_args()
    if a.rounds < 1:
        p.error(f"--rounds: expected 1 or more, not {a.rounds}")
    out = start(a, "als-latency-")
    print(f"latency: {a.duration:.0f} s at 20 Hz and {a.b2b_samples} round trips back to back per leg; answering side "
          f"on CPU {a.peer_cpu}, asking side on CPU {a.sim_cpu}; SCHED_FIFO {a.fifo}; "
          f"{'open' if a.open else 'secured'}; tracker settings {a.set or 'as deployed'}, sim settings {a.sim_set or 'none'}; "
          f"results in {out}", flush=True)
    # PM QoS is the machine's: held here, every leg (ddsperf and cyclictest
    # too) runs under it; without it, the machine's idle states.
    qos = hold_cpu_latency(a.cpu_latency_us) if a.cpu_latency_us is not None else None
    print(f"  CPU wake-up latency limit: {read_cpu_latency()} us"
          f"{' (held by this run)' if qos is not None else ' (the machine’s)'}", flush=True)
    floor = cyclictest(a, out)
    if floor:
        print(f"  cyclictest: p50 {us(floor['p50_ns'])} µs p99 {us(floor['p99_ns'])} µs max {us(floor['max_ns'])} µs",
              flush=True)
    roudi = start_roudi(out, "latency") if a.shared_memory else None
    rows = {}
    domain = 50
    for rate in RATES:
        rows[rate] = [ddsperf(a, rate, domain, out)]
        peers = (("echo-listener",) if a.listener_echo else ()) + ("echo", "tracker")
        peers += ("echo-shm", "tracker-shm") if a.shared_memory else ()
        # With --rounds K the legs take turns K times, so that a drift of
        # the host's load falls on every leg alike.
        legs = {peer: [] for peer in peers}
        for k in range(a.rounds):
            for peer in peers:
                domain += 1
                r = loop_leg(a, rate, peer, domain, out, k)
                legs[peer].append(r)
                print(f"  {rate}, {peer}{f' (round {k + 1} of {a.rounds})' if a.rounds > 1 else ''}: round trip "
                      f"p50 {us(r['p50_ns'])} µs p99 {us(r['p99_ns'])} µs max {us(r['max_ns'])} µs "
                      f"(n = {r['count']}), late {r['late']}, missing {r['missing']}, "
                      f"{r['lo_packets_per_round_trip'] or 0:.1f} loopback packets per round trip", flush=True)
                for line in r["shared_memory_log"]:
                    print(f"    {line}", flush=True)
        rows[rate] += [pooled(legs[peer]) for peer in peers]
        domain += 1
    if roudi:
        roudi.terminate()
        roudi.wait(timeout=30)
    if qos is not None:
        os.close(qos)
    md = report(a, floor, rows)
    checks = verdicts(rows)
    md += "\n\n" + "\n".join(f"- {'met' if ok else 'NOT met'}: {text}" for ok, text in checks)
    print(md)
    json.dump({"cyclictest": floor, "rows": rows, "settings": vars(a)}, open(os.path.join(out, "latency.json"), "w"),
              indent=2)
    open(os.path.join(out, "latency.md"), "w").write(md + "\n")
    print(f"latency: results in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
