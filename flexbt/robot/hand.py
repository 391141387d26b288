"""HandSpec: an MJCF hand (jaws, pads, a camera) that a robot config attaches to a link of an arm
whose description has none (a URDF ending at its flange), in MuJoCo and in Pinocchio alike.

The hand's names get a prefix (``hand/`` by default) in both, as MuJoCo's attach gives them: the
config names its joints, actuator, pads and TCP with it (``hand/finger_left``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from flexbt.errors import ModelError, UnknownNameError


@dataclass(frozen=True)
class HandSpec:
    """Where a hand goes: its MJCF file, the arm's link it is bolted to, its pose there (w, x,
    y, z quaternion) and the prefix of its names."""

    model_path: Path
    at: str
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    prefix: str = "hand/"

    def __post_init__(self) -> None:
        if not self.prefix:
            raise ModelError("hand: prefix must not be empty (MuJoCo's attach needs one)")
        if abs(float(np.linalg.norm(self.quat)) - 1.0) > 1e-6:
            raise ModelError(f"hand: quat {self.quat} is not a unit quaternion")

    def _top_body(self, spec: mujoco.MjSpec) -> mujoco.MjsBody:
        bodies = [b for b in spec.worldbody.bodies]
        if len(bodies) != 1:
            raise ModelError(f"{self.model_path}: a hand file holds one top body (the hand), "
                             f"not {len(bodies)}")
        return bodies[0]

    def attach(self, robot: mujoco.MjSpec) -> None:
        """Bolt the hand onto the arm's link in ``robot`` (its tendons, equalities, actuators
        and contact exclusions come with it)."""
        parent = robot.body(self.at)
        if parent is None:
            raise UnknownNameError("link", self.at, [b.name for b in robot.bodies if b.name],
                                   "hand.at")
        try:
            child = mujoco.MjSpec.from_file(str(self.model_path))
        except ValueError as exc:
            raise ModelError(f"{self.model_path}: MuJoCo could not load the hand: {exc}") from None
        frame = parent.add_frame(pos=list(self.pos), quat=list(self.quat))
        frame.attach_body(self._top_body(child), self.prefix, "")

    def append(self, model: pin.Model, geom: pin.GeometryModel, frame: int
               ) -> tuple[pin.Model, pin.GeometryModel]:
        """The arm's Pinocchio model and collision geometry with the hand on frame ``frame``,
        its names prefixed as MuJoCo's are."""
        path = str(self.model_path)
        try:
            hand = pin.buildModelFromMJCF(path)
            shapes = pin.buildGeomFromMJCF(hand, path, pin.GeometryType.COLLISION)
        except (ValueError, RuntimeError) as exc:
            raise ModelError(f"{path}: Pinocchio could not load the hand: {exc}") from None
        for j in range(1, hand.njoints):
            hand.names[j] = self.prefix + hand.names[j]
        for f in range(1, len(hand.frames)):
            named = hand.frames[f]
            named.name = self.prefix + named.name
            hand.frames[f] = named
        for obj in shapes.geometryObjects:
            obj.name = self.prefix + obj.name
        w, x, y, z = self.quat
        placement = pin.XYZQUATToSE3(np.array([*self.pos, x, y, z, w]))
        try:
            return pin.appendModel(model, hand, geom, shapes, frame, placement)
        except ValueError as exc:  # a body and a joint of one name, say: Pinocchio's frames
            raise ModelError(f"{path}: Pinocchio could not attach the hand ({exc}); give its "
                             "bodies and joints different names") from None
