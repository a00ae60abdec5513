"""Where each als program lives in a build tree."""

_PATHS = {
    "als-tracker": "services/als-tracker/als-tracker",
    "als-sim": "sim/als-sim",
    "als-status": "services/als-status/als-status",
    "als-study": "tools/als-study/als-study",
    "als-plan": "services/als-plan/als-plan",
    "als-console": "services/als-console/als-console",
    "als-record": "services/als-record/als-record",
    "als-replay": "services/als-replay/als-replay",
    "als-pki": "bin/als-pki",
}
# Every program, for the callers that need them all.
PROGRAMS = tuple(_PATHS)


def program(build, name):
    """The path of program `name` (one of PROGRAMS) in `build`."""
    if name not in _PATHS:
        raise KeyError(f"unknown program {name!r}: expected one of {', '.join(_PATHS)}")
    return f"{build}/{_PATHS[name]}"
