#!/usr/bin/env python3
"""Recordings end to end: als-record beside a real tracker and simulator.

  independent  a lockstep approach recorded; Foxglove's MCAP reader and OMG IDL
               decoder (npm, not this project's) find every channel, schema and
               message, through the index and record by record, and decode the
               same values as `als-record export --csv`; the samples a
               radar dropped are counted missing by their numbering
  kill9        the recorder killed with SIGKILL mid-run: the file reads up to its
               last complete chunk (ours and the independent reader agree), and
               `als-record recover` makes it whole
  disk-full    the recording's file system fills up: the recorder ends with an
               error naming it, and the file reads (never a corrupt file)
  keep-up      256 aircraft at 20 Hz in real time: every radar sample the
               simulator sent is in the recording, DDS lost none, none of
               the radar samples or commands is missing by the writers'
               numbering, and the recorder's CPU per message is printed
  replay       a lockstep approach replayed in lockstep into a fresh tracker:
               every command equal, bit for bit (twice, into the same tracker);
               into a tracker with other gains: the report shows the
               difference, and its commands and figures equal those of
               `als-study recording` with the same gains on the same feed
  replay-faults a lockstep flight with every radar fault and an outage, replayed with
               other gains: the replay's commands equal als-study recording's, bit
               for bit (the same core, on DDS and offline)
  replay-timed a real-time approach replayed at the recorded timing
  rotate       a new file every 4 s, and every 40 kB: each one whole, with its
               schemas, channels and metadata, and together every radar sample
  previous     a recording made before the lateral axis's topics (fixtures/)
               reads, exports, re-runs offline and replays into today's tracker
               with every command equal; a lateral approach recorded today has
               its lateral samples and bank commands, one per radar sample

usage: record_test.py BUILD SOURCE DOMAIN CASE
"""
import csv
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import npm_client  # noqa: E402


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)
    print("ok  ", msg, flush=True)


class Rig:
    def __init__(self, build, domain, tmp):
        self.build, self.domain, self.tmp = build, domain, tmp
        self.procs = []
        # The sim starts once the tracker and the recorder both listen.
        self.readers = ["--set", "sim.radar_readers=2"]

    def exe(self, name):
        return {"als-tracker": f"{self.build}/services/als-tracker/als-tracker",
                "als-sim": f"{self.build}/sim/als-sim",
                "als-record": f"{self.build}/services/als-record/als-record",
                "als-replay": f"{self.build}/services/als-replay/als-replay",
                "als-study": f"{self.build}/tools/als-study/als-study"}[name]

    def dds(self):
        return ["--set", f"dds.domain_id={self.domain}", "--set", f"security.pki_dir={self.build}/pki"]

    def start(self, name, args, log, prefix=()):
        f = open(os.path.join(self.tmp, log), "w")
        p = subprocess.Popen([*prefix, self.exe(name), *args], stdout=f, stderr=subprocess.STDOUT)
        self.procs.append((p, f))
        return p

    def tracker(self, *extra):
        p = self.start("als-tracker", [*self.dds(), "--set", "timing.coast_enabled=false", *extra], "tracker.log")
        self.wait_log("tracker.log", "running on DDS domain", p)
        return p

    def recorder(self, out, *extra, prefix=(), name="record"):
        p = self.start("als-record", ["record", "--domain", str(self.domain), "--pki-dir", f"{self.build}/pki",
                                      "--output", out, "--stats-json", os.path.join(self.tmp, f"{name}-stats.json"),
                                      *extra], f"{name}.log", prefix)
        self.wait_log(f"{name}.log", "recording DDS domain", p)
        return p

    def sim(self, *extra, timeout=300):
        summary = os.path.join(self.tmp, "sim.json")
        r = subprocess.run([self.exe("als-sim"), *self.dds(), "--summary-json", summary, *self.readers, *extra],
                           capture_output=True, text=True, timeout=timeout)
        check(r.returncode == 0, f"als-sim exits 0 ({r.stderr.strip()[-300:]})")
        return json.load(open(summary))

    def wait_log(self, log, text, proc, timeout_s=60):
        end = time.monotonic() + timeout_s
        path = os.path.join(self.tmp, log)
        while text not in open(path).read():
            if proc.poll() is not None or time.monotonic() > end:
                print(open(path).read())
                raise AssertionError(f"{log} shows '{text}'")
            time.sleep(0.05)

    def stop(self, p, sig=signal.SIGTERM):
        if p.poll() is None:
            p.send_signal(sig)
        return p.wait(timeout=30)

    def log(self, name):
        return open(os.path.join(self.tmp, name)).read()

    def cleanup(self):
        for p, f in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait()
            f.close()

    def run(self, *args):
        r = subprocess.run([self.exe("als-record"), *args], capture_output=True, text=True, timeout=120)
        return r

    def info(self, path):
        r = self.run("info", path)
        check(r.returncode == 0, f"als-record info reads {os.path.basename(path)} ({r.stderr.strip()[-300:]})")
        return json.loads(r.stdout), r.stderr


