"""The ``flexbt`` command line: thin wrappers over the library.

Exit codes: 0 success, 1 a run failed, 2 bad input (unknown names, malformed files).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from rich.console import Console
from rich.table import Table

from flexbt import __version__
from flexbt.errors import FlexbtError
from flexbt.running import STATUS_MARKS, exit_code, live_view, run_mission

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
PLAN_RESOLUTION = 0.05  # PlannerOptions' default, without importing OMPL for --help

console = Console()
err_console = Console(stderr=True)


def _add_world_args(p: argparse.ArgumentParser, camera: bool = False) -> None:
    p.add_argument("--robot", default="flexmm",
                   help="built-in robot name or a robot config YAML (default: flexmm)")
    p.add_argument("--scene", default="cell", help="built-in scene name or a scene YAML "
                   "(default: cell)")
    p.add_argument("--seed", type=int, default=0, help="seed for object spawn poses (default: 0)")
    if camera:
        p.add_argument("--camera", default="overview",
                       help="camera: a robot camera (head, wrist) or a scene camera (default: "
                       "overview)")


def _add_record_args(p: argparse.ArgumentParser) -> None:
    group = p.add_mutually_exclusive_group()
    group.add_argument("--record", metavar="PATH", help="record to this MCAP file (default: "
                       "recordings/<mission>-<time>.mcap, or under $FLEXBT_RECORDINGS)")
    group.add_argument("--no-record", action="store_true", help="do not record")


def _print_json(obj: object) -> None:
    print(json.dumps(obj, indent=2, sort_keys=False))


# --- robots ----------------------------------------------------------------------------------
def cmd_robots(args: argparse.Namespace) -> int:
    from flexbt.robot.spec import available_robots, load_robot_spec
    from flexbt.scene.spec import available_scenes, load_scene_spec

    robot_names = [args.robot] if args.robot else list(available_robots())
    robots = [load_robot_spec(r).summary() for r in robot_names]
    scenes = [load_scene_spec(s).summary() for s in available_scenes()]
    if args.json:
        _print_json({"robots": robots, "scenes": scenes})
        return EXIT_OK
    table = Table(title="Robots", title_justify="left")
    for col in ("name", "DoF", "arm", "base", "cameras", "named poses", "description"):
        table.add_column(col)
    for r in robots:
        table.add_row(r["name"], str(r["dof"]), f"{r['arm_dof']}-DoF",
                      "mobile" if r["mobile"] else "fixed", ", ".join(r["cameras"]) or "-",
                      ", ".join(r["named_poses"]), r["description"])
    console.print(table)
    table = Table(title="Scenes", title_justify="left")
    for col in ("name", "objects", "locations", "description"):
        table.add_column(col)
    for s in scenes:
        table.add_row(s["name"], ", ".join(s["objects"]) or "-", ", ".join(s["locations"]),
                      s["description"])
    console.print(table)
    return EXIT_OK


# --- snapshot --------------------------------------------------------------------------------
def cmd_snapshot(args: argparse.Namespace) -> int:
    import cv2

    from flexbt.sim import World

    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise FlexbtError(f"--out {out}: the snapshot is a PNG; give a name ending in .png")
    world = World(args.robot, args.scene)
    world.reset(args.seed)
    world.step_for(args.settle)
    image = world.render(args.camera, args.width, args.height, depth=False)
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), image.rgb[:, :, ::-1]):
        raise FlexbtError(f"--out {out}: could not write the image")
    world.close()
    print(f"wrote {out} ({image.intrinsics.width}x{image.intrinsics.height}, camera "
          f"'{args.camera}', scene '{world.scene.name}', seed {args.seed})")
    return EXIT_OK


# --- bench -----------------------------------------------------------------------------------
def cmd_bench_sim(args: argparse.Namespace) -> int:
    from flexbt.bench.sim import bench_sim

    result = bench_sim(args.robot, args.scene, args.seconds, args.seed)
    if args.json:
        _print_json(result)
    else:
        print(f"{result['steps_per_s']:.0f} steps/s, real-time factor {result['rtf']:.1f} "
              f"({result['sim_seconds']:.1f} s simulated in {result['wall_seconds']:.2f} s, "
              f"timestep {result['timestep'] * 1000:.1f} ms)")
    return EXIT_OK


def cmd_bench_plan(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from flexbt.motion.planner import PlannerOptions

    if args.suite == "cell":
        from flexbt.bench.cell_suite import bench_cell

        result = bench_cell(args.seed, args.robot, args.scene)
        title = f"Cell queries ({args.robot} in {args.scene}): IK + planning from stow"
    else:
        from flexbt.bench.plan import bench_mbm

        options = replace(PlannerOptions(), planner=args.planner, time_limit=args.time_limit,
                          seed=args.seed, resolution=args.resolution)
        scenes = args.scenes.split(",") if args.scenes else None
        result = bench_mbm(args.mbm_dir, options, scenes, args.limit, args.checker)
        title = (f"MotionBenchMaker Panda, {args.planner}, {args.time_limit:g} s each, "
                 f"{args.checker}")
    if args.json:
        _print_json(result)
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


def _floats(text: str, what: str, counts: tuple[int, ...]) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise FlexbtError(f"{what} '{text}': expected numbers separated by spaces") from None
    if len(values) not in counts:
        raise FlexbtError(f"{what} '{text}': expected {' or '.join(map(str, counts))} numbers, "
                          f"got {len(values)}")
    return values


def cmd_plan(args: argparse.Namespace) -> int:
    import numpy as np
    import pinocchio as pin

    from flexbt.motion.pipeline import MotionPipeline
    from flexbt.sim import World

    world = World(args.robot, args.scene)
    base = None
    if args.at:
        loc = world.scene.location(args.at)
        if loc.base_pose is None:
            raise FlexbtError(f"location '{args.at}' has no base pose to stand at")
        base = loc.base_pose
    world.reset(args.seed, base_pose=base, arm_pose=args.start)
    pipeline = MotionPipeline(world)
    state = world.robot.state()
    spec = pipeline.model.spec
    if args.to:
        query = f"named pose '{args.to}'"
        motion = pipeline.plan_to_joints(state, spec.named_pose(args.to))
    elif args.joints:
        goal = np.array(_floats(args.joints, "--joints", (spec.arm.dof,)))
        query = f"joints {goal.round(3).tolist()}"
        motion = pipeline.plan_to_joints(state, goal)
    else:
        v = _floats(args.pose, "--pose", (3, 6))
        rot = np.diag([1.0, -1.0, -1.0]) if len(v) == 3 else pin.rpy.rpyToMatrix(*v[3:])
        query = f"TCP pose {v}"
        motion = pipeline.plan_to_pose(state, pin.SE3(rot, np.array(v[:3])), args.free_axis)
    out: dict[str, object] = {"query": query, "success": motion.success, "reason": motion.reason}
    if motion.plan is not None and motion.success:
        plan = motion.plan
        out.update(planner=plan.planner, waypoints=len(plan.waypoints),
                   path_length=plan.length, plan_ms=plan.plan_ms, simplify_ms=plan.simplify_ms,
                   validate_ms=plan.validate_ms, duration_s=motion.duration,
                   goal=[round(float(x), 4) for x in motion.goal])
    if args.execute and motion.success:
        executor = pipeline.executor(motion)
        executor.start()
        while executor.status == "running":
            world.step(10)
        out.update(executed=executor.status, execution_reason=executor.reason,
                   max_tracking_error=executor.max_tracking_error)
    world.close()
    if args.json:
        _print_json(out)
    elif motion.success:
        print(f"solved {query}: {out['waypoints']} waypoints, path {out['path_length']:.2f} rad, "
              f"planned in {out['plan_ms']:.1f} ms (+{out['simplify_ms']:.1f} ms simplify, "
              f"+{out['validate_ms']:.1f} ms validation), trajectory {out['duration_s']:.2f} s")
        if args.execute:
            print(f"executed: {out['executed']} {out['execution_reason']} (max tracking error "
                  f"{out['max_tracking_error']:.4f} rad)")
    else:
        print(f"not solved {query}: {motion.reason}")
    ok = motion.success and (not args.execute or out.get("executed") == "succeeded")
    return EXIT_OK if ok else EXIT_FAILED


def cmd_perceive(args: argparse.Namespace) -> int:
    import cv2
    import numpy as np

    from flexbt.perception.annotate import annotate
    from flexbt.perception.session import PerceptionSession
    from flexbt.sim import World
    from flexbt.sim.truth import GroundTruth

    world = World(args.robot, args.scene)
    loc = world.scene.location(args.at)
    if loc.base_pose is None:
        raise FlexbtError(f"location '{args.at}' has no base pose to stand at")
    world.reset(args.seed, base_pose=loc.base_pose, arm_pose="look")
    if world.robot.spec.head is not None:
        world.robot.set_head(0.0, args.tilt)
    world.step_for(1.0)
    session = PerceptionSession(world)
    look = session.look(args.camera)
    truth = GroundTruth(world)  # to score the detections: the perception code never sees it
    rows = []
    for d in look.detections:
        row = {"name": d.name, "class": d.cls, "colour": d.colour,
               "position": [round(float(v), 4) for v in d.position],
               "yaw_deg": None if d.yaw is None else round(float(np.degrees(d.yaw)), 2),
               "size": [round(float(v), 4) for v in d.size], "confidence": round(d.confidence, 3),
               "tag": d.tag, "camera": d.camera}
        if d.known:
            pose = truth.object_pose(d.name)
            row["error_mm"] = round(float(np.linalg.norm(d.position - pose.position)) * 1000, 2)
            row["true_yaw_deg"] = round(float(np.degrees(pose.yaw)), 2)
        rows.append(row)
    if args.out:
        state = world.robot.state()
        q = session.model.configuration(state.q_arm, state.base_pose, state.q_head,
                                        state.gripper_width)
        image = annotate(look.image.rgb, look.detections, session.camera(args.camera).pose(q),
                         look.image.intrinsics)
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(args.out), image):
            raise FlexbtError(f"--out {args.out}: could not write the image")
    world.close()
    if args.json:
        _print_json({"detections": rows, "detect_ms": look.detect_ms, "render_ms": look.render_ms})
        return EXIT_OK
    if not rows:
        print(f"nothing in view of the {args.camera} camera")
    table = Table(title=f"Detections, {args.camera} camera at {args.at} (seed {args.seed})",
                  title_justify="left")
    for col in ("name", "colour", "position (m)", "yaw", "tag", "conf", "error vs truth"):
        table.add_column(col)
    for r in rows:
        yaw = "-" if r["yaw_deg"] is None else f"{r['yaw_deg']:.1f} (true {r.get('true_yaw_deg')})"
        table.add_row(r["name"], r["colour"], " ".join(f"{v:.3f}" for v in r["position"]), yaw,
                      "-" if r["tag"] is None else str(r["tag"]), f"{r['confidence']:.2f}",
                      f"{r['error_mm']:.1f} mm" if "error_mm" in r else "-")
    console.print(table)
    print(f"detection {look.detect_ms:.1f} ms, render {look.render_ms:.0f} ms"
          + (f"; annotated image: {args.out}" if args.out else ""))
    return EXIT_OK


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
        _print_json(result)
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
        _print_json(result)
    else:
        print(f"{result['mission']}: recording adds {result['overhead_ratio'] * 100:.1f}% wall "
              f"time ({result['wall_s_with']:.2f} s vs {result['wall_s_without']:.2f} s); "
              f"{result['bytes_per_sim_minute'] / 1e6:.2f} MB per simulated minute "
              f"({result['bytes_per_sim_minute_no_images'] / 1e6:.2f} MB without images)")
    return EXIT_OK


def cmd_bench_latency(args: argparse.Namespace) -> int:
    from flexbt.bench.latency import bench_latency

    result = bench_latency(args.repeats, args.seed)
    if args.json:
        _print_json(result)
    else:
        print(f"from Enter to the first actuator command: median "
              f"{result['latency_ms_median']:.0f} ms, p95 {result['latency_ms_p95']:.0f} ms "
              f"({result['samples']} commands)")
        for text, ms in result["commands"].items():
            print(f"  {ms:6.0f} ms  {text}")
    return EXIT_OK


def cmd_bench_perceive(args: argparse.Namespace) -> int:
    from flexbt.bench.perceive import bench_perceive

    result = bench_perceive(args.scenes, args.seed, args.camera)
    if args.json:
        _print_json(result)
    else:
        print(f"recall {result['recall']:.3f}, precision {result['precision']:.3f}, position "
              f"error median {result['pos_err_median_mm']:.1f} mm (p95 "
              f"{result['pos_err_p95_mm']:.1f}), yaw error median "
              f"{result['yaw_err_median_deg']:.2f} deg, detection {result['detect_ms_median']:.1f}"
              f" ms, render {result['render_ms_median']:.0f} ms ({result['scenes']} scenes, "
              f"{result['objects_in_view']} objects in view)")
    return EXIT_OK


def _registry(args: argparse.Namespace):
    from flexbt.trees.registry import SkillRegistry

    return SkillRegistry.default(tuple(Path(d) for d in (args.skills or [])))


def cmd_skills(args: argparse.Namespace) -> int:
    registry = _registry(args)
    if args.json:
        _print_json([{"name": n, "doc": k.DOC, "origin": registry.origin[n],
                      "params": [{"name": p.name, "type": p.type.__name__,
                                  "default": None if p.required else p.default, "doc": p.doc}
                                 for p in k.PARAMS]}
                     for n, k in sorted(registry.skills.items())])
        return EXIT_OK
    table = Table(title="Skills", title_justify="left")
    for col in ("skill", "parameters", "what it does"):
        table.add_column(col)
    for name, skill in sorted(registry.skills.items()):
        params = ", ".join(p.name + ("" if p.required else f"={p.default!r}")
                           for p in skill.PARAMS)
        table.add_row(name, params or "-", skill.DOC)
    console.print(table)
    return EXIT_OK


def cmd_show(args: argparse.Namespace) -> int:
    import py_trees

    from flexbt.trees.loader import load_mission

    mission = load_mission(args.mission, _registry(args))
    print(f"mission '{mission.name}' (robot {mission.robot}, scene {mission.scene}, seed "
          f"{mission.seed}, time limit {mission.time_limit:g} s)")
    print(py_trees.display.unicode_tree(mission.root, show_status=False))
    for exp in mission.expectations:
        print(f"expect: {exp.describe()}")
    if args.dot:
        Path(args.dot).write_text(py_trees.display.dot_tree(mission.root).to_string())
        print(f"wrote {args.dot}")
    return EXIT_OK


def _recorder(args: argparse.Namespace, name: str):
    """The run's recorder: --record PATH, --no-record, or recordings/<name>-<time>.mcap."""
    import os

    from flexbt.record.recorder import Recorder, default_path

    if getattr(args, "no_record", False):
        return None
    path = Path(args.record) if args.record else default_path(
        name, os.environ.get("FLEXBT_RECORDINGS", "recordings"))
    if path.suffix != ".mcap":
        raise FlexbtError(f"--record {path}: a recording is an MCAP file; give a name ending "
                          f"in .mcap")
    return Recorder(path)


