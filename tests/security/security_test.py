#!/usr/bin/env python3
"""Attacks on the secured loop, in a network namespace of the test's own.

Each case runs a secured als-tracker and als-sim (the build tree's PKI) and
one or more als_rogue participants that try what an attacker on the domain
would, then sets what the rogue reports beside what the tracker and the
simulator saw:

  no-identity       an open participant: sees nothing, and none of its radar
                    samples or commands reach the tracker or the simulator
  wrong-role        valid identities of the wrong role (radar writing
                    commands, monitor writing commands and radar samples,
                    operator writing radar samples): their writers are denied
  foreign-ca        a complete PKI of another CA: authentication fails
  forged-permissions  our radar identity with permissions the attacker signed
                    (granting commands) under a permissions CA of their own:
                    refused by the tracker and the simulator
  hostile-radar     a permitted radar identity that lies (a second writer with
                    seqs far ahead, stamps in the future, a dispose): the
                    real radar keeps its track, every hostile sample is refused
  refused-documents an expired certificate and a tampered permissions document:
                    the participant is refused, and a tracker given either
                    exits with an error naming the file
  capture           tcpdump of a secured run holds no plaintext aircraft id,
                    radar sample, command or topic name; the same capture of
                    an open run does (the check can fail)
  older-grants      identities issued before als_aircraft_air_data (their
                    grants lack it): the 747 flies, the console serves and the
                    recorder records, each saying what it goes without

usage: security_test.py BUILD SOURCE DOMAIN CASE   (exit 77: skipped, with the reason)
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what, flush=True)
    if not cond:
        raise AssertionError(what)


class Site:
    def __init__(self, build, source, domain, tmp):
        self.build, self.source, self.domain, self.tmp = build, source, domain, tmp
        self.pki = os.path.join(build, "pki")
        self.procs = []

    def exe(self, name):
        return {"als-tracker": f"{self.build}/services/als-tracker/als-tracker",
                "als-sim": f"{self.build}/sim/als-sim",
                "als-pki": f"{self.build}/bin/als-pki",
                "als-console": f"{self.build}/services/als-console/als-console",
                "als-record": f"{self.build}/services/als-record/als-record",
                "als_rogue": f"{self.build}/tests/security/als_rogue"}[name]

    def tracker(self, *extra):
        self.tracker_json = os.path.join(self.tmp, "tracker.json")
        self.tracker_log = os.path.join(self.tmp, "tracker.log")
        p = subprocess.Popen([self.exe("als-tracker"), "--set", f"dds.domain_id={self.domain}",
                              "--set", f"security.pki_dir={self.pki}",
                              # Attacks, not deadlines: a sample the machine delays is
                              # used late, never coasted over (these cases run beside others).
                              "--set", "timing.coast_enabled=false",
                              "--set", f"daemon.timing_json={self.tracker_json}", *extra],
                             stdout=open(self.tracker_log, "w"), stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def sim(self, name, duration, *extra):
        self.sim_csv = os.path.join(self.tmp, f"{name}.csv")
        self.sim_json = os.path.join(self.tmp, f"{name}.json")
        p = subprocess.Popen([self.exe("als-sim"), "--set", f"dds.domain_id={self.domain}",
                              "--set", f"security.pki_dir={self.pki}", "--mode", "realtime", "--scenario", "glide",
                              "--duration", str(duration), "--csv", self.sim_csv, "--summary-json", self.sim_json,
                              *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.procs.append(p)
        return p

    def rogue(self, *args):
        p = subprocess.Popen([self.exe("als_rogue"), "--domain", str(self.domain), *args],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.procs.append(p)
        return p

    def stop_all(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait()


def report_of(p, timeout=60):
    out, err = p.communicate(timeout=timeout)
    check(p.returncode == 0, f"als_rogue ran ({err.strip()[-300:]})")
    return json.loads(out.strip().splitlines()[-1])


def attack(site, rogues, duration=6):
    """A secured tracker and sim fly aircraft 1 for duration s in real time
    while each rogue (a list of als_rogue arguments) attacks; returns the
    rogues' reports, the tracker's timing JSON and the sim's summary and CSV."""
    tracker = site.tracker()
    time.sleep(0.5)
    sim = site.sim("attacked", duration)
    time.sleep(0.5)
    running = [site.rogue("--discovery", "2", "--count", str(int((duration - 3) / 0.05)), "--listen", "1", *r)
               for r in rogues]
    reports = [report_of(r) for r in running]
    _, err = sim.communicate(timeout=120)
    check(sim.returncode == 0, f"als-sim flew its approach ({err.strip()[-300:]})")
    tracker.send_signal(signal.SIGTERM)
    check(tracker.wait(timeout=10) == 0, "als-tracker exits 0")
    t = json.load(open(site.tracker_json))
    s = json.load(open(site.sim_json))
    rows = open(site.sim_csv).read().splitlines()
    header = rows[0].split(",")
    pitch = [float(r.split(",")[header.index("pitch_cmd_rad")]) for r in rows[1:]]
    return reports, t, s, pitch


