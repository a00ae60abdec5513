#!/usr/bin/env python3
"""Approaches over DDS: als-tracker and als-sim --scenario approach.

usage: approach_test.py BUILD_DIR DOMAIN_ID CASE
cases:
  lockstep-campaign  campaigns of lockstep approaches over DDS (66 runway in
                     two waves, 8 carrier, 16 with tight wave-off limits;
                     ALS_CAMPAIGN_WAVE=8: 10 runway in two waves) equal
                     als-study montecarlo's runs of the same seed bit for bit;
                     the tracker logs every phase of every approach
  profile-mismatch   a carrier approach against a runway tracker: the plan is
                     refused naming both geometries, the sim stops with the reason;
                     against a carrier tracker every aircraft traps
  tilt               real time: the tracker is killed mid-approach; the
                     aircraft uncouples ("tilt") once 2 s pass without a command
  airframe-campaign  the 747 with its inner loops (deploy/config/b747-approach.toml)
                     in dispersed headwinds and light turbulence: lockstep
                     approaches over DDS equal als-study montecarlo's bit for
                     bit; each ends, landing or waved off
  airframe-realtime  real time: two 747s from 3 km in still air land on the runway
  lateral-campaign   both axes: lockstep approaches with lateral offsets, heading
                     errors and crosswinds to 15 kt over DDS equal als-study
                     montecarlo's bit for bit, the paper plant's counterpart and
                     the 747; each touches down near the centreline
  lateral-realtime   both axes in real time: two aircraft from 30 m off the
                     course in a crosswind land inside the 27 ft of AC 20-57A
"""
import csv
import datetime
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from loop_test import Loop, check  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def campaign(loop, name, runs, seed, settings, wave=64):
    """The same runs over DDS in lockstep (up to `wave` aircraft at a time) and
    offline; returns the rows and the tracker's log."""
    dds_csv = os.path.join(loop.tmp, f"{name}-dds.csv")
    study_csv = os.path.join(loop.tmp, f"{name}-study.csv")
    loop.start_tracker(*settings)
    try:
        loop.wait_for_log("running on DDS domain")
        r = loop.sim("--scenario", "approach", "--runs", str(runs), "--aircraft", str(wave), "--seed", str(seed),
                     "--runs-csv", dds_csv, *settings, timeout=600)
        check(r.returncode == 0, f"{name}: als-sim exits 0 ({r.stderr.strip()[-300:]})")
    finally:
        rc, log = loop.stop_tracker()
    check(rc == 0, f"{name}: the tracker exits 0 on SIGTERM")
    subprocess.run([loop.exe("als-study"), "montecarlo", "--runs", str(runs), "--seed", str(seed), "--csv", study_csv,
                    *settings], check=True, capture_output=True, text=True)
    got, want = open(dds_csv).read(), open(study_csv).read()
    rows = list(csv.DictReader(open(dds_csv)))
    check(len(rows) == runs, f"{name}: {runs} approaches flown over DDS")
    differing = [a["run"] for a, b in zip(rows, csv.DictReader(open(study_csv))) if a != b]
    check(got == want, f"{name}: every run equals als-study montecarlo's bit for bit (differing: {differing[:5]})")
    return rows, log


def phases_logged(log, aircraft_id):
    return [line.split(": approach ", 1)[1].split(" ")[0] for line in log.splitlines()
            if f"aircraft {aircraft_id}: approach " in line and "plan" not in line]


