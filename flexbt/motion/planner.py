"""ArmPlanner: OMPL joint-space planning with the collision checker, paired with its options.

Only exact solutions count. Simplification has its own time budget. A plan is a value (waypoints,
timings, length) to inspect before anything moves; a failure carries its reason.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Hashable, Iterator
from dataclasses import dataclass, field, replace

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from flexbt.errors import FlexbtError
from flexbt.motion.plan_cache import Candidate, PlanCache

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


# rad a start may lie beyond a limit, then planned from the limit: a servo held at a limit
# settles up to ~2 mrad past it (MoveIt's start_state_max_bounds_error allows 0.05)
START_TOLERANCE = 0.01


@dataclass(frozen=True)
class PlannerOptions:
    """OMPL planning: the planner, its time limit, seed and motion-checking resolution."""

    planner: str = "RRTConnect"
    range: float = 0.5              # max extension step (rad); 0: OMPL's default
    time_limit: float = 1.0         # s, planning
    simplify_rounds: int = 8        # shortcutting rounds after planning (a count: repeatable)
    resolution: float = 0.05        # rad, motion checking step while planning
    validation_step: float = 0.01   # rad (largest joint step), dense check of the final path
    seed: int = 0
    # a start in collision (an arm left pressing on something) is moved to a free state up
    # to this far (rad, any joint), the nearest of start_tries samples, as MoveIt's
    # FixStartStateCollision adapter does; 0: refused
    start_jiggle: float = 0.15
    start_tries: int = 100

    def __post_init__(self) -> None:
        if self.planner not in PLANNERS:
            raise FlexbtError(f"unknown planner '{self.planner}'; planners are: "
                              f"{', '.join(PLANNERS)}")
        for name in ("time_limit", "resolution", "validation_step"):
            if getattr(self, name) <= 0:
                raise FlexbtError(f"planner option {name} must be positive")
        if self.range < 0 or self.simplify_rounds < 0 or self.start_jiggle < 0 \
                or self.start_tries < 0:
            raise FlexbtError("planner options range, simplify_rounds, start_jiggle and "
                              "start_tries must not be negative")


@dataclass(frozen=True)
class Plan:
    """A collision-free joint path from OMPL, simplified, with its timings."""

    success: bool
    reason: str = ""
    waypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    planner: str = ""
    plan_ms: float = 0.0
    simplify_ms: float = 0.0
    validate_ms: float = 0.0
    checks: int = 0
    cached: bool = False  # a stored path reused (see PlanCache), re-validated now

    @property
    def total_ms(self) -> float:
        return self.plan_ms + self.simplify_ms + self.validate_ms

    @property
    def length(self) -> float:
        if len(self.waypoints) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)))


class ArmPlanner:
    """Plans for ``dof`` joints between ``lower`` and ``upper`` with ``is_valid(q)``."""

    def __init__(self, is_valid: Callable[[np.ndarray], bool], lower: np.ndarray,
                 upper: np.ndarray, options: PlannerOptions = PlannerOptions(),
                 motion_valid: Callable[[np.ndarray, np.ndarray, float], bool] | None = None,
                 motion_valid_against: Callable[[tuple], Callable] | None = None) -> None:
        self.is_valid = is_valid
        # motion_valid(a, b, step): a whole straight edge in one call (a compiled checker)
        self.motion_valid = motion_valid
        # motion_valid_against(obstacles): a motion_valid against those obstacles alone (for a
        # stored path, already checked against the rest), or None where none can be met
        self.motion_valid_against = motion_valid_against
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

    def _first_invalid(self, waypoints: np.ndarray) -> int | None:
        step = self.options.validation_step
        if self.motion_valid is None:
            return first_invalid_segment(waypoints, self.is_valid, step)
        for k in range(len(waypoints) - 1):
            if not self.motion_valid(waypoints[k], waypoints[k + 1], step):
                return k
        return None

    def plan(self, start: np.ndarray, goal: np.ndarray, cache: PlanCache | None = None,
             context: Hashable = None, scene: frozenset = frozenset(), fixed: bytes = b""
             ) -> Plan:
        """A path from ``start`` to ``goal``; with a ``cache``, a stored path near the query
        (filed under ``context``) that is clear now, else OMPL's, then stored. ``scene``: the
        obstacles now; ``fixed``: the robot's other joints now (see :class:`PlanCache`)."""
        start, goal = np.asarray(start, float), np.asarray(goal, float)
        opts = self.options
        if start.shape == self.lower.shape:  # a servo holds a joint at its limit within this
            near = (start >= self.lower - START_TOLERANCE) & (start <= self.upper + START_TOLERANCE)
            start = np.where(near, np.clip(start, self.lower, self.upper), start)
        stuck, reason = None, self._check_endpoint(start, "start")
        if reason == "start is in collision":
            free = self._free_near(start)
            if free is not None:  # planned from there; the path's first step leaves the contact
                stuck, start, reason = start, free, ""
        reason = reason or self._check_endpoint(goal, "goal")
        if reason:
            return Plan(False, reason, planner=opts.planner)
        plan = self._reuse(cache, context, start, goal, scene, fixed) \
            if cache is not None else None
        if plan is None:
            plan = self._search(start, goal)
            if cache is not None and plan.success:
                cache.store(context, plan.waypoints, scene, fixed)
        if stuck is not None and plan.success:
            plan = replace(plan, waypoints=np.vstack([stuck, plan.waypoints]))
        return plan

    def _free_near(self, start: np.ndarray) -> np.ndarray | None:
        """A collision-free state within ``start_jiggle`` of a start in collision, of
        ``start_tries`` samples drawn ever farther out (the first found is about the nearest;
        seeded: the same start gives the same state), or None."""
        opts = self.options
        rng = np.random.default_rng(opts.seed)
        for k in range(opts.start_tries):
            reach = opts.start_jiggle * (k + 1) / opts.start_tries
            q = np.clip(start + rng.uniform(-reach, reach, start.size), self.lower, self.upper)
            if self.is_valid(q):
                return q
        return None

    def _reuse(self, cache: PlanCache, context: Hashable, start: np.ndarray, goal: np.ndarray,
               scene: frozenset, fixed: bytes) -> Plan | None:
        """The first stored path near the query that is clear, checked as densely as the
        planner's own; those that are not are dropped from the cache."""
        t0 = time.perf_counter()
        for c in cache.candidates(context, start, goal, scene, fixed):
            if self._clear(c):
                cache.accept(context, c.key)
                return Plan(True, "", c.path, self.options.planner,
                            validate_ms=(time.perf_counter() - t0) * 1000, cached=True)
            cache.reject(context, c.key)
        return None

    def _clear(self, c: Candidate) -> bool:
        """Is a candidate clear now: its connections against everything, its stored part
        against what is new since it was checked (all of it where that is not known)?"""
        if c.new is None or self.motion_valid is None or self.motion_valid_against is None:
            return self._first_invalid(c.path) is None
        step, p = self.options.validation_step, c.path
        inside = range(c.first, c.last)
        for k in range(len(p) - 1):
            if k not in inside and not self.motion_valid(p[k], p[k + 1], step):
                return False
        if not c.new:
            return True
        against = self.motion_valid_against(c.new)
        return against is None or all(against(p[k], p[k + 1], step) for k in inside)

    def _search(self, start: np.ndarray, goal: np.ndarray) -> Plan:
        opts = self.options
        # Motions are checked at `resolution` while planning; a collision thinner than that step
        # can slip through, so the result is checked densely and planned again, finer, if needed.
        resolution, spent = opts.resolution, 0.0
        for attempt in range(3):
            budget = opts.time_limit - spent / 1000
            if opts.planner in _ASYMPTOTIC and attempt < 2:
                budget /= 2  # these use all the time they get: leave some for a finer retry
            plan = _solve(self, start, goal, resolution, budget, dense=attempt == 2)
            t0 = time.perf_counter()
            bad = self._first_invalid(plan.waypoints) if plan.success else None
            validate_ms = (time.perf_counter() - t0) * 1000
            spent += plan.plan_ms + validate_ms
            plan = replace(plan, plan_ms=spent - validate_ms, validate_ms=validate_ms)
            if bad is None or spent / 1000 >= opts.time_limit:
                break
            # finer, and at last as fine as the validation itself
            resolution = resolution / 2 if attempt == 0 else min(resolution, opts.validation_step)
        if plan.success and bad is not None:
            return replace(plan, success=False, waypoints=np.zeros((0, start.size)),
                           reason=f"the path found collides between waypoints {bad} and {bad + 1} "
                           f"when checked every {opts.validation_step:g} rad")
        return plan


