"""TrafficGrid: the floor as cells that robots claim before they drive, so that bases never meet.

Every robot always holds the cells under its footprint (a disk: half its diagonal plus a
clearance). Before it drives it claims the cells its footprint sweeps along the whole path, all
at once or not at all; while it drives the cells behind it go back. Two claims never overlap, so
two robots that hold their claims cannot touch. A planner plans against the others' claims
(their poses and their committed paths), with one more cell of margin than a claim stamps.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Collection
from dataclasses import dataclass

import numpy as np

from flexbt.errors import FlexbtError


@dataclass(frozen=True)
class TrafficOptions:
    """The grid's cell size and extent, and the clearance kept between two footprints."""

    cell: float = 0.05                                           # m
    bounds: tuple[float, float, float, float] = (-4.0, 4.0, -4.0, 4.0)  # x_min x_max y_min y_max
    clearance: float = 0.05                                      # m added to each footprint
    progress_every: int = 5                                      # ticks between claim updates

    def __post_init__(self) -> None:
        if self.cell <= 0 or self.clearance < 0:
            raise FlexbtError("traffic: cell must be positive and clearance >= 0")
        if self.bounds[0] >= self.bounds[1] or self.bounds[2] >= self.bounds[3]:
            raise FlexbtError(f"traffic: bounds {self.bounds} are empty")