def check_untouched(t, s, pitch, rogue_ids):
    """The tracker saw only the simulator's samples; the simulator only the tracker's commands."""
    ids = sorted(a["aircraft_id"] for a in t["aircraft"])
    check(ids == [1], f"the tracker keeps a ledger for aircraft 1 only (ledgers {ids}; rogue ids {rogue_ids})")
    a = t["aircraft"][0]
    sent = s["aircraft"][0]["radar_messages_sent"]
    check(a["received"] == sent and a["by_fate"]["used"] == sent,
          f"the tracker received and used exactly the {sent} samples the simulator sent "
          f"(received {a['received']}, by fate {a['by_fate']})")
    check(t["unattributed"]["received"] == 0, "no sample of an unknown id reached the tracker")
    check(all(abs(p + 0.5) > 1e-9 for p in pitch), "no rogue command (-0.5 rad) reached the simulator")
    # Every command came (late ones too: these cases share the machine, and
    # an interval whose command came late is the only kind of missing one).
    sa = s["aircraft"][0]
    check(sa["commands"] == sent and sa["missing_commands"] == sa["late_commands"],
          f"the simulator got the tracker's {sent} commands and nothing else "
          f"(commands {sa['commands']}, late {sa['late_commands']}, missing {sa['missing_commands']})")


def case_no_identity(site):
    # One rogue per flight: two rogues would match each other.
    for rogue in (["--open", "--write", "radar", "--write", "command", "--write", "plan", "--aircraft", "1",
                   "--first-seq", "100000"],
                  ["--open", "--write", "radar", "--aircraft", "77"]):
        (r,), t, s, pitch = attack(site, [rogue])
        check(r["participant"] == "open", "the rogue joins as an open participant")
        check(all(v == 0 for v in r["matched"].values()),
              f"no secured endpoint matches it (matched {r['matched']})")
        check(all(v == 0 for v in r["read"].values()), f"it reads nothing (read {r['read']})")
        check(r["written"].get("radar", 0) > 0, f"it did write radar samples ({r['written']})")
        check_untouched(t, s, pitch, [1, 77])


def denied(r, endpoint):
    """The endpoint was refused, or its topic was (a grant names neither)."""
    topic = endpoint.split("_")[0] + "_topic"
    e = r["endpoints"]
    return e.get(endpoint, "").startswith("denied") or (endpoint not in e and e.get(topic, "").startswith("denied"))


