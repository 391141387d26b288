"""The object database: every known object's name, class, colour, size, tag and grasp hints."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, UnknownNameError

SHAPES = ("box", "cylinder", "cup")
_SIZE_LEN = {"box": 3, "cylinder": 2, "cup": 2}


@dataclass(frozen=True)
class GraspHints:
    """How an object is taken: its symmetry axis, the jaw opening and the approach."""

    axis: str = "z"          # symmetry axis of the object (free rotation about it)
    width: float = 0.05      # jaw opening needed (m)
    approach: str = "top"    # top or side


@dataclass(frozen=True)
class ObjectSpec:
    """One entry of the object database: class, colour, shape, size, tag and grasp hints."""

    name: str
    cls: str
    colour: str
    shape: str
    size: tuple[float, ...]
    mass: float
    tag: int | None
    tag_size: float
    grasp: GraspHints

    @property
    def height(self) -> float:
        return self.size[-1]

    @property
    def rolls(self) -> bool:
        """Round (a cylinder or a cup): it can lie on its side."""
        return self.shape != "box"

    def on_its_side(self) -> ObjectSpec:
        """A round object lying down, as the box that holds it: its axis along x (length: its
        height), its diameter across and up; taken across the diameter."""
        if not self.rolls:
            raise ValueError(f"'{self.name}' is a box: it has no side to lie on")
        d, h = self.size
        return replace(self, shape="box", size=(h, d, d),
                       grasp=replace(self.grasp, axis="x", width=d))

    @property
    def footprint_radius(self) -> float:
        """Radius of a circle that holds the object's footprint (for spacing spawns)."""
        if self.shape == "box":
            return 0.5 * float(np.hypot(self.size[0], self.size[1]))
        return 0.5 * self.size[0]


@dataclass(frozen=True)
class ObjectDatabase:
    """The objects a scene may hold, by name, colour and tag."""

    path: Path
    objects: dict[str, ObjectSpec]
    colours: dict[str, tuple[float, float, float]]

    def get(self, name: str) -> ObjectSpec:
        if name not in self.objects:
            raise UnknownNameError("object", name, self.objects, str(self.path))
        return self.objects[name]

    def by_tag(self, tag: int) -> ObjectSpec | None:
        return next((o for o in self.objects.values() if o.tag == tag), None)

    @property
    def classes(self) -> list[str]:
        return sorted({o.cls for o in self.objects.values()})


def load_object_database(path: Path) -> ObjectDatabase:
    top = Section(yamlio.load(path), "objects file", str(path))
    top.check_keys(("objects", "colours"))
    colours_sec = Section(top.mapping("colours", {}), "colours", str(path))
    colours = {name: colours_sec.numbers(name, 3) for name in colours_sec.data}
    objects: dict[str, ObjectSpec] = {}
    tags: dict[int, str] = {}
    for name, data in top.mapping("objects").items():
        obj = _read_object(str(name), Section(data, f"objects.{name}", str(path)), colours)
        if obj.tag is not None and obj.tag in tags:
            raise ConfigError(f"{yamlio.where(data, 'tag') or path}: tag {obj.tag} of '{name}' is "
                              f"already used by '{tags[obj.tag]}'")
        if obj.tag is not None:
            tags[obj.tag] = name
        objects[obj.name] = obj
    return ObjectDatabase(path=path, objects=objects, colours=colours)  # type: ignore[arg-type]


def _read_object(name: str, sec: Section, colours: dict[str, tuple[float, ...]]) -> ObjectSpec:
    sec.check_keys(("class", "colour", "shape", "size", "mass", "tag", "tag_size", "grasp"))
    shape = sec.str("shape")
    if shape not in SHAPES:
        raise sec.error("shape", str(UnknownNameError("shape", shape, SHAPES)))
    colour = sec.str("colour")
    if colour not in colours:
        raise sec.error("colour", str(UnknownNameError("colour", colour, colours)))
    grasp = Section(sec.mapping("grasp", {}), f"{sec.what}.grasp", sec.source)
    grasp.check_keys(("axis", "width", "approach"))
    tag = sec.int("tag") if sec.has("tag") else None
    return ObjectSpec(
        name=name,
        cls=sec.str("class"),
        colour=colour,
        shape=shape,
        size=sec.numbers("size", _SIZE_LEN[shape], positive=True),
        mass=sec.number("mass", positive=True),
        tag=tag,
        tag_size=sec.number("tag_size", 0.03, positive=True),
        grasp=GraspHints(
            axis=grasp.str("axis", "z"),
            width=grasp.number("width", 0.05, positive=True),
            approach=grasp.str("approach", "top"),
        ),
    )