def independent(rig, mode, path):
    """Foxglove's reader, installed from npm into the build tree on first use."""
    npm_dir = npm_client.npm_dir(rig.build, "record-test", HERE, "independent_reader.mjs",
                                 os.path.join("@mcap", "core"), check)
    r = subprocess.run(["node", os.path.join(npm_dir, "independent_reader.mjs"), mode, path], capture_output=True,
                       text=True, timeout=300, cwd=npm_dir)
    check(r.returncode == 0, f"the independent reader ({mode}) opens {os.path.basename(path)} ({r.stderr.strip()[-400:]})")
    return json.loads(r.stdout)


def export(rig, path):
    out = os.path.join(rig.tmp, "csv-" + os.path.basename(path))
    r = rig.run("export", "--csv", out, path)
    check(r.returncode == 0, f"als-record export --csv ({r.stderr.strip()[-300:]})")
    return {name: list(csv.DictReader(open(os.path.join(out, name + ".csv"))))
            for name in ("radar", "commands", "plans", "truth", "reports", "status", "lateral", "bank")}


TOPICS = {"als_radar_sample": ("radar", "altitude_m"), "als_pitch_command": ("commands", "pitch_cmd_rad"),
          "als_approach_plan": ("plans", "start_m"), "als_aircraft_truth": ("truth", "altitude_m"),
          "als_aircraft_report": ("reports", "commands_received"), "als_lateral_sample": ("lateral", "lateral_m"),
          "als_bank_command": ("bank", "bank_cmd_rad")}
SCHEMAS = {"als_radar_sample": "als::wire::RadarSample", "als_pitch_command": "als::wire::PitchCommand",
           "als_approach_plan": "als::wire::ApproachPlan", "als_tracker_status": "als::wire::TrackerStatus",
           "als_aircraft_truth": "als::wire::AircraftTruth", "als_aircraft_report": "als::wire::AircraftReport",
           "als_aircraft_air_data": "als::wire::AircraftAirData",
           "als_lateral_sample": "als::wire::LateralSample", "als_bank_command": "als::wire::BankCommand",
           "als_instance_disposed": "als.InstanceDisposed"}


def case_independent(rig):
    out = os.path.join(rig.tmp, "lockstep.mcap")
    tracker = rig.tracker()
    rec = rig.recorder(out)
    s = rig.sim("--scenario", "glide", "--aircraft", "2", "--duration", "20")
    # A short approach too, in both axes, so the aircraft's reports and the
    # lateral axis's samples and bank commands are recorded and decoded.
    s2 = rig.sim("--scenario", "approach", "--set", "approach.start_to_aim_m=2500", "--set", "sim.first_aircraft_id=10",
                 "--set", "approach.lateral=true", "--set", "montecarlo.lateral_offset_sigma_m=20")
    check(s2["aircraft"][0]["approach"]["touched_down"], "the approach lands")
    # A radar that drops samples: the recorder counts them by the numbering.
    s3 = rig.sim("--scenario", "glide", "--duration", "10", "--set", "sim.first_aircraft_id=20",
                 "--set", "faults.from_s=1.0", "--set", "faults.drop_probability=0.05",
                 "--set", "faults.burst_probability=0.01", "--set", "faults.burst_max_samples=5")
    time.sleep(1.5)  # the last commands and a status reach the recorder
    check(rig.stop(rec) == 0, "the recorder exits 0 on SIGTERM")
    rig.stop(tracker)
    stats = json.load(open(os.path.join(rig.tmp, "record-stats.json")))["topics"]
    f = s3["aircraft"][0]["faults"]
    dropped = f["dropped"] + f["burst_dropped"]
    check(dropped > 0 and stats["als_radar_sample"]["sequence_gaps"] == dropped,
          f"the radar samples the sim dropped are missing by the numbering ({dropped} dropped, "
          f"{stats['als_radar_sample']['sequence_gaps']} missing)")
    check(stats["als_pitch_command"]["sequence_gaps"] == 0, "no command missing by the numbering")
    ours, _ = rig.info(out)
    check(ours["complete"], "our reader: the recording is complete")
    counts = {c["topic"]: c["messages"] for c in ours["channels"]}
    # Each aircraft's last sample is written twice: as data, then with its
    # dispose (write_then_dispose), and the recorder keeps both writes.
    flown = s["aircraft"] + s2["aircraft"] + s3["aircraft"]
    sent = sum(a["radar_messages_sent"] for a in flown) + len(flown)
    check(counts["als_radar_sample"] == sent,
          f"every radar sample the sim sent is recorded ({sent} sent, {counts['als_radar_sample']} recorded)")
    check(counts["als_pitch_command"] >= sum(a["commands"] for a in flown),
          "every command the sim received is recorded")
    csvs = export(rig, out)
    meta = ours["metadata"]["als_recording"]
    check(meta["dds_domain"] == str(rig.domain) and meta["als_version"] and meta["host"] and meta["start_time"],
          f"the metadata names host, domain, start time and version ({meta})")
    for mode in ("indexed", "stream"):
        theirs = independent(rig, mode, out)
        check(theirs["complete"], f"{mode}: the independent reader reads the file to its end")
        check(theirs["messages"] == ours["messages"], f"{mode}: {theirs['messages']} messages, as ours")
        # Every channel with messages (the paper's plant has no air data).
        spoken = {t: s for t, s in SCHEMAS.items() if t != "als_aircraft_air_data"}
        check(set(theirs["channels"]) == set(spoken), f"{mode}: every channel found ({sorted(theirs['channels'])})")
        for topic, schema in spoken.items():
            got = theirs["channels"][topic]
            check(got["schema"] == schema and got["count"] == counts[topic],
                  f"{mode}: {topic}: schema {got['schema']}, {got['count']} messages")
        check(theirs["metadata"]["als_recording"] == meta, f"{mode}: the same metadata")
        # Decoded with the embedded IDL, the values are ours.
        for topic, (name, field) in TOPICS.items():
            for aid, a in theirs["channels"][topic]["aircraft"].items():
                rows = [r for r in csvs[name] if r["aircraft_id"] == aid]
                want = sum(float(r[field]) for r in rows)
                check(a["count"] == len(rows) and abs(a["sum"] - want) <= 1e-9 * max(1.0, abs(want)),
                      f"{mode}: {topic} aircraft {aid}: {a['count']} messages, Σ {field} {a['sum']:.9g} as ours")
    if mode == "indexed":
        check(theirs["chunk_indexes"] >= 1, "the chunks are indexed")