def case_lockstep_campaign(loop):
    # ALS_CAMPAIGN_WAVE (under a sanitizer, several times slower: 8): the
    # aircraft flown at once in the runway campaign: one wave and two runs
    # more, so aircraft 1 flies a second approach on a track retired by the
    # first wave. (A wave costs seconds of discovery under a sanitizer.)
    wave = int(os.environ.get("ALS_CAMPAIGN_WAVE", "64"))
    runway = wave + 2
    rows, log = campaign(loop, "runway", runway, 3, ["--set", "approach.profile=runway"], wave)
    landed = [r for r in rows if r["touched_down"] == "1"]
    check(len(landed) == runway, f"runway: every approach lands ({len(landed)} of {runway})")
    # Aircraft 1 flew runs 0 and `wave`: every phase of each, in order.
    check(phases_logged(log, 1) == ["ready", "coupled", "command-control", "ten-second", "touchdown"] * 2,
          f"runway: the tracker logs each phase of both of aircraft 1's approaches ({phases_logged(log, 1)})")

    rows, log = campaign(loop, "carrier", 8, 4, ["--set", "approach.profile=carrier"])
    wires = [int(r["wire"]) for r in rows if r["touched_down"] == "1"]
    check(len(wires) == 8 and all(1 <= w <= 4 for w in wires), f"carrier: every approach catches a wire ({wires})")

    tight = ["--set", "approach.profile=runway", "--set", "waveoff.max_altitude_error_m=3.5"]
    rows, log = campaign(loop, "tight", 16, 5, tight)
    waved = [r for r in rows if r["waved_off"] == "1"]
    check(0 < len(waved) < 16, f"tight limits: some approaches wave off ({len(waved)} of 16)")
    for r in waved:
        t_go = float(r["waveoff_time_to_go_s"])
        check(1.5 < t_go <= 12.5, f"run {r['run']} waved off ({r['waveoff_reason']}) inside the window, {t_go:.2f} s out")
    check(log.count("approach WAVE-OFF") == len(waved), "the tracker logs each wave-off")


def case_airframe_campaign(loop):
    config = os.path.join(SOURCE, "deploy", "config", "b747-approach.toml")
    runs = 6
    # Turbulence up to light (W20 15 kt), in which about a third of the
    # 747's approaches wave off (docs/approach.md): some of each end; half
    # the runs in the shear.
    rows, log = campaign(loop, "b747", runs, 7, ["--config", config, "--set", "approach.profile=runway",
                                                 "--set", "montecarlo.turbulence_w20_max_m_s=7.716666666666667",
                                                 "--set", "montecarlo.shear_probability=0.5"])
    landed = [r for r in rows if r["touched_down"] == "1" and r["undershoot"] == "0"]
    check(all(r["touched_down"] == "1" or r["waved_off"] == "1" for r in rows) and len(landed) >= 1,
          f"b747: every approach ends, {len(landed)} of {runs} on the runway, the others waved off "
          f"({[r['waveoff_reason'] for r in rows if r['waved_off'] == '1']})")
    winds = sorted(float(r["headwind_m_s"]) for r in rows)
    check(winds[-1] - winds[0] > 1.0, f"b747: the runs fly different headwinds ({winds[0]:.2f} to {winds[-1]:.2f} m/s)")
    levels = sorted(float(r["w20_m_s"]) for r in rows)
    check(0.0 <= levels[0] and levels[-1] <= 7.72 and levels[-1] - levels[0] > 1.0 and
          {r["shear"] for r in rows} == {"0", "1"},
          f"b747: each run its own turbulence level ({levels[0]:.2f} to {levels[-1]:.2f} m/s), "
          f"some in the shear ({sum(r['shear'] == '1' for r in rows)} of {runs})")
    masses = sorted(float(r["mass_scale"]) for r in rows)
    cgs = [float(r["cg_shift_mac"]) for r in rows]
    check(all(0.9 <= m <= 1.1 for m in masses) and masses[-1] - masses[0] > 0.02 and len(set(cgs)) == runs,
          f"b747: each run flies its own weight ({masses[0]:.3f} to {masses[-1]:.3f} of 564 000 lb) and c.g.")
    for r in landed:
        check(0.0 < float(r["sink_rate_m_s"]) < 6.0, f"run {r['run']}: touchdown {float(r['touchdown_point_m']):.0f} m "
              f"past the threshold, sinking {float(r['sink_rate_m_s']):.2f} m/s")


def case_airframe_realtime(loop):
    # Real time: two 747s from 3 km in still air over DDS (from 2 km half of
    # them are still above the glide path when the window opens), each command
    # flown from the instant it arrives; both land on the runway.
    config = os.path.join(SOURCE, "deploy", "config", "b747-approach.toml")
    settings = ["--config", config, "--set", "approach.start_to_aim_m=3000", "--set", "air.w20_m_s=0.001",
                "--set", "montecarlo.wind_speed_max_m_s=0"]
    summary = os.path.join(loop.tmp, "b747-realtime.json")
    loop.start_tracker(*settings, coast=True)
    try:
        loop.wait_for_log("running on DDS domain")
        r = loop.sim("--mode", "realtime", "--scenario", "approach", "--aircraft", "2", "--summary-json", summary,
                     *settings, timeout=180)
    finally:
        rc, log = loop.stop_tracker()
    check(r.returncode == 0 and rc == 0, f"b747 in real time: als-sim and the tracker exit 0 ({r.stderr.strip()[-300:]})")
    for a in json.load(open(summary))["aircraft"]:
        o = a["approach"]
        check(o["touched_down"] and o["landing"] == "on the runway" and 0.0 < o["sink_rate_m_s"] < 6.0,
              f"aircraft {a['aircraft_id']}: {o['landing']} {o['touchdown_point_m']:.0f} m past the threshold, "
              f"sinking {o['sink_rate_m_s']:.2f} m/s")


