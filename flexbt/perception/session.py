"""PerceptionSession: one robot's cameras, posed from its joint readings, feeding a world model.

It is given a camera source (images and mountings: :class:`~flexbt.sim.cameras.RobotCameras`),
the robot's readings and the scene's description, never the world: what it knows of where things
are comes from the images alone.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from flexbt.errors import ConfigError
from flexbt.events import EventBus, LookEvent
from flexbt.perception.camera import CameraModel
from flexbt.perception.detection import Detection
from flexbt.perception.perceiver import Perceiver
from flexbt.perception.view_check import ViewCheck
from flexbt.perception.world_model import WorldModel, describe
from flexbt.robot.model import RobotModel
from flexbt.scene.spec import SceneSpec
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.state import CameraImage


class CameraSource(Protocol):
    """Where images come from: rendered (the simulation) or, one day, a driver."""

    @property
    def description(self) -> mujoco.MjModel: ...  # camera mountings and fields of view

    @property
    def prefix(self) -> str: ...

    def mj_name(self, role: str) -> str: ...

    def render(self, role: str, width: int | None = None, height: int | None = None,
               depth: bool | None = None) -> CameraImage: ...


@dataclass(frozen=True)
class Look:
    """One picture and what was detected in it."""

    camera: str
    image: CameraImage
    detections: list[Detection]
    render_ms: float
    detect_ms: float


class PerceptionSession:
    """A robot's looks: each renders a camera, detects objects and updates the world model."""

    def __init__(self, cameras: CameraSource, robot: RobotHandle, scene: SceneSpec,
                 model: RobotModel | None = None, events: EventBus | None = None) -> None:
        if scene.objects is None:
            raise ConfigError(f"scene '{scene.name}' has no object database to perceive with; "
                              f"add 'objects:' to {scene.config_path}")
        self.cameras = cameras
        self.robot = robot
        self.model = model or RobotModel(self.robot.spec)
        self.events = events or EventBus()
        self.perceiver = Perceiver(scene.objects)
        self.world_model = WorldModel()
        self.held: Callable[[], str | None] = lambda: None  # the object in the hand: kept
        self._cameras: dict[str, CameraModel] = {}

    def camera(self, role: str) -> CameraModel:
        if role not in self._cameras:
            self._cameras[role] = CameraModel(self.cameras.description,
                                              self.cameras.mj_name(role), self.model,
                                              self.cameras.prefix)
        return self._cameras[role]

    def look(self, role: str = "head", width: int | None = None, height: int | None = None,
             fold: bool = True) -> Look:
        """One image from the camera ``role`` and its detections, folded into the world model
        (``fold=False``: only compared with it, as a glance while the arm is in view, whose
        partly hidden objects are no evidence to believe)."""
        state = self.robot.state()
        q = self.model.state_configuration(state)
        t0 = time.perf_counter()
        image = self.cameras.render(role, width, height, depth=True)
        render_ms = (time.perf_counter() - t0) * 1000
        pose = self.camera(role).pose(q)
        detections = self.perceiver.detect(image, pose)
        changed, self.world_model.forgotten = [], []
        if fold:
            view = ViewCheck(image, pose)
            changed = self.world_model.update(
                detections, lambda o: view.in_view(o.position, 0.5 * float(np.linalg.norm(
                    o.size))), self.held())
        look = Look(role, image, detections, render_ms, self.perceiver.last_timing_ms)
        self.events.emit(LookEvent(look, changed, self.world_model))
        return look

    @staticmethod
    def missing(role: str, name: str | None = None, cls: str | None = None,
                colour: str | None = None) -> str:
        return f"no {describe(name, cls, colour).removeprefix('the ')} in view of the {role} camera"
