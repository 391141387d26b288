"""``flexbt bench safety``: speed and separation monitoring against people, measured.

Trials run ``trees/safety_cycle.tree`` (drive, reach, drive, reach, drive home: no perception, so
that a thousand trials fit in CI's budget) with one or two people whose routes are drawn from the
trial's seed (:mod:`flexbt.sim.crowd`): on even seeds *visitors* (in from an edge of the cell at
0.8-1.6 m/s, to one or two places anywhere on the floor: near the stations, the tray, the
robot's way; standing there up to 12 s, sometimes reaching over a table; out again), on odd seeds
*coworkers* (in to a bench of their own at least 2.4 m from where the robot works, 10-40 s there,
half of them then across the cell to a second, out by the nearest edge). Each trial is scored
by the audit against the simulator's truth
(:mod:`flexbt.trees.safety_audit`).

- ``cycle_time_ratio_vs_no_person``: the cycle's mean time with people and monitoring over its
  time with nobody in the cell (the same seeds; ``by_crowd`` has each kind's);
- ``cycle_time_ratio_vs_stop_only``: over the same trials with the baseline, a protective stop
  whenever anyone is in the scanner's field;
- ``stop_distance_max_mm``: stops commanded at random moments of arm motions at the reduced speed
  (every point at most 250 mm/s), the farthest any point of the robot then travels (measured in
  the simulation, from the stop command to standstill);
- ``cycle_time_ratio_floor``: what the ratio would be if a trial lost only the time its robot
  was held with someone nearer than its protective separation distance at standstill (no speed
  at all would have been safe then: the layout's and the crowd's share, not the monitor's);
- ``all_trials``: the same two ratios over every randomized trial (not only the compared ones),
  each over the compared seeds' mean cycle with nobody: right where that cycle is the same on
  every seed, as ``no_person_spread_s`` shows;
- the adversarial search: a person at 1.6 m/s whose entry point, start time and goal on the
  robot's way are searched (random search, then local perturbations of the worst found) for the
  smallest true margin; its budget is the number of trials.
"""

from __future__ import annotations

import dataclasses
import math
import multiprocessing
from collections.abc import Callable
from typing import Any

import numpy as np

from flexbt.errors import ConfigError
from flexbt.paths import robots_dir
from flexbt.safety import SafetyOptions
from flexbt.scene.people import HUMAN_SPEED, PersonSpec, Waypoint
from flexbt.scene.spec import load_scene_spec
from flexbt.sim.crowd import KINDS, Crowd
from flexbt.trees.executive import Executive
from flexbt.trees.loader import Mission, load_mission

CYCLE = robots_dir().parent / "trees" / "safety_cycle.tree"
_ATTACK_TRIES = 200


def _crowd(scene: str) -> Crowd:
    return Crowd(load_scene_spec(scene))


def run_trial(mission: Mission, seed: int, people: tuple[PersonSpec, ...],
              mode: str = "ssm") -> dict[str, Any]:
    """One run of the cycle: its time, outcome and audit."""
    options = SafetyOptions(mode=mode, max_stop=600.0)
    m = dataclasses.replace(mission, people=people, safety=options if people else None)
    executive = Executive(m, seed=seed)
    result = executive.run()
    executive.world.close()
    audit = result.safety or {}
    return {"seed": seed, "mode": mode if people else "none", "ok": result.status == "success",
            "sim_time_s": result.sim_time_s, "wall_time_s": result.wall_time_s,
            "violations": audit.get("violations", 0), "audit": audit, "reason": result.reason}


def crowd_kind(seed: int) -> str:
    """Which kind of people a trial's seed brings: visitors on even seeds, coworkers on odd."""
    return KINDS[seed % len(KINDS)]


def _job(args: tuple[int, str, Any]) -> dict[str, Any]:
    seed, mode, people = args
    row = run_trial(load_mission(CYCLE), seed, people, mode)
    row["crowd"] = crowd_kind(seed)
    return row


Sink = Callable[[dict[str, Any]], None]


def _map(jobs: list[tuple[int, str, Any]], workers: int, sink: Sink | None = None
         ) -> list[dict[str, Any]]:
    """Every job's row, in order; each also to ``sink`` as it ends (a long run's rows are not
    lost with it)."""
    sink = sink or (lambda _: None)
    if workers <= 1:
        rows = []
        for j in jobs:
            rows.append(_job(j))
            sink(rows[-1])
        return rows
    from flexbt.testing.campaign import warm_up

    warm_up()
    # fresh workers now and then: a run leaves a few MB behind in the C libraries
    with multiprocessing.get_context("fork").Pool(workers, maxtasksperchild=40) as pool:
        rows = []
        for row in pool.imap(_job, jobs, chunksize=2):
            rows.append(row)
            sink(row)
        return rows


