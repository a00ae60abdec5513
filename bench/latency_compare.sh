#!/usr/bin/env bash
# The loop's round trip beside the bare transport, on this machine, in one run:
#   1. ddsperf ping/pong at 20 Hz on a waitset (Cyclone's own tool)
#   2. als-sim --mode realtime against dds_echo (same types, QoS and pattern, no control code)
#   3. als-sim --mode realtime against als-tracker (the real loop)
# The echo and the loop run secured (the build's PKI); ddsperf open.
# Targets: loop median within 15 us of the echo's, loop p99 within
# 1.3x the echo's, no deadline miss.
#
#   bench/latency_compare.sh [DURATION_S] [FIFO_PRIORITY]      (defaults: 60, 0 = no SCHED_FIFO)
#   bench/latency_compare.sh 600 80                            # the 10-minute run
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
duration=${1:-60}
fifo=${2:-0}
bin=build/release
out=$(mktemp -d)
export CYCLONEDDS_URI="file://$PWD/deploy/dds/cyclonedds-loopback.xml"
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
"$bin/bin/als-pki" ensure "$bin/pki" >/dev/null
sec=(--set security.pki_dir="$bin/pki")
rt=()
[ "$fifo" -gt 0 ] && rt=(--set realtime.fifo_priority="$fifo")

echo "latency_compare: ddsperf, then ${duration} s each of echo and loop at 20 Hz, SCHED_FIFO priority ${fifo} (0: off), results in $out"

# 1. ddsperf (a reference: at most 60 s)
pd=$(( duration < 60 ? duration : 60 ))
ddsperf -i 31 -D "$((pd + 2))" pong waitset > "$out/pong.txt" 2>&1 &
pong=$!
pids+=($pong)
ddsperf -i 31 -D "$pd" ping 20Hz waitset > "$out/ping.txt" 2>&1 || true
wait $pong || true

# 2. the bare echo
"$bin/bench/dds_echo" --domain 32 --pki-dir "$bin/pki" --fifo-priority "$fifo" 2> "$out/echo.log" &
echo_pid=$!
pids+=($echo_pid)
"$bin/sim/als-sim" --set dds.domain_id=32 "${sec[@]}" --mode realtime --scenario turbulence --duration "$duration" \
  "${rt[@]}" --summary-json "$out/echo.json" > "$out/echo-sim.txt" 2> "$out/echo-sim.log"
kill -TERM $echo_pid; wait $echo_pid || true

# 3. the loop
"$bin/services/als-tracker/als-tracker" --set dds.domain_id=33 "${sec[@]}" "${rt[@]}" \
  --set daemon.timing_json="$out/tracker-timing.json" 2> "$out/tracker.log" &
tracker=$!
pids+=($tracker)
"$bin/sim/als-sim" --set dds.domain_id=33 "${sec[@]}" --mode realtime --scenario turbulence --duration "$duration" \
  "${rt[@]}" --summary-json "$out/loop.json" > "$out/loop-sim.txt" 2> "$out/loop-sim.log"
kill -TERM $tracker; wait $tracker || true

python3 - "$out" <<'PY'
import json, re, sys
out = sys.argv[1]
def us(x): return f"{x / 1e3:9.1f}"
rows = []
ping = open(f"{out}/ping.txt").read()
m = re.findall(r"mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us 99% ([\d.]+)us max ([\d.]+)us cnt (\d+)", ping)
if m:
    # ddsperf prints per-second windows; take the median window's figures as representative
    w = m[len(m) // 2]
    rows.append(("ddsperf ping/pong (one window)", float(w[2]) * 1e3, float(w[3]) * 1e3, float(w[4]) * 1e3, None,
                 float(w[5]) * 1e3, int(w[6])))
for name, f in (("dds_echo (bare, same pattern)", "echo.json"), ("als-tracker (the loop)", "loop.json")):
    s = json.load(open(f"{out}/{f}"))
    a = s["aircraft"][0]
    r = a["round_trip"]
    rows.append((name, r["p50_ns"], r["p90_ns"], r["p99_ns"], r["p99_9_ns"], r["max_ns"], r["count"]))
    print(f"{name}: commands {a['commands']}, late {a['late_commands']}, missing {a['missing_commands']}, "
          f"coasting {a['coasting_commands']}")
print(f"{'round trip [us]':34s} {'p50':>9s} {'p90':>9s} {'p99':>9s} {'p99.9':>9s} {'max':>9s} {'count':>7s}")
for n, p50, p90, p99, p999, mx, cnt in rows:
    print(f"{n:34s} {us(p50)} {us(p90)} {us(p99)} {us(p999) if p999 is not None else '        -'} {us(mx)} {cnt:7d}")
t = json.load(open(f"{out}/tracker-timing.json"))
print(f"tracker: {t['ticks']} ticks, {t['deadline_misses']} deadline misses, {t['overruns']} overruns; "
      f"tick compute p50 {t['tick_compute']['p50_ns'] / 1e3:.1f} us p99 {t['tick_compute']['p99_ns'] / 1e3:.1f} us; "
      f"sample age p50 {t['sample_age']['p50_ns'] / 1e3:.1f} us p99 {t['sample_age']['p99_ns'] / 1e3:.1f} us")
echo, loop = rows[-2], rows[-1]
d50 = (loop[1] - echo[1]) / 1e3
r99 = loop[3] / echo[3]
print(f"loop - echo median: {d50:+.1f} us (target <= 15 us: {'met' if d50 <= 15 else 'NOT met'}); "
      f"loop / echo p99: {r99:.2f} (target <= 1.3: {'met' if r99 <= 1.3 else 'NOT met'}); "
      f"deadline misses {t['deadline_misses']} (target 0: {'met' if t['deadline_misses'] == 0 else 'NOT met'})")
PY
