"""EventBus: what happened inside a run (plans, images, skill events, faults, log lines), for
observers such as the recorder. Emitting costs nothing when nobody listens."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

Listener = Callable[[str, dict[str, Any]], None]


class EventBus:
    def __init__(self) -> None:
        self._listeners: list[Listener] = []

    def subscribe(self, listener: Listener) -> None:
        self._listeners.append(listener)

    def unsubscribe(self, listener: Listener) -> None:
        if listener in self._listeners:
            self._listeners.remove(listener)

    @property
    def active(self) -> bool:
        return bool(self._listeners)

    def emit(self, topic: str, **payload: Any) -> None:
        for listener in self._listeners:
            listener(topic, payload)
