"""PlanCache: past arm paths reused as answers to nearby queries (a path library, as OMPL's
Lightning keeps one), each re-validated against the scene as it is now before it is used.

Paths are filed under a context key (where the base stands, what the hand holds): joint-space
paths mean the same only where the arm's surroundings are fixed relative to it. A query whose
start and goal each lie within a radius of a stored path's ends is offered that path with its
ends replaced by the query's; the planner checks the whole of it densely, as it checks its own
paths, and uses it only if it is clear. MoveIt's trajectory cache leaves that check to the
caller; here a reused path is never one that collides with what is there now.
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


class PlanCache:
    """Stored paths by context; ``candidates`` offers them for a query, ``store`` files one."""

    def __init__(self, options: PlanCacheOptions = PlanCacheOptions()) -> None:
        self.options = options
        self._paths: dict[Hashable, OrderedDict[int, np.ndarray]] = {}
        self._next = 0
        self.offered = self.used = self.rejected = 0

    def __len__(self) -> int:
        return sum(len(p) for p in self._paths.values())

    def candidates(self, context: Hashable, start: np.ndarray, goal: np.ndarray
                   ) -> list[tuple[int, np.ndarray]]:
        """(id, path from ``start`` to ``goal``) for the stored paths whose ends lie near the
        query's, nearest first: each a stored path with its first and last waypoints replaced."""
        stored = self._paths.get(context)
        if not stored:
            return []
        r = self.options.radius
        near = []
        for key, path in stored.items():
            ds = float(np.max(np.abs(path[0] - start)))
            dg = float(np.max(np.abs(path[-1] - goal)))
            if ds <= r and dg <= r:
                near.append((ds + dg, key))
        near.sort()
        out = []
        for _, key in near[:self.options.tries]:
            path = stored[key]
            out.append((key, np.vstack([start, path[1:-1], goal])))
        self.offered += len(out)
        return out

    def accept(self, context: Hashable, key: int) -> None:
        """A candidate was clear and used: it is recent again."""
        self._paths[context].move_to_end(key)
        self.used += 1

    def reject(self, context: Hashable, key: int) -> None:
        """A candidate collides with the scene now: dropped (the new path replaces it)."""
        self._paths[context].pop(key, None)
        self.rejected += 1

    def store(self, context: Hashable, waypoints: np.ndarray) -> None:
        """File a path the planner found."""
        if len(waypoints) < 2:
            return
        stored = self._paths.setdefault(context, OrderedDict())
        stored[self._next] = np.array(waypoints, float)
        self._next += 1
        while len(stored) > self.options.capacity:
            stored.popitem(last=False)

    def clear(self) -> None:
        self._paths.clear()
