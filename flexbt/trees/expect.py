"""Mission expectations: postconditions checked on ground truth after the run."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from flexbt import yamlio
from flexbt.errors import ConfigError

KINDS = ("status", "sim_time_below", "object", "robot_at")


@dataclass(frozen=True)
class Expectation:
    """One check of a mission's outcome on ground truth (an object in a place, the tree's status,
    ...)."""

    kind: str
    spec: dict[str, Any]
    where: str

    def describe(self) -> str:
        s = self.spec
        if self.kind == "status":
            who = f"{s['robot']}'s " if "robot" in s else ""
            return f"{who}status is {s['status']}"
        if self.kind == "sim_time_below":
            return f"simulated time below {s['sim_time_below']} s"
        if self.kind == "robot_at":
            return f"{s.get('robot', 'robot')} at {s['robot_at']}"
        rel = "in" if "in" in s else "on"
        return f"{s['object']} {rel} {s.get(rel)}"


def read_expectations(items: Any, source: str) -> list[Expectation]:
    if not isinstance(items, list):
        raise ConfigError(f"{source}: 'expect:' is a list of postconditions")
    out = []
    for i, item in enumerate(items):
        where = yamlio.where(items, i) or source
        if not isinstance(item, dict):
            raise ConfigError(f"{where}: an expectation is a mapping; kinds are: "
                              f"{', '.join(KINDS)}")
        kind = next((k for k in KINDS if k in item), None)
        if kind is None:
            raise ConfigError(f"{where}: unknown expectation {sorted(item)}; kinds are: "
                              f"{', '.join(KINDS)}")
        statuses = ("success", "failure", "broken") if "robot" in item else \
            ("success", "failure")
        if kind == "status" and item["status"] not in statuses:
            raise ConfigError(f"{where}: status is {', '.join(statuses)}")
        if kind == "object" and not ({"on", "in"} & set(item)):
            raise ConfigError(f"{where}: an object expectation needs 'on:' or 'in:' a location")
        out.append(Expectation(kind, dict(item), where))
    return out


def evaluate(exp: Expectation, world, status: str, sim_time: float,
             robot_status: dict[str, str] | None = None) -> dict[str, Any]:
    """``{"expectation", "ok", "measured"}``, reading ground truth (scoring only); in a fleet,
    ``robot_status`` gives each robot's tree status, for ``robot:``."""
    from flexbt.sim.truth import GroundTruth

    s = exp.spec
    if exp.kind == "status":
        if "robot" in s:
            status = (robot_status or {}).get(s["robot"], "unknown")
        ok, measured = status == s["status"], status
    elif exp.kind == "sim_time_below":
        ok, measured = sim_time < float(s["sim_time_below"]), round(sim_time, 2)
    elif exp.kind == "robot_at":
        loc = world.scene.location(s["robot_at"])
        pose = (world.robots[s["robot"]] if "robot" in s else world.robot).base_pose()
        dist = float(np.linalg.norm(pose[:2] - np.array(loc.base_pose[:2])))
        ok, measured = dist <= float(s.get("tolerance", 0.05)), f"{dist:.3f} m away"
    else:
        rel = "in" if "in" in s else "on"
        loc = world.scene.location(s[rel])
        pos = GroundTruth(world).object_pose(s["object"]).position
        tol = float(s.get("tolerance", 0.0))
        inside = loc.contains_xy(pos, margin=tol)
        height = pos[2] - (loc.center[2] if loc.center else 0.0)
        ok = inside and -0.02 < height < 0.25
        measured = f"at ({pos[0]:.3f}, {pos[1]:.3f}, {pos[2]:.3f})"
    return {"expectation": exp.describe(), "ok": bool(ok), "measured": measured}
