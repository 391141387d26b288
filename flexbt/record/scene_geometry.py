"""The cell and the robot as geometry for Foxglove's 3D panel: one ``foxglove.SceneUpdate`` at the
start of a recording (the fixtures in the world frame, each object and each robot link in a frame
of its own, primitives and meshes), and the frames that pose them every tick (objects and links
that moved). With the recording's transforms, the 3D panel shows the robot moving in its cell."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from flexbt.sim.world import free_bodies

_G = mujoco.mjtGeom


def link_frame(body: str) -> str:
    """The frame of a robot body ("flexmm/link1" -> "links/flexmm/link1")."""
    return f"links/{body}"


def object_frame(body: str) -> str:
    """The frame of a free body (an object, a tool): its true pose, as the recording has it."""
    return f"truth/{body}"


def moving_bodies(model: mujoco.MjModel, prefix: str) -> tuple[list[int], list[str]]:
    """(body ids, frame names) of what moves: free bodies, people and the robot's links."""
    free = free_bodies(model)
    ids, frames = [], []
    for b in range(1, model.nbody):
        name = model.body(b).name
        if b in free or int(model.body_mocapid[b]) >= 0:
            ids.append(b)
            frames.append(object_frame(name))
        elif name.startswith(prefix) and int(model.body_weldid[b]) != 0:
            ids.append(b)
            frames.append(link_frame(name))
    return ids, frames


def _pose(pos: np.ndarray, quat_wxyz: np.ndarray) -> dict[str, Any]:
    w, x, y, z = (float(v) for v in quat_wxyz)
    return {"position": {"x": float(pos[0]), "y": float(pos[1]), "z": float(pos[2])},
            "orientation": {"x": x, "y": y, "z": z, "w": w}}


def _colour(model: mujoco.MjModel, g: int) -> dict[str, float]:
    mat = int(model.geom_matid[g])
    rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
    return {"r": float(rgba[0]), "g": float(rgba[1]), "b": float(rgba[2]), "a": float(rgba[3])}


def _primitives(model: mujoco.MjModel, g: int, pos: np.ndarray, quat: np.ndarray,
                out: dict[str, list[Any]]) -> None:
    """Geom ``g`` at ``pos``/``quat`` (in its entity's frame) as Foxglove primitives."""
    kind, size, colour = int(model.geom_type[g]), model.geom_size[g], _colour(model, g)
    if colour["a"] <= 0:
        return
    pose = _pose(pos, quat)
    if kind == _G.mjGEOM_BOX:
        out["cubes"].append({"pose": pose, "size": _vec(2 * size), "color": colour})
    elif kind in (_G.mjGEOM_SPHERE, _G.mjGEOM_ELLIPSOID):
        radii = size if kind == _G.mjGEOM_ELLIPSOID else np.repeat(size[0], 3)
        out["spheres"].append({"pose": pose, "size": _vec(2 * radii), "color": colour})
    elif kind in (_G.mjGEOM_CYLINDER, _G.mjGEOM_CAPSULE):
        out["cylinders"].append({"pose": pose, "size": _vec([2 * size[0], 2 * size[0],
                                                            2 * size[1]]),
                                 "bottom_scale": 1.0, "top_scale": 1.0, "color": colour})
        if kind == _G.mjGEOM_CAPSULE:  # its round ends
            rot = np.empty(9)
            mujoco.mju_quat2Mat(rot, quat)
            for end in (1.0, -1.0):
                centre = pos + rot.reshape(3, 3)[:, 2] * size[1] * end
                out["spheres"].append({"pose": _pose(centre, quat),
                                       "size": _vec(np.repeat(2 * size[0], 3)), "color": colour})
    elif kind == _G.mjGEOM_PLANE:
        extent = [2 * s if s > 0 else 40.0 for s in size[:2]]
        out["cubes"].append({"pose": pose, "size": _vec([*extent, 0.001]), "color": colour})
    elif kind == _G.mjGEOM_MESH:
        mesh = int(model.geom_dataid[g])
        v0, nv = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
        f0, nf = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
        verts = model.mesh_vert[v0:v0 + nv]
        out["triangles"].append({"pose": pose, "color": colour, "colors": [],
                                 "points": [_vec(v, 5) for v in verts],
                                 "indices": model.mesh_face[f0:f0 + nf].reshape(-1).tolist()})


def _vec(v: Any, digits: int = 6) -> dict[str, float]:
    return {"x": round(float(v[0]), digits), "y": round(float(v[1]), digits),
            "z": round(float(v[2]), digits)}


def _entity(entity_id: str, frame: str, stamp: dict[str, int], locked: bool) -> dict[str, Any]:
    return {"timestamp": stamp, "frame_id": frame, "id": entity_id,
            "lifetime": {"sec": 0, "nsec": 0}, "frame_locked": locked, "metadata": [],
            "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
            "triangles": [], "texts": [], "models": []}


PLANNED = {"r": 1.0, "g": 0.5, "b": 0.1, "a": 0.35}  # what the planner avoids: translucent orange


def planning_scene_update(entity_id: str, obstacles: tuple | list, stamp: dict[str, int]
                          ) -> dict[str, Any]:
    """What an arm's planner avoided besides the fixtures (motion ``Obstacle`` values: the
    perceived objects as padded, the other robots), in the world frame: one entity per robot,
    replaced by the next."""
    entity = _entity(entity_id, "world", stamp, False)
    for o in obstacles:
        pose = _pose(np.array(o.position), np.array(o.quaternion))
        if o.shape == "box":
            entity["cubes"].append({"pose": pose, "size": _vec(o.size), "color": PLANNED})
        elif o.shape == "sphere":
            entity["spheres"].append({"pose": pose, "size": _vec([2 * o.size[0]] * 3),
                                      "color": PLANNED})
        else:  # a cylinder, or a capsule drawn as its cylinder
            r, h = o.size
            entity["cylinders"].append({"pose": pose, "size": _vec([2 * r, 2 * r, h]),
                                        "bottom_scale": 1.0, "top_scale": 1.0,
                                        "color": PLANNED})
    return {"deletions": [], "entities": [entity]}


def scene_update(model: mujoco.MjModel, data: mujoco.MjData, prefix: str,
                 stamp: dict[str, int]) -> dict[str, Any]:
    """The whole scene, once: fixtures posed in the world, the rest in their own frames."""
    ids, frames = moving_bodies(model, prefix)
    frame_of = dict(zip(ids, frames, strict=True))
    fixtures = _entity("scene/fixtures", "world", stamp, False)
    entities = {b: _entity(f, f, stamp, True) for b, f in frame_of.items()}
    for g in range(model.ngeom):
        body = int(model.geom_bodyid[g])
        if body in entities:  # in the body's frame
            _primitives(model, g, model.geom_pos[g], model.geom_quat[g], entities[body])
        elif int(model.body_weldid[body]) == 0:  # a fixture, where it stands
            quat = np.empty(4)
            mujoco.mju_mat2Quat(quat, data.geom_xmat[g])
            _primitives(model, g, data.geom_xpos[g], quat, fixtures)
    return {"deletions": [], "entities": [fixtures, *entities.values()]}
