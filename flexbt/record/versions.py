"""The versions of what a run's physics and motion came from, written into every recording:
re-simulated on other versions, a run may take another course (MuJoCo 4.0 to 4.2 changed
where a knocked-over cup came to rest)."""

from __future__ import annotations

import json
from importlib.metadata import PackageNotFoundError, version

# the distributions whose numbers decide a run's course
PACKAGES = ("mujoco", "pin", "coal", "ompl", "ruckig", "numpy", "opencv-python-headless",
            "py-trees")


def installed() -> dict[str, str]:
    """Each of :data:`PACKAGES` with its installed version ("" where it is not installed)."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = ""
    return out


def changed(recorded: str | None) -> dict[str, list[str]]:
    """What differs between the versions a recording names (its metadata's JSON) and the ones
    installed now: ``{package: [recorded, now]}``; empty for a recording that names none."""
    if not recorded:
        return {}
    then = json.loads(recorded)
    now = installed()
    return {name: [then[name], now.get(name, "")] for name in sorted(then)
            if then[name] != now.get(name, "")}
