"""CameraModel: where a camera is, from the robot's joint readings and its kinematics.

A robot camera's mounting (its parent link and the pose on it) comes from the robot description;
its world pose is the link's pose from Pinocchio at the reported configuration. A scene camera is
fixed (calibrated): its pose comes from the scene description. Poses are in OpenCV's convention
(x right, y down, z forward).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from flexbt.errors import ConfigError
from flexbt.robot.model import RobotModel

_GL_TO_CV = np.diag([1.0, -1.0, -1.0])


class CameraModel:
    """Where a camera is: its mounting and field of view, posed from the robot's joint readings."""
    def __init__(self, model: mujoco.MjModel, camera: str, robot: RobotModel | None = None,
                 prefix: str = "") -> None:
        cid = model.camera(camera).id
        self.name = camera
        quat = model.cam_quat[cid]
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, quat)
        self.mount = pin.SE3(rot.reshape(3, 3) @ _GL_TO_CV, model.cam_pos[cid].copy())
        self.fovy = float(model.cam_fovy[cid])
        body = model.body(model.cam_bodyid[cid]).name
        self.robot = robot if body.startswith(prefix) and prefix else None
        self.frame = None
        if self.robot is not None:
            self.frame = self.robot.frame_id(body[len(prefix):])
        else:  # a fixed (calibrated) camera: its mounting is its pose in the world
            if model.cam_bodyid[cid] != 0:
                raise ConfigError(f"camera '{camera}' rides on body '{body}', which is neither "
                                 "the world nor the robot's")
            self._fixed = self.mount

    def pose(self, q_full: np.ndarray | None = None) -> pin.SE3:
        """World pose of the camera (OpenCV axes) at the robot configuration ``q_full``."""
        if self.robot is None:
            return self._fixed
        return self.robot.frame_pose(q_full, self.frame) * self.mount
