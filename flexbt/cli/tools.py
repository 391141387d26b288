"""``flexbt robots``, ``snapshot``, ``plan`` and ``perceive``: look at robots, scenes, plans and
detections without running a mission."""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from rich.table import Table

from flexbt.cli.arguments import (
    finite_float,
    non_negative_float,
    non_negative_int,
    positive_float,
    positive_int,
)
from flexbt.cli.common import EXIT_FAILED, EXIT_OK, add_world_args, console, print_json
from flexbt.errors import FlexbtError


def cmd_robots_init(args: argparse.Namespace) -> int:
    import os

    from flexbt.robot.spec import load_robot_spec
    from flexbt.robot.template import RobotTemplate, servo_gains

    model = Path(args.model)
    if model.suffix.lower() != ".urdf" or not model.is_file():
        raise FlexbtError(f"{model}: robots init reads a URDF file (an MJCF robot's config is "
                          f"written by hand: see robots/flexmm/flexmm.yaml)")
    srdf = Path(args.srdf) if args.srdf else None
    template = RobotTemplate.from_urdf(model, srdf)
    template.inertia_note = _refused_inertia(model)
    template.servo = servo_gains(model, template.arm)
    out = Path(args.out) if args.out else None
    here = (out.parent if out else Path(".")).resolve()

    def rel(p: Path) -> str:
        return Path(os.path.relpath(p.resolve(), here)).as_posix()

    text = template.yaml(rel(model), rel(srdf) if srdf else None, rel(model.parent))
    if out is None:
        print(text, end="")
        return EXIT_OK
    if out.suffix not in (".yaml", ".yml"):
        raise FlexbtError(f"--out {out}: a robot config is a YAML file; give a name ending in "
                          f".yaml")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    spec = load_robot_spec(out)  # it must load as written
    home = _clear_home(spec)
    if home is not None:  # the home written is in self-collision: the nearest clear one found
        values = ", ".join(f"{v:.4g}" for v in home)
        text = re.sub(r"(?m)^  home: \[.*$", f"  home: [{values}]   # CHECK: near the "
                      "joints' zeros, clear of itself and the floor (found by sampling)", text)
        out.write_text(text, encoding="utf-8")
        spec = load_robot_spec(out)
    print(f"wrote {out}: {spec.arm.dof}-DoF arm {', '.join(spec.arm.joints)}, TCP {spec.tcp}, "
          f"{len(spec.named_poses)} named poses; check the lines marked CHECK, then: flexbt "
          f"robots check {out}")
    return EXIT_OK


def _clear_home(spec: Any) -> list[float] | None:
    """A home pose clear of the robot itself and of the floor it stands on, nearest the
    written one of seeded samples about it (None: the written one is clear, or none found)."""
    import numpy as np

    from flexbt.robot.model import RobotModel
    from flexbt.sim import World
    from flexbt.testing.robot_check import Clearance

    world = World(spec, "empty")
    try:
        clear, rng = Clearance(world, RobotModel(spec)), np.random.default_rng(0)
        home = np.array(spec.named_poses["home"])
        if clear(home):
            return None
        lower, upper = np.array(spec.arm.lower), np.array(spec.arm.upper)
        for k in range(2000):
            q = np.clip(home + rng.normal(0.0, 0.05 + k / 1000, home.shape), lower, upper)
            if clear(q):
                return [float(v) for v in q]
        return None
    finally:
        world.close()


def _refused_inertia(model: Path) -> str:
    """Why MuJoCo refuses the model's inertias as written ("" where it takes them)."""
    from flexbt.errors import ModelError
    from flexbt.robot.model_file import compile_spec, load_mjspec

    try:
        compile_spec(load_mjspec(model), model)
    except ModelError as exc:
        text = str(exc)
        if "inertia" in text.lower() or "mass" in text.lower():
            detail = text.split("Error: ")[-1].split(";")[0].replace("\\n", " ")
            return f"MuJoCo refused some of the URDF's inertias ({detail})"
        raise
    return ""