def cmd_run(args: argparse.Namespace) -> int:
    import os

    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    mission = load_mission(args.mission, _registry(args))
    if args.viewer and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise FlexbtError("--viewer needs a display (DISPLAY is not set); run headless without it")
    recorder = _recorder(args, mission.name)
    executive = Executive(mission, rate=args.rate, realtime=args.realtime or args.viewer,
                          seed=args.seed)
    if args.viewer:
        executive.observers.append(_viewer(executive))
    if not args.json and console.is_terminal:
        executive.observers.append(live_view(executive, console))
    result = run_mission(executive, recorder)
    _report_run(mission.name, result, recorder, args.json)
    return exit_code(result)


def _report_run(name: str, result, recorder, as_json: bool, extra: dict | None = None) -> None:
    if as_json:
        out = result.to_json()
        out["recording"] = None if recorder is None else str(recorder.path)
        out.update(extra or {})
        _print_json(out)
        return
    verdict = "[green]success[/]" if result.ok else "[red]failure[/]"
    console.print(f"mission '{name}': {verdict} (tree {result.status}), "
                  f"{result.sim_time_s:.1f} s simulated in {result.wall_time_s:.1f} s "
                  f"(real-time factor {result.rtf:.1f}, {result.ticks} ticks)")
    for e in result.expectations:
        mark = "[green]ok[/]" if e["ok"] else "[red]FAILED[/]"
        console.print(f"  {mark} {e['expectation']}: {e['measured']}", highlight=False)
    for f in result.failures:
        console.print(f"  [red]{f['node']}[/] failed at t={f['time']} s: {f['reason']}",
                      highlight=False)
    if recorder is not None:
        console.print(f"recording: {recorder.path} (open it with: flexbt replay "
                      f"{recorder.path})", highlight=False)


