"""Self-collision pairs of a robot that need checking, found once as MoveIt's setup assistant
finds them: pairs on one rigid body or on adjacent bodies, pairs an SRDF disables, and pairs never
(or always: touching by design) in contact over seeded random samples. The result is cached in
memory and on disk, keyed by the model's content. The planner checks these pairs; the simulator
leaves out the others (:func:`flexbt.sim.builder.unchecked_link_pairs`).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from flexbt.paths import cache_path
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


_memory_cache: dict[str, list[tuple[int, int]]] = {}


def self_collision_pairs(robot: RobotModel, options: PairFilterOptions = PairFilterOptions()
                         ) -> list[tuple[int, int]]:
    key = _cache_key(robot, options)
    if key in _memory_cache:
        return _memory_cache[key]
    path = cache_path(f"pairs-{key}.json")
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
        # the results fetched once per sample: indexing the attribute fetches the whole vector
        near += [r.isCollision() for r in near_data.collisionResults]
        touch += [r.isCollision() for r in touch_data.collisionResults]
    keep = (near > 0) & (touch < options.always_fraction * options.samples)
    return [pair for pair, k in zip(candidates, keep, strict=True) if k]
