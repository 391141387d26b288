"""Running a mission from a command line or the shell: the recorder attached and finished
whatever happens, SIGTERM handled like Ctrl-C, the live view, and the exit code."""

from __future__ import annotations

import signal
import time
from typing import Any

import py_trees
from rich.console import Console

# a node's status as the live view, replay and the shell draw it
STATUS_MARKS = {"SUCCESS": "[green]✔[/]", "FAILURE": "[red]✘[/]", "RUNNING": "[yellow]…[/]",
                "INVALID": "[dim]·[/]"}
EXIT_OK, EXIT_FAILED, EXIT_INTERRUPTED, EXIT_TERMINATED = 0, 1, 130, 143


class Terminated(KeyboardInterrupt):
    """SIGTERM: halts the tree like Ctrl-C, so the recording is finished."""


_TERMINATED: list[bool] = []


def _on_sigterm(signum: int, frame: Any) -> None:
    _TERMINATED.append(True)
    raise Terminated()


def run_mission(executive: Any, recorder: Any, command: str = "",
                steps: list[dict[str, Any]] | None = None,
                prelude: list[dict[str, Any]] | None = None) -> Any:
    """Run with the recorder attached; the file is finished whatever happens."""
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        if recorder is not None:
            recorder.start(executive, command, steps, prelude)
        result = executive.run()
    except BaseException as exc:
        if recorder is not None:
            recorder.finish(error=f"{type(exc).__name__}: {exc}")
        raise
    finally:
        signal.signal(signal.SIGTERM, previous)
    if recorder is not None:
        recorder.finish(result)
    return result


def exit_code(result: Any) -> int:
    """0 success, 1 failed, 130 Ctrl-C, 143 SIGTERM."""
    if result.interrupted:
        return EXIT_TERMINATED if _TERMINATED else EXIT_INTERRUPTED
    return EXIT_OK if result.ok else EXIT_FAILED


class LiveView:
    """The tree with statuses, the running skill and its feedback, simulated time and real-time
    factor, redrawn every 10 ticks while a command runs (a terminal only).

    A context manager around the run: the display ends on every exit path (a halt with Ctrl-C
    included, which never brings the root out of RUNNING), so the prompt comes back and nothing is
    drawn again after the report."""

    def __init__(self, executive: Any, console: Console, enabled: bool = True) -> None:
        from rich.live import Live

        self.executive = executive
        self.enabled = enabled and console.is_terminal
        self._live = Live(console=console, refresh_per_second=8, transient=False)
        self._start_wall = 0.0
        self._start_sim = 0.0
        self._started = False

    def __enter__(self) -> LiveView:
        if self.enabled:
            self._start_wall = time.perf_counter()
            self._start_sim = self.executive.world.time
            self.executive.observers.append(self)
        return self

    def __exit__(self, *exc: object) -> None:
        if self in self.executive.observers:
            self.executive.observers.remove(self)
        if self._started:  # the last frame stays: where the tree was when it ended or halted
            self._live.stop()
            self._started = False

    def __call__(self, ex: Any) -> None:
        if not self._started:
            self._live.start()
            self._started = True
        running = bool(ex.running) if hasattr(ex, "running") else \
            ex.tree.root.status == py_trees.common.Status.RUNNING  # a fleet: any robot's tree
        if ex.ticks % 10 == 0 or not running:
            self._live.update(self._render())

    def _render(self):
        from rich.tree import Tree

        def add(branch: Tree, node: py_trees.behaviour.Behaviour) -> None:
            fb = f" [dim]{node.feedback_message}[/]" if node.feedback_message else ""
            sub = branch.add(f"{STATUS_MARKS[node.status.name]} {node.name}{fb}",
                             highlight=False)
            for child in node.children:
                add(sub, child)

        ex = self.executive
        sim = ex.world.time - self._start_sim    # this command's, not the session's
        wall = time.perf_counter() - self._start_wall
        root = Tree(f"[bold]{ex.mission.name}[/]  t={sim:.1f} s  "
                    f"real-time factor {sim / max(wall, 1e-9):.1f}")
        add(root, ex.tree.root)
        return root
