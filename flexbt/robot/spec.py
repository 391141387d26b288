"""RobotSpec: what a robot is, read from its YAML config beside the model file.

The YAML names the parts (base, arm, gripper, head, cameras, TCP frame), the motion limits that a
model file cannot carry (velocity, acceleration, jerk) and named poses. Joint position limits come
from the model file itself, so they are written once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, FlexbtError, ModelError, UnknownNameError
from flexbt.paths import builtin_configs, resolve_config, robots_dir
from flexbt.robot.hand import HandSpec
from flexbt.robot.model_file import INERTIA_CHOICES, compile_spec, load_mjspec, locate, model_format

DEFAULT_ROBOT = "flexmm"  # the one place that names the default robot
ADDED_GRIPPER = "gripper"  # the jaw servo the world adds where the model has none
_TOP_KEYS = ("name", "description", "model", "root_body", "package_dirs", "srdf", "base", "arm",
             "gripper", "head", "tcp", "cameras", "named_poses", "head_poses", "servo", "motion",
             "inertia", "force_torque", "mount", "hand")


@dataclass(frozen=True)
class BaseSpec:
    """Holonomic planar base: x, y, yaw joints driven by velocity actuators."""

    joints: tuple[str, str, str]
    actuators: tuple[str, str, str]
    velocity_limits: tuple[float, float, float]
    acceleration_limits: tuple[float, float, float]
    footprint: tuple[float, float]


@dataclass(frozen=True)
class ArmSpec:
    """The arm: its joints and actuators, and its motion limits."""

    joints: tuple[str, ...]
    actuators: tuple[str, ...] | None  # None: the world adds position servos
    velocity_limits: tuple[float, ...]
    acceleration_limits: tuple[float, ...]
    jerk_limits: tuple[float, ...]
    lower: tuple[float, ...] = ()
    upper: tuple[float, ...] = ()

    @property
    def dof(self) -> int:
        return len(self.joints)


@dataclass(frozen=True)
class GripperSpec:
    """Parallel jaws: their joints and actuator, the opening and force, the finger pads, and the
    links of the hand (what a held thing may touch)."""

    joints: tuple[str, ...]
    actuator: str
    open_width: float
    max_force: float
    pads: tuple[str, ...] = ()
    links: tuple[str, ...] = ()   # the hand's bodies: the palm and the fingers
    added: bool = False  # no actuator in the model (a URDF's jaws): the world adds a servo

    @property
    def per_joint(self) -> float:
        """What one finger joint moves for a unit of width (the jaws share the opening)."""
        return 1.0 / len(self.joints)


@dataclass(frozen=True)
class HeadSpec:
    """A pan-tilt head: its joints and actuators."""

    joints: tuple[str, ...]
    actuators: tuple[str, ...]


@dataclass(frozen=True)
class CameraMount:
    """A camera the config adds to a link (a URDF has none): its pose on the link (MuJoCo's
    camera axes: it looks along -z, +y up) and its vertical field of view."""

    link: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]  # w, x, y, z
    fovy: float


@dataclass(frozen=True)
class CameraSpec:
    """A robot camera: its role (head, wrist), name in the model, image size and depth, and
    where the config mounts it (None: the model has it)."""

    role: str
    name: str
    width: int
    height: int
    depth: bool
    mount: CameraMount | None = None


@dataclass(frozen=True)
class ServoSpec:
    """Gains of the position servos added for a model that has no actuators (URDF)."""

    kp: float | tuple[float, ...] = 400.0   # one for every arm joint, or one per joint
    kv: float | tuple[float, ...] = 40.0

    def gains(self, joint: int) -> tuple[float, float]:
        """The gains of arm joint ``joint``."""
        kp = self.kp if isinstance(self.kp, float) else self.kp[joint]
        kv = self.kv if isinstance(self.kv, float) else self.kv[joint]
        return kp, kv


@dataclass(frozen=True)
class MountSpec:
    """Where a fixed-base arm stands in the cell: its root's pose in the world (on a station,
    say) and the scene locations it works at from there (it never drives)."""

    at: tuple[float, float, float]
    yaw: float = 0.0
    reaches: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if len(self.at) != 3 or not all(np.isfinite(self.at)) or not np.isfinite(self.yaw):
            raise ConfigError(f"mount: at must be three finite numbers (x, y, z) and yaw finite; "
                              f"got at={self.at}, yaw={self.yaw}")

    @property
    def quat(self) -> tuple[float, float, float, float]:
        """The root's orientation (w, x, y, z): a turn about the vertical."""
        return (float(np.cos(self.yaw / 2)), 0.0, 0.0, float(np.sin(self.yaw / 2)))


