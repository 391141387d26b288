"""PerceptionSession: one robot's cameras, posed from its joint readings, feeding a world model."""

from __future__ import annotations

from dataclasses import dataclass

from flexbt.perception.camera import CameraModel
from flexbt.perception.detection import Detection
from flexbt.perception.perceiver import Perceiver
from flexbt.robot.model import RobotModel
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.state import CameraImage
from flexbt.sim.world import World
from flexbt.world_model import WorldModel, describe


@dataclass(frozen=True)
class Look:
    camera: str
    image: CameraImage
    detections: list[Detection]
    render_ms: float
    detect_ms: float


class PerceptionSession:
    def __init__(self, world: World, robot: RobotHandle | None = None,
                 model: RobotModel | None = None) -> None:
        if world.scene.objects is None:
            raise ValueError(f"scene '{world.scene.name}' has no object database")
        self.world = world
        self.robot = robot or world.robot
        self.model = model or RobotModel(self.robot.spec)
        self.perceiver = Perceiver(world.scene.objects)
        self.world_model = WorldModel()
        self._cameras: dict[str, CameraModel] = {}

    def camera(self, role: str) -> CameraModel:
        if role not in self._cameras:
            spec = self.robot.spec.camera(role)
            self._cameras[role] = CameraModel(self.world.model, self.robot.mj_name(spec.name),
                                              self.model, self.robot.prefix)
        return self._cameras[role]

    def look(self, role: str = "head", width: int | None = None, height: int | None = None
             ) -> Look:
        import time

        state = self.robot.state()
        q = self.model.configuration(state.q_arm, state.base_pose, state.q_head,
                                     state.gripper_width)
        t0 = time.perf_counter()
        image = self.world.render(role, width, height, depth=True)
        render_ms = (time.perf_counter() - t0) * 1000
        detections = self.perceiver.detect(image, self.camera(role).pose(q))
        changed = self.world_model.update(detections)
        look = Look(role, image, detections, render_ms, self.perceiver.last_timing_ms)
        self.world.events.emit("look", look=look, changed=changed, world_model=self.world_model)
        return look

    @staticmethod
    def missing(role: str, name: str | None = None, cls: str | None = None,
                colour: str | None = None) -> str:
        return f"no {describe(name, cls, colour).removeprefix('the ')} in view of the {role} camera"
