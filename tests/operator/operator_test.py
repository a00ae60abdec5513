#!/usr/bin/env python3
"""The operator's seat with the real clients: Prometheus, headless Chromium,
the Foxglove reference client, als-plan, and hostile HTTP clients.

usage: operator_test.py BUILD_DIR SOURCE_DIR DOMAIN_ID CASE
cases:
  prometheus    a real Prometheus scrapes tracker and sim every second; PromQL
                over its HTTP API returns the sample counts of the tracker's exit line
  browser       headless Chromium (selenium) shows each aircraft (the 747), its state,
                its airspeed and a rising point count; silencing the radar raises
                the lost alarm
  browser-approach  a carrier approach with radar outliers: the table and the glide-path
                chart show the radar's range falling; one alarm banner per aircraft
                and kind, with its count
  foxglove      @foxglove/ws-protocol's client (npm) gets every channel, each with
                a JSON schema, and messages on each (the 747's air data too; the
                radar silenced mid-way: an alarm)
  plan          als-plan changes aircraft 1's reference mid-flight; the tracker
                applies it and the sim's aircraft follows
  plan-sequence docs/operator.md's step, hold, ramp and glide on a gliding aircraft:
                no outlier, no coasting tick (but on a sample the sim sent late);
                the sim judges the plan in force
  abuse         malformed HTTP, oversized headers, a one-byte-a-second client and a
                connection flood against the tracker and the console: refused,
                counted, nothing stalls, and the loop's commands stay on time
  console-load  64 aircraft at 20 Hz through the console with a client that never
                reads: every sample reaches the console, the stalled client's frames
                are dropped (counted), a live client keeps receiving

CYCLONEDDS_URI must name a loopback-only config (ctest sets it).
"""
import json
import math
import os
import re
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import npm_client  # noqa: E402
from as_deployed import REALTIME  # noqa: E402


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        raise SystemExit(1)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def http_get(url, timeout=5.0):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.status, r.read().decode()


def wait_for(predicate, timeout_s, what, every=0.1):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            value = predicate()
        except Exception as e:  # noqa: BLE001
            # The page redraws its table every half second: an element found
            # just before is gone when it is read. Read it again.
            if type(e).__name__ != "StaleElementReferenceException":
                raise
            value = None
        if value:
            return value
        time.sleep(every)
    check(False, f"{what} within {timeout_s} s")


def metric(text, name, labels=None):
    """The value of one sample of a /metrics text."""
    for line in text.splitlines():
        if line.startswith("#"):
            continue
        m = re.match(r'^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{[^}]*\})? (\S+)$', line)
        if not m or m.group(1) != name:
            continue
        got = dict(re.findall(r'(\w+)="([^"]*)"', m.group(2) or ""))
        if labels is None or all(got.get(k) == v for k, v in labels.items()):
            return float(m.group(3))
    return None


