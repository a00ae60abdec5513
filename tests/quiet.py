"""A quiet machine for the tightest timing tests.

The test command (scripts/quickstart.sh test) compiles the sanitizer trees
in the background, at idle priority, while the release tree's real-time
tests fly: they leave the CPUs idle most of their wall time. A few cases
judge a margin that a compile beside them can still eat (a standby's
take-over within one command, a secured loop's commands on time): while
one of them runs, the background is stopped (SIGSTOP to its process group),
and it continues when the last of them has ended.

The background's process group is ALS_TEST_BACKGROUND_PGID; the holders
of the pause are files in ALS_TEST_QUIET_DIR, one per running case, under
a lock. A holder whose process is gone (a case killed by ctest's timeout)
no longer counts, and the test command continues the background itself
once the release tests have ended. Without ALS_TEST_BACKGROUND_PGID (no
background: ctest run by hand) this does nothing.

As a program (the ctests that need it):
    quiet.py -- COMMAND [ARG ...]
exits with COMMAND's code.
"""
import contextlib
import fcntl
import os
import signal
import subprocess
import sys


def _holders(folder):
    alive = []
    for name in os.listdir(folder):
        if not name.isdigit():
            continue
        try:
            os.kill(int(name), 0)
            alive.append(name)
        except ProcessLookupError:
            os.unlink(os.path.join(folder, name))  # its case is gone: it holds nothing
        except PermissionError:
            alive.append(name)
    return alive


@contextlib.contextmanager
def _locked(folder):
    with open(os.path.join(folder, "lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _signal(pgid, sig):
    try:
        os.killpg(pgid, sig)
    except ProcessLookupError:
        pass  # the background has ended


@contextlib.contextmanager
def quiet():
    """Stops the background while the block runs (nothing without one)."""
    pgid, folder = os.environ.get("ALS_TEST_BACKGROUND_PGID"), os.environ.get("ALS_TEST_QUIET_DIR")
    if not pgid or not folder:
        yield
        return
    pgid = int(pgid)
    os.makedirs(folder, exist_ok=True)
    me = os.path.join(folder, str(os.getpid()))
    with _locked(folder):
        open(me, "w").close()
        _signal(pgid, signal.SIGSTOP)
    try:
        yield
    finally:
        with _locked(folder):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(me)
            if not _holders(folder):
                _signal(pgid, signal.SIGCONT)


def main(argv):
    if len(argv) < 3 or argv[1] != "--":
        print("usage: quiet.py -- COMMAND [ARG ...]", file=sys.stderr)
        return 2
    with quiet():
        return subprocess.run(argv[2:]).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv))
