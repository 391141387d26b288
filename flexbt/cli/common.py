"""What every ``flexbt`` command shares: the consoles, exit codes, common arguments, the skill
registry and recorder from arguments, and the run report."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from rich.console import Console

from flexbt.cli.arguments import port, seed
from flexbt.errors import FlexbtError
from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import DEFAULT_SCENE

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2

def _console(stderr: bool = False) -> Console:
    """A terminal's console as Rich makes it; piped (a CI log, a file), lines are not wrapped
    at 80 columns, so that sentences and the commands printed in them can be copied whole."""
    made = Console(stderr=stderr)
    if made.is_terminal or os.environ.get("COLUMNS"):
        return made
    return Console(stderr=stderr, width=WIDE, soft_wrap=True)


WIDE = 240  # columns of a console that is not a terminal (tables stay as wide as they need)
console = _console()
err_console = _console(stderr=True)


def add_world_args(p: argparse.ArgumentParser, camera: bool = False) -> None:
    p.add_argument("--robot", default=DEFAULT_ROBOT,
                   help=f"built-in robot name or a robot config YAML (default: {DEFAULT_ROBOT})")
    p.add_argument("--scene", default=DEFAULT_SCENE, help="built-in scene name or a scene YAML "
                   f"(default: {DEFAULT_SCENE})")
    p.add_argument("--seed", type=seed, default=0, help="seed for object spawn poses (default: 0)")
    if camera:
        p.add_argument("--camera", default="overview",
                       help="camera: a robot camera (head, wrist) or a scene camera (default: "
                       "overview)")


def add_record_args(p: argparse.ArgumentParser) -> None:
    group = p.add_mutually_exclusive_group()
    group.add_argument("--record", metavar="PATH", help="record to this MCAP file (default: "
                       "recordings/<mission>-<time>.mcap, or under $FLEXBT_RECORDINGS)")
    group.add_argument("--no-record", action="store_true", help="do not record")


def add_live_arg(p: argparse.ArgumentParser, note: str = "") -> None:
    p.add_argument("--live", nargs="?", const=8765, type=port, metavar="PORT",
                   help="stream the run to Foxglove over WebSocket on 127.0.0.1:PORT (default "
                   f"port 8765; 0 picks a free one) {note}".rstrip())


def add_skills_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--skills", action="append", metavar="DIR", help="a folder of your own skills")


def print_json(obj: object) -> None:
    print(json.dumps(obj, indent=2, sort_keys=False))


def skill_registry(args: argparse.Namespace):
    from flexbt.trees.registry import SkillRegistry

    return SkillRegistry.default(tuple(Path(d) for d in (args.skills or [])))


def recordings_dir(given: str | None = None) -> Path:
    """Where recordings go: the folder given, else ``$FLEXBT_RECORDINGS``, else recordings/."""
    return Path(given or os.environ.get("FLEXBT_RECORDINGS", "recordings"))


def make_recorder(args: argparse.Namespace, name: str, fleet: bool = False):
    """The run's recorder: --record PATH, --no-record, or recordings/<name>-<time>.mcap; a
    fleet's (``fleet``) writes each robot under its name."""
    from flexbt.record.fleet_recorder import FleetRecorder
    from flexbt.record.recorder import Recorder, default_path

    if getattr(args, "no_record", False):
        return None
    path = Path(args.record) if args.record else default_path(
        name, str(recordings_dir()))
    if path.suffix != ".mcap":
        raise FlexbtError(f"--record {path}: a recording is an MCAP file; give a name ending "
                          f"in .mcap")
    return FleetRecorder(path) if fleet else Recorder(path)


def report_run(name: str, result, recorder, as_json: bool, extra: dict | None = None) -> None:
    if as_json:
        out = result.to_json()
        out["recording"] = None if recorder is None else str(recorder.path)
        out.update(extra or {})
        print_json(out)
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


def line_reader(prompt: str):
    if sys.stdin.isatty():
        from prompt_toolkit import PromptSession

        session = PromptSession()
        return lambda: session.prompt(prompt)
    return lambda: input()

