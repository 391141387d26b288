"""Build one MuJoCo model from a scene, its robots and its objects.

The scene file holds the fixtures; each robot is attached at the scene's mount frame under the
prefix ``<instance>/`` (so a second robot is one more attach); objects from the object database get
a free joint, a collision primitive and an AprilTag plate on their top face.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np

from flexbt.errors import ConfigError, UnknownNameError
from flexbt.robot.model_file import compile_spec, load_mjspec
from flexbt.robot.spec import RobotSpec
from flexbt.scene.objects import ObjectSpec
from flexbt.scene.people import PersonSpec
from flexbt.scene.spec import SceneSpec
from flexbt.sim.people import add_people, let_robots_touch_people

_TAG_CELL_PX = 16  # texture pixels per tag cell
_GEOM = mujoco.mjtGeom


@dataclass(frozen=True)
class RobotPlacement:
    """A robot to attach to a scene, under its instance name."""

    instance: str
    spec: RobotSpec
    start: tuple[float, float, float] | None = None  # base pose at reset (None: the scene's)

    @property
    def prefix(self) -> str:
        return f"{self.instance}/"


def build_model(scene: SceneSpec, robots: list[RobotPlacement],
                people: tuple[PersonSpec, ...] = ()) -> mujoco.MjModel:
    world = load_mjspec(scene.model_path)
    for placement in robots:
        _attach_robot(world, scene, placement)
    if scene.objects is not None:
        for name in scene.spawn:
            body = _add_object(world, scene.objects.get(name), scene.objects.colours)
            if name in scene.defects:
                _add_marks(body, scene.objects.get(name))
    add_people(world, people)
    model = compile_spec(world, scene.model_path)
    if people:
        let_robots_touch_people(model, tuple(p.prefix for p in robots))
    return model


def _attach_robot(world: mujoco.MjSpec, scene: SceneSpec, placement: RobotPlacement) -> None:
    spec = placement.spec
    robot = load_mjspec(spec.model_path, spec.package_dirs, spec.inertia)
    if spec.hand is not None:
        spec.hand.attach(robot)
    _add_missing_servos(robot, spec)
    if spec.gripper is not None and spec.gripper.added:
        _add_jaw_servo(robot, spec)
    for cam in spec.cameras.values():
        if cam.mount is not None:
            robot.body(cam.mount.link).add_camera(name=cam.name, pos=list(cam.mount.pos),
                                                  quat=list(cam.mount.quat),
                                                  fovy=cam.mount.fovy)
    if spec.model_format == "urdf":
        for a, b in unchecked_link_pairs(spec):
            robot.add_exclude(bodyname1=a, bodyname2=b)
    root = robot.body(spec.root_body)
    if root is None:
        raise ConfigError(f"{spec.config_path}: root body '{spec.root_body}' not in the model")
    frame = _mount_frame(world, scene, spec)
    frame.attach_body(root, placement.prefix, "")


def _mount_frame(world: mujoco.MjSpec, scene: SceneSpec, spec: RobotSpec) -> mujoco.MjsFrame:
    """Where the robot's root goes: its config's ``mount:`` (a fixed arm on a station), else
    the scene's mount frame."""
    if spec.mount is not None:
        for name in spec.mount.reaches:
            if name not in scene.locations:
                raise ConfigError(f"{spec.config_path}: mount.reaches: "
                                  f"{UnknownNameError('location', name, scene.locations)} "
                                  f"(in scene '{scene.name}')")
        return world.worldbody.add_frame(pos=list(spec.mount.at), quat=list(spec.mount.quat))
    frame = world.frame(scene.robot_mount)
    if frame is None:
        frames = [f.name for f in world.frames]
        raise ConfigError(f"{scene.config_path}: robot mount frame '{scene.robot_mount}' not in "
                          f"{scene.model_path.name}; frames are: {', '.join(frames) or '(none)'}")
    return frame


_UNCHECKED: dict[tuple[str, str], tuple[tuple[str, str], ...]] = {}


