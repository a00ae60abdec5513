#!/usr/bin/env python3
"""The price of the operator's seat, measured: the loop's round trip with
/metrics scraped every second and the console open, against without, in one
run.

ROUNDS rounds, each two DURATION_S segments of the real-time loop (als-sim
--mode realtime, 2 aircraft, secured, 20 Hz) against a fresh als-tracker:
  off: no HTTP endpoint, no console;
  on:  the tracker and the sim serve /metrics, scraped every second; als-console
       runs with one WebSocket client subscribed to every channel, reading all.
Segments alternate (off, on, off, on, ...) so drift of the machine falls on
both. Reports each segment's round-trip p50/p99 (the sim's own clock) and the
medians; the spread of the off segments' p50 is the run-to-run spread the
on-off difference is judged against.

usage: bench/operator_price.py [BUILD] [DURATION_S] [ROUNDS]   (defaults: build/release 30 3)
       ALS_PRICE_MODES=off,scrape,console,on to measure the parts apart (default off,on)
"""
import argparse
import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_listening(port, timeout_s=30):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.2):
                return
        except OSError:
            time.sleep(0.05)
    raise RuntimeError(f"nothing listens on port {port}")


class Reader(threading.Thread):
    """A WebSocket client of the console: subscribes to every channel and reads everything."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.port, self.bytes, self.stop, self.error = port, 0, False, None

    def run(self):
        try:
            self.read()
        except OSError as e:
            self.error = str(e)

    def read(self):
        s = socket.create_connection(("127.0.0.1", self.port))
        s.sendall(b"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                  b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                  b"Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n")
        # RFC 6455 4.1: no frame before the server's handshake response.
        reply = b""
        while b"\r\n\r\n" not in reply:
            chunk = s.recv(4096)
            if not chunk:
                raise OSError("the console closed the connection during the handshake")
            reply += chunk
        if not reply.startswith(b"HTTP/1.1 101"):
            raise OSError(f"the console refused the WebSocket: {reply[:40]!r}")
        self.bytes += len(reply)
        payload = json.dumps({"op": "subscribe", "subscriptions": [{"id": k, "channelId": k} for k in range(1, 7)]})
        data = payload.encode()
        mask = os.urandom(4)
        s.sendall(bytes([0x81, 0x80 | 126]) + len(data).to_bytes(2, "big") + mask +
                  bytes(b ^ mask[i % 4] for i, b in enumerate(data)))
        s.settimeout(0.5)
        while not self.stop:
            try:
                chunk = s.recv(1 << 16)
            except socket.timeout:
                continue
            if not chunk:
                break
            self.bytes += len(chunk)
        s.close()


class Scraper(threading.Thread):
    def __init__(self, urls):
        super().__init__(daemon=True)
        self.urls, self.scrapes, self.stop = urls, 0, False

    def run(self):
        while not self.stop:
            for u in self.urls:
                with urllib.request.urlopen(u, timeout=2) as r:
                    r.read()
                self.scrapes += 1
            time.sleep(1.0)


def segment(build, domain, duration, mode, tmp):
    """mode: off, on (both), scrape (metrics only), console (console only)."""
    scrape, watch = mode in ("on", "scrape"), mode in ("on", "console")
    on = scrape or watch
    pki = ["--set", f"security.pki_dir={build}/pki"]
    dds = ["--set", f"dds.domain_id={domain}", *pki]
    tport, sport, cport = free_port(), free_port(), free_port()
    http_t = ["--set", "http.enabled=true", "--set", f"http.port={tport}"] if scrape else []
    http_s = ["--set", "http.enabled=true", "--set", f"http.port={sport}"] if scrape else []
    procs = []
    tracker = subprocess.Popen([f"{build}/services/als-tracker/als-tracker", *dds, *http_t,
                                "--set", "timing.coast_margin_s=0.045"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs.append(tracker)
    helpers = []
    try:
        if watch:
            console = subprocess.Popen([f"{build}/services/als-console/als-console", "--domain", str(domain),
                                        "--pki-dir", f"{build}/pki", "--port", str(cport)],
                                       stdout=subprocess.DEVNULL, stderr=open(os.path.join(tmp, f"console-{domain}.log"), "w"))
            procs.append(console)
            wait_listening(cport)
            reader = Reader(cport)
            reader.start()
            helpers.append(reader)
        time.sleep(1.0)
        summary = os.path.join(tmp, f"seg-{domain}.json")
        sim = subprocess.Popen([f"{build}/sim/als-sim", *dds, *http_s, "--mode", "realtime", "--scenario", "glide",
                                "--aircraft", "2", "--duration", str(duration), "--summary-json", summary],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if scrape:
            wait_listening(tport)
            wait_listening(sport)
            scraper = Scraper([f"http://127.0.0.1:{tport}/metrics", f"http://127.0.0.1:{sport}/metrics"])
            scraper.start()
            helpers.append(scraper)
        if sim.wait() != 0:
            raise RuntimeError("als-sim failed")
        s = json.load(open(summary))
        rtt = [a["round_trip"] for a in s["aircraft"]]
        result = {"p50_us": statistics.median(r["p50_ns"] for r in rtt) / 1e3,
                  "p99_us": max(r["p99_ns"] for r in rtt) / 1e3,
                  "late": sum(a["late_commands"] for a in s["aircraft"]),
                  "missing": sum(a["missing_commands"] for a in s["aircraft"])}
        for h in helpers:
            if isinstance(h, Scraper):
                result["scrapes"] = h.scrapes
            else:
                result["console_bytes"] = h.bytes
                if h.error:
                    result["console_error"] = h.error
        return result
    finally:
        for h in helpers:
            h.stop = True
        for p in procs:
            p.send_signal(signal.SIGTERM)
            p.wait(timeout=20)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", nargs="?", default=os.path.join(ROOT, "build/release"), help="build tree (build/release)")
    ap.add_argument("duration_s", nargs="?", type=float, default=30.0, help="real-time run per leg [s] (30)")
    ap.add_argument("rounds", nargs="?", type=int, default=3, help="rounds of off and on (3)")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    duration, rounds = args.duration_s, args.rounds
    os.environ.setdefault("CYCLONEDDS_URI", f"file://{ROOT}/deploy/dds/cyclonedds-loopback.xml")
    subprocess.run([f"{build}/bin/als-pki", "ensure", f"{build}/pki"], check=True, stdout=subprocess.DEVNULL)
    modes = os.environ.get("ALS_PRICE_MODES", "off,on").split(",")
    results = {m: [] for m in modes}
    with tempfile.TemporaryDirectory(prefix="als-operator-price-") as tmp:
        domain = 60
        for k in range(rounds):
            for mode in modes:
                r = segment(build, domain, duration, mode, tmp)
                domain += 1
                results[mode].append(r)
                extra = (f", {r['scrapes']} scrapes" if "scrapes" in r else "") + \
                        (f", console sent {r['console_bytes'] / 1e6:.1f} MB" if "console_bytes" in r else "")
                print(f"round {k + 1} {mode:3}: round trip p50 {r['p50_us']:.1f} us, p99 {r['p99_us']:.1f} us, "
                      f"late {r['late']}, missing {r['missing']}{extra}", flush=True)
    names = {"off": "off", "on": "on (scraped 1 Hz, console open)", "scrape": "scraped 1 Hz", "console": "console open"}
    print("\n| | round trip p50 (median of segments) | p99 (median) | p50 spread over segments |")
    print("|---|---|---|---|")
    p50 = {m: [r["p50_us"] for r in results[m]] for m in modes}
    for m in modes:
        p99 = [r["p99_us"] for r in results[m]]
        print(f"| {names[m]} | {statistics.median(p50[m]):.1f} µs | {statistics.median(p99):.1f} µs | "
              f"{min(p50[m]):.1f}–{max(p50[m]):.1f} µs |")
    if "off" in modes:
        spread = max(p50["off"]) - min(p50["off"])
        for m in modes:
            if m == "off":
                continue
            diff = statistics.median(p50[m]) - statistics.median(p50["off"])
            print(f"median p50 {m} − off: {diff:+.1f} µs; off segments' p50 spread: {spread:.1f} µs "
                  f"({'within' if abs(diff) <= spread else 'beyond'} the run-to-run spread)")


if __name__ == "__main__":
    main()
