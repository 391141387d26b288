"""``flexbt shell``: a live session on one world, one command after another.

Typed commands (English or Chinese) become trees that are shown and then run; the world keeps its
state between commands. Meta-commands start with ':'. Ctrl-C halts a running mission and comes
back to the prompt; Ctrl-D leaves.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rich.console import Console

from flexbt.errors import FlexbtError
from flexbt.language.mission import save_mission
from flexbt.language.parse import Parse
from flexbt.language.session import CommandSession
from flexbt.paths import state_path
from flexbt.running import LiveView, run_mission
from flexbt.trees.view import LEGEND, tree_text

META = {":help": "this help", ":tree": "the last command's tree", ":objects": "the world model",
        ":locations": "the scene's locations", ":robots": "a fleet's robots and their state",
        ":orders [ID]": "the work orders in the cell's queue (flexbt serve's)",
        ":save FILE.tree": "the commands since the last reset, as a mission",
        ":reset [seed]": "a fresh world", ":record on|off": "record each command (MCAP)",
        ":listen FILE.wav": "a spoken command (English)", ":quit": "leave (or Ctrl-D)"}


def history_path() -> Path:
    return state_path("history")


class Shell:
    """The interactive session: prompt, completion, questions, live trees and meta-commands."""
    def __init__(self, session: CommandSession, console: Console | None = None,
                 record_dir: str | None = None, live: Any = None, fleet: Any = None) -> None:
        """``live``: a LiveStream that each command streams to (a live Foxglove view);
        ``fleet``: a FleetSession, whose robots the commands go to (``session`` is then the
        robot the last command went to)."""
        self.fleet = fleet
        self.session = session if fleet is None else next(iter(fleet.robots.values()))
        self.live = live
        self.console = console or Console()
        self.record = record_dir is not None
        self.record_dir = record_dir or os.environ.get("FLEXBT_RECORDINGS", "recordings")
        self.pending: Parse | None = None   # a command waiting for an answer to its question
        self.last_result = None
        self.done = False

    # --- input -----------------------------------------------------------------------------------
    def completions(self) -> list[str]:
        return sorted(set(self.session.lexicon.words()) | {m.split()[0] for m in META})

    def handle(self, line: str, ask: Callable[[str], str] | None = None) -> None:
        """One line: a meta-command, an answer to a question, or a command."""
        line = line.strip()
        if not line:
            return
        if self.pending is not None and line.isdigit():
            question = self.pending.question
            self.pending = None
            try:
                line = question.answer(int(line))
            except ValueError as exc:
                self.console.print(f"[red]{exc}[/]")
                return
        elif self.pending is not None:
            self.pending = None  # a new command instead of an answer
        if line.startswith(":"):
            self.meta(line)
            return
        self.command(line)

    def meta(self, line: str) -> None:
        word, _, rest = line.partition(" ")
        rest = rest.strip()
        s = self.session
        if word in (":quit", ":q", ":exit"):
            self.done = True
        elif word == ":help":
            for k, v in META.items():
                self.console.print(f"  [bold]{k}[/]  {v}", highlight=False)
            self.console.print("  anything else is a command, e.g. 'pick up the red cup and put "
                               "it on the tray' or '把蓝色杯子放到A料箱'", highlight=False)
            self.console.print(f"  trees: {LEGEND.removeprefix('legend: ')}", highlight=False,
                               markup=False)
        elif word == ":tree":
            if s.last_mission is None:
                self.console.print("no command has run yet")
            else:
                self.console.print(tree_text(s.last_mission.root, statuses=True),
                                   highlight=False, markup=False)
        elif word == ":objects":
            self.objects()
        elif word == ":robots":
            if self.fleet is None:
                self.console.print(f"one robot: {s.robot_name} (a fleet: flexbt shell --robots N)")
            else:
                self.robots()
        elif word == ":orders":
            self.orders(rest)
        elif word == ":locations":
            for name, loc in s.world.scene.locations.items():
                zh = "、".join(s.lexicon.chinese("location", name)[:3])
                here = " <- robot" if name == s.at else ""
                self.console.print(f"  {name} ({loc.kind}){here}{'  ' + zh if zh else ''}",
                                   highlight=False)
            tools = s.world.scene.tools
            for tool in (tools.names if tools else ()):
                zh = "、".join(s.lexicon.chinese("tool", tool)[:3])
                self.console.print(f"  tool {tool}{'  ' + zh if zh else ''}", highlight=False)
        elif word == ":save":
            if not rest:
                self.console.print("[red]:save needs a file name ending in .tree[/]")
            elif not s.completed():
                self.console.print("[red]nothing to save: no command has run to its end since "
                                   "the reset[/]")
            else:
                path = save_mission(rest, s.session_text())
                left = len(s.history) - s.completed()
                note = f"; {left} that did not complete left out, named in it" if left else ""
                self.console.print(f"saved {path}: {s.completed()} command(s){note} (run it "
                                   f"with: flexbt run {path})", highlight=False)
        elif word == ":reset":
            try:
                seed = int(rest) if rest else None
            except ValueError:
                self.console.print(f"[red]:reset takes a seed (a number), not '{rest}'[/]")
                return
            s.reset(seed)
            self.console.print(f"world reset (seed {s.seed})")
        elif word == ":record":
            if rest not in ("on", "off"):
                self.console.print(f"recording is {'on' if self.record else 'off'}; "
                                   f":record on|off")
            else:
                self.record = rest == "on"
                self.console.print(f"recording {rest}" + (f" (into {self.record_dir})"
                                                          if self.record else ""))
        elif word == ":listen":
            self.listen(rest)
        else:
            self.console.print(f"[red]unknown meta-command '{word}'; meta-commands are: "
                               f"{', '.join(m.split()[0] for m in META)}[/]", highlight=False)

    def objects(self) -> None:
        s = self.session
        wm = s.context.perception.world_model if s.context.perception else None
        if wm is None or not wm.objects:
            self.console.print("the robot has not seen anything yet (objects it knows of: "
                               f"{', '.join(s.view().object_names())})", highlight=False)
        for e in (wm.objects.values() if wm else []):
            held = " (held)" if s.context.held == e.name else ""
            self.console.print(f"  {e.name}: {e.colour} {e.cls} at ({e.position[0]:.2f}, "
                               f"{e.position[1]:.2f}, {e.position[2]:.2f}) on "
                               f"{s.view().where(e.name) or '-'}, seen {e.seen}x, t={e.time:.1f} s"
                               f"{held}", highlight=False)

    def listen(self, path: str) -> None:
        from flexbt.language.voice import transcribe

        if not path:
            self.console.print("[red]:listen needs a WAV file[/]")
            return
        try:
            text = transcribe(path, self.session.lexicon)
        except FlexbtError as exc:
            self.console.print(f"[red]{exc}[/]", highlight=False)
            return
        self.console.print(f"heard: [bold]{text}[/]", highlight=False)
        self.command(text)

    # --- commands --------------------------------------------------------------------------------
    def _addressed(self, text: str) -> str | None:
        """In a fleet: the robot the command is for becomes the session; the command without
        its address (None: the address is wrong, said why)."""
        try:
            name, text = self.fleet.address(text)
        except FlexbtError as exc:
            self.console.print(f"[red]{exc}[/]; nothing ran", highlight=False)
            return None
        if name is None:
            first = self.session.parse(text)
            if first.error or first.question is not None or not first.steps:
                return text  # the current robot's session says what is wrong
            name = self.fleet.best_for(first)
        self.session = self.fleet.robots[name]
        self.console.print(f"-> {name}", highlight=False)
        return text

    def orders(self, oid: str) -> None:
        """``:orders [ID]``: the orders of the queue that ``flexbt serve`` keeps (read only)."""
        from flexbt.orders.queue import OrderQueue
        from flexbt.orders.report import order_line

        path = Path(os.environ.get("FLEXBT_ORDERS_DB") or state_path("orders.db"))
        if not path.is_file():
            self.console.print(f"no order queue at {path}: flexbt serve keeps one there (or "
                               "set FLEXBT_ORDERS_DB to another's --db)", highlight=False)
            return
        queue = OrderQueue(path)
        try:
            orders = [queue.order(oid)] if oid else queue.orders()
        finally:
            queue.close()
        if oid and orders[0] is None:
            self.console.print(f"[red]no order '{oid}' in {path}[/]", highlight=False)
            return
        if not orders:
            self.console.print(f"no orders in {path}", highlight=False)
        for order in orders:
            self.console.print(f"  {order_line(order)}", highlight=False, markup=False)

    def robots(self) -> None:
        """``:robots``: each robot's place, load, tool, state, resources and last command."""
        coord = self.fleet.coordinator
        for name, rs in self.fleet.robots.items():
            x, y, _ = rs.handle.base_pose()
            held = ", ".join(coord.resources.held_by(name)) or "-"
            last = rs.history[-1] if rs.history else None
            ran = f"{last.outcome}: {last.text}" if last else "no command yet"
            mark = " <-" if rs is self.session else ""
            self.console.print(f"  {name}{mark}: at {rs.at or f'({x:.2f}, {y:.2f})'}, holding "
                               f"{rs.context.held or 'nothing'}, tool {rs.context.tool or '-'}, "
                               f"{coord.state_of(name)}, resources {held}; {ran}",
                               highlight=False)

    def command(self, text: str) -> None:
        if self.fleet is not None:
            addressed = self._addressed(text)
            if addressed is None:
                return
            text = addressed
        s = self.session
        parse = s.parse(text)
        if parse.question is not None:
            self.pending = parse
            self.console.print(f"[yellow]{parse.question.text}[/] (answer with a number)",
                               highlight=False)
            return
        if parse.error:
            if parse.pointer:
                self.console.print(parse.pointer, highlight=False, markup=False)
            self.console.print(f"[red]{parse.error}[/]; nothing ran", highlight=False)
            return
        if parse.stop:
            self.console.print("stopped: nothing is running")
            return
        if not parse.steps:
            self.console.print("nothing to do: it is so already")
            return
        try:
            executive = s.start(parse)
        except FlexbtError as exc:
            self.console.print(f"[red]{exc}[/]", highlight=False)
            return
        self.console.print(tree_text(executive.tree.root, legend=False), highlight=False,
                           markup=False)
        recorder = None
        if self.record or self.live is not None:
            from flexbt.record.recorder import Recorder, default_path

            path = default_path("shell", self.record_dir) if self.record else None
            recorder = Recorder(path, live=self.live)
        with LiveView(executive, self.console):
            result = run_mission(executive, recorder, parse.text,
                                 [st.to_json() for st in parse.steps], s.prelude())
        s.finish(parse, result)
        self.last_result = result
        colour = "green" if result.ok else "red"
        self.console.print(f"[{colour}]{'done' if result.ok else 'failed'}[/] in "
                           f"{result.sim_time_s:.1f} s simulated ({result.wall_time_s:.1f} s)",
                           highlight=False)
        for f in result.failures:
            self.console.print(f"  [red]{f['node']}[/]: {f['reason']}", highlight=False)
        if recorder is not None and recorder.path is not None:
            self.console.print(f"  recording: {recorder.path}", highlight=False)

    # --- loop ------------------------------------------------------------------------------------
    def loop(self) -> int:
        if self.fleet is not None:
            self.console.print(f"flexbt shell: robots {', '.join(self.fleet.robots)} in scene "
                               f"{self.fleet.scene_name} (seed {self.fleet.seed}); address "
                               "one ('r2: go to the tray', '二号机器人...') or let the nearest "
                               "take it. :robots for their state, :help for help, Ctrl-D to "
                               "leave.",
                               highlight=False)
        else:
            self.console.print(f"flexbt shell: robot {self.session.robot_name} in scene "
                               f"{self.session.scene_name} (seed {self.session.seed}). :help for "
                               f"help, Ctrl-D to leave.")
        read = self._reader()
        while not self.done:
            try:
                line = read()
            except EOFError:
                break
            except KeyboardInterrupt:
                continue  # at the prompt: a fresh line
            self.handle(line)
        return 0

    def _reader(self) -> Callable[[], str]:
        import sys

        if not sys.stdin.isatty():
            return input
        from prompt_toolkit import PromptSession
        from prompt_toolkit.history import FileHistory

        from flexbt.language.completer import CommandCompleter

        path = history_path()
        path.parent.mkdir(parents=True, exist_ok=True)
        prompt = PromptSession(history=FileHistory(str(path)),
                               completer=CommandCompleter(self.session.lexicon,
                                                          [m.split()[0] for m in META]))
        return lambda: prompt.prompt("flexbt> ")
