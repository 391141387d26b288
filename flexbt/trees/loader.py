"""Load a ``.tree`` mission (YAML) into a py_trees tree, checked before anything moves.

Loaded safely (plain data only); every error names file:line:column and what would be valid.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import py_trees

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, FlexbtError, UnknownNameError
from flexbt.robot.spec import DEFAULT_ROBOT, load_robot_spec
from flexbt.safety.options import SafetyOptions, read_safety
from flexbt.scene.people import PersonSpec, RandomPerson, read_people
from flexbt.scene.spec import DEFAULT_SCENE, SceneSpec, load_scene_spec
from flexbt.seeds import read_seeds
from flexbt.trees.any_order import CLEAR, AnyOrder
from flexbt.trees.decorators import SimTimeout
from flexbt.trees.expect import Expectation, read_expectations
from flexbt.trees.faults import Fault, read_faults
from flexbt.trees.fleet_mission import FleetMember, fleet_root, read_fleet
from flexbt.trees.names import NameChecker
from flexbt.trees.registry import SkillRegistry

COMPOSITES = ("sequence", "selector", "fallback", "parallel", "any_order")
INCLUDE = "include"
DECORATORS = ("retry", "timeout", "repeat", "inverter", "force_success", "force_failure")
_TOP_KEYS = ("mission", "tree", "expect", "faults", "seeds", "robots", "people", "safety",
             "spawn")
_META_KEYS = ("name", "robot", "scene", "seed", "time_limit")


@dataclass
class Mission:
    """A loaded mission: its tree, robot, scene, seeds, time limit, expectations and faults."""

    name: str
    source: Path
    robot: str
    scene: str
    seed: int
    time_limit: float
    root: py_trees.behaviour.Behaviour
    expectations: list[Expectation] = field(default_factory=list)
    text: str = ""
    faults: list[Fault] = field(default_factory=list)
    seeds: list[int] | None = None  # the seeds `flexbt test` runs it over (None: just `seed`)
    fleet: dict[str, FleetMember] | None = None  # a fleet mission's robots (root: all trees)
    people: tuple[PersonSpec | RandomPerson, ...] = ()  # besides the scene's own
    safety: SafetyOptions | None = None  # as written (None: monitoring wherever people walk)
    spawn: dict[str, str] = field(default_factory=dict)  # object -> spawn region, over the scene's

    @property
    def robots(self) -> list[str]:
        """The robots' instance names (one robot: its config's name)."""
        return list(self.fleet) if self.fleet else [self.robot]


def load_mission(path: str | Path, registry: SkillRegistry | None = None,
                 text: str | None = None) -> Mission:
    """Load ``path``; with ``text``, that text stands for the file's content (a recorded or
    generated mission; includes still resolve beside ``path``)."""
    path = Path(path)
    if path.suffix != ".tree":
        raise ConfigError(f"{path}: a mission file ends in .tree")
    data = yamlio.load(path) if text is None else yamlio.loads(text, str(path))
    registry = registry or SkillRegistry.default()
    if not isinstance(data, dict):
        raise ConfigError(f"{path}:1:1: a mission is a mapping with keys: {', '.join(_TOP_KEYS)}")
    for key in data:
        if key not in _TOP_KEYS:
            raise ConfigError(f"{yamlio.where(data, key)}: unknown key '{key}'; keys are: "
                              f"{', '.join(_TOP_KEYS)}")
    if ("tree" in data) == ("robots" in data):
        raise ConfigError(f"{path}:1:1: a mission has 'tree:' (the behavior tree to run) or, "
                          "for a fleet, 'robots:' (each robot's tree), not both"
                          if "tree" in data else
                          f"{path}:1:1: missing 'tree:' (the behavior tree to run)")
    meta = _meta(data, path)
    builder = _Builder(registry, [path.resolve()])
    fleet = None
    if "robots" in data:
        scene_spec = _scene(meta, path)
        fleet = read_fleet(data["robots"], yamlio.where(data, "robots") or str(path),
                           scene_spec, builder.node)
        root = fleet_root(str(meta.get("name", path.stem)), fleet)
    else:
        root = builder.node(data["tree"], data, "tree")
    mission = Mission(
        name=str(meta.get("name", path.stem)), source=path,
        robot=_beside(str(meta.get("robot", DEFAULT_ROBOT)), path),
        scene=_beside(str(meta.get("scene", DEFAULT_SCENE)), path),
        seed=meta.get("seed", 0), time_limit=float(meta.get("time_limit", 300.0)),
        root=root, expectations=read_expectations(data.get("expect") or [], str(path)),
        text=yamlio.read_text(path) if text is None else text,
        faults=read_faults(data.get("faults") or [], str(path),
                           set(registry.skills) | {n.name for n in root.iterate()}),
        seeds=None if "seeds" not in data else read_seeds(data["seeds"],
                                                          yamlio.where(data, "seeds") or str(path)),
        fleet=fleet,
        people=read_people(data["people"], "people", yamlio.where(data, "people") or str(path),
                           random=True) if "people" in data else ())
    if "safety" in data:
        mission.safety = read_safety(data["safety"], yamlio.where(data, "safety") or str(path))
    if "spawn" in data:
        mission.spawn = _spawn(data["spawn"], yamlio.where(data, "spawn") or str(path),
                               _scene(meta, path))
    _check_names(mission, meta, builder.skills, path)
    return mission


def _spawn(data: Any, where: str, scene: SceneSpec) -> dict[str, str]:
    """``spawn:``: where objects of the scene appear instead (object: one of its spawn
    regions)."""
    sec = Section(data, "spawn", where)
    out = {}
    for name in sec.data:
        region = sec.str(name)
        if name not in scene.spawn:
            raise sec.error(name, str(UnknownNameError("spawned object", name, scene.spawn)))
        if region not in scene.spawn_regions:
            raise sec.error(name, str(UnknownNameError("spawn region", region,
                                                       scene.spawn_regions)))
        out[str(name)] = region
    return out


def mission_scene(mission: Mission) -> SceneSpec:
    """The mission's scene, its objects spawned where the mission says."""
    scene = load_scene_spec(mission.scene)
    return replace(scene, spawn={**scene.spawn, **mission.spawn}) if mission.spawn else scene


