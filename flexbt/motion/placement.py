"""BasePlacement: choose where the base stands so that the arm reaches a target.

Candidate base poses on rings around the target, facing it, are scored: the base must be free at
the pose (arm stowed), IK must reach the target there without collision, and among those the pose
with the most joint-limit margin and the least travel wins. This is what lets one command move base
and arm together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError
from flexbt.motion.ik import IKSolver
from flexbt.motion.navigation import BasePlanner


@dataclass(frozen=True)
class PlacementOptions:
    """Whole-body placement: candidate base poses and their scoring."""

    radii: tuple[float, ...] = (0.55, 0.65, 0.75)   # m from the target to the base centre
    angles: int = 16                                 # candidates per ring
    travel_weight: float = 0.3                       # score per metre of travel
    enough: int = 4                                  # stop after this many reachable poses

    def __post_init__(self) -> None:
        if not self.radii or min(self.radii) <= 0 or self.angles < 1 or self.enough < 1:
            raise FlexbtError("placement options: radii must be positive, angles and enough >= 1")


@dataclass(frozen=True)
class Placement:
    """Where the base should stand for the arm to reach a pose, or why nowhere."""

    success: bool
    reason: str = ""
    base_pose: np.ndarray | None = None
    q_arm: np.ndarray | None = None
    score: float = -np.inf
    tried: int = 0


class BasePlacement:
    """Finds base poses from which the arm reaches a TCP pose (IK) and the base can get to (its
    planner)."""
    def __init__(self, ik: IKSolver, base_planner: BasePlanner,
                 options: PlacementOptions = PlacementOptions()) -> None:
        self.ik = ik
        self.base_planner = base_planner
        self.options = options
        self.robot = ik.robot
        spec = self.robot.spec.arm
        self.lower, self.upper = np.array(spec.lower), np.array(spec.upper)

    def candidates(self, target_xy: np.ndarray, current: np.ndarray) -> list[np.ndarray]:
        out = []
        for r in self.options.radii:
            for k in range(self.options.angles):
                theta = 2 * np.pi * k / self.options.angles
                xy = target_xy - r * np.array([np.cos(theta), np.sin(theta)])
                out.append(np.array([xy[0], xy[1], theta]))
        out.sort(key=lambda p: float(np.linalg.norm(p[:2] - current[:2])))
        return out

    def choose(self, target: pin.SE3, q_current: np.ndarray, free_axis: bool = True,
               stow: np.ndarray | None = None) -> Placement:
        """``q_current``: full configuration now; ``stow``: the arm while driving."""
        idx, base_idx = self.robot.arm_idx, self.robot.base_idx
        current = q_current[base_idx].copy()
        driving = q_current.copy()
        if stow is not None:
            driving[idx] = stow
        best: Placement | None = None
        found = tried = blocked = unreachable = 0
        for pose in self.candidates(target.translation[:2], current):
            tried += 1
            if not self.base_planner.pose_valid(driving, pose):
                blocked += 1
                continue
            q = driving.copy()
            q[base_idx] = pose
            result = self.ik.solve(target, q, free_axis=free_axis)
            if not result.success:
                unreachable += 1
                continue
            margin = float(np.min(np.minimum(result.q_arm - self.lower, self.upper - result.q_arm)))
            score = margin - self.options.travel_weight * float(np.linalg.norm(pose[:2] -
                                                                                current[:2]))
            if best is None or score > best.score:
                best = Placement(True, "", pose, result.q_arm, score, tried)
            found += 1
            if found >= self.options.enough:
                break
        if best is None:
            x, y, z = target.translation
            return Placement(False, f"no base pose reaches the target at ({x:.2f}, {y:.2f}, "
                             f"{z:.2f}): "
                             f"{blocked} of {tried} candidates blocked, {unreachable} out of reach "
                             "or only in collision", tried=tried)
        return Placement(True, "", best.base_pose, best.q_arm, best.score, tried)