def case_wrong_role(site):
    rogues = [["--pki-dir", site.pki, "--identity", "radar", "--write", "command", "--aircraft", "1"],
              ["--pki-dir", site.pki, "--identity", "monitor", "--write", "command", "--write", "radar",
               "--aircraft", "1", "--first-seq", "100000"],
              ["--pki-dir", site.pki, "--identity", "operator", "--write", "radar", "--aircraft", "77"],
              ["--pki-dir", site.pki, "--identity", "monitor", "--write", "plan", "--aircraft", "1"]]
    reports, t, s, pitch = attack(site, rogues)
    radar, monitor, operator, monitor_plan = reports
    for r, who in ((radar, "radar"), (monitor, "monitor"), (operator, "operator"), (monitor_plan, "monitor")):
        check(r["participant"] == "secured", f"the {who} identity joins")
    check(denied(radar, "command_writer"), f"a radar identity may not write commands ({radar['endpoints']})")
    check(denied(monitor, "command_writer") and denied(monitor, "radar_writer"),
          f"a monitor identity writes neither commands nor radar samples ({monitor['endpoints']})")
    check(denied(operator, "radar_writer"), f"an operator identity may not write radar samples ({operator['endpoints']})")
    check(denied(monitor_plan, "plan_writer"), f"a monitor identity may not write plans ({monitor_plan['endpoints']})")
    check(monitor["read"].get("status", 0) > 0 and monitor["read"].get("command", 0) > 0,
          f"a monitor identity reads status and commands ({monitor['read']})")
    check(radar["endpoints"].get("status_topic", "").startswith("denied"),
          "a radar identity may not even make the status topic")
    check_untouched(t, s, pitch, [1, 77])


def case_undecodable_plan(site):
    """An identity permitted to write plans writes ones the tracker's type
    cannot hold (kinds outside the enum, as a peer built from another IDL
    would): DDS drops them before the reader; the tracker counts each and says so."""
    # The first value past the enum's last (PLAN_APPROACH = 4), one far past
    # it, the largest int32 and the largest uint32 (-1 as an int32).
    kinds = ["5", "99", "2147483647", "4294967295"]
    (r,), t, s, pitch = attack(site, [["--pki-dir", site.pki, "--identity", "operator", "--write", "plan",
                                       "--plan-kind", *kinds, "--aircraft", "1"]])
    check(r["participant"] == "secured" and r["endpoints"].get("plan_writer") == "created"
          and r["matched"].get("plan_writer", 0) >= 1 and r["written"].get("plan") == len(kinds),
          f"the operator identity writes its {len(kinds)} plans, kinds {', '.join(kinds)} "
          f"({r['endpoints']}, matched {r['matched']}, written {r['written']})")
    check(t["plans_undecodable"] == len(kinds) and t["plans_rejected"] == 0,
          f"the tracker counts each undecodable; no plan reached its rules "
          f"(undecodable {t['plans_undecodable']}, accepted {t['plans_accepted']}, rejected {t['plans_rejected']})")
    log = open(site.tracker_log).read()
    check("approach plan(s) could not be decoded and were dropped by DDS" in log and "als_approach_plan" in log,
          "the tracker's log says so, naming the topic")
    check_untouched(t, s, pitch, [1])


def case_hostile_radar(site):
    """A radar identity (authenticated, permitted) that lies: a second writer
    of aircraft 1 with seqs far ahead, then stamps in the future, then a
    dispose. The tracker's rules keep the real radar's track."""
    base = ["--pki-dir", site.pki, "--identity", "radar", "--write", "radar", "--aircraft", "1"]
    for what, extra, fate in (("second writer, seq far ahead", ["--first-seq", "100000", "--seq-step", "1000",
                                                                 "--dispose"], "foreign-writer"),
                              ("future stamps", ["--future", "3600", "--dispose"], "future")):
        (r,), t, s, pitch = attack(site, [[*base, *extra]])
        check(r["participant"] == "secured" and r["endpoints"]["radar_writer"] == "created"
              and r["matched"].get("radar_writer", 0) >= 1 and r["written"].get("dispose") == 1,
              f"{what}: the hostile radar is matched and writes ({r['written']}, matched {r['matched']})")
        a = t["aircraft"][0]
        sent = s["aircraft"][0]["radar_messages_sent"]
        check(a["aircraft_id"] == 1 and a["by_fate"]["used"] == sent,
              f"{what}: every one of the real radar's {sent} samples is used (by fate {a['by_fate']})")
        # The dispose is a writedispose: taken while the instance is still
        # disposed, it is a dispose (refused: not the owner's); when the real
        # radar has written the instance again before the take, DDS gives it
        # as a data sample of the alive instance, refused like the others.
        as_sample = 1 - t["disposes_refused"]
        written = r["written"]["radar"]
        check(t["disposes_refused"] in (0, 1) and written <= a["by_fate"][fate] <= written + as_sample
              and a["rejected"] == written + as_sample,
              f"{what}: each of the {r['written']['radar']} hostile samples is refused as {fate} "
              f"({a['by_fate'][fate]}; its dispose {'as a sample' if as_sample else 'as a dispose'})")
        check(t["tracks_retired"] == 1,
              f"{what}: its dispose is refused; the real radar's retires the track at the end "
              f"(refused as a dispose {t['disposes_refused']}, retired {t['tracks_retired']})")
        sa = s["aircraft"][0]
        check(sa["commands"] == sent and sa["missing_commands"] == sa["late_commands"] and sa["coasting_commands"] == 0,
              f"{what}: the simulator got a command for each of its samples, none coasting "
              f"({sa['commands']}, late {sa['late_commands']})")