@dataclass(frozen=True)
class RobotSpec:
    """What a robot is: its parts, frames, cameras, limits and named poses, read from its YAML
    config."""

    name: str
    description: str
    config_path: Path
    model_path: Path
    root_body: str
    arm: ArmSpec
    tcp: str
    base: BaseSpec | None = None
    gripper: GripperSpec | None = None
    head: HeadSpec | None = None
    cameras: dict[str, CameraSpec] = field(default_factory=dict)
    named_poses: dict[str, tuple[float, ...]] = field(default_factory=dict)
    head_poses: dict[str, tuple[float, ...]] = field(default_factory=dict)
    package_dirs: tuple[Path, ...] = ()
    srdf_path: Path | None = None
    servo: ServoSpec = ServoSpec()
    motion_config: Path | None = None
    inertia: str = "as_written"   # or repaired, from_geometry (the config's inertia:)
    force_torque: tuple[str, str] | None = None  # the wrist sensor's force and torque sensors
    mount: MountSpec | None = None  # a fixed-base arm's place in the cell (None: the scene's)
    hand: HandSpec | None = None  # an MJCF hand the config bolts onto the arm (None: its own)

    @property
    def model_format(self) -> str:
        return model_format(self.model_path)

    def camera(self, role_or_name: str) -> CameraSpec:
        for cam in self.cameras.values():
            if role_or_name in (cam.role, cam.name):
                return cam
        raise UnknownNameError("camera", role_or_name, self.cameras, str(self.config_path))

    def named_pose(self, name: str) -> np.ndarray:
        if name not in self.named_poses:
            raise UnknownNameError("named pose", name, self.named_poses, str(self.config_path))
        return np.array(self.named_poses[name])

    def summary(self) -> dict[str, object]:
        dof = self.arm.dof + (3 if self.base else 0) + (len(self.head.joints) if self.head else 0)
        return {
            "name": self.name,
            "description": self.description,
            "dof": dof,
            "arm_dof": self.arm.dof,
            "mobile": self.base is not None,
            "gripper": self.gripper is not None,
            "cameras": sorted(self.cameras),
            "named_poses": sorted(self.named_poses),
        }


def available_robots() -> dict[str, Path]:
    """Built-in robots: ``robots/<name>/<name>.yaml``."""
    return builtin_configs(robots_dir())


def resolve_robot(name_or_path: str) -> Path:
    """A built-in robot's name, or the path of a robot config YAML."""
    return resolve_config("robot", name_or_path, robots_dir())