def _scene(meta: Any, path: Path) -> Any:
    try:
        return load_scene_spec(_beside(str(meta.get("scene", DEFAULT_SCENE)), path))
    except FlexbtError as exc:
        raise ConfigError(f"{_value_at(meta, 'scene', path)}: {exc}") from None


def _meta(data: Any, path: Path) -> Any:
    """``mission:``, its values checked: a name, a robot and scene, a seed >= 0, a time limit."""
    sec = Section(data.get("mission"), "mission", yamlio.where(data, "mission") or f"{path}:1:1")
    sec.check_keys(_META_KEYS)
    if sec.int("seed", 0) < 0:
        raise sec.error("seed", f"must be a whole number >= 0, got {sec.raw('seed')}")
    sec.number("time_limit", 300.0, positive=True)
    for key in ("name", "robot", "scene"):
        if sec.has(key):
            sec.str(key)
    return sec.data


def _value_at(mapping: Any, key: str, path: Path) -> str:
    return mapping.where_value(key) if isinstance(mapping, yamlio.YamlMap) else str(path)


def _beside(config: str, path: Path) -> str:
    """A robot or scene config a mission names by a relative path: beside the mission where it
    is there (an example's own config), else from where flexbt runs; a built-in's name as is."""
    ref = Path(config)
    if ref.suffix in (".yaml", ".yml") and not ref.is_absolute() and (path.parent / ref).is_file():
        return str(path.parent / ref)
    return config


def _check_names(mission: Mission, meta: dict[str, Any],
                 skills: list[tuple[Any, Any, str]], path: Path) -> None:
    """Every name the mission uses exists in its scene and robot (and those exist)."""
    configs = sorted({m.robot for m in mission.fleet.values()}) if mission.fleet \
        else [mission.robot]
    try:
        robot = load_robot_spec(configs[0])
        for other in configs[1:]:
            load_robot_spec(other)
    except FlexbtError as exc:
        raise ConfigError(f"{_value_at(meta, 'robot', path)}: {exc}") from None
    try:
        scene = load_scene_spec(mission.scene)
    except FlexbtError as exc:
        raise ConfigError(f"{_value_at(meta, 'scene', path)}: {exc}") from None
    names = NameChecker(robot, scene)
    for skill, body, where in skills:
        names.check_skill(skill, body, where)
    for exp in mission.expectations:
        for key, kind in (("object", "body"), ("on", "location"), ("in", "location"),
                          ("robot_at", "location")):
            if key in exp.spec:
                names.check(kind, exp.spec[key], exp.where)
    for fault in mission.faults:
        if "object" in fault.params:
            names.check("body", fault.params["object"], fault.where)
        if fault.kind == "tip":
            round_ = sorted(n for n in scene.spawn if scene.objects.get(n).rolls)
            if fault.params["object"] not in round_:
                error = UnknownNameError("round object", fault.params["object"], round_)
                raise ConfigError(f"{fault.where}: tip: {error} (a cup or a cylinder is "
                                  f"tipped over; a box is moved or pushed)")
    named = [(e.spec, e.where) for e in mission.expectations] + \
        [(f.params, f.where) for f in mission.faults]
    for spec, where in named:
        if "robot" in spec and (mission.fleet is None or spec["robot"] not in mission.fleet):
            known = UnknownNameError("robot", spec["robot"], mission.fleet or [])
            raise ConfigError(f"{where}: {known}" if mission.fleet else
                              f"{where}: 'robot:' names a robot of a fleet mission "
                              "('robots:'); this mission has one robot")


