"""``flexbt bench mission``: the demo mission's real-time factor against plain stepping of the
same scene in the same process, and its success over a range of seeds.

Two baselines, each stepped right after its mission (so a machine's drift falls on all three):
- ``rtf_sim_only``: the same scene and seed stepped with the mission's own actuator commands,
  replayed step by step with no tree (the same physics, bit for bit: checked). What the executive
  adds on top of that is its overhead: ``overhead_ratio``.
- ``rtf_sim_idle``: the same scene stepped with the robot standing still. A working robot's
  physics costs more than an idle one's (contacts while grasping, a moving arm), so
  ``overhead_ratio_idle`` also counts that, not only the executive.

``render_s_mean`` is the wall time per mission spent rendering the camera images (the robot's
looks; under software GL most of the overhead), and ``overhead_ratio_no_render`` the overhead
ratio with that time left out of the mission's wall time: what the rest of the executive costs.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from flexbt.errors import FlexbtError
from flexbt.events import Event, LookEvent
from flexbt.paths import robots_dir
from flexbt.sim import World
from flexbt.trees.executive import Executive
from flexbt.trees.loader import Mission, load_mission

DEMO = robots_dir().parent / "trees" / "pick_and_place.tree"


def bench_mission(mission_path: Path = DEMO, seeds: list[int] | None = None,
                  repeats: int = 1) -> dict[str, object]:
    """``repeats`` runs of each seed's mission and baselines, the fastest of each kept (as
    ``timeit`` does: on a shared machine the slower runs measure the neighbours)."""
    seeds = seeds or [0, 1, 2]
    if repeats < 1:
        raise FlexbtError(f"--repeats must be at least 1, got {repeats}")
    mission = load_mission(mission_path)
    if mission.faults:
        raise FlexbtError(f"{mission_path}: a mission with faults cannot be replayed as plain "
                          "stepping (a fault moves objects); bench one without 'faults:'")
    # warm up once: the renderer's GL context and the compiled checker's cache load (about 1 s,
    # once per process) are not per-mission costs
    Executive(load_mission(mission_path), seed=seeds[0]).run()
    runs = [_bench_seed(mission_path, mission, seed, repeats) for seed in seeds]
    sim = sum(r["sim"] for r in runs)
    wall, wall_replay = sum(r["wall"] for r in runs), sum(r["replay"] for r in runs)
    wall_idle, render = sum(r["idle"] for r in runs), sum(r["render"] for r in runs)
    rtf_mission, sim_only, sim_idle = sim / wall, sim / wall_replay, sim / wall_idle
    return {"rtf_mission": rtf_mission, "rtf_sim_only": sim_only,
            "overhead_ratio": rtf_mission / sim_only, "rtf_sim_idle": sim_idle,
            "overhead_ratio_idle": rtf_mission / sim_idle,
            "render_s_mean": render / len(seeds),
            "overhead_ratio_no_render": wall_replay / (wall - render), "mission": mission.name,
            "seeds": len(seeds), "repeats": repeats,
            "successes": sum(r["ok"] for r in runs), "sim_time_mean_s": sim / len(seeds),
            "failures": [r["failure"] for r in runs if r["failure"]],
            "per_seed": [{"seed": r["seed"], "rtf_mission": r["sim"] / r["wall"],
                          "rtf_sim_only": r["sim"] / r["replay"],
                          "rtf_sim_idle": r["sim"] / r["idle"],
                          "overhead_ratio": r["replay"] / r["wall"]} for r in runs]}


def _bench_seed(mission_path: Path, mission: Mission, seed: int, repeats: int
                ) -> dict[str, object]:
    """One seed: the mission, then right away its replay and the idle scene (so that drift in
    the machine's speed falls on all three), ``repeats`` times; the fastest of each."""
    walls, replays, idles, renders, ends = [], [], [], [], set()
    for _ in range(repeats):
        render = [0.0]

        def count_renders(event: Event, render: list[float] = render) -> None:
            if isinstance(event, LookEvent):
                render[0] += event.look.render_ms / 1000

        world = World(mission.robot, mission.scene)
        world.control_log = []
        world.events.subscribe(count_renders)
        result = Executive(load_mission(mission_path), world=world, seed=seed).run()
        ends.add((result.sim_time_s, world.data.qpos.tobytes()))
        walls.append(result.wall_time_s)
        renders.append(render[0])
        replays.append(_replay(mission, seed, world))
        idle = World(mission.robot, mission.scene)
        idle.reset(seed)
        start = time.perf_counter()
        idle.step(sum(len(ctrl) for ctrl, _ in world.control_log))
        idles.append(time.perf_counter() - start)
    if len(ends) > 1:
        raise FlexbtError(f"seed {seed}: the same mission ended in {len(ends)} different states "
                          "over the repeats: not deterministic")
    return {"seed": seed, "ok": result.ok, "sim": result.sim_time_s, "wall": min(walls),
            "replay": min(replays), "idle": min(idles), "render": min(renders),
            "failure": "" if result.ok else f"seed {seed}: {result.reason}"}


def _replay(mission: Mission, seed: int, run: World) -> float:
    """Step a fresh world with ``run``'s logged controls; the wall time it took. It must end
    where the run ended, or it was not the same physics."""
    world = World(mission.robot, mission.scene)
    world.reset(seed)
    start = time.perf_counter()
    world.replay(run.control_log or [])
    elapsed = time.perf_counter() - start
    gap = float(np.abs(world.data.qpos - run.data.qpos).max())
    if gap > 0.0:
        raise FlexbtError(f"replaying the mission's controls ended {gap:.3g} from where the "
                          "mission ended: something besides the actuators moved the world")
    return elapsed
