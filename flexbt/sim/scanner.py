"""LaserScanner: a safety laser scanner on a robot's base or in the cell, seeing by MuJoCo's ray
casting.

One scan is a fan of rays in a horizontal plane from the scanner's window (``mj_multiRay``: what a
MuJoCo rangefinder array measures, cast once per scan period instead of every physics step). A beam
counts as an intrusion where it ends short of the cell's taught contour: the distance the same beam
measures in the scene as its file lays it out (fixtures, and free bodies such as a cart where they
stand at commissioning; no robots, objects or people), as a scanner's reference contour is taught
on the empty cell. Nothing here knows what a person is: anything inside the contour (a person's
legs, a cart moved into the floor, another robot) is an intrusion.

Readings carry the scanner's noise (seeded) and reach the monitor ``latency`` after their scan.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import mujoco
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.robot.model_file import compile_spec, load_mjspec
from flexbt.sim.robot_handle import RobotHandle

COLLISION_GEOMS = np.array([1, 0, 0, 0, 0, 0], np.uint8)  # group 0: what has a body
CELL_SCANNER_RANGE = 8.0  # m: a cell scanner sees across the cell (at half the beam spacing)


@dataclass(frozen=True)
class ScannerOptions:
    """A safety laser scanner (figures of a SICK microScan3 / nanoScan3 class device)."""

    height: float = 0.2            # m, scan plane above the floor
    fov_deg: float = 360.0         # two 270-degree scanners at opposite corners, as one
    resolution_deg: float = 1.0    # beam spacing: a 70 mm leg is hit up to 4 m away
    range: float = 5.0             # m, protective field range
    period: float = 0.04           # s per scan
    latency: float = 0.04          # s from a scan to its reading at the monitor
    noise: float = 0.01            # m, 1 sigma range noise
    tolerance: float = 0.06        # m a beam must fall short of the contour to count

    def __post_init__(self) -> None:
        for name in ("height", "fov_deg", "resolution_deg", "range", "period", "tolerance"):
            if getattr(self, name) <= 0:
                raise FlexbtError(f"scanner option {name} must be positive, got "
                                  f"{getattr(self, name)}")
        if self.latency < 0 or self.noise < 0:
            raise FlexbtError("scanner options latency and noise must be >= 0")

    @property
    def response_time(self) -> float:
        """From something entering the field to its reading at the monitor (s)."""
        return self.period + self.latency

    def detection_capability(self, distance: float) -> float:
        """The smallest object sure to be hit at ``distance`` (m): the beams' spacing."""
        return float(distance * np.radians(self.resolution_deg))


@dataclass(frozen=True)
class Scan:
    """One scan: when it was taken, from where, and the world points of its intrusions."""

    time: float
    origin: np.ndarray      # x, y of the scanner
    yaw: float              # the base's heading: beam angles are from it
    points: np.ndarray      # k x 2: where beams ended short of the contour
    ranges: np.ndarray      # every beam's measured range (range + 1 where nothing)


class LaserScanner:
    """Scans the cell around one robot's base (``robot``) or from a fixed ``pose`` (x, y, yaw: a
    cell-mounted scanner); readings come out ``latency`` late."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, robot: RobotHandle | None,
                 map_model_path: object, options: ScannerOptions = ScannerOptions(),
                 seed: int = 0, pose: tuple[float, float, float] | None = None) -> None:
        if (robot is None) == (pose is None):
            raise FlexbtError("a scanner is on a robot's base or at a pose in the cell")
        if robot is not None and robot.spec.base is None:
            raise FlexbtError(f"robot '{robot.instance}' has no mobile base to carry a scanner")
        self.options = options
        self._m, self._d, self.robot, self.pose = model, data, robot, pose
        self._body = -1 if robot is None else int(model.jnt_bodyid[model.joint(robot.mj_name(
            robot.spec.base.joints[-1])).id])
        n = round(options.fov_deg / options.resolution_deg)
        self.angles = -np.radians(options.fov_deg) / 2 + np.arange(n) * np.radians(
            options.resolution_deg)
        self._map_m, self._map_d = map_model(map_model_path)
        self._rng = np.random.default_rng(seed)
        self._pending: deque[Scan] = deque()
        self.latest: Scan | None = None
        self._contour: np.ndarray | None = None
        self._geom = np.zeros(n, np.int32)
        self._dist = np.zeros(n)

    def _cast(self, model: mujoco.MjModel, data: mujoco.MjData, origin: np.ndarray,
              vec: np.ndarray, exclude: int) -> np.ndarray:
        n = len(self.angles)
        mujoco.mj_multiRay(model, data, origin, vec, COLLISION_GEOMS, 1, exclude, self._geom,
                           self._dist, None, n, self.options.range)
        out = self._dist.copy()
        out[out < 0] = self.options.range + 1.0
        return out

    def scan(self) -> None:
        """Take a scan now; it is read ``latency`` later (:meth:`reading`)."""
        o = self.options
        x, y, yaw = self.robot.base_pose() if self.robot is not None else self.pose
        origin = np.array([x, y, o.height])
        ang = yaw + self.angles
        vec = np.stack([np.cos(ang), np.sin(ang), np.zeros_like(ang)], 1).ravel()
        measured = self._cast(self._m, self._d, origin, vec, self._body)
        measured = measured + self._rng.normal(0.0, o.noise, measured.shape) * (
            measured <= o.range)
        if self.robot is not None or self._contour is None:  # a fixed scanner's never changes
            self._contour = self._cast(self._map_m, self._map_d, origin, vec, -1)
        contour = self._contour
        short = (measured < np.minimum(contour, o.range) - o.tolerance) & (measured <= o.range)
        r = measured[short]
        points = np.stack([x + r * np.cos(ang[short]), y + r * np.sin(ang[short])], 1)
        self._pending.append(Scan(float(self._d.time), origin[:2].copy(), float(yaw), points,
                                  measured))

    def reading(self, now: float) -> Scan | None:
        """The newest scan whose reading has arrived by ``now``."""
        while self._pending and self._pending[0].time + self.options.latency <= now + 1e-9:
            self.latest = self._pending.popleft()
        return self.latest


def map_model(path: object) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The scene as its file lays it out: the cell the contour is taught on."""
    model = compile_spec(load_mjspec(path), path)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data
