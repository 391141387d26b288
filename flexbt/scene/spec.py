"""SceneSpec: a scene's fixtures file, named locations, spawn regions and objects."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, UnknownNameError
from flexbt.paths import builtin_configs, resolve_config, scenes_dir
from flexbt.scene.objects import ObjectDatabase, load_object_database
from flexbt.scene.people import PersonSpec, read_people

DEFAULT_SCENE = "cell"  # the one place that names the default scene
LOCATION_KINDS = ("surface", "container", "place")
DEFECTS = ("marks",)  # dark marks on the part's sides


@dataclass(frozen=True)
class Location:
    """A named place: where things stand (surface / container) and where the robot works."""

    name: str
    kind: str = "place"
    center: tuple[float, float, float] | None = None    # top face centre of the surface
    half_extents: tuple[float, float] | None = None
    base_pose: tuple[float, float, float] | None = None  # x, y, yaw where the robot stands
    capacity: int = 1  # robots of a fleet working here at once (a shared resource)

    @property
    def is_resource(self) -> bool:
        """A place robots work at (a base pose at a surface or container): a fleet shares it."""
        return self.base_pose is not None and self.kind in ("surface", "container")

    def base_distance(self, xy: np.ndarray) -> float | None:
        """How far ``xy`` (a base position) is from where the robot stands here, if anywhere."""
        if self.base_pose is None:
            return None
        return float(np.linalg.norm(np.asarray(xy[:2]) - np.asarray(self.base_pose[:2])))

    def contains_xy(self, xy: np.ndarray, margin: float = 0.0) -> bool:
        if self.center is None or self.half_extents is None:
            return False
        d = np.abs(np.asarray(xy[:2]) - np.asarray(self.center[:2]))
        return bool(np.all(d <= np.asarray(self.half_extents) + margin))


@dataclass(frozen=True)
class SpawnRegion:
    """Where a seed may put an object: a rectangle on a location."""

    name: str
    location: str
    center: tuple[float, float, float]
    half_extents: tuple[float, float]


@dataclass(frozen=True)
class ToolSlot:
    """A tool waiting on the stand: a body of the scene, taken by the jaws at its handle."""

    at: tuple[float, float]     # x, y on the stand's surface
    body: str                   # the tool's body in the scene's model
    handle_diameter: float      # m: the jaws close to this
    handle_top: float           # m above the surface


@dataclass(frozen=True)
class ToolStand:
    """A quick-change tool stand: the robot's own tool (the jaws) and the tools in its slots."""

    location: str
    mounted: str                # the robot's own tool, mounted at reset: it has no slot
    slots: dict[str, ToolSlot] = field(default_factory=dict)

    @property
    def names(self) -> tuple[str, ...]:
        return (self.mounted, *self.slots)


@dataclass(frozen=True)
class SceneSpec:
    """A scene: its fixtures file, locations, spawn regions, objects and tool stand."""

    name: str
    description: str
    config_path: Path
    model_path: Path
    robot_mount: str
    robot_start: tuple[float, float, float]
    locations: dict[str, Location]
    spawn_regions: dict[str, SpawnRegion] = field(default_factory=dict)
    spawn: dict[str, str] = field(default_factory=dict)
    objects: ObjectDatabase | None = None
    defects: dict[str, str] = field(default_factory=dict)  # truth: which parts are flawed
    tools: ToolStand | None = None
    parking: dict[str, tuple[float, float, float]] = field(default_factory=dict)  # fleet spots
    people: tuple[PersonSpec, ...] = ()  # who walks the cell in every run of it
    scanners: tuple[tuple[float, float, float, float], ...] = ()  # cell-mounted: x, y, yaw, fov

    def location(self, name: str) -> Location:
        if name not in self.locations:
            raise UnknownNameError("location", name, self.locations, str(self.config_path))
        return self.locations[name]

    def base_pose_at(self, name: str) -> tuple[float, float, float]:
        """Where a mobile base stands to work at a location."""
        loc = self.location(name)
        if loc.base_pose is None:
            raise ConfigError(f"location '{name}' has no base pose to stand at")
        return loc.base_pose

    def summary(self) -> dict[str, object]:
        return {
            "name": self.name,
            "description": self.description,
            "objects": sorted(self.spawn),
            "locations": sorted(self.locations),
        }