def load_robot_spec(name_or_path: str | Path) -> RobotSpec:
    """Read and validate a robot config against its model file."""
    path = resolve_robot(str(name_or_path))
    data = yamlio.load(path)
    top = Section(data, "robot", str(path))
    top.check_keys(_TOP_KEYS)
    model_path = _locate(top, "model", path.parent)
    package_dirs = tuple(locate(p, path.parent) for p in top.strs("package_dirs", ()))
    inertia = top.str("inertia", "as_written")
    if inertia not in INERTIA_CHOICES:
        raise top.error("inertia", f"unknown inertia '{inertia}'; choices are: "
                        f"{', '.join(INERTIA_CHOICES)}")
    hand = _read_hand(top, path.parent)
    mjspec = load_mjspec(model_path, package_dirs or (model_path.parent,), inertia)
    if hand is not None:
        try:
            hand.attach(mjspec)
        except FlexbtError as exc:
            raise top.error("hand", str(exc)) from None
    model = compile_spec(mjspec, model_path)
    names = _ModelNames(model, str(path))
    arm = _read_arm(top, names)
    spec = RobotSpec(
        name=top.str("name"),
        description=top.str("description", ""),
        config_path=path,
        model_path=model_path,
        root_body=names.body(top, "root_body", top.str("root_body", names.first_body())),
        arm=arm,
        tcp=names.frame(top, "tcp", top.str("tcp")),
        base=_read_base(top, names),
        gripper=_read_gripper(top, names),
        head=_read_head(top, names),
        cameras=_read_cameras(top, names),
        named_poses=_read_poses(top, "named_poses", arm.lower, arm.upper),
        head_poses=_read_poses(top, "head_poses", *names.limits(top, "head")),
        package_dirs=package_dirs or (model_path.parent,),
        srdf_path=_locate(top, "srdf", path.parent) if top.has("srdf") else None,
        servo=_read_servo(top),
        motion_config=(path.parent / top.str("motion")).resolve() if top.has("motion") else None,
        inertia=inertia,
        force_torque=_read_force_torque(top, names),
        mount=_read_mount(top),
        hand=hand,
    )
    if spec.mount is not None and spec.base is not None:
        raise top.error("mount", "a robot with a base: drives to its locations and cannot be "
                        "mounted; remove mount: (a fixed arm) or base: (a mobile one)")
    return spec


def _locate(top: Section, key: str, base: Path) -> Path:
    """The file a config field names: relative to the config, or a ``package://`` path."""
    try:
        return locate(top.str(key), base)
    except ModelError as exc:
        raise top.error(key, str(exc)) from None


def _read_hand(top: Section, base: Path) -> HandSpec | None:
    """``hand: {model: FILE.xml, at: LINK, pos: [x, y, z], quat: [w, x, y, z], prefix: hand/}``:
    an MJCF hand bolted onto the arm's link (its names then carry the prefix)."""
    sec = top.section("hand", required=False)
    if sec is None:
        return None
    sec.check_keys(("model", "at", "pos", "quat", "prefix"))
    path = _locate(sec, "model", base)
    if not path.is_file() or model_format(path) != "mjcf":
        raise sec.error("model", f"'{path}': a hand is an MJCF file (.xml) that exists")
    pos, quat = sec.numbers("pos", 3, (0.0, 0.0, 0.0)), sec.numbers("quat", 4, (1.0, 0.0, 0.0, 0.0))
    prefix = sec.str("prefix", "hand/")
    if not prefix:
        raise sec.error("prefix", "a prefix for the hand's names (MuJoCo's attach needs one), "
                        "such as hand/")
    if not all(np.isfinite(pos)):
        raise sec.error("pos", "expected three finite numbers (metres)")
    if abs(float(np.linalg.norm(quat)) - 1.0) > 1e-6:
        raise sec.error("quat", "expected a unit quaternion (w, x, y, z)")
    return HandSpec(path, sec.str("at"), pos, quat, prefix)  # type: ignore[arg-type]


def _read_mount(top: Section) -> MountSpec | None:
    """``mount: {at: [x, y, z], yaw: rad, reaches: [LOCATION, ...]}``: a fixed-base arm's root
    in the world, and the locations it works at from there (checked against the scene)."""
    sec = top.section("mount", required=False)
    if sec is None:
        return None
    sec.check_keys(("at", "yaw", "reaches"))
    at, yaw = sec.numbers("at", 3), sec.number("yaw", 0.0)
    for key, values in (("at", at), ("yaw", (yaw,))):
        if not all(np.isfinite(values)):
            raise sec.error(key, "expected finite numbers (metres; yaw in radians)")
    return MountSpec(at=at, yaw=yaw, reaches=sec.strs("reaches", ()))  # type: ignore[arg-type]


