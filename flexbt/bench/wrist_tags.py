"""The wrist camera at the pre-grasp pose, for ``flexbt bench perceive``: over each object the
arm is put where the grasp skill's approach ends (straight above it, tool down, at the approach
height), the wrist camera looks, and its tag reading and pose are scored against ground truth.

The arm is set there directly (a reset, not a motion: what is scored is the view, not the way
there), from the station's base pose, by IK among the fixtures.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from flexbt.builtin_skills.grasp import APPROACH
from flexbt.builtin_skills.manipulation import GRIP_BELOW_TOP
from flexbt.motion.frames import DOWN
from flexbt.motion.pipeline import MotionPipeline
from flexbt.perception.session import PerceptionSession
from flexbt.sim import World
from flexbt.sim.truth import GroundTruth

_STATIONS = ("station_a", "station_b")


def rotation_error(rotation: np.ndarray, quaternion: np.ndarray) -> float:
    """The angle (rad) between a measured rotation and a true one (w, x, y, z)."""
    true = np.empty(9)
    mujoco.mju_quat2Mat(true, quaternion)
    cos = (np.trace(rotation.T @ true.reshape(3, 3)) - 1) / 2
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


def wrist_at_pregrasp(world: World, session: PerceptionSession, scenes: int, seed: int
                      ) -> dict[str, object]:
    """``scenes`` seeded scenes, each object of the station's in turn."""
    pipeline = MotionPipeline(world)
    truth, db = GroundTruth(world), world.scene.objects
    tries = reads = 0
    pos_err, rot_err, unreached = [], [], 0
    misses: list[str] = []
    for k in range(scenes):
        station = world.scene.location(_STATIONS[k % 2])
        world.reset(seed + k, base_pose=station.base_pose, arm_pose="stow")
        for name, pose in truth.object_poses().items():  # this scene's, before the arm moves
            spec = db.get(name)
            if spec.tag is None or not station.contains_xy(pose.position[:2]):
                continue
            world.reset(seed + k, base_pose=station.base_pose, arm_pose="stow")
            top = float(pose.position[2]) + spec.height / 2
            target = pin.SE3(DOWN, np.array([*pose.position[:2], top - GRIP_BELOW_TOP + APPROACH]))
            ik = pipeline.solve_ik(world.robot.state(), target, free_axis=True)
            if not ik.success:
                unreached += 1
                continue
            world.robot.reset_to(np.array(station.base_pose), ik.q_arm)
            mujoco.mj_forward(world.model, world.data)
            look = session.look("wrist")
            tries += 1
            seen = [d for d in look.detections if d.name == name and d.tag == spec.tag]
            if not seen:
                misses.append(f"seed {seed + k}: {name}")
                continue
            reads += 1
            pos_err.append(float(np.linalg.norm(seen[0].position - pose.position)))
            if seen[0].rotation is not None:
                rot_err.append(rotation_error(seen[0].rotation, pose.quaternion))
    return {
        "wrist_tag_read_rate": reads / tries if tries else 0.0,
        "wrist_pos_err_median_mm": float(np.median(pos_err) * 1000) if pos_err else None,
        "wrist_rot_err_median_deg": float(np.degrees(np.median(rot_err))) if rot_err else None,
        "wrist_pos_err_p95_mm": float(np.percentile(pos_err, 95) * 1000) if pos_err else None,
        "wrist_rot_err_p95_deg": float(np.degrees(np.percentile(rot_err, 95)))
        if rot_err else None,
        "wrist_looks": tries,
        "wrist_unreached": unreached,
        "wrist_misses": misses[:20],
    }
