"""The scene's fixed obstacles (fixtures welded to the world), read from the compiled model.

Free bodies (the objects) and the robots are not obstacles here: objects are known to the robot only
through perception, and robots carry their own collision model.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbt.motion.obstacle import Obstacle

_FLOOR_THICKNESS = 0.1
_G = mujoco.mjtGeom


def fixed_obstacles(model: mujoco.MjModel, floor: bool = True,
                    own: frozenset[int] = frozenset()) -> list[Obstacle]:
    """The geoms fixed in the world as obstacles; ``own``: a robot's own geoms, left out
    (a fixed-base arm's links welded to the world are its model's, not fixtures)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    out = []
    for g in range(model.ngeom):
        body = model.geom_bodyid[g]
        if model.body_weldid[body] != 0 or g in own or \
                not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        name = model.geom(g).name or f"{model.body(body).name or 'world'}_geom{g}"
        pos = data.geom_xpos[g].copy()
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, data.geom_xmat[g])
        size = model.geom_size[g]
        kind = model.geom_type[g]
        if kind == _G.mjGEOM_PLANE:
            if floor:
                out.append(Obstacle(name, "box", (20.0, 20.0, _FLOOR_THICKNESS),
                                    (pos[0], pos[1], pos[2] - _FLOOR_THICKNESS / 2)))
            continue
        if kind == _G.mjGEOM_BOX:
            shape, dims = "box", tuple(2 * size)
        elif kind == _G.mjGEOM_CYLINDER:
            shape, dims = "cylinder", (size[0], 2 * size[1])
        elif kind == _G.mjGEOM_CAPSULE:
            shape, dims = "capsule", (size[0], 2 * size[1])
        elif kind == _G.mjGEOM_SPHERE:
            shape, dims = "sphere", (size[0],)
        else:
            continue  # meshes and height fields are not fixtures of our scenes yet
        out.append(Obstacle(name, shape, tuple(float(v) for v in dims), tuple(pos),
                            tuple(float(v) for v in quat)))
    return out
