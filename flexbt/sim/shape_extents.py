"""ShapeExtents: how far a robot's collision shapes reach from their centres, as the shapes they
are rather than as their bounding spheres: their outlines on the floor (for horizontal
separations), and the speeds of their points (for speed and separation monitoring).

The scanners see a person's legs, at one height; the separation that counts is horizontal: from
the vertical line through each intrusion to the nearest of the robot's shapes, that is, to the
shape's outline on the floor (its projection). A bounding circle round each shape's centre (its
bounding sphere's radius) makes the robot look larger than it is: flexmm's mast, a vertical
capsule 0.04 m thick and 1.06 m long, looked 0.53 m wide in every direction (0.45 m past
the chassis' back).

Each projection is convex and known by its support function ``h(n) = n.c + sum |n.u_i| + r``: a
box's three half-axes projected, a capsule's projected half-axis and its radius (a cylinder's
capsule, which holds it), a sphere's radius; any other shape its bounding sphere. The distance
from a point ``p`` outside a convex set is the largest ``n.p - h(n)`` over directions ``n``;
over ``DIRECTIONS`` of them it is at most ``1 - cos(pi / DIRECTIONS)`` short (0.12%), never long.

A point ``r`` from a shape's centre, on a body turning at ``w``, moves ``|w x r|`` faster than the
centre: at most ``sum half_i |w x e_i| + radius |w|`` over the shape's axes ``e_i``, and at most
the bounding radius times ``|w|``, which counts the mast's length for a turn about the mast.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

DIRECTIONS = 64


class ShapeExtents:
    """The extents of ``geoms`` of ``model``, wherever they stand."""

    def __init__(self, model: mujoco.MjModel, geoms: np.ndarray) -> None:
        geoms = np.asarray(geoms, int)
        kind, size = model.geom_type[geoms], model.geom_size[geoms]
        self._half = np.zeros((len(geoms), 3))   # half-extents along each local axis
        self._radius = model.geom_rbound[geoms].astype(float).copy()
        box = kind == mujoco.mjtGeom.mjGEOM_BOX
        self._half[box], self._radius[box] = size[box], 0.0
        line = (kind == mujoco.mjtGeom.mjGEOM_CAPSULE) | (kind == mujoco.mjtGeom.mjGEOM_CYLINDER)
        self._half[line, 2], self._radius[line] = size[line, 1], size[line, 0]
        ball = kind == mujoco.mjtGeom.mjGEOM_SPHERE
        self._radius[ball] = size[ball, 0]
        self._rbound = model.geom_rbound[geoms].astype(float)
        angles = np.arange(DIRECTIONS) * (2 * math.pi / DIRECTIONS)
        self._dirs = np.stack([np.cos(angles), np.sin(angles)], 1)   # D x 2

    def floor_distance(self, points: np.ndarray, centres: np.ndarray, xmat: np.ndarray
                       ) -> float:
        """The smallest horizontal distance (m, 0 inside) from floor ``points`` (k x 2) to the
        shapes at ``centres`` (n x 3) turned by ``xmat`` (n x 9); inf without points."""
        if not len(points):
            return math.inf
        to_centre = np.linalg.norm(points[:, None, :] - centres[None, :, :2], axis=2)
        # only the pairs whose bounding circle comes nearer than some shape's centre can hold
        # the nearest outline (each centre lies inside its outline)
        near = np.nonzero(to_centre - self._rbound[None, :] <= to_centre.min())
        p, s = near
        spread = self._spread(xmat)[s]                                             # m x D
        reach = (points[p] - centres[s, :2]) @ self._dirs.T                        # m x D
        gap = np.max(reach - spread, axis=1) - self._radius[s]
        gap = np.maximum(gap, to_centre[p, s] - self._rbound[s])  # a ball's circle is exact
        return float(max(0.0, gap.min()))

    def _spread(self, xmat: np.ndarray) -> np.ndarray:
        """Each shape's projected reach along each direction (n x D), radius left out."""
        axes = xmat.reshape(-1, 3, 3)[:, :2, :] * self._half[:, None, :]   # n x 2 x 3
        return np.abs(np.einsum("dk,nki->ndi", self._dirs, axes)).sum(axis=2)

    def floor_reach(self, origin: np.ndarray, centres: np.ndarray, xmat: np.ndarray) -> float:
        """How far (m, horizontally) from ``origin`` the farthest point of any shape is: the
        radius the shapes sweep when they turn about it (sampled directions fall short by at
        most their cosine: divided by it, never short)."""
        reach = (centres[:, :2] - np.asarray(origin, float)[None, :2]) @ self._dirs.T  # n x D
        far = np.max(reach + self._spread(xmat), axis=1) + self._radius
        return float(np.max(far)) / math.cos(math.pi / DIRECTIONS)

    def point_speeds(self, linear: np.ndarray, angular: np.ndarray, xmat: np.ndarray
                     ) -> np.ndarray:
        """The top speed of each shape's points (..., n) from its centre's ``linear`` and its
        body's ``angular`` velocity (..., n x 3 each, world frame), turned by ``xmat``."""
        axes = np.asarray(xmat).reshape(*np.shape(linear)[:-1], 3, 3) * self._half[:, None, :]
        lever = np.linalg.norm(np.cross(angular[..., None, :], np.swapaxes(axes, -1, -2)),
                               axis=-1).sum(axis=-1)
        spin = np.linalg.norm(angular, axis=-1)
        # either bound holds; the axes' sum can exceed the sphere's for a box turned edgewise
        return np.linalg.norm(linear, axis=-1) + np.minimum(lever + self._radius * spin,
                                                           self._rbound * spin)
