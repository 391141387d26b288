"""ScannerCoverage: where on a cell's floor a person could stand unseen by every one of the
cell's own safety laser scanners, as a scanner layout tool (SICK's Safety Designer, Pilz's
PSENscan configurator) shows the shadows of a layout before it is commissioned.

The cell is the scene as its file lays it out (fixtures, and free bodies such as a cart where
they stand: the same model the scanners' contours are taught on; no robots, objects or people).
A point of the floor is *standable* where a ray down from above reaches the floor (not under a
table top or inside a fixture); it is *seen* by a scanner when it lies within the scanner's
range and field of view and the beam from the scanner's window to it, in the scan plane, meets
nothing first. A robot's base scanner moves with the robot and is left out: what a layout must
cover is the floor round each place the robots work, whatever stands where.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.scene.spec import SceneSpec
from flexbt.sim.scanner import CELL_SCANNER_RANGE, COLLISION_GEOMS, ScannerOptions, map_model

_ABOVE = 2.5  # m: rays down start here, above every fixture


@dataclass(frozen=True)
class CoverageOptions:
    """The grid, the scan plane and the scanners' reach."""

    step: float = 0.1        # m between grid points
    height: float = ScannerOptions.height  # m, the scan plane above the floor (a shin)
    range: float = CELL_SCANNER_RANGE  # m, a cell scanner's reach
    near: float = 2.5        # m: a shadow this close to a work place is reported with it

    def __post_init__(self) -> None:
        for name in ("step", "height", "range", "near"):
            if not getattr(self, name) > 0:
                raise FlexbtError(f"coverage option {name} must be > 0, got "
                                  f"{getattr(self, name)}")


@dataclass(frozen=True)
class CoverageMap:
    """A grid over the floor: which points a person can stand on, how many scanners see each."""

    xs: np.ndarray
    ys: np.ndarray
    standable: np.ndarray    # len(ys) x len(xs), bool
    seen_by: np.ndarray      # len(ys) x len(xs), scanners that see the point
    step: float
    places: dict[str, tuple[float, float]] = field(default_factory=dict)

    @property
    def shadows(self) -> np.ndarray:
        """k x 2: the standable points that no scanner sees."""
        rows, cols = np.nonzero(self.standable & (self.seen_by == 0))
        return np.stack([self.xs[cols], self.ys[rows]], 1)

    @property
    def covered_fraction(self) -> float:
        total = int(self.standable.sum())
        return float((self.standable & (self.seen_by > 0)).sum() / total) if total else 1.0

    def nearest_shadow(self, x: float, y: float) -> float | None:
        """Metres from (x, y) to the nearest unseen standable point (None: there is none)."""
        shadows = self.shadows
        if not len(shadows):
            return None
        return float(np.min(np.linalg.norm(shadows - (x, y), axis=1)))

    def summary(self, near: float) -> dict[str, object]:
        """What ``flexbt robots coverage --json`` prints."""
        shadows, cell = self.shadows, self.step ** 2
        places = {}
        for name, (x, y) in self.places.items():
            gaps = np.linalg.norm(shadows - (x, y), axis=1)
            places[name] = {"nearest_shadow_m": round(float(gaps.min()), 3) if len(gaps) else None,
                            "shadow_m2_within_near": round(int((gaps < near).sum()) * cell, 3)}
        return {"covered_fraction": round(self.covered_fraction, 4),
                "standable_m2": round(float(self.standable.sum()) * cell, 2),
                "shadow_m2": round(len(shadows) * cell, 2), "near_m": near, "places": places}


def scanner_coverage(scene: SceneSpec, options: CoverageOptions = CoverageOptions()
                     ) -> CoverageMap:
    """The coverage of ``scene``'s cell scanners (``scanners:``) over its floor."""
    model, data = map_model(scene.model_path)  # the model the scanners' contours are taught on
    floor = _floor(model)
    (x0, x1), (y0, y1) = _extent(model, floor)
    xs = np.arange(x0 + options.step / 2, x1, options.step)
    ys = np.arange(y0 + options.step / 2, y1, options.step)
    standable = np.zeros((len(ys), len(xs)), bool)
    seen_by = np.zeros((len(ys), len(xs)), np.int32)
    geom = np.array([-1], np.int32)
    down = np.array([0.0, 0.0, -1.0])
    for r, y in enumerate(ys):
        for c, x in enumerate(xs):
            mujoco.mj_ray(model, data, np.array([x, y, _ABOVE]), down, COLLISION_GEOMS, 1, -1,
                          geom)
            standable[r, c] = int(geom[0]) == floor
    for sx, sy, yaw, fov in scene.scanners:
        seen_by += _seen(model, data, (sx, sy, yaw, fov), xs, ys, standable, options)
    places = {name: (float(loc.base_pose[0]), float(loc.base_pose[1]))
              for name, loc in scene.locations.items() if loc.base_pose is not None}
    return CoverageMap(xs, ys, standable, seen_by, options.step, places)


