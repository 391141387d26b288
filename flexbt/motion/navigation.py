"""Base navigation: OMPL in SE(2) around the scene's fixtures, and a path follower.

The validity of a base pose is the whole robot (footprint, mast, the arm as it is held) against the
scene's fixed obstacles, with a safety padding. The follower drives the base's velocity servos
towards a look-ahead point on the path, never blocks, and reports a blocked base with its reason.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numba
import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.planner import PLANNERS, _simplify, first_invalid_segment
from flexbt.motion.status import MotionStatus
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.world import World

FloorCheck = Callable[[float, float], bool]  # is a base position clear of other robots?


@dataclass(frozen=True)
class NavigationOptions:
    """Base planning and path following: planner, time, padding and the follower's gains."""

    planner: str = "RRTConnect"
    time_limit: float = 2.0          # s
    simplify_rounds: int = 8         # shortcutting rounds (a count: repeatable)
    resolution: float = 0.02         # m (and rad) between checked poses
    padding: float = 0.05            # m kept from fixtures
    bounds: tuple[float, float, float, float] = (-4.0, 4.0, -4.0, 4.0)  # x_min x_max y_min y_max
    position_tolerance: float = 0.02  # m
    yaw_tolerance: float = 0.03      # rad
    lookahead: float = 0.25          # m
    stuck_time: float = 3.0          # s without progress: blocked
    seed: int = 0

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise FlexbtError(f"unknown planner '{self.planner}'; planners are: "
                              f"{', '.join(PLANNERS)}")
        for name in ("time_limit", "resolution", "position_tolerance", "yaw_tolerance",
                     "lookahead", "stuck_time"):
            if getattr(self, name) <= 0:
                raise FlexbtError(f"navigation option {name} must be positive")


@dataclass(frozen=True)
class BasePlan:
    """A planned base path in SE(2), or why there is none."""

    success: bool
    reason: str = ""
    waypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    plan_ms: float = 0.0

    @property
    def length(self) -> float:
        if len(self.waypoints) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.waypoints[:, :2], axis=0), axis=1)))


class BasePlanner:
    """Plans base poses (x, y, yaw) for the robot held in ``q_full`` (arm, head, gripper)."""

    def __init__(self, checker: CollisionChecker, options: NavigationOptions = NavigationOptions()
                 ) -> None:
        if checker.robot.spec.base is None:
            raise FlexbtError(f"robot '{checker.robot.spec.name}' has no mobile base")
        self.checker = checker
        self.options = options
        self.base_idx = checker.robot.base_idx

    def pose_valid(self, q_full: np.ndarray, pose: np.ndarray,
                   free: FloorCheck | None = None) -> bool:
        q = q_full.copy()
        q[self.base_idx] = pose
        return self.checker.is_valid(q) and (free is None or free(pose[0], pose[1]))

    def plan(self, q_full: np.ndarray, goal: np.ndarray, free: FloorCheck | None = None,
             time_limit: float | None = None) -> BasePlan:
        """A path from where ``q_full`` stands to ``goal``; ``free``: a check of the floor
        beside the fixtures (other robots' claims), with ``time_limit`` for a try around them."""
        opts = self.options if time_limit is None else replace(self.options,
                                                              time_limit=time_limit)
        start = q_full[self.base_idx].copy()
        goal = np.asarray(goal, float)
        if not self.pose_valid(q_full, start):
            q = q_full.copy()
            return BasePlan(False, "the base starts in collision ("
                            f"{self.checker.describe_collision(q)})")
        if not self.pose_valid(q_full, goal):
            q = q_full.copy()
            q[self.base_idx] = goal
            return BasePlan(False, f"the goal pose ({goal[0]:.2f}, {goal[1]:.2f}, "
                            f"{goal[2]:.2f}) is blocked ({self.checker.describe_collision(q)})")
        if free is not None and not free(goal[0], goal[1]):
            return BasePlan(False, f"the goal pose ({goal[0]:.2f}, {goal[1]:.2f}) is taken by "
                            "another robot")
        x0, x1, y0, y1 = opts.bounds
        if not (x0 <= goal[0] <= x1 and y0 <= goal[1] <= y1):
            return BasePlan(False, f"the goal ({goal[0]:.2f}, {goal[1]:.2f}) is outside the "
                            f"navigation bounds {opts.bounds}")
        t0 = time.perf_counter()
        waypoints = _solve_se2(self, opts, q_full, start, goal, free)
        plan_ms = (time.perf_counter() - t0) * 1000
        if waypoints is None:
            return BasePlan(False, f"no collision-free base path to ({goal[0]:.2f}, "
                            f"{goal[1]:.2f}) within {opts.time_limit:g} s: the way is blocked",
                            plan_ms=plan_ms)
        bad = first_invalid_segment(waypoints, lambda p: self.pose_valid(q_full, p, free),
                                    opts.resolution / 2)
        if bad is not None:
            return BasePlan(False, f"the base path collides between waypoints {bad} and "
                            f"{bad + 1}", plan_ms=plan_ms)
        return BasePlan(True, "", waypoints, plan_ms)