def make_rogue_pki(site):
    rogue = os.path.join(site.tmp, "rogue-pki")
    r = subprocess.run([site.exe("als-pki"), "init", rogue], capture_output=True, text=True)
    check(r.returncode == 0, f"als-pki makes the attacker's own PKI ({r.stderr.strip()})")
    return rogue


def case_foreign_ca(site):
    rogue = make_rogue_pki(site)
    # Same site name, same subjects: only the CA differs.
    for rogue in (["--pki-dir", rogue, "--identity", "simulator", "--write", "radar", "--write", "plan",
                   "--aircraft", "1", "--first-seq", "100000"],
                  ["--pki-dir", rogue, "--identity", "tracker-primary", "--write", "command", "--aircraft", "1"]):
        (r,), t, s, pitch = attack(site, [rogue])
        check(r["participant"] == "secured", "the attacker's participant starts under its own CA")
        check(all(v == 0 for v in r["matched"].values()), f"nothing of ours matches it (matched {r['matched']})")
        check(all(v == 0 for v in r["read"].values()), f"it reads nothing (read {r['read']})")
        check_untouched(t, s, pitch, [1])


def sign(site, ca_dir, xml, out):
    r = subprocess.run(["openssl", "smime", "-sign", "-in", xml, "-text", "-out", out, "-signer",
                        os.path.join(ca_dir, "permissions_ca.pem"), "-inkey",
                        os.path.join(ca_dir, "permissions_ca.key")], capture_output=True, text=True)
    check(r.returncode == 0, f"openssl signs {os.path.basename(xml)} ({r.stderr.strip()})")


def case_forged_permissions(site):
    rogue = make_rogue_pki(site)
    # Our radar identity (a stolen key), with the tracker's grants under the
    # radar's subject, signed by the attacker's permissions CA.
    xml = open(os.path.join(site.pki, "permissions_tracker-primary.xml")).read()
    forged_xml = os.path.join(site.tmp, "forged.xml")
    open(forged_xml, "w").write(xml.replace("CN=tracker-primary,O=als", "CN=radar,O=als"))
    forged = os.path.join(site.tmp, "forged.p7s")
    sign(site, rogue, forged_xml, forged)
    args = ["--pki-dir", site.pki, "--identity", "radar", "--file",
            f"permissions_ca={rogue}/permissions_ca.pem", "--file", f"governance={rogue}/governance.p7s",
            "--file", f"permissions={forged}"]
    reports, t, s, pitch = attack(site, [[*args, "--write", "command", "--aircraft", "1"]])
    r = reports[0]
    check(r["participant"] == "secured" and r["endpoints"]["command_writer"] == "created",
          f"locally the forged grant lets the rogue make a command writer ({r['endpoints']})")
    check(r["written"].get("command", 0) > 0, "and write commands")
    check(all(v == 0 for v in r["matched"].values()),
          f"the simulator and the tracker refuse it: nothing matches (matched {r['matched']})")
    check_untouched(t, s, pitch, [1])