def _disk(radius_cells: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell offsets whose cells a disk of that radius (in cells) touches."""
    r = math.ceil(radius_cells + 1)
    di, dj = np.mgrid[-r:r + 1, -r:r + 1]
    keep = np.hypot(di, dj) <= radius_cells + 0.71
    return di[keep], dj[keep]


class TrafficGrid:
    """Claims of floor cells per robot; ``version`` counts the changes."""

    def __init__(self, radii: dict[str, float], options: TrafficOptions = TrafficOptions()) -> None:
        self.options = options
        x0, x1, y0, y1 = options.bounds
        self.shape = (math.ceil((x1 - x0) / options.cell),
                      math.ceil((y1 - y0) / options.cell))
        self.radii = {r: float(v) + options.clearance for r, v in radii.items()}
        self._disks = {r: _disk(v / options.cell) for r, v in self.radii.items()}
        # a planner's check: one more cell than a claim, so that a path checked pose by pose
        # claims no cell another robot holds between the poses
        self._plan_disks = {r: _disk(v / options.cell + 1) for r, v in self.radii.items()}
        self.claims = {r: np.zeros(self.shape, bool) for r in radii}
        self.paths: dict[str, np.ndarray | None] = {r: None for r in radii}
        self._progress = {r: 0 for r in radii}
        self.version = 0

    # --- cells ------------------------------------------------------------------------------------
    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        o = self.options
        i = np.floor((xy[:, 0] - o.bounds[0]) / o.cell).astype(int)
        j = np.floor((xy[:, 1] - o.bounds[2]) / o.cell).astype(int)
        return i, j

    def _stamp(self, robot: str, xy: np.ndarray, disks: dict | None = None) -> np.ndarray:
        """The cells the robot's footprint covers at the points ``xy`` (n x 2)."""
        di, dj = (disks or self._disks)[robot]
        i, j = self._cells(np.atleast_2d(xy))
        ii = np.clip((i[:, None] + di[None, :]).ravel(), 0, self.shape[0] - 1)
        jj = np.clip((j[:, None] + dj[None, :]).ravel(), 0, self.shape[1] - 1)
        mask = np.zeros(self.shape, bool)
        mask[ii, jj] = True
        return mask

    def _sweep(self, path: np.ndarray) -> np.ndarray:
        """The path's points at least every cell along it."""
        xy = np.asarray(path, float)[:, :2]
        out = [xy[:1]]
        for a, b in itertools.pairwise(xy):
            n = max(1, math.ceil(np.linalg.norm(b - a) / self.options.cell))
            out.append(a + (b - a) * (np.arange(1, n + 1)[:, None] / n))
        return np.concatenate(out)

    def others(self, robot: str, among: Collection[str] | None = None) -> np.ndarray:
        """What every other robot holds (of ``among`` only, where given)."""
        out = np.zeros(self.shape, bool)
        for other, claim in self.claims.items():
            if other != robot and (among is None or other in among):
                out |= claim
        return out

    # --- claims -----------------------------------------------------------------------------------
    def hold(self, robot: str, pose: np.ndarray) -> list[str]:
        """Claim only the footprint at ``pose`` (standing); the robots it overlaps (none: held)."""
        return self._claim(robot, self._stamp(robot, np.asarray(pose)[:2]), None)

    def claim_path(self, robot: str, pose: np.ndarray, path: np.ndarray) -> list[str]:
        """Claim the footprint from ``pose`` along ``path``, all at once: the robots whose cells
        it would take (none: claimed)."""
        sweep = self._sweep(np.vstack([np.asarray(pose)[None, :2], np.asarray(path)[:, :2]]))
        return self._claim(robot, self._stamp(robot, sweep), sweep)

    def _claim(self, robot: str, mask: np.ndarray, sweep: np.ndarray | None) -> list[str]:
        conflicts = self.conflicts(robot, mask)
        if conflicts:
            return conflicts
        self.claims[robot] = mask
        self.paths[robot] = sweep
        self._progress[robot] = 0
        self.version += 1
        return []

    def conflicts(self, robot: str, mask: np.ndarray) -> list[str]:
        return sorted(o for o, c in self.claims.items() if o != robot and (c & mask).any())

    def progress(self, robot: str, pose: np.ndarray) -> None:
        """Give back the cells behind a driving robot: it keeps its footprint and the rest of
        its path from the nearest point on it."""
        sweep = self.paths[robot]
        if sweep is None:
            return
        start = self._progress[robot]
        ahead = sweep[start:start + 40]
        k = start + int(np.argmin(np.hypot(ahead[:, 0] - pose[0], ahead[:, 1] - pose[1])))
        if k == start and start > 0:
            return
        self._progress[robot] = k
        mask = self._stamp(robot, np.vstack([np.asarray(pose)[None, :2], sweep[k:]]))
        self.claims[robot] = mask & self.claims[robot] | self._stamp(robot, pose[:2])
        self.version += 1

    def footprint_sweep(self, robot: str, path: np.ndarray) -> np.ndarray:
        """The cells the robot's footprint covers driving ``path``."""
        return self._stamp(robot, self._sweep(np.asarray(path)))

    def blockers(self, robot: str, path: np.ndarray | None = None,
                 sweep: np.ndarray | None = None) -> list[str]:
        """The robots whose claims lie on the footprint's sweep of ``path`` (or on ``sweep``,
        one :meth:`footprint_sweep` made before)."""
        return self.conflicts(robot, self.footprint_sweep(robot, path) if sweep is None
                              else sweep)

    def free_check(self, robot: str, among: Collection[str] | None = None
                   ) -> Callable[[float, float], bool]:
        """Is the robot's footprint at (x, y) clear of every other robot's claim (of ``among``
        only, where given; with the planner's margin)? Against the claims as they are now."""
        blocked = self.others(robot, among)
        if not blocked.any():
            return lambda x, y: True
        di, dj = self._plan_disks[robot]
        o, (ni, nj) = self.options, self.shape

        def free(x: float, y: float) -> bool:
            i = int((x - o.bounds[0]) // o.cell)
            j = int((y - o.bounds[2]) // o.cell)
            return not blocked[np.clip(i + di, 0, ni - 1), np.clip(j + dj, 0, nj - 1)].any()

        return free

    def in_the_way(self, robot: str, pose: np.ndarray, other: str, path: np.ndarray) -> bool:
        """Would ``robot`` standing at ``pose`` be in the way of ``other`` driving ``path``?"""
        here = self._stamp(robot, np.asarray(pose)[:2])
        return bool((here & self._stamp(other, self._sweep(np.asarray(path)))).any())
