"""A quiet machine for the tightest timing tests.

The test command (scripts/quickstart.sh test) compiles the sanitizer trees
in the background, at idle priority, while the release tree's real-time
tests fly: they leave the CPUs idle most of their wall time. A few cases
judge a margin that a compile beside them can still eat (a standby's
take-over within one command, a coast on a late sample's deadline): while
one of them runs, the background is stopped (SIGSTOP), and it continues
when the last of them has ended.

The background is a session of its own, ALS_TEST_BACKGROUND_SID (the
session leader's pid): every process in it is stopped, not only a process
group, because ninja starts each compiler in a process group of its own.
The holders
of the pause are files in ALS_TEST_QUIET_DIR, one per running case, under
a lock. A holder whose process is gone (a case killed by ctest's timeout)
no longer counts, and the test command continues the background itself
once the release tests have ended. Without ALS_TEST_BACKGROUND_SID (no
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


def _session(sid):
    """The pids of the processes in session sid."""
    pids = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue  # gone meanwhile
        if int(fields[3]) == sid:  # after the name: state, ppid, pgrp, session
            pids.append(int(name))
    return pids


def _signal(sid, sig):
    # Twice for a stop: a process the first pass missed (forked meanwhile by
    # one not yet stopped) is in the second.
    for _ in range(2 if sig == signal.SIGSTOP else 1):
        for pid in _session(sid):
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass  # it has ended


@contextlib.contextmanager
def quiet():
    """Stops the background while the block runs (nothing without one)."""
    sid, folder = os.environ.get("ALS_TEST_BACKGROUND_SID"), os.environ.get("ALS_TEST_QUIET_DIR")
    if not sid or not folder:
        yield
        return
    sid = int(sid)
    os.makedirs(folder, exist_ok=True)
    me = os.path.join(folder, str(os.getpid()))
    with _locked(folder):
        open(me, "w").close()
        _signal(sid, signal.SIGSTOP)
    try:
        yield
    finally:
        with _locked(folder):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(me)
            if not _holders(folder):
                _signal(sid, signal.SIGCONT)


def main(argv):
    if len(argv) < 3 or argv[1] != "--":
        print("usage: quiet.py -- COMMAND [ARG ...]", file=sys.stderr)
        return 2
    with quiet():
        return subprocess.run(argv[2:]).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv))
