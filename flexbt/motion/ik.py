"""IKSolver: TCP pose targets to arm configurations, with limits, seeds and collision checking.

Damped least squares on the arm joints (the base, head and gripper stay as given), from the current
configuration and then from seeded random starts. Converged solutions that do not collide are
ranked by distance from the current arm configuration. A failure says why: unreachable, only in
collision, or only at the joint limits.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker
from flexbt.robot.model import RobotModel

# a descent checked every _WINDOW iterations that is still more than _STUCK_ERROR (m + rad) off
# and has not shrunk its error to _PROGRESS of the last check's is at a joint limit or in a local
# minimum: the next start is a better use of the iterations
_WINDOW, _STUCK_ERROR, _PROGRESS = 20, 0.05, 0.8


@dataclass(frozen=True)
class IKOptions:
    """Damped least-squares IK: iterations, restarts, tolerances and seeding."""

    seeds: int = 12                 # random restarts after the current configuration
    max_iterations: int = 150
    position_tolerance: float = 1e-4   # m
    rotation_tolerance: float = 1e-3   # rad
    damping: float = 1e-3
    max_step: float = 0.3           # rad per iteration
    seed: int = 0
    enough: int = 3                 # stop once this many distinct valid solutions are found

    def __post_init__(self) -> None:
        if self.seeds < 0 or self.max_iterations < 1 or self.enough < 1:
            raise FlexbtError("IK options: seeds >= 0, max_iterations >= 1, enough >= 1")
        if min(self.position_tolerance, self.rotation_tolerance, self.damping) <= 0:
            raise FlexbtError("IK options: tolerances and damping must be positive")


@dataclass(frozen=True)
class IKResult:
    """An IK answer: the best valid configuration (and the others), or why none."""

    success: bool
    q_arm: np.ndarray | None = None
    reason: str = ""
    solutions: list[np.ndarray] = field(default_factory=list)  # valid ones, best first
    position_error: float = float("inf")
    rotation_error: float = float("inf")


class IKSolver:
    """Arm IK for a TCP pose, collision-checked, with restarts from seeded samples."""
    def __init__(self, robot: RobotModel, checker: CollisionChecker | None = None,
                 options: IKOptions = IKOptions()) -> None:
        self.robot = robot
        self.checker = checker
        self.options = options
        self.model = robot.model
        self.data = self.model.createData()
        self.v_idx = np.array([self.model.idx_vs[self.model.getJointId(j)]
                               for j in robot.spec.arm.joints])
        self.lower = np.array(robot.spec.arm.lower)
        self.upper = np.array(robot.spec.arm.upper)

    def _errors(self, q: np.ndarray, target: pin.SE3, free_axis: bool
                ) -> tuple[np.ndarray, np.ndarray]:
        """Error twist in the TCP frame and the matching Jacobian rows (arm columns)."""
        pin.computeJointJacobians(self.model, self.data, q)  # forward kinematics included
        pose = pin.updateFramePlacement(self.model, self.data, self.robot.tcp_frame)
        err = pin.log6(pose.actInv(target)).vector
        jac = pin.getFrameJacobian(self.model, self.data, self.robot.tcp_frame,
                                   pin.LOCAL)[:, self.v_idx]
        if free_axis:  # any rotation about the tool axis is as good
            (a1, a2, a3), (b1, b2, b3) = pose.rotation[:, 2], target.rotation[:, 2]
            cross = np.array([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1])
            axis_err = pose.rotation.T @ cross
            err = np.concatenate([err[:3], axis_err[:2]])
            jac = jac[:5]
        return err, jac

    def _descend(self, q: np.ndarray, target: pin.SE3, free_axis: bool) -> tuple[np.ndarray,
                                                                                  float, float]:
        opts = self.options
        idx = self.robot.arm_idx
        q = q.copy()
        window = np.inf
        for k in range(opts.max_iterations):
            err, jac = self._errors(q, target, free_axis)
            pos_err, rot_err = _error_norms(err)
            if pos_err < opts.position_tolerance and rot_err < opts.rotation_tolerance:
                return q, pos_err, rot_err
            if k % _WINDOW == 0:  # far off and hardly closer than a window ago: stuck
                total = pos_err + rot_err
                if total > _STUCK_ERROR and total > _PROGRESS * window:
                    return q, pos_err, rot_err
                window = total
            q[idx] = _dls_step(jac, err, opts.damping, opts.max_step, q[idx], self.lower,
                               self.upper)
        err, _ = self._errors(q, target, free_axis)
        return q, *_error_norms(err)

    def solve(self, target: pin.SE3, q_current: np.ndarray, free_axis: bool = False) -> IKResult:
        """``q_current``: the full configuration (fixes base, head, gripper; seeds the arm)."""
        opts = self.options
        rng = np.random.default_rng(opts.seed)
        idx = self.robot.arm_idx
        current_arm = q_current[idx].copy()
        starts = [q_current.copy()]
        for _ in range(opts.seeds):
            q = q_current.copy()
            q[idx] = rng.uniform(self.lower, self.upper)
            starts.append(q)
        valid: list[np.ndarray] = []
        colliding: list[np.ndarray] = []
        best = (np.inf, np.inf)
        at_limits = 0
        for start in starts:
            q, pos_err, rot_err = self._descend(start, target, free_axis)
            if pos_err + rot_err < sum(best):
                best = (pos_err, rot_err)
            if pos_err >= opts.position_tolerance or rot_err >= opts.rotation_tolerance:
                at_limits += bool(np.any(np.isclose(q[idx], self.lower) |
                                         np.isclose(q[idx], self.upper)))
                continue
            if self.checker is not None and self.checker.in_collision(q):
                colliding.append(q)
                continue
            if not any(np.allclose(q[idx], v, atol=1e-3) for v in valid):
                valid.append(q[idx].copy())
            if len(valid) >= opts.enough:
                break
        if valid:
            valid.sort(key=lambda v: float(np.linalg.norm(v - current_arm)))
            return IKResult(True, valid[0], "", valid, *best)
        if colliding:
            return IKResult(False, None, "the pose is reachable only in collision ("
                            f"{self.checker.describe_collision(colliding[0])})", [], *best)
        why = " (the best tries end at joint limits)" if at_limits > len(starts) // 2 else ""
        return IKResult(False, None, f"unreachable: the closest TCP pose found is "
                        f"{best[0] * 1000:.1f} mm and {np.degrees(best[1]):.1f} deg away{why}",
                        [], *best)

    def cartesian_path(self, q_start: np.ndarray, direction: np.ndarray, distance: float,
                       step: float = 0.005, max_joint_step: float = 0.1,
                       at_least: float | None = None) -> tuple[np.ndarray | None, str]:
        """Arm waypoints moving the TCP ``distance`` m along ``direction`` (world) in a straight
        line, orientation kept, by small IK steps each checked for collision and joint jumps.
        With ``at_least``, a line that stops after that far is returned as far as it goes (as
        MoveIt's Cartesian path fraction), the reason saying where it stopped."""
        direction = np.asarray(direction, float)
        direction = direction / np.linalg.norm(direction)
        start_pose = self.robot.tcp_pose(q_start)
        n = max(1, int(np.ceil(distance / step)))
        q = q_start.copy()
        idx = self.robot.arm_idx
        path = [q[idx].copy()]
        for k in range(1, n + 1):
            target = pin.SE3(start_pose.rotation,
                             start_pose.translation + direction * distance * k / n)
            q_next, pos_err, rot_err = self._descend(q, target, False)
            why = ""
            if pos_err >= 1e-3 or rot_err >= 1e-2:
                why = "the next pose is out of reach"
            elif np.max(np.abs(q_next[idx] - q[idx])) > max_joint_step:
                why = "the arm would jump (near a singularity or a joint limit)"
            elif self.checker is not None and self.checker.in_collision(q_next):
                why = f"collision ({self.checker.describe_collision(q_next)})"
            if why:
                done = distance * (k - 1) / n
                reason = f"straight-line move stops after {done:.3f} m: {why}"
                if at_least is not None and done >= at_least:
                    return np.array(path), reason
                return None, reason
            q = q_next
            path.append(q[idx].copy())
        return np.array(path), ""


# --- compiled kernels -----------------------------------------------------------------------
@numba.njit(cache=True)
def _error_norms(err):
    pos = np.sqrt(err[0] * err[0] + err[1] * err[1] + err[2] * err[2])
    rot = 0.0
    for i in range(3, err.shape[0]):
        rot += err[i] * err[i]
    return pos, np.sqrt(rot)


@numba.njit(cache=True)
def _dls_step(jac, err, damping, max_step, q_arm, lower, upper):
    """Damped least squares: q + J^T (J J^T + damping I)^-1 err, no joint moving more than
    ``max_step``, within the limits (Cholesky of the small SPD system, by hand: numpy's solve
    costs more in its call than in its arithmetic here)."""
    m, n = jac.shape
    a = np.empty((m, m))
    for i in range(m):
        for j in range(i + 1):
            acc = 0.0
            for k in range(n):
                acc += jac[i, k] * jac[j, k]
            a[i, j] = acc
        a[i, i] += damping
    for j in range(m):
        acc = a[j, j]
        for k in range(j):
            acc -= a[j, k] * a[j, k]
        a[j, j] = np.sqrt(acc)
        for i in range(j + 1, m):
            acc = a[i, j]
            for k in range(j):
                acc -= a[i, k] * a[j, k]
            a[i, j] = acc / a[j, j]
    y = np.empty(m)
    for i in range(m):
        acc = err[i]
        for k in range(i):
            acc -= a[i, k] * y[k]
        y[i] = acc / a[i, i]
    for i in range(m - 1, -1, -1):
        acc = y[i]
        for k in range(i + 1, m):
            acc -= a[k, i] * y[k]
        y[i] = acc / a[i, i]
    dq = np.zeros(n)
    biggest = 0.0
    for k in range(n):
        for i in range(m):
            dq[k] += jac[i, k] * y[i]
        biggest = max(biggest, abs(dq[k]))
    scale = max(1.0, biggest / max_step)
    out = np.empty(n)
    for k in range(n):
        out[k] = min(max(q_arm[k] + dq[k] / scale, lower[k]), upper[k])
    return out
