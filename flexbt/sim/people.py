"""People in the model: capsule bodies moved by the simulation along their paths.

Each person is two mocap bodies: the body (legs, pelvis, trunk, head, the left arm hanging) and the
right arm, which swings from hanging down to pointing at what the person reaches for. Sizes are an
adult's (about ISO 7250's 50th percentile: 1.75 m tall, 0.45 m across the shoulders). Every geom
is named ``person/<name>/<part>`` and each part belongs to an ISO/TS 15066 body region
(:data:`PART_REGIONS`), whose force limits the safety layer compares contacts with. People collide
with robots only (collision bit 2): they walk through nothing else, and nothing else pushes them.
They do not walk into a robot: a person whose next steps would bring them within a body's width of
one waits where they are (their path's clock stops) until it has moved out of the way.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from flexbt.errors import ConfigError
from flexbt.scene.people import ARM_LENGTH, SHOULDER, PersonSpec, Waypoint

PERSON_BIT = 2  # collision bit that people and robots share
_GEOM = mujoco.mjtGeom
_CLOTH = [0.42, 0.44, 0.47, 1.0]   # grey workwear: no colour the robot's perception looks for
_SKIN = [0.62, 0.58, 0.55, 1.0]

# part: (capsule from, to (m, person frame; x forward, z up), radius, ISO/TS 15066 region)
_BODY = {
    "lower_leg_l": ((0, 0.1, 0.08), (0, 0.1, 0.47), 0.06, "lower_legs"),
    "lower_leg_r": ((0, -0.1, 0.08), (0, -0.1, 0.47), 0.06, "lower_legs"),
    "thigh_l": ((0, 0.1, 0.52), (0, 0.1, 0.86), 0.08, "thighs_knees"),
    "thigh_r": ((0, -0.1, 0.52), (0, -0.1, 0.86), 0.08, "thighs_knees"),
    "pelvis": ((0, -0.08, 0.95), (0, 0.08, 0.95), 0.12, "pelvis"),
    "abdomen": ((0, -0.05, 1.1), (0, 0.05, 1.1), 0.13, "abdomen"),
    "chest": ((0, -0.06, 1.27), (0, 0.06, 1.27), 0.15, "chest"),
    "shoulders": ((0, -0.16, 1.42), (0, 0.16, 1.42), 0.07, "back_shoulders"),
    "neck": ((0, 0, 1.49), (0, 0, 1.55), 0.05, "neck"),
    "head": ((0, 0, 1.64), (0, 0, 1.66), 0.1, "head"),
    "upper_arm_l": ((0, 0.22, 1.4), (0, 0.23, 1.12), 0.045, "upper_arms_elbows"),
    "forearm_l": ((0, 0.23, 1.1), (0.05, 0.23, 0.86), 0.04, "lower_arms_wrists"),
    "hand_l": ((0.05, 0.23, 0.84), (0.06, 0.23, 0.76), 0.04, "hands_fingers"),
}
# the right arm along its body's x axis from the shoulder
_UPPER, _FORE = 0.3, 0.27
_ARM = {
    "upper_arm_r": ((0, 0, 0), (_UPPER, 0, 0), 0.045, "upper_arms_elbows"),
    "forearm_r": ((_UPPER, 0, 0), (_UPPER + _FORE, 0, 0), 0.04, "lower_arms_wrists"),
    "hand_r": ((_UPPER + _FORE, 0, 0), (ARM_LENGTH - 0.04, 0, 0), 0.04, "hands_fingers"),
}
PART_REGIONS = {part: spec[3] for part, spec in (_BODY | _ARM).items()}


def add_people(world: mujoco.MjSpec, people: tuple[PersonSpec, ...]) -> None:
    """Two mocap bodies per person, at the start of their path."""
    for person in people:
        x, y = person.path[0].xy
        body = world.worldbody.add_body(name=f"person/{person.name}", mocap=True, pos=[x, y, 0])
        arm = world.worldbody.add_body(name=f"person/{person.name}/arm", mocap=True,
                                       pos=[x, y - SHOULDER[1], SHOULDER[2]])
        for parent, parts in ((body, _BODY), (arm, _ARM)):
            for part, (a, b, radius, _) in parts.items():
                parent.add_geom(name=f"person/{person.name}/{part}", type=_GEOM.mjGEOM_CAPSULE,
                                fromto=[*a, *b], size=[radius, 0, 0],
                                rgba=_SKIN if part.startswith(("head", "hand")) else _CLOTH,
                                contype=0, conaffinity=PERSON_BIT, group=0)


_BODY_RADIUS = 0.2  # m: a person's half width, kept clear of fixtures along the path


def _passes(robot: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    """Does the straight way from ``a`` to ``b`` run past the robot shape at ``robot``, within
    a body's width of it?"""
    ab = b - a
    t = float(np.clip((robot - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0))
    return t > 0.0 and float(np.linalg.norm(a + t * ab - robot)) < _KEEP_CLEAR + 2 * _BODY_RADIUS


def _fixture_on(model: mujoco.MjModel, data: mujoco.MjData, a: tuple[float, float],
               b: tuple[float, float], parked: bool = False) -> tuple[str, float, float] | None:
    """The first fixture (static, not the floor; with ``parked``, a free-standing body too,
    such as a cart where the scene file parks it: a model of the scene alone, with no robot in
    it) a person walking from ``a`` to ``b`` would walk through, with where: rays down from
    above their head every 5 cm, on a ring of a person's half width."""
    geom = np.zeros(1, np.int32)
    ring = [(0.0, 0.0)] + [(_BODY_RADIUS * np.cos(t), _BODY_RADIUS * np.sin(t))
                           for t in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
    steps = max(1, int(np.hypot(b[0] - a[0], b[1] - a[1]) / 0.05))
    for t in np.linspace(0.0, 1.0, steps + 1):
        x, y = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        for dx, dy in ring:
            dist = mujoco.mj_ray(model, data, np.array([x + dx, y + dy, 2.0]),
                                 np.array([0.0, 0.0, -1.0]), None, 1, -1, geom)
            if dist < 0:
                continue
            g = int(geom[0])
            body = int(model.geom_bodyid[g])
            if model.geom_type[g] != _GEOM.mjGEOM_PLANE and int(model.body_mocapid[body]) < 0 \
                    and (parked or int(model.body_weldid[body]) == 0):
                return model.geom(g).name or model.body(body).name, float(x), float(y)
    return None


def check_paths(scene: mujoco.MjModel, people: tuple[PersonSpec, ...]) -> None:
    """People walk round fixtures, not through them (they would appear from inside a table or
    a parked cart, where no scanner sees them): each path must keep a person's half width from
    the scene's fixtures and parked bodies (``scene``: the scene file's model, no robots)."""
    data = mujoco.MjData(scene)
    mujoco.mj_forward(scene, data)
    for person in people:
        for i, (a, b) in enumerate(zip(person.path, person.path[1:] or person.path, strict=False)):
            hit = _fixture_on(scene, data, a.xy, b.xy, parked=True)
            if hit is not None:
                name, x, y = hit
                raise ConfigError(
                    f"person '{person.name}': the path between waypoints {i} and {i + 1} runs "
                    f"through '{name}' at ({x:.2f}, {y:.2f}); people walk round fixtures: add a "
                    "waypoint to go round it")


def let_robots_touch_people(model: mujoco.MjModel, prefixes: tuple[str, ...]) -> None:
    """Give the robots' collision geoms the people's collision bit (no other pair changes:
    nothing else in a model has it)."""
    for g in range(model.ngeom):
        b = int(model.geom_bodyid[g])
        if model.body(b).name.startswith(prefixes) and (model.geom_contype[g] or
                                                         model.geom_conaffinity[g]):
            model.geom_contype[g] |= PERSON_BIT
            model.body_contype[b] |= PERSON_BIT  # the broad phase filters bodies first


_KEEP_CLEAR = 0.3  # m between a walking person's centre and a robot's shapes
_PATIENCE = 2.0    # s a person waits for a robot in their way before walking round it
_GIVE_UP = 10.0    # s after which they give up going there and walk on to the next waypoint
_DETOURS = 3       # ways round for one waypoint, then they give it up
EXIT = 3.8         # m from the centre: a person who came in (walks_in) leaves beyond this


class PeopleMotion:
    """Where every person's two bodies are at given times: the simulation's side of people."""

    def __init__(self, model: mujoco.MjModel, people: tuple[PersonSpec, ...],
                 robot_geoms: list[int] | None = None) -> None:
        self.people = list(people)
        self._mocap = [(int(model.body_mocapid[model.body(f"person/{p.name}").id]),
                        int(model.body_mocapid[model.body(f"person/{p.name}/arm").id]))
                       for p in people]
        self.nmocap = model.nmocap
        self._robot = np.array(robot_geoms or [], int)
        self._rbound = model.geom_rbound[self._robot]
        self.delay = np.zeros(len(people))  # s each person has waited for a robot
        self._waiting = np.full(len(people), np.nan)  # since when, while waiting
        self._tried = np.full(len(people), np.nan)    # the last try to walk round
        self._model = model
        self._given = tuple(people)
        self._lead = np.zeros(len(people), int)     # leading points of a path not the person's
        self._detours = np.zeros(len(people), int)  # walks round for the same next waypoint
        self._goal = np.full(len(people), -1)       # which: how many of their own points remain

    def reset(self) -> None:
        self.people = list(self._given)
        self.delay[:] = 0.0
        self._waiting[:] = np.nan
        self._lead[:], self._detours[:], self._goal[:] = 0, 0, -1

    def _remaining(self, k: int, now: float) -> tuple[Waypoint, ...]:
        """Person ``k``'s own waypoints still ahead (not a way round they are on)."""
        person = self.people[k]
        nxt = person.next_waypoint(now - self.delay[k])
        return person.path[max(nxt, int(self._lead[k])):] or person.path[-1:]

    def advance(self, data: mujoco.MjData, times: np.ndarray, dt: float
                ) -> tuple[np.ndarray, np.ndarray]:
        """Poses for the steps at ``times`` (a run of steps ``dt`` apart from now), each person
        waiting where they are if walking on would bring them against a robot."""
        if len(self._robot):
            shapes = data.geom_xpos[self._robot, :2]
            for k, person in enumerate(self.people):
                ahead = np.array([times[0], times[-1]]) - self.delay[k]
                if person.walks_in:  # where they go, not that they will be gone
                    ahead = np.minimum(ahead, person.duration)
                ends, _, _, _ = person.poses(ahead)
                here, there = ends[:1], ends[1:]
                if np.allclose(here, there, atol=1e-6):
                    continue
                gap_now = np.linalg.norm(shapes - here[0], axis=1) - self._rbound
                gap_next = np.linalg.norm(shapes - there[0], axis=1) - self._rbound
                blocked = (gap_next < _KEEP_CLEAR) & (gap_next < gap_now)
                if not blocked.any():
                    self._waiting[k] = np.nan
                    continue
                self.delay[k] += times[-1] - times[0] + dt
                if np.isnan(self._waiting[k]):
                    self._waiting[k], self._tried[k] = times[0], times[0]
                elif times[0] - self._tried[k] >= _PATIENCE:  # a try every 2 s of waiting
                    self._tried[k] = times[0]
                    robot = shapes[int(np.argmin(np.where(blocked, gap_next, np.inf)))]
                    if not self._walk_round(k, data, here[0], there[0], robot,
                                            float(times[0])) and \
                            times[0] - self._waiting[k] >= _GIVE_UP:
                        self._skip(k, data, here[0], robot, float(times[0]))
        return self.poses(times)

    def _walk_round(self, k: int, data: mujoco.MjData, here: np.ndarray, there: np.ndarray,
                    robot: np.ndarray, now: float) -> bool:
        """Person ``k`` leaves their path to pass the robot at ``robot`` on its far side from
        them (the side with no fixture in the way), then walks on to their next waypoint."""
        person, rest = self.people[k], self._remaining(k, now)
        if len(rest) == self._goal[k] and self._detours[k] >= _DETOURS:
            return False  # walked round for this one often enough: give it up instead
        u = (there - here) / max(float(np.linalg.norm(there - here)), 1e-9)
        side = np.array([-u[1], u[0]])
        if float((robot - here) @ side) > 0:
            side = -side
        ahead = float(np.linalg.norm(robot - here)) + 1.0
        for s in (side, -side):
            d1 = tuple(here + 1.1 * s)
            d2 = tuple(here + 1.1 * s + ahead * u)
            legs = [(tuple(here), d1), (d1, d2), (d2, rest[0].xy)]
            if all(_fixture_on(self._model, data, a, b) is None for a, b in legs):
                path = (Waypoint(tuple(here)), Waypoint(d1), Waypoint(d2), *rest)
                self.people[k] = dataclasses.replace(person, path=path, start=now)
                self._detours[k] = self._detours[k] + 1 if len(rest) == self._goal[k] else 1
                self._goal[k], self._lead[k] = len(rest), 3
                self.delay[k] = 0.0
                return True
        return False

    def _skip(self, k: int, data: mujoco.MjData, here: np.ndarray, robot: np.ndarray,
              now: float) -> None:
        """Person ``k`` gives up their next waypoint (a robot stands on the way to it), and
        those after it whose way runs past the same robot (they do not walk into it again, to
        wait there once more); one who came in and finds their way out blocked leaves by
        another."""
        person, given = self.people[k], self._remaining(k, now)
        rest = given[1:]
        while rest and _passes(robot, here, np.array(rest[0].xy)):
            rest = rest[1:]
        if not rest:
            out = self._other_exit(data, here, robot) if person.walks_in else ()
            rest = out[1:] or given[-1:]
        self.people[k] = dataclasses.replace(person, path=(Waypoint(tuple(here)), *rest),
                                             start=now)
        self.delay[k], self._waiting[k] = 0.0, np.nan
        self._lead[k], self._detours[k], self._goal[k] = 1, 0, -1

    def _other_exit(self, data: mujoco.MjData, here: np.ndarray, robot: np.ndarray
                    ) -> tuple[Waypoint, ...]:
        """A straight way off the floor (to ``EXIT`` of the centre) that never comes nearer
        the robot at ``robot`` and runs through no fixture, shortest first; () where none."""
        exits = []
        for ang in np.linspace(-np.pi, np.pi, 16, endpoint=False):
            u = np.array([math.cos(ang), math.sin(ang)])
            if float(u @ (here - robot)) < 0:
                continue  # would pass the robot nearer than now
            run = min((EXIT - here[i] * math.copysign(1, u[i])) / abs(u[i])
                      for i in range(2) if abs(u[i]) > 1e-9)
            exits.append(here + run * u)
        exits.sort(key=lambda p: float(np.linalg.norm(p - here)))
        for p in exits:
            if _fixture_on(self._model, data, tuple(here), tuple(p)) is None:
                return (Waypoint(tuple(here)), Waypoint((float(p[0]), float(p[1]))))
        return ()

    def poses(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mocap positions (n x nmocap x 3) and quaternions (n x nmocap x 4) at ``times``
        (each person's path clock behind by what they have waited)."""
        n = len(times)
        pos, quat = np.zeros((n, self.nmocap, 3)), np.zeros((n, self.nmocap, 4))
        quat[:, :, 0] = 1.0
        for k, (person, (body, arm)) in enumerate(zip(self.people, self._mocap, strict=True)):
            xy, yaw, reach, point = person.poses(np.asarray(times) - self.delay[k])
            pos[:, body, :2] = xy
            quat[:, body] = _yaw_quat(yaw)
            c, s = np.cos(yaw), np.sin(yaw)
            shoulder = np.stack([xy[:, 0] + c * SHOULDER[0] - s * SHOULDER[1],
                                 xy[:, 1] + s * SHOULDER[0] + c * SHOULDER[1],
                                 np.full(n, SHOULDER[2])], 1)
            pos[:, arm] = shoulder
            arm_yaw, pitch = yaw.copy(), np.full(n, -np.pi / 2)  # hanging down
            aim = ~np.isnan(point[:, 0])
            if aim.any():
                d = point[aim] - shoulder[aim]
                arm_yaw[aim] = np.arctan2(d[:, 1], d[:, 0])
                target = np.arctan2(d[:, 2], np.hypot(d[:, 0], d[:, 1]))
                pitch[aim] = -np.pi / 2 + reach[aim] * (target + np.pi / 2)
            quat[:, arm] = _quat_mul(_yaw_quat(arm_yaw), _pitch_quat(-pitch))
        return pos, quat

    def apply(self, data: mujoco.MjData, time: float) -> None:
        pos, quat = self.poses(np.array([time]))  # where they are: no waiting decided
        data.mocap_pos[:], data.mocap_quat[:] = pos[0], quat[0]


def _yaw_quat(yaw: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(yaw / 2), 0 * yaw, 0 * yaw, np.sin(yaw / 2)], 1)


def _pitch_quat(angle: np.ndarray) -> np.ndarray:
    """About y: a positive angle turns x toward -z."""
    return np.stack([np.cos(angle / 2), 0 * angle, np.sin(angle / 2), 0 * angle], 1)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a.T
    w2, x2, y2, z2 = b.T
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2],
                    1)
