#!/usr/bin/env python3
"""One tracker, N aircraft at 20 Hz: CPU per aircraft, round trip, losses,
beside the bare transport in the same run.

For each N, als-sim flies N aircraft (turbulence and radar noise, each its
own seed) in real time on one CPU, its radar samples in evenly spaced send
slots of the period as a scanning radar's; on the other CPU (taskset, every
thread of it) first bench/dds_echo answers them (the same types, QoS and
waitset loop, no control code: the bare reference), then als-tracker. Both
run secured with the build's PKI, as deployed.

Measured over the window from the sim's first progress line to its end:
  - the tracker's CPU (user + system, every thread, /proc/PID/stat), per
    aircraft and in total as a share of its one core; the sim's too;
  - the round trip over every aircraft's commands (the sim's clock);
  - the tracker's tick compute (its lifetime histogram) and its ledger;
  - losses: radar samples the tracker did not use, commands missing or lost;
    late (a command after the next sample left) and coasting commands.

The deployed settings: secured, dds.write_batch on, as deploy/config/*.toml.
With --shared-memory, every run over Cyclone's shared-memory transport
instead (iox-roudi started unless one runs, deploy/dds/cyclonedds-shm.xml,
dds.shared_memory = true on both sides; the loopback packets per radar
sample say whether it took). With --cpu-latency-us N the run holds a PM QoS
CPU wake-up latency of N µs (0: idle CPUs poll instead of halting) and gives
every program realtime.cpu_latency_us = N.

With --approach the aircraft fly the approach scenario (from 15 km, so none
lands inside the window) instead of turbulence; --lateral flies it in both
axes (lateral samples and bank commands beside the pitch axis's, the lateral
samples used counted as losses too). The bare echo answers radar samples
only (no plans, reports or lateral axis): with either it is not run.

  bench/scale.py [--build build/release] [--aircraft 1,10,100,500,1000]
                 [--duration 40] [--fifo 0] [--slots 250] [--pairs 1] [--shared-memory]
                 [--cpu-latency-us N] [--approach] [--lateral] [--out DIR]

Prints two Markdown tables (the runs; where each run's round trip goes: the
sim's send lateness, the tracker's delivery and wake, the return leg), and
writes scale.json, scale.md and (with gnuplot, the first pair of each N)
scale.png and scale.svg into DIR.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

from benchlib import (cpu_s, hold_cpu_latency, lo_packets, read_cpu_latency, shared_memory_uri, start, start_roudi,
                      stop_pair, wait_for_line)


def run_one(a, n, domain, out, peer, pair=1):
    build = a.build
    pki = a.pki
    sec = ["--set", "security.enabled=false"] if a.open else ["--set", f"security.pki_dir={pki}"]
    rt = ["--set", f"realtime.fifo_priority={a.fifo}"] if a.fifo > 0 else []
    rt += ["--set", f"dds.write_batch={'true' if a.write_batch else 'false'}"]
    if a.cpu_latency_us is not None:
        rt += ["--set", f"realtime.cpu_latency_us={a.cpu_latency_us}"]
    env = dict(os.environ)
    if a.shared_memory:
        env["CYCLONEDDS_URI"] = shared_memory_uri()
        sec += ["--set", "dds.shared_memory=true"]
    tdir = os.path.join(out, f"n{n}-{peer}" + (f"-{pair}" if a.pairs > 1 else ""))
    os.makedirs(tdir, exist_ok=True)
    tracker_log = open(os.path.join(tdir, f"{peer}.log"), "w")
    if peer == "echo":
        cmd = [f"{build}/bench/dds_echo", "--domain", str(domain), "--fifo-priority", str(a.fifo)]
        cmd += ["--open"] if a.open else ["--pki-dir", pki]
        cmd += ["--write-batch"] if a.write_batch else []
        cmd += ["--cpu-latency-us", str(a.cpu_latency_us)] if a.cpu_latency_us is not None else []
    else:
        cmd = [f"{build}/services/als-tracker/als-tracker", "--set", f"dds.domain_id={domain}", *sec, *rt,
               "--set", f"daemon.timing_json={tdir}/tracker-timing.json"]
    tracker = subprocess.Popen(["taskset", "-c", str(a.tracker_cpu), *cmd], stdout=tracker_log, stderr=subprocess.STDOUT,
                               env=env)
    sim_log_path = os.path.join(tdir, "sim.log")
    sim_log = open(sim_log_path, "w")
    slots = max(1, min(n, a.slots))
    scenario = ["--scenario", "turbulence", "--duration", str(a.duration)]
    if a.approach or a.lateral:
        scenario = ["--scenario", "approach", "--set", "approach.start_to_aim_m=15000",
                    "--set", f"approach.max_duration_s={a.duration + 5}",
                    "--set", f"approach.lateral={'true' if a.lateral else 'false'}",
                    "--set", "montecarlo.lateral_offset_sigma_m=30", "--set", "montecarlo.crosswind_sigma_m_s=4"]
    sim = subprocess.Popen(
        ["taskset", "-c", str(a.sim_cpu), f"{build}/sim/als-sim", "--set", f"dds.domain_id={domain}", *sec, *rt,
         "--mode", "realtime", *scenario, "--aircraft", str(n),
         "--set", f"sim.radar_slots={slots}", "--set", "sim.publish_truth=false",
         "--set", "sim.discovery_timeout_s=60",
         "--summary-json", f"{tdir}/sim.json"],
        stdout=subprocess.DEVNULL, stderr=sim_log, env=env)
    try:
        if not wait_for_line(sim_log_path, "t = ", sim, 120):
            raise RuntimeError(f"N = {n}: the sim did not start flying (see {sim_log_path})")
        t0, tc0, sc0, k0 = time.monotonic(), cpu_s(tracker.pid), cpu_s(sim.pid), lo_packets()
        # The window ends a second before the sim's last sample.
        time.sleep(max(1.0, a.duration - 3.0))
        t1, tc1, sc1, k1 = time.monotonic(), cpu_s(tracker.pid), cpu_s(sim.pid), lo_packets()
        if sim.wait(timeout=a.duration + 120) != 0:
            raise RuntimeError(f"N = {n}: als-sim failed (see {sim_log_path})")
    finally:
        stop_pair(sim, tracker)
    s = json.load(open(f"{tdir}/sim.json"))
    t = json.load(open(f"{tdir}/tracker-timing.json")) if peer == "tracker" else {
        "tick_compute": {"p50_ns": 0, "p99_ns": 0}, "samples_received": 0, "samples_used": 0, "samples_rejected": 0,
        "deadline_misses": 0, "overruns": 0}
    window = t1 - t0
    sent = sum(x["radar_messages_sent"] for x in s["aircraft"])
    return {
        "aircraft": n, "peer": peer, "pair": pair, "slots": slots, "window_s": window,
        "tracker_cpu_share": (tc1 - tc0) / window,
        "tracker_cpu_per_aircraft_us_per_s": (tc1 - tc0) / window / n * 1e6,
        "sim_cpu_share": (sc1 - sc0) / window,
        "lo_packets_per_sample": (k1 - k0) / (window * n / s["dt_s"]),
        "round_trip_ns": s["round_trip"],
        "tick_compute_ns": t["tick_compute"],
        "radar_sent": sent,
        "tracker_received": t["samples_received"],
        "tracker_used": t["samples_used"],
        "lateral_used": t.get("lateral", {}).get("samples_used") if a.lateral else None,
        "missing_bank_commands": s.get("missing_bank_commands", 0),
        "tracker_rejected": t["samples_rejected"],
        "deadline_misses": t["deadline_misses"],
        "overruns": t["overruns"],
        "missing_commands": s["missing_commands"],
        "lost_commands": s["lost_commands"],
        "late_commands": sum(x["late_commands"] for x in s["aircraft"]),
        "coasting_commands": sum(x["coasting_commands"] for x in s["aircraft"]),
        "sim_overruns": s.get("sim_overruns", 0),
        "publish_lateness_ns": s.get("publish_lateness", {}),
        "return_ns": s.get("command_delivery", {}),
        "stages_ns": t.get("stages", {}),
    }


def us(x):
    return f"{x / 1e3:.0f}"


def table(rows, echoes):
    lines = ["| aircraft | tracker CPU [% of a core] | CPU per aircraft [µs/s] | sim CPU [%] | round trip p50 / p99 / max [µs] "
             "| bare echo: CPU [%], round trip p50 / p99 [µs] "
             "| tick compute p50 / p99 [µs] | radar samples sent / used | lost | late | coasting |",
             "|---:|---:|---:|---:|---|---|---|---|---:|---:|---:|"]
    for r, e in zip(rows, echoes):
        rtt, tick = r["round_trip_ns"], r["tick_compute_ns"]
        lost = r["missing_commands"] + r["lost_commands"] + (r["radar_sent"] - r["tracker_used"])
        if r.get("lateral_used") is not None:
            lost += r["radar_sent"] - r["lateral_used"] + r["missing_bank_commands"]
        echo = (f"{100 * e['tracker_cpu_share']:.1f}, {us(e['round_trip_ns']['p50_ns'])} / "
                f"{us(e['round_trip_ns']['p99_ns'])}" if e else "–")
        lines.append(
            f"| {r['aircraft']} | {100 * r['tracker_cpu_share']:.1f} | {r['tracker_cpu_per_aircraft_us_per_s']:.0f} "
            f"| {100 * r['sim_cpu_share']:.1f} | {us(rtt['p50_ns'])} / {us(rtt['p99_ns'])} / {us(rtt['max_ns'])} "
            f"| {echo} "
            f"| {tick['p50_ns'] / 1e3:.1f} / {tick['p99_ns'] / 1e3:.1f} | {r['radar_sent']} / {r['tracker_used']} "
            f"| {lost} | {r['late_commands']} | {r['coasting_commands']} |")
    return "\n".join(lines)


def legs_table(rows, echoes):
    """Where a round trip's time goes, per run: the sim's lateness on its send
    slots, the tracker's delivery and wake (its stages), and the return leg
    (the answer's write to the sim's take)."""
    lines = ["| aircraft | pair | answered by | round trip p50 / p99 [µs] | sim send lateness p99 / max [µs] "
             "| delivery p50 / p99 [µs] | wake (tick) p50 / p99 [µs] | return p50 / p99 / p99.9 [µs] |",
             "|---:|---:|---|---|---|---|---|---|"]
    for r, e in zip(rows, echoes):
        for x in (e, r) if e else (r,):
            rtt, late, ret, st = x["round_trip_ns"], x["publish_lateness_ns"], x["return_ns"], x["stages_ns"]
            d, t = st.get("delivery"), st.get("tick")
            lines.append(
                f"| {x['aircraft']} | {x['pair']} | {'bare echo' if x['peer'] == 'echo' else 'als-tracker'} "
                f"| {us(rtt['p50_ns'])} / {us(rtt['p99_ns'])} "
                f"| {us(late.get('p99_ns', 0))} / {us(late.get('max_ns', 0))} "
                f"| {(us(d['p50_ns']) + ' / ' + us(d['p99_ns'])) if d else '–'} "
                f"| {(us(t['p50_ns']) + ' / ' + us(t['p99_ns'])) if t else '–'} "
                f"| {us(ret.get('p50_ns', 0))} / {us(ret.get('p99_ns', 0))} / {us(ret.get('p99_9_ns', 0))} |")
    return "\n".join(lines)


def plot(rows, echoes, out):
    if shutil.which("gnuplot") is None:
        return
    dat = os.path.join(out, "scale.dat")
    with open(dat, "w") as f:
        for r, e in zip(rows, echoes):
            e = e or {"round_trip_ns": {"p50_ns": float("nan"), "p99_ns": float("nan")}, "tracker_cpu_share": float("nan")}
            f.write(f"{r['aircraft']} {100 * r['tracker_cpu_share']} {r['round_trip_ns']['p50_ns'] / 1e3} "
                    f"{r['round_trip_ns']['p99_ns'] / 1e3} {r['tracker_cpu_per_aircraft_us_per_s']} "
                    f"{e['round_trip_ns']['p50_ns'] / 1e3} {e['round_trip_ns']['p99_ns'] / 1e3} "
                    f"{100 * e['tracker_cpu_share']}\n")
    for term, ext in (("pngcairo size 900,560", "png"), ("svg size 900,560", "svg")):
        script = f"""