def _solve_se2(planner: BasePlanner, opts: NavigationOptions, q_full: np.ndarray,
               start: np.ndarray, goal: np.ndarray, free: FloorCheck | None
               ) -> np.ndarray | None:
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(opts.seed + 1)  # OMPL ignores 0; re-seeded per query: repeatable runs
    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, opts.bounds[0])
    bounds.setHigh(0, opts.bounds[1])
    bounds.setLow(1, opts.bounds[2])
    bounds.setHigh(1, opts.bounds[3])
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    q = q_full.copy()
    idx = planner.base_idx
    checker = planner.checker

    checks = [0]

    def valid(state) -> bool:
        x, y = state.getX(), state.getY()
        checks[0] += 1
        if free is not None and not free(x, y):
            return False
        q[idx[0]], q[idx[1]], q[idx[2]] = x, y, state.getYaw()
        return checker.is_valid(q)

    setup.setStateValidityChecker(valid)
    si = setup.getSpaceInformation()
    si.setStateValidityCheckingResolution(opts.resolution / space.getMaximumExtent())
    s, g = space.allocState(), space.allocState()
    for st, pose in ((s, start), (g, goal)):
        st.setX(float(pose[0]))
        st.setY(float(pose[1]))
        # a base that has turned round keeps counting (its joint is unbounded): SE(2)'s is not
        yaw = float(pose[2])
        st.setYaw(yaw if -np.pi <= yaw <= np.pi else (yaw + np.pi) % (2 * np.pi) - np.pi)
    setup.setStartAndGoalStates(s, g)
    setup.setPlanner(PLANNERS[opts.planner](si))
    setup.setup()
    straight = np.array([start, goal])
    if si.checkMotion(s, g) and first_invalid_segment(
            straight, lambda p: planner.pose_valid(q_full, p, free), opts.resolution / 2) is None:
        return straight
    if free is None:
        setup.solve(opts.time_limit)
    else:  # a way around other robots: a budget of checks, not of time, so that runs repeat
        budget = _CHECK_BUDGET * opts.time_limit
        cap = time.perf_counter() + max(_RUNAWAY_S, 10 * opts.time_limit)
        setup.solve(ob.PlannerTerminationCondition(
            lambda: checks[0] > budget or time.perf_counter() > cap))
    if not setup.haveExactSolutionPath():
        return None
    path = setup.getSolutionPath()
    if path.getStateCount() > 2:
        _simplify(setup.getPathSimplifier(), path, opts.simplify_rounds)
    out = np.array([[path.getState(k).getX(), path.getState(k).getY(), path.getState(k).getYaw()]
                    for k in range(path.getStateCount())])
    out[:, 2] = np.unwrap(out[:, 2])
    return out


_CHECK_BUDGET = 20000  # validity checks per second of time limit, for repeatable detours
_RUNAWAY_S = 60.0  # s: a guard only (a loaded machine checks 1,500 poses/s); the budget ends it
_PERIOD = 0.01  # s: a base controller at 100 Hz; the base's own servo loop ramps between
_NO_ACTUATORS = np.zeros(0, int)  # it commands the base's ramp, not the servos


