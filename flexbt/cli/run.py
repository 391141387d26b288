"""``flexbt run``, ``show``, ``skills``, ``do`` and ``shell``: missions and commands, built,
shown and run."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from rich.table import Table

from flexbt.cli.arguments import positive_float, positive_int, seed
from flexbt.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_OK,
    add_live_arg,
    add_record_args,
    add_skills_arg,
    add_world_args,
    console,
    err_console,
    make_recorder,
    print_json,
    recordings_dir,
    report_run,
    skill_registry,
)
from flexbt.errors import FlexbtError
from flexbt.record.fleet_recorder import FleetRecorder, live_topics
from flexbt.record.recorder import Recorder
from flexbt.running import LiveView, exit_code, run_mission
from flexbt.trees.view import tree_png, tree_svg, tree_text


def cmd_run(args: argparse.Namespace) -> int:
    import os

    from flexbt.trees.fleet_executive import executive_for
    from flexbt.trees.loader import load_mission

    mission = load_mission(args.mission, skill_registry(args))
    fleet = bool(mission.fleet)
    if fleet and (args.viewer or args.video):
        raise FlexbtError(f"{args.mission}: a fleet mission runs without --viewer and --video "
                          "for now; record it and film one robot's view with flexbt replay "
                          "FILE --robot NAME --video OUT.mp4")
    if args.viewer and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise FlexbtError("--viewer needs a display (DISPLAY is not set); run headless without it")
    if args.video and not args.video.lower().endswith(".mp4"):
        raise FlexbtError(f"--video {args.video}: the video is an MP4 file; give a name ending "
                          f"in .mp4")
    recorder = make_recorder(args, mission.name, fleet)
    temporary = recorder is None and bool(args.video)
    if temporary:  # the video is filmed from a recording: one for it alone
        recorder = Recorder(Path(tempfile.mkdtemp()) / f"{mission.name}.mcap")
    executive = executive_for(mission, rate=args.rate,
                              realtime=args.realtime or args.viewer or args.live is not None,
                              seed=args.seed)
    live = _live(args, executive.world, fleet)
    if live is not None:  # streamed as it is recorded (or only streamed)
        recorder = recorder or (FleetRecorder(None) if fleet else Recorder(None))
        recorder.live = live
    if args.viewer:
        executive.observers.append(_viewer(executive))
    try:
        with LiveView(executive, console, enabled=not args.json):
            result = run_mission(executive, recorder)
    finally:
        if live is not None:
            live.close()
    if recorder is not None and recorder.path is None:
        recorder = None  # streamed, not recorded
    extra = _film(recorder, args) if args.video else {}
    if temporary:
        Path(recorder.path).unlink(missing_ok=True)
        recorder = None
    report_run(mission.name, result, recorder, args.json, extra)
    return exit_code(result)


def _film(recorder, args: argparse.Namespace) -> dict:
    """The run just recorded, filmed into --video."""
    from flexbt.record.recording import Recording
    from flexbt.record.video import render_video

    out = render_video(Recording.open(recorder.path), args.video)
    if not args.json:
        console.print(f"video: {out['video']} ({out['frames']} frames, {out['wall_s']:.1f} s)",
                      highlight=False)
    return {"video": out["video"]}


def cmd_show(args: argparse.Namespace) -> int:
    import py_trees

    from flexbt.trees.loader import load_mission

    mission = load_mission(args.mission, skill_registry(args))
    robots = (", ".join(f"{n} {m.robot}" for n, m in mission.fleet.items()) if mission.fleet
              else mission.robot)
    print(f"mission '{mission.name}' (robot{'s' if mission.fleet else ''} {robots}, scene "
          f"{mission.scene}, seed {mission.seed}, time limit {mission.time_limit:g} s)")
    print(tree_text(mission.root))
    for exp in mission.expectations:
        print(f"expect: {exp.describe()}")
    if args.dot:
        Path(args.dot).write_text(py_trees.display.dot_tree(mission.root).to_string())
        print(f"wrote {args.dot} (Graphviz DOT; --png draws a picture with no Graphviz)")
    if args.png:
        print(f"wrote {tree_png(mission.root, args.png)}")
    if args.svg:
        print(f"wrote {tree_svg(mission.root, args.svg)}")
    return EXIT_OK


def cmd_skills(args: argparse.Namespace) -> int:
    registry = skill_registry(args)
    if args.json:
        print_json([{"name": n, "doc": k.DOC, "origin": registry.origin[n],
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


def cmd_do(args: argparse.Namespace) -> int:
    from flexbt.language.mission import save_mission, tree_spec
    from flexbt.language.session import CommandSession

    if not args.text and not args.audio:
        raise FlexbtError('give a command in quotes (flexbt do "pick up the red cup") or '
                          "--audio FILE.wav")
    session = CommandSession(args.robot, args.scene, args.seed, skill_registry(args))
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
            print_json({"text": text, "transcript": transcript, "error": parse.error,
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
        if not args.json:
            err_console.print(f"saved {args.save} (run it with: flexbt run {args.save})",
                              highlight=False, markup=False)
    if parse.stop or not parse.steps:
        if args.json:
            print_json({"text": text, "transcript": transcript, "steps": [], "stop": True})
        else:
            print("nothing is running: nothing to stop" if parse.stop else
                  "nothing to do: it is so already")
        return EXIT_OK
    mission = session.build(parse)  # checked before anything moves
    if args.dry_run:
        if args.json:
            print_json({"text": text, "transcript": transcript, "steps": steps,
                         "tree": tree_spec(parse.steps)})
        else:
            print(tree_text(mission.root))
        return EXIT_OK
    recorder = make_recorder(args, "command")
    executive = session.start(parse)
    with LiveView(executive, console, enabled=not args.json):
        result = run_mission(executive, recorder, text, steps)
    report_run(mission.name, result, recorder, args.json, {"text": text, "steps": steps,
                                                            "transcript": transcript})
    session.close()
    return exit_code(result)


def cmd_shell(args: argparse.Namespace) -> int:

    from flexbt.language.fleet_session import DEFAULT_FLEET_SCENE, FleetSession
    from flexbt.language.session import CommandSession
    from flexbt.scene.spec import DEFAULT_SCENE
    from flexbt.shell import Shell

    fleet = None
    if args.robots:
        scene = DEFAULT_FLEET_SCENE if args.scene == DEFAULT_SCENE else args.scene
        fleet = FleetSession(args.robots, scene, args.seed, skill_registry(args),
                             robot=args.robot)
        session = None
    else:
        session = CommandSession(args.robot, args.scene, args.seed, skill_registry(args))
    record_dir = None if args.no_record else str(recordings_dir(args.record_dir))
    live = _live(args, (fleet or session).world, False)  # the shell records each robot alone
    try:
        return Shell(session, console, record_dir, live, fleet).loop()
    finally:
        (fleet or session).close()
        if live is not None:
            live.close()


def _live(args: argparse.Namespace, world, fleet: bool):
    """The --live stream, announced (None without --live), with the channels a run on ``world``
    opens already made."""
    if args.live is None:
        return None
    from flexbt.record.live import LiveStream

    live = LiveStream(args.live, topics=live_topics(world, fleet))
    err_console.print(f"live view: {live.url} (in Foxglove: Open connection, Foxglove "
                      f"WebSocket, {live.url})", highlight=False, markup=False, soft_wrap=True)
    return live


def _viewer(executive):
    """MuJoCo's interactive viewer, synced every tick (where a display exists)."""
    import mujoco.viewer

    handle = mujoco.viewer.launch_passive(executive.world.model, executive.world.data)

    def sync(ex) -> None:
        if handle.is_running():
            handle.sync()

    return sync


