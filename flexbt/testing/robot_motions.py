"""Random plans of a robot's arm executed in MuJoCo: the planner's paths free of contact in the
simulator, and the servos tracking them (``flexbt robots check --plans N``)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from flexbt.motion.config import load_motion_config
from flexbt.motion.executor import MotionStatus, TrajectoryExecutor
from flexbt.motion.pipeline import MotionPipeline
from flexbt.testing.robot_check import Clearance

_GOAL_TRIES = 500
PLAN_TIME = 2.0  # s per plan
REACH = 1.2      # rad (m for a slide) each joint's goal lies at most from its start
# m a goal keeps from anything in MuJoCo: the servos settle a few mrad off a goal (an xArm7 goal
# 0.0 mm above the floor touched it by 0.1 mm when reached, and the arm, resting in contact, had
# every later start refused as in collision)
GOAL_MARGIN = 0.005


def random_goal(clear: Clearance, start: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                rng: np.random.Generator) -> np.ndarray | None:
    """A configuration clear of the robot itself and of what it stands on (by ``clear``'s
    margin), each joint up to ``REACH`` from ``start`` (a goal a turn away may lie behind the
    floor: unreachable, and no test of the paths) (None: none found)."""
    for _ in range(_GOAL_TRIES):
        q = np.clip(start + rng.uniform(-REACH, REACH, start.shape), lower, upper)
        if clear(q):
            return q
    return None


def random_plans(world: Any, model: Any, plans: int, seed: int = 0) -> dict[str, Any]:
    """``plans`` motions, each from where the arm is to a random clear goal, planned and run:
    how many were planned, ran to their goal, and touched anything in MuJoCo on the way (a
    link the arm moves in contact), and the largest tracking error."""
    spec = world.robot.spec
    lower = np.where(np.isfinite(spec.arm.lower), spec.arm.lower, -np.pi)
    upper = np.where(np.isfinite(spec.arm.upper), spec.arm.upper, np.pi)
    config = load_motion_config(spec.motion_config)
    # what the paths touch is checked here, not how fast they are found: a longer budget
    config = replace(config, planner=replace(config.planner, time_limit=PLAN_TIME))
    clear = Clearance(world, model, GOAL_MARGIN)
    pipeline = MotionPipeline(world, config=config)
    rng = np.random.default_rng(seed)
    planned = done = touched = 0
    worst, reasons = 0.0, []
    for _ in range(plans):
        goal = random_goal(clear, world.robot.state().q_arm, lower, upper, rng)
        if goal is None:
            reasons.append("no clear goal found")
            continue
        motion = pipeline.plan_to_joints(world.robot.state(), goal)
        if not motion.success:
            reasons.append(motion.reason)
            continue
        planned += 1
        ex = TrajectoryExecutor(world, world.robot, motion.trajectory, pipeline.limits)
        ex.start()
        hit = False
        while ex.status == MotionStatus.RUNNING:
            world.step(5)
            hit = hit or clear.touching(world.data)
        touched += hit
        done += ex.status == MotionStatus.SUCCEEDED
        worst = max(worst, ex.max_tracking_error)
        if ex.status != MotionStatus.SUCCEEDED:
            reasons.append(ex.reason)
    return {"plans": plans, "plans_planned": planned, "plans_executed": done,
            "plans_in_collision": touched, "plan_tracking_err_max_rad": worst,
            "plan_failures": reasons[:5]}