# --- do ------------------------------------------------------------------------------------
def cmd_do(args: argparse.Namespace) -> int:
    from flexbt.language.mission import save_mission, tree_spec
    from flexbt.language.session import CommandSession

    if not args.text and not args.audio:
        raise FlexbtError('give a command in quotes (flexbt do "pick up the red cup") or '
                          "--audio FILE.wav")
    session = CommandSession(args.robot, args.scene, args.seed, _registry(args))
    transcript = None
    text = args.text or ""
    if args.audio:
        from flexbt.language.voice import transcribe

        transcript = transcribe(args.audio, session.lexicon)
        text = transcript
        if not args.json:
            console.print(f"heard: [bold]{transcript}[/]", highlight=False)
    parse = session.parse(text)
    if not parse.ok:
        message = parse.error or f"ambiguous: {parse.question.text}; say which (nothing ran)"
        if args.json:
            _print_json({"text": text, "transcript": transcript, "error": parse.error,
                         "question": None if parse.question is None else parse.question.text,
                         "options": [] if parse.question is None else
                         [o[0] for o in parse.question.options], "steps": []})
        else:
            if parse.pointer:
                err_console.print(parse.pointer, highlight=False, markup=False)
            err_console.print(f"[bold red]error:[/] {message}", highlight=False, soft_wrap=True)
        return EXIT_BAD_INPUT
    steps = [s.to_json() for s in parse.steps]
    if args.save:
        save_mission(args.save, session.mission_text(parse))
    if parse.stop or not parse.steps:
        if args.json:
            _print_json({"text": text, "transcript": transcript, "steps": [], "stop": True})
        else:
            print("nothing is running: nothing to stop" if parse.stop else
                  "nothing to do: it is so already")
        return EXIT_OK
    mission = session.build(parse)  # checked before anything moves
    if args.dry_run:
        if args.json:
            _print_json({"text": text, "transcript": transcript, "steps": steps,
                         "tree": tree_spec(parse.steps)})
        else:
            import py_trees

            print(py_trees.display.unicode_tree(mission.root, show_status=False))
            if args.save:
                print(f"saved {args.save} (run it with: flexbt run {args.save})")
        return EXIT_OK
    recorder = _recorder(args, "command")
    executive = session.start(parse)
    if not args.json and console.is_terminal:
        executive.observers.append(live_view(executive, console))
    result = run_mission(executive, recorder, text, steps)
    _report_run(mission.name, result, recorder, args.json, {"text": text, "steps": steps,
                                                            "transcript": transcript})
    session.close()
    return exit_code(result)


