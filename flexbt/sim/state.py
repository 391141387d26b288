"""Plain values the simulator reports: robot state and camera images."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RobotState:
    """What the robot knows about itself (joint encoders, odometry, forward kinematics)."""

    time: float
    q_arm: np.ndarray
    dq_arm: np.ndarray
    base_pose: np.ndarray      # x, y, yaw (world)
    base_velocity: np.ndarray  # vx, vy, wz (world)
    gripper_width: float
    q_head: np.ndarray
    tcp_position: np.ndarray   # world
    tcp_rotation: np.ndarray   # 3x3, world


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics (OpenCV convention: x right, y down, z forward; pixel centres)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def matrix(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def back_project(self, us: np.ndarray, vs: np.ndarray, z: np.ndarray, cam_rot: np.ndarray,
                     cam_pos: np.ndarray) -> np.ndarray:
        """World points (n x 3) of pixels ``us``, ``vs`` at depths ``z``, for a camera at
        ``cam_rot``, ``cam_pos`` (OpenCV axes)."""
        rays = np.stack([(us - self.cx) / self.fx, (vs - self.cy) / self.fy, np.ones_like(z)], 1)
        return (rays * z[:, None]) @ cam_rot.T + cam_pos

    @classmethod
    def from_fovy(cls, width: int, height: int, fovy_deg: float) -> Intrinsics:
        f = 0.5 * height / np.tan(np.radians(fovy_deg) / 2)
        return cls(width, height, f, f, (width - 1) / 2, (height - 1) / 2)


@dataclass(frozen=True)
class CameraImage:
    """A rendered image: RGB, metric depth, intrinsics and the time it was taken."""

    camera: str
    time: float
    rgb: np.ndarray                # HxWx3 uint8
    depth: np.ndarray | None       # HxW float32, metres along the optical axis
    intrinsics: Intrinsics
