"""People in the model: capsule bodies moved by the simulation along their paths.

Each person is two mocap bodies: the body (legs, pelvis, trunk, head, the left arm hanging) and the
right arm, which swings from hanging down to pointing at what the person reaches for. Sizes are an
adult's (about ISO 7250's 50th percentile: 1.75 m tall, 0.45 m across the shoulders). Every geom
is named ``person/<name>/<part>`` and each part belongs to an ISO/TS 15066 body region
(:data:`PART_REGIONS`), whose force limits the safety layer compares contacts with. People collide
with robots only (collision bit 2): they walk through nothing else, and nothing else pushes them.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbt.errors import ConfigError
from flexbt.scene.people import ARM_LENGTH, SHOULDER, PersonSpec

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


def check_paths(scene: mujoco.MjModel, people: tuple[PersonSpec, ...]) -> None:
    """People walk round fixtures, not through them (they would appear from inside a table,
    where no scanner sees them): each path, every 5 cm, must be clear of the scene's geoms by a
    person's half width (rays down from above the person's head)."""
    data = mujoco.MjData(scene)
    mujoco.mj_forward(scene, data)
    geom = np.zeros(1, np.int32)
    ring = [(0.0, 0.0)] + [(_BODY_RADIUS * np.cos(a), _BODY_RADIUS * np.sin(a))
                           for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
    for person in people:
        for i, (a, b) in enumerate(zip(person.path, person.path[1:] or person.path, strict=False)):
            steps = max(1, int(np.hypot(b.xy[0] - a.xy[0], b.xy[1] - a.xy[1]) / 0.05))
            for t in np.linspace(0.0, 1.0, steps + 1):
                x, y = np.add(a.xy, t * np.subtract(b.xy, a.xy))
                for dx, dy in ring:
                    dist = mujoco.mj_ray(scene, data, np.array([x + dx, y + dy, 2.0]),
                                         np.array([0.0, 0.0, -1.0]), None, 1, -1, geom)
                    if dist >= 0 and scene.geom_type[geom[0]] != _GEOM.mjGEOM_PLANE:
                        name = scene.geom(int(geom[0])).name or scene.body(
                            int(scene.geom_bodyid[geom[0]])).name
                        raise ConfigError(
                            f"person '{person.name}': the path between waypoints {i} and "
                            f"{i + 1} runs through '{name}' at ({x:.2f}, {y:.2f}); people walk "
                            "round fixtures: add a waypoint to go round it")


def let_robots_touch_people(model: mujoco.MjModel, prefixes: tuple[str, ...]) -> None:
    """Give the robots' collision geoms the people's collision bit (no other pair changes:
    nothing else in a model has it)."""
    for g in range(model.ngeom):
        b = int(model.geom_bodyid[g])
        if model.body(b).name.startswith(prefixes) and (model.geom_contype[g] or
                                                         model.geom_conaffinity[g]):
            model.geom_contype[g] |= PERSON_BIT
            model.body_contype[b] |= PERSON_BIT  # the broad phase filters bodies first


class PeopleMotion:
    """Where every person's two bodies are at given times: the simulation's side of people."""

    def __init__(self, model: mujoco.MjModel, people: tuple[PersonSpec, ...]) -> None:
        self.people = people
        self._mocap = [(int(model.body_mocapid[model.body(f"person/{p.name}").id]),
                        int(model.body_mocapid[model.body(f"person/{p.name}/arm").id]))
                       for p in people]
        self.nmocap = model.nmocap

    def poses(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mocap positions (n x nmocap x 3) and quaternions (n x nmocap x 4) at ``times``."""
        n = len(times)
        pos, quat = np.zeros((n, self.nmocap, 3)), np.zeros((n, self.nmocap, 4))
        quat[:, :, 0] = 1.0
        for person, (body, arm) in zip(self.people, self._mocap, strict=True):
            xy, yaw, reach, point = person.poses(times)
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
        pos, quat = self.poses(np.array([time]))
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