def register(sub: argparse._SubParsersAction) -> None:
    """Add this group's commands to ``flexbt``'s subparsers."""
    p = sub.add_parser("run", help="run a .tree mission and check its expectations")
    p.add_argument("mission", help="the .tree file")
    p.add_argument("--seed", type=seed, default=None, help="override the mission's seed")
    p.add_argument("--rate", type=positive_float, default=50.0,
                   help="tick rate, Hz of simulated time (default: 50)")
    p.add_argument("--realtime", action="store_true", help="pace to the wall clock")
    p.add_argument("--viewer", action="store_true",
                   help="open MuJoCo's viewer (needs a display; implies --realtime)")
    p.add_argument("--video", metavar="OUT.mp4", help="also film the run (the overview camera, "
                   "30 fps, 640x480, H.264), from its recording")
    add_live_arg(p, "(implies --realtime)")
    add_skills_arg(p)
    add_record_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("show", help="print a mission's tree without running it")
    p.add_argument("mission", help="the .tree file")
    p.add_argument("--dot", help="also write the tree as Graphviz DOT")
    p.add_argument("--png", metavar="FILE.png", help="also draw the tree as a PNG (no Graphviz "
                   "needed)")
    p.add_argument("--svg", metavar="FILE.svg", help="also draw the tree as an SVG")
    add_skills_arg(p)
    p.set_defaults(func=cmd_show)

    p = sub.add_parser("skills", help="list the skills and their parameters")
    add_skills_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_skills)

    p = sub.add_parser("shell", help="an interactive session: type commands, see trees run")
    add_world_args(p)
    add_skills_arg(p)
    p.add_argument("--record-dir", metavar="DIR", help="where each command's recording goes "
                   "(default: recordings/, or $FLEXBT_RECORDINGS)")
    p.add_argument("--no-record", action="store_true", help="start with recording off")
    p.add_argument("--robots", type=positive_int, metavar="N", help="a fleet of N robots (in "
                   "the fleet_cell scene unless --scene names another with parking spots)")
    add_live_arg(p)
    p.set_defaults(func=cmd_shell)

    p = sub.add_parser("do", help="run one command in English or Chinese (typed or spoken)")
    p.add_argument("text", nargs="?", default="", help='the command, e.g. "pick up the red cup '
                   'and put it on the tray" or "把红色杯子放到托盘上"')
    p.add_argument("--audio", metavar="FILE.wav", help="a spoken command (16 kHz mono WAV, "
                   "English)")
    p.add_argument("--dry-run", action="store_true", help="parse and print the tree; move nothing")
    p.add_argument("--save", metavar="FILE.tree", help="also save the command as a mission file")
    add_world_args(p)
    add_skills_arg(p)
    add_record_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_do)