def cmd_shell(args: argparse.Namespace) -> int:
    import os

    from flexbt.language.session import CommandSession
    from flexbt.shell import Shell

    session = CommandSession(args.robot, args.scene, args.seed, _registry(args))
    record_dir = None if args.no_record else (args.record_dir or os.environ.get(
        "FLEXBT_RECORDINGS", "recordings"))
    try:
        return Shell(session, console, record_dir).loop()
    finally:
        session.close()


# --- test ----------------------------------------------------------------------------------
def cmd_test(args: argparse.Namespace) -> int:
    import os
    from datetime import UTC, datetime

    from flexbt.seeds import parse_seeds
    from flexbt.testing.campaign import (
        CampaignOptions,
        discover,
        mission_seeds,
        per_mission,
        stats,
        timed_campaign,
    )
    from flexbt.testing.trial import Trial

    paths = args.paths or (["trees"] if Path("trees").is_dir() else [])
    if not paths:
        raise FlexbtError("no missions given and no trees/ folder here; give .tree files or "
                          "folders")
    missions = discover(paths)
    if not missions:
        raise FlexbtError(f"no .tree missions with expect: under {', '.join(paths)}")
    try:
        override = parse_seeds(args.seeds) if args.seeds else None
    except ValueError as exc:
        raise FlexbtError(f"--seeds {exc}") from None
    record_dir = ""
    if not args.no_record:
        base = Path(args.record_dir or os.environ.get("FLEXBT_RECORDINGS", "recordings"))
        record_dir = str(base / f"test-{datetime.now(UTC).strftime('%Y%m%d-%H%M%S')}")
    skills = tuple(args.skills or ())
    trials = [Trial(str(m), seed, record_dir, args.keep_recordings, skills)
              for m in missions for seed in (override or mission_seeds(m))]
    options = CampaignOptions(args.jobs, record_dir, args.keep_recordings, args.ray or "",
                              skills)
    workers = 1 if args.ray else min(options.n_workers, len(trials))
    progress = None if args.json or not console.is_terminal else _progress(len(trials))
    results, wall = timed_campaign(trials, options, progress)
    if progress is not None:
        progress.done()
    summary = stats(results, wall, workers)
    if args.junit:
        from flexbt.testing.junit import write_junit

        write_junit(results, args.junit)
    if args.json:
        summary["per_mission"] = per_mission(results)
        _print_json(summary)
    else:
        _print_test_summary(results, summary, args)
    if any(r.failure_class == "bad input" for r in results):
        return EXIT_BAD_INPUT
    if args.min_rate is not None:
        return EXIT_OK if summary["rate"] >= args.min_rate else EXIT_FAILED
    return EXIT_OK if summary["successes"] == summary["trials"] else EXIT_FAILED