class _Builder:
    def __init__(self, registry: SkillRegistry, files: list[Path]) -> None:
        self.registry = registry
        self.counts: dict[str, int] = {}
        self.files = files  # the include chain, for cycles and relative paths
        self.skills: list[tuple[Any, Any, str]] = []  # (skill, its YAML body, where), to check

    def _name(self, kind: str, given: Any) -> str:
        if isinstance(given, str):
            return given
        self.counts[kind] = self.counts.get(kind, 0) + 1
        return f"{kind}{self.counts[kind]}" if self.counts[kind] > 1 else kind

    def node(self, spec: Any, parent: Any, key: Any) -> py_trees.behaviour.Behaviour:
        where = yamlio.where(parent, key)
        if not isinstance(spec, dict) or len(spec) != 1:
            raise ConfigError(f"{where}: a node is a mapping with one key: a composite "
                              f"({', '.join(COMPOSITES)}), a decorator ({', '.join(DECORATORS)})"
                              " or a skill")
        (kind, body), = spec.items()
        here = yamlio.where(spec, kind)
        if kind == INCLUDE:
            return self.include(body, here)
        if kind in COMPOSITES:
            return self.composite(kind, body, spec, here)
        if kind in DECORATORS:
            return self.decorator(kind, body, here)
        return self.skill(kind, body, here)

    def include(self, body: Any, here: str) -> py_trees.behaviour.Behaviour:
        """``include: {file: idioms/pick.tree, params: {object: red_cup}}``: ``${object}`` in
        the included tree's strings becomes ``red_cup``."""
        if isinstance(body, str):
            body = {"file": body}
        if not isinstance(body, dict) or "file" not in body:
            raise ConfigError(f"{here}: include needs 'file:' (another .tree) and optional "
                              "'params:'")
        path = (self.files[-1].parent / str(body["file"])).resolve()
        if path in self.files:
            chain = " -> ".join(p.name for p in [*self.files, path])
            raise ConfigError(f"{here}: include cycle: {chain}")
        if not path.is_file():
            raise ConfigError(f"{here}: included file '{body['file']}' not found ({path})")
        data = yamlio.load(path)
        if not isinstance(data, dict) or "tree" not in data:
            raise ConfigError(f"{path}:1:1: an included file needs 'tree:'")
        params = body.get("params") or {}
        tree = _substitute(data["tree"], params, str(path))
        self.files.append(path)
        try:
            return self.node(tree, data, "tree")
        finally:
            self.files.pop()

    def _children(self, items: Any, here: str) -> list[py_trees.behaviour.Behaviour]:
        if not isinstance(items, list) or not items:
            raise ConfigError(f"{here}: expected a list of child nodes")
        return [self.node(child, items, i) for i, child in enumerate(items)]

    def composite(self, kind: str, body: Any, spec: Any, here: str) -> py_trees.behaviour.Behaviour:
        options: dict[str, Any] = {}
        if isinstance(body, dict):
            options = dict(body)
            own = {"parallel": ("memory", "policy"), "any_order": ("clear", "restartable")}
            allowed = ("children", "name", *own.get(kind, ("memory",)))
            for k in options:
                if k not in allowed:
                    raise ConfigError(f"{yamlio.where(body, k)}: unknown option '{k}' for "
                                      f"{kind}; options are: {', '.join(allowed)}")
            children = self._children(options.get("children"), yamlio.where(body, "children")
                                      or here)
        else:
            children = self._children(body, here)
        name = self._name(kind, options.get("name"))
        if kind == "any_order":
            clear = options.get("clear", CLEAR)
            if isinstance(clear, bool) or not isinstance(clear, int | float) or clear <= 0:
                raise ConfigError(f"{yamlio.where(body, 'clear')}: any_order's clear is a "
                                  f"distance in metres (a positive number), got {clear!r}")
            restartable = options.get("restartable", False)
            if not isinstance(restartable, bool):
                raise ConfigError(f"{yamlio.where(body, 'restartable')}: any_order's restartable "
                                  f"is true or false, got {restartable!r}")
            return AnyOrder(name, children, float(clear), restartable)
        if kind == "sequence":
            return py_trees.composites.Sequence(name, bool(options.get("memory", True)), children)
        if kind in ("selector", "fallback"):
            return py_trees.composites.Selector(name, bool(options.get("memory", True)), children)
        policy = options.get("policy", "all")
        policies = {"all": py_trees.common.ParallelPolicy.SuccessOnAll,
                    "one": py_trees.common.ParallelPolicy.SuccessOnOne}
        if policy not in policies:
            raise ConfigError(f"{yamlio.where(body, 'policy')}: unknown parallel policy "
                              f"'{policy}'; policies are: all, one")
        return py_trees.composites.Parallel(name, policies[policy](), children)

    def decorator(self, kind: str, body: Any, here: str) -> py_trees.behaviour.Behaviour:
        if not isinstance(body, dict) or "child" not in body:
            raise ConfigError(f"{here}: {kind} needs 'child:' (the node it decorates)")
        params = {"retry": "times", "repeat": "times", "timeout": "seconds"}.get(kind)
        allowed = ["child", "name"] + ([params] if params else [])
        for k in body:
            if k not in allowed:
                raise ConfigError(f"{yamlio.where(body, k)}: unknown option '{k}' for {kind}; "
                                  f"options are: {', '.join(allowed)}")
        child = self.node(body["child"], body, "child")
        name = self._name(kind, body.get("name"))
        if params is not None:
            value = body.get(params)
            if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
                raise ConfigError(f"{yamlio.where(body, params) or here}: {kind} needs "
                                  f"'{params}:' a positive number")
        if kind == "retry":
            return py_trees.decorators.Retry(name, child, int(body["times"]))
        if kind == "repeat":
            return py_trees.decorators.Repeat(name, child, int(body["times"]))
        if kind == "timeout":
            return SimTimeout(name, child, float(body["seconds"]))
        if kind == "inverter":
            return py_trees.decorators.Inverter(name, child)
        if kind == "force_success":
            return py_trees.decorators.FailureIsSuccess(name, child)
        return py_trees.decorators.SuccessIsFailure(name, child)

    def skill(self, kind: str, body: Any, here: str) -> py_trees.behaviour.Behaviour:
        if kind not in self.registry.skills:
            close = difflib.get_close_matches(str(kind), list(self.registry.skills) +
                                              list(COMPOSITES + DECORATORS), n=3)
            hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ";"
            raise ConfigError(f"{here}: unknown node '{kind}'{hint} skills are: "
                              f"{', '.join(sorted(self.registry.skills))}")
        if body is None:
            body = {}
        if not isinstance(body, dict):
            raise ConfigError(f"{here}: the parameters of '{kind}' are a mapping "
                              f"(name: value), got {body!r}")
        params = {k: v for k, v in body.items() if k != "name"}
        try:
            skill = self.registry.get(kind)(self._name(kind, body.get("name")), **params)
        except FlexbtError as exc:
            raise ConfigError(f"{here}: {exc}") from None
        self.skills.append((skill, body, here))
        return skill


def _substitute(node: Any, params: dict[str, Any], source: str) -> Any:
    """Replace ``${name}`` in strings with the include's parameters, keeping YAML positions."""
    if isinstance(node, str):
        keys = re.findall(r"\$\{(\w+)\}", node)
        for key in keys:
            if key not in params:
                raise ConfigError(f"{source}: '${{{key}}}' has no value; the include gives: "
                                  f"{', '.join(params) or '(nothing)'}")
        if len(keys) == 1 and node == f"${{{keys[0]}}}":
            return params[keys[0]]  # the value itself, typed
        return re.sub(r"\$\{(\w+)\}", lambda m: str(params[m.group(1)]), node)
    if isinstance(node, dict):
        out = type(node)()
        for attr in ("source", "line", "column", "key_marks", "value_marks"):
            if hasattr(node, attr):
                setattr(out, attr, getattr(node, attr))
        for k, v in node.items():
            out[k] = _substitute(v, params, source)
        return out
    if isinstance(node, list):
        out = type(node)(_substitute(v, params, source) for v in node)
        for attr in ("source", "line", "column", "item_marks"):
            if hasattr(node, attr):
                setattr(out, attr, getattr(node, attr))
        return out
    return node
