"""SphereChecker: compiled (numba) collision checking of arm configurations and whole edges.

The moving links are spheres (a spherized model such as MotionBenchMaker's, or spheres covering the
capsules, cylinders and boxes of the collision model); obstacles, and the robot's parts that the
planned joints do not move, stay exact primitives. Forward kinematics, the sphere tests and the
interpolation along an edge run in one compiled call, so OMPL calls Python once per edge instead of
once per state.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass

import coal
import numba
import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError
from flexbt.motion.obstacle import Obstacle
from flexbt.robot.model import RobotModel

_AXES = {"X": 0, "Y": 1, "Z": 2}
_BOX, _CYLINDER, _SPHERE, _CAPSULE = 0, 1, 2, 3
MESH_CELLS = 6  # cubes along a mesh's longest axis in its sphere cover (finer: more, tighter)
_SHAPE_CODES = {"box": _BOX, "cylinder": _CYLINDER, "sphere": _SPHERE, "capsule": _CAPSULE}


@dataclass(frozen=True)
class _Chain:
    parent: np.ndarray     # index into the chain, or -1: attached to a static frame
    rot: np.ndarray        # (J, 3, 3) placement in the parent frame
    trans: np.ndarray      # (J, 3)
    kind: np.ndarray       # 0 revolute, 1 prismatic
    axis: np.ndarray       # (J, 3)
    column: np.ndarray     # column of q_arm, or -1 (fixed at value)
    value: np.ndarray      # fixed joint value where column is -1
    root_rot: np.ndarray   # (J, 3, 3) world pose of the static parent (used where parent == -1)
    root_trans: np.ndarray


def _cover(geometry: coal.CollisionGeometry, placement: pin.SE3) -> list[tuple[np.ndarray, float]]:
    """Spheres that contain a primitive, in its parent joint frame."""
    rot, t = placement.rotation, placement.translation
    if isinstance(geometry, coal.Sphere):
        return [(t.copy(), float(geometry.radius))]
    if isinstance(geometry, coal.Capsule | coal.Cylinder):
        r, h = float(geometry.radius), float(geometry.halfLength)
        n = max(2, int(np.ceil(2 * h / r)) + 1)
        zs = np.linspace(-h, h, n)
        gap = (zs[1] - zs[0]) / 2  # spheres on the axis, grown to cover between them
        if isinstance(geometry, coal.Capsule):
            return [(t + rot[:, 2] * z, float(np.hypot(r, gap))) for z in zs]
        zs = np.linspace(-h + gap, h - gap, n - 1)
        return [(t + rot[:, 2] * z, float(np.hypot(r, gap))) for z in zs]
    if isinstance(geometry, coal.Box):
        half = np.asarray(geometry.halfSide, float)
        cell = float(half.min()) * 2
        counts = np.maximum(1, np.ceil(2 * half / cell)).astype(int)
        size = 2 * half / counts
        radius = float(np.linalg.norm(size) / 2)
        axes = [np.linspace(-half[i] + size[i] / 2, half[i] - size[i] / 2, counts[i])
                for i in range(3)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
        return [(t + rot @ p, radius) for p in grid]
    if isinstance(geometry, coal.ConvexBase):
        return [(t + rot @ c, r) for c, r in _cover_convex(geometry)]
    raise FlexbtError(f"cannot cover a {type(geometry).__name__} with spheres; give a spherized "
                      "model (sphere primitives) for planning")


def has_meshes(robot: RobotModel) -> bool:
    """Is any of the robot's collision geometry a mesh (its cover of spheres then grows past
    it: a miss is sure, a hit only a doubt)?"""
    return any(isinstance(g.geometry, coal.ConvexBase)
               for g in robot.collision_model.geometryObjects)


def _cover_convex(hull: coal.ConvexBase) -> list[tuple[np.ndarray, float]]:
    """Spheres that hold a convex mesh (as MuJoCo collides a mesh: its hull, solid): a grid of
    cubes along the hull's principal axes, at most ``MESH_CELLS`` along its longest, each cube
    that reaches the hull covered by its circumscribed sphere. A point of the hull lies in some
    cube whose centre is within the cube's half-diagonal of it, and the hull's plane distance (a
    1-Lipschitz function, at most 0 in the hull) is then at most that much at the centre: that
    cube is kept."""
    points = np.asarray(hull.points(), float)
    normals = np.asarray(hull.normals(), float)
    offsets = np.asarray(hull.offsets(), float).ravel()  # inside: n . x + d <= 0
    centre = points.mean(axis=0)
    _, axes = np.linalg.eigh(np.cov((points - centre).T))
    local = (points - centre) @ axes
    lo, hi = local.min(axis=0), local.max(axis=0)
    extent = hi - lo
    cell = max(float(extent.max()) / MESH_CELLS, float(extent.min()) / 2, 1e-4)
    counts = np.maximum(1, np.ceil(extent / cell)).astype(int)
    grid = np.stack(np.meshgrid(*[lo[i] + (np.arange(counts[i]) + 0.5) * cell
                                  for i in range(3)], indexing="ij"), -1).reshape(-1, 3)
    at = centre + grid @ axes.T
    radius = float(np.sqrt(3) * cell / 2)
    plane = np.max(at @ normals.T + offsets, axis=1)
    return [(c, radius) for c in at[plane <= radius]]


def _shape(geometry: coal.CollisionGeometry) -> tuple[int, np.ndarray]:
    """Shape code and dims: box half extents; cylinder / capsule radius, half length; sphere r."""
    if isinstance(geometry, coal.Box):
        return _BOX, np.asarray(geometry.halfSide, float)
    if isinstance(geometry, coal.Cylinder):
        return _CYLINDER, np.array([geometry.radius, geometry.halfLength, 0.0])
    if isinstance(geometry, coal.Capsule):
        return _CAPSULE, np.array([geometry.radius, geometry.halfLength, 0.0])
    if isinstance(geometry, coal.Sphere):
        return _SPHERE, np.array([geometry.radius, 0.0, 0.0])
    raise FlexbtError(f"geometry {type(geometry).__name__} is not a primitive; the sphere checker "
                      "takes boxes, cylinders, capsules and spheres")


class SphereChecker:
    """Collision tests for arm configurations (rows of ``q_arm``) and for straight edges.

    ``base_q``: the full configuration fixing every joint that is not planned. ``self_pairs``:
    collision-model geometry pairs to test (their joints decide which spheres meet).
    ``spherized``: a geometry model of sphere primitives for the moving links, if there is one.
    """

    def __init__(self, robot: RobotModel, obstacles: list[Obstacle] | tuple[Obstacle, ...],
                 base_q: np.ndarray, self_pairs: list[tuple[int, int]],
                 spherized: pin.GeometryModel | None = None) -> None:
        self.robot = robot
        self.base_q = np.asarray(base_q, float).copy()
        self._build_chain()
        geoms = robot.collision_model.geometryObjects
        moving_geoms = {i for i, g in enumerate(geoms) if g.parentJoint in self._chain_index}
        self._build_spheres(spherized, moving_geoms)
        joint_pairs = {tuple(sorted((geoms[a].parentJoint, geoms[b].parentJoint)))
                       for a, b in self_pairs}
        self._build_self_pairs(joint_pairs)
        self._build_obstacles(obstacles, spherized or robot.collision_model, joint_pairs)
        self._packed = self._args()
        self._reach = self._reach_ball()

    def against(self, obstacles: list[Obstacle] | tuple[Obstacle, ...]) -> SphereChecker | None:
        """The same arm, its other joints where they are, against these obstacles only: no
        self-collision and no static parts of the robot (for what has changed since a path was
        checked whole, against everything). None where none of them is within the arm's reach
        in any configuration."""
        near = [o for o in obstacles if self._within_reach(o)]
        if not near:
            return None
        other = copy.copy(self)
        other.self_pairs = np.zeros((0, 2), np.int64)
        other._build_obstacles(near, None, set())
        other._packed = other._args()
        return other

    def _within_reach(self, obstacle: Obstacle) -> bool:
        """Could any configuration put a sphere into ``obstacle``'s bounding sphere?"""
        if self._reach is None:
            return True
        centre, radius = self._reach
        distance = float(np.linalg.norm(np.array(obstacle.position) - centre))
        return distance < radius + _bounding_radius(obstacle)

    def _reach_ball(self) -> tuple[np.ndarray, float] | None:
        """A ball around the first moving joint that holds every sphere in every
        configuration (revolute joints only: a prismatic one has no such simple bound)."""
        c = self.chain
        planned_prismatic = (c.kind != 0) & (c.column >= 0)
        if len(c.parent) == 0 or np.any(planned_prismatic) or np.sum(c.parent < 0) != 1:
            return None
        root = int(np.flatnonzero(c.parent < 0)[0])
        centre = c.root_rot[root] @ c.trans[root] + c.root_trans[root]
        depth = np.zeros(len(c.parent))  # distance bound from the root joint to each joint
        for k in range(len(c.parent)):  # parents come first
            if c.parent[k] >= 0:
                # a prismatic joint held still (a finger) shifts its child by its value
                offset = c.trans[k] if c.kind[k] == 0 else c.trans[k] + c.axis[k] * c.value[k]
                depth[k] = depth[c.parent[k]] + float(np.linalg.norm(offset))
        spheres = depth[self.sphere_link] + np.linalg.norm(self.sphere_center, axis=1) \
            + self.sphere_radius
        return centre, float(spheres.max()) if spheres.size else 0.0

    # --- construction -------------------------------------------------------------------------
    def _build_chain(self) -> None:
        m = self.robot.model
        planned = {int(q): c for c, q in enumerate(self.robot.arm_idx)}
        moving: list[int] = []
        for j in range(1, m.njoints):
            if m.idx_qs[j] in planned or m.parents[j] in moving:
                moving.append(j)
        self._chain_index = {j: k for k, j in enumerate(moving)}
        data = m.createData()
        pin.forwardKinematics(m, data, self.base_q)
        n = len(moving)
        arrays = {"parent": np.full(n, -1), "rot": np.zeros((n, 3, 3)), "trans": np.zeros((n, 3)),
                  "kind": np.zeros(n, np.int64), "axis": np.zeros((n, 3)),
                  "column": np.full(n, -1), "value": np.zeros(n),
                  "root_rot": np.zeros((n, 3, 3)), "root_trans": np.zeros((n, 3))}
        for k, j in enumerate(moving):
            name = m.joints[j].shortname()
            if name.startswith(("JointModelR", "JointModelP")) and name[-1] in _AXES \
                    and len(name) == len("JointModelRX"):
                kind = 0 if name[10] == "R" else 1
                axis = np.eye(3)[_AXES[name[-1]]]
            elif name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
                kind = 0 if "Revolute" in name else 1
                axis = np.asarray(m.joints[j].extract().axis, float)
            else:
                raise FlexbtError(f"joint '{m.names[j]}' ({name}) is not supported by the "
                                  "sphere checker: joints must be 1-DoF revolute or prismatic")
            parent = int(m.parents[j])
            arrays["parent"][k] = self._chain_index.get(parent, -1)
            arrays["root_rot"][k] = data.oMi[parent].rotation
            arrays["root_trans"][k] = data.oMi[parent].translation
            arrays["rot"][k] = m.jointPlacements[j].rotation
            arrays["trans"][k] = m.jointPlacements[j].translation
            arrays["kind"][k], arrays["axis"][k] = kind, axis
            arrays["column"][k] = planned.get(int(m.idx_qs[j]), -1)
            arrays["value"][k] = self.base_q[m.idx_qs[j]]
        self.chain = _Chain(**arrays)

    def _build_spheres(self, spherized: pin.GeometryModel | None, moving_geoms: set[int]) -> None:
        joint, center, radius = [], [], []
        source = spherized if spherized is not None else self.robot.collision_model
        for gi, obj in enumerate(source.geometryObjects):
            if obj.parentJoint not in self._chain_index:
                continue
            if spherized is None and gi not in moving_geoms:
                continue
            for c, r in _cover(obj.geometry, obj.placement):
                joint.append(obj.parentJoint)
                center.append(c)
                radius.append(r)
        link = np.array([self._chain_index[j] for j in joint], np.int64)
        order = np.argsort(link, kind="stable")  # spheres grouped by link
        self.sphere_joint = np.array(joint, np.int64)[order]
        self.sphere_link = link[order]
        self.sphere_center = np.array(center, float).reshape(-1, 3)[order]
        self.sphere_radius = np.array(radius, float)[order]
        n_links = len(self.chain.parent)
        self.link_start = np.searchsorted(self.sphere_link, np.arange(n_links)).astype(np.int64)
        self.link_end = np.searchsorted(self.sphere_link, np.arange(n_links),
                                        side="right").astype(np.int64)
        # a bounding sphere per link: the first test against each obstacle and other links
        self.link_center = np.zeros((n_links, 3))
        self.link_radius = np.full(n_links, -1.0)
        for k in range(n_links):
            a, b = self.link_start[k], self.link_end[k]
            if a == b:
                continue
            c = self.sphere_center[a:b].mean(axis=0)
            self.link_center[k] = c
            self.link_radius[k] = float(np.max(np.linalg.norm(self.sphere_center[a:b] - c, axis=1)
                                               + self.sphere_radius[a:b]))

    def _build_self_pairs(self, joint_pairs: set[tuple[int, int]]) -> None:
        links = [(self._chain_index[a], self._chain_index[b]) for a, b in joint_pairs
                 if a in self._chain_index and b in self._chain_index]
        links = [(a, b) for a, b in links if self.link_radius[a] >= 0 and self.link_radius[b] >= 0]
        self.self_pairs = np.array(sorted(links), np.int64).reshape(-1, 2)

    def _build_obstacles(self, obstacles: list[Obstacle] | tuple[Obstacle, ...],
                         static_source: pin.GeometryModel | None,
                         joint_pairs: set[tuple[int, int]]) -> None:
        """World obstacles (against every sphere) and the robot's static parts (masked to the
        spheres of the links they are paired with; none without ``static_source``)."""
        codes, rots, poss, dims, masks = [], [], [], [], []
        n = len(self.sphere_radius)
        for obs in obstacles:
            code, dim = _shape(obs.geometry())
            pl = obs.placement()
            codes.append(code)
            rots.append(pl.rotation.T)
            poss.append(pl.translation)
            dims.append(dim)
            masks.append(np.ones(n, bool))
        m = self.robot.model
        statics = static_source.geometryObjects if static_source is not None else []
        if static_source is not None:
            data, gdata = m.createData(), pin.GeometryData(static_source)
            pin.updateGeometryPlacements(m, data, static_source, gdata, self.base_q)
        for gi, obj in enumerate(statics):
            if obj.parentJoint in self._chain_index:
                continue
            partners = {b if a == obj.parentJoint else a for a, b in joint_pairs
                        if obj.parentJoint in (a, b)}
            mask = np.isin(self.sphere_joint, list(partners))
            if not mask.any():
                continue
            at = gdata.oMg[gi]
            if isinstance(obj.geometry, coal.ConvexBase):  # a mesh: its cover, as spheres
                for c, r in _cover_convex(obj.geometry):
                    codes.append(_SPHERE)
                    rots.append(np.eye(3))
                    poss.append(at.act(c))
                    dims.append(np.array([r, 0.0, 0.0]))
                    masks.append(mask)
                continue
            code, dim = _shape(obj.geometry)
            codes.append(code)
            rots.append(at.rotation.T)
            poss.append(at.translation)
            dims.append(dim)
            masks.append(mask)
        self.obs_code = np.array(codes, np.int64)
        self.obs_rot_t = np.array(rots, float).reshape(-1, 3, 3)
        self.obs_pos = np.array(poss, float).reshape(-1, 3)
        self.obs_dims = np.array(dims, float).reshape(-1, 3)
        self.obs_mask = np.array(masks, bool).reshape(-1, n)
        n_links = len(self.link_start)
        self.obs_link_mask = np.zeros((len(codes), n_links), bool)
        for k in range(n_links):
            a, b = self.link_start[k], self.link_end[k]
            if a < b:
                self.obs_link_mask[:, k] = self.obs_mask[:, a:b].any(axis=1)
        # work buffers for the kernel (one checker is used by one thread)
        self._work = (np.empty((n_links, 3, 3)), np.empty((n_links, 3)), np.empty((3, 3)),
                      np.empty((3, 3)), np.empty((n, 3)), np.empty((n_links, 3)),
                      np.empty(self.robot.arm_idx.size))

    # --- queries ------------------------------------------------------------------------------
    def _args(self) -> tuple:
        c = self.chain
        geometry = (c.parent, c.rot, c.trans, c.kind, c.axis, c.column, c.value, c.root_rot,
                    c.root_trans, self.sphere_center, self.sphere_radius, self.link_start,
                    self.link_end, self.link_center, self.link_radius, self.self_pairs,
                    self.obs_code, self.obs_rot_t, self.obs_pos, self.obs_dims, self.obs_mask,
                    self.obs_link_mask)
        return geometry, self._work

    def is_valid(self, q_arm: np.ndarray) -> bool:
        return bool(_valid(np.asarray(q_arm, float), *self._packed))

    def motion_valid(self, a: np.ndarray, b: np.ndarray, step: float) -> bool:
        """Every configuration on the straight edge a -> b, at most ``step`` rad apart (b too)."""
        return bool(_edge_valid(np.asarray(a, float), np.asarray(b, float), step,
                                *self._packed))



    @property
    def n_spheres(self) -> int:
        return len(self.sphere_radius)


