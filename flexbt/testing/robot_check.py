"""``flexbt robots check``: a robot config loaded in MuJoCo and Pinocchio, and what must agree
between them checked with figures: every link frame at random configurations, the planner's
collision shapes holding what MuJoCo collides, the self-collision pairs kept and dropped, the
limits, and the servos tracking a test motion. Each disagreement is a problem that says what to
fix."""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError, InvalidValueError


@dataclass(frozen=True)
class CheckOptions:
    """How hard to look: random configurations, their seed, the tolerances."""

    samples: int = 200
    seed: int = 0
    frame_tolerance: float = 1e-6       # m
    shape_tolerance: float = 1e-3       # m: a planner shape may be this much smaller
    tracking_tolerance: float = 0.05    # rad
    settle_s: float = 3.0
    plans: int = 0                      # random plans run in MuJoCo (0: none)

    def __post_init__(self) -> None:
        if self.samples < 1:
            raise InvalidValueError(f"samples {self.samples}: give at least 1")


def _joint_map(world: Any, model: Any) -> list[tuple[int, int]]:
    """(MuJoCo qpos address, Pinocchio q index) of each joint both know."""
    m, out = world.model, []
    for jid in range(1, model.model.njoints):
        name = world.robot.mj_name(model.model.names[jid])
        found = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
        if found >= 0 and model.model.nqs[jid] == 1:
            out.append((int(m.jnt_qposadr[found]), int(model.model.idx_qs[jid])))
    return out


def _frames(world: Any, model: Any, rng: np.random.Generator, opts: CheckOptions
            ) -> tuple[float, list[str]]:
    """The largest distance between a link's frame in MuJoCo and in Pinocchio."""
    m = world.model
    d = mujoco.MjData(m)  # a copy for kinematics: the world's own state is left as it is
    joints = _joint_map(world, model)
    bodies = [f.name for f in model.model.frames if f.type == pin.FrameType.BODY
              and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, world.robot.mj_name(f.name))
              >= 0]
    worst, where = 0.0, ""
    for _ in range(opts.samples):
        q = model.random_configuration(rng)
        d.qpos[:] = world.data.qpos
        for adr, k in joints:
            d.qpos[adr] = q[k]
        mujoco.mj_kinematics(m, d)
        for name in bodies:
            bid = m.body(world.robot.mj_name(name)).id
            err = float(np.linalg.norm(model.frame_pose(q, name).translation - d.xpos[bid]))
            if err > worst:
                worst, where = err, name
    problems = [] if worst <= opts.frame_tolerance else [
        f"frames: link '{where}' is {worst * 1000:.3f} mm apart in MuJoCo and Pinocchio: the "
        f"model file is read differently (fixed links fused? a joint's axis or origin?)"]
    return worst, problems


_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
_G = mujoco.mjtGeom


def _surface_points(m: mujoco.MjModel, d: mujoco.MjData, g: int) -> np.ndarray:
    """Points on what MuJoCo collides of geom ``g`` (world): a mesh's vertices (its convex hull's
    extreme points), a box's corners, the extremes of round shapes."""
    kind, size = int(m.geom_type[g]), m.geom_size[g]
    if kind == _G.mjGEOM_MESH:
        mesh = int(m.geom_dataid[g])
        local = m.mesh_vert[m.mesh_vertadr[mesh]:m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
    elif kind == _G.mjGEOM_BOX:
        local = _SIGNS * size
    elif kind in (_G.mjGEOM_SPHERE, _G.mjGEOM_ELLIPSOID):
        radii = size if kind == _G.mjGEOM_ELLIPSOID else np.repeat(size[0], 3)
        local = np.vstack([np.diag(radii), -np.diag(radii)])
    elif kind in (_G.mjGEOM_CYLINDER, _G.mjGEOM_CAPSULE):
        r, h = size[0], size[1] + (size[0] if kind == _G.mjGEOM_CAPSULE else 0.0)
        rim = [(x, y) for x, y in ((r, 0), (-r, 0), (0, r), (0, -r))]
        local = np.array([(x, y, z) for z in (-size[1], size[1]) for x, y in rim] +
                         [(0, 0, h), (0, 0, -h)])
    else:
        return np.zeros((0, 3))
    return np.asarray(local, float) @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]


