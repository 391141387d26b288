"""``flexbt bench plan --suite mbm``: OMPL planning with flexbt's collision checker, per problem."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flexbt.bench.mbm import default_mbm_dir, load_problems, panda_spec
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.planner import ArmPlanner, Plan, PlannerOptions
from flexbt.robot.model import RobotModel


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


def bench_mbm(mbm_dir: Path | None = None, options: PlannerOptions | None = None,
              scenes: list[str] | None = None, limit: int | None = None) -> dict[str, object]:
    options = options or PlannerOptions()
    mbm_dir = Path(mbm_dir) if mbm_dir else default_mbm_dir()
    robot = RobotModel(panda_spec(mbm_dir))
    problems = load_problems(mbm_dir, scenes, limit)
    plans, per_scene = [], {}
    for k, problem in enumerate(problems):
        checker = CollisionChecker(robot, problem.obstacles)
        q = robot.neutral()
        idx = robot.arm_idx

        def valid(qa: np.ndarray, q=q, idx=idx, checker=checker) -> bool:
            q[idx] = qa
            return checker.is_valid(q)

        planner = ArmPlanner(valid, np.array(robot.spec.arm.lower),
                             np.array(robot.spec.arm.upper),
                             PlannerOptions(**{**options.__dict__, "seed": options.seed + k}))
        plan = planner.plan(problem.start, problem.goal)
        plans.append(plan)
        per_scene.setdefault(problem.scene, []).append(plan)
    result = summarize(plans)
    result["scenes"] = {name: summarize(p) for name, p in per_scene.items()}
    result["failures"] = [f"{pr.scene}/{pr.index}: {pl.reason}"
                          for pr, pl in zip(problems, plans, strict=True) if not pl.success][:20]
    return result