def cmd_robots_check(args: argparse.Namespace) -> int:
    from flexbt.testing.robot_check import CheckOptions, check_robot

    out = check_robot(args.config, CheckOptions(samples=args.samples, plans=args.plans))
    if args.json:
        print_json(out)
    else:
        print(f"{out['robot']} ({out['config']}): frames agree to {out['frames_max_err_m']:.1e} m "
              f"over {args.samples} configurations; collision shapes "
              f"{'hold' if out['collision_agree'] else 'do not hold'} what MuJoCo collides; "
              f"self-collision pairs: {out['self_pairs_kept']} checked, "
              f"{out['self_pairs_dropped']} left out; servo error after settling "
              f"{out['tracking_err_max_rad']:.1e} rad")
        if "plans" in out:
            print(f"  random plans: {out['plans_planned']} of {out['plans']} planned, "
                  f"{out['plans_executed']} ran to their goal, {out['plans_in_collision']} "
                  f"touched anything; tracking error at most "
                  f"{out['plan_tracking_err_max_rad']:.3f} rad")
        for problem in out["problems"]:
            print(f"  problem: {problem}")
    return EXIT_FAILED if out["problems"] else EXIT_OK


def cmd_robots_coverage(args: argparse.Namespace) -> int:
    from flexbt.safety.coverage import CoverageOptions, scanner_coverage, write_png
    from flexbt.scene.spec import load_scene_spec

    scene = load_scene_spec(args.scene)
    options = CoverageOptions(step=args.step, near=args.near)
    coverage = scanner_coverage(scene, options)
    if args.out:
        write_png(coverage, Path(args.out), scene.scanners)
    out = {"scene": scene.name, "scanners": len(scene.scanners), **coverage.summary(args.near)}
    if args.json:
        print_json(out)
        return EXIT_OK
    print(f"{scene.name}: {len(scene.scanners)} cell scanners see {out['covered_fraction']:.1%} "
          f"of the {out['standable_m2']} m2 a person can stand on; {out['shadow_m2']} m2 unseen")
    for name, place in out["places"].items():  # type: ignore[union-attr]
        d = place["nearest_shadow_m"]
        print(f"  {name}: " + ("no shadow" if d is None else
                               f"nearest shadow {d:.2f} m, {place['shadow_m2_within_near']} m2 "
                               f"within {args.near:g} m"))
    return EXIT_OK


def cmd_robots(args: argparse.Namespace) -> int:
    from flexbt.robot.spec import available_robots, load_robot_spec
    from flexbt.scene.spec import available_scenes, load_scene_spec

    robot_names = [args.robot] if args.robot else list(available_robots())
    robots = [load_robot_spec(r).summary() for r in robot_names]
    scenes = [load_scene_spec(s).summary() for s in available_scenes()]
    if args.json:
        print_json({"robots": robots, "scenes": scenes})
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


def cmd_plan(args: argparse.Namespace) -> int:
    from flexbt.motion.plan_query import PlanQuery
    from flexbt.sim import World

    query = PlanQuery(args.to, args.joints, args.pose, args.free_axis, args.execute)
    world = World(args.robot, args.scene)
    base = None
    if args.at:
        if world.robot.spec.base is None:
            raise FlexbtError(f"--at {args.at}: robot '{world.robot.spec.name}' has a fixed "
                              f"base, which stays where its config's mount: (or the scene's "
                              f"robot_mount frame) puts it; leave --at out")
        base = world.scene.base_pose_at(args.at)
    world.reset(args.seed, base_pose=base, arm_pose=args.start)
    out, ok = query.run(world)
    world.close()
    if args.json:
        print_json(out)
    elif out["success"]:
        print(f"solved {out['query']}: {out['waypoints']} waypoints, path "
              f"{out['path_length']:.2f} rad, planned in {out['plan_ms']:.1f} ms "
              f"(+{out['simplify_ms']:.1f} ms simplify, +{out['validate_ms']:.1f} ms "
              f"validation), trajectory {out['duration_s']:.2f} s")
        if args.execute:
            print(f"executed: {out['executed']} {out['execution_reason']} (max tracking error "
                  f"{out['max_tracking_error']:.4f} rad)")
    else:
        print(f"not solved {out['query']}: {out['reason']}")
    return EXIT_OK if ok else EXIT_FAILED


