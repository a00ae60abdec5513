#!/usr/bin/env python3
"""als-tracker (Cyclone DDS) against a radar/aircraft peer built from the
previous als.idl (tests/interop/previous/: the contract before the lateral
axis's topics): the Fast DDS peer, or a Cyclone DDS C adapter.

usage: interop_test.py BUILD_DIR DOMAIN_ID [secured | previous-cyclone]
  secured: both sides with DDS Security (the build tree's PKI; the peer as
  the simulator identity, with Fast DDS's builtin plugins)
  previous-cyclone: the Cyclone DDS adapter (previous_idl_radar), open domain
"""
import os
import signal
import subprocess
import sys


def main():
    build, domain = sys.argv[1], sys.argv[2]
    secured = len(sys.argv) > 3 and sys.argv[3] == "secured"
    previous_cyclone = len(sys.argv) > 3 and sys.argv[3] == "previous-cyclone"
    pki = f"{build}/pki"
    if "loopback" not in os.environ.get("CYCLONEDDS_URI", ""):
        print("CYCLONEDDS_URI must name the loopback-only config")
        return 1
    tracker = subprocess.Popen([f"{build}/services/als-tracker/als-tracker", "--set", f"dds.domain_id={domain}",
                                "--set", "timing.coast_enabled=false",
                                *(["--set", f"security.pki_dir={pki}", "--set", "track.expire_after_s=2"] if secured
                                  else ["--set", "security.enabled=false"])],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        if previous_cyclone:
            peer = subprocess.run([f"{build}/tests/interop/previous_idl_radar", domain, "400"],
                                  capture_output=True, text=True, timeout=90)
        else:
            peer = subprocess.run([f"{build}/tests/interop/fastdds_peer", domain, "600", *([pki] if secured else [])],
                                  capture_output=True, text=True, timeout=90)
    finally:
        tracker.send_signal(signal.SIGTERM)
        log, _ = tracker.communicate(timeout=10)
    print(peer.stdout + peer.stderr)
    print("--- tracker ---\n" + log[-2000:])
    if previous_cyclone:
        # Its pitch commands as before, every sample used, the track retired
        # by its dispose; the lateral axis never heard of it.
        ok = (peer.returncode == 0 and tracker.returncode == 0
              and "all equal to libals bit for bit" in peer.stdout
              and "samples received 400 = used 400" in log
              and "track retired by the radar" in log
              and "(lateral)" not in log and "lateral axis:" not in log)
        print("1 passed, 0 failed" if ok else "0 passed, 1 failed")
        return 0 if ok else 1
    ok = (peer.returncode == 0 and tracker.returncode == 0
          and "all equal to libals bit for bit" in peer.stdout
          and "samples received 600 = used 600" in log
          and ("track dropped after silence" in log if secured else "track retired by the radar" in log)
          and "final command arrived as data" in peer.stdout
          and "incompatible OWNERSHIP QoS" in log)
    print("1 passed, 0 failed" if ok else "0 passed, 1 failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
