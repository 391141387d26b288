"""CollisionChecker: Pinocchio + coal collision model of a robot among fixed obstacles.

Self-collision pairs are filtered once: pairs on one rigid body or on adjacent bodies, pairs an
SRDF disables, and pairs never (or always) in collision over seeded random samples, as MoveIt's
setup assistant does. The result is cached in memory and on disk, keyed by the model's content.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError, UnknownNameError
from flexbt.motion.obstacle import Obstacle
from flexbt.robot.model import RobotModel

_FILTER_VERSION = 5  # 3: "always" from real contacts, not margin hits; 4: convex meshes;
# 5: joints the config does not name held at neutral


@dataclass(frozen=True)
class PairFilterOptions:
    """How the self-collision pairs that never need checking are found (sampled configurations)."""

    samples: int = 4000
    seed: int = 0
    always_fraction: float = 0.95  # pairs colliding this often are treated as touching by design
    margin: float = 0.03  # a pair that comes this close in any sample is kept (rare contacts)


class CollisionChecker:
    """Collision checks of one robot against itself and its obstacles (Pinocchio and coal), with
    what it holds attached."""
    def __init__(self, robot: RobotModel, obstacles: list[Obstacle] | tuple[Obstacle, ...] = (),
                 filter_options: PairFilterOptions = PairFilterOptions(),
                 padding: float = 0.0) -> None:
        self.robot = robot
        self.model = robot.model
        self.n_robot_geoms = len(robot.collision_model.geometryObjects)
        self.self_pairs = self_collision_pairs(robot, filter_options)
        self.data = self.model.createData()
        self.padding = padding  # distance kept from obstacles (not between the robot's links)
        self._held: dict[str, tuple[Obstacle, str, pin.SE3, tuple[str, ...]]] = {}
        self._build(tuple(obstacles))
        self.checks = 0

    def _build(self, obstacles: tuple[Obstacle, ...]) -> None:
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

    def in_collision(self, q: np.ndarray) -> bool:
        self.checks += 1
        return pin.computeCollisions(self.model, self.data, self._broadphase, q, True)

    def is_valid(self, q: np.ndarray) -> bool:
        return not self.in_collision(q)

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Names of every pair in collision at ``q`` (for failure messages)."""
        pin.computeCollisions(self.model, self.data, self.geom_model, self.geom_data, q, False)
        objs = self.geom_model.geometryObjects
        out = []
        for k, pair in enumerate(self.geom_model.collisionPairs):
            if self.geom_data.collisionResults[k].isCollision():
                out.append((objs[pair.first].name, objs[pair.second].name))
        return out

    def describe_collision(self, q: np.ndarray) -> str:
        pairs = self.colliding_pairs(q)
        if not pairs:
            return "no collision"
        shown = ", ".join(f"{a} with {b}" for a, b in pairs[:3])
        more = f" and {len(pairs) - 3} more" if len(pairs) > 3 else ""
        return shown + more


# --- self-collision pair filtering -----------------------------------------------------------
_memory_cache: dict[str, list[tuple[int, int]]] = {}


def self_collision_pairs(robot: RobotModel, options: PairFilterOptions = PairFilterOptions()
                         ) -> list[tuple[int, int]]:
    key = _cache_key(robot, options)
    if key in _memory_cache:
        return _memory_cache[key]
    path = _cache_dir() / f"pairs-{key}.json"
    pairs = None
    try:
        pairs = [tuple(p) for p in json.loads(path.read_text())["pairs"]]
    except (OSError, ValueError, KeyError):
        pairs = _compute_pairs(robot, options)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps({"pairs": pairs}))
        except OSError:
            pass  # a read-only home: filtering again next time is only slower
    _memory_cache[key] = pairs  # type: ignore[assignment]
    return pairs  # type: ignore[return-value]


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "flexbt"


def _cache_key(robot: RobotModel, options: PairFilterOptions) -> str:
    h = hashlib.sha256()
    h.update(Path(robot.spec.model_path).read_bytes())
    if robot.spec.srdf_path is not None:
        h.update(Path(robot.spec.srdf_path).read_bytes())
    h.update(repr((_FILTER_VERSION, options)).encode())
    return h.hexdigest()[:20]


def _adjacent(model: pin.Model, a: int, b: int) -> bool:
    return a == b or model.parents[a] == b or model.parents[b] == a


def _compute_pairs(robot: RobotModel, options: PairFilterOptions) -> list[tuple[int, int]]:
    model, gm = robot.model, robot.collision_model.copy()
    objs = gm.geometryObjects
    # The fingers touch each other by design (a closed gripper); the gripper is not planned.
    fingers = {int(robot.model.getJointId(j)) for j in
               (robot.spec.gripper.joints if robot.spec.gripper else ())}
    candidates = [(i, j) for i in range(len(objs)) for j in range(i + 1, len(objs))
                  if not _adjacent(model, objs[i].parentJoint, objs[j].parentJoint)
                  and not {objs[i].parentJoint, objs[j].parentJoint} <= fingers]
    if robot.spec.srdf_path is not None:
        gm.removeAllCollisionPairs()
        for i, j in candidates:
            gm.addCollisionPair(pin.CollisionPair(i, j))
        pin.removeCollisionPairs(model, gm, str(robot.spec.srdf_path), False)
        candidates = [(p.first, p.second) for p in gm.collisionPairs]
    gm.removeAllCollisionPairs()
    for i, j in candidates:
        gm.addCollisionPair(pin.CollisionPair(i, j))
    # two counts: how often a pair comes within the margin (ever: it may collide), and how
    # often it is in real contact (nearly always: touching by design). A pair that is always
    # near but only sometimes in contact does collide: it is kept.
    near_data, touch_data, data = pin.GeometryData(gm), pin.GeometryData(gm), model.createData()
    for request in near_data.collisionRequests:
        request.security_margin = options.margin
    rng = np.random.default_rng(options.seed)
    near = np.zeros(len(candidates), int)
    touch = np.zeros(len(candidates), int)
    # joints the config does not name (a URDF's jaws with no actuator, a hand's fingers) stay
    # where the model puts them: links they carry that touch there touch by design
    named = np.concatenate([robot.arm_idx, robot.base_idx, robot.head_idx, robot.grip_idx])
    still = np.setdiff1d(np.arange(model.nq), named.astype(int))
    neutral = pin.neutral(model)
    for _ in range(options.samples):
        q = robot.random_configuration(rng)
        q[still] = neutral[still]
        pin.computeCollisions(model, data, gm, near_data, q, False)
        pin.computeCollisions(model, data, gm, touch_data, q, False)
        near += [near_data.collisionResults[k].isCollision() for k in range(len(candidates))]
        touch += [touch_data.collisionResults[k].isCollision() for k in range(len(candidates))]
    keep = (near > 0) & (touch < options.always_fraction * options.samples)
    return [pair for pair, k in zip(candidates, keep, strict=True) if k]