class Rig:
    """Tracker, sim and console on one domain, secured with the build's PKI."""

    def __init__(self, build, source, domain, tmp):
        self.build, self.source, self.domain, self.tmp = build, source, domain, tmp
        self.procs = []

    def exe(self, name):
        # ALS_TEST_PEER_PROGRAMS: these from ALS_TEST_PEER_BUILD (the TSan run's simulator and als-plan).
        path = {"als-tracker": "services/als-tracker/als-tracker", "als-sim": "sim/als-sim",
                "als-console": "services/als-console/als-console", "als-plan": "services/als-plan/als-plan"}[name]
        peers = [p for p in os.environ.get("ALS_TEST_PEER_PROGRAMS", "").split(",") if p]
        return os.path.join(os.environ["ALS_TEST_PEER_BUILD"] if name in peers else self.build, path)

    def dds(self):
        return ["--set", f"dds.domain_id={self.domain}", "--set", f"security.pki_dir={self.build}/pki"]

    def cli_dds(self):
        return ["--domain", str(self.domain), "--pki-dir", f"{self.build}/pki"]

    def spawn(self, name, args, log):
        f = open(os.path.join(self.tmp, log), "w")
        p = subprocess.Popen(args, stdout=f, stderr=subprocess.STDOUT)
        p.log_path = f.name
        self.procs.append(p)
        return p

    def log(self, p):
        return open(p.log_path).read()

    def tracker(self, port, *extra):
        p = self.spawn("als-tracker", [self.exe("als-tracker"), *self.dds(), "--set", "http.enabled=true",
                                       "--set", f"http.port={port}", "--set", "daemon.status_period_s=0.5",
                                       *extra], "tracker.log")
        wait_for(lambda: "running on DDS domain" in self.log(p), 60, "the tracker runs")
        return p

    def console(self, port, *extra):
        p = self.spawn("als-console", [self.exe("als-console"), *self.cli_dds(), "--port", str(port), *extra],
                       "console.log")
        wait_for(lambda: "console on http://" in self.log(p), 60, "the console serves")
        return p

    def sim(self, *args, log="sim.log"):
        return self.spawn("als-sim", [self.exe("als-sim"), *self.dds(), *args], log)

    def stop(self, p, sig=signal.SIGTERM, timeout=20):
        if p.poll() is None:
            p.send_signal(sig)
        rc = p.wait(timeout=timeout)
        return rc, self.log(p)

    def close(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait()


def exit_counts(log):
    m = re.search(r"samples received (\d+) = used (\d+) \+ superseded (\d+) \+ rejected (\d+)", log)
    check(m is not None, "the tracker's exit line counts its samples")
    return [int(x) for x in m.groups()]


def case_prometheus(rig):
    prom = shutil.which("prometheus")
    check(prom is not None, "Debian's prometheus is installed (quickstart.sh test installs it)")
    tport, sport, pport = free_port(), free_port(), free_port()
    tracker = rig.tracker(tport)
    config = os.path.join(rig.tmp, "prometheus.yml")
    with open(config, "w") as f:
        f.write(f"""global:
  scrape_interval: 1s
  scrape_timeout: 900ms
scrape_configs:
  - job_name: als-tracker
    static_configs: [{{targets: ["127.0.0.1:{tport}"]}}]
  - job_name: als-sim
    static_configs: [{{targets: ["127.0.0.1:{sport}"]}}]
""")
    server = rig.spawn("prometheus", [prom, f"--config.file={config}", f"--storage.tsdb.path={rig.tmp}/tsdb",
                                      f"--web.listen-address=127.0.0.1:{pport}"], "prometheus.log")
    api = f"http://127.0.0.1:{pport}/api/v1"
    wait_for(lambda: _up(api), 60, "Prometheus answers its API")

    def query(q):
        _, body = http_get(f"{api}/query?query={urllib.parse.quote(q)}")
        r = json.loads(body)["data"]["result"]
        return {json.dumps(x["metric"], sort_keys=True): float(x["value"][1]) for x in r}

    sim = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "2", "--duration", "12",
                  "--set", "http.enabled=true", "--set", f"http.port={sport}")
    # While the sim flies, Prometheus scrapes its round trips.
    wait_for(lambda: query('als_sim_round_trip_seconds_count{job="als-sim"}') and
             list(query('als_sim_round_trip_seconds_count{job="als-sim"}').values())[0] > 20, 40,
             "Prometheus scrapes the sim's round-trip histogram")
    check(sim.wait(timeout=60) == 0, "als-sim flies 12 s and exits 0")
    # The counts stop moving once the sim is done; Prometheus must see the final ones.
    last = {}

    def settled():
        got = query('als_samples_received_total{job="als-tracker"}')
        value = list(got.values())[0] if got else None
        stable = value is not None and value == last.get("v") and value > 0
        last["v"] = value
        return stable
    wait_for(settled, 30, "the scraped sample count settles", every=2.5)
    received = query('als_samples_received_total')
    used = query('als_samples_used_total')
    superseded = query('als_samples_superseded_total')
    rejected = query('sum(als_samples_rejected_total)')
    per_aircraft = query('sum(als_aircraft_samples_received_total)')
    buckets = query('als_tick_compute_seconds_count')
    stages = query('als_loop_stage_seconds_count')
    rc, log = rig.stop(tracker)
    check(rc == 0, "the tracker exits 0")
    want = exit_counts(log)
    got = [int(list(d.values())[0]) for d in (received, used, superseded, rejected)]
    print(f"exit line {want}, PromQL {got}")
    check(got == want, f"PromQL's received/used/superseded/rejected equal the exit line ({got} == {want})")
    check(int(list(per_aircraft.values())[0]) == want[0], "the per-aircraft counts sum to the total")
    check(int(list(buckets.values())[0]) > 0, "the tick compute histogram was scraped")
    check(len(stages) == 4 and all(v > 0 for v in stages.values()),
          f"the loop's four stage histograms were scraped, each with wakes in it ({stages})")
    rig.stop(server)


def _up(api):
    try:
        return http_get(f"{api}/status/buildinfo", timeout=1)[0] == 200
    except OSError:
        return False