def available_scenes() -> dict[str, Path]:
    """Built-in scenes: ``robots/scenes/<name>/<name>.yaml``."""
    return builtin_configs(scenes_dir())


def resolve_scene(name_or_path: str) -> Path:
    """A built-in scene's name, or the path of a scene config YAML."""
    return resolve_config("scene", name_or_path, scenes_dir())


def load_scene_spec(name_or_path: str | Path) -> SceneSpec:
    path = resolve_scene(str(name_or_path))
    top = Section(yamlio.load(path), "scene", str(path))
    top.check_keys(("name", "description", "model", "objects", "robot_mount", "robot_start",
                    "locations", "spawn_regions", "spawn", "defects", "tools", "parking",
                    "people", "scanners"))
    model_path = (path.parent / top.str("model")).resolve()
    if not model_path.is_file():
        raise ConfigError(f"{top.data.where('model') if hasattr(top.data, 'where') else path}: "
                          f"scene model '{model_path}' not found")
    locations = {str(n): _read_location(str(n), Section(d, f"locations.{n}", str(path)))
                 for n, d in top.mapping("locations", {}).items()}
    objects = None
    if top.has("objects"):
        objects = load_object_database((path.parent / top.str("objects")).resolve())
    regions = {str(n): _read_region(str(n), Section(d, f"spawn_regions.{n}", str(path)), locations)
               for n, d in top.mapping("spawn_regions", {}).items()}
    spawn_sec = Section(top.mapping("spawn", {}), "spawn", str(path))
    spawn = {}
    for obj_name in spawn_sec.data:
        region = spawn_sec.str(obj_name)
        if objects is None or obj_name not in objects.objects:
            known = objects.objects if objects else []
            raise spawn_sec.error(obj_name, str(UnknownNameError("object", obj_name, known)))
        if region not in regions:
            raise spawn_sec.error(obj_name, str(UnknownNameError("spawn region", region, regions)))
        spawn[str(obj_name)] = region
    defects_sec = Section(top.mapping("defects", {}), "defects", str(path))
    defects = {}
    for obj_name in defects_sec.data:
        kind = defects_sec.str(obj_name)
        if obj_name not in spawn:
            raise defects_sec.error(obj_name, str(UnknownNameError("spawned object", obj_name,
                                                                   spawn)))
        if kind not in DEFECTS:
            raise defects_sec.error(obj_name, str(UnknownNameError("defect", kind, DEFECTS)))
        defects[str(obj_name)] = kind
    tools = _read_tools(Section(top.mapping("tools"), "tools", str(path)), locations) \
        if top.has("tools") else None
    parking = _read_parking(Section(top.mapping("parking", {}), "parking", str(path)))
    for spot, pose in parking.items():  # a parking spot is a place to drive to
        if spot in locations:
            raise ConfigError(f"{path}: parking spot '{spot}' is also a location; rename one")
        locations[spot] = Location(spot, "place", base_pose=pose)
    return SceneSpec(
        name=top.str("name"),
        description=top.str("description", ""),
        config_path=path,
        model_path=model_path,
        robot_mount=top.str("robot_mount", "robot_mount"),
        robot_start=top.numbers("robot_start", 3, (0.0, 0.0, 0.0)),  # type: ignore[arg-type]
        locations=locations,
        spawn_regions=regions,
        spawn=spawn,
        objects=objects,
        defects=defects,
        tools=tools,
        parking=parking,
        people=read_people(top.raw("people"), "people", str(path))
        if top.has("people") else (),
        scanners=_read_scanners(top.raw("scanners", []), str(path)),
    )


