"""One trial: a mission at one seed, recorded; the recording is kept when it fails."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # the executive (and MuJoCo) load in the worker, not at import
    from flexbt.trees.executive import RunResult


@dataclass(frozen=True)
class Trial:
    """A mission at one seed, as a campaign hands it to a worker."""

    mission: str          # path of the .tree file
    seed: int
    record_dir: str = ""  # "" : no recording
    keep_all: bool = False
    skills: tuple[str, ...] = ()


@dataclass
class TrialResult:
    """A trial's outcome: the executive's :class:`RunResult` (None when the mission did not
    load or run), with what the campaign adds (failure class, recording, error)."""

    mission: str
    name: str
    seed: int
    run: RunResult | None = None
    wall_time_s: float = 0.0   # the run's, or until the error
    failure_class: str = ""
    recording: str = ""
    error: str = ""
    picture: str = ""          # a PNG of the moment it failed, next to its recording

    @property
    def ok(self) -> bool:
        return self.run is not None and self.run.ok

    @property
    def status(self) -> str:
        """success, failure, or error (it did not run)."""
        if self.run is None:
            return "error"
        return "success" if self.run.ok else "failure"

    @property
    def sim_time_s(self) -> float:
        return self.run.sim_time_s if self.run is not None else 0.0

    @property
    def failures(self) -> list[dict[str, Any]]:
        return self.run.failures if self.run is not None else []

    @property
    def expectations(self) -> list[dict[str, Any]]:
        return self.run.expectations if self.run is not None else []

    @property
    def reason(self) -> str:
        """Why it failed (the run's reason, or the error)."""
        return self.run.reason if self.run is not None else self.error

    def to_json(self) -> dict[str, Any]:
        return {"mission": self.mission, "name": self.name, "seed": self.seed, "ok": self.ok,
                "status": self.status, "sim_time_s": self.sim_time_s,
                "wall_time_s": self.wall_time_s, "failures": self.failures,
                "expectations": self.expectations, "failure_class": self.failure_class,
                "recording": self.recording, "error": self.error, "reason": self.reason,
                "picture": self.picture}


def run_trial(trial: Trial) -> TrialResult:
    """Run one trial in this process (a worker's job); never raises for a failed mission."""
    from flexbt.errors import FlexbtError
    from flexbt.record.fleet_recorder import FleetRecorder
    from flexbt.record.recorder import Recorder
    from flexbt.testing.classify import classify
    from flexbt.trees.fleet_executive import executive_for
    from flexbt.trees.loader import load_mission
    from flexbt.trees.registry import SkillRegistry

    start = time.perf_counter()
    name = Path(trial.mission).stem
    try:
        mission = load_mission(trial.mission, SkillRegistry.default(
            tuple(Path(d) for d in trial.skills)))
    except FlexbtError as exc:
        return TrialResult(trial.mission, name, trial.seed, None, time.perf_counter() - start,
                           error=str(exc), failure_class="bad input")
    executive = executive_for(mission, seed=trial.seed)
    recorder = None
    if trial.record_dir:
        path = Path(trial.record_dir) / f"{mission.name}-seed{trial.seed}.mcap"
        recorder = (FleetRecorder if mission.fleet else Recorder)(
            path, command_line=["flexbt", "test", trial.mission, "--seeds", str(trial.seed)])
        recorder.start(executive)
    result = None
    try:
        result = executive.run()
    finally:
        if recorder is not None:
            recorder.finish(result)
        executive.world.close()
    out = TrialResult(trial.mission, mission.name, trial.seed, result, result.wall_time_s)
    if recorder is not None:
        if result.ok and not trial.keep_all:
            recorder.path.unlink(missing_ok=True)
        else:
            out.recording = str(recorder.path)
    if not result.ok:
        out.failure_class = classify(_recorded_failures(out) or result.failures,
                                     result.expectations)
        if out.recording and not result.interrupted:
            out.picture = _picture_of_failure(out)
    return out


def _picture_of_failure(result: TrialResult) -> str:
    """A PNG of the moment it failed (the first failure's tick, else the end), next to its
    recording; '' where it cannot be made (the reason is in the recording)."""
    from flexbt.errors import FlexbtError
    from flexbt.record import replay
    from flexbt.record.recording import Recording
    from flexbt.record.snapshot import snapshot

    rec = Recording.open(result.recording)
    if not rec.ticks:
        return ""
    when = min((float(f["time"]) for f in result.failures), default=rec.ticks[-1]["time"])
    path = Path(result.recording).with_suffix(".png")
    try:
        snapshot(rec, path, replay.tick_index(rec, time=min(when, rec.ticks[-1]["time"])))
    except FlexbtError:
        return ""
    return str(path)


def _recorded_failures(result: TrialResult) -> list[dict[str, Any]]:
    """The reasons as the recording holds them (what a person will open later)."""
    if not result.recording:
        return []
    from flexbt.record import replay
    from flexbt.record.recording import Recording

    return replay.failures(Recording.open(result.recording))