def cmd_perceive(args: argparse.Namespace) -> int:
    import cv2

    from flexbt.bench.perceive import detection_rows, look_at
    from flexbt.perception.annotate import annotate
    from flexbt.sim import World

    world = World(args.robot, args.scene)
    session, look = look_at(world, args.at, args.tilt, args.camera, args.seed)
    rows = detection_rows(world, look)
    if args.out:
        q = session.model.state_configuration(world.robot.state())
        image = annotate(look.image.rgb, look.detections, session.camera(args.camera).pose(q),
                         look.image.intrinsics)
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(args.out), image):
            raise FlexbtError(f"--out {args.out}: could not write the image")
    world.close()
    if args.json:
        print_json({"detections": rows, "detect_ms": look.detect_ms, "render_ms": look.render_ms})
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


def register(sub: argparse._SubParsersAction) -> None:
    """Add this group's commands to ``flexbt``'s subparsers."""
    p = sub.add_parser("robots", help="list robots and scenes with a summary; check a robot")
    p.add_argument("--robot", help="summarize this robot (a name or a config YAML) only")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_robots)
    robots = p.add_subparsers(dest="robots_command", metavar="ACTION", parser_class=type(p))
    check = robots.add_parser("check", help="load a robot in MuJoCo and Pinocchio and check "
                              "that they agree (frames, collision shapes, limits, servos)")
    check.add_argument("config", metavar="ROBOT", help="a robot's name or its config YAML")
    check.add_argument("--samples", type=positive_int, default=200,
                       help="random configurations for the frames (default: 200)")
    check.add_argument("--plans", type=non_negative_int, default=0,
                       help="random plans of the arm run in MuJoCo (default: 0)")
    check.add_argument("--json", action="store_true", help="print JSON")
    check.set_defaults(func=cmd_robots_check)
    init = robots.add_parser("init", help="write a robot config from a URDF (and its SRDF) for "
                             "you to check")
    init.add_argument("model", metavar="MODEL.urdf", help="the robot's URDF")
    init.add_argument("--srdf", metavar="FILE", help="its SRDF: disabled collision pairs and "
                      "named poses (group states)")
    init.add_argument("--out", metavar="ROBOT.yaml", help="write the config here (default: "
                      "print it)")
    init.set_defaults(func=cmd_robots_init)
    cover = robots.add_parser("coverage", help="where a person could stand unseen by the cell's "
                              "safety scanners (their shadows), round each work place")
    cover.add_argument("--scene", default="cell", help="a scene's name or YAML (default: cell)")
    cover.add_argument("--step", type=positive_float, default=0.1,
                       help="grid spacing, m (default: 0.1)")
    cover.add_argument("--near", type=positive_float, default=2.5,
                       help="shadows this near a work place are counted with it, m "
                            "(default: 2.5)")
    cover.add_argument("--out", metavar="PNG", help="also draw the map (shadows red)")
    cover.add_argument("--json", action="store_true", help="print JSON")
    cover.set_defaults(func=cmd_robots_coverage)

    p = sub.add_parser("snapshot", help="render a picture of a scene to a PNG")
    add_world_args(p, camera=True)
    p.add_argument("--out", required=True, help="PNG file to write")
    p.add_argument("--width", type=positive_int, default=1280, help="image width (default: 1280)")
    p.add_argument("--height", type=positive_int, default=960, help="image height (default: 960)")
    p.add_argument("--settle", type=non_negative_float, default=0.2,
                   help="simulated seconds to step before rendering (default: 0.2)")
    p.set_defaults(func=cmd_snapshot)

    p = sub.add_parser("plan", help="plan one arm motion and print what was found")
    add_world_args(p)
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

    p = sub.add_parser("perceive", help="detect objects in a camera image and score them")
    add_world_args(p)
    p.add_argument("--camera", default="head", help="robot camera (default: head)")
    p.add_argument("--at", default="station_a", metavar="LOCATION",
                   help="stand at this location (default: station_a)")
    p.add_argument("--tilt", type=finite_float, default=0.8, help="head tilt, rad (default: 0.8)")
    p.add_argument("--out", help="write an annotated PNG (boxes, axes, labels)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_perceive)

