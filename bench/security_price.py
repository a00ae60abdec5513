#!/usr/bin/env python3
"""The price of DDS Security, measured: the loop secured against open, in one run.

For each of open and secured (the build tree's PKI), on loopback:
  - round trip at the loop's own rate: als-sim --mode realtime (20 Hz)
    against als-tracker, DURATION_S seconds;
  - round trip back to back: als-sim --mode lockstep, LOCKSTEP_SAMPLES samples;
  - discovery to the first command: wall time of an als-sim run of one
    sample against a running tracker (process start, participant, discovery,
    the authentication handshake, one answered sample), median of REPEATS;
  - CPU per sample: the tracker's and the sim's user + system CPU time
    (getrusage of each process) over the samples of the run.
And Cyclone's own ddsperf ping/pong (20 Hz and back to back), open and
secured (the monitor's certificate with a grant for ddsperf's topics, signed
by the build PKI's permissions CA). ddsperf prints half the round trip; the
table shows it doubled, as a round trip.

usage: bench/security_price.py [BUILD] [DURATION_S] [LOCKSTEP_SAMPLES] [REPEATS]
       (defaults: build/release 30 20000 5)
"""
import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def wait_rusage(p):
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    return ru.ru_utime + ru.ru_stime


class Bench:
    def __init__(self, build, tmp):
        self.build, self.tmp = build, tmp
        self.pki = os.path.join(build, "pki")
        self.tracker_exe = f"{build}/services/als-tracker/als-tracker"
        self.sim_exe = f"{build}/sim/als-sim"

    def sec(self, secured):
        return ["--set", f"security.pki_dir={self.pki}"] if secured else ["--set", "security.enabled=false"]

    def tracker(self, domain, secured):
        return subprocess.Popen([self.tracker_exe, "--set", f"dds.domain_id={domain}", *self.sec(secured),
                                 "--set", "timing.coast_margin_s=0.045"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def stop(self, tracker):
        tracker.send_signal(signal.SIGTERM)
        return wait_rusage(tracker)

    def sim(self, domain, secured, *args):
        summary = os.path.join(self.tmp, f"sim-{domain}.json")
        p = subprocess.Popen([self.sim_exe, "--set", f"dds.domain_id={domain}", *self.sec(secured),
                              "--summary-json", summary, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        cpu = wait_rusage(p)
        err = p.stderr.read().decode()
        if p.returncode != 0:
            raise RuntimeError(f"als-sim {' '.join(args)} exited {p.returncode}: {err[-300:]}")
        return json.load(open(summary)), cpu

    def loop(self, domain, secured, *args):
        t = self.tracker(domain, secured)
        time.sleep(1.0)
        s, sim_cpu = self.sim(domain, secured, *args)
        tracker_cpu = self.stop(t)
        a = s["aircraft"][0]
        n = a["radar_messages_sent"]
        return {"p50_us": a["round_trip"]["p50_ns"] / 1e3, "p99_us": a["round_trip"]["p99_ns"] / 1e3,
                "max_us": a["round_trip"]["max_ns"] / 1e3, "samples": n, "missing": a["missing_commands"],
                "tracker_cpu_us_per_sample": tracker_cpu * 1e6 / n, "sim_cpu_us_per_sample": sim_cpu * 1e6 / n}

    def discovery(self, domain, secured, repeats):
        t = self.tracker(domain, secured)
        time.sleep(1.0)
        walls = []
        for _ in range(repeats):
            t0 = time.monotonic()
            s, _ = self.sim(domain, secured, "--mode", "lockstep", "--scenario", "step", "--duration", "0.01")
            walls.append(time.monotonic() - t0)
            assert s["aircraft"][0]["commands"] >= 1
        self.stop(t)
        return {"median_ms": statistics.median(walls) * 1e3, "min_ms": min(walls) * 1e3, "max_ms": max(walls) * 1e3}


def ddsperf_config(tmp, pki, secured):
    """A loopback Cyclone XML, with a Security section for the secured run."""
    sec = ""
    if secured:
        xml = open(os.path.join(pki, "permissions_monitor.xml")).read()
        grant = re.sub(r"<allow_rule>.*</allow_rule>", """<allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>DDSPerf*</topic></topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>DDSPerf*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>""", xml, flags=re.S)
        perm_xml = os.path.join(tmp, "permissions_ddsperf.xml")
        open(perm_xml, "w").write(grant)
        perm = os.path.join(tmp, "permissions_ddsperf.p7s")
        subprocess.run(["openssl", "smime", "-sign", "-in", perm_xml, "-text", "-out", perm, "-signer",
                        os.path.join(pki, "permissions_ca.pem"), "-inkey", os.path.join(pki, "permissions_ca.key")],
                       check=True, capture_output=True)
        sec = f"""<Security>
      <Authentication><IdentityCA>file:{pki}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:{pki}/monitor.pem</IdentityCertificate>
        <PrivateKey>file:{pki}/monitor.key</PrivateKey></Authentication>
      <AccessControl><PermissionsCA>file:{pki}/permissions_ca.pem</PermissionsCA>
        <Governance>file:{pki}/governance.p7s</Governance>
        <Permissions>file:{perm}</Permissions></AccessControl>
    </Security>"""
    path = os.path.join(tmp, f"ddsperf-{'secured' if secured else 'open'}.xml")
    open(path, "w").write(f"""<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any">
    <General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
    <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers></Discovery>
    {sec}</Domain></CycloneDDS>""")
    return "file://" + path


def ddsperf(tmp, pki, secured, rate, seconds, domain):
    env = {**os.environ, "CYCLONEDDS_URI": ddsperf_config(tmp, pki, secured)}
    pong = subprocess.Popen(["ddsperf", "-i", str(domain), "-D", str(seconds + 3), "pong", "waitset"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ping_args = ["ping", rate, "waitset"] if rate else ["ping", "waitset"]
    r = subprocess.run(["ddsperf", "-i", str(domain), "-D", str(seconds), *ping_args], env=env,
                       capture_output=True, text=True)
    pong.wait()
    m = re.findall(r"mean ([\d.]+)us min ([\d.]+)us 50% ([\d.]+)us 90% ([\d.]+)us 99% ([\d.]+)us max ([\d.]+)us "
                   r"cnt (\d+)", r.stdout + r.stderr)
    if not m:
        return None
    w = m[len(m) // 2]  # the median one-second window
    return {"p50_us": 2 * float(w[2]), "p99_us": 2 * float(w[4]), "max_us": 2 * float(w[5]), "samples": int(w[6])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", nargs="?", default=os.path.join(ROOT, "build/release"), help="build tree (build/release)")
    ap.add_argument("duration_s", nargs="?", type=float, default=30.0, help="real-time run per leg [s] (30)")
    ap.add_argument("lockstep_samples", nargs="?", type=int, default=20000, help="lockstep samples per leg (20000)")
    ap.add_argument("repeats", nargs="?", type=int, default=5, help="discovery runs per leg (5)")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    duration, lockstep_samples, repeats = args.duration_s, args.lockstep_samples, args.repeats
    os.environ.setdefault("CYCLONEDDS_URI", f"file://{ROOT}/deploy/dds/cyclonedds-loopback.xml")
    subprocess.run([f"{build}/bin/als-pki", "ensure", f"{build}/pki"], check=True, capture_output=True)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        b = Bench(build, tmp)
        for i, secured in enumerate((False, True)):
            name = "secured" if secured else "open"
            d = 60 + 10 * i
            print(f"security_price: {name}: 20 Hz for {duration:.0f} s ...", flush=True)
            rt = b.loop(d, secured, "--mode", "realtime", "--scenario", "turbulence", "--duration", str(duration))
            print(f"security_price: {name}: {lockstep_samples} samples back to back ...", flush=True)
            ls = b.loop(d + 1, secured, "--mode", "lockstep", "--scenario", "turbulence", "--duration",
                        str(lockstep_samples * 0.05 - 0.05))
            print(f"security_price: {name}: discovery to the first command, {repeats} runs ...", flush=True)
            disc = b.discovery(d + 2, secured, repeats)
            print(f"security_price: {name}: ddsperf ...", flush=True)
            p20 = ddsperf(tmp, b.pki, secured, "20Hz", min(int(duration), 30), d + 3)
            pbb = ddsperf(tmp, b.pki, secured, None, 10, d + 4)
            results[name] = {"realtime_20hz": rt, "back_to_back": ls, "discovery": disc, "ddsperf_20hz": p20,
                             "ddsperf_back_to_back": pbb}
    o, s = results["open"], results["secured"]

    def row(label, key, field, unit="us", fmt="{:.1f}"):
        a, c = o[key][field] if o[key] else float("nan"), s[key][field] if s[key] else float("nan")
        print(f"| {label} | {fmt.format(a)} {unit} | {fmt.format(c)} {unit} | {c / a:.2f}x |")

    print(f"\n| measure ({build}) | open | secured | secured / open |\n|---|---|---|---|")
    row("round trip at 20 Hz, p50", "realtime_20hz", "p50_us")
    row("round trip at 20 Hz, p99", "realtime_20hz", "p99_us")
    row("round trip back to back, p50", "back_to_back", "p50_us")
    row("round trip back to back, p99", "back_to_back", "p99_us")
    row("discovery to the first command, median", "discovery", "median_ms", "ms")
    row("tracker CPU per sample at 20 Hz", "realtime_20hz", "tracker_cpu_us_per_sample")
    row("tracker CPU per sample back to back", "back_to_back", "tracker_cpu_us_per_sample")
    row("sim CPU per sample back to back", "back_to_back", "sim_cpu_us_per_sample")
    row("ddsperf round trip at 20 Hz, p50", "ddsperf_20hz", "p50_us")
    row("ddsperf round trip at 20 Hz, p99", "ddsperf_20hz", "p99_us")
    row("ddsperf round trip back to back, p50", "ddsperf_back_to_back", "p50_us")
    row("ddsperf round trip back to back, p99", "ddsperf_back_to_back", "p99_us")
    for name in ("open", "secured"):
        r = results[name]
        print(f"{name}: samples {r['realtime_20hz']['samples']} at 20 Hz (missing {r['realtime_20hz']['missing']}), "
              f"{r['back_to_back']['samples']} back to back (missing {r['back_to_back']['missing']}); "
              f"discovery min {r['discovery']['min_ms']:.0f} ms max {r['discovery']['max_ms']:.0f} ms")
    out = os.path.join(build, "security_price.json")
    json.dump(results, open(out, "w"), indent=2)
    print(f"figures: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
