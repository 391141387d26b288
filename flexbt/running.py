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
                steps: list[dict[str, Any]] | None = None) -> Any:
    """Run with the recorder attached; the file is finished whatever happens."""
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        if recorder is not None:
            recorder.start(executive, command, steps)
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


def live_view(executive: Any, console: Console):
    """An executive observer: the tree with statuses, the running skill and its feedback,
    simulated time and real-time factor, refreshed every 10 ticks (a terminal only)."""
    from rich.live import Live
    from rich.tree import Tree

    live = Live(console=console, refresh_per_second=8, transient=False)
    start = time.perf_counter()
    running = py_trees.common.Status.RUNNING

    def render(ex: Any) -> Tree:
        def add(branch: Tree, node: py_trees.behaviour.Behaviour) -> None:
            fb = f" [dim]{node.feedback_message}[/]" if node.feedback_message else ""
            sub = branch.add(f"{STATUS_MARKS[node.status.name]} {node.name}{fb}",
                             highlight=False)
            for child in node.children:
                add(sub, child)

        wall = time.perf_counter() - start
        root = Tree(f"[bold]{ex.mission.name}[/]  t={ex.world.time:.1f} s  "
                    f"real-time factor {ex.world.time / max(wall, 1e-9):.1f}")
        add(root, ex.tree.root)
        return root

    def show(ex: Any) -> None:
        if ex.ticks == 1:
            live.start()
        if ex.ticks % 10 == 0 or ex.tree.root.status != running:
            live.update(render(ex))
        if ex.tree.root.status != running:
            live.stop()

    return show
