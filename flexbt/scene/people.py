"""PersonSpec: a person who walks a path through the cell, stands, and reaches in.

A person is moved by the simulation, never by the robot's code: the path is a value, known before
the run, that :meth:`PersonSpec.poses` turns into where the person is at any time. People walk at
most at ISO 13855's 1.6 m/s; they turn on the spot at a waypoint, and while standing there may
reach with the right hand to a point (the arm swings up over ``REACH_TIME`` and back before they
walk on). A person who ``walks_in`` is outside the cell (far off the floor, out of every scanner's
range) until ``start`` and again once past the last waypoint: they come in and leave, as visitors
do; otherwise they stand at the first waypoint until ``start`` and stay at the last.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from flexbt.config import Section
from flexbt.errors import ConfigError

HUMAN_SPEED = 1.6     # m/s, ISO 13855's walking speed: the fastest a person here moves
REACH_TIME = 0.6      # s to swing the arm up to a reach point (and as long back down)
SHOULDER = (0.0, -0.2, 1.42)  # right shoulder in the person's frame (x forward, m)
ARM_LENGTH = 0.68     # shoulder to fingertips (m)
OUTSIDE = (100.0, 100.0)  # where a person who has left the cell is: beyond any scanner's range


@dataclass(frozen=True)
class Waypoint:
    """A point of a person's path: where they go, how long they stand, what they reach for."""

    xy: tuple[float, float]
    dwell: float = 0.0                                # s standing here
    reach: tuple[float, float, float] | None = None   # a point the hand goes to while standing
    face: tuple[float, float] | None = None           # a point they face while standing

    def __post_init__(self) -> None:
        if self.dwell < 0:
            raise ConfigError(f"a waypoint's dwell must be >= 0 s, got {self.dwell}")
        if self.reach is not None and self.dwell < 2 * REACH_TIME:
            raise ConfigError(f"reaching needs a dwell of at least {2 * REACH_TIME:g} s "
                              f"(the arm goes up and down), got {self.dwell:g}")


