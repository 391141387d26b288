"""``flexbt bench orders``: the dispatcher against CP-SAT's optimum, and its allocation time.

20 seeded instances of 8-12 steps (orders of 1-3 steps: pick_and_place with the gripper,
quality_inspection with the gripper or the suction tool; some orders depending on an earlier
one; priority 5 for most, 7 or 10 for some), 3 robots starting at their parking spots, 2 tools.
The optimum keeps the dispatcher's rules: priority first (the highest priority's steps end as
soon as they can, then the next's, then the makespan is the least it can be), robots driving
and changing tools ahead of a step that waits. The optimum that ignores priorities is reported
beside it (``makespan_ratio_vs_priority_blind``): what ranking by priority costs. Both
schedules use the same estimates
(:class:`~flexbt.orders.dispatcher.DispatchOptions`: step durations, driving at the cell's
average speed over 1.25x the straight distance between work poses, tool changes at the stand).
Allocation: the dispatcher's decision time with 100 queued orders and 10 free robots.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from flexbt.orders.dispatcher import Dispatcher, DispatchOptions, FreeRobot
from flexbt.orders.order import OrderStep
from flexbt.orders.schedule import Job, dispatcher_schedule, optimal_schedule
from flexbt.scene.spec import load_scene_spec

PLACES = ("station_a", "station_b", "tray")


def _distance(scene: Any, options: DispatchOptions):
    def seconds(a: str, b: str) -> float:
        pa, pb = scene.locations[a].base_pose, scene.locations[b].base_pose
        return 1.25 * math.hypot(pa[0] - pb[0], pa[1] - pb[1]) / options.speed
    return seconds


def instance(seed: int, options: DispatchOptions) -> list[Job]:
    """8-12 steps in orders of 1-3 steps, priorities 1-10, some dependencies."""
    rng = np.random.default_rng(seed)
    total = int(rng.integers(8, 13))
    jobs: list[Job] = []
    k = 0
    while len(jobs) < total:
        oid = f"O{k}"
        after = (f"O{int(rng.integers(0, k))}",) if k and rng.random() < 0.3 else ()
        priority = int(rng.choice([5, 7, 10], p=[0.8, 0.15, 0.05]))  # mostly routine work
        for seq in range(1, min(int(rng.integers(1, 4)), total - len(jobs)) + 1):
            if rng.random() < 0.6:
                src, dst = rng.choice(PLACES, 2, replace=False)
                jobs.append(Job(oid, seq, priority, str(src), str(dst), "gripper",
                                options.step_s["pick_and_place"], after))
            else:
                place = str(rng.choice(PLACES))
                jobs.append(Job(oid, seq, priority, place, place,
                                str(rng.choice(["gripper", "suction"])),
                                options.step_s["quality_inspection"], after))
        k += 1
    return jobs


def allocation_ms(options: DispatchOptions, repeats: int = 200, seed: int = 0) -> list[float]:
    """The dispatcher's decision time (ms) with 100 ready steps and 10 free robots."""
    rng = np.random.default_rng(seed)
    where = {f"r{k}": rng.uniform(-2, 2, 2) for k in range(10)}
    places = {p: rng.uniform(-2, 2, 2) for p in (*PLACES, "tool_stand")}
    d = Dispatcher(lambda r, p: float(np.linalg.norm(where[r] - places[p])),
                   lambda a, b: float(np.linalg.norm(places[a] - places[b])),
                   lambda s: s.values["at"], options)
    ready = [({"id": f"O{i}", "priority": int(rng.integers(1, 11)), "due_s": None,
               "submitted": float(i)},
              OrderStep(1, "pick_and_place", {"at": str(rng.choice(PLACES))},
                        str(rng.choice(["gripper", "suction"])))) for i in range(100)]
    robots = [FreeRobot(r, str(rng.choice(["gripper", "suction"]))) for r in where]
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        d.assign(ready, robots)
        out.append((time.perf_counter() - t0) * 1000)
    return out


def bench_orders(instances: int = 20, robots: int = 3, seed: int = 0,
                 time_limit: float = 20.0) -> dict[str, Any]:
    options = DispatchOptions()
    scene = load_scene_spec("fleet_cell")
    distance = _distance(scene, options)
    home = [f"park_{k + 1}" for k in range(robots)]
    rows = []
    for i in range(instances):
        jobs = instance(seed + i, options)
        greedy = dispatcher_schedule(jobs, robots, distance, home, options)
        best = optimal_schedule(jobs, robots, distance, home, options, time_limit=time_limit,
                                seed=seed, priorities=True)
        blind = optimal_schedule(jobs, robots, distance, home, options, time_limit=time_limit,
                                 seed=seed)
        orders = len({j.order for j in jobs})
        rows.append({"steps": len(jobs), "orders": orders,
                     "priorities": sorted({j.priority for j in jobs}, reverse=True),
                     "dispatcher_s": round(greedy["makespan_s"], 1),
                     "optimal_s": round(best["makespan_s"], 1), "proven": best["optimal"],
                     "ratio": round(greedy["makespan_s"] / best["makespan_s"], 3),
                     "priority_blind_s": round(blind["makespan_s"], 1),
                     "ratio_vs_priority_blind": round(greedy["makespan_s"] /
                                                      blind["makespan_s"], 3),
                     "violations": greedy["violations"]})
    ratios = [r["ratio"] for r in rows]
    blind_ratios = [r["ratio_vs_priority_blind"] for r in rows]
    alloc = allocation_ms(options)
    hours = sum(r["dispatcher_s"] for r in rows) / 3600
    return {"makespan_ratio_vs_optimal": round(max(ratios), 3),
            "makespan_ratio_mean": round(float(np.mean(ratios)), 3),
            "makespan_ratio_vs_priority_blind": round(max(blind_ratios), 3),
            "makespan_ratio_vs_priority_blind_mean": round(float(np.mean(blind_ratios)), 3),
            "instances": rows, "allocation_ms_p95": round(float(np.percentile(alloc, 95)), 3),
            "dependency_violations": sum(r["violations"] for r in rows),
            "orders_per_sim_hour": round(sum(r["orders"] for r in rows) / hours, 1),
            "robots": robots, "proven_optimal": sum(r["proven"] for r in rows)}
