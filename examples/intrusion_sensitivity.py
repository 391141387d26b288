"""What the intrusion distance C costs: `flexbt bench safety`'s randomized trials with only C
replaced (a sensitivity study, not a setting: C belongs to the sensing, ISO 13855).

    python3 examples/intrusion_sensitivity.py 0.85 --seeds 0..399 -j 2 [--rows R.jsonl]

prints one JSON line: the cycle time over the cycle with nobody (run once, on the first seed: it
is the same on every seed of `safety_cycle`) for all trials and for each crowd, the floor (the
cycle with nobody plus the time someone stood inside S_p at standstill), and the trials with
violations. The audit takes its S_p from the
monitor, so it judges each trial against the replaced C.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
from collections import defaultdict
from typing import Any

import flexbt.safety.monitor as monitor
from flexbt.bench import safety as bench
from flexbt.scene.spec import load_scene_spec
from flexbt.seeds import parse_seeds
from flexbt.sim.crowd import Crowd
from flexbt.trees.loader import load_mission


def _trial(args: tuple[float, int, bool]) -> dict[str, Any]:
    c, seed, people = args
    monitor.intrusion_distance = lambda height: c  # the one term replaced
    mission = load_mission(bench.CYCLE)
    crowd = Crowd(load_scene_spec(mission.scene))
    row = bench.run_trial(mission, seed,
                          crowd.people(seed, kind=bench.crowd_kind(seed)) if people else ())
    audit = row["audit"]
    return {"seed": seed, "crowd": bench.crowd_kind(seed), "ok": row["ok"],
            "sim_time_s": row["sim_time_s"], "violations": row["violations"],
            "min_true_margin_m": audit.get("min_true_margin_m"),
            "held_s": sum(r.get("held_s", 0.0) for r in audit.get("robots", {}).values())}


def summarize(rows: list[dict[str, Any]], nobody_s: float) -> dict[str, Any]:
    by: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        by[r["crowd"]].append(r)

    def ratio(rs: list[dict[str, Any]], key: str) -> float:
        return round(sum(r[key] for r in rs) / len(rs) / nobody_s, 4)

    out: dict[str, Any] = {"nobody_s": round(nobody_s, 3), "trials": len(rows),
                           "ratio": ratio(rows, "sim_time_s"),
                           "trials_failed": sum(not r["ok"] for r in rows),
                           "trials_with_violations": sum(r["violations"] > 0 for r in rows),
                           "min_true_margin_m": min((r["min_true_margin_m"] for r in rows
                                                     if r["min_true_margin_m"] is not None),
                                                    default=None)}
    for crowd, rs in sorted(by.items()):
        floor = [{"t": nobody_s + r["held_s"]} for r in rs]
        out[crowd] = {"trials": len(rs), "ratio": ratio(rs, "sim_time_s"),
                      "floor": ratio(floor, "t")}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("c", type=float, help="the intrusion distance C to use (m)")
    ap.add_argument("--seeds", default="0..39")
    ap.add_argument("-j", type=int, default=1)
    ap.add_argument("--rows", help="append each trial's row to this JSON-lines file")
    a = ap.parse_args()
    seeds = parse_seeds(a.seeds)
    jobs = [(a.c, seeds[0], False)] + [(a.c, s, True) for s in seeds]
    rows: list[dict[str, Any]] = []
    # every trial in a worker: a process that has rendered must not fork
    with multiprocessing.get_context("fork").Pool(a.j, maxtasksperchild=40) as pool:
        results = pool.imap(_trial, jobs)
        nobody = next(results)
        for row in results:
            rows.append(row)
            if a.rows:
                with open(a.rows, "a") as f:
                    f.write(json.dumps(row) + "\n")
    print(json.dumps({"intrusion_distance_m": a.c, **summarize(rows, nobody["sim_time_s"])}))


if __name__ == "__main__":
    main()
