"""FleetCoordinator: what the robots of one cell share, ticked with them.

It keeps the resources (who holds which place, who queues for it), the traffic claims, and who
waits for whom. A cycle of waiting robots is a deadlock: it is found the tick it closes and
broken at once by asking one robot of the cycle (the one that waited least; ties by fleet
order) to drive aside, to its parking spot or the nearest free spot off the others' way. Robots'
poses come from their own readings, as a fleet adapter shares them.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.fleet.resources import ResourceTable
from flexbt.fleet.traffic import TrafficGrid, TrafficOptions
from flexbt.motion.obstacle import Obstacle
from flexbt.scene.spec import SceneSpec
from flexbt.sim.robot_handle import RobotHandle

WAIT_KINDS = ("traffic", "resource")
_ARM_PADDING = 0.05  # m around another robot's body, for the arm planner
_BODY_HEIGHT = 1.45  # m: a robot's body up to its mast head


@dataclass
class Wait:
    """A robot waiting: for a resource or for the way, on which robots, since when."""

    robot: str
    kind: str            # traffic | resource
    what: str            # the resource, or where the robot wants to go
    blockers: tuple[str, ...]
    since: float
    traffic_s: float = 0.0   # of it, time the way was held by robots not at work
    seen: float = 0.0        # when it was last noted

    def describe(self) -> str:
        who = ", ".join(self.blockers) or "nobody"
        if self.kind == "resource":
            return f"waiting for {self.what}: held by {who}"
        return f"waiting for the way to {self.what}: {who} in the way"


@dataclass
class WaitRecord:
    """A finished wait, for the campaign's figures."""

    robot: str
    kind: str
    what: str
    seconds: float
    traffic_s: float  # of it, waiting on the way while no blocker was at work


@dataclass(frozen=True)
class FleetOptions:
    """The fleet's rules: traffic grid, and how long a robot may wait before its skill fails."""

    traffic: TrafficOptions = field(default_factory=TrafficOptions)
    max_wait_s: float = 60.0       # s of simulated time waiting for one thing, then failure
    retry_detour_s: float = 2.0    # s between tries at a way around the robots in the way
    detour_time: float = 0.3       # s of planning for a way around

    def __post_init__(self) -> None:
        if self.max_wait_s <= 0 or self.retry_detour_s <= 0 or self.detour_time <= 0:
            raise FlexbtError("fleet options: max_wait_s, retry_detour_s and detour_time must "
                              "be positive")


def _padded(name: str, kind: int, size: np.ndarray, pos: np.ndarray,
            quat: np.ndarray) -> Obstacle | None:
    """A MuJoCo geom as an obstacle, grown by the arm padding (None: a shape with no
    counterpart)."""
    geom, p = mujoco.mjtGeom, _ARM_PADDING
    where = (tuple(float(v) for v in pos), tuple(float(v) for v in quat))
    if kind == geom.mjGEOM_CAPSULE:
        return Obstacle(name, "capsule", (float(size[0]) + p, 2 * float(size[1])), *where)
    if kind == geom.mjGEOM_CYLINDER:
        return Obstacle(name, "cylinder", (float(size[0]) + p, 2 * float(size[1]) + 2 * p),
                        *where)
    if kind == geom.mjGEOM_BOX:
        return Obstacle(name, "box", tuple(2 * float(s) + 2 * p for s in size), *where)
    if kind == geom.mjGEOM_SPHERE:
        return Obstacle(name, "sphere", (float(size[0]) + p,), *where)
    return None


def footprint_radius(handle: RobotHandle) -> float:
    """Half the base's diagonal: the disk a base covers turning on the spot."""
    base = handle.spec.base
    if base is None:
        raise FlexbtError(f"robot '{handle.instance}' has no mobile base: a fleet robot drives")
    return 0.5 * math.hypot(*base.footprint)