def case_kill9(rig):
    out = os.path.join(rig.tmp, "killed.mcap")
    tracker = rig.tracker()
    rec = rig.recorder(out, "--chunk-kb", "8")
    sim = subprocess.Popen([rig.exe("als-sim"), *rig.dds(), *rig.readers, "--mode", "realtime", "--scenario", "glide",
                            "--aircraft", "2", "--duration", "12"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(8.0)  # the recorder dies mid-flight, with chunks behind it and samples still coming
    rec.send_signal(signal.SIGKILL)
    rec.wait()
    sim.wait(timeout=60)
    rig.stop(tracker)
    ours, err = rig.info(out)
    check(not ours["complete"] and "truncated_at" in ours, f"our reader: incomplete, cut at {ours.get('truncated_at')}")
    check("incomplete recording" in err, f"... and says so ({err.strip()[-200:]})")
    radar = next(c["messages"] for c in ours["channels"] if c["topic"] == "als_radar_sample")
    check(ours["chunks"] >= 3 and radar >= 2 * 20 * 5,
          f"{ours['chunks']} complete chunks, {radar} radar samples (> 5 s of 2 aircraft at 20 Hz)")
    theirs = independent(rig, "stream", out)
    check(theirs["messages"] == ours["messages"],
          f"the independent reader finds the same {theirs['messages']} messages before the cut")
    fixed = os.path.join(rig.tmp, "recovered.mcap")
    r = rig.run("recover", out, fixed)
    check(r.returncode == 0, f"als-record recover ({r.stderr.strip()[-300:]})")
    whole, _ = rig.info(fixed)
    check(whole["complete"] and whole["messages"] == ours["messages"], "the recovered file is whole, every message kept")
    check(independent(rig, "indexed", fixed)["messages"] == ours["messages"], "and the independent reader indexes it")


def case_disk_full(rig):
    mnt = os.path.join(rig.tmp, "small")
    os.makedirs(mnt)
    out = os.path.join(mnt, "full.mcap")
    info = os.path.join(rig.tmp, "full-info.json")
    tracker = rig.tracker()
    # A 192 KiB file system of the recorder's own (a private mount namespace,
    # gone with it): the recorder runs there, then `als-record info` reads
    # what it left.
    shell = ["unshare", "-m", "--propagation", "private", "sh", "-c",
             f'mount -t tmpfs -o size=192k tmpfs "{mnt}" || exit 9; "$0" "$@"; rc=$?; '
             f'"$0" info "{out}" > "{info}" 2> "{info}.err"; echo "info exit $?" >> "{info}.err"; exit $rc']
    rec = rig.recorder(out, "--chunk-kb", "16", prefix=shell)
    sim = subprocess.Popen([rig.exe("als-sim"), *rig.dds(), *rig.readers, "--scenario", "glide", "--aircraft", "2",
                            "--duration", "300"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rc = rec.wait(timeout=180)
    sim.send_signal(signal.SIGINT)
    sim.wait(timeout=60)
    rig.stop(tracker)
    log = rig.log("record.log")
    check(rc == 1, f"the recorder exits 1 when the disk is full (rc {rc})")
    check("No space left on device" in log and "reads as a truncated recording" in log,
          "it names the reason and what the file keeps: " +
          next((l for l in log.splitlines() if "No space" in l), "")[-300:])
    err = open(info + ".err").read()
    check("info exit 0" in err, f"the file it left reads ({err.strip()[-300:]})")
    got = json.load(open(info))
    check(got["messages"] > 0 and got["chunks"] > 0,
          f"{got['messages']} messages in {got['chunks']} chunks, complete {got['complete']}")


def replay(rig, recording, name, *extra):
    report = os.path.join(rig.tmp, f"{name}.json")
    csv_path = os.path.join(rig.tmp, f"{name}.csv")
    r = subprocess.run([rig.exe("als-replay"), recording, "--domain", str(rig.domain), "--pki-dir",
                        f"{rig.build}/pki", "--report-json", report, "--commands-csv", csv_path, *extra],
                       capture_output=True, text=True, timeout=300)
    return r, (json.load(open(report)) if os.path.exists(report) else None), csv_path


def study_recording(rig, recording, name, gains, what):
    """als-study recording with --set gains; returns its report's and its commands' paths."""
    study_json, study_csv = os.path.join(rig.tmp, f"{name}.json"), os.path.join(rig.tmp, f"{name}.csv")
    st = subprocess.run([rig.exe("als-study"), "recording", recording, *[x for g in gains for x in ("--set", g)],
                         "--json", study_json, "--commands-csv", study_csv], capture_output=True, text=True,
                        timeout=120)
    check(st.returncode == 0, f"als-study recording {what} ({st.stderr.strip()[-300:]})")
    return study_json, study_csv


def record_lockstep(rig, out, *sim_args, tracker_args=()):
    tracker = rig.tracker(*tracker_args)
    rec = rig.recorder(out)
    rig.sim(*sim_args)
    time.sleep(1.5)
    check(rig.stop(rec) == 0, "the recorder exits 0")
    rig.stop(tracker)


def case_replay(rig):
    out = os.path.join(rig.tmp, "approach.mcap")
    record_lockstep(rig, out, "--scenario", "glide", "--aircraft", "2", "--duration", "20")
    tracker = rig.tracker()
    for attempt in ("a fresh tracker", "the same tracker again"):
        r, rep, _ = replay(rig, out, f"same-{attempt[4:8]}", "--require-identical")
        check(r.returncode == 0 and rep["identical"],
              f"replayed in lockstep into {attempt}: every command equal ({r.stderr.strip()[-400:]})")
        for a in rep["aircraft"]:
            c = a["comparison"]
            check(c["compared"] == a["recorded"]["commands"] > 400 and c["equal"] == c["compared"]
                  and c["max_abs_difference_rad"] == 0.0 and c["first_divergence"] is None,
                  f"aircraft {a['aircraft_id']}: {c['equal']} of {c['compared']} equal, bit for bit")
    rig.stop(tracker)
    # Other gains: what they would have commanded against the same feed.
    # Other gains: what they would have commanded against the same feed,
    # from a tracker of the replay's own.
    gains = ["controller.kp=0.3", "controller.kd_s=0.9"]
    r, rep, replay_csv = replay(rig, out, "gains", *[x for g in gains for x in ("--set", g)])
    check(r.returncode == 0 and not rep["identical"] and "started" in r.stderr,
          f"als-replay --set starts a tracker with other gains, runs and reports a difference ({r.stderr.strip()[-300:]})")
    bad, _, _ = replay(rig, out, "bad-key", "--set", "controller.no_such_gain=1", "--discovery-timeout", "20")
    check(bad.returncode == 1 and "exited with status 2" in bad.stderr,
          f"a setting the tracker refuses ends the replay at once ({bad.stderr.strip()[-200:]})")
    study_json, study_csv = study_recording(rig, out, "study", gains, "with the same gains")
    study = json.load(open(study_json))
    check(open(replay_csv).read() == open(study_csv).read(),
          "the replayed commands equal the offline re-run's, bit for bit (%.17g CSV)")
    for a, b in zip(rep["aircraft"], study["aircraft"]):
        ca, cb = a["comparison"], b["comparison"]
        check(ca["max_abs_difference_rad"] > 1e-3 and ca["first_divergence"]["seq"] <= 3,
              f"aircraft {a['aircraft_id']}: the difference shows from command {ca['first_divergence']['seq']}, "
              f"max |difference| {ca['max_abs_difference_rad']:.4f} rad")
        check(ca == cb and a["replayed"] == b["rerun"] and a["recorded"] == b["recorded"],
              f"aircraft {a['aircraft_id']}: the replay's report equals als-study's (pitch RMS "
              f"{a['replayed']['pitch_rms_rad']:.6f} rad, recorded {a['recorded']['pitch_rms_rad']:.6f})")
    check(study["metadata"]["dds_domain"] == str(rig.domain), "als-study shows the recording's metadata")
    for a in study["aircraft"]:
        # Every sample used but the last, which the radar wrote with its dispose.
        check(a["rerun_sample_fates"] == {"used": a["samples"] - 1},
              f"aircraft {a['aircraft_id']}: the re-run's sample fates ({a['rerun_sample_fates']}; the recorded "
              f"tracker's last status: {a.get('recorded_sample_fates')})")
    # The CSV export reads as the recording does.
    csv_dir = os.path.join(rig.tmp, "export")
    check(rig.run("export", "--csv", csv_dir, out).returncode == 0, "als-record export --csv")
    st = subprocess.run([rig.exe("als-study"), "recording", csv_dir, *[x for g in gains for x in ("--set", g)],
                         "--json", study_json + ".csv.json"], capture_output=True, text=True, timeout=120)
    check(st.returncode == 0, f"als-study recording reads the CSV export ({st.stderr.strip()[-300:]})")
    from_csv = json.load(open(study_json + ".csv.json"))
    for a, b in zip(study["aircraft"], from_csv["aircraft"]):
        check(a["comparison"] == b["comparison"] and a["rerun"] == b["rerun"] and a["recorded"] == b["recorded"],
              f"aircraft {a['aircraft_id']}: the same report from the CSV export as from the recording")


def case_replay_timed(rig):
    out = os.path.join(rig.tmp, "realtime.mcap")
    tracker = rig.tracker("--set", "timing.coast_enabled=true")
    rec = rig.recorder(out)
    # A radar outage in the middle, of a length drawn for this run (printed;
    # ALS_OUTAGE_S repeats one): the tracker coasts on its deadlines, and past
    # track.lost_after_s (1 s) goes lost and re-acquires after it. (Not within
    # a few periods of 1 s, where which of the two is a matter of one tick.)
    drawn = random.choice([random.uniform(0.3, 0.85), random.uniform(1.25, 2.5)])
    outage = float(os.environ.get("ALS_OUTAGE_S", f"{drawn:.2f}"))
    print(f"the radar outage: {outage:.2f} s (ALS_OUTAGE_S={outage:.2f} repeats it)", flush=True)
    rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "2", "--duration", "9",
            "--set", "faults.stop_at_s=4", "--set", f"faults.stop_for_s={outage}")
    time.sleep(1.5)
    rig.stop(rec)
    rig.stop(tracker)
    # Re-run offline with the deadline rules: the recorded times release the
    # coasting ticks where the live tracker's deadlines did.
    study_json, _ = study_recording(rig, out, "timed-study", ["timing.coast_enabled=true"], "of a real-time recording")
    for a in json.load(open(study_json))["aircraft"]:
        c, rec_states, run_states = a["comparison"], a["recorded"]["commands_by_state"], a["rerun"]["commands_by_state"]
        lost_then = outage > 1.0  # then a lost command a period at least, after 1 s of coasting
        check(rec_states["coasting"] > 0 and abs(run_states["coasting"] - rec_states["coasting"]) <= 2
              and (rec_states.get("lost", 0) >= 3 or not lost_then)
              and abs(run_states.get("lost", 0) - rec_states.get("lost", 0)) <= 2
              and c["compared"] >= 0.95 * a["recorded"]["commands"] and c["max_abs_difference_rad"] < 0.05,
              f"aircraft {a['aircraft_id']}: the offline re-run coasts through the outage as the tracker did "
              f"({run_states['coasting']} coasting commands, recorded {rec_states['coasting']}; lost "
              f"{run_states.get('lost', 0)}, recorded {rec_states.get('lost', 0)}); {c['compared']} of "
              f"{a['recorded']['commands']} commands compared, max |difference| {c['max_abs_difference_rad']:.3g} rad")
    tracker = rig.tracker("--set", "timing.coast_enabled=true")
    t0 = time.monotonic()
    r, rep, _ = replay(rig, out, "timed", "--speed", "1")
    elapsed = time.monotonic() - t0
    rig.stop(tracker)
    check(r.returncode == 0, f"als-replay --speed 1 ({r.stderr.strip()[-300:]})")
    check(elapsed >= 8.5, f"it took the recorded time ({elapsed:.1f} s for 9 s of flight)")
    # In real time a sample the replay's tracker finds late is coasted where
    # the recorded one was not (or the other way), and every command after
    # it differs a little: the claim is that each recorded command has its
    # replayed one, close to it.
    for a in rep["aircraft"]:
        c = a["comparison"]
        check(c["compared"] >= 0.95 * a["recorded"]["commands"] and c["max_abs_difference_rad"] < 0.05,
              f"aircraft {a['aircraft_id']}: {c['compared']} of {a['recorded']['commands']} commands replayed at the "
              f"recorded timing, {c['equal']} equal bit for bit, max |difference| {c['max_abs_difference_rad']:.3g} rad")


def case_rotate(rig):
    """Two recorders of one flight: a new file every 4 s, and every 40 kB."""
    tracker = rig.tracker("--set", "timing.coast_enabled=true")
    by_time = rig.recorder(os.path.join(rig.tmp, "day.mcap"), "--max-duration-s", "4")
    by_size = rig.recorder(os.path.join(rig.tmp, "disk.mcap"), "--max-size-mb", "0.04", "--chunk-kb", "8",
                           name="by-size")
    rig.readers = ["--set", "sim.radar_readers=3"]
    s = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "2", "--duration", "12")
    time.sleep(1.0)
    check(rig.stop(by_time) == 0 and rig.stop(by_size) == 0, "both recorders exit 0")
    rig.stop(tracker)
    sent = sum(a["radar_messages_sent"] for a in s["aircraft"]) + len(s["aircraft"])
    # The schemas alone (als.idl, once per type) take ~60 kB: at 40 kB a file
    # closes after its first chunk, about a second.
    for name, stem, least, most in (("record", "day-", 3, 4), ("by-size", "disk-", 6, 40)):
        files = json.load(open(os.path.join(rig.tmp, f"{name}-stats.json")))["files"]
        check(least <= len(files) <= most and all(os.path.basename(f).startswith(stem) for f in files),
              f"{name}: {len(files)} files: {[os.path.basename(f) for f in files]}")
        radar = 0
        for k, f in enumerate(files):
            info, _ = rig.info(f)
            check(info["complete"] and info["metadata"]["als_recording"]["file_index"] == str(k)
                  and len(info["channels"]) == len(SCHEMAS), f"{os.path.basename(f)}: whole, file {k}, every channel, "
                                                  f"{os.path.getsize(f) / 1e3:.1f} kB")
            radar += next(c["messages"] for c in info["channels"] if c["topic"] == "als_radar_sample")
        check(radar == sent, f"{name}: together they hold every radar sample ({radar} of {sent})")


def proc_cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def case_keep_up(rig):
    """256 aircraft from four simulators of 64 (the tracker tracks the first
    64 it sees, the sims fly on without the others' commands): the recorder
    takes every radar sample, truth and command of the domain."""
    out = os.path.join(rig.tmp, "fleet.mcap")
    # Write batching on, as deployed (deploy/config): without it the sims and
    # the tracker alone fill both cores of a 2-core machine at 256 aircraft.
    batch = ["--set", "dds.write_batch=true"]
    tracker = rig.tracker(*batch)
    rec = rig.recorder(out)
    cpu0 = proc_cpu_s(rec.pid)
    sims = []
    for k in range(4):
        summary = os.path.join(rig.tmp, f"sim{k}.json")
        sims.append((summary, subprocess.Popen(
            [rig.exe("als-sim"), *rig.dds(), *rig.readers, *batch, "--mode", "realtime", "--scenario", "glide", "--aircraft", "64",
             "--set", f"sim.first_aircraft_id={1 + 64 * k}", "--duration", "20", "--summary-json", summary],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)))
    for summary, p in sims:
        _, err = p.communicate(timeout=120)
        check(p.returncode == 0, f"als-sim exits 0 ({err.strip()[-200:]})")
    time.sleep(2.0)
    cpu1 = proc_cpu_s(rec.pid)
    check(rig.stop(rec) == 0, "the recorder exits 0")
    rig.stop(tracker)
    stats = json.load(open(os.path.join(rig.tmp, "record-stats.json")))
    aircraft = [a for summary, _ in sims for a in json.load(open(summary))["aircraft"]]
    check(len({a["aircraft_id"] for a in aircraft}) == 256, "256 aircraft flew")
    sent = sum(a["radar_messages_sent"] for a in aircraft) + len(aircraft)  # + the closing write of each
    radar = stats["topics"]["als_radar_sample"]
    check(radar["recorded"] == sent, f"every one of {sent} radar samples recorded ({radar['recorded']})")
    for topic, t in stats["topics"].items():
        check(t["dds_sample_lost"] == 0 and t["dds_sample_rejected"] == 0, f"{topic}: DDS lost and rejected none")
    for topic in ("als_radar_sample", "als_pitch_command"):
        gaps = stats["topics"][topic]["sequence_gaps"]
        check(gaps == 0, f"{topic}: none missing by the writers' numbering ({gaps})")
    total = sum(t["recorded"] + t["disposes"] for t in stats["topics"].values())
    ours, _ = rig.info(out)
    check(ours["complete"] and ours["messages"] == total, f"the file holds all {total} messages")
    print(f"recorder CPU: {cpu1 - cpu0:.2f} s for {total} messages, {1e6 * (cpu1 - cpu0) / total:.1f} us per message",
          flush=True)


FAULTS = ["--set", "faults.from_s=1.0", "--set", "faults.drop_probability=0.02", "--set", "faults.burst_probability=0.005",
          "--set", "faults.burst_max_samples=8", "--set", "faults.freeze_probability=0.003",
          "--set", "faults.freeze_samples=8", "--set", "faults.nonfinite_probability=0.01",
          "--set", "faults.outlier_probability=0.01", "--set", "faults.duplicate_probability=0.02",
          "--set", "faults.reorder_probability=0.02", "--set", "faults.delay_probability=0.01",
          "--set", "faults.stop_at_s=15", "--set", "faults.stop_for_s=1.5"]


def case_replay_faults(rig):
    # A lockstep flight of two aircraft with every radar fault on and an
    # outage longer than lost_after_s, replayed with other gains into a
    # tracker of the replay's own and re-run offline by als-study recording:
    # the two runs of the one core give the same commands, bit for bit, and
    # the same sample fates.
    out = os.path.join(rig.tmp, "faults.mcap")
    seed = os.environ.get("ALS_FAULT_SEED_BASE", str(int(time.time()) % 100000))
    print(f"fault seed {seed} (ALS_FAULT_SEED_BASE repeats it)")
    record_lockstep(rig, out, "--scenario", "turbulence", "--aircraft", "2", "--duration", "25", *FAULTS,
                    "--set", f"faults.seed={seed}")
    gains = ["controller.kp=0.3", "controller.kd_s=0.9"]
    # A refused sample may have no answer: the replay waits 0.1 s for one
    # (pacing only: lockstep commands do not depend on the wall clock).
    r, rep, replay_csv = replay(rig, out, "faults", "--answer-timeout", "0.1", *[x for g in gains for x in ("--set", g)])
    check(r.returncode == 0 and not rep["identical"], f"the faulted feed replays with other gains ({r.stderr.strip()[-300:]})")
    study_json, study_csv = study_recording(rig, out, "faults-study", gains, "re-runs it")
    got, want = open(study_csv).read().splitlines(), open(replay_csv).read().splitlines()
    first = next((k for k, (a, b) in enumerate(zip(got, want)) if a != b), None)
    check(got == want, f"the replay's {len(want) - 1} commands equal the re-run's, bit for bit "
                       f"(first difference at line {first}: {got[first] if first is not None else ''} / "
                       f"{want[first] if first is not None else ''})")
    study = json.load(open(study_json))
    for a in study["aircraft"]:
        fates = a["rerun_sample_fates"]
        rejected = sum(v for k, v in fates.items() if k not in ("used", "superseded"))
        check(rejected > 0 and sum(fates.values()) == a["samples"] - 1,
              f"aircraft {a['aircraft_id']}: every sample but the dispose accounted for ({fates})")


def case_airframe(rig, source):
    # The 747 with its inner loops (deploy/config/b747-approach.toml) flown in
    # lockstep, recorded, and replayed: into a tracker of the replay's own on
    # the same config every command comes back equal, and als-study recording
    # re-runs the feed offline with the same gains to the same commands.
    config = os.path.join(source, "deploy", "config", "b747-approach.toml")
    out = os.path.join(rig.tmp, "b747.mcap")
    record_lockstep(rig, out, "--config", config, "--scenario", "glide", "--aircraft", "2", "--duration", "30",
                    tracker_args=("--config", config))
    r, rep, replay_csv = replay(rig, out, "b747", "--tracker-config", config, "--require-identical")
    check(r.returncode == 0 and rep["identical"],
          f"the 747's recording replays into a tracker on its config: every command equal ({r.stderr.strip()[-400:]})")
    for a in rep["aircraft"]:
        c = a["comparison"]
        check(c["compared"] == a["recorded"]["commands"] > 400 and c["max_abs_difference_rad"] == 0.0,
              f"aircraft {a['aircraft_id']}: {c['equal']} of {c['compared']} equal")
        check(0.0 < a["recorded"]["pitch_rms_rad"] < 0.1745,
              f"aircraft {a['aircraft_id']}: the commands are a coupler's attitudes "
              f"(RMS {a['recorded']['pitch_rms_rad']:.4f} rad)")
    # Its air data is recorded beside the truth: the 747's airspeed and ground speed.
    csv_dir = os.path.join(rig.tmp, "csv-b747")
    r = rig.run("export", "--csv", csv_dir, out)
    check(r.returncode == 0, f"als-record export --csv ({r.stderr.strip()[-300:]})")
    air = list(csv.DictReader(open(os.path.join(csv_dir, "air_data.csv"))))
    ids = sorted({row["aircraft_id"] for row in air})
    speeds = [float(row["airspeed_m_s"]) for row in air]
    check(len(ids) == 2 and len(air) > 400 and all(55.0 < v < 80.0 for v in speeds) and
          all(55.0 < float(row["ground_speed_m_s"]) < 80.0 for row in air),
          f"the recording holds the 747s' air data: {len(air)} rows of aircraft {ids}, airspeed "
          f"{min(speeds, default=0):.2f}..{max(speeds, default=0):.2f} m/s")
    st = subprocess.run([rig.exe("als-study"), "recording", out, "--config", config, "--json", "-"],
                        capture_output=True, text=True, timeout=120)
    check(st.returncode == 0, f"als-study recording --config reads it ({st.stderr.strip()[-300:]})")
    study = json.loads(st.stdout)
    for a in study["aircraft"]:
        c = a["comparison"]
        check(c["max_abs_difference_rad"] == 0.0 and c["first_divergence"] is None,
              f"aircraft {a['aircraft_id']}: the offline re-run on the 747's gains equals the recording, bit for bit")


def case_previous(rig, source):
    # A pitch-only recording made by the recorder of before the lateral
    # axis's topics (two aircraft, the glide scenario, 5 s in lockstep).
    old = os.path.join(source, "tests", "record", "fixtures", "pitch-only-glide.mcap")
    info, _ = rig.info(old)
    topics = {c["topic"]: c["messages"] for c in info["channels"]}
    check(info["complete"] and topics.get("als_radar_sample") == 204 and "als_lateral_sample" not in topics,
          f"the old recording reads: {topics.get('als_radar_sample')} radar samples, no lateral channel")
    csv_dir = os.path.join(rig.tmp, "old-csv")
    r = rig.run("export", "--csv", csv_dir, old)
    check(r.returncode == 0, f"als-record export --csv reads it ({r.stderr.strip()[-300:]})")
    radar = list(csv.DictReader(open(os.path.join(csv_dir, "radar.csv"))))
    lateral = list(csv.DictReader(open(os.path.join(csv_dir, "lateral.csv"))))
    check(len(radar) == 204 and lateral == [], f"its export: {len(radar)} radar rows, {len(lateral)} lateral rows")
    st = subprocess.run([rig.exe("als-study"), "recording", old, "--json", "-"], capture_output=True, text=True,
                        timeout=120)
    check(st.returncode == 0, f"als-study recording re-runs it offline ({st.stderr.strip()[-300:]})")
    for a in json.loads(st.stdout)["aircraft"]:
        c = a["comparison"]
        check(c["compared"] > 90 and c["max_abs_difference_rad"] == 0.0,
              f"aircraft {a['aircraft_id']}: today's core re-runs the old feed to the recorded commands, bit for bit")
    tracker = rig.tracker()
    r, rep, _ = replay(rig, old, "old", "--require-identical")
    check(r.returncode == 0 and rep["identical"] and all(a["comparison"]["compared"] > 90 for a in rep["aircraft"]),
          f"replayed in lockstep into today's tracker: every command equal ({r.stderr.strip()[-400:]})")
    rig.stop(tracker)

    # Today's: a crosswind approach in both axes, recorded.
    out = os.path.join(rig.tmp, "lateral.mcap")
    record_lockstep(rig, out, "--scenario", "approach", "--aircraft", "2", "--set", "approach.lateral=true",
                    "--set", "montecarlo.crosswind_sigma_m_s=3", "--set", "montecarlo.lateral_offset_sigma_m=30")
    info, _ = rig.info(out)
    topics = {c["topic"]: c["messages"] for c in info["channels"]}
    check(topics["als_lateral_sample"] == topics["als_radar_sample"] > 1000 and
          topics["als_bank_command"] >= topics["als_lateral_sample"],
          f"the lateral approach's recording: {topics['als_lateral_sample']} lateral samples beside "
          f"{topics['als_radar_sample']} radar samples, {topics['als_bank_command']} bank commands")
    csv_dir = os.path.join(rig.tmp, "lateral-csv")
    check(rig.run("export", "--csv", csv_dir, out).returncode == 0, "als-record export --csv")
    lat = list(csv.DictReader(open(os.path.join(csv_dir, "lateral.csv"))))
    bank = list(csv.DictReader(open(os.path.join(csv_dir, "bank.csv"))))
    first = {row["aircraft_id"]: float(row["lateral_m"]) for row in reversed(lat)}
    check(len(first) == 2 and all(abs(v) > 0.0 for v in first.values()) and
          all(abs(float(b["bank_cmd_rad"])) <= 0.4364 for b in bank),
          f"lateral.csv holds each aircraft's lateral deviation (lock-on at {sorted(first.values())} m) and "
          f"bank.csv its bank commands, within 25 deg")
    # Offline, both axes re-run by the tracker's two cores: every pitch and
    # every bank command as recorded, from the file and from its export.
    for source, what in ((out, "the recording"), (csv_dir, "its CSV export")):
        st = subprocess.run([rig.exe("als-study"), "recording", source, "--json", "-"], capture_output=True, text=True,
                            timeout=120)
        check(st.returncode == 0, f"als-study recording re-runs {what} in both axes ({st.stderr.strip()[-300:]})")
        rep = json.loads(st.stdout)
        lat = rep.get("lateral", {"aircraft": []})
        check(rep["identical"] and lat.get("identical") and len(lat["aircraft"]) == 2 and
              all(a["comparison"]["compared"] > 1000 and a["comparison"]["max_abs_difference_rad"] == 0.0 and
                  a["rerun_sample_fates"] == {"used": a["samples"] - 1} for a in lat["aircraft"]),
              f"{what}: the bank commands re-run equal the recorded ones, bit for bit "
              f"({[(a['aircraft_id'], a['comparison']['equal'], a['comparison']['compared'], a['recorded']['bank_max_abs_rad']) for a in lat['aircraft']]})")
    # als-replay plays the pitch axis's feed: into a fresh tracker, every pitch command equal.
    tracker = rig.tracker()
    r, rep, _ = replay(rig, out, "lateral", "--require-identical")
    check(r.returncode == 0 and rep["identical"],
          f"the lateral approach's pitch axis replays with every command equal ({r.stderr.strip()[-300:]})")
    rig.stop(tracker)


def main():
    build, source, domain, case = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    cases = {"independent": case_independent, "kill9": case_kill9, "disk-full": case_disk_full,
             "keep-up": case_keep_up, "replay": case_replay, "replay-faults": case_replay_faults,
             "replay-timed": case_replay_timed,
             "rotate": case_rotate, "airframe": lambda rig: case_airframe(rig, source),
             "previous": lambda rig: case_previous(rig, source)}
    tmp = tempfile.mkdtemp(prefix=f"als-record-{case}-")
    rig = Rig(build, domain, tmp)
    try:
        cases[case](rig)
    except AssertionError as e:
        print("FAIL", e)
        for log in ("tracker.log", "record.log"):
            p = os.path.join(tmp, log)
            if os.path.exists(p):
                print(f"--- {log} ---\n" + open(p).read()[-3000:])
        sys.exit(1)
    finally:
        rig.cleanup()
    if not os.environ.get("ALS_KEEP_TMP"):
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
