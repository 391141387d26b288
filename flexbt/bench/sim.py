"""``flexbt bench sim``: headless stepping speed of a scene, the arm holding its home pose."""

from __future__ import annotations

import time

from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import DEFAULT_SCENE
from flexbt.sim import World


def bench_sim(robot: str = DEFAULT_ROBOT, scene: str = DEFAULT_SCENE, seconds: float = 20.0,
              seed: int = 0) -> dict[str, float]:
    world = World(robot, scene)
    world.reset(seed)
    world.step(100)  # warm-up: first steps allocate
    steps = max(1, round(seconds / world.timestep))
    start = time.perf_counter()
    world.step(steps)
    wall = time.perf_counter() - start
    world.close()
    return {
        "steps_per_s": steps / wall,
        "rtf": steps * world.timestep / wall,
        "sim_seconds": steps * world.timestep,
        "wall_seconds": wall,
        "timestep": world.timestep,
    }
