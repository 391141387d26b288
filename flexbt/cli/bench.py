"""``flexbt bench``: the speed and quality figures, one subcommand per benchmark."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
from pathlib import Path
from typing import Any

from rich.table import Table

from flexbt.cli.arguments import (
    Parser,
    image_size,
    non_negative_int,
    positive_float,
    positive_int,
    seed,
)
from flexbt.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    add_world_args,
    console,
    print_json,
)
from flexbt.errors import FlexbtError
from flexbt.scene.spec import DEFAULT_SCENE

PLAN_RESOLUTION = 0.05  # PlannerOptions' default, without importing OMPL for --help


def cmd_bench_sim(args: argparse.Namespace) -> int:
    from flexbt.bench.sim import bench_sim

    result = bench_sim(args.robot, args.scene, args.seconds, args.seed)
    if args.json:
        print_json(result)
    else:
        print(f"{result['steps_per_s']:.0f} steps/s, real-time factor {result['rtf']:.1f} "
              f"({result['sim_seconds']:.1f} s simulated in {result['wall_seconds']:.2f} s, "
              f"timestep {result['timestep'] * 1000:.1f} ms)")
    return EXIT_OK


def cmd_bench_plan(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from flexbt.motion.planner import PlannerOptions
    from flexbt.robot.spec import DEFAULT_ROBOT

    if args.suite == "cell":
        from flexbt.bench.cell_suite import bench_cell

        result = bench_cell(args.seed, args.robot or DEFAULT_ROBOT, args.scene)
        title = (f"Cell queries ({args.robot or DEFAULT_ROBOT} in {args.scene}): IK + planning "
                 "from stow")
    elif args.suite == "cache":
        from flexbt.bench.plan_cache import bench_cache

        result = bench_cache(args.repeats, args.seed, args.perturb, args.robot or DEFAULT_ROBOT,
                             args.scene)
        if not args.json:
            _print_cache(result)
            return EXIT_OK
        print_json(result)
        return EXIT_OK
    else:
        from flexbt.bench.plan import bench_mbm

        options = replace(PlannerOptions(), planner=args.planner, time_limit=args.time_limit,
                          seed=args.seed, resolution=args.resolution)
        scenes = args.scenes.split(",") if args.scenes else None
        result = bench_mbm(args.mbm_dir, options, scenes, args.limit, args.checker, args.robot,
                           args.problems)
        who = args.robot or "MotionBenchMaker Panda"
        title = f"{who}, {args.planner}, {args.time_limit:g} s each, {args.checker}"
    if args.json:
        print_json(result)
        return EXIT_OK
    table = Table(title=title, title_justify="left")
    for col in ("suite", "solved", "median ms", "p95 ms", "simplify ms", "validate ms",
                "path length"):
        table.add_column(col, justify="right")
    rows = [*result.get("scenes", {}).items(), (args.suite, result)]  # type: ignore[union-attr]
    for name, r in rows:
        table.add_row(name, f"{r['solved']}/{r['total']}", f"{r['median_ms']:.1f}",
                      f"{r['p95_ms']:.1f}", f"{r['median_simplify_ms']:.1f}",
                      f"{r['median_validate_ms']:.1f}", f"{r['median_path_length']:.2f}")
    console.print(table)
    for failure in result["failures"]:  # type: ignore[union-attr]
        console.print(f"  failed: {failure}", highlight=False)
    return EXIT_OK


def _print_cache(r: dict[str, Any]) -> None:
    console.print(f"plan cache over the cell suite, {r['repeats']} repeats after the cold round "
                  f"(starts perturbed by up to {r['perturb_rad']:g} rad, objects moved): "
                  f"{r['queries']} queries", highlight=False)
    console.print(f"  hit rate {r['hit_rate']:.1%} of {r['solved_repeats']} repeated queries; "
                  f"p95 {r['p95_ms_cold']:.1f} ms cold, {r['p95_ms_warm']:.2f} ms warm "
                  f"({r['p95_ms_repeats']:.1f} ms over all repeated queries); "
                  f"{r['cached_in_collision']} reused paths in collision, {r['rejected']} "
                  f"stored paths rejected as blocked", highlight=False)


def cmd_bench_mission(args: argparse.Namespace) -> int:
    from flexbt.bench.mission import DEMO, bench_mission
    from flexbt.seeds import parse_seeds

    try:
        seeds = parse_seeds(args.seeds)
    except ValueError as exc:
        raise FlexbtError(f"--seeds {exc}") from None
    result = bench_mission(Path(args.mission) if args.mission else DEMO, seeds,
                           args.repeats)
    if args.json:
        print_json(result)
    else:
        print(f"{result['mission']}: {result['successes']}/{result['seeds']} seeds succeeded; "
              f"real-time factor {result['rtf_mission']:.1f} with the tree, "
              f"{result['rtf_sim_only']:.1f} replaying its commands alone (ratio "
              f"{result['overhead_ratio']:.2f}), {result['rtf_sim_idle']:.1f} with the robot "
              f"idle (ratio {result['overhead_ratio_idle']:.2f}); camera renders "
              f"{result['render_s_mean']:.2f} s a mission (ratio without them "
              f"{result['overhead_ratio_no_render']:.2f})")
        for f in result["failures"]:
            print(f"  {f}")
    return EXIT_OK


def cmd_bench_record(args: argparse.Namespace) -> int:
    from flexbt.bench.mission import DEMO
    from flexbt.bench.record import bench_record

    result = bench_record(Path(args.mission) if args.mission else DEMO, args.seed, args.repeats)
    if args.json:
        print_json(result)
    else:
        print(f"{result['mission']}: recording adds {result['overhead_ratio'] * 100:.1f}% wall "
              f"time ({result['wall_s_with']:.2f} s vs {result['wall_s_without']:.2f} s), "
              f"recording and streaming live to a client {result['overhead_ratio_live'] * 100:.1f}"
              f"% ({result['wall_s_live']:.2f} s); "
              f"{result['bytes_per_sim_minute'] / 1e6:.2f} MB per simulated minute "
              f"({result['bytes_per_sim_minute_no_images'] / 1e6:.2f} MB without images)")
    return EXIT_OK


def cmd_bench_video(args: argparse.Namespace) -> int:
    from flexbt.bench.mission import DEMO
    from flexbt.bench.video import bench_video
    from flexbt.record.video import VideoOptions

    width, height = args.size
    options = VideoOptions(args.camera, args.fps, width, height, workers=args.workers)
    result = bench_video(Path(args.mission) if args.mission else DEMO, args.seed, options)
    if args.json:
        print_json(result)
    else:
        print(f"{result['mission']}: the video ({result['frames']} frames at {args.fps:g} fps, "
              f"{width}x{height}, {result['render_workers']} render workers) took "
              f"{result['video_wall_s']:.1f} s, {result['ratio']:.2f}x the mission's own "
              f"{result['mission_wall_s']:.1f} s")
    return EXIT_OK


def cmd_bench_fleet(args: argparse.Namespace) -> int:
    from flexbt.bench.fleet import run_fleet

    sizes = [int(v) for v in args.robots.split(",") if v.strip()]
    if not sizes or any(not 1 <= n <= 3 for n in sizes):
        raise FlexbtError(f"--robots {args.robots}: a list of fleet sizes from 1 to 3, as 1,2,3")
    rows = [run_fleet(n, args.seed) for n in sizes]
    if args.json:
        print_json({"mission": "fleet_three", "seed": args.seed, "per_robots": rows})
        return EXIT_OK
    for r in rows:
        print(f"{r['robots']} robot(s): {r['status']}, {r['sim_time_s']:.1f} s simulated in "
              f"{r['wall_time_s']:.1f} s (real-time factor {r['rtf']:.1f}); longest wait "
              f"{r['max_wait_s']:.1f} s, contacts {r['contacts']}, deadlocks {r['deadlocks']}")
    return EXIT_OK


def cmd_bench_safety(args: argparse.Namespace) -> int:
    from flexbt.bench.safety import bench_safety
    from flexbt.seeds import parse_seeds

    seeds = parse_seeds(args.seeds)
    say = None if args.json else (lambda text: console.print(f"[dim]{text}[/dim]"))
    with contextlib.ExitStack() as stack:
        rows = stack.enter_context(open(args.rows, "a", encoding="utf-8")) if args.rows else None

        def sink(row: dict[str, Any]) -> None:
            rows.write(json.dumps(row) + "\n")  # type: ignore[union-attr]
            rows.flush()  # type: ignore[union-attr]

        r = bench_safety(seeds, args.compare, args.adversarial, args.jobs, say,
                         sink if rows else None)
    if args.json:
        print_json(r)
        return EXIT_OK
    print(f"{r['trials']} randomized trials: {r['violations']} violations "
          f"({r['trials_failed']} trials failed), smallest true margin "
          f"{r['min_separation_margin_m']} m; fastest point in the reduced-speed zone "
          f"{r['max_link_speed_reduced_mps']} m/s; strongest contact {r['max_contact_force_n']} N")
    print(f"stopping from the reduced speed: at most {r['stop_distance_max_mm']} mm")
    print(f"cycle time: {r['cycle_time_ratio_vs_no_person']}x the cycle with nobody, "
          f"{r['cycle_time_ratio_vs_stop_only']}x the stop-only baseline "
          f"({r['cycle_time_s']['compared_trials']} compared); over all "
          f"{r['all_trials']['trials']} trials {r['all_trials']['cycle_time_ratio_vs_no_person']}x")
    print(f"adversarial search: {r['adversarial_trials']} trials, "
          f"{r['adversarial_violations']} with violations (smallest margin "
          f"{r['adversarial_min_margin_m']} m)")
    return EXIT_OK


def cmd_bench_orders(args: argparse.Namespace) -> int:
    from flexbt.bench.orders import bench_orders

    out = bench_orders(args.instances, seed=args.seed)
    if args.json:
        print_json(out)
        return EXIT_OK
    print(f"dispatcher vs CP-SAT optimum over {len(out['instances'])} instances: makespan ratio "
          f"max {out['makespan_ratio_vs_optimal']:.3f}, mean {out['makespan_ratio_mean']:.3f} "
          f"({out['proven_optimal']} optima proven); allocation p95 "
          f"{out['allocation_ms_p95']:.2f} ms (100 orders, 10 robots); dependency violations "
          f"{out['dependency_violations']}; {out['orders_per_sim_hour']:.0f} orders per "
          f"simulated hour")
    return EXIT_OK


def cmd_bench_crash(args: argparse.Namespace) -> int:
    from flexbt.bench.crash import SHIFT, CrashOptions, bench_crash

    out = bench_crash(CrashOptions(kills=args.kills, seed=args.seed, speed=args.speed),
                      Path(args.shift) if args.shift else SHIFT)
    if args.json:
        print_json(out)
    else:
        print(f"{out['kills']} SIGKILLs during a shift of {out['orders']} orders "
              f"({out['accepted']} accepted): {out['lost']} lost, {out['duplicated']} steps "
              f"completed twice; {out['completed']} completed, {out['failed']} failed; "
              f"{out['recovered_steps']} in-flight steps run again; {out['wall_s']} s")
    return EXIT_OK if out["lost"] == 0 and out["duplicated"] == 0 else EXIT_FAILED


def cmd_bench_latency(args: argparse.Namespace) -> int:
    from flexbt.bench.latency import bench_latency

    result = bench_latency(args.repeats, args.seed)
    if args.json:
        print_json(result)
    else:
        print(f"from Enter to the first actuator command: median "
              f"{result['latency_ms_median']:.0f} ms, p95 {result['latency_ms_p95']:.0f} ms "
              f"({result['samples']} commands)")
        for text, ms in result["commands"].items():
            print(f"  {ms:6.0f} ms  {text}")
    return EXIT_OK


def cmd_bench_words(args: argparse.Namespace) -> int:
    from flexbt.bench.words import CORPUS, bench_words

    result = bench_words(Path(args.corpus) if args.corpus else CORPUS, args.scene)
    if args.json:
        print_json(result)
        return EXIT_OK
    print(f"{result['correct']}/{result['phrasings']} phrasings give their steps (coverage "
          f"{result['coverage'] * 100:.1f}%: {result['english']} English, {result['chinese']} "
          f"Chinese); {result['rejected_correctly']}/{result['nonsense']} nonsense phrasings "
          f"refused with nothing run; parse latency median {result['latency_ms_median']:.2f} ms")
    for miss in result["misses"]:
        print(f"  missed: {miss['text']!r}: {miss['error'] or miss['got']}")
    for wrong in result["nonsense_accepted"]:
        print(f"  accepted nonsense: {wrong['text']!r} -> {wrong['got']}")
    return EXIT_OK


def cmd_bench_perceive(args: argparse.Namespace) -> int:
    from flexbt.bench.perceive import bench_perceive

    result = bench_perceive(args.scenes, args.seed, args.camera)
    if args.json:
        print_json(result)
    else:
        print(f"recall {result['recall']:.3f}, precision {result['precision']:.3f}, position "
              f"error median {result['pos_err_median_mm']:.1f} mm (p95 "
              f"{result['pos_err_p95_mm']:.1f}), yaw error median "
              f"{result['yaw_err_median_deg']:.2f} deg, detection {result['detect_ms_median']:.1f}"
              f" ms, render {result['render_ms_median']:.0f} ms ({result['scenes']} scenes, "
              f"{result['objects_in_view']} objects in view)")
        if "wrist_tag_read_rate" in result:
            pos, rot = result["wrist_pos_err_median_mm"], result["wrist_rot_err_median_deg"]
            print(f"wrist camera at the pre-grasp pose: tag read rate "
                  f"{result['wrist_tag_read_rate']:.3f} of {result['wrist_looks']} looks, "
                  f"position error median {pos if pos is None else round(pos, 1)} mm, rotation "
                  f"error median {rot if rot is None else round(rot, 2)} deg")
    return EXIT_OK


def register(sub: argparse._SubParsersAction) -> None:
    """Add this group's commands to ``flexbt``'s subparsers."""
    bench = sub.add_parser("bench", help="benchmarks (speed figures)")
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCHMARK", parser_class=Parser)
    p = bench_sub.add_parser("sim", help="headless stepping speed and real-time factor")
    add_world_args(p)
    p.add_argument("--seconds", type=positive_float, default=20.0,
                   help="simulated seconds to run (default: 20)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_sim)

    p = bench_sub.add_parser("plan", help="arm planning: solved, times, path length")
    p.add_argument("--suite", choices=["cell", "mbm", "cache"], default="cell",
                   help="cell: fixed queries in the built-in cell (default); mbm: the 700 "
                   "MotionBenchMaker Panda problems; cache: the cell suite repeated with the "
                   "plan cache (starts perturbed, objects moved between repeats)")
    p.add_argument("--repeats", type=positive_int, default=4,
                   help="cache: rounds after the cold one (default: 4)")
    p.add_argument("--perturb", type=positive_float, default=0.05,
                   help="cache: rad each start joint is perturbed by, at most (default: 0.05)")
    add_world_args(p)
    p.set_defaults(robot=None)  # mbm: the benchmark's Panda; cell and cache: flexmm
    p.add_argument("--mbm-dir", type=Path, default=None,
                   help="folder holding panda/ (default: ../shared/benchmarks/motionbenchmaker)")
    p.add_argument("--problems", type=Path, default=None,
                   help="mbm: a folder or archive (.tar.bz2) of MoveIt scene/request YAML pairs "
                   "for --robot (default: the benchmark's Panda problems)")
    p.add_argument("--planner", default="RRTConnect", help="mbm: OMPL planner (default: "
                   "RRTConnect)")
    p.add_argument("--time-limit", type=positive_float, default=1.0,
                   help="mbm: seconds per problem (default: 1)")
    p.add_argument("--resolution", type=positive_float, default=PLAN_RESOLUTION,
                   help=f"mbm: motion checking step while planning, rad (default: "
                   f"{PLAN_RESOLUTION}); every path is then checked every 0.01 rad")
    p.add_argument("--checker", choices=["spheres", "meshes", "cover"], default="spheres",
                   help="mbm: the benchmark's spherized Panda on the compiled sphere checker "
                   "(default), the collision meshes with Pinocchio + coal, or flexbt's sphere "
                   "cover of the meshes with the meshes where it meets something")
    p.add_argument("--scenes", help="mbm: comma-separated scenes (default: all seven)")
    p.add_argument("--limit", type=positive_int, help="mbm: at most this many problems per scene")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_plan)

    p = bench_sub.add_parser("mission", help="the demo mission: real-time factor and seeds")
    p.add_argument("--mission", help="a .tree file (default: trees/pick_and_place.tree)")
    p.add_argument("--seeds", default="0..2", help="N, N..M or N,M,... (default: 0..2)")
    p.add_argument("--repeats", type=positive_int, default=1,
                   help="runs of each seed; the fastest kept (default: 1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_mission)

    p = bench_sub.add_parser("latency", help="from Enter to the first actuator command")
    p.add_argument("--repeats", type=positive_int, default=3,
                   help="runs of each command (default: 3)")
    p.add_argument("--seed", type=seed, default=0, help="seed (default: 0)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_latency)

    _register_seeing_benches(bench_sub)
    _register_fleet_benches(bench_sub)

    p = bench_sub.add_parser("perceive", help="perception on seeded, randomized scenes")
    p.add_argument("--scenes", type=positive_int, default=50, help="number of scenes (default: 50)")
    p.add_argument("--seed", type=seed, default=0, help="first seed (default: 0)")
    p.add_argument("--camera", default="head", help="robot camera (default: head)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_perceive)
    p = bench_sub.add_parser("words", help="commands in words: coverage of a corpus of "
                             "phrasings, nonsense refused, parse latency")
    p.add_argument("--corpus", metavar="FILE.yaml", help="phrasings with their steps (default: "
                   "the built-in corpus of the cell)")
    p.add_argument("--scene", default=DEFAULT_SCENE,
                   help=f"the scene they are said in (default: {DEFAULT_SCENE})")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_words)
    bench.set_defaults(func=lambda a: _usage(bench))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return EXIT_BAD_INPUT


def _register_seeing_benches(bench_sub: argparse._SubParsersAction) -> None:
    """The benchmarks of recording and filming a run."""
    p = bench_sub.add_parser("record", help="the demo mission with and without recording")
    p.add_argument("--mission", help="a .tree file (default: trees/pick_and_place.tree)")
    p.add_argument("--seed", type=seed, default=0, help="seed (default: 0)")
    p.add_argument("--repeats", type=positive_int, default=3, help="runs of each (default: 3)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_record)

    p = bench_sub.add_parser("video", help="the demo mission recorded, then filmed from its "
                             "recording: the video's wall time against the mission's")
    p.add_argument("--mission", help="a .tree file (default: trees/pick_and_place.tree)")
    p.add_argument("--seed", type=seed, default=0, help="seed (default: 0)")
    p.add_argument("--camera", default="overview", help="camera (default: overview)")
    p.add_argument("--fps", type=float, default=30.0, help="frame rate (default: 30)")
    p.add_argument("--size", type=image_size, default=(640, 480), metavar="WxH",
                   help="frame size (default: 640x480)")
    p.add_argument("--workers", type=int, default=None,
                   help="render processes (default: one per core; 0: render in line)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_video)


def _register_fleet_benches(bench_sub: argparse._SubParsersAction) -> None:
    p = bench_sub.add_parser("orders", help="the dispatcher against CP-SAT's optimum")
    p.add_argument("--instances", type=positive_int, default=20, help="instances (default: 20)")
    p.add_argument("--seed", type=seed, default=0, help="first instance's seed (default: 0)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_orders)

    p = bench_sub.add_parser("crash", help="SIGKILLs at random moments of a served shift: "
                             "orders lost or run twice")
    p.add_argument("--kills", type=non_negative_int, default=20, help="SIGKILLs (default: 20)")
    p.add_argument("--shift", metavar="FILE.yaml", help="the shift (default: "
                   "examples/shift_30.yaml)")
    p.add_argument("--speed", type=positive_float, default=20.0,
                   help="simulated seconds per second (default: 20)")
    p.add_argument("--seed", type=seed, default=0, help="the kills' moments (default: 0)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_crash)

    p = bench_sub.add_parser("safety", help="speed and separation monitoring against people")
    p.add_argument("--seeds", default="0..99", help="randomized trials' seeds (default: 0..99)")
    p.add_argument("--compare", type=non_negative_int, default=50,
                   help="of those, trials run with nobody and stop-only too (default: 50; "
                   "0: none, and no cycle-time ratios)")
    p.add_argument("--adversarial", type=non_negative_int, default=40,
                   help="adversarial search budget, in trials (default: 40; 0: none)")
    p.add_argument("-j", "--jobs", type=positive_int, default=1, help="worker processes")
    p.add_argument("--rows", metavar="FILE.jsonl",
                   help="append each trial's row to FILE as it ends (a long run's progress)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_safety)

    p = bench_sub.add_parser("fleet", help="fleet_three's tasks by 1, 2 and 3 robots")
    p.add_argument("--robots", default="1,2,3", help="fleet sizes, as 1,2,3 (default)")
    p.add_argument("--seed", type=seed, default=0, help="seed (default: 0)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_fleet)