class FleetCoordinator:
    """The cell's resources, traffic and waits, for the robots of ``handles``."""

    def __init__(self, handles: dict[str, RobotHandle], scene: SceneSpec,
                 clock: Callable[[], float], parking: dict[str, tuple[float, float, float]],
                 options: FleetOptions = FleetOptions()) -> None:
        self.handles = handles
        self.order = list(handles)
        self.scene = scene
        self.clock = clock
        self.options = options
        self.parking = dict(parking)
        self.resources = ResourceTable({n: loc.capacity for n, loc in scene.locations.items()
                                        if loc.is_resource})
        self.traffic = TrafficGrid({r: footprint_radius(h) for r, h in handles.items()},
                                   options.traffic)
        self.driving: set[str] = set()
        self.stopped: set[str] = set()     # broken down or halted: it will not move again
        self.waits: dict[str, Wait] = {}
        self.records: list[WaitRecord] = []
        self.yield_to: dict[str, tuple[str, ...]] = {}  # robot asked to drive aside: for whom
        self.wanted: dict[str, np.ndarray] = {}  # a waiting robot's way (fixtures only)
        self.deadlocks: list[tuple[float, tuple[str, ...]]] = []
        self._ticks = 0
        for robot, handle in handles.items():
            conflicts = self.traffic.hold(robot, handle.base_pose())
            if conflicts:
                raise FlexbtError(f"robot '{robot}' starts overlapping {', '.join(conflicts)}: "
                                  "give each robot its own parking spot")

    # --- waiting ----------------------------------------------------------------------------------
    def wait(self, robot: str, kind: str, what: str, blockers: list[str]) -> Wait:
        """Note that ``robot`` waits (again) and for whom; the wait as it stands."""
        now = self.clock()
        current = self.waits.get(robot)
        if current is None or (current.kind, current.what) != (kind, what):
            self.end_wait(robot)
            current = self.waits[robot] = Wait(robot, kind, what, tuple(blockers), now, 0.0, now)
        if kind == "traffic" and not self._at_work(current.blockers):
            current.traffic_s += now - current.seen
        current.seen = now
        current.blockers = tuple(blockers)
        return current

    def _at_work(self, robots: tuple[str, ...]) -> bool:
        """Every one of them is working at a place (not driving, not waiting, not stopped)."""
        return bool(robots) and all(r not in self.driving and r not in self.waits and
                                    r not in self.stopped for r in robots)

    def end_wait(self, robot: str) -> None:
        wait = self.waits.pop(robot, None)
        self.yield_to.pop(robot, None)
        if wait is not None:
            self.records.append(WaitRecord(robot, wait.kind, wait.what,
                                           self.clock() - wait.since, wait.traffic_s))

    def waited(self, robot: str) -> float:
        wait = self.waits.get(robot)
        return 0.0 if wait is None else self.clock() - wait.since

    # --- each tick --------------------------------------------------------------------------------
    def tick(self) -> None:
        """Give back the cells behind driving robots; find a deadlock and break it."""
        self._ticks += 1
        if self._ticks % self.options.traffic.progress_every == 0:
            for robot in sorted(self.driving):
                self.traffic.progress(robot, self.handles[robot].base_pose())
        cycle = self.cycle()
        if cycle and not any(r in self.yield_to for r in cycle):
            self.deadlocks.append((self.clock(), cycle))
            self._break(cycle)

    def cycle(self) -> tuple[str, ...] | None:
        """A cycle of robots each waiting for the next (none: None)."""
        for start in self.order:
            path: list[str] = []
            robot: str | None = start
            while robot is not None and robot in self.waits and robot not in path:
                path.append(robot)
                robot = next((b for b in self.waits[robot].blockers if b in self.waits), None)
            if robot is not None and robot in path:
                return tuple(path[path.index(robot):])
        return None

    def _break(self, cycle: tuple[str, ...]) -> None:
        """The robot of the cycle that waited least drives aside (ties: the later in the
        fleet's order), to let the others through."""
        victim = min(cycle, key=lambda r: (-self.waits[r].since, -self.order.index(r)))
        self.yield_to[victim] = tuple(r for r in cycle if r != victim)

    # --- what a robot's planners see of the others ---------------------------------------------
    def obstacles_for(self, robot: str) -> list[Obstacle]:
        """The other robots' bodies (their footprints, padded, up to the mast head) where they
        are now: obstacles for this robot's arm planner."""
        out = []
        for other, handle in self.handles.items():
            if other == robot:
                continue
            x, y, yaw = handle.base_pose()
            length, width = handle.spec.base.footprint
            out.append(Obstacle(f"robot/{other}", "box",
                                (length + 2 * _ARM_PADDING, width + 2 * _ARM_PADDING,
                                 _BODY_HEIGHT), (float(x), float(y), _BODY_HEIGHT / 2),
                                (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))))
            for k, shape in enumerate(handle.arm_shapes()):
                padded = _padded(f"robot/{other}/arm{k}", *shape)
                if padded is not None:
                    out.append(padded)
        return out

    def aside_poses(self, robot: str) -> list[np.ndarray]:
        """Where ``robot`` may drive to get out of the way: its parking spot, then the others'
        free spots and the cell's work poses nobody holds, nearest first."""
        here = self.handles[robot].base_pose()
        spots = [np.array(self.parking[robot])] if robot in self.parking else []
        rest = [np.array(p) for r, p in self.parking.items() if r != robot]
        rest += [np.array(loc.base_pose) for n, loc in self.scene.locations.items()
                 if loc.is_resource and not self.resources.holders[n]]
        rest.sort(key=lambda p: float(np.hypot(*(p[:2] - here[:2]))))
        return spots + rest

    def state_of(self, robot: str) -> str:
        if robot in self.stopped:
            return "stopped"
        if robot in self.waits:
            return "waiting"
        return "driving" if robot in self.driving else "working"

    def stop(self, robot: str) -> list[str]:
        """A robot that halts for good (broken down, its tree over): it gives back every
        resource and holds only the floor it stands on."""
        self.end_wait(robot)
        self.driving.discard(robot)
        self.stopped.add(robot)
        self.traffic.hold(robot, self.handles[robot].base_pose())
        return self.resources.release_all(robot)