# Both axes, dispersed: lock-on 30 m (1 σ) off the course, 0.02 rad of
# heading error, a crosswind of σ 4 m/s (15 kt at 2 σ).
LATERAL = ["--set", "approach.lateral=true", "--set", "montecarlo.lateral_offset_sigma_m=30",
           "--set", "montecarlo.heading_error_sigma_rad=0.02", "--set", "montecarlo.crosswind_sigma_m_s=4"]


def case_lateral_campaign(loop):
    rows, log = campaign(loop, "lateral", 12, 11, ["--set", "approach.profile=runway", *LATERAL])
    offsets = [abs(float(r["lateral_offset_m"])) for r in rows]
    winds = [abs(float(r["crosswind_m_s"])) for r in rows]
    check(max(offsets) > 20.0 and max(winds) > 3.0,
          f"lateral: the runs lock on up to {max(offsets):.1f} m off the course, crosswinds up to {max(winds):.1f} m/s")
    for r in rows:
        y, crab = float(r["touchdown_lateral_m"]), float(r["touchdown_crab_rad"])
        check(r["touched_down"] == "1" and abs(y) < 8.23,
              f"run {r['run']}: from {float(r['lateral_offset_m']):.1f} m off in {float(r['crosswind_m_s']):.2f} m/s "
              f"of crosswind, touchdown {y:.2f} m from the centreline, crab {crab:.3f} rad")
    line = next((l for l in log.splitlines() if "lateral axis:" in l), "")
    check("rejected 0" in line and " 0 lost" in line and " 0 coasting" in line,
          f"the tracker's lateral axis used every sample ({line[-160:]})")
    # A tight lateral limit: some approaches wave off on it, over DDS as offline.
    rows, log = campaign(loop, "lateral-tight", 12, 11, ["--set", "approach.profile=runway", *LATERAL,
                                                         "--set", "waveoff.max_lateral_error_m=1.5"])
    lateral = [r for r in rows if r["waveoff_reason"] == "lateral"]
    check(0 < len(lateral) < 12, f"lateral limit 1.5 m: {len(lateral)} of 12 approaches wave off on it "
          f"({[(r['run'], r['waveoff_time_to_go_s']) for r in lateral]})")
    check(log.count("approach WAVE-OFF (lateral)") == len(lateral), "the tracker logs each lateral wave-off")
    # A carrier: the angled deck's centreline moves with the ship (and sways).
    rows, _ = campaign(loop, "carrier-lateral", 8, 13, ["--set", "approach.profile=carrier", *LATERAL,
                                                        "--set", "approach.deck_sway_amplitude_m=1.0"])
    for r in rows:
        check(r["touched_down"] == "1" and abs(float(r["touchdown_lateral_m"])) < 8.23,
              f"carrier run {r['run']}: {r['landing'] if 'landing' in r else 'wire ' + r['wire']}, "
              f"{float(r['touchdown_lateral_m']):.2f} m from the moving centreline")
    config = os.path.join(SOURCE, "deploy", "config", "b747-approach.toml")
    # The 747 without turbulence (its config's moderate turbulence waves
    # most approaches off, either axis) in the demonstration winds to 15 kt:
    # its coupler, bank hold and yaw damper fly the ground's bank commands
    # to the centreline, crabbed into the crosswind.
    rows, _ = campaign(loop, "b747-lateral", 4, 12, ["--config", config, "--set", "approach.profile=runway",
                                                      "--set", "air.w20_m_s=0.001",
                                                      "--set", "montecarlo.wind_speed_max_m_s=7.716666666666667",
                                                      *LATERAL])
    check(max(abs(float(r["crosswind_m_s"])) for r in rows) > 3.0, "b747: the runs fly crosswinds over 3 m/s")
    for r in rows:
        y = float(r["touchdown_lateral_m"])
        check(r["touched_down"] == "1" and abs(y) < 8.23,
              f"b747 run {r['run']}: from {float(r['lateral_offset_m']):.1f} m off in "
              f"{float(r['crosswind_m_s']):.2f} m/s of crosswind, touchdown {y:.2f} m from the centreline, crab "
              f"{float(r['touchdown_crab_rad']):.3f} rad")