# --- stopping distance ----------------------------------------------------------------------------
def measure_stops(n: int = 20, seed: int = 0) -> dict[str, float]:
    """Protective stops at random moments of arm motions at the reduced speed: the farthest any
    point of the robot travels from the stop command to standstill (mm), and the monitor's
    model of it (the S_s it plans with) at that speed. The monitor measures here; the override
    is commanded by hand (nobody is in the cell for it to decide on)."""
    from flexbt.motion.executor import TrajectoryExecutor
    from flexbt.motion.pipeline import MotionPipeline
    from flexbt.safety import install_safety
    from flexbt.sim import World

    rng = np.random.default_rng(seed)
    world = World()
    monitor = install_safety(world)["flexmm"]
    world.remove_batch_controller(monitor)
    override = monitor.override
    override.set_target(1.0, world.time)
    override.settle(world.time)
    pipeline = MotionPipeline(world)
    poses = ["home", "ready", "look", "carry", "stow"]
    geoms = world.robot.geoms()
    worst, model_worst, speed_at_stop, stops = 0.0, 0.0, 0.0, 0
    for k in range(n):
        motion = pipeline.plan_to_named(world.robot.state(), poses[(k + 1) % len(poses)])
        if not motion.success:
            continue
        ex = TrajectoryExecutor(world, world.robot, motion.trajectory, pipeline.limits)
        ex.start()
        top = ex.speed_ahead(motion.trajectory.duration)
        s_red = min(1.0, monitor.options.reduced_speed / top) if top > 0 else 1.0
        override.set_target(s_red, world.time)
        world.step(int(rng.uniform(0.4, 0.8) / world.timestep))
        if ex.status != "running":
            continue
        speed_at_stop = max(speed_at_stop, float(monitor._shapes()[1].max()))
        model_worst = max(model_worst, override.stop(s_red)[1] * top)
        override.set_target(0.0, world.time)
        travel, last = np.zeros(len(geoms)), world.data.geom_xpos[geoms].copy()
        for _ in range(int(1.0 / world.timestep)):
            world.step(1)
            now = world.data.geom_xpos[geoms]
            travel += np.linalg.norm(now - last, axis=1)
            last = now.copy()
            if float(monitor._shapes()[1].max()) < 1e-3:
                break
        worst, stops = max(worst, float(travel.max())), stops + 1
        override.set_target(1.0, world.time)
        while ex.status == "running":
            world.step(10)
    world.close()
    return {"stop_distance_max_mm": round(worst * 1000, 1),
            "stop_distance_model_mm": round(model_worst * 1000, 1),
            "speed_at_stop_max_mps": round(speed_at_stop, 3), "stops": stops}


# --- adversarial search ------------------------------------------------------------------------
def _attacker(params: np.ndarray) -> PersonSpec:
    """A person at 1.6 m/s from an entry point (on the floor's edge nearest the one given,
    walking up to it from outside), to a goal on the robot's way, at a time, and out again."""
    ex, ey, gx, gy, start, dwell = params.tolist()
    entry = Waypoint(Crowd.nearest_edge((ex, ey)))
    path = Crowd.walkway([entry, Waypoint((gx, gy), max(dwell, 0.0)), entry])
    return PersonSpec("attacker", path, speed=HUMAN_SPEED,
                      start=float(np.clip(start, 0.0, 20.0)), walks_in=True)


