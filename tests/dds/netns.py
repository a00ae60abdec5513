"""Network namespaces for the multi-host DDS tests: made by the test, removed
at its end, nothing leaving them."""
import os
import shutil
import subprocess

SKIP = 77  # ctest: skipped


def check(cond, msg):
    print(("ok: " if cond else "FAIL: ") + msg, flush=True)
    if not cond:
        raise AssertionError(msg)


def sh(*args, check=True):
    return subprocess.run(list(args), capture_output=True, text=True, check=check)


def bring_up(topology):
    """topology.up(), or the reason it cannot run here (not root, no iproute2,
    no CAP_NET_ADMIN) printed as a skip; returns SKIP then, else None."""
    if os.geteuid() != 0 or not shutil.which("ip"):
        print("SKIPPED: network namespaces need root and iproute2 (ip); this run has neither")
        return SKIP
    try:
        topology.up()
    except subprocess.CalledProcessError as e:
        topology.down()
        print(f"SKIPPED: cannot create network namespaces here: {e.stderr.strip()}")
        return SKIP
    return None