def _planner_shapes(model: Any, q: np.ndarray) -> dict[str, list[tuple[Any, Any]]]:
    """The planner's collision shapes with their world placements, by the body they ride on."""
    import coal

    data, gdata = model.model.createData(), pin.GeometryData(model.collision_model)
    pin.forwardKinematics(model.model, data, q)
    pin.updateGeometryPlacements(model.model, data, model.collision_model, gdata)
    out: dict[str, list[tuple[Any, Any]]] = {}
    for k, obj in enumerate(model.collision_model.geometryObjects):
        body = model.model.frames[obj.parentFrame].name
        placement = gdata.oMg[k]
        out.setdefault(body, []).append(
            (obj.geometry, coal.Transform3s(placement.rotation, placement.translation)))
    return out


def _outside(points: np.ndarray, shapes: list[tuple[Any, Any]]) -> float:
    """How far the farthest point is outside every one of the shapes (0: all inside)."""
    import coal

    probe = coal.Sphere(1e-6)
    request, worst = coal.DistanceRequest(), 0.0
    for p in points:
        at = coal.Transform3s(np.eye(3), p)
        nearest = np.inf
        for shape, placement in shapes:
            result = coal.DistanceResult()
            nearest = min(nearest, coal.distance(probe, at, shape, placement, request, result))
            if nearest <= 0:
                break
        worst = max(worst, float(nearest))
    return worst


def _shapes(world: Any, model: Any, opts: CheckOptions) -> tuple[bool, list[str]]:
    """Does each body's planner geometry hold what MuJoCo collides on it (at the reset pose)?"""
    m, d, prefix = world.model, world.data, world.robot.prefix
    planner = _planner_shapes(model, model.state_configuration(world.robot.state()))
    problems, seen = [], set()
    for g in range(m.ngeom):
        body = m.body(m.geom_bodyid[g]).name
        if not body.startswith(prefix) or not (m.geom_contype[g] or m.geom_conaffinity[g]):
            continue
        name = body[len(prefix):]
        if name not in planner:
            if name not in seen:
                problems.append(f"collision: MuJoCo collides link '{name}', the planner has no "
                                f"shape on it: give it a collision element")
            seen.add(name)
            continue
        beyond = _outside(_surface_points(m, d, g), planner[name])
        if beyond > opts.shape_tolerance and name not in seen:
            seen.add(name)
            problems.append(f"collision: on link '{name}' MuJoCo collides {beyond * 1000:.1f} mm "
                            f"beyond the planner's shapes: the planner would let the arm touch "
                            f"there")
    return not problems, problems


def _dense_points(m: mujoco.MjModel, d: mujoco.MjData, g: int) -> np.ndarray:
    """:func:`_surface_points`, and, on round shapes, their rims and caps all round (a cover
    of spheres may hold a shape's extremes and still leave the curve between them out)."""
    kind, size = int(m.geom_type[g]), m.geom_size[g]
    if kind not in (_G.mjGEOM_SPHERE, _G.mjGEOM_CYLINDER, _G.mjGEOM_CAPSULE):
        return _surface_points(m, d, g)
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], 1)
    r = size[0]
    if kind == _G.mjGEOM_SPHERE:
        tilt = [np.cos(t) * ring + [0, 0, np.sin(t)] for t in np.linspace(-1.5, 1.5, 7)]
        local = r * np.vstack([*tilt, [[0, 0, 1], [0, 0, -1]]])
    else:
        h = size[1]
        zs = np.linspace(-h, h, 9)
        local = np.vstack([r * ring + [0, 0, z] for z in zs])
        if kind == _G.mjGEOM_CAPSULE:  # the caps' hemispheres
            caps = [r * (np.cos(t) * ring + [0, 0, np.sin(t)]) for t in np.linspace(0.3, 1.5, 5)]
            local = np.vstack([local, *[c + np.array([0, 0, h]) for c in caps],
                               *[c * [1, 1, -1] - [0, 0, h] for c in caps],
                               [[0, 0, h + r], [0, 0, -h - r]]])
        else:  # the end faces' rims are in the rings; their centres
            local = np.vstack([local, [[0, 0, h], [0, 0, -h]]])
    return np.asarray(local, float) @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]