def _floor(model: mujoco.MjModel) -> int:
    planes = [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE]
    if not planes:
        raise FlexbtError("the scene has no floor (a plane geom) to check the coverage of")
    return planes[0]


def _extent(model: mujoco.MjModel, floor: int) -> tuple[tuple[float, float], ...]:
    """The floor plane's x and y extent (its size's half-lengths about its position)."""
    hx, hy = model.geom_size[floor][:2]
    px, py = model.geom_pos[floor][:2]
    if hx <= 0 or hy <= 0:
        raise FlexbtError("the scene's floor is an infinite plane: give it a size to check "
                          "its coverage")
    return (px - hx, px + hx), (py - hy, py + hy)


def _seen(model: mujoco.MjModel, data: mujoco.MjData, scanner: tuple[float, float, float, float],
          xs: np.ndarray, ys: np.ndarray, standable: np.ndarray, options: CoverageOptions
          ) -> np.ndarray:
    """1 where the scanner's beam reaches the standable point unobstructed, else 0."""
    sx, sy, yaw, fov = scanner
    gx, gy = np.meshgrid(xs, ys)
    dx, dy = gx - sx, gy - sy
    dist = np.hypot(dx, dy)
    off = np.abs((np.arctan2(dy, dx) - yaw + np.pi) % (2 * np.pi) - np.pi)
    candidate = standable & (dist <= options.range) & (off <= np.radians(fov) / 2) & (dist > 0)
    rows, cols = np.nonzero(candidate)
    out = np.zeros(standable.shape, np.int32)
    n = len(rows)
    if not n:
        return out
    vec = np.stack([dx[rows, cols], dy[rows, cols], np.zeros(n)], 1) / dist[rows, cols, None]
    hit = np.zeros(n)
    ids = np.zeros(n, np.int32)
    mujoco.mj_multiRay(model, data, np.array([sx, sy, options.height]), vec.ravel(),
                       COLLISION_GEOMS, 1, -1, ids, hit, None, n, options.range)
    clear = (hit < 0) | (hit >= dist[rows, cols] - 1e-6)
    out[rows[clear], cols[clear]] = 1
    return out


def write_png(coverage: CoverageMap, path: Path, scanners: tuple = ()) -> None:
    """The map as a picture, north up: floor light grey, fixtures dark, seen points green by
    how many scanners see them, shadows red, work places blue, scanners black."""
    import cv2

    seen = coverage.seen_by
    image = np.full((*seen.shape, 3), 60, np.uint8)  # fixtures
    image[coverage.standable] = (225, 225, 225)
    for k in range(1, 4):
        level = coverage.standable & (np.minimum(seen, 3) == k)
        image[level] = (235 - 45 * k, 250 - 20 * k, 235 - 45 * k)
    image[coverage.standable & (seen == 0)] = (215, 40, 40)

    def pixel(x: float, y: float) -> tuple[int, int]:
        return (int((x - coverage.xs[0]) / coverage.step + 0.5),
                int((y - coverage.ys[0]) / coverage.step + 0.5))

    marks = [((x, y), (40, 80, 220)) for x, y in coverage.places.values()]
    marks += [((sx, sy), (0, 0, 0)) for sx, sy, *_ in scanners]
    for (x, y), colour in marks:
        c, r = pixel(x, y)
        if 0 <= r < image.shape[0] and 0 <= c < image.shape[1]:  # off the floor: not drawn
            image[r, c] = colour
    scale = max(1, round(0.02 / coverage.step * 40))  # about 2 cm a pixel
    big = cv2.resize(np.flipud(image), None, fx=scale, fy=scale,
                     interpolation=cv2.INTER_NEAREST)
    if not cv2.imwrite(str(path), cv2.cvtColor(big, cv2.COLOR_RGB2BGR)):
        raise FlexbtError(f"{path}: could not write the picture (is the folder there?)")
