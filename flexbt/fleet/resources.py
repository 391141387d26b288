"""ResourceTable: the cell's shared places (stations, the tray, the tool stand) with capacities.

A robot asks for a place before it drives there and gives it back when it drives away, fails or
halts. Requests are served first come, first served: a robot waiting in the queue is never
overtaken, so no one starves while the place keeps being freed.
"""

from __future__ import annotations

from flexbt.errors import UnknownNameError


class ResourceTable:
    """Holders and a first-come queue per resource; ``version`` counts the changes."""

    def __init__(self, capacities: dict[str, int]) -> None:
        for name, cap in capacities.items():
            if cap < 1:
                raise ValueError(f"resource '{name}': capacity must be >= 1, got {cap}")
        self.capacities = dict(capacities)
        self.holders: dict[str, list[str]] = {n: [] for n in capacities}
        self.queues: dict[str, list[str]] = {n: [] for n in capacities}
        self.version = 0

    def _known(self, name: str) -> None:
        if name not in self.capacities:
            raise UnknownNameError("resource", name, self.capacities)

    def request(self, robot: str, name: str) -> bool:
        """Granted (now or before), or queued: ask again on a later tick."""
        self._known(name)
        holders, queue = self.holders[name], self.queues[name]
        if robot in holders:
            return True
        if robot not in queue:
            queue.append(robot)
            self.version += 1
        free = self.capacities[name] - len(holders)
        if queue.index(robot) < free:
            queue.remove(robot)
            holders.append(robot)
            self.version += 1
            return True
        return False

    def release(self, robot: str, name: str) -> bool:
        """Give ``name`` back (or leave its queue); whether anything changed."""
        self._known(name)
        changed = False
        for group in (self.holders[name], self.queues[name]):
            if robot in group:
                group.remove(robot)
                changed = True
        if changed:
            self.version += 1
        return changed

    def release_all(self, robot: str, keep: str | None = None) -> list[str]:
        """Everything ``robot`` holds or waits for (but ``keep``), given back: what it held."""
        held = self.held_by(robot)
        for name in self.capacities:
            if name != keep:
                self.release(robot, name)
        return [n for n in held if n != keep]

    def held_by(self, robot: str) -> list[str]:
        return [n for n, h in self.holders.items() if robot in h]

    def waiting_for(self, robot: str) -> str | None:
        return next((n for n, q in self.queues.items() if robot in q), None)