def _spheres(world: Any, model: Any, opts: CheckOptions) -> tuple[bool | None, int, float,
                                                                   list[str]]:
    """Does the compiled checker's sphere cover hold what MuJoCo collides on every link the
    arm moves (at the reset pose: a link's spheres ride on it)? (None where there is no cover:
    the planner then checks the exact shapes.) Also the spheres' count and how far the
    farthest point lies outside them (m)."""
    from flexbt.motion.spheres import SphereChecker
    from flexbt.robot.self_pairs import self_collision_pairs

    q = model.state_configuration(world.robot.state())
    try:
        cover = SphereChecker(model, (), q, self_collision_pairs(model))
    except FlexbtError:
        return None, 0, 0.0, []
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, q)
    centres = np.array([data.oMi[int(j)].act(c) for j, c in
                        zip(cover.sphere_joint, cover.sphere_center, strict=True)])
    radii = cover.sphere_radius
    m, d = world.model, world.data
    arm = [m.joint(world.robot.mj_name(j)).id for j in world.robot.spec.arm.joints]
    moved = {int(m.jnt_bodyid[j]) for j in arm}
    for b in range(m.nbody):  # bodies are numbered parents first
        if int(m.body_parentid[b]) in moved:
            moved.add(b)
    worst, where = 0.0, ""
    for g in world.robot.geoms():
        if int(m.geom_bodyid[g]) not in moved or not (m.geom_contype[g] or m.geom_conaffinity[g]):
            continue
        points = _dense_points(m, d, g)
        gaps = np.linalg.norm(points[:, None, :] - centres[None], axis=2) - radii[None]
        beyond = float(np.max(np.min(gaps, axis=1), initial=0.0))
        if beyond > worst:
            worst, where = beyond, m.body(m.geom_bodyid[g]).name[len(world.robot.prefix):]
    ok = worst <= opts.shape_tolerance
    problems = [] if ok else [
        f"collision: on link '{where}' MuJoCo collides {worst * 1000:.1f} mm beyond the "
        f"compiled checker's spheres: the planner would let the arm touch there"]
    return ok, len(radii), worst, problems


def _limits(spec: Any) -> list[str]:
    problems = []
    for name, lo, hi in zip(spec.arm.joints, spec.arm.lower, spec.arm.upper, strict=True):
        if not lo < hi:
            problems.append(f"limits: joint '{name}' has lower {lo} >= upper {hi}")
    for pose, values in spec.named_poses.items():
        out = [j for j, v, lo, hi in zip(spec.arm.joints, values, spec.arm.lower, spec.arm.upper,
                                         strict=True) if not lo - 1e-9 <= v <= hi + 1e-9]
        if out:
            problems.append(f"limits: named pose '{pose}' is outside the limits of "
                            f"{', '.join(out)}")
    return problems


_STEP = 0.3  # rad (m for a slide) of the test motion per joint


class Clearance:
    """Is an arm configuration clear: free of self-collision for the planner, and no link the
    arm moves touching anything in MuJoCo (the floor, say), or within ``margin`` m of it?
    Kinematics in a copy of the world's model and data: the world itself is not moved."""

    def __init__(self, world: Any, model: Any, margin: float = 0.0) -> None:
        from flexbt.motion.collision import CollisionChecker

        if margin < 0:
            raise InvalidValueError(f"clearance margin {margin} m: give 0 or more")
        self.world, self.model = world, model
        self.checker = CollisionChecker(model)
        m = world.model
        self._model = copy.copy(m)  # contacts found within the margin: MuJoCo's geom margin
        self._data = mujoco.MjData(self._model)
        arm = [m.joint(world.robot.mj_name(j)).id for j in world.robot.spec.arm.joints]
        self._qpos = [int(m.jnt_qposadr[j]) for j in arm]
        moved = {int(m.jnt_bodyid[j]) for j in arm}
        for b in range(m.nbody):  # bodies are numbered parents first
            if int(m.body_parentid[b]) in moved:
                moved.add(b)
        self._geoms = {g for g in world.robot.geoms() if int(m.geom_bodyid[g]) in moved}
        self._own = set(world.robot.geoms())
        self._model.geom_margin[sorted(self._geoms)] = margin

    def __call__(self, q_arm: np.ndarray) -> bool:
        if not self.checker.is_valid(self.model.configuration(q_arm)):
            return False
        m, d = self._model, self._data
        d.qpos[:] = self.world.data.qpos
        d.qpos[self._qpos] = q_arm
        mujoco.mj_forward(m, d)
        own = self._own
        # within the margin of the world; the robot's own links only in contact (some sit
        # closer than any margin by design: a telescoping torso in its column)
        return not any((int(c.geom1) in self._geoms or int(c.geom2) in self._geoms) and (
            c.dist < 0 or not (int(c.geom1) in own and int(c.geom2) in own))
            for c in d.contact[:d.ncon])

    def touching(self, data: mujoco.MjData) -> bool:
        """Does a link the arm moves touch anything in ``data`` (a state of this world)?"""
        return any(int(c.geom1) in self._geoms or int(c.geom2) in self._geoms
                   for c in data.contact[:data.ncon])


