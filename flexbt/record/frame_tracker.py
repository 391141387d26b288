"""FrameTracker: a group of bodies written to ``/tf`` only where they moved since the last
time, each from its own FrameTransform template (formatting is the per-tick cost: a tick where
nothing moved writes nothing and builds no strings).

Poses come as one flat list of Python floats, seven a body (x y z, then the quaternion w x y
z, as MuJoCo holds it): for the handful of bodies of a cell, comparing lists with the builtins
costs a third of numpy's per-call overhead."""

from __future__ import annotations

import json
import math
from operator import sub

MOVED = 1e-4  # m or quaternion units: a pose changed by less is not written again


class FrameTracker:
    """The bodies named ``names``, with the poses last written in each ``last`` list (a
    consumer's own: the recording's, a live stream's)."""

    def __init__(self, names: list[str]) -> None:
        self.names = list(names)
        self._fmt = [',{"timestamp":{"sec":%d,"nsec":%d},"parent_frame_id":"world",'
                     '"child_frame_id":' + json.dumps(n) + ',"translation":{"x":%.5f,'
                     '"y":%.5f,"z":%.5f},"rotation":{"x":%.6f,"y":%.6f,"z":%.6f,'
                     '"w":%.6f}}' for n in self.names]

    def fresh(self) -> list[float]:
        """A ``last`` for a new consumer (flat, as ``poses``): every body is written at its
        first call."""
        return [math.inf] * (7 * len(self.names))

    def moved(self, poses: list[float], last: list[float], sec: int, nsec: int) -> str:
        """The transforms (each led by a comma) of the bodies whose pose in ``poses`` moved by
        more than ``MOVED`` from ``last``, which is updated; "" where none did."""
        if len(poses) != len(last):
            raise ValueError(f"{len(poses)} numbers for {len(last) // 7} poses of 7")
        if not poses or max(map(abs, map(sub, poses, last))) <= MOVED:
            return ""  # most ticks: one pass over every number, no body looked at alone
        out = []
        for k, fmt in enumerate(self._fmt):
            pose = poses[7 * k:7 * k + 7]
            if max(map(abs, map(sub, pose, last[7 * k:7 * k + 7]))) > MOVED:
                last[7 * k:7 * k + 7] = pose
                x, y, z, w, qx, qy, qz = pose
                out.append(fmt % (sec, nsec, x, y, z, qx, qy, qz, w))
        return "".join(out)
