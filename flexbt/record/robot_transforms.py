"""RobotTransforms: one tick's ``/tf`` message for a robot in its world: the base and the TCP
every tick, objects, tools and people where they moved (their true poses are what a replay
shows of them), the robot's links where asked (every few ticks: Foxglove interpolates).

Formatted from templates and read in place from the simulation's arrays: this runs every tick
of every recorded run, and json.dumps or per-tick copies cost several times more."""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from flexbt.record.frame_tracker import FrameTracker
from flexbt.record.scene_geometry import moving_bodies

Last = tuple[list[float], list[float]]  # a consumer's last poses: objects, links (flat)


def frame_template(child: str, xyz: str, xyzw: str) -> str:
    """A FrameTransform template: %d sec, %d nsec, then the numbers in ``xyz`` and ``xyzw``."""
    t = dict(zip("xyz", xyz.split(","), strict=True))
    r = dict(zip("xyzw", xyzw.split(","), strict=True))
    return ('{"timestamp":{"sec":%d,"nsec":%d},"parent_frame_id":"world","child_frame_id":'
            + json.dumps(child) + ',"translation":{' + ",".join(f'"{k}":{v}' for k, v in t.items())
            + '},"rotation":{' + ",".join(f'"{k}":{v}' for k, v in r.items()) + "}}")


def reader(array: np.ndarray, index: np.ndarray) -> Callable[[], np.ndarray]:
    """``array[index]`` read each tick: in place, as a view made once, where ``index`` is a run
    of consecutive entries (the usual case: a chain's joints), else by indexing."""
    n = len(index)
    if n and index.tolist() == list(range(index[0], index[0] + n)):
        view = array[index[0]:index[0] + n]
        return lambda: view
    return lambda: array[index]


def _rows(pos: np.ndarray, quat: np.ndarray, rows: np.ndarray) -> list[float]:
    """Rows ``rows`` of a position and a quaternion array, flat: seven numbers a row."""
    return np.concatenate((pos[rows], quat[rows]), axis=1).ravel().tolist()


class RobotTransforms:
    """The ``/tf`` text of ``robot`` (a RobotHandle) in ``world`` at each call of ``text``, read
    from ``data``: the world's own, or a copy of it (a ``DataSnapshot``) read on another
    thread."""

    def __init__(self, world: Any, robot: Any, data: Any = None) -> None:
        self._fmt = (frame_template(f"{robot.prefix}base", "%.5f,%.5f,%.5f", "0.0,0.0,%.6f,%.6f")
                     + "," + frame_template(f"{robot.prefix}tcp", "%.5f,%.5f,%.5f",
                                            "%.6f,%.6f,%.6f,%.6f"))
        m, d = world.model, world.data if data is None else data
        ids, frames = moving_bodies(m, robot.prefix)
        # objects and tools are free bodies (their pose is their joint's qpos, the state
        # itself), people are mocap bodies; links are posed by the kinematics (xpos, xquat)
        free = [(b, f) for b, f in zip(ids, frames, strict=True)
                if not f.startswith("links/") and m.body_mocapid[b] < 0]
        mocap = [(b, f) for b, f in zip(ids, frames, strict=True) if m.body_mocapid[b] >= 0]
        links = [(b, f) for b, f in zip(ids, frames, strict=True) if f.startswith("links/")]
        self._free_q = np.array([m.jnt_qposadr[m.body_jntadr[b]] + k for b, _ in free
                                 for k in range(7)], int)
        self._mocap = np.array([m.body_mocapid[b] for b, _ in mocap], int)
        self._link_ids = np.array([b for b, _ in links], int)
        self._objects = FrameTracker([f for _, f in free + mocap])
        self._links = FrameTracker([f for _, f in links])
        # the base's (x, y, yaw); a fixed base: where it is mounted (the world's origin, or
        # its config's mount:)
        mount = robot.spec.mount
        fixed = np.array([mount.at[0], mount.at[1], mount.yaw] if mount else [0.0, 0.0, 0.0])
        self._base = (reader(d.qpos, robot.base_qadr) if robot.spec.base is not None
                      else lambda: fixed)
        self._base_z = mount.at[2] if mount else 0.0
        self._tcp, self._tcp_q = robot.tcp_views(d), np.empty(4)
        # views made once: each attribute read of MjData makes a new one
        self._qpos, self._xpose, self._mocap_pose = d.qpos, (d.xpos, d.xquat), (d.mocap_pos,
                                                                                  d.mocap_quat)

    def fresh(self) -> Last:
        """A consumer's ``last``: everything is written at its first call."""
        return self._objects.fresh(), self._links.fresh()

    def text(self, sec: int, nsec: int, last: Last, links: bool) -> str:
        """The FrameTransforms message: base and TCP; each body that moved since ``last``
        (updated), the robot's links only where ``links``."""
        x, y, yaw = self._base().tolist()
        pos, rot, quat = self._tcp
        if quat is None:
            quat = self._tcp_q
            mujoco.mju_mat2Quat(quat, rot)
        w, qx, qy, qz = quat.tolist()
        text = self._fmt % (sec, nsec, x, y, self._base_z, math.sin(yaw / 2), math.cos(yaw / 2),
                            sec, nsec, *pos.tolist(), qx, qy, qz, w)
        poses = self._qpos[self._free_q].tolist()
        if len(self._mocap):
            poses += _rows(*self._mocap_pose, self._mocap)
        text += self._objects.moved(poses, last[0], sec, nsec)
        if links:
            text += self._links.moved(_rows(*self._xpose, self._link_ids), last[1], sec, nsec)
        return '{"transforms":[' + text + "]}"
