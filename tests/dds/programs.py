"""Where each als program lives in a build tree."""

_PATHS = {
    "als-tracker": "services/als-tracker/als-tracker",
    "als-sim": "sim/als-sim",
    "als-status": "services/als-status/als-status",
    "als-study": "tools/als-study/als-study",
}


def program(build, name):
    """The path of program `name` (als-tracker, als-sim, als-status, als-study) in `build`."""
    if name not in _PATHS:
        raise KeyError(f"unknown program {name!r}: expected one of {', '.join(_PATHS)}")
    return f"{build}/{_PATHS[name]}"
