"""Campaign: missions x seeds in worker processes (or on a Ray cluster), with statistics."""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from flexbt import yamlio
from flexbt.errors import ConfigError
from flexbt.testing.trial import Trial, TrialResult, run_trial


def discover(paths: Iterable[str | Path]) -> list[Path]:
    """The ``.tree`` files with ``expect:`` under ``paths`` (files or folders), sorted."""
    found: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            found += [f for f in sorted(p.rglob("*.tree")) if has_expectations(f)]
        elif p.suffix == ".tree" and p.is_file():
            found.append(p)
        elif not p.exists():
            raise ConfigError(f"{p}: no such file or folder")
        else:
            raise ConfigError(f"{p}: not a .tree mission")
    return found


def has_expectations(path: Path) -> bool:
    try:
        data = yamlio.load(path)
    except ConfigError:
        return True  # let the run say what is wrong with it
    return isinstance(data, dict) and bool(data.get("expect"))


def mission_seeds(path: Path) -> list[int]:
    """The seeds a mission names (``seeds:``), else its one ``mission: seed:``."""
    from flexbt.seeds import read_seeds

    data = yamlio.load(path)
    if isinstance(data, dict) and "seeds" in data:
        return read_seeds(data["seeds"], yamlio.where(data, "seeds") or str(path))
    meta = data.get("mission") if isinstance(data, dict) else None
    return [int(meta.get("seed", 0))] if isinstance(meta, dict) else [0]


@dataclass(frozen=True)
class CampaignOptions:
    """How a campaign runs: workers, recordings, a Ray cluster, extra skills."""

    workers: int = 0              # 0: the number of cores
    record_dir: str = ""          # "" : no recordings
    keep_all: bool = False
    ray_address: str = ""         # run on a Ray cluster ("local": a local Ray instance)
    skills: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.workers < 0:
            raise ConfigError(f"-j {self.workers}: give a number of workers >= 1")

    @property
    def n_workers(self) -> int:
        return self.workers or (os.cpu_count() or 1)


def run_campaign(trials: list[Trial], options: CampaignOptions,
                 progress: Callable[[TrialResult], None] | None = None) -> list[TrialResult]:
    """Every trial, in parallel; results in the order of ``trials``."""
    if options.ray_address:
        results = _run_ray(trials, options, progress)
    elif options.n_workers == 1 or len(trials) == 1:
        results = []
        for t in trials:
            results.append(run_trial(t))
            if progress:
                progress(results[-1])
    else:
        results = _run_pool(trials, options, progress)
    order = {(t.mission, t.seed): k for k, t in enumerate(trials)}
    return sorted(results, key=lambda r: order[(r.mission, r.seed)])


def warm_up() -> None:
    """Import the executive and load the compiled collision checker in this process: done once,
    before a campaign, so that workers forked from it start warm (each would spend about 2 s)."""
    import numpy as np
    import pinocchio as pin

    import flexbt.trees.executive  # noqa: F401  (the skills, the motion and perception stacks)
    from flexbt.motion.executor import _first_event as first_event
    from flexbt.motion.ik import IKSolver
    from flexbt.motion.navigation import _track as track
    from flexbt.motion.spheres import SphereChecker
    from flexbt.robot.model import RobotModel
    from flexbt.robot.spec import DEFAULT_ROBOT, load_robot_spec
    from flexbt.sim.robot_handle import _ramp as ramp
    from flexbt.trees.registry import SkillRegistry

    SkillRegistry.default()
    robot = RobotModel(load_robot_spec(DEFAULT_ROBOT))
    q = pin.neutral(robot.model)
    checker = SphereChecker(robot, [], q, [])
    arm = np.asarray(q[robot.arm_idx], float)
    checker.is_valid(arm)
    checker.motion_valid(arm, arm, 0.1)
    IKSolver(robot).solve(robot.tcp_pose(q), q)  # its compiled step, too
    first_event(np.zeros((1, 1)), np.zeros(1, np.int64), np.zeros((1, 1)), 0, np.zeros(1),
                1.0, 0.1, 0.1, 1.0)  # and the executor's check
    ramp(1, False, 0.0, 0.0, 0.0, np.zeros(3), np.zeros(3), np.ones(3), np.ones(3), 0.002,
         np.inf, 0.0)
    track(np.zeros((2, 3)), 0, 0.0, 0.0, 0.1)  # and the base's ramp and path tracking


def _start_method() -> str:
    # fork from the warm parent where that is safe: Linux, no other thread that could hold a
    # lock across the fork, and no GL driver state (its threads are not forked)
    from flexbt.sim.offscreen import gl_used

    if sys.platform.startswith("linux") and threading.active_count() == 1 and not gl_used():
        return "fork"
    return "spawn"


def _run_pool(trials: list[Trial], options: CampaignOptions,
              progress: Callable[[TrialResult], None] | None) -> list[TrialResult]:
    ctx = multiprocessing.get_context(_start_method())
    results = []
    with ctx.Pool(min(options.n_workers, len(trials)), maxtasksperchild=None) as pool:
        for r in pool.imap_unordered(run_trial, trials):
            results.append(r)
            if progress:
                progress(r)
    return results


