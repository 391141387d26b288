"""WorldModel: what the robot believes about the objects, from its detections (the blackboard).

Estimates are in the world frame and time-stamped; seeing an object again updates it, and one
found more than ``moved_threshold`` from where it was believed to be is marked as moved, so that
skills can plan again. One that a look should have shown and did not (``in_view``) is no longer
there: it is forgotten (and so leaves the planning scene), unless it is the held one or something
of its colour that the perceiver could not name was seen near where it was. An object cut by
the image's border (seen in part) only confirms a belief within ``moved_threshold`` of it, and one
seen in part where another object of its colour is believed is taken for that one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from flexbt.perception.detection import Detection


@dataclass(frozen=True)
class ObjectEstimate:
    """What the robot believes of one object: where it is, since when, from which camera."""

    name: str
    cls: str
    colour: str
    position: np.ndarray
    yaw: float | None
    size: np.ndarray
    confidence: float
    camera: str
    time: float
    moved: bool = False
    seen: int = 1
    lying: bool = False  # a round object on its side, its axis along ``yaw``


class WorldModel:
    """The robot's beliefs about the objects, updated by each look (and by what it places)."""
    def __init__(self, moved_threshold: float = 0.02) -> None:
        self.moved_threshold = moved_threshold
        self.objects: dict[str, ObjectEstimate] = {}
        self.unknown: list[Detection] = []
        self.forgotten: list[str] = []  # by the last update: believed, in view, not seen
        self._in_part: list[Detection] = []  # by the last update: taken for another, in part

    def update(self, detections: list[Detection],
               in_view: Callable[[ObjectEstimate], bool] | None = None,
               keep: str | None = None) -> list[str]:
        """Fold in one image's detections; returns the names whose estimate changed. With
        ``in_view`` (would this image have shown it?), a believed object it should have shown
        and did not is forgotten, except ``keep`` (the held one)."""
        changed = []
        self.unknown = [d for d in detections if not d.known]
        best: dict[str, Detection] = {}
        for d in detections:
            if d.known and (d.name not in best or d.confidence > best[d.name].confidence):
                best[d.name] = d
        self._in_part = []
        for name, d in best.items():
            old = self.objects.get(name)
            if d.partial and old is not None and self._near(d, old, 0.0):
                # seen in part where it is believed: it is there; a part's centre is no better
                # than the belief (a box cut by the wrist image's edge came out 16 mm off)
                self.objects[name] = replace(old, time=d.time, seen=old.seen + 1)
                continue
            if d.partial and any(o.name != name and o.colour == d.colour and
                                 self._near(d, o, float(max(o.size)))
                                 for o in self.objects.values()):
                self._in_part.append(d)  # in part, where another of its colour is believed:
                continue                 # that one, not told apart (a lying cup as a box)
            moved = old is not None and float(
                np.linalg.norm(d.position - old.position)) > self.moved_threshold
            self.objects[name] = ObjectEstimate(
                name, d.cls, d.colour, d.position.copy(), d.yaw, d.size.copy(), d.confidence,
                d.camera, d.time, moved, (old.seen + 1) if old else 1, d.lying)
            changed.append(name)
        self.forgotten = []
        if in_view is not None:
            self.forgotten = [o.name for o in self.objects.values()
                              if o.name not in best and o.name != keep and in_view(o)
                              and not self._unnamed_near(o)]
            for name in self.forgotten:
                del self.objects[name]
        return changed

    def _unnamed_near(self, o: ObjectEstimate) -> bool:
        """Something of its colour that fits no database entry (or was seen in part, named as
        another) was seen near where it was (a cup lying on its side, say): it may be there
        still, not told apart."""
        return any(d.colour == o.colour and self._near(d, o, float(max(o.size)))
                   for d in self.unknown + self._in_part)

    def _near(self, d: Detection, o: ObjectEstimate, extra: float) -> bool:
        """Is ``d`` within ``moved_threshold`` (plus ``extra``) of ``o``, across the floor?"""
        return float(np.linalg.norm(d.position[:2] - o.position[:2])) < \
            self.moved_threshold + extra

    def put(self, name: str, position: np.ndarray, time: float) -> None:
        """The robot itself put an object here (placed it): believe so until seen again."""
        if name in self.objects:
            self.objects[name] = replace(self.objects[name], position=np.asarray(position, float),
                                         time=time, moved=False, camera="placed")

    def acknowledge(self, name: str) -> None:
        """A skill has re-planned for the move."""
        if name in self.objects:
            self.objects[name] = replace(self.objects[name], moved=False)

    def find(self, name: str | None = None, cls: str | None = None, colour: str | None = None
             ) -> list[ObjectEstimate]:
        return [o for o in self.objects.values()
                if (name is None or o.name == name) and (cls is None or o.cls == cls)
                and (colour is None or o.colour == colour)]


def describe(name: str | None = None, cls: str | None = None, colour: str | None = None) -> str:
    """'the red cup', 'red_box', 'a box' for messages."""
    if name:
        return name
    words = " ".join(w for w in (colour, cls or "object") if w)
    return f"the {words}"
