"""What the DDS benchmarks share: the loopback DDS configuration, the
build's PKI, a process's CPU time, waiting for a log line, the loopback
packet counter and the iceoryx daemon."""
import os
import struct
import shutil
import subprocess
import sys
import tempfile
import time

TICKS = os.sysconf("SC_CLK_TCK")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def loopback_dds():
    """Every DDS process of a benchmark stays on loopback (no multicast)."""
    os.environ.setdefault("CYCLONEDDS_URI", f"file://{ROOT}/deploy/dds/cyclonedds-loopback.xml")


def ensure_pki(build):
    """The build's throw-away PKI (made on first use); returns its folder."""
    pki = f"{build}/pki"
    subprocess.run([f"{build}/bin/als-pki", "ensure", pki], check=True, stdout=subprocess.DEVNULL)
    return pki


def cpu_s(pid):
    """User + system time of every thread of pid [s]."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS


def wait_for_line(path, needle, proc, timeout_s):
    """True once needle is in the file at path; False if proc ends or the time runs out."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if proc.poll() is not None:
            return False
        with open(path, errors="replace") as f:
            if needle in f.read():
                return True
        time.sleep(0.05)
    return False


def stop_pair(sim, peer):
    """Ends a leg: the sim killed if it still runs, the answering process terminated."""
    if sim.poll() is None:
        sim.kill()
    peer.terminate()
    peer.wait(timeout=30)


def start(args, prefix):
    """After parsing: loopback DDS, the results folder (args.out or a fresh
    one named prefix), the build's PKI as args.pki. Returns the folder."""
    loopback_dds()
    out = args.out or tempfile.mkdtemp(prefix=prefix)
    os.makedirs(out, exist_ok=True)
    args.pki = ensure_pki(args.build)
    return out


def lo_packets():
    """Packets received on loopback so far (/proc/net/dev)."""
    with open("/proc/net/dev") as f:
        for line in f:
            name, _, rest = line.partition(":")
            if name.strip() == "lo":
                return int(rest.split()[1])
    return 0


def start_roudi(out, tool):
    """The iceoryx daemon, unless one runs; returns it if started here."""
    if shutil.which("iox-roudi") is None:
        sys.exit(f"{tool}: --shared-memory needs iox-roudi (Debian: apt-get install iceoryx)")
    if subprocess.run(["pgrep", "-x", "iox-roudi"], stdout=subprocess.DEVNULL).returncode == 0:
        return None
    roudi = subprocess.Popen(["iox-roudi"], stdout=open(os.path.join(out, "roudi.log"), "w"), stderr=subprocess.STDOUT)
    time.sleep(1.0)
    if roudi.poll() is not None:
        sys.exit(f"{tool}: iox-roudi exited at once (see {out}/roudi.log)")
    return roudi


def shared_memory_uri():
    """The loopback config with Cyclone's shared memory on."""
    return f"file://{ROOT}/deploy/dds/cyclonedds-shm.xml"


def hold_cpu_latency(us):
    """A PM QoS CPU wake-up latency request of us µs (/dev/cpu_dma_latency),
    held while the returned file descriptor is open; 0: idle CPUs poll."""
    fd = os.open("/dev/cpu_dma_latency", os.O_WRONLY)
    os.write(fd, struct.pack("i", us))
    return fd


def read_cpu_latency():
    """The machine's CPU wake-up latency limit now [µs], all requests together."""
    try:
        with open("/dev/cpu_dma_latency", "rb") as f:
            return struct.unpack("i", f.read(4))[0]
    except OSError:
        return None