class BaseFollower:
    """Drives the base along a planned path (a batch controller of the world; never blocks)."""

    def __init__(self, world: World, robot: RobotHandle, waypoints: np.ndarray,
                 options: NavigationOptions = NavigationOptions()) -> None:
        self.world, self.robot = world, robot
        self.path = _densify(np.asarray(waypoints, float), 0.02)
        self.options = options
        self.status = MotionStatus.RUNNING
        self.reason = ""
        self._progress = 0
        self._best_dist = np.inf
        self._best_index = 0
        self._last_progress_t = 0.0
        self._every = max(1, round(_PERIOD / world.timestep))  # steps between updates
        self._due = 0  # steps until the next update

    def start(self) -> None:
        self._last_progress_t = self.world.time
        self._due = 0
        self.world.add_batch_controller(self)

    def _finish(self, status: MotionStatus, reason: str = "") -> None:
        self.status, self.reason = status, reason
        self.robot.set_base_velocity(0.0, 0.0, 0.0)
        self.world.remove_batch_controller(self)

    # --- as the world's batch controller: an update every _PERIOD, the base's ramp between ---
    def horizon(self) -> int:
        return self._due or self._every

    def commands(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        if self._due == 0:
            self._update()
        self._due = (self._due - n) % self._every
        return _NO_ACTUATORS, np.zeros((n, 0))

    def observe(self, qpos: np.ndarray, times: np.ndarray) -> None:
        pass  # its checks are its updates'

    def halt(self, reason: str = "halted") -> None:
        if self.status == MotionStatus.RUNNING:
            self._finish(MotionStatus.FAILED, reason)

    def _update(self) -> None:
        opts = self.options
        pose = self.robot.base_pose()
        override = self.robot.override
        if override is not None and override.fault:
            self._finish(MotionStatus.FAILED, override.fault)
            return
        goal = self.path[-1]
        self._progress, ahead, dist_goal = _track(self.path, self._progress, pose[0], pose[1],
                                                  opts.lookahead)
        target = self.path[ahead]
        yaw_err = float((goal[2] - pose[2] + np.pi) % (2 * np.pi) - np.pi)
        if dist_goal < opts.position_tolerance and abs(yaw_err) < opts.yaw_tolerance:
            self._finish(MotionStatus.SUCCEEDED)
            return
        if ahead >= len(self.path) - 1:
            self.robot.set_base_target(*goal)
        else:
            direction = target[:2] - pose[:2]
            speed = self.robot.spec.base.velocity_limits[0]
            v = direction / max(np.linalg.norm(direction), 1e-9) * min(speed, 2.0 * dist_goal)
            dyaw = float((target[2] - pose[2] + np.pi) % (2 * np.pi) - np.pi)
            self.robot.set_base_velocity(v[0], v[1], 2.0 * dyaw, frame="world")
        remaining = dist_goal + 0.2 * abs(yaw_err)
        if remaining < self._best_dist - 0.005:
            self._best_dist, self._last_progress_t = remaining, self.world.time
            self._best_index = max(self._best_index, self._progress)
        elif self._progress > self._best_index + 1:  # along a way round, away from the goal
            self._best_index, self._last_progress_t = self._progress, self.world.time
        elif override is not None and override.target < 1.0:  # slowed by safety: not blocked
            self._last_progress_t = self.world.time
        elif self.world.time - self._last_progress_t > opts.stuck_time:
            self._finish(MotionStatus.FAILED, f"the base is blocked at ({pose[0]:.2f}, "
                         f"{pose[1]:.2f}): no progress for {opts.stuck_time:g} s, "
                         f"{dist_goal:.2f} m from the goal")


@numba.njit(cache=True)
def _track(path, progress, x, y, lookahead):
    """Along ``path`` from the point ``progress``: the nearest of the next 50 points (the new
    progress), the first point from it on that is ``lookahead`` away (else the goal), and the
    distance to the goal."""
    n = path.shape[0] - progress
    nearest, best = 0, np.inf
    for i in range(min(50, n)):
        d = math.hypot(path[progress + i, 0] - x, path[progress + i, 1] - y)
        if d < best:
            nearest, best = i, d
    ahead = progress + n - 1
    for i in range(nearest, n - 1):
        if math.hypot(path[progress + i, 0] - x, path[progress + i, 1] - y) >= lookahead:
            ahead = progress + i
            break
    goal = math.hypot(path[-1, 0] - x, path[-1, 1] - y)
    return progress + nearest, ahead, goal


def _densify(waypoints: np.ndarray, step: float) -> np.ndarray:
    out = [waypoints[0]]
    for a, b in itertools.pairwise(waypoints):
        n = max(1, int(np.ceil(np.linalg.norm(b[:2] - a[:2]) / step)))
        out.extend(a + (b - a) * k / n for k in range(1, n + 1))
    return np.array(out)
