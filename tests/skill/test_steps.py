"""Steps: a guarded move stops on contact and counts as done."""

import numpy as np

from flexbt.motion.status import MotionStatus
from flexbt.skill.steps import Steps
from flexbt.trees.context import skill_context


def test_a_guarded_move_stops_on_contact_gently(world):
    world.place_body("cart", 0.5, 0.0)  # its top 0.2 m under the hand, unknown to the planner
    world.step(100)  # past the reset's transient
    ctx = skill_context(world)
    s = Steps(ctx, [])
    s.steps = [("descend", s.move(lambda: ctx.motion.plan_cartesian(
                   ctx.robot.state(), [0, 0, -1], 0.16))),
               ("touch", s.move(lambda: ctx.motion.plan_cartesian(
                   ctx.robot.state(), [0, 0, -1], 0.08, 0.1), guard=4.0))]
    tare = world.robot.wrist_force().copy()
    peak, outcome = 0.0, MotionStatus.RUNNING
    for _ in range(1000):
        outcome = s.run()
        peak = max(peak, float(np.linalg.norm(world.robot.wrist_force() - tare)))
        if outcome != MotionStatus.RUNNING:
            break
        world.step(10)
    assert outcome == MotionStatus.SUCCEEDED, s.reason
    tcp, _ = world.robot.tcp_pose()
    assert 0.605 < tcp[2] < 0.64 and peak < 20.0  # on the cart's top, not through it, and gently
