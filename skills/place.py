"""place: put the held object on or in a location, at a free spot; release and retreat."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from flexbt.events import WorldModelEvent
from flexbt.motion.frames import DOWN
from flexbt.motion.pipeline import ArmMotion
from flexbt.skill import MotionStatus, Param, Steps, StepsSkill

from .manipulation import LIFT_AT_LEAST, believed_shape, hold_lost

APPROACH = 0.10   # m above the place pose for the approach and the retreat
DROP = 0.01       # m above the surface at release, as perceived
TOUCH = 0.03      # m of the descent done slowly, guarded: it stops on contact
TOUCH_FORCE = 4.0   # N at the wrist that counts as the part touching down
TOUCH_SPEED = 0.1   # of the arm's configured speed, for the guarded descent
GAP = 0.012       # m kept between the object and the others the robot knows of
EDGE = 0.06       # m kept from the edges (walls) of the place
MAX_SPOTS = 12    # free spots tried for reach
HAND_ROOM = 0.08  # m more kept from the object named in clear_of (room for the hand around it)
LOOK_TILT = 0.8   # rad: the head's tilt for the look at the place (as perceive's)
LOOK_SETTLE = 0.5  # s for the head to reach it


class Place(StepsSkill):
    """The ``place`` skill: put the held object on or in a location (tray, bin_a, station_b, ...),
    then let go."""

    NAME = "place"
    DOC = "put the held object on or in a location (tray, bin_a, station_b, ...), then let go"
    PARAMS = (Param("on", str, doc="a surface or container location", names="place"),
              Param("clear_of", str, "", "an object to leave room around (for the hand to grasp "
                    "it later)", names="object"))
    TIME_LIMIT = 40.0

    def start(self) -> None:
        self.steps: Steps | None = None
        self.reason = ""
        ctx = self.ctx
        if ctx.held is None:
            self.reason = "not holding anything"
            return
        scene = ctx.scene
        target = self.params["on"]
        if target not in scene.locations or scene.locations[target].center is None:
            places = [n for n, loc in scene.locations.items() if loc.center is not None]
            self.reason = f"unknown place '{target}'; places are: {', '.join(sorted(places))}"
            return
        self.loc = scene.locations[target]
        self.surface_z = self.loc.center[2]
        self.pre = None
        self.released = ""
        self.looked_at = ctx.time
        if self._looks():
            ctx.robot.set_head(0.0, LOOK_TILT)
        self.tried: list[np.ndarray] = []   # spots whose way down could not be planned
        self.steps = self._steps()
        self.feedback_message = f"placing {ctx.held} on {target}"

    def _steps(self, first: str = "") -> Steps:
        """The place's steps, from ``first`` on (all of them by default)."""
        ctx = self.ctx
        s = Steps(ctx, [])
        s.steps = [
            ("check the hold", self._still_held),
            ("look", self._look),
            ("choose a spot", self._choose),
            ("approach", s.move(lambda: ctx.motion.plan_to_pose(ctx.robot.state(), self.pre))),
            ("descend", s.move(lambda: ctx.motion.plan_cartesian(
                ctx.robot.state(), [0, 0, -1], APPROACH - TOUCH), unplanned=self._next_spot)),
            # the last part slowly, stopping where the part touches down (a force-guarded
            # place: a surface higher than perceived is met gently, not pushed into)
            ("touch down", s.move(lambda: ctx.motion.plan_cartesian(
                ctx.robot.state(), [0, 0, -1], TOUCH, TOUCH_SPEED),
                guard=TOUCH_FORCE, unplanned=self._next_spot)),
            ("check the hold at touch-down", self._still_held),
            ("release", s.gripper(self._release_width())),
            ("detach", self._detach),
            ("retreat", s.move(self._plan_retreat)),
        ]
        if first:
            s.index = [name for name, _ in s.steps].index(first)
        return s

    def _next_spot(self, reason: str) -> MotionStatus | str:
        """Where the way down to the spot cannot be planned from where the arm is, the next
        free spot (as MoveIt's place tries its place locations in turn): the spot is chosen
        with the hand clear at the planned pose, and the arm, tracking its path a millimetre
        off it, can start the line down where the hand would brush a neighbour
        (crowded_station seed 55: the touch-down met a cup beside the spot)."""
        if len(self.tried) + 1 >= MAX_SPOTS:
            return reason
        self.tried.append(self.pre.translation[:2].copy())
        self.steps = self._steps("choose a spot")
        return MotionStatus.RUNNING

    def _still_held(self) -> str | None:
        """Is the part still between the jaws? One that slipped out on the way (the fingers
        closed on nothing) is no longer held, and the place fails saying so: before, it
        went through the motions and reported the part placed (visitors seed 94 at 554dbcf:
        the cup lay on the floor)."""
        ctx = self.ctx
        why = hold_lost(ctx)
        if why is None:
            return None
        name = ctx.held
        ctx.motion.checker.detach(name)
        ctx.held = None
        return f"{name} is no longer in the hand: {why} (it was held at " \
               f"{ctx.held_width * 1000:.0f} mm)"

    def _looks(self) -> bool:
        """A robot with a head looks at the place first: what stands there, and what the
        robot has not seen yet, is in the way of a spot (a part set down on a cup it did not
        know of pushes it over)."""
        return self.ctx.robot.spec.head is not None and self.ctx.perception is not None

    def _look(self) -> MotionStatus | None:
        if not self._looks():
            return None
        if self.ctx.time - self.looked_at < LOOK_SETTLE:
            return MotionStatus.RUNNING
        self.ctx.perception.look("head")
        return None

    def _choose(self) -> str | None:
        """The first free spot the arm reaches, from what the robot knows now."""
        ctx, target = self.ctx, self.params["on"]
        z = self.surface_z + ctx.held_drop + DROP
        spots = self._free_spots(self.loc)
        if not spots:
            return f"no free spot on {target}"
        state = ctx.robot.state()
        for spot in spots[:MAX_SPOTS]:
            self.pre = self._reachable(state, spot, z)
            if self.pre is not None:
                return None
        return f"no free spot on {target} within the arm's reach from here"

    def _reachable(self, state, spot: np.ndarray, z: float) -> pin.SE3 | None:
        """The pose above ``spot`` (the tool turned as IK finds it there) from which the hand,
        going straight down to ``z``, sets the part down clear of the perceived objects."""
        motion = self.ctx.motion
        pre = motion.solve_ik(state, pin.SE3(DOWN, np.array([spot[0], spot[1], z + APPROACH])),
                              True)
        if not pre.success:
            return None
        q = motion.configuration(state)
        q[motion.model.arm_idx] = pre.q_arm
        rot = motion.model.frame_pose(q, motion.model.spec.tcp).rotation
        if not motion.solve_ik(state, pin.SE3(rot, np.array([spot[0], spot[1], z]))).success:
            return None
        return pin.SE3(rot, np.array([spot[0], spot[1], z + APPROACH]))

    def _release_width(self) -> float:
        """Open just enough to let go: a full opening can push a finger into a wall."""
        spec = believed_shape(self.ctx, self.ctx.held)
        return min(self.ctx.robot.spec.gripper.open_width, spec.grasp.width + 0.024)

    def _free_spots(self, loc) -> list[np.ndarray]:
        """Grid points clear of known objects: a container's from its centre out, a surface's
        nearest the robot first (a shelf is reached at its front)."""
        wm = self.ctx.perception.world_model if self.ctx.perception else None
        db = self.ctx.scene.objects
        mine = believed_shape(self.ctx, self.ctx.held).footprint_radius
        keep = self.params["clear_of"]
        others = [(o.position[:2], db.get(o.name).footprint_radius + mine + GAP
                   + (HAND_ROOM if o.name == keep else 0.0))
                  for o in (wm.objects.values() if wm else []) if o.name != self.ctx.held]
        cx, cy = loc.center[:2]
        hx, hy = (np.array(loc.half_extents) - EDGE).clip(0.0)
        grid = [np.array([cx + dx, cy + dy]) for dx in np.linspace(-hx, hx, 7)
                for dy in np.linspace(-hy, hy, 7)]
        base = self.ctx.robot.base_pose()[:2]
        if loc.kind == "container":
            grid.sort(key=lambda p: float(np.hypot(p[0] - cx, p[1] - cy)))
        else:
            grid.sort(key=lambda p: float(np.linalg.norm(p - base)))
        free = [p for p in grid if all(np.linalg.norm(p - o) >= room for o, room in others)
                and all(np.linalg.norm(p - t) > 1e-6 for t in self.tried)]
        kept = wm.objects.get(keep) if wm and keep else None
        if kept is None or keep not in db.objects:
            return free
        # a part set down between the robot and the object it makes room for hides it from the
        # head camera (a lying cup behind it, seen in part, was not recognised): those last
        sight = db.get(keep).footprint_radius + mine + GAP
        return sorted(free, key=lambda p: _in_line(p, base, kept.position[:2], sight))

    def _plan_retreat(self) -> ArmMotion:
        """Straight up from the part just let go: the pads may start touching it (its believed
        box, padded, is where they are), as MoveIt lets a retreat touch what was released."""
        ctx, scene = self.ctx, self.ctx.motion.scene
        if scene is None or not self.released:
            return ctx.motion.plan_cartesian(ctx.robot.state(), [0, 0, 1], APPROACH,
                                             at_least=LIFT_AT_LEAST)
        with scene.allowing(self.released):
            return ctx.motion.plan_cartesian(ctx.robot.state(), [0, 0, 1], APPROACH,
                                             at_least=LIFT_AT_LEAST)

    def _detach(self) -> str | None:
        ctx = self.ctx
        self.released = ctx.held or ""
        if ctx.held is not None:
            ctx.motion.checker.detach(ctx.held)
            if ctx.perception is not None:
                spec = believed_shape(ctx, ctx.held)
                spot = np.array([*self.pre.translation[:2],
                                 self.surface_z + spec.height / 2])
                ctx.perception.world_model.put(ctx.held, spot, ctx.time)
                ctx.events.emit(WorldModelEvent(ctx.perception.world_model, [ctx.held]))
            ctx.held = None
        return None

    def label(self) -> str:
        return f"place on {self.params['on']}"

    def done(self) -> str:
        return f"placed on {self.params['on']}"


def _in_line(p: np.ndarray, eye: np.ndarray, target: np.ndarray, width: float) -> bool:
    """Is ``p`` within ``width`` of the line of sight from ``eye`` to ``target``, before it?"""
    ray = target - eye
    length = float(np.linalg.norm(ray))
    if length < 1e-9:
        return False
    along = float(np.dot(p - eye, ray)) / length
    return 0.0 < along < length and float(np.linalg.norm(p - eye - along * ray / length)) < width


SKILLS = [Place]