def chromium(rig):
    """Debian's headless Chromium under selenium (python3-selenium)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    opts = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1800",
              f"--user-data-dir={rig.tmp}/chromium"):
        opts.add_argument(a)
    opts.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def case_browser(rig):
    # The 747 (deploy/config/b747-approach.toml) on the glide: its airspeed
    # in the table as well.
    from selenium.webdriver.common.by import By
    tport, cport = free_port(), free_port()
    b747 = ["--config", os.path.join(rig.source, "deploy", "config", "b747-approach.toml")]
    rig.tracker(tport, *b747, "--set", "track.lost_after_s=1.0")
    rig.console(cport)
    sim = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "2", "--duration", "600", *b747)
    driver = chromium(rig)
    try:
        driver.get(f"http://127.0.0.1:{cport}/")
        for k in (1, 2):
            wait_for(lambda: driver.find_elements(By.ID, f"aircraft-{k}"), 30, f"the page shows aircraft {k}")
            wait_for(lambda: driver.find_element(By.ID, f"aircraft-{k}").get_attribute("data-state") == "tracking",
                     30, f"aircraft {k} shows tracking")
        points = lambda: int(driver.find_element(By.ID, "aircraft-1").get_attribute("data-points") or 0)
        first = wait_for(points, 20, "aircraft 1's plot has points")
        time.sleep(2.0)
        second = points()
        check(second > first, f"aircraft 1's point count rises ({first} -> {second})")
        rows = driver.find_elements(By.CSS_SELECTOR, "#overview tbody tr")
        check(len(rows) == 2, f"the table lists both aircraft ({len(rows)} rows)")
        # The airspeed column: the air data's, rendered and read in one script.
        head, cell, airspeed = driver.execute_script(
            "render(); const r = document.querySelector('#overview tbody tr[data-aircraft-id=\"1\"]');"
            " return [document.querySelector('#overview thead th:nth-child(9)').textContent,"
            " r.querySelector('td:nth-child(9)').textContent, aircraft.get(1).air?.airspeed_m_s];")
        check(head == "airspeed [m/s]" and airspeed is not None and abs(float(cell) - airspeed) <= 0.05
              and 60.0 < airspeed < 75.0,
              f"the table shows the 747's airspeed, about its trim's 67.4 m/s ({head}: {cell}, air data {airspeed})")
        shot = os.environ.get("ALS_CONSOLE_SCREENSHOT", os.path.join(rig.tmp, "console.png"))
        driver.save_screenshot(shot)
        print(f"screenshot: {shot}")
        # The radar falls silent (the sim killed: no dispose): coasting, then lost.
        sim.kill()
        sim.wait()
        wait_for(lambda: driver.find_elements(By.CSS_SELECTOR, '#alarms .alarm[data-kind="lost"][data-aircraft-id="1"]'),
                 30, "the lost alarm for aircraft 1 stands out")
        card = driver.find_element(By.ID, "aircraft-1")
        wait_for(lambda: card.get_attribute("data-alarm") == "true" and card.get_attribute("data-state") == "lost",
                 5, "aircraft 1's card shows the alarm and the lost state")
        alarm = driver.find_element(By.CSS_SELECTOR, '#alarms .alarm[data-kind="lost"]')
        color = alarm.value_of_css_property("background-color")
        check("198, 40, 40" in color, f"the lost alarm is drawn in red ({color})")
        wait_for(lambda: driver.find_element(By.CSS_SELECTOR, "#overview tbody tr").get_attribute("data-state") == "lost",
                 5, "the table puts a lost aircraft first")
        driver.save_screenshot(shot.replace(".png", "-alarm.png"))
    finally:
        driver.quit()


def case_browser_approach(rig):
    # A carrier approach in real time with 2 % radar outliers, in both axes
    # (lock-on 30 m off the course, a crosswind): the table's range and the
    # glide-path chart show the radar's range falling, the plan view the
    # lateral deviation closing to the centreline, and the rejections of one
    # aircraft are one banner with a count, not one each.
    from selenium.webdriver.common.by import By
    tport, cport = free_port(), free_port()
    profile = ["--set", "approach.profile=carrier"]
    rig.tracker(tport, *profile)
    rig.console(cport)
    rig.sim("--mode", "realtime", "--scenario", "approach", "--aircraft", "2", *profile,
            "--set", "faults.outlier_probability=0.02", "--set", "faults.from_s=1.0",
            "--set", "approach.lateral=true", "--set", "montecarlo.lateral_offset_sigma_m=30",
            "--set", "montecarlo.crosswind_sigma_m_s=4", "--seed", "3")
    driver = chromium(rig)
    # Found and read in one script: the table is redrawn every half second.
    range_cell = lambda: driver.execute_script(
        "const c = document.querySelector('#overview tbody tr[data-aircraft-id=\"1\"] td:nth-child(8)');"
        " return c ? c.textContent : '';")
    try:
        driver.get(f"http://127.0.0.1:{cport}/")
        wait_for(lambda: driver.find_elements(By.CSS_SELECTOR, '#overview tbody tr[data-aircraft-id="1"]'), 30,
                 "the table lists aircraft 1")
        wait_for(lambda: range_cell() not in ("", "–"), 20, "aircraft 1's range is shown")
        first = float(range_cell())
        time.sleep(12.0)
        later = float(range_cell())
        check(500 < later < first < 10000 and first - later > 12 * 40,
              f"the table's range falls across the approach ({first:.0f} m -> {later:.0f} m in 12 s)")
        xs = driver.execute_script("return aircraft.get(1).plots.glide.data[0];")
        alt = driver.execute_script("return aircraft.get(1).plots.glide.data[1];")
        check(len(xs) > 100 and xs == sorted(xs) and xs[-1] - xs[0] > 12 * 40 and abs(xs[0] - later) < 200,
              f"the glide-path chart's x is the radar's range: {len(xs)} points over {xs[0]:.0f}..{xs[-1]:.0f} m")
        check(all(a is None or 0 < a < 400 for a in alt), "against the aircraft's altitude")
        # The pitch column: the last command's, in degrees (rendered and read in one script).
        head, cell, rad = driver.execute_script(
            "render(); const r = document.querySelector('#overview tbody tr[data-aircraft-id=\"1\"]');"
            " return [document.querySelector('#overview thead th:nth-child(7)').textContent,"
            " r.querySelector('td:nth-child(7)').textContent, aircraft.get(1).lastCommand.pitch_cmd_rad];")
        check(head == "pitch [deg]" and abs(float(cell) - math.degrees(rad)) <= 0.005 and rad != 0.0,
              f"the table's pitch is the last command in degrees ({head}: {cell}, command {rad:.5f} rad)")
        # The lateral columns: the last lateral sample and bank command (in degrees).
        head, cell, y, bhead, bcell, bank = driver.execute_script(
            "render(); const r = document.querySelector('#overview tbody tr[data-aircraft-id=\"1\"]');"
            " const h = document.querySelectorAll('#overview thead th');"
            " return [h[15].textContent, r.querySelector('td:nth-child(16)').textContent, aircraft.get(1).lastLateral,"
            " h[16].textContent, r.querySelector('td:nth-child(17)').textContent,"
            " aircraft.get(1).lastBank.bank_cmd_rad];")
        check(head == "lateral [m]" and y is not None and abs(float(cell) - y) <= 0.005,
              f"the table's lateral deviation is the last lateral sample's ({head}: {cell}, sample {y})")
        check(bhead == "bank [deg]" and abs(float(bcell) - math.degrees(bank)) <= 0.005 and abs(bank) < 0.4364,
              f"the table's bank is the last bank command in degrees, inside 25 ({bhead}: {bcell}, {bank:.5f} rad)")
        px = driver.execute_script("return aircraft.get(1).plots.plan.data[0];")
        py = driver.execute_script("return aircraft.get(1).plots.plan.data[1];")
        pb = driver.execute_script("return aircraft.get(1).plots.plan.data[2];")
        check(len(px) > 100 and px == sorted(px) and px[-1] - px[0] > 12 * 40 and abs(px[0] - later) < 200,
              f"the plan view's x is the radar's range: {len(px)} points over {px[0]:.0f}..{px[-1]:.0f} m")
        far, near = py[-1], py[0]
        check(all(v is not None and abs(v) < 200 for v in py) and abs(near) < abs(far) and
              all(b is not None and abs(b) < 25.01 for b in pb),
              f"against the lateral deviation, closing from {far:.1f} m to {near:.1f} m, and the bank "
              f"({min(pb):.1f}..{max(pb):.1f} deg)")
        airspeed = driver.execute_script(
            "return document.querySelector('#overview tbody tr[data-aircraft-id=\"1\"] td:nth-child(9)').textContent;")
        check(airspeed == "–", f"the paper's plant has no airspeed: its cell says so ({airspeed!r})")
        banners = driver.execute_script(
            "return [...document.querySelectorAll('#alarms .alarm')].map(d => [d.dataset.aircraftId, d.dataset.kind,"
            " +d.dataset.count, d.dataset.level, d.textContent]);")
        keys = [(b[0], b[1]) for b in banners]
        check(len(keys) == len(set(keys)), f"one banner per aircraft and kind ({keys})")
        rejected = [b for b in banners if b[1] == "rejected"]
        check(rejected and max(b[2] for b in rejected) >= 2,
              f"the rejections are counted in their banner ({[(b[0], b[2], b[3]) for b in rejected]})")
        print("banners:", [b[4] for b in banners])
    finally:
        driver.quit()


def node_client(rig, port, seconds):
    """The Foxglove reference client, installed from npm into the build tree."""
    npm_dir = npm_client.npm_dir(rig.build, "operator-test", HERE, "foxglove_client.mjs",
                                 os.path.join("@foxglove", "ws-protocol"), check)
    return subprocess.Popen(["node", os.path.join(npm_dir, "foxglove_client.mjs"), f"ws://127.0.0.1:{port}/",
                             str(seconds)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=npm_dir)


def case_foxglove(rig):
    # The 747: every channel speaks, its air data too.
    tport, cport = free_port(), free_port()
    b747 = ["--config", os.path.join(rig.source, "deploy", "config", "b747-approach.toml")]
    rig.tracker(tport, *b747)
    rig.console(cport)
    sim = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "2", "--duration", "600", *b747)
    time.sleep(2.0)
    client = node_client(rig, cport, 15)
    # Once the client has streamed a while (3 s of radar; a loaded machine or
    # TSan starts node slowly), the radar falls silent (the sim killed): the
    # alarm channel speaks too.
    wait_for(lambda: metric(http_get(f"http://127.0.0.1:{cport}/metrics")[1], "als_console_clients") == 1 and
             metric(http_get(f"http://127.0.0.1:{cport}/metrics")[1], "als_console_frames_sent_total") >= 200,
             60, "the client connects and receives 200 frames")
    time.sleep(1.0)
    sim.kill()
    sim.wait()
    out, err = client.communicate(timeout=120)
    check(client.returncode == 0, f"the Foxglove client runs ({err.strip()[-300:]})")
    d = json.loads(out)
    print(json.dumps({t: c["messages"] for t, c in d["channels"].items()}))
    check(d["serverInfo"] and d["serverInfo"]["name"].startswith("als-console"), "serverInfo names als-console")
    want = ["als_radar_sample", "als_pitch_command", "als_approach_plan", "als_tracker_status", "als_aircraft_truth",
            "als_console_alarm", "als_aircraft_air_data"]
    lateral = ["als_lateral_sample", "als_bank_command"]
    check(sorted(d["channels"]) == sorted(want + lateral), f"every channel is advertised ({sorted(d['channels'])})")
    check(all(d["channels"][t]["messages"] == 0 for t in lateral),
          "a glide in the pitch axis alone: the lateral axis's channels stay silent")
    for t, c in d["channels"].items():
        check(c["encoding"] == "json" and c["schemaEncoding"] == "jsonschema" and c["schemaValid"],
              f"{t}: JSON encoding with a JSON schema")
    for t in want:
        check(d["channels"][t]["messages"] > 0, f"{t}: messages received ({d['channels'][t]['messages']})")
    check(d["channels"]["als_console_alarm"]["first"]["kind"] in ("coasting", "lost"),
          f"the alarm says the track coasts ({d['channels']['als_console_alarm']['first']})")
    radar = d["channels"]["als_radar_sample"]
    check(radar["messages"] >= 2 * 20 * 2, f"the radar channel streams at 20 Hz per aircraft ({radar['messages']})")
    check(set(radar["first"]) >= {"aircraft_id", "seq", "altitude_m", "range_m"}, "a radar message has its fields")
    check(not d["errors"], f"no protocol errors ({d['errors']})")


def case_plan(rig):
    tport = free_port()
    tracker = rig.tracker(tport)
    summary = os.path.join(rig.tmp, "plan.json")
    sim = rig.sim("--mode", "realtime", "--scenario", "turbulence", "--aircraft", "1", "--duration", "25",
                  "--set", "sim.turbulence=off", "--summary-json", summary)
    time.sleep(4.0)
    r = subprocess.run([rig.exe("als-plan"), *rig.cli_dds(), "--aircraft", "1", "step", "--height", "20"],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"als-plan applies a step of 20 m ({r.stderr.strip()[-300:]})")
    applied = json.loads(r.stdout)
    start = applied["plan"]["start_m"]
    print(f"applied after {applied['after_s']:.2f} s: revision {applied['plan']['revision']}, from {start:.2f} m")
    check(applied["applied"] and applied["plan"]["revision"] >= 2, "the tracker reports the new revision in force")
    check(sim.wait(timeout=60) == 0, "the sim flies on to its end")
    s = json.load(open(summary))["aircraft"][0]
    # The sim judges the aircraft against the plan in force: the tracker's,
    # which als-plan changed, not its scenario's.
    alt = s["final_altitude_m"]
    print(f"final altitude {alt:.2f} m; the reference in force {s['final_reference_m']:.2f} m, the plan's {start + 20:.2f} m")
    check(abs(alt - (start + 20.0)) < 2.5 and abs(s["final_reference_m"] - (start + 20.0)) < 1e-6,
          "the sim's aircraft follows the new reference, and its summary names it")
    rig.stop(tracker)
    bad = subprocess.run([rig.exe("als-plan"), *rig.cli_dds(), "--aircraft", "1", "--timeout", "2", "--from", "100",
                          "ramp", "--rate", "-3"], capture_output=True, text=True, timeout=60)
    check(bad.returncode == 1 and "did not apply revision" in bad.stderr,
          f"with no tracker to apply it, als-plan exits 1 and says so ({bad.stderr.strip()[-200:]})")


def operator_md_sequence(source):
    """The plans of docs/operator.md's als-plan block, as it writes them (the
    docs test runs every other block; this one needs a gliding aircraft)."""
    text = open(os.path.join(source, "docs", "operator.md")).read()
    block = next(b for b in re.findall(r"^```sh\n(.*?)^```", text, re.S | re.M) if "als-plan --aircraft 1 step" in b)
    return [line.split("#")[0].split()[3:] for line in block.splitlines() if line.startswith("als-plan --aircraft 1 ")]


def case_plan_sequence(rig):
    # docs/operator.md's sequence on a gliding aircraft, in real time: a
    # step, a hold, a ramp and a glide, each applied mid-flight. A plan moves
    # the reference, not the aircraft: no genuine sample is refused as an
    # outlier and the track never coasts (the paper's unbounded command: the
    # hardest case, the aircraft climbing tens of m/s to the hold).
    # The loop as deployed (SCHED_FIFO 80 and mlockall, tests/as_deployed.py, as in
    # case_abuse): the claim is about plan changes, and a sample a loaded
    # machine delays past its deadline is coasted over, rightly.
    tport = free_port()
    fifo = REALTIME
    tracker = rig.tracker(tport, "--set", f"daemon.timing_json={rig.tmp}/tracker.json", *fifo)
    summary = os.path.join(rig.tmp, "sequence.json")
    sim = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "1", "--duration", "30",
                  "--summary-json", summary, *fifo)
    time.sleep(4.0)
    sequence = operator_md_sequence(rig.source)
    check([p[0] for p in sequence] == ["step", "hold", "ramp", "glide"],
          f"docs/operator.md's als-plan block: a step, a hold, a ramp and a glide ({sequence})")
    for plan in sequence:
        r = subprocess.run([rig.exe("als-plan"), *rig.cli_dds(), "--aircraft", "1", *plan],
                           capture_output=True, text=True, timeout=60)
        check(r.returncode == 0, f"als-plan {' '.join(plan)} is applied ({r.stderr.strip()[-200:]})")
        time.sleep(4.0)
    check(sim.wait(timeout=90) == 0, "the sim flies on to its end")
    rc, _ = rig.stop(tracker)
    check(rc == 0, "the tracker exits 0")
    timing = json.load(open(os.path.join(rig.tmp, "tracker.json")))
    a = timing["aircraft"][0]
    # A plan that broke the track would show as a genuine sample refused (an
    # outlier) and the track coasting on it. A sample that reaches the
    # tracker after its deadline (the sim sent it late, or a loaded machine
    # delayed its delivery) is coasted over, as it must be, and then taken
    # as superseded: that is the radar's lateness, not the plan's doing.
    refused = sum(n for fate, n in a["by_fate"].items() if fate not in ("used", "superseded"))
    deadline = timing["deadline_misses"]
    late = json.load(open(summary))["sim_overruns"]
    check(refused == 0 and a["coasted_ticks"] == deadline and a["by_fate"]["superseded"] >= a["coasted_ticks"]
          and a["lost_ticks"] == 0 and a["balanced"],
          f"no sample refused, no coasting tick but on a deadline its sample missed, never lost ({refused} refused, "
          f"{a['by_fate']['outlier']} outliers; {a['coasted_ticks']} coasted, {deadline} on a deadline, "
          f"{a['by_fate']['superseded']} samples after their deadline; {late} sent late by the sim)")
    s = json.load(open(summary))["aircraft"][0]
    coasted = s["commands_by_state"]["coasting"]
    check(coasted <= deadline and s["commands_by_state"]["lost"] == 0 and (coasted > 0 or s["left_tracking"] is False),
          f"the aircraft's commands say tracking throughout (coasting {coasted}, only over a missed deadline)")
    print(f"final altitude {s['final_altitude_m']:.1f} m, the reference in force {s['final_reference_m']:.1f} m")


def raw(port, data, read=True, timeout=5.0):
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(data)
        if not read:
            return b""
        chunks = []
        try:
            while True:
                c = s.recv(65536)
                if not c:
                    break
                chunks.append(c)
        except socket.timeout:
            pass
        return b"".join(chunks)


def abuse(port, name, request_timeout_s):
    def status_of(reply):
        m = re.match(rb"HTTP/1\.1 (\d{3})", reply)
        return int(m.group(1)) if m else None
    check(status_of(raw(port, b"GARBAGE \x01\x02 nonsense\r\n\r\n")) == 400, f"{name}: malformed request: 400")
    big = b"GET /metrics HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 20000 + b"\r\n\r\n"
    check(status_of(raw(port, big)) == 431, f"{name}: a 20 kB header: 431")
    check(status_of(raw(port, b"POST /metrics HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n")) == 413,
          f"{name}: a 100 kB body: 413")
    # One byte a second: cut off at the request timeout.
    with socket.create_connection(("127.0.0.1", port)) as s:
        t0 = time.monotonic()
        closed = False
        for b in b"GET /metrics HTTP/1.1\r\nHost: slow\r\n":
            try:
                s.sendall(bytes([b]))
                s.settimeout(1.0)
                if s.recv(1) == b"":
                    closed = True
                    break
            except socket.timeout:
                continue
            except OSError:
                closed = True
                break
        elapsed = time.monotonic() - t0
    check(closed and elapsed < request_timeout_s + 3, f"{name}: a one-byte-a-second client is cut off ({elapsed:.1f} s)")
    # A flood: more connections than the cap, all held open.
    flood = []
    for _ in range(200):
        try:
            flood.append(socket.create_connection(("127.0.0.1", port), timeout=2))
        except OSError:
            break
    # Hold the flood open until the server has closed the ones beyond the cap
    # (or the request timeout the held ones): closing at once would let the
    # server find them all already ended in its backlog, and refuse none.
    closed, deadline = set(), time.monotonic() + request_timeout_s + 5
    while len(closed) < len(flood) - 64 and time.monotonic() < deadline:
        readable, _, _ = select.select([s for s in flood if s not in closed], [], [], 0.2)
        for s in readable:
            try:
                if s.recv(1) == b"":
                    closed.add(s)
            except OSError:
                closed.add(s)
    for s in flood:
        s.close()
    time.sleep(0.5)
    status, text = http_get(f"http://127.0.0.1:{port}/metrics")
    check(status == 200, f"{name}: /metrics answers after the flood of {len(flood)} connections")
    accepted = metric(text, "als_http_connections_total", {"result": "accepted"})
    refused = metric(text, "als_http_connections_total", {"result": "refused"})
    bad = metric(text, "als_http_bad_requests_total")
    timeouts = metric(text, "als_http_timeouts_total")
    # The cap is 64: of the flood held open, the connections beyond it were
    # closed at once (those still in the kernel's backlog when the flood
    # ended are accepted afterwards, so the split depends on timing).
    check(refused >= 1 and accepted + refused >= len(flood) and bad >= 3 and timeouts >= 1,
          f"{name}: refusals counted (accepted {accepted:.0f}, refused {refused:.0f}, bad {bad:.0f}, "
          f"timeouts {timeouts:.0f})")


def case_abuse(rig):
    tport, cport = free_port(), free_port()
    # The loop as deployed (deploy/config: SCHED_FIFO 80 for the tracker's
    # and the sim's real-time threads; the endpoints' thread leaves it): the
    # claim is that the attacks do not reach the loop, not that a 2-core
    # machine shared with other work never delays a thread. Without the
    # privilege both programs warn and run as before.
    fifo = REALTIME
    tracker = rig.tracker(tport, "--set", "http.request_timeout_s=2", "--set", "http.max_connections=64", *fifo)
    rig.console(cport, "--request-timeout", "2", "--max-connections", "64")
    summary = os.path.join(rig.tmp, "abuse.json")
    # A witness of the guest standing still (bench/stall_witness.py, its own
    # process at SCHED_FIFO 90 on every CPU): a late command where the whole
    # machine stopped is the host's, not the attack's.
    witness = subprocess.Popen([sys.executable, os.path.join(rig.source, "bench", "stall_witness.py"), "33"],
                               stdout=subprocess.PIPE, text=True)
    sim = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", "2", "--duration", "30",
                  "--summary-json", summary, *fifo)
    time.sleep(2.0)
    abuse(tport, "tracker", 2.0)
    abuse(cport, "console", 2.0)
    check(http_get(f"http://127.0.0.1:{tport}/healthz")[0] == 200, "the tracker is healthy after it all")
    check(sim.poll() is None, "the sim still flies when both attacks are over")
    check(sim.wait(timeout=90) == 0, "the sim flies its 30 s")
    s = json.load(open(summary))
    seen = json.loads(witness.communicate(timeout=60)[0])
    # Moments the guest stood still (a stall seen on both CPUs is one).
    moments = sorted({round(x["start"], 1) for x in seen["stalls"]}) if seen["privileged"] else []
    print(f"the witness saw {len(seen['stalls'])} stall(s) of 20 ms or more "
          f"({', '.join(str(x['length_ms']) + ' ms' for x in seen['stalls']) or 'none'})", flush=True)
    for a in s["aircraft"]:
        off = a["late_commands"] + a["missing_commands"] + a["coasting_commands"]
        check(off == 0 or (moments and off <= 3 * len(moments)),
              f"aircraft {a['aircraft_id']}: every command on time while the endpoints were attacked, but where "
              f"the witness saw the machine stop (late {a['late_commands']}, missing {a['missing_commands']}, "
              f"coasting {a['coasting_commands']}; {len(moments)} stall(s) witnessed)")
    rc, log = rig.stop(tracker)
    check(rc == 0 and " 0 overruns" in log, "the tracker had no overrun and exits 0")


def ws_handshake(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    s.sendall(b"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
              b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
              b"Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n")
    reply = s.recv(4096)
    check(reply.startswith(b"HTTP/1.1 101"), "the console upgrades a WebSocket")
    return s


def ws_send_text(s, text):
    payload = text.encode()
    mask = os.urandom(4)
    header = bytes([0x81])
    n = len(payload)
    header += bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + n.to_bytes(2, "big")
    s.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))


def case_console_load(rig):
    tport, cport = free_port(), free_port()
    rig.tracker(tport)
    console = rig.console(cport, "--client-queue", "256")
    # A client that subscribes to everything and then never reads.
    stalled = ws_handshake(cport)
    stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    subs = [{"id": k, "channelId": k} for k in range(1, 7)]
    ws_send_text(stalled, json.dumps({"op": "subscribe", "subscriptions": subs}))
    summary = os.path.join(rig.tmp, "load.json")
    n_aircraft, duration = 64, 15
    # The sim starts once its radar writer has matched both readers, the
    # tracker's and the console's: every sample is the console's to take.
    sim = rig.sim("--mode", "realtime", "--scenario", "glide", "--aircraft", str(n_aircraft), "--duration",
                  str(duration), "--summary-json", summary, "--set", "sim.radar_readers=2")
    time.sleep(3.0)
    live = node_client(rig, cport, 5)
    out, err = live.communicate(timeout=120)
    check(live.returncode == 0, f"a live Foxglove client runs beside the stalled one ({err.strip()[-200:]})")
    got = json.loads(out)["channels"]["als_radar_sample"]["messages"]
    check(got >= n_aircraft * 20 * 5 * 0.9,
          f"the live client receives the radar of {n_aircraft} aircraft at 20 Hz ({got} in 5 s)")
    check(sim.wait(timeout=120) == 0, "the sim flies its 64 aircraft")
    s = json.load(open(summary))
    sent = sum(a["radar_messages_sent"] for a in s["aircraft"])
    late = sum(a["late_commands"] for a in s["aircraft"])
    time.sleep(1.0)
    _, text = http_get(f"http://127.0.0.1:{cport}/metrics")
    received = metric(text, "als_console_samples_received_total", {"channel": "radar"})
    dropped = metric(text, "als_console_frames_dropped_total")
    print(f"sim sent {sent} radar samples, console received {received:.0f}, frames dropped {dropped:.0f}, late {late}")
    # The sim ends each track with a writedispose, which carries the key: one more per aircraft.
    check(received == sent + n_aircraft,
          f"the console takes every radar sample the sim sent, and each aircraft's retirement "
          f"({received:.0f} = {sent} + {n_aircraft})")
    check(dropped > 0, "the stalled client's frames are dropped, counted")
    check(http_get(f"http://127.0.0.1:{cport}/healthz")[0] == 200, "the console answers with the stalled client on")
    stalled.close()
    rc, log = rig.stop(console)
    check(rc == 0 and "stopped:" in log, "the console stops on SIGTERM with its counts")


def main():
    build, source, domain, case = sys.argv[1:5]
    if case.startswith("browser"):
        try:
            import selenium  # noqa: F401
        except ImportError:
            # Debian's python3-selenium lives with Debian's python3, which
            # another python3 earlier on PATH (pyenv, a venv) does not see.
            debian = "/usr/bin/python3"
            check(sys.executable != debian and os.path.exists(debian),
                  "python3-selenium is installed (quickstart.sh test installs it)")
            os.execv(debian, [debian, *sys.argv])
    cases = {"prometheus": case_prometheus, "browser": case_browser, "browser-approach": case_browser_approach,
             "foxglove": case_foxglove, "plan": case_plan, "plan-sequence": case_plan_sequence,
             "abuse": case_abuse, "console-load": case_console_load}
    with tempfile.TemporaryDirectory(prefix=f"als-operator-{case}-") as tmp:
        rig = Rig(build, source, domain, tmp)
        try:
            cases[case](rig)
        except SystemExit:
            for p in rig.procs:
                print(f"--- {os.path.basename(p.log_path)} ---\n" + rig.log(p)[-2500:])
            raise
        finally:
            rig.close()
    print(f"PASS {case}")


if __name__ == "__main__":
    main()