set terminal {term}
set output '{out}/scale.{ext}'
set logscale x
set xlabel 'aircraft tracked at 20 Hz'
set ylabel 'round trip [µs]'
set y2label 'tracker CPU [% of one core]'
set ytics nomirror
set y2tics
set y2range [0:100]
set yrange [0:*]
set key top left
set grid
set title 'One tracker, N aircraft: round trip and CPU'
plot '{dat}' using 1:3 with linespoints lw 2 title 'tracker: round trip p50', \\
     '{dat}' using 1:4 with linespoints lw 2 title 'tracker: round trip p99', \\
     '{dat}' using 1:6 with linespoints dt 2 title 'bare echo: round trip p50', \\
     '{dat}' using 1:7 with linespoints dt 2 title 'bare echo: round trip p99', \\
     '{dat}' using 1:2 axes x1y2 with linespoints lw 2 title 'tracker CPU', \\
     '{dat}' using 1:8 axes x1y2 with linespoints dt 2 title 'bare echo CPU'
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build/release")
    p.add_argument("--aircraft", default="1,10,100,500,1000")
    p.add_argument("--duration", type=float, default=40.0, help="each run's flight [s]")
    p.add_argument("--fifo", type=int, default=0, help="SCHED_FIFO priority of both real-time threads (0: off)")
    p.add_argument("--slots", type=int, default=250, help="the radar's send slots per period (sim.radar_slots)")
    p.add_argument("--no-write-batch", dest="write_batch", action="store_false",
                   help="dds.write_batch off (deployed: on, deploy/config/*.toml)")
    p.add_argument("--open", action="store_true", help="without DDS Security (deployed: secured)")
    p.add_argument("--tracker-cpu", type=int, default=1)
    p.add_argument("--sim-cpu", type=int, default=0)
    p.add_argument("--pairs", type=int, default=1,
                   help="echo/tracker pairs per N, interleaved (the host's noise moves the tail between runs)")
    p.add_argument("--shared-memory", action="store_true",
                   help="every run over Cyclone's shared-memory transport (iceoryx) instead of loopback UDP")
    p.add_argument("--cpu-latency-us", type=int, default=None,
                   help="hold this PM QoS CPU wake-up latency for the whole run (0: idle CPUs poll), and give it to "
                        "every program as realtime.cpu_latency_us")
    p.add_argument("--approach", action="store_true", help="the approach scenario (from 15 km) instead of turbulence")
    p.add_argument("--lateral", action="store_true",
                   help="the approach scenario in both axes (no bare echo: it answers the pitch axis only)")
    p.add_argument("--out", default=None)
    a = p.parse_args()
    if a.pairs < 1:
        p.error(f"--pairs must be at least 1 (got {a.pairs})")
    out = start(a, "als-scale-")
    roudi = start_roudi(out, "scale") if a.shared_memory else None
    qos = hold_cpu_latency(a.cpu_latency_us) if a.cpu_latency_us is not None else None
    ns = [int(x) for x in a.aircraft.split(",")]
    print(f"scale: N = {ns}, {a.duration:.0f} s each, tracker on CPU {a.tracker_cpu}, sim on CPU {a.sim_cpu}, "
          f"SCHED_FIFO {a.fifo} (0: off), {'open' if a.open else 'secured'}, write batching "
          f"{'on' if a.write_batch else 'off'}, {a.slots} send slots, "
          f"{'shared memory' if a.shared_memory else 'UDP'}, CPU wake-up latency limit {read_cpu_latency()} us, "
          f"{'approach in both axes' if a.lateral else 'approach' if a.approach else 'turbulence'}, "
          f"results in {out}", flush=True)
    rows, echoes = [], []
    runs = [(n, k) for n in ns for k in range(1, a.pairs + 1)]
    for i, (n, k) in enumerate(runs):
        no_echo = a.approach or a.lateral  # the echo answers radar samples only: no plans, reports or lateral axis
        if no_echo:
            echoes.append(None)
        for peer, into in (("tracker", rows),) if no_echo else (("echo", echoes), ("tracker", rows)):
            r = run_one(a, n, 40 + 2 * (i % 40) + (peer == "tracker"), out, peer, k)
            into.append(r)
            print(f"  N = {n}, pair {k}, {peer}: {100 * r['tracker_cpu_share']:.1f} % of a core, sim {100 * r['sim_cpu_share']:.1f} %, "
                  f"round trip p50 {us(r['round_trip_ns']['p50_ns'])} us p99 {us(r['round_trip_ns']['p99_ns'])} us, "
                  f"missing {r['missing_commands']}, lost {r['lost_commands']}, "
                  f"{r['lo_packets_per_sample']:.2f} loopback packets per sample", flush=True)
    if qos is not None:
        os.close(qos)
    if roudi:
        roudi.terminate()
        roudi.wait(timeout=30)
    md = table(rows, echoes) + "\n\n" + legs_table(rows, echoes)
    print(md)
    json.dump({"tracker": rows, "echo": echoes}, open(os.path.join(out, "scale.json"), "w"), indent=2)
    open(os.path.join(out, "scale.md"), "w").write(md + "\n")
    firsts = [i for i, r in enumerate(rows) if r["pair"] == 1]
    plot([rows[i] for i in firsts], [echoes[i] for i in firsts], out)
    ok = all(r["missing_commands"] + r["lost_commands"] == 0 and r["radar_sent"] == r["tracker_used"] and
             r.get("lateral_used") in (None, r["radar_sent"]) and r["missing_bank_commands"] == 0 for r in rows)
    print(f"scale: {'nothing lost' if ok else 'LOSSES'}; table, JSON and plot in {out}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
