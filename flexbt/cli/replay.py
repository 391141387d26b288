"""``flexbt replay``: a recording summarized, inspected at a tick, stepped, re-simulated or
diffed."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.table import Table

from flexbt.cli.arguments import (
    image_size,
    non_negative_float,
    non_negative_int,
    positive_float,
)
from flexbt.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    add_skills_arg,
    console,
    err_console,
    line_reader,
    print_json,
)
from flexbt.errors import FlexbtError
from flexbt.running import STATUS_MARKS


def cmd_replay(args: argparse.Namespace) -> int:
    import flexbt.orders.cell  # noqa: F401  (how a recorded orders shift runs again)
    from flexbt.record import replay
    from flexbt.record.recording import Recording

    if args.diff:
        a, b = Recording.open(args.file), Recording.open(args.diff)
        out = replay.diff(a, b)
        return _print_comparison(out, args.json, f"{a.path} vs {b.path}")
    rec = Recording.open(args.file)
    if rec.robots and args.robot:
        rec = rec.for_robot(args.robot)
    elif args.robot:
        raise FlexbtError(f"--robot {args.robot}: {rec.path} records one robot, not a fleet")
    elif rec.robots and _views(args):
        raise FlexbtError(f"{rec.path} records a fleet ({', '.join(rec.robots)}): choose one "
                          f"with --robot NAME for this view")
    if not rec.complete and not args.json:
        err_console.print(f"[yellow]note:[/] {rec.path} is incomplete ({rec.problem}); "
                          f"recovered {len(rec.ticks)} ticks", highlight=False)
    skills = tuple(Path(d) for d in (args.skills or []))
    if args.resim:
        out = replay.resimulate(rec, skills)
        return _print_comparison(out, args.json, f"{rec.path} re-simulated")
    if args.video:
        return _video(rec, args, skills)
    if args.snapshot:
        return _snapshot(rec, args, skills)
    if args.tree_png:
        return _tree_picture(rec, args)
    if args.node:
        history = replay.node_history(rec, args.node)
        if args.json:
            print_json({"node": args.node, "history": history})
        else:
            for h in history:
                fb = f"  {h['feedback']}" if h["feedback"] else ""
                print(f"tick {h['tick']:>6}  t={h['time']:8.2f} s  {h['status']:<8}{fb}")
        return EXIT_OK
    if args.tick is not None or args.time is not None:
        state = replay.state_at(rec, replay.tick_index(rec, args.tick, args.time))
        if args.json:
            print_json(state)
        else:
            _print_state(state)
        return EXIT_OK
    if args.step:
        return _step(rec)
    if rec.robots:
        return _fleet_summary(rec, args.json)
    info = replay.summary(rec)
    if args.json:
        print_json(info)
        return EXIT_OK
    _print_summary(info)
    return EXIT_OK


def _views(args: argparse.Namespace) -> bool:
    """A view of one robot's run (a tick, a node, a picture, a video, stepping)."""
    return bool(args.video or args.snapshot or args.tree_png or args.node or args.step
                or args.tick is not None or args.time is not None)


def _fleet_summary(rec, as_json: bool) -> int:
    """A fleet recording: the fleet's outcome, then each robot's summary."""
    from flexbt.record import replay

    outcome = rec.outcome or {}
    robots = {r: replay.summary(rec.for_robot(r)) for r in rec.robots}
    if as_json:
        print_json({"mission": rec.tree["mission"], "status": outcome.get("status", "unknown"),
                    "fleet": outcome.get("fleet"), "robots": robots,
                    "expectations": outcome.get("expectations", [])})
        return EXIT_OK
    fleet = outcome.get("fleet") or {}
    console.print(f"fleet mission '{rec.tree['mission']}' (robots {', '.join(rec.robots)}, "
                  f"scene {rec.info.get('scene')}, seed {rec.info.get('seed')}): "
                  f"{outcome.get('status', 'unknown')}, {outcome.get('sim_time_s', 0):.1f} s "
                  f"simulated; contacts {fleet.get('contacts')}, deadlocks "
                  f"{fleet.get('deadlocks')}, longest wait {fleet.get('max_wait_s')} s",
                  highlight=False)
    for name, info in robots.items():
        console.rule(f"{name}")
        _print_summary(info)
    for e in outcome.get("expectations", []):
        mark = "[green]ok[/]" if e["ok"] else "[red]FAILED[/]"
        console.print(f"  {mark} {e['expectation']}: {e['measured']}", highlight=False)
    return EXIT_OK


