"""One trial: a mission at one seed, recorded; the recording is kept when it fails."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class Trial:
    mission: str          # path of the .tree file
    seed: int
    record_dir: str = ""  # "" : no recording
    keep_all: bool = False
    skills: tuple[str, ...] = ()


@dataclass
class TrialResult:
    mission: str
    name: str
    seed: int
    ok: bool
    status: str
    sim_time_s: float
    wall_time_s: float
    failures: list[dict[str, Any]] = field(default_factory=list)
    expectations: list[dict[str, Any]] = field(default_factory=list)
    failure_class: str = ""
    recording: str = ""
    error: str = ""
    reason: str = ""           # why it failed (RunResult.reason, or the error)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def run_trial(trial: Trial) -> TrialResult:
    """Run one trial in this process (a worker's job); never raises for a failed mission."""
    from flexbt.errors import FlexbtError
    from flexbt.record.recorder import Recorder
    from flexbt.testing.classify import classify
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission
    from flexbt.trees.registry import SkillRegistry

    start = time.perf_counter()
    name = Path(trial.mission).stem
    try:
        mission = load_mission(trial.mission, SkillRegistry.default(
            tuple(Path(d) for d in trial.skills)))
    except FlexbtError as exc:
        return TrialResult(trial.mission, name, trial.seed, False, "error", 0.0,
                           time.perf_counter() - start, error=str(exc), failure_class="bad input",
                           reason=str(exc))
    executive = Executive(mission, seed=trial.seed)
    recorder = None
    if trial.record_dir:
        path = Path(trial.record_dir) / f"{mission.name}-seed{trial.seed}.mcap"
        recorder = Recorder(path, command_line=["flexbt", "test", trial.mission, "--seeds",
                                                str(trial.seed)])
        recorder.start(executive)
    result = None
    try:
        result = executive.run()
    finally:
        if recorder is not None:
            recorder.finish(result)
        executive.world.close()
    out = TrialResult(trial.mission, mission.name, trial.seed, result.ok,
                      "success" if result.ok else "failure", result.sim_time_s,
                      result.wall_time_s, result.failures, result.expectations,
                      reason=result.reason)
    if recorder is not None:
        if result.ok and not trial.keep_all:
            recorder.path.unlink(missing_ok=True)
        else:
            out.recording = str(recorder.path)
    if not result.ok:
        out.failure_class = classify(_recorded_failures(out) or result.failures,
                                     result.expectations)
    return out


def _recorded_failures(result: TrialResult) -> list[dict[str, Any]]:
    """The reasons as the recording holds them (what a person will open later)."""
    if not result.recording:
        return []
    from flexbt.record import replay
    from flexbt.record.recording import Recording

    return replay.failures(Recording.open(result.recording))