def _progress(total: int):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    bar = Progress("[progress.description]{task.description}", BarColumn(),
                   MofNCompleteColumn(), TimeElapsedColumn(), console=console, transient=True,
                   auto_refresh=False)  # no refresh thread: workers can be forked safely
    task = bar.add_task("missions", total=total)
    failed = [0]
    bar.start()

    def update(result) -> None:
        failed[0] += int(not result.ok)
        bar.update(task, advance=1, description=f"missions ({failed[0]} failed)")
        bar.refresh()

    update.done = bar.stop  # type: ignore[attr-defined]
    return update


def _print_test_summary(results, summary: dict, args: argparse.Namespace) -> None:
    from flexbt.testing.campaign import per_mission

    table = Table(title="flexbt test", title_justify="left")
    for col in ("mission", "trials", "passed", "rate", "sim time mean s"):
        table.add_column(col, justify="right" if col != "mission" else "left")
    for name, m in per_mission(results).items():
        colour = "green" if m["successes"] == m["trials"] else "red"
        table.add_row(name, str(m["trials"]), f"[{colour}]{m['successes']}[/]",
                      f"{m['rate'] * 100:.1f}%", f"{m['sim_time_mean_s']:.1f}")
    console.print(table)
    lo, hi = summary["rate_ci95"]
    console.print(f"{summary['successes']}/{summary['trials']} passed ({summary['rate'] * 100:.1f}"
                  f"%, 95% CI {lo * 100:.1f}-{hi * 100:.1f}%), {summary['wall_time_s']:.1f} s "
                  f"with {summary['workers']} worker(s): {summary['missions_per_minute']:.1f} "
                  f"missions per minute", highlight=False)
    if args.stats:
        console.print(f"simulated time per mission: mean {summary['sim_time_mean_s']:.1f} s, "
                      f"p95 {summary['sim_time_p95_s']:.1f} s", highlight=False)
    for cls, count in sorted(summary["failures"].items(), key=lambda kv: -kv[1]):
        console.print(f"  {cls}: {count}", highlight=False)
    for r in results:
        if not r.ok:
            console.print(f"[red]FAILED[/] {r.mission} seed {r.seed} [{r.failure_class}]: "
                          f"{r.reason}", highlight=False, markup=True)
            if r.recording:
                console.print(f"    recording: {r.recording}\n    replay: flexbt replay "
                              f"{r.recording}", highlight=False)
    if args.junit:
        console.print(f"JUnit XML: {args.junit}", highlight=False)