def _bounding_radius(obstacle: Obstacle) -> float:
    """A sphere about the obstacle's centre that holds it."""
    s = obstacle.size
    if obstacle.shape == "box":
        return 0.5 * float(np.linalg.norm(s))
    if obstacle.shape == "sphere":
        return s[0]
    extra = s[0] if obstacle.shape == "capsule" else 0.0  # its round ends
    return float(np.hypot(s[0], s[1] / 2)) + extra


# --- compiled kernels -----------------------------------------------------------------------
@numba.njit(cache=True)
def _mat3(a, b, out):
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]


@numba.njit(cache=True)
def _sphere_hits(code, m, pos, d0, d1, d2, cx, cy, cz, r):
    """Does a sphere (world centre, radius) meet an obstacle (its frame: m, pos; dims)?"""
    vx, vy, vz = cx - pos[0], cy - pos[1], cz - pos[2]
    px = m[0, 0] * vx + m[0, 1] * vy + m[0, 2] * vz
    py = m[1, 0] * vx + m[1, 1] * vy + m[1, 2] * vz
    pz = m[2, 0] * vx + m[2, 1] * vy + m[2, 2] * vz
    if code == 0:  # box
        dx = max(abs(px) - d0, 0.0)
        dy = max(abs(py) - d1, 0.0)
        dz = max(abs(pz) - d2, 0.0)
        return dx * dx + dy * dy + dz * dz < r * r
    if code == 1:  # cylinder along z
        radial = max(np.sqrt(px * px + py * py) - d0, 0.0)
        axial = max(abs(pz) - d1, 0.0)
        return radial * radial + axial * axial < r * r
    if code == 2:  # sphere
        rr = r + d0
        return px * px + py * py + pz * pz < rr * rr
    z = min(max(pz, -d1), d1)  # capsule along z
    rr = r + d0
    dz = pz - z
    return px * px + py * py + dz * dz < rr * rr


