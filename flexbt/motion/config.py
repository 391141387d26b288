"""MotionConfig: every motion option, read from a YAML file and checked.

Each section maps onto one options dataclass (``planner`` -> :class:`PlannerOptions`, ...); keys are
the dataclass fields, and a wrong key or type names the file, the line and the valid keys.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, FlexbtError
from flexbt.motion.executor import ExecutionOptions
from flexbt.motion.ik import IKOptions
from flexbt.motion.navigation import NavigationOptions
from flexbt.motion.placement import PlacementOptions
from flexbt.motion.plan_cache import PlanCacheOptions
from flexbt.motion.planner import PlannerOptions
from flexbt.motion.trajectory import TrajectoryOptions


@dataclass(frozen=True)
class MotionConfig:
    """A robot's motion options, one per layer (IK, planner, trajectory, execution, navigation,
    placement, the plan cache)."""

    planner: PlannerOptions = field(default_factory=PlannerOptions)
    ik: IKOptions = field(default_factory=IKOptions)
    trajectory: TrajectoryOptions = field(default_factory=TrajectoryOptions)
    execution: ExecutionOptions = field(default_factory=ExecutionOptions)
    navigation: NavigationOptions = field(default_factory=NavigationOptions)
    placement: PlacementOptions = field(default_factory=PlacementOptions)
    plan_cache: PlanCacheOptions = field(default_factory=PlanCacheOptions)
    source: str = ""


_SECTIONS: dict[str, type] = {
    "planner": PlannerOptions, "ik": IKOptions, "trajectory": TrajectoryOptions,
    "execution": ExecutionOptions, "navigation": NavigationOptions, "placement": PlacementOptions,
    "plan_cache": PlanCacheOptions,
}


def _read(cls: type, sec: Section) -> Any:
    fields = {f.name: f for f in dataclasses.fields(cls)}
    sec.check_keys(fields)
    defaults = cls()
    values = {}
    for key in sec.data:
        default = getattr(defaults, key)
        if isinstance(default, bool):
            values[key] = sec.bool(key)
        elif isinstance(default, int):
            values[key] = sec.int(key)
        elif isinstance(default, float):
            values[key] = sec.number(key)
        elif isinstance(default, str):
            values[key] = sec.str(key)
        elif isinstance(default, tuple):
            values[key] = sec.numbers(key, len(default) if key == "bounds" else None)
        else:
            raise ConfigError(f"{sec._pos(None, key)}{sec.what}.{key}: not settable from YAML")
    try:
        return cls(**values)
    except FlexbtError as exc:
        raise ConfigError(f"{sec._pos()}{sec.what}: {exc}") from None


def load_motion_config(path: str | Path | None) -> MotionConfig:
    """Defaults when ``path`` is None."""
    if path is None:
        return MotionConfig()
    data = yamlio.load(path)
    top = Section(data, "motion", str(path))
    top.check_keys(_SECTIONS)
    parts = {name: _read(cls, Section(top.mapping(name), name, str(path)))
             for name, cls in _SECTIONS.items() if top.has(name)}
    return MotionConfig(**parts, source=str(path))