# --- replay --------------------------------------------------------------------------------
def cmd_replay(args: argparse.Namespace) -> int:
    from flexbt.record import replay
    from flexbt.record.recording import Recording

    if args.diff:
        a, b = Recording.open(args.file), Recording.open(args.diff)
        out = replay.diff(a, b)
        return _print_comparison(out, args.json, f"{a.path} vs {b.path}")
    rec = Recording.open(args.file)
    if not rec.complete and not args.json:
        err_console.print(f"[yellow]note:[/] {rec.path} is incomplete ({rec.problem}); "
                          f"recovered {len(rec.ticks)} ticks", highlight=False)
    if args.resim:
        out = replay.resimulate(rec, tuple(Path(d) for d in (args.skills or [])))
        return _print_comparison(out, args.json, f"{rec.path} re-simulated")
    if args.node:
        history = replay.node_history(rec, args.node)
        if args.json:
            _print_json({"node": args.node, "history": history})
        else:
            for h in history:
                fb = f"  {h['feedback']}" if h["feedback"] else ""
                print(f"tick {h['tick']:>6}  t={h['time']:8.2f} s  {h['status']:<8}{fb}")
        return EXIT_OK
    if args.tick is not None or args.time is not None:
        state = replay.state_at(rec, replay.tick_index(rec, args.tick, args.time))
        if args.json:
            _print_json(state)
        else:
            _print_state(state)
        return EXIT_OK
    if args.step:
        return _step(rec)
    info = replay.summary(rec)
    if args.json:
        _print_json(info)
        return EXIT_OK
    _print_summary(info)
    return EXIT_OK


def _print_comparison(out: dict, as_json: bool, what: str) -> int:
    if as_json:
        _print_json(out)
    elif out["diverged"]:
        d = out["first_difference"]
        extra = ""
        if "max_joint_difference" in d:
            m = d["max_joint_difference"]
            extra = f" (largest joint difference {m['difference']:.2e} at {m['joint']})"
        print(f"{what}: first difference at tick {d['tick']} (t={d['time']:.2f} s): "
              f"{d['detail']}{extra}")
    else:
        print(f"{what}: no divergence over {min(out['ticks_a'], out['ticks_b'])} ticks")
    return EXIT_FAILED if out["diverged"] else EXIT_OK


def _print_summary(info: dict) -> None:
    colour = {"success": "green", "failure": "red"}.get(info["status"], "yellow")
    console.print(f"mission '{info['mission']}' (robot {info['robot']}, scene {info['scene']}, "
                  f"seed {info['seed']}): [{colour}]{info['status']}[/], "
                  f"{info['duration_s']:.2f} s simulated, {info['ticks']} ticks"
                  + ("" if info["complete"] else " [yellow](recovered from an incomplete "
                     "file)[/]"), highlight=False)
    table = Table(title="Timeline", title_justify="left")
    for col in ("node", "skill", "start s", "end s", "result", "reason"):
        table.add_column(col)
    for r in info["timeline"]:
        end = "-" if r["end"] is None else f"{r['end']:.2f}"
        table.add_row(r["node"], r["skill"], f"{r['start']:.2f}", end, r["result"], r["reason"])
    console.print(table)
    for f in info["failures"]:
        console.print(f"  [red]{f['node']}[/] failed at t={f['time']:.2f} s: {f['reason']}",
                      highlight=False)
    for f in info["faults"]:
        console.print(f"  fault at t={f['time']:.2f} s: {f['fault']}", highlight=False)
    for e in info["expectations"]:
        mark = "[green]ok[/]" if e["ok"] else "[red]FAILED[/]"
        console.print(f"  {mark} {e['expectation']}: {e['measured']}", highlight=False)


def _print_state(state: dict) -> None:
    from rich.tree import Tree

    root = Tree(f"tick {state['tick']}  t={state['time']:.2f} s  {state['status']}")
    branches: dict[int, Tree] = {}
    for n in state["tree"]:
        parent = branches.get(n["parent"], root)
        fb = f" [dim]{n['feedback']}[/]" if n["feedback"] else ""
        branches[n["id"]] = parent.add(f"{STATUS_MARKS[n['status']]} {n['name']}{fb}",
                                       highlight=False)
    console.print(root)
    joints = ", ".join(f"{k.split('/')[-1]}={v:.3f}" for k, v in state["joints"].items())
    console.print(f"joints: {joints}", highlight=False)
    for frame, xyz in state["frames"].items():
        console.print(f"  {frame}: {xyz[0]:.3f} {xyz[1]:.3f} {xyz[2]:.3f}", highlight=False)


def _step(rec) -> int:
    """Interactive stepping: n(ext), p(revious), c (next status change), f (next failure),
    a number (that tick), q (quit)."""
    from flexbt.record import replay

    ticks = rec.ticks
    if not ticks:
        raise FlexbtError(f"{rec.path}: the recording holds no ticks")
    changes = replay.changes(rec)
    failing = [k for k in range(len(ticks)) if "F" in ticks[k]["statuses"]
               and (k == 0 or ticks[k]["statuses"] != ticks[k - 1]["statuses"])]
    k = 0
    read = _line_reader("replay> ")
    print("n next, p previous, c next status change, f next failure, N tick N, q quit")
    while True:
        _print_state(replay.state_at(rec, k))
        try:
            cmd = read().strip().lower()
        except EOFError:
            return EXIT_OK
        if cmd in ("q", "quit"):
            return EXIT_OK
        if cmd in ("", "n"):
            k = min(k + 1, len(ticks) - 1)
        elif cmd == "p":
            k = max(k - 1, 0)
        elif cmd in ("c", "f"):
            later = [j for j in (changes if cmd == "c" else failing) if j > k]
            if later:
                k = later[0]
            else:
                print("no later " + ("status change" if cmd == "c" else "failure"))
        elif cmd.isdigit():
            k = replay.tick_index(rec, int(cmd))
        else:
            print(f"unknown command '{cmd}'; commands are: n, p, c, f, a tick number, q")


