"""The simulated world (MuJoCo): build, reset, step, actuate, render.

``MUJOCO_GL`` is set to ``egl`` (headless) before MuJoCo is imported, unless the user chose one.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.state import CameraImage, Intrinsics, RobotState
from flexbt.sim.world import World

__all__ = ["CameraImage", "Intrinsics", "RobotHandle", "RobotState", "World"]
