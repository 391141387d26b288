"""Crowd: people on routes drawn from a seed, round the scene's fixtures.

Two kinds of people (``KINDS``), as a cell without fences meets them:

- a **visitor** enters at an edge of the floor at 0.8-1.6 m/s, walks to one or two places
  anywhere (never where a robot stands to work), stands there up to 12 s (sometimes reaching out
  over a table), and leaves at an edge;
- a **coworker** comes in to a place of their own away from the robots' work (at least
  ``WORK_OFF`` from where any robot stands to work), works there 10-40 s reaching to their
  bench; half of them then cross the cell to a second such place; they leave by the nearest edge.

Both are outside the cell before they come in and after they leave (``walks_in``), and walk
``WALKWAY`` outside the floor's edge on their way in and out. Routes through
a fixture are drawn again. The same seed gives the same people.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from flexbt.errors import ConfigError, UnknownNameError
from flexbt.robot.model_file import compile_spec, load_mjspec
from flexbt.scene.people import HUMAN_SPEED, PersonSpec, RandomPerson, Waypoint
from flexbt.scene.spec import SceneSpec
from flexbt.sim.people import check_paths

EDGE = 3.8        # m from the centre: where people come in and leave (the floor's edge)
WALKWAY = 2.0     # m walked outside the floor's edge before coming in and after leaving: they
                  # come from somewhere, seen on the way as a real approach is (not from nowhere)
ALONG = 3.0       # m either way along an edge
FLOOR = 2.2       # m: places to go to lie within this of the centre
KEEP_OFF = 1.0    # m: people stand no nearer than this to where a robot works
WORK_OFF = 2.4    # m: a coworker's own place is at least this far from where a robot works
WORK_FLOOR = 3.3  # m: ... and within this of the centre
KINDS = ("visitor", "coworker")
_TRIES = 200


class Crowd:
    """Draws people for one scene."""

    def __init__(self, scene: SceneSpec) -> None:
        self.scene = scene
        self.model: mujoco.MjModel = compile_spec(load_mjspec(scene.model_path),
                                                  scene.model_path)
        self.stands = np.array([loc.base_pose[:2] for loc in scene.locations.values()
                                if loc.base_pose is not None] or [[0.0, 0.0]])

    def clear(self, person: PersonSpec) -> bool:
        try:
            check_paths(self.model, (person,))
        except ConfigError:
            return False
        return True

    @staticmethod
    def edge_point(rng: np.random.Generator) -> tuple[float, float]:
        side = int(rng.integers(4))
        along = float(rng.uniform(-ALONG, ALONG))
        return [(-EDGE, along), (EDGE, along), (along, -EDGE), (along, EDGE)][side]

    @staticmethod
    def outside(edge: tuple[float, float]) -> tuple[float, float]:
        """The point ``WALKWAY`` out from an edge point, straight away from the floor."""
        x, y = edge
        if abs(x) >= abs(y):
            return math.copysign(EDGE + WALKWAY, x), y
        return x, math.copysign(EDGE + WALKWAY, y)

    @staticmethod
    def nearest_edge(xy: tuple[float, float]) -> tuple[float, float]:
        x, y = xy
        return (math.copysign(EDGE, x), y) if abs(x) >= abs(y) else (x, math.copysign(EDGE, y))

    def _place(self, rng: np.random.Generator, floor: float, keep_off: float
               ) -> tuple[float, float]:
        while True:
            xy = (float(rng.uniform(-floor, floor)), float(rng.uniform(-floor, floor)))
            if np.min(np.hypot(*(self.stands - np.array(xy)).T)) >= keep_off:
                return xy

    def person(self, rng: np.random.Generator, name: str, kind: str = "visitor") -> PersonSpec:
        """One person of ``kind`` on a route from ``rng``."""
        if kind not in KINDS:
            raise UnknownNameError("person kind", kind, KINDS)
        for _ in range(_TRIES):
            person = self._coworker(rng, name) if kind == "coworker" else self._visitor(rng, name)
            if self.clear(person):
                return person
        raise ConfigError(f"scene '{self.scene.name}': no route round its fixtures found for a "
                          f"random {kind}")

    @staticmethod
    def walkway(path: list[Waypoint]) -> tuple[Waypoint, ...]:
        """The path (from an edge point to an edge point) with the walk up to it from outside
        the floor and away from it again."""
        return (Waypoint(Crowd.outside(path[0].xy)), *path,
                Waypoint(Crowd.outside(path[-1].xy)))

    def _visitor(self, rng: np.random.Generator, name: str) -> PersonSpec:
        path = [Waypoint(self.edge_point(rng))]
        for _ in range(int(rng.integers(1, 3))):
            xy = self._place(rng, FLOOR, KEEP_OFF)
            dwell = float(rng.choice([0.0, rng.uniform(1.5, 12.0)]))
            reach = None
            if dwell >= 1.5 and rng.random() < 0.4:
                ang = rng.uniform(-np.pi, np.pi)
                reach = (xy[0] + 0.55 * math.cos(ang), xy[1] + 0.55 * math.sin(ang), 0.9)
            path.append(Waypoint(xy, dwell, reach))
        path.append(Waypoint(self.edge_point(rng)))
        return PersonSpec(name, self.walkway(path), speed=float(rng.uniform(0.8, HUMAN_SPEED)),
                          start=float(rng.uniform(0.0, 20.0)), walks_in=True)

    def _coworker(self, rng: np.random.Generator, name: str) -> PersonSpec:
        places = [self._place(rng, WORK_FLOOR, WORK_OFF)
                  for _ in range(1 + int(rng.random() < 0.5))]
        path = [Waypoint(self.nearest_edge(places[0]))]
        for xy in places:
            ang = rng.uniform(-np.pi, np.pi)
            bench = (xy[0] + 0.55 * math.cos(ang), xy[1] + 0.55 * math.sin(ang), 0.9)
            path.append(Waypoint(xy, float(rng.uniform(10.0, 40.0)), bench))
        path.append(Waypoint(self.nearest_edge(places[-1])))
        return PersonSpec(name, self.walkway(path), speed=float(rng.uniform(0.8, HUMAN_SPEED)),
                          start=float(rng.uniform(0.0, 10.0)), walks_in=True)

    def people(self, seed: int, names: list[str] | None = None, kind: str = "visitor"
               ) -> tuple[PersonSpec, ...]:
        """People of ``kind`` for ``seed``: ``names`` (one person each), or one or two drawn
        from it."""
        rng = np.random.default_rng(seed)
        if names is None:
            names = [f"p{k}" for k in range(int(rng.integers(1, 3)))]
        return tuple(self.person(rng, name, kind) for name in names)


def resolve_people(people: tuple[PersonSpec | RandomPerson, ...], scene: SceneSpec, seed: int
                   ) -> tuple[PersonSpec, ...]:
    """A mission's people for a run with ``seed``: the random ones' routes drawn from it."""
    names = [p.name for p in people if isinstance(p, RandomPerson)]
    if not names:
        return tuple(p for p in people if isinstance(p, PersonSpec))
    drawn = iter(Crowd(scene).people(seed, names))
    return tuple(next(drawn) if isinstance(p, RandomPerson) else p for p in people)
