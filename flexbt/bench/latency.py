"""``flexbt bench latency``: from Enter to the first change of any actuator command.

For each standard command, on a live session (the shell's situation: the world and its planners
already up): parse, build and check the tree, set it up, tick; the clock stops at the first
simulation step whose actuator commands differ from before the command.
"""

from __future__ import annotations

import time

import numpy as np

from flexbt.language.session import CommandSession
from flexbt.testing.campaign import percentile

COMMANDS = ("go to station b", "pick up the red cup", "put the blue cup on the tray",
            "find the green box", "inspect the yellow box", "bring me the orange cylinder",
            "去工位A", "把红色杯子放到托盘上")


def measure(session: CommandSession, text: str, max_steps: int = 5000) -> float:
    world = session.world
    world.step(10)  # settle after the reset
    before = world.data.ctrl.copy()
    start = time.perf_counter()
    parse = session.parse(text)
    if not parse.ok:
        raise ValueError(f"'{text}': {parse.error or parse.question.text}")
    executive = session.start(parse)
    for _ in range(max_steps):
        executive.tree.tick()
        for _ in range(executive.steps_per_tick):
            world.step(1)
            if np.any(world.data.ctrl != before):
                latency = (time.perf_counter() - start) * 1000
                executive.tree.interrupt()
                return latency
    raise RuntimeError(f"'{text}': no actuator command changed")


def bench_latency(repeats: int = 3, seed: int = 0) -> dict[str, object]:
    session = CommandSession(seed=seed)
    measure(session, COMMANDS[0])  # warm-up: first plans load caches
    samples: dict[str, list[float]] = {c: [] for c in COMMANDS}
    for _ in range(repeats):
        for text in COMMANDS:
            session.reset(seed)
            samples[text].append(measure(session, text))
    session.close()
    flat = [v for vs in samples.values() for v in vs]
    return {"latency_ms_median": percentile(flat, 0.5), "latency_ms_p95": percentile(flat, 0.95),
            "commands": {c: percentile(v, 0.5) for c, v in samples.items()},
            "samples": len(flat)}