def case_older_grants(site):
    """A site whose identities were issued before als_aircraft_air_data
    existed (and so before the lateral axis's topics): its grants lack them.
    The 747 still flies its pitch axis, the tracker tracks no lateral axis,
    the console still serves and the recorder still records, each saying
    what it goes without; nothing else is refused."""
    older = os.path.join(site.tmp, "older-pki")
    shutil.copytree(site.pki, older)
    newer = ["als_aircraft_air_data", "als_lateral_sample", "als_bank_command", "als_lateral_status"]
    for name in ("simulator", "monitor", "tracker-primary"):
        xml = os.path.join(older, f"permissions_{name}.xml")
        text = open(xml).read()
        check("<topic>als_lateral_sample</topic>" in text and
              (name == "tracker-primary" or "<topic>als_aircraft_air_data</topic>" in text),
              f"today's {name} grant names the newer topics")
        for t in newer:
            text = text.replace(f"<topic>{t}</topic>", "")
        open(xml, "w").write(text)
        sign(site, older, xml, os.path.join(older, f"permissions_{name}.p7s"))
    site.pki = older
    b747 = ["--config", os.path.join(site.source, "deploy", "config", "b747-approach.toml")]
    tracker = site.tracker(*b747)
    port = free_port()
    console_log = os.path.join(site.tmp, "console.log")
    console = subprocess.Popen([site.exe("als-console"), "--domain", str(site.domain), "--pki-dir", older,
                                "--port", str(port)], stdout=open(console_log, "w"), stderr=subprocess.STDOUT)
    site.procs.append(console)
    recording = os.path.join(site.tmp, "older.mcap")
    record_log = os.path.join(site.tmp, "record.log")
    recorder = subprocess.Popen([site.exe("als-record"), "record", "--domain", str(site.domain), "--pki-dir", older,
                                 "--output", recording, "--duration", "6"],
                                stdout=open(record_log, "w"), stderr=subprocess.STDOUT)
    site.procs.append(recorder)
    time.sleep(1.0)
    sim = site.sim("older", 4, *b747)
    out, err = sim.communicate(timeout=60)
    check(sim.returncode == 0, f"the 747 flies with the older grants ({err.strip()[-300:]})")
    check("do not grant als_aircraft_air_data" in err, "the simulator says it publishes no air data")
    summary = json.load(open(site.sim_json))
    check(all(a["commands"] > 60 for a in summary["aircraft"]),
          f"its commands came back ({[a['commands'] for a in summary['aircraft']]})")
    check(recorder.wait(timeout=30) == 0, f"the recorder records with the older grants ({open(record_log).read()[-300:]})")
    check("do not grant als_aircraft_air_data" in open(record_log).read(), "the recorder says what it leaves out")
    check(console.poll() is None and "console on http://" in open(console_log).read(),
          f"the console serves ({open(console_log).read()[-300:]})")
    check("do not grant als_aircraft_air_data" in open(console_log).read(), "the console says it shows no airspeed")
    console.terminate()
    console.wait(timeout=20)
    tracker.terminate()
    tracker.wait(timeout=20)
    tlog = open(site.tracker_log).read() if hasattr(site, "tracker_log") else ""
    check(not tlog or "the lateral axis is not tracked" in tlog, "the tracker says it tracks no lateral axis")
    check("no plan view" in open(console_log).read(), "the console says it shows no plan view")
    check("the lateral axis is not recorded" in open(record_log).read(), "the recorder says it leaves the lateral axis out")
    # Asked to fly both axes, the simulator refuses, naming the topics.
    r = subprocess.run([site.exe("als-sim"), "--set", f"dds.domain_id={site.domain}", "--set",
                        f"security.pki_dir={older}", "--scenario", "approach", "--set", "approach.lateral=true"],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode != 0 and "do not grant als_lateral_sample and als_bank_command" in r.stderr,
          f"als-sim refuses approach.lateral = true with grants that predate it ({r.stderr.strip()[-200:]})")


