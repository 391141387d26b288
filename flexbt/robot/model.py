"""RobotModel: Pinocchio's kinematic and collision model, from the file MuJoCo loads too.

Configuration vectors are Pinocchio's (``model.nq``); :meth:`RobotModel.configuration` builds one
from the parts a robot reports (base pose, arm, head, gripper).
"""

from __future__ import annotations

import contextlib
import io
import os
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from flexbt.errors import ModelError, UnknownNameError
from flexbt.robot.model_file import urdf_text
from flexbt.robot.spec import RobotSpec

_FRAME_PREFERENCE = (pin.FrameType.OP_FRAME, pin.FrameType.BODY, pin.FrameType.JOINT,
                     pin.FrameType.FIXED_JOINT)


class RobotModel:
    """A robot's Pinocchio model and collision geometry, with its part indices."""
    def __init__(self, spec: RobotSpec) -> None:
        self.spec = spec
        self.model, self.collision_model = _load(spec)
        self.data = self.model.createData()
        self.joint_names = [self.model.names[i] for i in range(1, self.model.njoints)]
        self.arm_idx = self._q_indices(spec.arm.joints)
        self.base_idx = self._q_indices(spec.base.joints) if spec.base else np.zeros(0, int)
        self.head_idx = self._q_indices(spec.head.joints) if spec.head else np.zeros(0, int)
        self.grip_idx = self._q_indices(spec.gripper.joints) if spec.gripper else np.zeros(0, int)
        self.tcp_frame = self.frame_id(spec.tcp)

    def _q_indices(self, joints: tuple[str, ...]) -> np.ndarray:
        out = []
        for name in joints:
            if not self.model.existJointName(name):
                raise UnknownNameError("joint", name, self.joint_names, str(self.spec.model_path))
            jid = self.model.getJointId(name)
            if self.model.nqs[jid] != 1:
                raise ModelError(f"{self.spec.model_path}: joint '{name}' has "
                                 f"{self.model.nqs[jid]} coordinates; flexbt needs 1-DoF joints")
            out.append(self.model.idx_qs[jid])
        return np.array(out, int)

    def frame_id(self, name: str) -> int:
        """A site, body or joint frame by name (a body and its joint may share a name)."""
        for kind in _FRAME_PREFERENCE:
            if self.model.existFrame(name, kind):
                return self.model.getFrameId(name, kind)
        frames = sorted({f.name for f in self.model.frames})
        raise UnknownNameError("frame", name, frames, str(self.spec.model_path))

    def neutral(self) -> np.ndarray:
        return pin.neutral(self.model)

    def configuration(self, q_arm: np.ndarray, base_pose: np.ndarray | None = None,
                      q_head: np.ndarray | None = None, gripper_width: float | None = None
                      ) -> np.ndarray:
        q = self.neutral()
        q[self.arm_idx] = q_arm
        if base_pose is not None and len(self.base_idx):
            q[self.base_idx] = base_pose
        if q_head is not None and len(self.head_idx):
            q[self.head_idx] = q_head
        if gripper_width is not None and len(self.grip_idx):
            q[self.grip_idx] = gripper_width / len(self.grip_idx)
        return q

    def state_configuration(self, state: Any) -> np.ndarray:
        """The full configuration for what a robot reports (a ``sim.state.RobotState``: arm,
        base, head and gripper readings)."""
        return self.configuration(state.q_arm, state.base_pose, state.q_head,
                                  state.gripper_width)

    def frame_pose(self, q: np.ndarray, frame: int | str) -> pin.SE3:
        fid = self.frame_id(frame) if isinstance(frame, str) else frame
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, fid).copy()

    def tcp_pose(self, q: np.ndarray) -> pin.SE3:
        return self.frame_pose(q, self.tcp_frame)

    def random_configuration(self, rng: np.random.Generator) -> np.ndarray:
        """Uniform within the joint ranges (unbounded joints in [-pi, pi], slides in [-2, 2] m)."""
        lo = np.where(np.isfinite(self.model.lowerPositionLimit), self.model.lowerPositionLimit,
                      -np.pi)
        hi = np.where(np.isfinite(self.model.upperPositionLimit), self.model.upperPositionLimit,
                      np.pi)
        return rng.uniform(lo, hi)


