"""DataSnapshot: the simulation arrays a recorder reads, copied in one call on the simulation's
thread and read on the writer's (``WriterThread``) while the simulation goes on.

Its attributes are named and shaped as ``MjData``'s (``qpos``, ``xpos``, ...), so a reader made
for one works on the other: ``load(copy)`` puts a copy where those views read."""

from __future__ import annotations

import mujoco
import numpy as np

FIELDS = ("qpos", "qvel", "mocap_pos", "mocap_quat", "xpos", "xquat", "xmat", "site_xpos",
          "site_xmat")


class DataSnapshot:
    """Copies of ``data``'s ``FIELDS``: ``capture()`` on the simulation's thread, ``load`` and
    the attributes on the reader's."""

    def __init__(self, data: mujoco.MjData) -> None:
        arrays = [getattr(data, name) for name in FIELDS]
        self._sources = [a.reshape(-1) for a in arrays]  # views: MjData's are contiguous
        self.buffer = np.empty(sum(a.size for a in arrays))
        offset = 0
        for name, a in zip(FIELDS, arrays, strict=True):
            setattr(self, name, self.buffer[offset:offset + a.size].reshape(a.shape))
            offset += a.size

    def capture(self) -> np.ndarray:
        """Everything, now: one flat copy (a few microseconds)."""
        return np.concatenate(self._sources)

    def load(self, copy: np.ndarray) -> None:
        """``copy`` (from ``capture``) where the attributes read it."""
        self.buffer[:] = copy