class _EdgeValidator(ob.MotionValidator):
    """OMPL motion validator that checks a whole edge in one call."""

    def __init__(self, si, n: int, motion_valid, step: float) -> None:
        super().__init__(si)
        self.n, self.motion_valid, self.step = n, motion_valid, step
        self.a, self.b = np.empty(n), np.empty(n)

    def checkMotion(self, s1, s2, *rest) -> bool:  # OMPL's method name
        for i in range(self.n):
            self.a[i], self.b[i] = s1[i], s2[i]
        return bool(self.motion_valid(self.a, self.b, self.step))


def path_states(waypoints: np.ndarray, step: float) -> Iterator[tuple[int, np.ndarray]]:
    """The states along a path every ``step`` rad at most (each segment's end included, its
    start left to the segment before), with the index of their segment."""
    for k in range(len(waypoints) - 1):
        a, b = waypoints[k], waypoints[k + 1]
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for t in np.arange(1, n + 1) / n:
            yield k, a + t * (b - a)


def first_invalid_segment(waypoints: np.ndarray, is_valid: Callable[[np.ndarray], bool],
                          step: float) -> int | None:
    """Index of the first segment with a colliding state (checked every ``step`` rad)."""
    for k, state in path_states(waypoints, step):
        if not is_valid(state):
            return k
    return None


