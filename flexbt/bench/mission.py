"""``flexbt bench mission``: the demo mission's real-time factor against plain stepping of the
same scene in the same process, and its success over a range of seeds."""

from __future__ import annotations

import time
from pathlib import Path

from flexbt.paths import robots_dir
from flexbt.sim import World
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

DEMO = robots_dir().parent / "trees" / "pick_and_place.tree"


def bench_mission(mission_path: Path = DEMO, seeds: list[int] | None = None) -> dict[str, object]:
    seeds = seeds or [0, 1, 2]
    mission = load_mission(mission_path)
    # warm up once: the renderer's GL context and the compiled checker's cache load (about 1 s,
    # once per process) are not per-mission costs
    Executive(load_mission(mission_path), seed=seeds[0]).run()
    outcomes, sim, wall, wall_sim_only = [], 0.0, 0.0, 0.0
    failures = []
    for seed in seeds:
        result = Executive(load_mission(mission_path), seed=seed).run()
        outcomes.append(result.ok)
        sim += result.sim_time_s
        wall += result.wall_time_s
        if not result.ok:
            failures.append(f"seed {seed}: {result.reason}")
        # right after it, the same scene and seed stepped as long with no tree: the two
        # alternate, so a machine's drift in speed falls on both
        world = World(mission.robot, mission.scene)
        world.reset(seed)
        steps = round(result.sim_time_s / world.timestep)
        start = time.perf_counter()
        world.step(steps)
        wall_sim_only += time.perf_counter() - start
    rtf_mission, sim_only = sim / wall, sim / wall_sim_only
    return {"rtf_mission": rtf_mission, "rtf_sim_only": sim_only,
            "overhead_ratio": rtf_mission / sim_only, "mission": mission.name,
            "seeds": len(seeds), "successes": int(sum(outcomes)),
            "sim_time_mean_s": sim / len(seeds), "failures": failures}
