"""FleetSession: a live world with several robots, commands addressed to one of them.

"r2: pick up the red cup", "robot 2, go to the tray" and "二号机器人把红色杯子放到托盘上" go to
the named robot; a command that names none goes to the robot best placed for it (nearest to where it
starts work; ties to the fleet's order). Each robot keeps its own session (what it holds, what it
believes, what "it" means); one command runs at a time while the others stand (holding their
floor and their places), under the fleet's traffic and resources.
"""

from __future__ import annotations

import re
import tempfile

import numpy as np

from flexbt.errors import FlexbtError, UnknownNameError
from flexbt.events import EventBus
from flexbt.fleet.coordinator import FleetCoordinator
from flexbt.language.lexicon import Lexicon
from flexbt.language.parse import Parse
from flexbt.language.parser import CommandParser
from flexbt.language.session import CommandSession
from flexbt.robot.spec import DEFAULT_ROBOT, load_robot_spec
from flexbt.scene.spec import load_scene_spec
from flexbt.sim import World
from flexbt.sim.builder import RobotPlacement
from flexbt.sim.robot_world import RobotWorld
from flexbt.trees.context import skill_context
from flexbt.trees.executive import Executive
from flexbt.trees.registry import SkillRegistry

DEFAULT_FLEET_SCENE = "fleet_cell"
_NUMBERS = {"one": 1, "two": 2, "three": 3, "four": 4, "一": 1, "二": 2, "两": 2, "三": 3,
            "四": 4}
_ADDRESS = (
    re.compile(r"^\s*(?P<name>[a-z][a-z0-9_]*)\s*[:：,，]\s*(?P<rest>.+)$", re.I),
    re.compile(r"^\s*robot\s+(?P<num>\d+|one|two|three|four)\s*[:：,，]?\s*(?P<rest>.+)$", re.I),
    re.compile(r"^\s*(?P<num>[一二两三四1-9])\s*号\s*(?:机器人)?\s*[:：,，]?\s*(?P<rest>.+)$"),
    re.compile(r"^\s*机器人\s*(?P<num>[一二两三四1-9])\s*号?\s*[:：,，]?\s*(?P<rest>.+)$"),
)


class RobotSession(CommandSession):
    """One robot's command session inside a fleet session's world."""

    def __init__(self, fleet: FleetSession, name: str) -> None:
        # not CommandSession.__init__: the world, the parser and the lexicon are the fleet's
        self.fleet, self.name = fleet, name
        self.registry = fleet.registry
        self.handle = fleet.world.robots[name]
        self.events = EventBus()
        self.world = RobotWorld(fleet.world, self.handle, self.events)  # type: ignore[assignment]
        self.robot_name, self.scene_name = self.handle.spec.name, fleet.scene_name
        self.rate = fleet.rate
        self.lexicon, self.parser = fleet.lexicon, fleet.parser
        self.last_command, self.last_steps = "", []
        self.last_mission = None
        self.executive = None
        self._tmp = tempfile.TemporaryDirectory()
        self.reset_robot()

    def reset(self, seed: int | None = None) -> None:
        self.fleet.reset(seed)

    def reset_robot(self) -> None:
        """After the fleet's world was reset: a fresh context for this robot."""
        self.seed = self.fleet.seed
        self.context = skill_context(self.fleet.world, self.handle, self.events)
        self.context.fleet = self.fleet.coordinator
        self.context.motion.others = lambda: self.fleet.coordinator.obstacles_for(self.name)
        self.referents, self.place = [], None
        self.at = self._location_of_robot()
        self.history = []

    def start(self, parse: Parse, observers: list | None = None) -> Executive:
        executive = super().start(parse, observers)
        executive.observers.append(lambda ex: self.fleet.coordinator.tick())
        return executive

    def close(self) -> None:
        self._tmp.cleanup()


class FleetSession:
    """``robots`` robots (r1, r2, ...) at the scene's parking spots, one live world."""

    def __init__(self, robots: int, scene: str = DEFAULT_FLEET_SCENE, seed: int = 0,
                 registry: SkillRegistry | None = None, rate: float = 50.0,
                 robot: str = DEFAULT_ROBOT) -> None:
        spec = load_scene_spec(scene)
        spots = list(spec.parking)
        if not 1 <= robots <= len(spots):
            raise FlexbtError(f"--robots {robots}: scene '{spec.name}' has {len(spots)} parking "
                              f"spots, so 1 to {len(spots)} robots")
        self.registry = registry or SkillRegistry.default()
        self.scene_name, self.rate, self.seed = scene, rate, seed
        config = load_robot_spec(robot)
        self.world = World(scene=spec, fleet=[
            RobotPlacement(f"r{k + 1}", config, spec.parking[spots[k]]) for k in range(robots)])
        self.lexicon = Lexicon.build(self.world.scene, set(self.registry.skills))
        self.parser = CommandParser(self.lexicon)
        self._reset_world(seed)
        self.robots = {name: RobotSession(self, name) for name in self.world.robots}

    def _reset_world(self, seed: int | None) -> None:
        self.seed = self.seed if seed is None else seed
        self.world.reset(self.seed)
        starts = {n: tuple(h.base_pose()) for n, h in self.world.robots.items()}
        self.coordinator = FleetCoordinator(self.world.robots, self.world.scene,
                                            lambda: self.world.time, starts)

    def reset(self, seed: int | None = None) -> None:
        self._reset_world(seed)
        for session in self.robots.values():
            session.reset_robot()

    # --- whom a command is for --------------------------------------------------------------------
    def address(self, text: str) -> tuple[str | None, str]:
        """The robot a command names (None: it names none) and the command without it."""
        for pattern in _ADDRESS:
            m = pattern.match(text)
            if m is None:
                continue
            groups = m.groupdict()
            if "name" in groups:
                if groups["name"] not in self.robots:
                    continue  # "pick up the cup, then ...": not an address
                return groups["name"], groups["rest"]
            num = groups["num"]
            index = int(num) if num.isdigit() else _NUMBERS[num.lower()]
            name = f"r{index}"
            if name not in self.robots:
                raise UnknownNameError("robot", name, self.robots)
            return name, groups["rest"]
        return None, text

    def best_for(self, parse: Parse) -> str:
        """The robot nearest to where the command's work starts (its first place), holding
        nothing when the command picks; ties to the fleet's order."""
        where = self._first_place(parse)
        picks = any(s.skill == "grasp" for s in parse.steps)
        def cost(name: str) -> tuple[float, int]:
            session = self.robots[name]
            busy = 1 if picks and session.context.held else 0
            xy = session.handle.base_pose()[:2]
            dist = 0.0 if where is None else float(np.hypot(*(xy - where)))
            return busy * 1e3 + dist, list(self.robots).index(name)
        return min(self.robots, key=cost)

    def _first_place(self, parse: Parse) -> np.ndarray | None:
        scene = self.world.scene
        for step in parse.steps:
            for value in step.args.values():
                if not isinstance(value, str):
                    continue
                if value in scene.locations and scene.locations[value].base_pose is not None:
                    return np.array(scene.locations[value].base_pose[:2])
                if value in scene.spawn:  # an object: the station it was set out on
                    region = scene.spawn_regions[scene.spawn[value]]
                    loc = scene.locations[region.location]
                    if loc.base_pose is not None:
                        return np.array(loc.base_pose[:2])
        return None

    def close(self) -> None:
        for session in self.robots.values():
            session.close()
        self.world.close()