def unchecked_link_pairs(spec: RobotSpec) -> tuple[tuple[str, str], ...]:
    """The pairs of links with collision shapes that the planner does not check against each
    other (adjacent, disabled by the SRDF, touching by design, never near), for MuJoCo to leave
    out too: a URDF's links that touch by design (a telescoping torso, wheels in their wells)
    would otherwise jam the robot; a pair the planner checks is always collided."""
    from flexbt.robot.model import RobotModel
    from flexbt.robot.self_pairs import self_collision_pairs

    key = (str(spec.config_path), str(spec.model_path))
    if key in _UNCHECKED:
        return _UNCHECKED[key]
    robot = RobotModel(spec)
    objs, frames = robot.collision_model.geometryObjects, robot.model.frames
    link = [frames[o.parentFrame].name for o in objs]
    checked = {frozenset((link[i], link[j])) for i, j in self_collision_pairs(robot)}
    links = sorted(set(link))
    _UNCHECKED[key] = tuple((a, b) for a, b in itertools.combinations(links, 2)
                            if frozenset((a, b)) not in checked)
    return _UNCHECKED[key]


def _add_missing_servos(robot: mujoco.MjSpec, spec: RobotSpec) -> None:
    """A model without arm actuators (a URDF) gets PD position servos from the config gains,
    with gravity, joint friction and viscous damping compensated as a torque-controlled arm's
    firmware does (a URDF's <dynamics> figures are a simulator's guess, often far above what
    its light wrist joints' servos could overcome)."""
    if spec.arm.actuators is not None:
        return
    for body in robot.bodies:
        body.gravcomp = 1.0
    for joint in spec.arm.joints:
        j = robot.joint(joint)
        j.damping, j.frictionloss = np.zeros_like(j.damping), 0.0
    for k, joint in enumerate(spec.arm.joints):
        act = robot.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        kp, kv = spec.servo.gains(k)
        act.set_to_position(kp=kp, kv=kv)


JAW_KP, JAW_KV = 4000.0, 20.0  # the jaw servo's gains, as flexmm's (light fingers)


def _add_jaw_servo(robot: mujoco.MjSpec, spec: RobotSpec) -> None:
    """A URDF's sliding fingers get what flexmm's MJCF has: a tendon of their mean opening, a
    joint equality that moves them together (a URDF's mimic), and a force-limited position
    servo on the tendon (``set_gripper`` sets its force limit)."""
    g = spec.gripper
    assert g is not None
    tendon = robot.add_tendon(name=f"{g.actuator}_split")
    for joint in g.joints:
        tendon.wrap_joint(joint, g.per_joint)
        j = robot.joint(joint)
        j.damping, j.frictionloss = np.zeros_like(j.damping), 0.0
    coupled = any(eq.type == mujoco.mjtEq.mjEQ_JOINT and {eq.name1, eq.name2} == set(g.joints)
                  for eq in robot.equalities)  # MuJoCo reads a URDF's <mimic> as one
    if len(g.joints) == 2 and not coupled:
        robot.add_equality(type=mujoco.mjtEq.mjEQ_JOINT, name1=g.joints[0], name2=g.joints[1],
                           data=[0.0, 1.0] + [0.0] * (mujoco.mjNEQDATA - 2), solref=[0.005, 1])
    act = robot.add_actuator(name=g.actuator, target=tendon.name,
                             trntype=mujoco.mjtTrn.mjTRN_TENDON)
    act.set_to_position(kp=JAW_KP, kv=JAW_KV)
    act.ctrlrange = [0.0, g.open_width * g.per_joint]
    act.ctrllimited = 1
    act.forcerange = [-g.max_force, g.max_force]
    act.forcelimited = 1


def tag_texture(tag_id: int) -> np.ndarray:
    """RGB image of an AprilTag 36h11 marker with a one-cell white quiet zone."""
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
    marker = cv2.aruco.generateImageMarker(dictionary, tag_id, 8 * _TAG_CELL_PX)
    marker = cv2.copyMakeBorder(marker, *([_TAG_CELL_PX] * 4), cv2.BORDER_CONSTANT, value=255)
    return np.ascontiguousarray(np.repeat(marker[:, :, None], 3, axis=2))


