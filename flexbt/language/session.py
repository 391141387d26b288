"""CommandSession: one live world that commands run on, one after another, keeping its state
(what the robot holds, what it believes, where it stands) between them."""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from flexbt.language.lexicon import Lexicon
from flexbt.language.mission import mission_text
from flexbt.language.parse import Parse, Step
from flexbt.language.parser import CommandParser
from flexbt.language.view import SceneView
from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import DEFAULT_SCENE
from flexbt.sim import World
from flexbt.trees.context import skill_context
from flexbt.trees.executive import Executive, RunResult
from flexbt.trees.loader import Mission, load_mission
from flexbt.trees.registry import SkillRegistry


@dataclass(frozen=True)
class Ran:
    """A command of the session, as it ran."""

    text: str
    steps: list[Step]
    outcome: str        # done, failed, interrupted
    source: str         # the mission text it ran as
    ticks: int


class CommandSession:
    """A live world and a parser for commands typed or spoken into it (``flexbt do``, the
    shell)."""

    def __init__(self, robot: str = DEFAULT_ROBOT, scene: str = DEFAULT_SCENE, seed: int = 0,
                 registry: SkillRegistry | None = None, rate: float = 50.0) -> None:
        self.registry = registry or SkillRegistry.default()
        self.world = World(robot, scene)
        self.robot_name, self.scene_name = robot, scene
        self.rate = rate
        self.lexicon = Lexicon.build(self.world.scene, set(self.registry.skills))
        self.parser = CommandParser(self.lexicon)
        self.referents: list[str] = []
        self.place: str | None = None     # the location named last ("put it there")
        self.last_command = ""
        self.last_steps: list[Step] = []
        self.last_mission: Mission | None = None
        self.executive: Executive | None = None
        self._tmp = tempfile.TemporaryDirectory()
        self.reset(seed)

    # --- state -----------------------------------------------------------------------------------
    def reset(self, seed: int | None = None) -> None:
        self.seed = self.seed if seed is None else seed
        self.world.reset(self.seed)
        self.context = skill_context(self.world)
        self.referents = []
        self.place = None
        self.at: str | None = self._location_of_robot()
        self.history: list[Ran] = []  # the commands run since the reset

    def _location_of_robot(self) -> str | None:
        xy = self.world.robot.base_pose()
        for name, loc in self.world.scene.locations.items():
            dist = loc.base_distance(xy)
            if dist is not None and dist < 0.1:
                return name
        return None

    def view(self) -> SceneView:
        wm = self.context.perception.world_model if self.context.perception else None
        return SceneView(self.world.scene, wm, self.context.held, self.at, self.referents,
                         self.place)

    # --- commands --------------------------------------------------------------------------------
    def parse(self, text: str) -> Parse:
        return self.parser.parse(text, self.view())

    def mission_text(self, parse: Parse, name: str = "command") -> str:
        return mission_text(parse.steps, parse.text, self.robot_name, self.scene_name,
                            self.seed, name)

    def build(self, parse: Parse) -> Mission:
        """The command's tree, checked (as a .tree file would be) before anything moves."""
        text = self.mission_text(parse)
        path = Path(self._tmp.name) / "command.tree"
        return load_mission(path, self.registry, text=text)

    def start(self, parse: Parse, observers: list[Any] | None = None) -> Executive:
        mission = self.build(parse)
        self.last_command, self.last_steps, self.last_mission = parse.text, parse.steps, mission
        self.executive = Executive(mission, self.world, rate=self.rate,
                                   context=self.context)
        self.executive.observers.extend(observers or [])
        return self.executive

    def finish(self, parse: Parse, result: RunResult) -> None:
        """After a run: what the next command's "it" means, and where the robot is now."""
        self.referents = list(parse.referents)
        self.place = parse.place or self.place
        self.at = self._location_of_robot()
        outcome = "interrupted" if result.interrupted else ("done" if result.ok else "failed")
        source = self.last_mission.text if self.last_mission is not None else ""
        self.history.append(Ran(parse.text, list(parse.steps), outcome, source, result.ticks))

    def session_text(self) -> str:
        """Every command that completed since the reset, as one mission that replays them from
        that reset; those that failed or were interrupted are named in a comment, left out."""
        done = [(r.text, r.steps) for r in self.history if r.outcome == "done"]
        steps = [s for _, ss in done for s in ss]
        command = " / ".join(t for t, _ in done) or "(no command completed)"
        text = mission_text(steps, command, self.robot_name, self.scene_name, self.seed,
                            "session")
        left = [f"# left out ({r.outcome}): {r.text.strip()}\n" for r in self.history
                if r.outcome != "done"]
        return "".join(left) + text

    def completed(self) -> int:
        """How many commands since the reset ran to the end."""
        return sum(r.outcome == "done" for r in self.history)

    def prelude(self) -> list[dict[str, Any]]:
        """The commands since the reset as a recording keeps them: what a re-simulation of the
        next one replays first to reach the state it starts from."""
        return [{"text": r.text, "source": r.source, "ticks": r.ticks,
                 "interrupted": r.outcome == "interrupted"} for r in self.history]

    def close(self) -> None:
        self.world.close()
        self._tmp.cleanup()