def _tracking(world: Any, model: Any, opts: CheckOptions) -> tuple[float, list[str]]:
    """Each joint in turn driven 0.3 rad (or m) from where it is toward the middle of its range,
    where that leaves the arm free of self-collision (the servos are not planned: one joint at a
    time, so no link swings into another on the way): the largest error left after settling,
    and the joint it was on."""
    spec = world.robot.spec
    lower, upper = np.array(spec.arm.lower), np.array(spec.arm.upper)
    mid = np.where(np.isfinite(lower) & np.isfinite(upper), (lower + upper) / 2,
                   np.clip(0.0, lower, upper))
    clear = Clearance(world, model)
    target = world.robot.state().q_arm.copy()
    worst, joint, moved = 0.0, "", 0
    for k, name in enumerate(spec.arm.joints):
        step = target.copy()
        step[k] = np.clip(target[k] + np.clip(mid[k] - target[k], -_STEP, _STEP), lower[k],
                          upper[k])
        if not clear(step):
            continue
        target, moved = step, moved + 1
        world.robot.set_arm_target(target)
        world.step_for(opts.settle_s)
        err = float(np.max(np.abs(world.robot.state().q_arm - target)))
        if err > worst:
            worst, joint = err, name
    problems = [] if worst <= opts.tracking_tolerance else [
        f"actuation: after {opts.settle_s:g} s the arm is {worst:.3f} rad from its target "
        f"(moving {joint}): raise the servo gains (servo: in the config) or the actuators' "
        "force limits"]
    if not moved:
        problems.append("actuation: not tested: no joint could move 0.3 rad from the start pose "
                        "without self-collision; give the robot a 'home' pose clear of itself")
        return math.nan, problems
    return worst, problems


def _poses(spec: Any, model: Any) -> list[str]:
    """Named poses the planner finds in self-collision (a plan from or to one fails)."""
    from flexbt.motion.collision import CollisionChecker

    checker, out = CollisionChecker(model), []
    for name, q in spec.named_poses.items():
        pairs = checker.colliding_pairs(model.configuration(np.array(q)))
        if pairs:
            a, b = pairs[0]
            out.append(f"named pose '{name}' is in self-collision ({a} against {b}): change it "
                       "in named_poses")
    return out


def check_robot(config: str | Path, opts: CheckOptions | None = None) -> dict[str, Any]:
    """The figures and the problems of one robot config (a name or a YAML path)."""
    from flexbt.robot.model import RobotModel
    from flexbt.robot.self_pairs import self_collision_pairs
    from flexbt.robot.spec import load_robot_spec
    from flexbt.sim import World

    opts = opts or CheckOptions()
    spec = load_robot_spec(str(config))
    if spec.mount is not None:  # on the empty floor where it is mounted; its cell's places aside
        spec = dataclasses.replace(spec, mount=dataclasses.replace(spec.mount, reaches=()))
    world = World(spec, "empty")
    try:
        model = RobotModel(spec)
        rng = np.random.default_rng(opts.seed)
        frames_err, problems = _frames(world, model, rng, opts)
        agree, more = _shapes(world, model, opts)
        problems += more + _limits(spec)
        conservative, n_spheres, outside, more = _spheres(world, model, opts)
        problems += more
        objs = model.collision_model.geometryObjects
        kept = len(self_collision_pairs(model))
        total = len(objs) * (len(objs) - 1) // 2
        problems += _poses(spec, model)
        tracking, more = _tracking(world, model, opts)
        problems += more
        motions = _motions(world, model, opts, problems)
    finally:
        world.close()
    return {"robot": spec.name, "config": str(spec.config_path), "frames_max_err_m": frames_err,
            "collision_agree": agree, "self_pairs_kept": kept,
            "self_pairs_dropped": total - kept, "tracking_err_max_rad": tracking,
            "spheres_conservative": conservative, "spheres": n_spheres,
            "spheres_outside_max_m": outside, **motions, "problems": problems}


def _motions(world: Any, model: Any, opts: CheckOptions, problems: list[str]
             ) -> dict[str, Any]:
    """``opts.plans`` random plans run in MuJoCo; a path that touched anything, or one that
    failed in execution, is a problem."""
    if not opts.plans:
        return {}
    from flexbt.testing.robot_motions import random_plans

    out = random_plans(world, model, opts.plans, opts.seed)
    if out["plans_in_collision"]:
        problems.append(f"motion: {out['plans_in_collision']} of {out['plans_planned']} planned "
                        "paths touched something in MuJoCo: the planner's shapes or its "
                        "self-collision pairs miss what MuJoCo collides")
    if out["plans_executed"] < out["plans_planned"]:
        problems.append(f"motion: {out['plans_planned'] - out['plans_executed']} planned paths "
                        f"failed in execution ({'; '.join(out['plan_failures'][:2])})")
    return out