def _add_marks(body: mujoco.MjsBody, obj: ObjectSpec) -> None:
    """A flawed part: dark marks on its sides (for the eye only; no contact, no mass)."""
    h = obj.height
    if obj.shape == "box":
        hx, hy = obj.size[0] / 2, obj.size[1] / 2
        faces = [((hx + 4e-4, 0, 0), (4e-4, hy * 0.5, h * 0.15)),
                 ((-hx - 4e-4, 0, 0), (4e-4, hy * 0.5, h * 0.15)),
                 ((0, hy + 4e-4, 0), (hx * 0.5, 4e-4, h * 0.15)),
                 ((0, -hy - 4e-4, 0), (hx * 0.5, 4e-4, h * 0.15))]
    else:
        r = obj.size[0] / 2
        faces = [((r * np.cos(a), r * np.sin(a), 0), (0.004, 0.004, h * 0.15))
                 for a in np.linspace(0, 2 * np.pi, 6, endpoint=False)]
    for pos, size in faces:
        body.add_geom(type=_GEOM.mjGEOM_BOX, pos=pos, size=size, rgba=[0.06, 0.05, 0.05, 1],
                      contype=0, conaffinity=0, mass=0, group=1)


def _add_object(world: mujoco.MjSpec, obj: ObjectSpec, colours: dict) -> mujoco.MjsBody:
    rgba = [*colours[obj.colour], 1.0]
    body = world.worldbody.add_body(name=obj.name)
    body.add_freejoint(name=obj.name)
    common = dict(rgba=rgba, mass=obj.mass, friction=[1.0, 0.01, 0.001], condim=4,
                  solref=[0.004, 1.0], solimp=[0.95, 0.99, 0.001, 0.5, 2.0])
    if obj.shape == "box":
        half = [s / 2 for s in obj.size]
        body.add_geom(name=obj.name, type=_GEOM.mjGEOM_BOX, size=half, **common)
        top = half[2]
        room = min(half[0], half[1])
    else:
        radius, height = obj.size[0] / 2, obj.size[1]
        body.add_geom(name=obj.name, type=_GEOM.mjGEOM_CYLINDER, size=[radius, height / 2, 0],
                      **common)
        top = height / 2
        room = radius / np.sqrt(2.0)
        if obj.shape == "cup":  # a handle, for the eye only
            body.add_geom(name=f"{obj.name}_handle", type=_GEOM.mjGEOM_CAPSULE,
                          fromto=[radius, 0, height * 0.25, radius + 0.012, 0, -height * 0.25],
                          size=[0.006, 0, 0], rgba=rgba, contype=0, conaffinity=0, mass=0,
                          group=1)
    if obj.tag is not None:
        tex_name = f"tag36h11_{obj.tag}"
        if world.texture(tex_name) is None:
            img = tag_texture(obj.tag)
            tex = world.add_texture(name=tex_name, type=mujoco.mjtTexture.mjTEXTURE_2D,
                                    width=img.shape[1], height=img.shape[0], nchannel=3)
            tex.data = img.tobytes()
            mat = world.add_material(name=tex_name)
            mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex_name
        # The black square is 8 of the 10 cells: the plate is sized so that it matches tag_size.
        plate_half = obj.tag_size * 10 / 8 / 2
        if plate_half > room + 1e-9:
            raise ConfigError(f"object '{obj.name}': a tag of {obj.tag_size} m (plate "
                              f"{2 * plate_half:.3f} m) does not fit its top face; the largest "
                              f"tag_size is {2 * room * 8 / 10:.4f}")
        body.add_geom(name=f"{obj.name}_tag", type=_GEOM.mjGEOM_BOX,
                      size=[plate_half, plate_half, 0.0005], pos=[0, 0, top + 0.0005],
                      material=tex_name, contype=0, conaffinity=0, mass=0, group=1)
    return body