def _run_ray(trials: list[Trial], options: CampaignOptions,
             progress: Callable[[TrialResult], None] | None) -> list[TrialResult]:
    try:
        import ray
    except ImportError:
        raise ConfigError("--ray needs Ray: pip install 'flexbt[ray]'") from None
    if not ray.is_initialized():
        if options.ray_address == "local":
            ray.init(num_cpus=options.n_workers, include_dashboard=False,
                     log_to_driver=False)
        else:
            ray.init(address=options.ray_address, log_to_driver=False)
    remote = ray.remote(num_cpus=1)(run_trial)
    pending = [remote.remote(t) for t in trials]
    results = []
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        r = ray.get(done[0])
        results.append(r)
        if progress:
            progress(r)
    return results


# --- statistics ----------------------------------------------------------------------------------
def wilson(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval for a success rate (95% by default)."""
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    denom = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def percentile(values: list[float], q: float) -> float:
    if not values:
        return 0.0
    s = sorted(values)
    k = (len(s) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def stats(results: list[TrialResult], wall_s: float, workers: int) -> dict[str, Any]:
    n = len(results)
    ok = sum(r.ok for r in results)
    lo, hi = wilson(ok, n)
    sims = [r.sim_time_s for r in results]
    fleet, safety = fleet_stats(results), safety_stats(results)
    return {**({"fleet": fleet} if fleet else {}), **({"safety": safety} if safety else {}),
        "trials": n, "successes": ok, "rate": ok / n if n else 0.0,
        "rate_ci95": [lo, hi],
        "sim_time_mean_s": sum(sims) / n if n else 0.0,
        "sim_time_p95_s": percentile(sims, 0.95),
        "failures": dict(Counter(r.failure_class for r in results if not r.ok)),
        "wall_time_s": wall_s, "workers": workers,
        "missions_per_minute": n / wall_s * 60.0 if wall_s > 0 else 0.0,
        "failed": [{"mission": r.mission, "seed": r.seed, "class": r.failure_class,
                    "reason": r.reason, "recording": r.recording} for r in results if not r.ok],
    }


def fleet_stats(results: list[TrialResult]) -> dict[str, Any] | None:
    """Over the fleet trials: robot-robot contacts, deadlocks broken, the longest waits."""
    runs = [r.run.fleet for r in results if r.run is not None and r.run.fleet]
    if not runs:
        return None
    ok = [r.run.fleet for r in results if r.ok and r.run.fleet]
    return {"trials": len(runs), "contacts": sum(f["contacts"] for f in runs),
            "max_traffic_wait_s_successes": max((f["max_traffic_wait_s"] for f in ok),
                                                default=0.0),
            "trials_with_contacts": sum(1 for f in runs if f["contacts"]),
            "deadlocks": sum(f["deadlocks"] for f in runs),
            "max_wait_s": max(f["max_wait_s"] for f in runs),
            "max_traffic_wait_s": max(f["max_traffic_wait_s"] for f in runs)}


def safety_stats(results: list[TrialResult]) -> dict[str, Any] | None:
    """Over the trials with people: violations, the smallest true margin, the strongest
    contact, protective stops."""
    runs = [r.run.safety for r in results if r.run is not None and r.run.safety]
    if not runs:
        return None
    margins = [s["min_true_margin_m"] for s in runs if s["min_true_margin_m"] is not None]
    return {"trials": len(runs), "violations": sum(s["violations"] for s in runs),
            "trials_with_violations": sum(1 for s in runs if s["violations"]),
            "min_true_margin_m": min(margins) if margins else None,
            "max_contact_force_n": max(s["max_contact_force_n"] for s in runs),
            "stops": sum(r["stops"] for s in runs for r in s["robots"].values()),
            "stopped_s": round(sum(r["stopped_s"] for s in runs for r in s["robots"].values()),
                               2),
            "held_s": round(sum(r.get("held_s", 0.0) for s in runs
                                for r in s["robots"].values()), 2)}


def per_mission(results: list[TrialResult]) -> dict[str, dict[str, Any]]:
    """Trials, successes, rate and mean simulated time of each mission."""
    out: dict[str, dict[str, Any]] = {}
    for r in results:
        m = out.setdefault(r.name, {"trials": 0, "successes": 0, "sim_time_s": 0.0})
        m["trials"] += 1
        m["successes"] += int(r.ok)
        m["sim_time_s"] += r.sim_time_s
    for m in out.values():
        m["rate"] = m["successes"] / m["trials"]
        m["sim_time_mean_s"] = m.pop("sim_time_s") / m["trials"]
    return out


def timed_campaign(trials: list[Trial], options: CampaignOptions,
                   progress: Callable[[TrialResult], None] | None = None
                   ) -> tuple[list[TrialResult], float]:
    if not options.ray_address:
        warm_up()  # outside the timing, with one worker as with several
    start = time.perf_counter()
    results = run_campaign(trials, options, progress)
    return results, time.perf_counter() - start
