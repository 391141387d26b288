"""``flexbt bench fleet``: the fleet_three tasks done by 1, 2 or 3 robots, in one process.

With fewer robots the same tasks are spread round-robin over them (robot k takes the task lists
of fleet_three's robots k, k + n, ...), each ending at its own parking spot. Reported per fleet
size: the real-time factor (simulated seconds per wall second, renders included), the mission's
simulated and wall time, the longest wait, robot-robot contacts and deadlocks broken.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from flexbt import yamlio
from flexbt.paths import robots_dir
from flexbt.trees.fleet_executive import FleetExecutive
from flexbt.trees.loader import load_mission

FLEET_THREE = robots_dir().parent / "trees" / "fleet_three.tree"


def spread_text(source: Path, robots: int) -> str:
    """fleet_three's mission with its robots' task lists spread over ``robots`` robots."""
    data = yamlio.plain(yamlio.load(source))
    names = list(data["robots"])
    if not 1 <= robots <= len(names):
        raise ValueError(f"--robots: 1 to {len(names)}, got {robots}")
    tasks = [data["robots"][n]["tree"]["sequence"][:-1] for n in names]  # less the parking
    spread = {}
    for k in range(robots):
        park = f"park_{k + 1}"
        mine = [t for i, task in enumerate(tasks) if i % robots == k for t in task]
        spread[f"r{k + 1}"] = {"start": park,
                               "tree": {"sequence": [*mine, {"navigate": {"to": park}}]}}
    data["robots"] = spread
    data["mission"]["time_limit"] = data["mission"]["time_limit"] * len(names)
    return json.dumps(data, indent=1)  # JSON is YAML: the loader reads it, keys stay strings



def run_fleet(robots: int, seed: int = 0) -> dict[str, Any]:
    """One run of the spread mission: the figures of the bench's ``per_robots`` rows."""
    source = FLEET_THREE
    mission = load_mission(source, text=spread_text(source, robots))
    executive = FleetExecutive(mission, seed=seed)
    result = executive.run()
    executive.world.close()
    fleet = result.fleet or {}
    return {"robots": robots, "rtf": round(result.rtf, 2),
            "sim_time_s": round(result.sim_time_s, 2),
            "wall_time_s": round(result.wall_time_s, 2),
            "max_wait_s": fleet.get("max_wait_s", 0.0), "contacts": fleet.get("contacts", 0),
            "deadlocks": fleet.get("deadlocks", 0), "status": result.to_json()["status"]}
