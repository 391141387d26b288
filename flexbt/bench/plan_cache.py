"""``flexbt bench plan --suite cache``: the cell suite repeated, starts perturbed and objects moved
between repeats, with the plan cache on.

The first round fills the cache (cold: every query planned by OMPL); each later round resets the
world with another seed (the objects stand elsewhere: they enter the planning scene where they
really are, padded as perceived ones would be), perturbs every start by up to ``perturb`` rad per
joint and asks the same queries again. A reused path is checked again, after the fact, against the
exact collision model (meshes and primitives, no padding) at a quarter of the planner's validation
step: ``cached_in_collision`` counts those that collide.
"""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np

from flexbt.bench.cell_suite import CellQuery, cell_queries
from flexbt.motion.pipeline import MotionPipeline
from flexbt.motion.plan_cache import PlanCache
from flexbt.motion.planner import Plan, first_invalid_segment
from flexbt.motion.planning_scene import PlanningScene, estimate_obstacle
from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import DEFAULT_SCENE
from flexbt.sim import World
from flexbt.sim.state import RobotState
from flexbt.sim.truth import GroundTruth


def _truly_there(truth: GroundTruth) -> list[SimpleNamespace]:
    """The objects where they are, as estimates would give them (name, position, yaw)."""
    return [SimpleNamespace(name=n, position=p.position, yaw=p.yaw)
            for n, p in truth.object_poses().items()]


def _start(world: World, query: CellQuery, round_seed: int, rng: np.random.Generator,
           perturb: float) -> RobotState:
    """The robot stowed at the query's location (the round's objects around it), each arm
    joint then off by up to ``perturb`` rad: a state to plan from, nothing moved."""
    world.reset(round_seed, base_pose=world.scene.location(query.location).base_pose,
                arm_pose="stow")
    state = world.robot.state()
    arm = world.robot.spec.arm
    q = np.clip(state.q_arm + rng.uniform(-perturb, perturb, arm.dof), arm.lower, arm.upper)
    return replace(state, q_arm=q)


def _goal(pipeline: MotionPipeline, state: RobotState, query: CellQuery) -> np.ndarray | None:
    if query.named is not None:
        return np.array(pipeline.model.spec.named_pose(query.named))
    assert query.target is not None
    ik = pipeline.solve_ik(state, query.target)
    return ik.q_arm if ik.success else None


def _collides(pipeline: MotionPipeline, state: RobotState, plan: Plan,
              objects: list[SimpleNamespace]) -> bool:
    """Does the path meet anything, objects unpadded, with the exact model, every 2.5 mrad?"""
    exact = [estimate_obstacle(pipeline.scene.specs[o.name], o.position, o.yaw)
             for o in objects]
    q = pipeline.configuration(state)
    idx, checker = pipeline.model.arm_idx, pipeline.checker

    def valid(q_arm: np.ndarray) -> bool:
        q[idx] = q_arm
        return checker.is_valid(q)

    with checker.with_obstacles(exact):
        step = pipeline.config.planner.validation_step / 4
        return first_invalid_segment(plan.waypoints, valid, step) is not None


def bench_cache(repeats: int = 4, seed: int = 0, perturb: float = 0.05,
                robot: str = DEFAULT_ROBOT, scene: str = DEFAULT_SCENE,
                limit: int | None = None) -> dict[str, object]:
    """``repeats`` rounds of the cell suite after the cold one (its first ``limit`` queries,
    if given)."""
    world = World(robot, scene)
    truth = GroundTruth(world)
    pipeline = MotionPipeline(world)
    objects: list[SimpleNamespace] = []
    pipeline.scene = PlanningScene(lambda: objects, world.scene.objects.objects)
    queries = cell_queries(world)[:limit]
    rng = np.random.default_rng(seed)
    cache = pipeline.cache = pipeline.cache or PlanCache()
    cold, warm_hit, warm_all, in_collision, hits = [], [], [], 0, 0
    for r in range(repeats + 1):
        cache.recall = r > 0  # the cold round stores its paths and reuses none
        for k, query in enumerate(queries):
            state = _start(world, query, seed + r, rng, perturb)
            objects[:] = _truly_there(truth)
            goal = _goal(pipeline, state, query)
            if goal is None:
                continue
            plan = pipeline.plan_to_joints(state, goal, seed=seed + k).plan
            if plan is None or not plan.success:
                continue
            if r == 0:
                cold.append(plan.total_ms)
                continue
            warm_all.append(plan.total_ms)
            if plan.cached:
                hits += 1
                warm_hit.append(plan.total_ms)
                in_collision += _collides(pipeline, state, plan, objects)
    world.close()
    return {
        "queries": len(queries) * (repeats + 1),
        "hit_rate": hits / len(warm_all) if warm_all else 0.0,
        "p95_ms_cold": _p95(cold),
        "p95_ms_warm": _p95(warm_hit),
        "cached_in_collision": int(in_collision),
        "p95_ms_repeats": _p95(warm_all),
        "median_ms_cold": float(np.median(cold)) if cold else 0.0,
        "median_ms_warm": float(np.median(warm_hit)) if warm_hit else 0.0,
        "solved_cold": len(cold),
        "solved_repeats": len(warm_all),
        "rejected": cache.rejected,
        "stored": len(cache),
        "repeats": repeats,
        "perturb_rad": perturb,
    }


def _p95(values: list[float]) -> float:
    return float(np.percentile(values, 95)) if values else 0.0