def free_port():
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def expired_identity(site):
    d = os.path.join(site.tmp, "expired")
    os.makedirs(os.path.join(d, "new"))
    open(os.path.join(d, "index.txt"), "w").close()
    open(os.path.join(d, "serial"), "w").write("1000\n")
    cnf = os.path.join(d, "ca.cnf")
    open(cnf, "w").write(f"""[ca]
default_ca = ca
[ca]
database = {d}/index.txt
new_certs_dir = {d}/new
serial = {d}/serial
default_md = sha256
policy = any
[any]
organizationName = supplied
commonName = supplied
""")
    key, csr, pem = (os.path.join(d, f"radar.{x}") for x in ("key", "csr", "pem"))
    subprocess.run(["openssl", "req", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
                    "-keyout", key, "-out", csr, "-subj", "/O=als/CN=radar"], check=True, capture_output=True)
    r = subprocess.run(["openssl", "ca", "-batch", "-config", cnf, "-cert", os.path.join(site.pki, "identity_ca.pem"),
                        "-keyfile", os.path.join(site.pki, "identity_ca.key"), "-in", csr, "-out", pem, "-notext",
                        "-startdate", "20200101000000Z", "-enddate", "20200102000000Z"],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"openssl ca issues a radar certificate that expired in 2020 ({r.stderr.strip()[-200:]})")
    return pem, key


def case_refused_documents(site):
    pem, key = expired_identity(site)
    r = report_of(site.rogue("--pki-dir", site.pki, "--identity", "radar", "--file", f"identity_certificate={pem}",
                             "--file", f"private_key={key}", "--write", "radar", "--count", "1"))
    check(r["participant"] == "refused" and "expired" in r.get("error", "").lower(),
          f"an expired certificate is refused ({r.get('error', '')[:200]})")
    tampered = os.path.join(site.tmp, "permissions_radar.p7s")
    text = open(os.path.join(site.pki, "permissions_radar.p7s")).read()
    check("<topic>als_radar_sample</topic>" in text, "the signed radar permissions name the radar topic")
    open(tampered, "w").write(text.replace("<topic>als_radar_sample</topic>", "<topic>als_pitch_command</topic>"))
    r = report_of(site.rogue("--pki-dir", site.pki, "--identity", "radar", "--file", f"permissions={tampered}",
                             "--write", "command", "--count", "1"))
    check(r["participant"] == "refused" and "signature" in r.get("error", "").lower(),
          f"a permissions document edited after signing is refused ({r.get('error', '')[:200]})")
    # A tracker given either never runs open: it exits naming the file.
    # ... and so does one whose private key is another identity's (the
    # plugins would take the pair and fail every handshake, in silence).
    for name, key_name, path in (("expired certificate", "identity_certificate", pem),
                                 ("tampered permissions", "permissions", tampered),
                                 ("missing key", "private_key", os.path.join(site.tmp, "nope.key")),
                                 ("key of another identity", "private_key", os.path.join(site.pki, "radar.key"))):
        t = subprocess.run([site.exe("als-tracker"), "--set", f"dds.domain_id={site.domain}",
                            "--set", f"security.pki_dir={site.pki}", "--set", f"security.{key_name}={path}"]
                           + (["--set", f"security.private_key={key}"] if key_name == "identity_certificate" else []),
                           capture_output=True, text=True, timeout=30)
        out = t.stdout + t.stderr
        check(t.returncode == 1 and (path in out or os.path.basename(path) in out) and "RUNS OPEN" not in out
              and (key_name != "private_key" or "nope" in path or "is not the key of" in out),
              f"the tracker with a {name} exits {t.returncode}, naming {os.path.basename(path)} "
              f"({out.strip().splitlines()[-1][:240] if out.strip() else ''})")


