"""What the intrusion distance C costs: `flexbt bench safety`'s randomized trials with only C
replaced (a sensitivity study, not a setting: C belongs to the sensing, ISO 13855).

    python3 examples/intrusion_sensitivity.py 0.85 --seeds 0..399 -j 2 [--rows R.jsonl]

prints one JSON line: the trials with violations and the smallest true margin, and the bench's
``all_trials`` figures (the cycle time over the cycle with nobody, run once on the first seed,
and the floor, over all trials and per crowd). The audit takes its S_p from the monitor, so it
judges each trial against the replaced C.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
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
    return bench.run_trial(mission, seed,
                           crowd.people(seed, kind=bench.crowd_kind(seed)) if people else ())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("c", type=float, help="the intrusion distance C to use (m)")
    ap.add_argument("--seeds", default="0..39")
    ap.add_argument("-j", type=int, default=1)
    ap.add_argument("--rows", help="append each trial's seed, time and audit to this file")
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
    margins = [r["audit"]["min_true_margin_m"] for r in rows
               if r["audit"].get("min_true_margin_m") is not None]
    print(json.dumps({"intrusion_distance_m": a.c,
                      "trials_with_violations": sum(r["violations"] > 0 for r in rows),
                      "min_true_margin_m": min(margins, default=None),
                      "all_trials": bench.all_trials(rows, [nobody])}))


if __name__ == "__main__":
    main()