def _video(rec, args: argparse.Namespace, skills: tuple[Path, ...]) -> int:
    from flexbt.record.video import VideoOptions, render_video

    width, height = args.size
    options = VideoOptions(args.camera or "overview", args.fps, width, height, args.start,
                           args.end)
    out = render_video(rec, args.video, options, skills)
    if args.json:
        print_json(out)
    else:
        print(f"wrote {out['video']}: {out['frames']} frames ({out['seconds']:.1f} s at "
              f"{out['fps']:g} fps, {out['width']}x{out['height']}, camera {out['camera']}) in "
              f"{out['wall_s']:.1f} s" + (f"; {out['ticks_diverged']} ticks differ from the "
                                          f"recording" if out["ticks_diverged"] else ""))
    return EXIT_OK if not out["ticks_diverged"] else EXIT_FAILED


def _snapshot(rec, args: argparse.Namespace, skills: tuple[Path, ...]) -> int:
    from flexbt.record import replay
    from flexbt.record.snapshot import snapshot

    if args.tick is None and args.time is None:
        raise FlexbtError("--snapshot needs the moment: --tick N or --time T")
    index = replay.tick_index(rec, args.tick, args.time)
    out = snapshot(rec, args.snapshot, index, args.camera or "overview", skills=skills)
    if args.json:
        print_json(out)
    else:
        print(f"wrote {out['snapshot']}: tick {out['tick']} (t={out['time']:.2f} s), camera "
              f"{out['camera']}" + ("" if out["matches_recording"] else
                                    "; the state differs from the recording's"))
    return EXIT_OK if out["matches_recording"] else EXIT_FAILED


def _tree_picture(rec, args: argparse.Namespace) -> int:
    from flexbt.record import replay
    from flexbt.trees.view import recorded_tree_png

    index = replay.tick_index(rec, args.tick, args.time) if (
        args.tick is not None or args.time is not None) else len(rec.ticks) - 1
    state = replay.state_at(rec, index)
    path = recorded_tree_png(state["tree"], args.tree_png)
    print(f"wrote {path}: the tree at tick {state['tick']} (t={state['time']:.2f} s)")
    return EXIT_OK


def _print_comparison(out: dict, as_json: bool, what: str) -> int:
    if as_json:
        print_json(out)
        return EXIT_FAILED if out["diverged"] else EXIT_OK
    changed = out.get("versions_changed") or {}
    if changed:
        err_console.print("[yellow]note:[/] recorded with " + ", ".join(
            f"{n} {a or '(none)'} (now {b or 'none'})" for n, (a, b) in changed.items())
            + ": a run may take another course on other versions", highlight=False)
    if out["diverged"]:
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
    safety = info.get("safety")
    if safety:
        console.print(f"  safety: {safety['stops']} protective stops, nearest intrusion "
                      f"{safety['min_separation_m']} m, {safety['contacts']} contacts, "
                      f"{len(safety['violations'])} violations", highlight=False)
        for v in safety["violations"][:3]:
            console.print(f"    [red]{v}[/]", highlight=False)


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
    read = line_reader("replay> ")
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


def register(sub: argparse._SubParsersAction) -> None:
    """Add this group's commands to ``flexbt``'s subparsers."""
    p = sub.add_parser("replay", help="summarize, inspect or re-simulate a recording")
    p.add_argument("file", help="the .mcap recording")
    what = p.add_mutually_exclusive_group()
    moment = p.add_mutually_exclusive_group()
    moment.add_argument("--tick", type=non_negative_int,
                        help="the tree and robot state at this tick")
    moment.add_argument("--time", type=non_negative_float,
                        help="... at this simulated time (s)")
    what.add_argument("--video", metavar="OUT.mp4", help="re-simulate and film the run (H.264)")
    what.add_argument("--snapshot", metavar="OUT.png", help="a picture at --tick or --time, with "
                      "the perceived objects and the planned paths drawn in")
    what.add_argument("--tree-png", metavar="OUT.png", help="the tree with its statuses at "
                      "--tick or --time (default: the last tick), as a picture")
    p.add_argument("--camera", help="for --video and --snapshot: overview (default), head, "
                   "wrist, or any camera of the scene")
    p.add_argument("--fps", type=positive_float, default=30.0,
                   help="--video frame rate (default: 30)")
    p.add_argument("--size", type=image_size, default=(640, 480), metavar="WxH",
                   help="--video frame size (default: 640x480)")
    p.add_argument("--from", dest="start", type=non_negative_float, metavar="T",
                   help="--video from this simulated time (s)")
    p.add_argument("--to", dest="end", type=non_negative_float, metavar="T",
                   help="--video until this simulated time (s)")
    what.add_argument("--step", action="store_true", help="step through the ticks interactively")
    what.add_argument("--node", help="one node's history")
    p.add_argument("--robot", metavar="NAME",
                   help="a fleet recording: every view narrowed to this robot (r1, r2, ...)")
    what.add_argument("--resim", action="store_true",
                      help="run the recorded mission again and report the first tick that differs")
    what.add_argument("--diff", metavar="B", help="compare with another recording")
    add_skills_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_replay)

