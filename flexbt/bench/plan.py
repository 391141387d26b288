"""``flexbt bench plan --suite mbm``: OMPL planning with flexbt's collision checker, per problem."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from flexbt.bench.mbm import default_mbm_dir, default_problems, load_problems, panda_spec
from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.planner import ArmPlanner, Plan, PlannerOptions, path_states
from flexbt.motion.spheres import SphereChecker, sure_or_exact
from flexbt.robot.model import RobotModel, load_collision_geometry
from flexbt.robot.spec import load_robot_spec


def summarize(plans: list[Plan]) -> dict[str, object]:
    solved = [p for p in plans if p.success]
    times = np.array([p.total_ms for p in solved]) if solved else np.zeros(1)
    return {
        "solved": len(solved),
        "total": len(plans),
        "median_ms": float(np.median(times)),
        "p95_ms": float(np.percentile(times, 95)),
        "median_simplify_ms": float(np.median([p.simplify_ms for p in solved] or [0.0])),
        "median_validate_ms": float(np.median([p.validate_ms for p in solved] or [0.0])),
        "median_path_length": float(np.median([p.length for p in solved] or [0.0])),
    }


CHECKERS = ("spheres", "meshes", "cover")


def bench_mbm(mbm_dir: Path | None = None, options: PlannerOptions | None = None,
              scenes: list[str] | None = None, limit: int | None = None,
              checker: str = "spheres", robot_config: str | None = None,
              problems_path: Path | None = None) -> dict[str, object]:
    """``checker``: ``spheres`` plans with the benchmark's spherized Panda on the compiled sphere
    checker (as VAMP does); ``meshes`` with Pinocchio + coal on the collision meshes; ``cover``
    with the sphere cover flexbt makes of the meshes, the meshes deciding where it meets
    something (what a robot with mesh geometry plans with). ``robot_config``: another robot
    (its arm joints named as the problems name them), planned in its own root frame, as the
    problems are written; ``problems_path``: a folder or archive of MoveIt scene/request pairs
    (default: the benchmark's Panda problems)."""
    if checker not in CHECKERS:
        raise FlexbtError(f"unknown checker '{checker}'; checkers are: {', '.join(CHECKERS)}")
    if robot_config is not None and checker == "spheres":
        raise FlexbtError("--checker spheres plans on the benchmark's spherized Panda only; with "
                          "--robot use --checker cover (flexbt's sphere cover) or meshes")
    options = options or PlannerOptions()
    # absolute: Pinocchio resolves mesh paths against its own working assumptions, not ours
    mbm_dir = (Path(mbm_dir) if mbm_dir else default_mbm_dir()).resolve()
    if robot_config is None:
        robot = RobotModel(panda_spec(mbm_dir))
    else:  # the problems are in the robot's own frame: wherever a cell mounts it, not here
        robot = RobotModel(replace(load_robot_spec(robot_config), mount=None))
    spheres = load_collision_geometry(robot, str(mbm_dir / "panda" / "panda_spherized.urdf")) \
        if checker == "spheres" else None
    source = Path(problems_path).resolve() if problems_path else default_problems(mbm_dir)
    problems = load_problems(source, scenes, limit, robot.spec.arm.joints)
    if not problems:
        raise FlexbtError(f"{source}: no problems selected")
    plans, per_scene, mesh_valid, rejected_by = [], {}, 0, {}
    lower, upper = np.array(robot.spec.arm.lower), np.array(robot.spec.arm.upper)
    for k, problem in enumerate(problems):
        exact = CollisionChecker(robot, problem.obstacles)
        q = robot.neutral()
        idx = robot.arm_idx

        def valid(qa: np.ndarray, q=q, idx=idx, checker=exact) -> bool:
            q[idx] = qa
            return checker.is_valid(q)

        opts = replace(options, seed=options.seed + k)
        if spheres is not None:
            fast = SphereChecker(robot, problem.obstacles, q, exact.self_pairs, spheres)
            planner = ArmPlanner(fast.is_valid, lower, upper, opts, fast.motion_valid)
        elif checker == "cover":
            state, edge = sure_or_exact(
                SphereChecker(robot, problem.obstacles, q, exact.self_pairs), valid)
            planner = ArmPlanner(state, lower, upper, opts, edge)
        else:
            planner = ArmPlanner(valid, lower, upper, opts)
        plan = planner.plan(problem.start, problem.goal)
        if plan.success and spheres is not None:
            rejected, pairs = _touching_links(plan.waypoints, valid, exact, q, idx,
                                              opts.validation_step)
            mesh_valid += not rejected
            for pair in pairs:
                rejected_by[pair] = rejected_by.get(pair, 0) + 1
        plans.append(plan)
        per_scene.setdefault(problem.scene, []).append(plan)
    result = summarize(plans)
    result["checker"] = checker
    if spheres is not None:
        # how many sphere-model paths the exact meshes also accept (the spheres are approximate)
        result["mesh_valid"] = int(mesh_valid)
        # what the meshes find touching on the paths they reject: paths per pair of links
        # (``obstacle`` for the scene's), most first
        result["mesh_rejected_by"] = dict(sorted(rejected_by.items(), key=lambda kv: -kv[1]))
    result["scenes"] = {name: summarize(p) for name, p in per_scene.items()}
    result["failures"] = [f"{pr.scene}/{pr.index}: {pl.reason}"
                          for pr, pl in zip(problems, plans, strict=True) if not pl.success][:20]
    return result


def _touching_links(waypoints: np.ndarray, valid: Callable[[np.ndarray], bool],
                    exact: CollisionChecker, q: np.ndarray,
                    idx: np.ndarray, step: float) -> tuple[bool, set[str]]:
    """Does the exact checker reject a path (checked every ``step`` rad), and the pairs of links
    ("a/b", sorted; ``obstacle`` for a scene object) it finds in contact along it."""
    frames = exact.model.frames
    names = {o.name: ("obstacle" if o.name.startswith("obstacle/") else frames[o.parentFrame].name)
             for o in exact.geom_model.geometryObjects}
    rejected, found = False, set()
    for _, state in path_states(waypoints, step):
        if valid(state):
            continue
        rejected = True
        q[idx] = state
        found |= {"/".join(sorted((names[x], names[y]))) for x, y in exact.colliding_pairs(q)}
    return rejected, found
