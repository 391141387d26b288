"""WorldView implementations: what the parser may know (never ground truth).

Where an object is: where the robot last saw or put it (its world model), else where the scene
says it is kept (its spawn location).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from flexbt.errors import FlexbtError
from flexbt.scene.spec import SceneSpec

SUPPORT_REACH = 0.03  # m: an estimate's bottom may sit this far below the surface it is on


@dataclass
class SceneView:
    """The world as the parser may see it: the object database, the robot's beliefs, what it holds
    and where it stands."""

    scene: SceneSpec
    world_model: Any = None        # a WorldModel, when there is a live world
    held_object: str | None = None
    at: str | None = "home"
    referents: list[str] = field(default_factory=list)
    place: str | None = None       # the location named last ("put it there")

    def __post_init__(self) -> None:
        if self.scene.objects is None:
            raise FlexbtError(f"scene '{self.scene.name}' has no object database: commands "
                              f"about objects need one")

    def object_names(self) -> list[str]:
        return [n for n in self.scene.objects.objects if n in self.scene.spawn]

    def spec(self, name: str) -> Any:
        return self.scene.objects.get(name)

    def position(self, name: str) -> np.ndarray | None:
        if self.world_model is not None and name in self.world_model.objects:
            return self.world_model.objects[name].position
        return None

    def where(self, name: str) -> str | None:
        if self.held_object == name:
            return None
        p = self.position(name)
        if p is not None:
            found = self._support(p, float(p[2]) - self.spec(name).height / 2)
            if found is not None:
                return found
        region = self.scene.spawn_regions.get(self.scene.spawn.get(name, ""))
        return region.location if region is not None else None

    def _support(self, xy: np.ndarray, bottom: float) -> str | None:
        """The location an object with its bottom at ``bottom`` stands on or in: of those under
        it, the one whose top is highest and not above its bottom (the high board of a shelf,
        the tray on a station)."""
        under = [(loc.center[2], name) for name, loc in self.scene.locations.items()
                 if loc.contains_xy(xy, 0.02)]
        below = [u for u in under if u[0] <= bottom + SUPPORT_REACH]
        if below:
            return max(below)[1]
        return min(under)[1] if under else None

    def robot_at(self) -> str | None:
        return self.at

    def held(self) -> str | None:
        return self.held_object

    def last_referents(self) -> list[str]:
        return list(self.referents)

    def last_location(self) -> str | None:
        return self.place