def _read_force_torque(top: Section, names: _ModelNames) -> tuple[str, str] | None:
    """``force_torque: {force: SENSOR, torque: SENSOR}``: a wrist force/torque sensor, two
    MuJoCo sensors of the model (force and torque at one site)."""
    if not top.has("force_torque"):
        return None
    sec = Section(top.mapping("force_torque"), "force_torque", top.source)
    sec.check_keys(("force", "torque"))
    force, torque = sec.str("force"), sec.str("torque")
    for key, name, kind in (("force", force, "mjSENS_FORCE"), ("torque", torque, "mjSENS_TORQUE")):
        sensors = [s for s, t in names.sensors if t == getattr(mujoco.mjtSensor, kind)]
        names._check(sec, key, f"{key} sensor", name, sensors)
    return force, torque


class _ModelNames:
    """Names defined in the compiled model, for checking the config against it."""

    def __init__(self, model: mujoco.MjModel, source: str) -> None:
        self.model = model
        self.source = source
        obj = mujoco.mjtObj
        self.joints = [model.joint(i).name for i in range(model.njnt)]
        self.actuators = [model.actuator(i).name for i in range(model.nu)]
        self.cameras = [model.camera(i).name for i in range(model.ncam)]
        self.bodies = [model.body(i).name for i in range(1, model.nbody)]
        self.sites = [model.site(i).name for i in range(model.nsite)]
        self.geoms = [model.geom(i).name for i in range(model.ngeom)]
        self.sensors = [(model.sensor(i).name, int(model.sensor_type[i]))
                        for i in range(model.nsensor)]
        self._obj = obj

    def first_body(self) -> str:
        return self.bodies[0]

    def _check(self, sec: Section, key: str, kind: str, name: str, valid: list[str]) -> str:
        if name not in valid:
            raise ConfigError(f"{sec._pos(None, key)}{UnknownNameError(kind, name, valid)}")
        return name

    def joint(self, sec: Section, key: str, name: str) -> str:
        return self._check(sec, key, "joint", name, self.joints)

    def actuator(self, sec: Section, key: str, name: str) -> str:
        return self._check(sec, key, "actuator", name, self.actuators)

    def camera(self, sec: Section, key: str, name: str) -> str:
        return self._check(sec, key, "camera", name, self.cameras)

    def body(self, sec: Section, key: str, name: str) -> str:
        return self._check(sec, key, "body", name, self.bodies)

    def geom(self, sec: Section, key: str, name: str) -> str:
        return self._check(sec, key, "geom", name, self.geoms)

    def frame(self, sec: Section, key: str, name: str) -> str:
        return self._check(sec, key, "frame (site or body)", name, self.sites + self.bodies)

    def joint_range(self, name: str) -> tuple[float, float]:
        jid = self.model.joint(name).id
        if not self.model.jnt_limited[jid]:
            return (-np.inf, np.inf)
        lo, hi = (float(v) for v in self.model.jnt_range[jid])
        return _meant(lo), _meant(hi)

    def limits(self, top: Section, part: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
        sec = top.section(part, required=False)
        if sec is None:
            return (), ()
        ranges = [self.joint_range(j) for j in sec.strs("joints") if j in self.joints]
        return tuple(r[0] for r in ranges), tuple(r[1] for r in ranges)


def _meant(limit: float) -> float:
    """A limit written a little inside a multiple of pi (3.14159 for pi, as URDFs often have
    it) is that multiple: otherwise a state at pi would be out of its limits. Never narrowed."""
    for turn in (np.pi, 2 * np.pi):
        if turn - _PI_SLACK < abs(limit) < turn:
            return float(np.copysign(turn, limit))
    return limit


_PI_SLACK = 1e-4  # rad


def _joint_list(sec: Section, key: str, names: _ModelNames, length: int | None = None
                ) -> tuple[str, ...]:
    joints = sec.strs(key)
    if length is not None and len(joints) != length:
        raise sec.error(key, f"expected {length} joints, got {len(joints)}")
    for j in joints:
        names.joint(sec, key, j)
    return joints


def _read_arm(top: Section, names: _ModelNames) -> ArmSpec:
    sec = top.section("arm")
    assert sec is not None
    sec.check_keys(("joints", "actuators", "velocity_limits", "acceleration_limits",
                    "jerk_limits"))
    joints = _joint_list(sec, "joints", names)
    n = len(joints)
    actuators = None
    if sec.has("actuators"):
        actuators = sec.strs("actuators")
        if len(actuators) != n:
            raise sec.error("actuators", f"expected {n} actuators (one per arm joint)")
        for a in actuators:
            names.actuator(sec, "actuators", a)
    ranges = [names.joint_range(j) for j in joints]
    return ArmSpec(
        joints=joints,
        actuators=actuators,
        velocity_limits=sec.numbers("velocity_limits", n, positive=True),
        acceleration_limits=sec.numbers("acceleration_limits", n, positive=True),
        jerk_limits=sec.numbers("jerk_limits", n, positive=True),
        lower=tuple(r[0] for r in ranges),
        upper=tuple(r[1] for r in ranges),
    )


def _read_base(top: Section, names: _ModelNames) -> BaseSpec | None:
    sec = top.section("base", required=False)
    if sec is None:
        return None
    sec.check_keys(("joints", "actuators", "velocity_limits", "acceleration_limits", "footprint"))
    joints = _joint_list(sec, "joints", names, 3)
    actuators = sec.strs("actuators")
    if len(actuators) != 3:
        raise sec.error("actuators", "expected 3 actuators (x, y, yaw)")
    for a in actuators:
        names.actuator(sec, "actuators", a)
    return BaseSpec(
        joints=joints,  # type: ignore[arg-type]
        actuators=actuators,  # type: ignore[arg-type]
        velocity_limits=sec.numbers("velocity_limits", 3, positive=True),  # type: ignore[arg-type]
        acceleration_limits=sec.numbers("acceleration_limits", 3,  # type: ignore[arg-type]
                                        positive=True),
        footprint=sec.numbers("footprint", 2, positive=True),  # type: ignore[arg-type]
    )


def _read_gripper(top: Section, names: _ModelNames) -> GripperSpec | None:
    sec = top.section("gripper", required=False)
    if sec is None:
        return None
    sec.check_keys(("joints", "actuator", "open_width", "max_force", "pads", "links"))
    pads = sec.strs("pads", ())
    for p in pads:
        names.geom(sec, "pads", p)
    joints = _joint_list(sec, "joints", names)
    # default: the bodies the gripper's joints move, and the one they hang from
    model = names.model
    moved = [model.body(model.jnt_bodyid[model.joint(j).id]).name for j in joints]
    parent = model.body(int(model.body(moved[0]).parentid[0])).name if moved else None
    links = sec.strs("links", tuple(([parent] if parent else []) + moved))
    for link in links:
        names.body(sec, "links", link)
    added = not sec.has("actuator")
    if added:
        _check_sliding(sec, names, joints)
    return GripperSpec(
        joints=joints,
        actuator=ADDED_GRIPPER if added else names.actuator(sec, "actuator", sec.str("actuator")),
        added=added,
        open_width=sec.number("open_width", positive=True),
        max_force=sec.number("max_force", positive=True),
        pads=pads,
        links=tuple(links),
    )


def _check_sliding(sec: Section, names: _ModelNames, joints: tuple[str, ...]) -> None:
    """The servo flexbt adds drives jaws that slide (one finger, or two sharing the opening)."""
    model = names.model
    if names.actuators and ADDED_GRIPPER in names.actuators:
        raise sec.error("actuator", f"the model has an actuator '{ADDED_GRIPPER}': name it here")
    if not 1 <= len(joints) <= 2:
        raise sec.error("joints", f"flexbt adds a jaw servo for one or two sliding finger "
                        f"joints, not {len(joints)}: give the model an actuator and name it in "
                        "gripper.actuator")
    for j in joints:
        if model.jnt_type[model.joint(j).id] != mujoco.mjtJoint.mjJNT_SLIDE:
            raise sec.error("joints", f"finger joint '{j}' turns: flexbt adds a jaw servo for "
                            "sliding fingers only; give the model an actuator and name it in "
                            "gripper.actuator")


def _read_head(top: Section, names: _ModelNames) -> HeadSpec | None:
    sec = top.section("head", required=False)
    if sec is None:
        return None
    sec.check_keys(("joints", "actuators"))
    joints = _joint_list(sec, "joints", names)
    actuators = sec.strs("actuators")
    if len(actuators) != len(joints):
        raise sec.error("actuators", f"expected {len(joints)} actuators (one per head joint)")
    for a in actuators:
        names.actuator(sec, "actuators", a)
    return HeadSpec(joints=joints, actuators=actuators)


def _read_cameras(top: Section, names: _ModelNames) -> dict[str, CameraSpec]:
    cams = {}
    for role, data in top.mapping("cameras", {}).items():
        sec = Section(data, f"robot.cameras.{role}", top.source)
        sec.check_keys(("name", "width", "height", "depth", "link", "pos", "xyaxes", "fovy"))
        mount = _read_camera_mount(sec, names) if sec.has("link") else None
        name = sec.str("name", f"{role}_camera")
        if mount is None:
            names.camera(sec, "name", name)
        elif name in names.cameras:
            raise sec.error("name", f"the model has a camera '{name}' already: name another, "
                            "or leave link: out to use the model's")
        cams[role] = CameraSpec(
            role=role,
            name=name,
            width=sec.int("width", 640),
            height=sec.int("height", 480),
            depth=sec.bool("depth", True),
            mount=mount,
        )
    return cams


def _read_camera_mount(sec: Section, names: _ModelNames) -> CameraMount:
    """``link: BODY, pos: [x, y, z], xyaxes: [6 numbers], fovy: deg``: a camera added to a link,
    its axes as MuJoCo writes them (the image's right and up directions in the link's frame)."""
    link = names.body(sec, "link", sec.str("link"))
    pos = sec.numbers("pos", 3, (0.0, 0.0, 0.0))
    axes = np.array(sec.numbers("xyaxes", 6, (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)))
    x, y = axes[:3], axes[3:]
    if np.linalg.norm(x) < 1e-9 or np.linalg.norm(y - x * (x @ y) / (x @ x)) < 1e-9:
        raise sec.error("xyaxes", "the image's right and up axes must be two independent "
                        "directions")
    x = x / np.linalg.norm(x)
    y = y - x * (x @ y)
    y = y / np.linalg.norm(y)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.column_stack((x, y, np.cross(x, y))).ravel())
    fovy = sec.number("fovy", 60.0, positive=True)
    if fovy >= 180:
        raise sec.error("fovy", f"a field of view under 180 degrees, not {fovy:g}")
    return CameraMount(link, pos, tuple(float(v) for v in quat), fovy)  # type: ignore[arg-type]


def _read_poses(top: Section, key: str, lower: tuple[float, ...], upper: tuple[float, ...]
                ) -> dict[str, tuple[float, ...]]:
    poses = {}
    sec = Section(top.mapping(key, {}), f"robot.{key}", top.source)
    for name in sec.data:
        q = sec.numbers(name, len(lower))
        for i, (v, lo, hi) in enumerate(zip(q, lower, upper, strict=True)):
            if not lo <= v <= hi:
                raise sec.error(name, f"value {i} ({v}) is outside the joint range [{lo}, {hi}]")
        poses[name] = q
    return poses


def _read_servo(top: Section) -> ServoSpec:
    sec = top.section("servo", required=False)
    if sec is None:
        return ServoSpec()
    sec.check_keys(("kp", "kv"))
    dof = len(top.section("arm").raw("joints") or ())
    out = []
    for key in ("kp", "kv"):
        raw = sec.raw(key)
        if isinstance(raw, list):
            values = sec.numbers(key, dof)
            if min(values) <= 0:
                raise sec.error(key, f"every {key} must be positive, got {list(values)}")
            out.append(tuple(float(v) for v in values))
        else:
            out.append(sec.number(key, positive=True))
    return ServoSpec(kp=out[0], kv=out[1])