def _line_reader(prompt: str):
    if sys.stdin.isatty():
        from prompt_toolkit import PromptSession

        session = PromptSession()
        return lambda: session.prompt(prompt)
    return lambda: input()


def _viewer(executive):
    """MuJoCo's interactive viewer, synced every tick (where a display exists)."""
    import mujoco.viewer

    handle = mujoco.viewer.launch_passive(executive.world.model, executive.world.data)

    def sync(ex) -> None:
        if handle.is_running():
            handle.sync()

    return sync


# --- parser ----------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="flexbt", description="Behavior-tree task executive for factory robots.")
    parser.add_argument("--version", action="version", version=f"flexbt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("robots", help="list robots and scenes with a summary")
    p.add_argument("--robot", help="summarize this robot (a name or a config YAML) only")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_robots)

    p = sub.add_parser("snapshot", help="render a picture of a scene to a PNG")
    _add_world_args(p, camera=True)
    p.add_argument("--out", required=True, help="PNG file to write")
    p.add_argument("--width", type=int, default=1280, help="image width (default: 1280)")
    p.add_argument("--height", type=int, default=960, help="image height (default: 960)")
    p.add_argument("--settle", type=float, default=0.2,
                   help="simulated seconds to step before rendering (default: 0.2)")
    p.set_defaults(func=cmd_snapshot)

    p = sub.add_parser("plan", help="plan one arm motion and print what was found")
    _add_world_args(p)
    goal = p.add_mutually_exclusive_group(required=True)
    goal.add_argument("--to", metavar="POSE", help="a named pose (home, stow, ready, look)")
    goal.add_argument("--joints", help="arm joint values, space-separated (rad)")
    goal.add_argument("--pose", help="TCP target 'x y z' (tool pointing down) or "
                      "'x y z roll pitch yaw' (world frame, m and rad)")
    p.add_argument("--at", metavar="LOCATION", help="start with the base at this location")
    p.add_argument("--start", default="home", help="named arm pose to start from (default: home)")
    p.add_argument("--free-axis", action="store_true",
                   help="any rotation about the tool axis will do (symmetric objects)")
    p.add_argument("--execute", action="store_true", help="also run it in the simulator")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("run", help="run a .tree mission and check its expectations")
    p.add_argument("mission", help="the .tree file")
    p.add_argument("--seed", type=int, default=None, help="override the mission's seed")
    p.add_argument("--rate", type=float, default=50.0, help="tick rate, Hz of simulated time "
                   "(default: 50)")
    p.add_argument("--realtime", action="store_true", help="pace to the wall clock")
    p.add_argument("--viewer", action="store_true",
                   help="open MuJoCo's viewer (needs a display; implies --realtime)")
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    _add_record_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("show", help="print a mission's tree without running it")
    p.add_argument("mission", help="the .tree file")
    p.add_argument("--dot", help="also write the tree as Graphviz DOT")
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("skills", help="list the skills and their parameters")
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_skills)

    p = sub.add_parser("perceive", help="detect objects in a camera image and score them")
    _add_world_args(p)
    p.add_argument("--camera", default="head", help="robot camera (default: head)")
    p.add_argument("--at", default="station_a", metavar="LOCATION",
                   help="stand at this location (default: station_a)")
    p.add_argument("--tilt", type=float, default=0.8, help="head tilt, rad (default: 0.8)")
    p.add_argument("--out", help="write an annotated PNG (boxes, axes, labels)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_perceive)

    p = sub.add_parser("shell", help="an interactive session: type commands, see trees run")
    _add_world_args(p)
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    p.add_argument("--record-dir", metavar="DIR", help="where each command's recording goes "
                   "(default: recordings/, or $FLEXBT_RECORDINGS)")
    p.add_argument("--no-record", action="store_true", help="start with recording off")
    p.set_defaults(func=cmd_shell)

    p = sub.add_parser("do", help="run one command in English or Chinese (typed or spoken)")
    p.add_argument("text", nargs="?", default="", help='the command, e.g. "pick up the red cup '
                   'and put it on the tray" or "把红色杯子放到托盘上"')
    p.add_argument("--audio", metavar="FILE.wav", help="a spoken command (16 kHz mono WAV, "
                   "English)")
    p.add_argument("--dry-run", action="store_true", help="parse and print the tree; move nothing")
    p.add_argument("--save", metavar="FILE.tree", help="also save the command as a mission file")
    _add_world_args(p)
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    _add_record_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_do)

    p = sub.add_parser("test", help="run .tree missions with expect: as tests, over seeds")
    p.add_argument("paths", nargs="*", help=".tree files or folders (default: trees/)")
    p.add_argument("--seeds", help="N, N..M or N,M,... (default: each mission's seeds:, else "
                   "its seed)")
    p.add_argument("-j", "--jobs", type=int, default=0,
                   help="worker processes (default: the number of cores)")
    p.add_argument("--junit", metavar="FILE", help="write JUnit XML")
    p.add_argument("--stats", action="store_true", help="campaign statistics: rate with its 95%% "
                   "interval, simulated time mean and p95, failure classes")
    p.add_argument("--min-rate", type=float, help="pass when at least this success rate "
                   "(0..1) is reached, instead of requiring every trial")
    p.add_argument("--ray", metavar="ADDRESS", help="run on a Ray cluster ('local': a local "
                   "Ray instance; needs flexbt[ray])")
    p.add_argument("--record-dir", metavar="DIR", help="where recordings go (default: "
                   "recordings/test-<time>/, or under $FLEXBT_RECORDINGS)")
    p.add_argument("--no-record", action="store_true", help="do not record")
    p.add_argument("--keep-recordings", action="store_true",
                   help="keep every recording (default: only failures')")
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_test)

    p = sub.add_parser("replay", help="summarize, inspect or re-simulate a recording")
    p.add_argument("file", help="the .mcap recording")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--tick", type=int, help="the tree and robot state at this tick")
    what.add_argument("--time", type=float, help="... at this simulated time (s)")
    what.add_argument("--step", action="store_true", help="step through the ticks interactively")
    what.add_argument("--node", help="one node's history")
    what.add_argument("--resim", action="store_true",
                      help="run the recorded mission again and report the first tick that differs")
    what.add_argument("--diff", metavar="B", help="compare with another recording")
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_replay)

    bench = sub.add_parser("bench", help="benchmarks (speed figures)")
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCHMARK")
    p = bench_sub.add_parser("sim", help="headless stepping speed and real-time factor")
    _add_world_args(p)
    p.add_argument("--seconds", type=float, default=20.0,
                   help="simulated seconds to run (default: 20)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_sim)
    p = bench_sub.add_parser("plan", help="arm planning: solved, times, path length")
    p.add_argument("--suite", choices=["cell", "mbm"], default="cell",
                   help="cell: fixed queries in the built-in cell (default); mbm: the 700 "
                   "MotionBenchMaker Panda problems")
    _add_world_args(p)
    p.add_argument("--mbm-dir", type=Path, default=None,
                   help="folder holding panda/ (default: ../shared/benchmarks/motionbenchmaker)")
    p.add_argument("--planner", default="RRTConnect", help="mbm: OMPL planner (default: "
                   "RRTConnect)")
    p.add_argument("--time-limit", type=float, default=1.0,
                   help="mbm: seconds per problem (default: 1)")
    p.add_argument("--resolution", type=float, default=PLAN_RESOLUTION,
                   help=f"mbm: motion checking step while planning, rad (default: "
                   f"{PLAN_RESOLUTION}); every path is then checked every 0.01 rad")
    p.add_argument("--checker", choices=["spheres", "meshes"], default="spheres",
                   help="mbm: the benchmark's spherized Panda on the compiled sphere checker "
                   "(default), or the collision meshes with Pinocchio + coal")
    p.add_argument("--scenes", help="mbm: comma-separated scenes (default: all seven)")
    p.add_argument("--limit", type=int, help="mbm: at most this many problems per scene")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_plan)
    p = bench_sub.add_parser("mission", help="the demo mission: real-time factor and seeds")
    p.add_argument("--mission", help="a .tree file (default: trees/pick_and_place.tree)")
    p.add_argument("--seeds", default="0..2", help="N, N..M or N,M,... (default: 0..2)")
    p.add_argument("--repeats", type=int, default=1,
                   help="runs of each seed; the fastest kept (default: 1)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_mission)

    p = bench_sub.add_parser("latency", help="from Enter to the first actuator command")
    p.add_argument("--repeats", type=int, default=3, help="runs of each command (default: 3)")
    p.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_latency)

    p = bench_sub.add_parser("record", help="the demo mission with and without recording")
    p.add_argument("--mission", help="a .tree file (default: trees/pick_and_place.tree)")
    p.add_argument("--seed", type=int, default=0, help="seed (default: 0)")
    p.add_argument("--repeats", type=int, default=3, help="runs of each (default: 3)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_record)

    p = bench_sub.add_parser("perceive", help="perception on seeded, randomized scenes")
    p.add_argument("--scenes", type=int, default=50, help="number of scenes (default: 50)")
    p.add_argument("--seed", type=int, default=0, help="first seed (default: 0)")
    p.add_argument("--camera", default="head", help="robot camera (default: head)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_bench_perceive)
    bench.set_defaults(func=lambda a: _usage(bench))
    return parser


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return EXIT_BAD_INPUT


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        return _usage(parser)
    try:
        return func(args)
    except FlexbtError as exc:
        err_console.print(f"[bold red]error:[/] {exc}", highlight=False, markup=True,
                          soft_wrap=True)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        err_console.print("interrupted")
        return 130
    except BrokenPipeError:  # the reader went away (| head): nothing more to say
        sys.stderr.close()
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