@numba.njit(cache=True)
def _valid(q_arm, geometry, work):
    (parent, rot, trans, kind, axis, column, value, root_rot, root_trans, s_center, s_radius,
     l_start, l_end, l_center, l_radius, pairs, o_code, o_rot_t, o_pos, o_dims, o_mask,
     o_link_mask) = geometry
    wr, wt, tmp, jr, centers, lc, _ = work
    n = parent.shape[0]
    for k in range(n):
        if parent[k] < 0:
            pr, pt = root_rot[k], root_trans[k]
        else:
            pr, pt = wr[parent[k]], wt[parent[k]]
        q = q_arm[column[k]] if column[k] >= 0 else value[k]
        _mat3(pr, rot[k], tmp)
        for i in range(3):
            wt[k, i] = pt[i] + pr[i, 0] * trans[k, 0] + pr[i, 1] * trans[k, 1] + \
                pr[i, 2] * trans[k, 2]
        if kind[k] == 0:
            _joint_rot_into(axis[k], q, jr)
            _mat3(tmp, jr, wr[k])
        else:
            wr[k] = tmp
            for i in range(3):
                wt[k, i] += (tmp[i, 0] * axis[k, 0] + tmp[i, 1] * axis[k, 1] +
                             tmp[i, 2] * axis[k, 2]) * q
        r, t, c = wr[k], wt[k], l_center[k]
        for j in range(3):
            lc[k, j] = r[j, 0] * c[0] + r[j, 1] * c[1] + r[j, 2] * c[2] + t[j]
        for i in range(l_start[k], l_end[k]):
            c = s_center[i]
            for j in range(3):
                centers[i, j] = r[j, 0] * c[0] + r[j, 1] * c[1] + r[j, 2] * c[2] + t[j]
    for o in range(o_code.shape[0]):
        code, m, pos = o_code[o], o_rot_t[o], o_pos[o]
        d0, d1, d2 = o_dims[o, 0], o_dims[o, 1], o_dims[o, 2]
        for k in range(n):
            if l_radius[k] < 0 or not o_link_mask[o, k]:
                continue
            if not _sphere_hits(code, m, pos, d0, d1, d2, lc[k, 0], lc[k, 1], lc[k, 2],
                                l_radius[k]):
                continue
            for i in range(l_start[k], l_end[k]):
                if o_mask[o, i] and _sphere_hits(code, m, pos, d0, d1, d2, centers[i, 0],
                                                 centers[i, 1], centers[i, 2], s_radius[i]):
                    return False
    for p in range(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        dx, dy, dz = lc[a, 0] - lc[b, 0], lc[a, 1] - lc[b, 1], lc[a, 2] - lc[b, 2]
        rr = l_radius[a] + l_radius[b]
        if dx * dx + dy * dy + dz * dz >= rr * rr:
            continue
        for i in range(l_start[a], l_end[a]):
            for j in range(l_start[b], l_end[b]):
                dx = centers[i, 0] - centers[j, 0]
                dy = centers[i, 1] - centers[j, 1]
                dz = centers[i, 2] - centers[j, 2]
                rr = s_radius[i] + s_radius[j]
                if dx * dx + dy * dy + dz * dz < rr * rr:
                    return False
    return True


@numba.njit(cache=True)
def _joint_rot_into(axis, q, out):
    x, y, z = axis[0], axis[1], axis[2]
    c, s = np.cos(q), np.sin(q)
    t = 1.0 - c
    out[0, 0], out[0, 1], out[0, 2] = c + x * x * t, x * y * t - z * s, x * z * t + y * s
    out[1, 0], out[1, 1], out[1, 2] = y * x * t + z * s, c + y * y * t, y * z * t - x * s
    out[2, 0], out[2, 1], out[2, 2] = z * x * t - y * s, z * y * t + x * s, c + z * z * t


@numba.njit(cache=True)
def _edge_valid(a, b, step, geometry, work):
    longest = 0.0
    for i in range(a.shape[0]):
        longest = max(longest, abs(b[i] - a[i]))
    n = max(1, int(np.ceil(longest / step)))
    q = work[6]
    for k in range(1, n + 1):
        f = k / n
        for i in range(a.shape[0]):
            q[i] = a[i] + (b[i] - a[i]) * f
        if not _valid(q, geometry, work):
            return False
    return True


def sure_or_exact(fast: SphereChecker, exact: Callable[[np.ndarray], bool]
                   ) -> tuple[Callable[[np.ndarray], bool],
                              Callable[[np.ndarray, np.ndarray, float], bool]]:
    """A state and an edge check: the compiled spheres' answer where they are clear (sure), the
    exact shapes' where they meet something (the spheres are grown past the meshes they
    cover): as exact as the exact checker, as fast as the spheres in free space."""
    def state(q_arm: np.ndarray) -> bool:
        return fast.is_valid(q_arm) or exact(q_arm)

    def edge(a: np.ndarray, b: np.ndarray, step: float) -> bool:
        if fast.motion_valid(a, b, step):
            return True
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        return all(state(a + t * (b - a)) for t in np.arange(1, n + 1) / n)

    return state, edge