def _read_scanners(items: object, source: str) -> tuple[tuple[float, float, float, float], ...]:
    """``scanners: [{at: [x, y], yaw: rad, fov: deg}]``: the cell's own safety laser scanners
    (at the robots' scan height), which see what a robot's base scanner cannot."""
    if not isinstance(items, list):
        raise ConfigError(f"{source}: scanners must be a list of {{at: [x, y], yaw, fov}}")
    out = []
    for i, item in enumerate(items):
        sec = Section(item, f"scanners[{i}]", source)
        sec.check_keys(("at", "yaw", "fov"))
        x, y = sec.numbers("at", 2)
        fov = sec.number("fov", 270.0, positive=True)
        if fov > 360:
            raise sec.error("fov", f"at most 360 degrees, got {fov}")
        out.append((float(x), float(y), sec.number("yaw", 0.0), fov))
    return tuple(out)


def _read_parking(sec: Section) -> dict[str, tuple[float, float, float]]:
    """``parking: {park_1: [x, y, yaw], ...}``: a fleet's spots, one per robot."""
    return {str(name): sec.numbers(name, 3) for name in sec.data}  # type: ignore[misc]


def _read_tools(sec: Section, locations: dict[str, Location]) -> ToolStand:
    sec.check_keys(("location", "slots", "mounted"))
    loc_name = sec.str("location")
    if loc_name not in locations or locations[loc_name].center is None:
        raise sec.error("location", str(UnknownNameError(
            "location with a surface", loc_name, [n for n, lc in locations.items()
                                                 if lc.center is not None])))
    mounted = sec.str("mounted")
    slots_sec = Section(sec.mapping("slots"), f"{sec.what}.slots", sec.source)
    slots = {}
    for name in slots_sec.data:
        one = Section(slots_sec.mapping(name), f"{slots_sec.what}.{name}", sec.source)
        one.check_keys(("at", "body", "handle"))
        handle = Section(one.mapping("handle"), f"{one.what}.handle", sec.source)
        handle.check_keys(("diameter", "top"))
        slots[str(name)] = ToolSlot(one.numbers("at", 2), one.str("body"),  # type: ignore[arg-type]
                                    handle.number("diameter", positive=True),
                                    handle.number("top", positive=True))
    if mounted in slots:
        raise sec.error("mounted", f"'{mounted}' is the robot's own tool: it has no slot")
    return ToolStand(loc_name, mounted, slots)


def _read_location(name: str, sec: Section) -> Location:
    sec.check_keys(("kind", "surface", "base_pose", "capacity"))
    kind = sec.str("kind", "place")
    if kind not in LOCATION_KINDS:
        raise sec.error("kind", str(UnknownNameError("location kind", kind, LOCATION_KINDS)))
    center = half = None
    if sec.has("surface"):
        surf = Section(sec.mapping("surface"), f"{sec.what}.surface", sec.source)
        surf.check_keys(("center", "half_extents"))
        center = surf.numbers("center", 3)
        half = surf.numbers("half_extents", 2, positive=True)
    base_pose = sec.numbers("base_pose", 3) if sec.has("base_pose") else None
    capacity = sec.int("capacity", 1)
    if capacity < 1:
        raise sec.error("capacity", f"must be a whole number >= 1 (robots at once), got {capacity}")
    return Location(name=name, kind=kind, center=center, half_extents=half,  # type: ignore[arg-type]
                    base_pose=base_pose, capacity=capacity)  # type: ignore[arg-type]


def _read_region(name: str, sec: Section, locations: dict[str, Location]) -> SpawnRegion:
    sec.check_keys(("location", "half_extents", "center_offset"))
    loc_name = sec.str("location")
    if loc_name not in locations:
        raise sec.error("location", str(UnknownNameError("location", loc_name, locations)))
    loc = locations[loc_name]
    if loc.center is None:
        raise sec.error("location", f"location '{loc_name}' has no surface to spawn on")
    off = sec.numbers("center_offset", 2, (0.0, 0.0))
    center = (loc.center[0] + off[0], loc.center[1] + off[1], loc.center[2])
    return SpawnRegion(name=name, location=loc_name, center=center,
                       half_extents=sec.numbers("half_extents", 2, positive=True))  # type: ignore