@dataclass(frozen=True)
class PersonSpec:
    """One person: a name, a path, a walking speed and when they set off."""

    name: str
    path: tuple[Waypoint, ...]
    speed: float = 1.2       # m/s while walking
    start: float = 0.0       # s: standing at the first waypoint until then
    walks_in: bool = False   # outside the cell until start and after the last waypoint

    def __post_init__(self) -> None:
        if not self.path:
            raise ConfigError(f"person '{self.name}' needs a path of at least one waypoint")
        if not 0 < self.speed <= HUMAN_SPEED:
            raise ConfigError(f"person '{self.name}': speed must be in (0, {HUMAN_SPEED}] m/s "
                              f"(ISO 13855's walking speed), got {self.speed}")
        if self.start < 0:
            raise ConfigError(f"person '{self.name}': start must be >= 0 s, got {self.start}")

    @property
    def duration(self) -> float:
        """When the person reaches the end of the path (and stays there, or leaves)."""
        return float(self._keys[0][-1])

    @cached_property
    def _keys(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Key times with the position, heading, reach (0 arm down .. 1 at the point) and the
        point reached for (NaN: none)."""
        keys: list[tuple[float, tuple[float, float], float, float, tuple[float, ...]]] = []
        none = (np.nan, np.nan, np.nan)
        t, heading = self.start, _first_heading(self.path)
        keys.append((0.0, self.path[0].xy, heading, 0.0, none))
        for i, wp in enumerate(self.path):
            if i > 0:  # turn on the spot to face the way, then walk there
                prev = self.path[i - 1].xy
                dist = float(np.hypot(wp.xy[0] - prev[0], wp.xy[1] - prev[1]))
                if dist > 1e-9:
                    heading = float(np.arctan2(wp.xy[1] - prev[1], wp.xy[0] - prev[0]))
                    keys.append((t + 1e-6, prev, heading, 0.0, none))
                    t += dist / self.speed
                    keys.append((t, wp.xy, heading, 0.0, none))
            if wp.dwell <= 0:
                continue
            look = wp.face or (wp.reach[:2] if wp.reach else None)
            if look is not None:
                heading = float(np.arctan2(look[1] - wp.xy[1], look[0] - wp.xy[0]))
            point = wp.reach or none
            keys.append((t + 1e-6, wp.xy, heading, 0.0, point))
            if wp.reach is not None:
                keys.append((t + REACH_TIME, wp.xy, heading, 1.0, point))
                keys.append((t + wp.dwell - REACH_TIME, wp.xy, heading, 1.0, point))
            t += wp.dwell
            keys.append((t, wp.xy, heading, 0.0, none))
        times = np.array([k[0] for k in keys])
        keep = np.concatenate([[True], np.diff(times) > 0])  # np.interp wants rising times
        return (times[keep], np.array([k[1] for k in keys], float)[keep],
                np.array([k[2] for k in keys])[keep], np.array([k[3] for k in keys])[keep],
                np.array([k[4] for k in keys], float)[keep])

    def next_waypoint(self, time: float) -> int:
        """The index of the waypoint the person walks to (or stands at) at ``time``."""
        t = self.start
        for i, wp in enumerate(self.path):
            if i > 0:
                prev = self.path[i - 1].xy
                t += float(np.hypot(wp.xy[0] - prev[0], wp.xy[1] - prev[1])) / self.speed
            t += wp.dwell
            if time < t:
                return i
        return len(self.path) - 1

    def poses(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position (n x 2), heading (n), reach fraction (n) and the point reached for (n x 3,
        NaN where none) at ``times``."""
        kt, kxy, kyaw, kreach, kpoint = self._keys
        times = np.atleast_1d(np.asarray(times, float))
        xy = np.stack([np.interp(times, kt, kxy[:, 0]), np.interp(times, kt, kxy[:, 1])], 1)
        # headings change on the spot (between two keys 1 us apart): take the last key's
        idx = np.clip(np.searchsorted(kt, times, side="right") - 1, 0, len(kt) - 1)
        if self.walks_in:  # not yet come in, or gone
            away = (times < self.start) | (times > kt[-1])
            xy[away] = OUTSIDE
        return xy, kyaw[idx], np.interp(times, kt, kreach), kpoint[idx]


@dataclass(frozen=True)
class RandomPerson:
    """A person whose route is drawn from the run's seed when the run starts
    (:mod:`flexbt.sim.crowd`)."""

    name: str


def _first_heading(path: tuple[Waypoint, ...]) -> float:
    for a, b in itertools.pairwise(path):
        d = np.subtract(b.xy, a.xy)
        if np.linalg.norm(d) > 1e-9:
            return float(np.arctan2(d[1], d[0]))
    return 0.0


def read_people(items: object, what: str, source: str, random: bool = False
                ) -> tuple[PersonSpec | RandomPerson, ...]:
    """``people:`` of a scene or mission: a list of ``{name, path: [...], speed, start,
    walks_in}``, each
    waypoint ``[x, y]`` or ``{at: [x, y], dwell, reach: [x, y, z], face: [x, y]}``; where
    ``random`` is allowed (a mission), ``{name, random: true}``: a route drawn from the seed."""
    if not isinstance(items, list):
        raise ConfigError(f"{source}: {what} must be a list of people, each with a name and a "
                          "path")
    people, names = [], set()
    for i, item in enumerate(items):
        sec = Section(item, f"{what}[{i}]", source)
        sec.check_keys(("name", "path", "speed", "start", "walks_in",
                        *(("random",) if random else ())))
        name = sec.str("name")
        if name in names or "/" in name:
            raise sec.error("name", f"'{name}' is used twice or holds a '/'; give each person "
                            "a name of their own")
        names.add(name)
        if sec.has("random"):
            if not sec.bool("random") or sec.has("path"):
                raise sec.error("random", "a random person is {name: NAME, random: true}, "
                                "with no path: the seed draws their route")
            people.append(RandomPerson(name))
            continue
        raw = sec.raw("path")
        if not isinstance(raw, list) or not raw:
            raise sec.error("path", "expected a list of waypoints ([x, y] or {at: [x, y], "
                            "dwell: s, reach: [x, y, z]})")
        path = tuple(_read_waypoint(p, f"{sec.what}.path[{k}]", source)
                     for k, p in enumerate(raw))
        speed, start = sec.number("speed", 1.2), sec.number("start", 0.0)
        walks_in = sec.bool("walks_in") if sec.has("walks_in") else False
        try:
            people.append(PersonSpec(name, path, speed, start, walks_in))
        except ConfigError as exc:
            raise sec.error("speed" if "speed" in str(exc) else "start", str(exc)) from None
    return tuple(people)


def _read_waypoint(raw: object, what: str, source: str) -> Waypoint:
    if isinstance(raw, list):
        raw = {"at": raw}
    sec = Section(raw, what, source)
    sec.check_keys(("at", "dwell", "reach", "face"))
    at, dwell = sec.numbers("at", 2), sec.number("dwell", 0.0)
    reach = sec.numbers("reach", 3) if sec.has("reach") else None
    face = sec.numbers("face", 2) if sec.has("face") else None
    try:
        return Waypoint(at, dwell, reach, face)  # type: ignore[arg-type]
    except ConfigError as exc:
        raise sec.error("dwell", str(exc)) from None