def _solve(planner: ArmPlanner, start: np.ndarray, goal: np.ndarray, resolution: float,
           time_limit: float, dense: bool = False) -> Plan:
    """OMPL's search. ``dense``: motions checked by the states the final check takes (every
    ``resolution`` of the largest joint step), not OMPL's (by distance), which can step over a
    sliver that the final check finds on every path it returns."""
    opts = planner.options
    n = planner.lower.size
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(opts.seed + 1)  # OMPL ignores 0; re-seeded per query: repeatable runs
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
    si.setStateValidityCheckingResolution(resolution / space.getMaximumExtent())
    motion_valid = planner.motion_valid
    if motion_valid is None and dense:
        def motion_valid(a: np.ndarray, b: np.ndarray, step: float) -> bool:
            return first_invalid_segment(np.array([a, b]), is_valid, step) is None
    if motion_valid is not None:
        validator = _EdgeValidator(si, n, motion_valid, resolution)
        si.setMotionValidator(validator)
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
        return Plan(True, "", np.array([start, goal]), opts.planner, plan_ms, checks=checks)
    setup.solve(max(time_limit, 1e-3))
    plan_ms = (time.perf_counter() - t0) * 1000
    if not setup.haveExactSolutionPath():
        return Plan(False, f"no collision-free path found within {opts.time_limit:g} s "
                    f"({opts.planner})", planner=opts.planner, plan_ms=plan_ms, checks=checks)
    path = setup.getSolutionPath()
    t0 = time.perf_counter()
    if path.getStateCount() > 2:
        _simplify(setup.getPathSimplifier(), path, opts.simplify_rounds)
    simplify_ms = (time.perf_counter() - t0) * 1000
    waypoints = np.array([[path.getState(k)[i] for i in range(n)]
                          for k in range(path.getStateCount())])
    return Plan(True, "", waypoints, opts.planner, plan_ms, simplify_ms, checks=checks)


def _simplify(simplifier: og.PathSimplifier, path: og.PathGeometric, rounds: int) -> None:
    """Shortcut for a number of rounds, each a bounded number of tries, and no clock: a seeded run
    repeats exactly on a loaded machine too (a wall-clock cap cut a fleet detour's last pass in CI).
    OMPL's own ``simplify`` runs a full pass whatever its budget."""
    if rounds == 0:
        return
    simplifier.reduceVertices(path, max(4, path.getStateCount()))
    for _ in range(rounds):
        if path.getStateCount() <= 2:
            break
        before = path.length()
        simplifier.partialShortcutPath(path, 8, 8)
        simplifier.reduceVertices(path, 4, 4)
        if before - path.length() < 1e-3 * before:
            break
    if path.getStateCount() > 2:
        simplifier.collapseCloseVertices(path, 4, 4)
