"""PlanCache: past arm paths reused as answers to nearby queries (a path library, as OMPL's
Lightning keeps one), each re-validated against the scene as it is now before it is used.

Paths are filed under a context key (where the base stands, what the hand holds): joint-space
paths mean the same only where the arm's surroundings are fixed relative to it. A query whose
start and goal each lie within a radius of a stored path's ends is offered that path, joined to
the query's start and goal by short connecting segments (as Lightning repairs a recalled path).
The planner checks it as densely as its own paths before using it: the connections against
everything; the stored part, already checked whole against the obstacles it was planned among
with the robot's other joints as they were, against the obstacles that have appeared or moved
since (all of it again where those joints differ). MoveIt's trajectory cache leaves the check to
the caller; here a reused path is never one that collides with what is there now.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np

from flexbt.errors import FlexbtError


@dataclass(frozen=True)
class PlanCacheOptions:
    """``radius``: rad (largest joint difference) a query's start or goal may lie from a stored
    path's; ``capacity``: paths kept per context, the least recently used dropped first;
    ``tries``: stored paths offered per query, nearest first."""

    enabled: bool = True
    radius: float = 0.15
    capacity: int = 200
    tries: int = 3

    def __post_init__(self) -> None:
        if self.radius <= 0 or self.capacity < 1 or self.tries < 1:
            raise FlexbtError("plan cache: radius must be positive, capacity and tries at least 1")


@dataclass(frozen=True)
class Stored:
    """A path as the planner checked it: among ``scene`` (its obstacles), with the robot's
    other joints at ``fixed`` (their values, as bytes)."""

    path: np.ndarray
    scene: frozenset
    fixed: bytes


@dataclass(frozen=True)
class Candidate:
    """A stored path offered for a query: ``path`` runs from the query's start through the stored
    waypoints to its goal; ``new``: the obstacles its stored part has not been checked against
    (None: check all of it, the robot's other joints differ)."""

    key: int
    path: np.ndarray
    new: tuple | None
    first: int  # path[first:last + 1] is the stored part
    last: int


class PlanCache:
    """Stored paths by context; ``candidates`` offers them for a query, ``store`` files one."""

    def __init__(self, options: PlanCacheOptions = PlanCacheOptions()) -> None:
        self.options = options
        self._paths: dict[Hashable, OrderedDict[int, Stored]] = {}
        self._next = 0
        self.rejected = 0  # stored paths found blocked and dropped
        self.recall = True  # False: paths are stored, none offered (a benchmark's cold round)

    def __len__(self) -> int:
        return sum(len(p) for p in self._paths.values())

    def candidates(self, context: Hashable, start: np.ndarray, goal: np.ndarray,
                   scene: frozenset = frozenset(), fixed: bytes = b"") -> list[Candidate]:
        """The stored paths whose ends lie near the query's, nearest first, joined to its start
        and goal; ``scene`` and ``fixed`` as now (see :class:`Stored`)."""
        stored = self._paths.get(context)
        if not stored or not self.recall:
            return []
        r = self.options.radius
        near = []
        for key, entry in stored.items():
            ds = float(np.max(np.abs(entry.path[0] - start)))
            dg = float(np.max(np.abs(entry.path[-1] - goal)))
            if ds <= r and dg <= r:
                near.append((ds + dg, key))
        near.sort()
        out = []
        for _, key in near[:self.options.tries]:
            entry = stored[key]
            new = tuple(scene - entry.scene) if entry.fixed == fixed else None
            path, first, last = _joined(start, entry.path, goal)
            out.append(Candidate(key, path, new, first, last))
        return out

    def accept(self, context: Hashable, key: int) -> None:
        """A candidate was clear and used: it is recent again."""
        self._paths[context].move_to_end(key)

    def reject(self, context: Hashable, key: int) -> None:
        """A candidate collides with the scene now: dropped (the new path replaces it)."""
        self._paths[context].pop(key, None)
        self.rejected += 1

    def store(self, context: Hashable, waypoints: np.ndarray, scene: frozenset = frozenset(),
              fixed: bytes = b"") -> None:
        """File a path the planner found (and checked among ``scene``, with ``fixed``)."""
        if len(waypoints) < 2:
            return
        stored = self._paths.setdefault(context, OrderedDict())
        stored[self._next] = Stored(np.array(waypoints, float), scene, fixed)
        self._next += 1
        while len(stored) > self.options.capacity:
            stored.popitem(last=False)


def _joined(start: np.ndarray, path: np.ndarray, goal: np.ndarray
            ) -> tuple[np.ndarray, int, int]:
    """``path`` with ``start`` before it and ``goal`` after it where they differ from its ends,
    and where the stored part begins and ends in it."""
    rows = [start] if np.any(start != path[0]) else []
    first = len(rows)
    rows += list(path)
    last = len(rows) - 1
    if np.any(goal != path[-1]):
        rows.append(goal)
    return np.array(rows, float), first, last