def adversarial_search(budget: int, seed: int, crowd: Crowd, workers: int,
                       sink: Sink | None = None) -> list[dict[str, Any]]:
    """Random search then local perturbation of the worst (smallest true margin) found."""
    rng = np.random.default_rng(seed + 7919)
    lo = np.array([-3.8, -3.8, -1.0, -1.6, 0.0, 0.0])
    hi = np.array([3.8, 3.8, 1.2, 1.2, 20.0, 6.0])

    def sample(center: np.ndarray | None) -> PersonSpec:
        for _ in range(_ATTACK_TRIES):
            p = rng.uniform(lo, hi) if center is None else np.clip(
                center + rng.normal(0, 0.15, 6) * (hi - lo), lo, hi)
            if center is None:  # enter at an edge
                p[:2] = crowd.edge_point(rng)
            person = _attacker(p)
            if crowd.clear(person):
                return person
        raise ConfigError("no adversarial route round the fixtures")

    results: list[dict[str, Any]] = []
    first = max(1, budget // 2)
    people = [sample(None) for _ in range(first)]
    results += _map([(seed, "ssm", (p,)) for p in people], workers, sink)
    while len(results) < budget:
        margins = [r["audit"].get("min_true_margin_m") for r in results]
        order = np.argsort([m if m is not None else math.inf for m in margins])
        best = [people[i] for i in order[:3]]
        batch = []
        for b in best:
            if len(results) + len(batch) >= budget:
                break
            w0, w1 = b.path[1], b.path[2]  # the entry, the goal
            center = np.array([*w0.xy, *w1.xy, b.start, w1.dwell])
            batch.append(sample(center))
        people += batch
        results += _map([(seed, "ssm", (p,)) for p in batch], workers, sink)
    return results


# --- the bench ---------------------------------------------------------------------------------
def bench_safety(seeds: list[int], compare: int = 50, adversarial: int = 40, workers: int = 1,
                 progress: Callable[[str], None] | None = None, sink: Sink | None = None
                 ) -> dict[str, Any]:
    """Every figure of the issue's ``--json`` line (see the module's docstring); ``sink``
    gets each trial's row as it ends, tagged with its stage."""
    crowd = _crowd(load_mission(CYCLE).scene)
    people = {s: crowd.people(s, kind=crowd_kind(s)) for s in seeds}
    say = progress or (lambda _: None)

    def stage(name: str) -> Sink:
        return lambda row: sink({"stage": name, **_brief(row)}) if sink else None

    say(f"{len(seeds)} randomized trials")
    trials = _map([(s, "ssm", people[s]) for s in seeds], workers, stage("trial"))
    cmp_seeds = seeds[:compare]
    say(f"{len(cmp_seeds)} trials with nobody and with stop-only, for the cycle times")
    none = _map([(s, "ssm", ()) for s in cmp_seeds], workers, stage("no_person"))
    stop_only = _map([(s, "stop_only", people[s]) for s in cmp_seeds], workers,
                     stage("stop_only"))
    say(f"adversarial search, budget {adversarial}")
    attacks = adversarial_search(adversarial, seeds[0] if seeds else 0, crowd, workers,
                                 stage("adversarial")) if adversarial else []
    say("stopping distances")
    stops = measure_stops()
    return summarize(trials, none, stop_only, attacks, stops)


def _brief(row: dict[str, Any]) -> dict[str, Any]:
    """A trial's row for a log line: its figures, not its whole audit."""
    audit = row["audit"]
    return {"seed": row["seed"], "crowd": row.get("crowd"), "mode": row["mode"],
            "ok": row["ok"], "sim_time_s": round(row["sim_time_s"], 2),
            "violations": row["violations"], "min_true_margin_m": audit.get("min_true_margin_m"),
            "max_contact_force_n": audit.get("max_contact_force_n"),
            "held_s": round(_held(row), 2), "reason": row["reason"][:200]}


def _held(row: dict[str, Any]) -> float:
    """How long a trial's robots were held with someone inside S_p at standstill (s)."""
    return float(sum(r.get("held_s", 0.0) for r in row["audit"].get("robots", {}).values()))


def _floor(rows: list[tuple[dict[str, Any], ...]]) -> float | None:
    """The cycle-time ratio had each compared trial lost only its held time."""
    if not rows:
        return None
    none = float(np.mean([row[1]["sim_time_s"] for row in rows]))
    return round(float(np.mean([row[1]["sim_time_s"] + _held(row[0]) for row in rows])) / none,
                 4)


def _mean_times(rows: list[tuple[dict[str, Any], ...]]) -> tuple[float, float, float]:
    """Mean cycle times (with monitoring, nobody, stop-only) over compared trials."""
    if not rows:
        return math.nan, math.nan, math.nan
    t = np.mean([[r["sim_time_s"] for r in row] for row in rows], axis=0)
    return float(t[0]), float(t[1]), float(t[2])


def all_trials(trials: list[dict[str, Any]], none: list[dict[str, Any]]) -> dict[str, Any]:
    """Every completed trial's cycle over the mean cycle with nobody (the compared seeds'): the
    ratio over all trials where the cycle with nobody is the same on every seed, as the spread
    of the compared ones shows (0 s for ``safety_cycle``)."""
    base = [n["sim_time_s"] for n in none if n["ok"]]
    t_none = float(np.mean(base)) if base else math.nan

    def figures(rows: list[dict[str, Any]]) -> dict[str, Any]:
        ok = [r for r in rows if r["ok"]]
        known = bool(ok) and bool(base)
        mean = float(np.mean([r["sim_time_s"] for r in ok])) if ok else math.nan
        floor = float(np.mean([_held(r) for r in ok])) if ok else math.nan
        return {"trials": len(ok),
                "cycle_time_ratio_vs_no_person": round(mean / t_none, 4) if known else None,
                "cycle_time_ratio_floor": round((t_none + floor) / t_none, 4) if known else None}

    return {**figures(trials),
            "no_person_spread_s": round(max(base) - min(base), 3) if base else None,
            "by_crowd": {kind: figures([r for r in trials if crowd_kind(r["seed"]) == kind])
                         for kind in KINDS}}


def summarize(trials: list[dict[str, Any]], none: list[dict[str, Any]],
              stop_only: list[dict[str, Any]], attacks: list[dict[str, Any]],
              stops: dict[str, float]) -> dict[str, Any]:
    def audit_min(rows: list[dict[str, Any]], key: str) -> float | None:
        vals = [r["audit"].get(key) for r in rows if r["audit"].get(key) is not None]
        return round(min(vals), 4) if vals else None

    def audit_max(rows: list[dict[str, Any]], key: str) -> float:
        return round(max([r["audit"].get(key) or 0.0 for r in rows] or [0.0]), 4)

    ssm_by_seed = {r["seed"]: r for r in trials}
    both = [(ssm_by_seed[n["seed"]], n, so) for n, so in zip(none, stop_only, strict=True)
            if n["ok"] and so["ok"] and ssm_by_seed[n["seed"]]["ok"]]
    t_ssm, t_none, t_stop = _mean_times(both)
    by_crowd = {}
    for kind in KINDS:
        rows = [b for b in both if crowd_kind(b[0]["seed"]) == kind]
        k_ssm, k_none, k_stop = _mean_times(rows)
        by_crowd[kind] = {
            "compared_trials": len(rows),
            "cycle_time_ratio_vs_no_person": round(k_ssm / k_none, 4) if rows else None,
            "cycle_time_ratio_vs_stop_only": round(k_ssm / k_stop, 4) if rows else None,
            "cycle_time_ratio_floor": _floor(rows),
            "violations": int(sum(r["violations"] for r in trials
                                  if crowd_kind(r["seed"]) == kind))}
    failed = [r for r in trials if not r["ok"]]
    return {
        "trials": len(trials),
        "violations": int(sum(r["violations"] for r in trials)),
        "min_separation_margin_m": audit_min(trials, "min_true_margin_m"),
        "max_link_speed_reduced_mps": audit_max(trials, "max_reduced_speed_mps"),
        "max_contact_force_n": audit_max(trials + attacks, "max_contact_force_n"),
        "stop_distance_max_mm": stops["stop_distance_max_mm"],
        "cycle_time_ratio_vs_no_person": round(t_ssm / t_none, 4) if both else None,
        "cycle_time_ratio_vs_stop_only": round(t_ssm / t_stop, 4) if both else None,
        "adversarial_trials": len(attacks),
        "adversarial_violations": int(sum(r["violations"] > 0 for r in attacks)),
        # more than the line
        "cycle_time_ratio_floor": _floor(both),
        "trials_failed": len(failed),
        "failures": [{"seed": r["seed"], "reason": r["reason"][:200]} for r in failed[:10]],
        "trials_with_violations": [r["seed"] for r in trials if r["violations"]][:20],
        "cycle_time_s": {"ssm": round(t_ssm, 2) if both else None,
                         "no_person": round(t_none, 2) if both else None,
                         "stop_only": round(t_stop, 2) if both else None,
                         "compared_trials": len(both)},
        "by_crowd": by_crowd,
        "all_trials": all_trials(trials, none),
        "adversarial_min_margin_m": audit_min(attacks, "min_true_margin_m"),
        "stops": stops,
        "wall_time_s": round(sum(r["wall_time_s"] for r in trials + none + stop_only + attacks),
                             1),
    }
