"""CollisionChecker: Pinocchio + coal collision model of a robot among fixed obstacles, checking
the self-collision pairs :mod:`flexbt.robot.self_pairs` keeps."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError, UnknownNameError
from flexbt.motion.obstacle import Obstacle
from flexbt.robot.model import RobotModel
from flexbt.robot.self_pairs import PairFilterOptions, self_collision_pairs

_BUILT_KEPT = 4  # obstacle sets whose models are kept for reuse


class CollisionChecker:
    """Collision checks of one robot against itself and its obstacles (Pinocchio and coal), with
    what it holds attached."""
    def __init__(self, robot: RobotModel, obstacles: list[Obstacle] | tuple[Obstacle, ...] = (),
                 filter_options: PairFilterOptions | None = None,
                 padding: float = 0.0) -> None:
        self.robot = robot
        self.model = robot.model
        self.n_robot_geoms = len(robot.collision_model.geometryObjects)
        self.self_pairs = self_collision_pairs(robot, filter_options or PairFilterOptions())
        self.data = self.model.createData()
        self.padding = padding  # distance kept from obstacles (not between the robot's links)
        self._held: dict[str, tuple[Obstacle, str, pin.SE3, tuple[str, ...]]] = {}
        # the last few obstacle sets built (a query's perceived objects come and go): building
        # one costs milliseconds, and the next query most often asks for the same again
        self._built: OrderedDict[tuple[Obstacle, ...], tuple] = OrderedDict()
        self._build(tuple(obstacles))
        self.checks = 0

    def _build(self, obstacles: tuple[Obstacle, ...]) -> None:
        built = self._built.get(obstacles)
        if built is not None:
            self._built.move_to_end(obstacles)
            self.geom_model, self.geom_data, self._broadphase, attached = built
            self.obstacles, self.attached = obstacles, dict(attached)
            return
        self.geom_model = self.robot.collision_model.copy()
        self.obstacles = obstacles
        for obs in self.obstacles:
            self.geom_model.addGeometryObject(
                pin.GeometryObject(f"obstacle/{obs.name}", 0, 0, obs.placement(), obs.geometry()))
        for i, j in self.self_pairs:
            self.geom_model.addCollisionPair(pin.CollisionPair(i, j))
        moved = self._moved_geoms()
        for j in range(self.n_robot_geoms, len(self.geom_model.geometryObjects)):
            for i in moved:
                self.geom_model.addCollisionPair(pin.CollisionPair(i, j))
        self.attached: dict[str, int] = {}
        for name, (shape, frame, placement, touching) in self._held.items():
            self._attach(name, shape, frame, placement, touching)
        self._rebuild_data()

    def _remember(self) -> None:
        self._built[self.obstacles] = (self.geom_model, self.geom_data, self._broadphase,
                                       dict(self.attached))
        while len(self._built) > _BUILT_KEPT:
            self._built.popitem(last=False)

    def _moved_geoms(self) -> list[int]:
        """The robot's shapes some joint of its config moves (arm, base, head, gripper): the
        others (its root, wheels or a hand the config leaves alone) stand where they stand, and
        touch the floor or not whatever is planned."""
        robot, model = self.robot, self.model
        named_q = set(np.concatenate([robot.arm_idx, robot.base_idx, robot.head_idx,
                                      robot.grip_idx]).astype(int).tolist())
        named = {j for j in range(1, model.njoints) if model.idx_qs[j] in named_q}
        out = []
        for i, obj in enumerate(self.robot.collision_model.geometryObjects):
            j = obj.parentJoint
            while j != 0 and j not in named:
                j = model.parents[j]
            if j != 0:
                out.append(i)
        return out

    # --- obstacles that come and go (a tool set in its stand) ---------------------------------
    def add_obstacle(self, obstacle: Obstacle) -> None:
        if any(o.name == obstacle.name for o in self.obstacles):
            raise FlexbtError(f"obstacle '{obstacle.name}' is already there")
        self._build((*self.obstacles, obstacle))

    def remove_obstacle(self, name: str) -> None:
        names = [o.name for o in self.obstacles]
        if name not in names:
            raise UnknownNameError("obstacle", name, names)
        self._build(tuple(o for o in self.obstacles if o.name != name))

    @contextmanager
    def with_obstacles(self, obstacles: list[Obstacle]) -> Iterator[None]:
        """For a moment (a check of a grasp among its neighbours), with these obstacles too."""
        before = self.obstacles
        self._build((*before, *obstacles))
        try:
            yield
        finally:
            self._build(before)

    # --- a held object ------------------------------------------------------------------------
    def attach(self, name: str, shape: Obstacle, frame: str, placement: pin.SE3,
               touching: tuple[str, ...] = ()) -> None:
        """Carry an object: ``shape`` at ``placement`` in the robot's ``frame`` (the TCP, say).

        It is checked against the world and against the robot, except the geometries named in
        ``touching`` (the fingers and pads that hold it).
        """
        if name in self.attached:
            raise FlexbtError(f"'{name}' is already attached; attached: {', '.join(self.attached)}")
        self._attach(name, shape, frame, placement, touching)
        self._held[name] = (shape, frame, placement, touching)
        self._built.clear()  # every model built before holds the hand empty
        self._rebuild_data()

    def _attach(self, name: str, shape: Obstacle, frame: str, placement: pin.SE3,
                touching: tuple[str, ...]) -> None:
        fid = self.robot.frame_id(frame)
        f = self.model.frames[fid]
        objs = self.geom_model.geometryObjects
        names = [o.name for o in objs[:self.n_robot_geoms]]
        for t in touching:
            if t not in names:
                raise UnknownNameError("robot geometry", t, names)
        gid = self.geom_model.addGeometryObject(pin.GeometryObject(
            f"attached/{name}", f.parentJoint, f.parentJoint, f.placement * placement,
            shape.geometry()))
        parent_joint = f.parentJoint
        objs = self.geom_model.geometryObjects
        for i in range(gid):
            if i < self.n_robot_geoms:
                if objs[i].name in touching or objs[i].parentJoint == parent_joint:
                    continue
            elif objs[i].name.startswith("attached/"):
                continue
            self.geom_model.addCollisionPair(pin.CollisionPair(i, gid))
        self.attached[name] = gid

    def detach(self, name: str) -> None:
        if name not in self.attached:
            raise UnknownNameError("attached object", name, self.attached)
        gid = self.attached.pop(name)
        del self._held[name]
        self.geom_model.removeGeometryObject(f"attached/{name}")
        # indices above the removed one shift down by one
        self.attached = {k: (v - 1 if v > gid else v) for k, v in self.attached.items()}
        self._built.clear()
        self._rebuild_data()

    def _rebuild_data(self) -> None:
        self.geom_data = pin.GeometryData(self.geom_model)
        if self.padding:
            objs = self.geom_model.geometryObjects
            for k, pair in enumerate(self.geom_model.collisionPairs):
                if "obstacle/" in (objs[pair.first].name[:9], objs[pair.second].name[:9]):
                    self.geom_data.collisionRequests[k].security_margin = self.padding
        # a broad phase (coal's dynamic AABB tree) over the same pairs, margins and all: the
        # same answers, without the narrow phase for pairs whose boxes are apart
        self._broadphase = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(
            self.model, self.geom_model, self.geom_data)
        self._remember()

    def in_collision(self, q: np.ndarray) -> bool:
        self.checks += 1
        return pin.computeCollisions(self.model, self.data, self._broadphase, q, True)

    def is_valid(self, q: np.ndarray) -> bool:
        return not self.in_collision(q)

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Names of every pair in collision at ``q`` (for failure messages)."""
        pin.computeCollisions(self.model, self.data, self.geom_model, self.geom_data, q, False)
        objs = self.geom_model.geometryObjects
        # each attribute read fetches the whole vector: once, not once per pair
        results = self.geom_data.collisionResults
        return [(objs[pair.first].name, objs[pair.second].name)
                for pair, result in zip(self.geom_model.collisionPairs, results, strict=True)
                if result.isCollision()]

    def describe_collision(self, q: np.ndarray) -> str:
        pairs = self.colliding_pairs(q)
        if not pairs:
            return "no collision"
        shown = ", ".join(f"{a} with {b}" for a, b in pairs[:3])
        more = f" and {len(pairs) - 3} more" if len(pairs) > 3 else ""
        return shown + more


# --- self-collision pair filtering -----------------------------------------------------------
