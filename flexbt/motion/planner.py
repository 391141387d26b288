"""ArmPlanner: OMPL joint-space planning with the collision checker, paired with its options.

Only exact solutions count. Simplification has its own time budget. A plan is a value (waypoints,
timings, length) to inspect before anything moves; a failure carries its reason.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from flexbt.errors import FlexbtError

PLANNERS: dict[str, Callable] = {
    "RRTConnect": og.RRTConnect,
    "RRTstar": og.RRTstar,
    "PRMstar": og.PRMstar,
    "BITstar": og.BITstar,
    "RRT": og.RRT,
    "KPIECE1": og.KPIECE1,
    "BKPIECE1": og.BKPIECE1,
    "InformedRRTstar": og.InformedRRTstar,
}
_ASYMPTOTIC = {"RRTstar", "PRMstar", "BITstar", "InformedRRTstar"}


@dataclass(frozen=True)
class PlannerOptions:
    planner: str = "RRTConnect"
    range: float = 0.0              # max extension step (rad); 0: OMPL's default
    time_limit: float = 1.0         # s, planning
    simplify_time: float = 0.05     # s, bounded shortcutting after planning
    resolution: float = 0.02        # rad, motion checking step
    seed: int = 0

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise FlexbtError(f"unknown planner '{self.planner}'; planners are: "
                              f"{', '.join(PLANNERS)}")
        for name in ("time_limit", "resolution"):
            if getattr(self, name) <= 0:
                raise FlexbtError(f"planner option {name} must be positive")
        if self.range < 0 or self.simplify_time < 0:
            raise FlexbtError("planner options range and simplify_time must not be negative")


@dataclass(frozen=True)
class Plan:
    success: bool
    reason: str = ""
    waypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    planner: str = ""
    plan_ms: float = 0.0
    simplify_ms: float = 0.0
    checks: int = 0

    @property
    def length(self) -> float:
        if len(self.waypoints) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)))


class ArmPlanner:
    """Plans for ``dof`` joints between ``lower`` and ``upper`` with ``is_valid(q)``."""

    def __init__(self, is_valid: Callable[[np.ndarray], bool], lower: np.ndarray,
                 upper: np.ndarray, options: PlannerOptions = PlannerOptions()) -> None:
        self.is_valid = is_valid
        self.lower = np.asarray(lower, float)
        self.upper = np.asarray(upper, float)
        if self.lower.shape != self.upper.shape or np.any(self.lower >= self.upper):
            raise FlexbtError("planner bounds: need lower < upper for every joint")
        self.options = options

    def _check_endpoint(self, q: np.ndarray, what: str) -> str:
        if q.shape != self.lower.shape:
            return f"{what} has {q.size} joint values, the arm has {self.lower.size}"
        outside = np.flatnonzero((q < self.lower - 1e-9) | (q > self.upper + 1e-9))
        if outside.size:
            i = outside[0]
            return (f"{what} is outside the joint limits (joint {i}: {q[i]:.4f} not in "
                    f"[{self.lower[i]:.4f}, {self.upper[i]:.4f}])")
        if not self.is_valid(q):
            return f"{what} is in collision"
        return ""

    def plan(self, start: np.ndarray, goal: np.ndarray) -> Plan:
        start, goal = np.asarray(start, float), np.asarray(goal, float)
        opts = self.options
        for q, what in ((start, "start"), (goal, "goal")):
            reason = self._check_endpoint(q, what)
            if reason:
                return Plan(False, reason, planner=opts.planner)
        return _solve(self, start, goal)


def _solve(planner: ArmPlanner, start: np.ndarray, goal: np.ndarray) -> Plan:
    opts = planner.options
    n = planner.lower.size
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(opts.seed)  # before the planner is made: repeatable samples
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(planner.lower[i]))
        bounds.setHigh(i, float(planner.upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    buf = np.empty(n)
    is_valid = planner.is_valid
    checks = 0

    def valid(state) -> bool:
        nonlocal checks
        checks += 1
        for i in range(n):
            buf[i] = state[i]
        return is_valid(buf)

    setup.setStateValidityChecker(valid)
    si = setup.getSpaceInformation()
    si.setStateValidityCheckingResolution(opts.resolution / space.getMaximumExtent())
    s, g = space.allocState(), space.allocState()
    for i in range(n):
        s[i], g[i] = float(start[i]), float(goal[i])
    setup.setStartAndGoalStates(s, g)
    algo = PLANNERS[opts.planner](si)
    if opts.range > 0 and hasattr(algo, "setRange"):
        algo.setRange(opts.range)
    setup.setPlanner(algo)
    t0 = time.perf_counter()
    setup.setup()
    if si.checkMotion(s, g):  # the straight segment is free: nothing to search for
        plan_ms = (time.perf_counter() - t0) * 1000
        return Plan(True, "", np.array([start, goal]), opts.planner, plan_ms, 0.0, checks)
    setup.solve(opts.time_limit)
    plan_ms = (time.perf_counter() - t0) * 1000
    if not setup.haveExactSolutionPath():
        return Plan(False, f"no collision-free path found within {opts.time_limit:g} s "
                    f"({opts.planner})", planner=opts.planner, plan_ms=plan_ms, checks=checks)
    t0 = time.perf_counter()
    if opts.simplify_time > 0 and setup.getSolutionPath().getStateCount() > 2:
        setup.simplifySolution(opts.simplify_time)
    simplify_ms = (time.perf_counter() - t0) * 1000
    path = setup.getSolutionPath()
    waypoints = np.array([[path.getState(k)[i] for i in range(n)]
                          for k in range(path.getStateCount())])
    return Plan(True, "", waypoints, opts.planner, plan_ms, simplify_ms, checks)