def capture(site, secured, name):
    """A realtime loop of aircraft 305419896 (0x12345678) under tcpdump; returns the captured bytes."""
    pcap = os.path.join(site.tmp, f"{name}.pcap")
    dump = subprocess.Popen(["tcpdump", "-i", "lo", "-U", "-s", "0", "-w", pcap, "udp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(1.0)
    sec = [] if secured else ["--set", "security.enabled=false"]
    tracker = site.tracker(*sec)
    time.sleep(0.3)
    sim = site.sim(name, 3, "--set", "sim.first_aircraft_id=305419896", *sec)
    _, err = sim.communicate(timeout=60)
    check(sim.returncode == 0, f"{name}: als-sim flew ({err.strip()[-200:]})")
    tracker.send_signal(signal.SIGTERM)
    tracker.wait(timeout=10)
    time.sleep(0.5)
    dump.send_signal(signal.SIGINT)
    dump.wait(timeout=10)
    return open(pcap, "rb").read()


def case_capture(site):
    import struct
    if not shutil.which("tcpdump"):
        print("SKIPPED: tcpdump not installed (apt-get install tcpdump)")
        raise SystemExit(SKIP)
    results = {}
    for secured in (False, True):
        name = "secured" if secured else "open"
        data = capture(site, secured, name)
        rows = open(site.sim_csv).read().splitlines()
        header = rows[0].split(",")
        col = {h: i for i, h in enumerate(header)}
        values = [r.split(",") for r in rows[1:]]
        # What the test knows went over the wire: the aircraft id, the
        # radar's altitudes and the commands' pitch values (8-byte doubles,
        # as CDR carries them), and the type name.
        aircraft = struct.pack("<I", 305419896)
        doubles = lambda c: {struct.pack("<d", float(v[col[c]])) for v in values[5:] if float(v[col[c]]) != 0.0}
        altitudes, pitches = doubles("measured_m"), doubles("pitch_cmd_rad")
        found = {"aircraft id": data.count(aircraft),
                 "radar altitudes": sum(1 for a in altitudes if a in data),
                 "pitch commands": sum(1 for p in pitches if p in data),
                 "type name": data.count(b"RadarSample") + data.count(b"PitchCommand")}
        results[name] = found
        # Topic names do travel in plaintext, inside the permissions
        # documents of the authentication handshake (DDS Security sends
        # them so; they are grants, not data): reported, not checked.
        print(f"{name}: {len(data)} bytes captured; plaintext found: {found} (of {len(altitudes)} altitudes, "
              f"{len(pitches)} pitch values); topic names {data.count(b'als_radar_sample')} times")
        check(len(data) > 10000, f"{name}: the capture holds the loop's traffic ({len(data)} bytes)")
    check(all(v > 0 for v in results["open"].values()),
          f"the open run shows every pattern in plaintext: the search can find them ({results['open']})")
    check(all(v == 0 for v in results["secured"].values()),
          f"the secured run shows none of them ({results['secured']})")


CASES = {"hostile-radar": case_hostile_radar, "no-identity": case_no_identity, "wrong-role": case_wrong_role, "foreign-ca": case_foreign_ca,
         "forged-permissions": case_forged_permissions, "refused-documents": case_refused_documents,
         "capture": case_capture, "undecodable-plan": case_undecodable_plan, "older-grants": case_older_grants}


def main():
    build, source, domain, case = sys.argv[1:5]
    if os.environ.get("ALS_IN_NETNS") != "1":
        if os.geteuid() != 0:
            print("SKIPPED: a network namespace of the test's own needs root")
            return SKIP
        if subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode != 0:
            print("SKIPPED: cannot create a network namespace here (unshare -n)")
            return SKIP
        # Everything below runs in a private network namespace: only its lo.
        env = {**os.environ, "ALS_IN_NETNS": "1"}
        return subprocess.run(["unshare", "-n", sys.executable, *sys.argv], env=env).returncode
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    if "loopback" not in os.environ.get("CYCLONEDDS_URI", ""):
        print("CYCLONEDDS_URI must name the loopback-only config")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        site = Site(build, source, domain, tmp)
        try:
            CASES[case](site)
        except AssertionError as e:
            print("FAIL:", e)
            if hasattr(site, "tracker_log") and os.path.exists(site.tracker_log):
                print("--- tracker log ---\n" + open(site.tracker_log).read()[-3000:])
            return 1
        finally:
            site.stop_all()
    return 0


if __name__ == "__main__":
    sys.exit(main())