def case_lateral_realtime(loop):
    summary = os.path.join(loop.tmp, "lateral-realtime.json")
    settings = ["--set", "approach.start_to_aim_m=3000", *LATERAL]
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    loop.start_tracker(*settings, "--set", "http.enabled=true", "--set", f"http.port={port}", coast=True)
    try:
        loop.wait_for_log("running on DDS domain")
        sim = subprocess.Popen([loop.exe("als-sim"), *loop.dds_args(), "--mode", "realtime", "--scenario", "approach",
                                "--aircraft", "2", "--seed", "5", "--summary-json", summary, *settings],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            loop.wait_for_log("aircraft 2 (lateral): tracking", timeout_s=60)
            time.sleep(2.0)
            # Mid-flight, as an operator reads it: als-status and /metrics.
            st = subprocess.run([loop.exe("als-status"), "--domain", str(loop.domain), "--pki-dir", f"{loop.build}/pki",
                                 "--count", "1", "--timeout", "20"], capture_output=True, text=True, timeout=60)
            check(st.returncode == 0, f"als-status reads the status ({st.stderr.strip()[-200:]})")
            status = json.loads(st.stdout.splitlines()[0])
            lat = {a["aircraft_id"]: a for a in status.get("lateral", {}).get("aircraft", [])}
            check(sorted(lat) == [1, 2] and all(a["state"] == "tracking" and a["samples_used"] > 40 and
                                                a["samples_rejected"] == 0 and abs(a["last_bank_cmd_rad"]) < 0.4364
                                                for a in lat.values()),
                  f"als-status shows each aircraft's lateral track: {[(k, a['state'], a['samples_used'], round(a['last_bank_cmd_rad'], 4)) for k, a in lat.items()]}")
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=10) as m:
                text = m.read().decode()
            def metric(name):
                return sum(float(l.rsplit(" ", 1)[1]) for l in text.splitlines() if l.startswith(name + " ")
                           or l.startswith(name + "{"))
            tracking = metric('als_lateral_tracks{state="tracking"}')
            check(metric("als_lateral_samples_received_total") == metric("als_lateral_samples_used_total") > 80 and
                  tracking == 2 and metric("als_lateral_commands_total") > 80,
                  f"/metrics counts the lateral axis: {metric('als_lateral_samples_used_total'):.0f} samples used, "
                  f"{metric('als_lateral_commands_total'):.0f} bank commands, "
                  f"{tracking:.0f} tracks tracking")
            out, err = sim.communicate(timeout=180)
        finally:
            if sim.poll() is None:
                sim.kill()
    finally:
        rc, log = loop.stop_tracker()
    check(sim.returncode == 0 and rc == 0, f"both axes in real time: als-sim and the tracker exit 0 ({err.strip()[-300:]})")
    for a in json.load(open(summary))["aircraft"]:
        o = a["approach"]
        check(o["touched_down"] and abs(o["touchdown_lateral_m"]) < 8.23,
              f"aircraft {a['aircraft_id']}: {o['landing']}, {o['touchdown_lateral_m']:.2f} m from the centreline "
              f"(crab {o['touchdown_crab_rad']:.3f} rad)")