@contextlib.contextmanager
def _quiet_stdout():
    """Pinocchio's parsers print warnings on C++ stdout; keep the CLI's output clean."""
    fd = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                yield
        finally:
            os.dup2(fd, 1)
            os.close(fd)


def _load(spec: RobotSpec) -> tuple[pin.Model, pin.GeometryModel]:
    path = str(spec.model_path)
    try:
        with _quiet_stdout():
            if spec.model_format == "mjcf":
                model = pin.buildModelFromMJCF(path)
                geom = pin.buildGeomFromMJCF(model, path, pin.GeometryType.COLLISION)
            else:
                text = urdf_text(spec.model_path, spec.package_dirs)
                model = pin.buildModelFromXML(text)
                geom = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.COLLISION,
                                                   package_dirs=[str(d) for d in spec.package_dirs])
    except (ValueError, RuntimeError) as exc:
        raise ModelError(f"{path}: Pinocchio could not load the model: {exc}") from None
    if spec.hand is not None:
        model, geom = spec.hand.append(model, geom, _body_frame(model, spec.hand.at))
    if spec.mount is not None:
        w, x, y, z = spec.mount.quat
        _move_root(model, geom, pin.XYZQUATToSE3(np.array([*spec.mount.at, x, y, z, w])))
    return model, convex_meshes(geom)


def _body_frame(model: pin.Model, name: str) -> int:
    for kind in (pin.FrameType.BODY, pin.FrameType.FIXED_JOINT, pin.FrameType.OP_FRAME):
        if model.existFrame(name, kind):
            return model.getFrameId(name, kind)
    raise UnknownNameError("link", name, sorted({f.name for f in model.frames}), "hand.at")


def _move_root(model: pin.Model, geom: pin.GeometryModel, mount: pin.SE3) -> None:
    """Stand the robot at ``mount`` in the world: whatever hangs on the universe (the root
    link's frame and shapes, the first joints) is moved, as MuJoCo attaches the root there."""
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = mount * model.jointPlacements[j]
    for f in range(1, len(model.frames)):
        frame = model.frames[f]
        if frame.parentJoint == 0:
            frame.placement = mount * frame.placement
            model.frames[f] = frame
    for obj in geom.geometryObjects:
        if obj.parentJoint == 0:
            obj.placement = mount * obj.placement


def convex_meshes(geom: pin.GeometryModel) -> pin.GeometryModel:
    """Each collision mesh replaced by its convex hull, as MuJoCo collides it: whatever the
    simulator finds in contact, the planner does too (the exact mesh is smaller)."""
    for obj in geom.geometryObjects:
        shape = obj.geometry
        if isinstance(shape, coal.BVHModelBase) and shape.num_vertices >= 4:
            points = [np.array(p) for p in shape.vertices()]
            obj.geometry = coal.ConvexBase.convexHull(points, True, "Qt")
    return geom


def load_collision_geometry(robot: RobotModel, path: str) -> pin.GeometryModel:
    """Another collision model of the same robot (a spherized URDF, say), on its kinematics."""
    try:
        with _quiet_stdout():
            if str(path).endswith(".urdf"):
                return pin.buildGeomFromUrdf(robot.model, str(path), pin.GeometryType.COLLISION,
                                             package_dirs=[str(d) for d in
                                                           robot.spec.package_dirs])
            return pin.buildGeomFromMJCF(robot.model, str(path), pin.GeometryType.COLLISION)
    except (ValueError, RuntimeError) as exc:
        raise ModelError(f"{path}: Pinocchio could not load the collision model: {exc}") from None