def case_tilt(loop):
    summary = os.path.join(loop.tmp, "tilt.json")
    loop.start_tracker(coast=True)
    loop.wait_for_log("running on DDS domain")
    sim = subprocess.Popen([loop.exe("als-sim"), *loop.dds_args(), "--mode", "realtime", "--scenario", "approach",
                            "--set", "approach.start_to_aim_m=1500", "--set", "approach.max_duration_s=12",
                            "--summary-json", summary], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        loop.wait_for_log("approach command-control", timeout_s=30)
        time.sleep(2.0)
        killed_at = datetime.datetime.now()
        loop.tracker.send_signal(signal.SIGKILL)
        loop.tracker.wait(timeout=10)
        out, err = sim.communicate(timeout=60)
    finally:
        if sim.poll() is None:
            sim.kill()
    check(sim.returncode == 0, f"als-sim exits 0 without its tracker ({err.strip()[-300:]})")
    a = json.load(open(summary))["aircraft"][0]
    check(a["approach"]["tilts"] == 1, "the aircraft uncoupled once on the stale data link")
    check("uncoupled on a stale data link" in out, "the sim's summary says so")
    # The sim logs the tilt with its wall-clock time: 2 s (and at most a period or two) after the kill.
    line = next((l for l in err.splitlines() if "uncoupled (tilt)" in l), "")
    check(line != "", f"the sim logs the tilt ({line.strip()})")
    tilt_at = datetime.datetime.strptime(line.split(" ", 1)[0], "%Y-%m-%dT%H:%M:%S.%f")
    after_s = (tilt_at - killed_at).total_seconds()
    check(1.9 <= after_s <= 2.6, f"the tilt came {after_s:.2f} s after the tracker's kill")


def case_profile_mismatch(loop):
    # A carrier approach flown against a tracker left at the runway's
    # geometry: the tracker refuses the plan, naming both geometries, and the
    # sim stops with the reason instead of landing short of the ramp.
    loop.start_tracker("--set", "approach.profile=runway")
    try:
        loop.wait_for_log("running on DDS domain")
        summary = os.path.join(loop.tmp, "mismatch.json")
        r = loop.sim("--scenario", "approach", "--profile", "carrier", "--aircraft", "2", "--summary-json", summary,
                     timeout=120)
    finally:
        rc, log = loop.stop_tracker()
    check(r.returncode == 1 and "refused the approach plan" in r.stderr,
          f"the sim stops (exit {r.returncode}) and says the tracker refused its plan ({r.stderr.strip()[-300:]})")
    check("approach plan revision 1 rejected: made for carrier 3.5° aim 66 m datum" in log
          and "this tracker flies runway 3° aim 305 m datum 1500 m" in log,
          "the tracker's log names the plan's geometry and its own")
    if os.path.exists(summary):
        touched = [a for a in json.load(open(summary))["aircraft"] if a.get("approach", {}).get("touched_down")]
        check(not touched, "no aircraft touched down")
    # Matching geometries fly: the carrier against a carrier tracker.
    loop.start_tracker("--set", "approach.profile=carrier")
    try:
        loop.wait_for_log("running on DDS domain")
        r = loop.sim("--scenario", "approach", "--profile", "carrier", "--aircraft", "2", "--summary-json", summary,
                     timeout=120)
    finally:
        rc, log = loop.stop_tracker()
    check(r.returncode == 0, f"with the tracker on the carrier's geometry the approach flies ({r.stderr.strip()[-200:]})")
    for a in json.load(open(summary))["aircraft"]:
        o = a["approach"]
        check(o["touched_down"] and o["landing"].startswith("wire") and not o["undershoot"],
              f"aircraft {a['aircraft_id']}: {o['landing']} at {o['touchdown_point_m']:.1f} m past the ramp")


def main():
    build, domain, case = sys.argv[1], sys.argv[2], sys.argv[3]
    if "loopback" not in os.environ.get("CYCLONEDDS_URI", ""):
        print("CYCLONEDDS_URI must name the loopback-only config (deploy/dds/cyclonedds-loopback.xml)")
        return 1
    cases = {"lockstep-campaign": case_lockstep_campaign, "tilt": case_tilt, "profile-mismatch": case_profile_mismatch,
             "airframe-campaign": case_airframe_campaign, "airframe-realtime": case_airframe_realtime,
             "lateral-campaign": case_lateral_campaign, "lateral-realtime": case_lateral_realtime}
    with tempfile.TemporaryDirectory() as tmp:
        loop = Loop(build, domain, tmp)
        try:
            cases[case](loop)
        except Exception as e:
            print("FAIL:", e if isinstance(e, AssertionError) else repr(e))
            if loop.tracker is not None and loop.tracker.poll() is None:
                loop.tracker.kill()
            print("--- tracker log ---")
            print(open(loop.tracker_log).read()[-3000:] if os.path.exists(loop.tracker_log) else "")
            return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
