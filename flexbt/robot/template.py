"""RobotTemplate: a robot config written from a model file (and its SRDF), for a person to check
and edit rather than to write from nothing, as MoveIt's setup assistant does: the arm's joint
chain and limits, the TCP frame, the gripper, named poses from the SRDF's group states, with a
comment wherever a person must decide."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from flexbt.errors import ModelError

_MOVING = ("revolute", "continuous", "prismatic")
_TCP_WORDS = ("tcp", "grasp", "tool", "ee", "end_effector", "flange")
_FINGER_WORDS = ("finger", "jaw", "gripper", "hand_", "thumb", "knuckle")


@dataclass(frozen=True)
class Joint:
    """One URDF joint: what it connects and its limits."""

    name: str
    kind: str
    parent: str
    child: str
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None


@dataclass
class RobotTemplate:
    """What a model file says of a robot, to write its config from."""

    name: str
    root: str
    arm: list[Joint]
    tcp: str
    gripper: list[Joint] = field(default_factory=list)
    poses: dict[str, list[float]] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    pose_notes: dict[str, str] = field(default_factory=dict)
    servo: tuple[list[float], list[float]] | None = None  # per-joint kp, kv (None: defaults)
    inertia_note: str = ""   # why the config computes inertias from geometry ("": it does not)

    @classmethod
    def from_urdf(cls, path: Path, srdf: Path | None = None) -> RobotTemplate:
        try:
            root = ET.parse(path).getroot()
        except (ET.ParseError, OSError) as exc:
            raise ModelError(f"{path}: not a readable URDF ({exc})") from None
        # the robot's own joints and links (a <transmission> names joints too)
        joints = [_joint(j) for j in root.findall("joint")]
        links = [link.get("name", "") for link in root.findall("link")]
        children = {j.child for j in joints}
        base = next((link for link in links if link not in children), links[0] if links else "")
        if base == "world":  # MuJoCo makes a link named world its worldbody: root at its child
            base = next((j.child for j in joints if j.parent == "world"), base)
        chain = _longest_chain(base, joints)
        # the jaws: every moving joint named like a finger (they branch off the arm's end)
        grip = [j for j in joints if j.kind in _MOVING and any(
            w in j.name.lower() for w in _FINGER_WORDS)]
        arm = [j for j in chain if j not in grip and j.kind in _MOVING]
        tcp, notes = _tcp(arm, joints)
        out = cls(root.get("name", path.stem), base, arm, tcp, grip, {}, notes)
        if srdf is not None:
            out.poses, out.pose_notes = _fit_poses(_group_states(srdf, [j.name for j in arm]),
                                                   arm)
        if not arm:
            raise ModelError(f"{path}: no chain of moving joints found for an arm")
        return out

    def yaml(self, model: str, srdf: str | None, package_dir: str = ".") -> str:
        """The config's text (paths as given: relative to where it will be written), with
        comments where a person must decide."""
        names = [j.name for j in self.arm]
        velocity = [j.velocity or 1.0 for j in self.arm]
        lines = [f"# Written by `flexbt robots init` from {Path(model).name}: check every line",
                 "# marked CHECK, then run: flexbt robots check THIS_FILE",
                 f"name: {self.name}",
                 f"description: {self.name} (from {Path(model).name})",
                 f"model: {model}",
                 f"package_dirs: [{package_dir}]"]
        if srdf:
            lines.append(f"srdf: {srdf}          # disabled collision pairs and group states")
        lines += [f"root_body: {self.root}", "", "arm:",
                  f"  joints: [{', '.join(names)}]",
                  f"  velocity_limits: [{', '.join(f'{v:g}' for v in velocity)}]"
                  + ("   # from the URDF" if all(j.velocity for j in self.arm) else
                     "   # CHECK: the URDF gives none for some; 1.0 written there"),
                  f"  acceleration_limits: [{', '.join(f'{2 * v:g}' for v in velocity)}]"
                  "   # CHECK: a guess (2x velocity), set from the datasheet",
                  f"  jerk_limits: [{', '.join(f'{100 * v:g}' for v in velocity)}]"
                  "   # CHECK: a guess (100x velocity)", ""]
        sliding = 1 <= len(self.gripper) <= 2 and all(j.kind == "prismatic"
                                                       for j in self.gripper)
        if sliding:
            joint_names = ", ".join(j.name for j in self.gripper)
            opening = sum((j.upper or 0.04) for j in self.gripper)
            lines += ["# CHECK: the gripper, found by its joints' names: flexbt adds a",
                      "# force-limited position servo for the jaws (a URDF has no actuators)",
                      "gripper:",
                      f"  joints: [{joint_names}]",
                      f"  open_width: {opening:g}",
                      "  max_force: 70   # CHECK: N, from the hand's datasheet", ""]
        elif self.gripper:
            joint_names = ", ".join(j.name for j in self.gripper)
            opening = sum((j.upper or 0.04) for j in self.gripper)
            lines += ["# CHECK: the gripper, found by its joints' names; a URDF has no actuators",
                      "# and flexbt adds a jaw servo for sliding fingers only: give the model an",
                      "# actuator for these jaws (an MJCF of the robot) and uncomment",
                      "# gripper:",
                      f"#   joints: [{joint_names}]",
                      "#   actuator: ACTUATOR",
                      f"#   open_width: {opening:g}", "#   max_force: 70", ""]
        if self.inertia_note:
            lines += [f"inertia: repaired   # CHECK: {self.inertia_note}: those links'",
                      "# inertias from their collision shapes (from_geometry: every link's)", ""]
        if self.servo is None:
            servo = "servo: {kp: 800, kv: 80}   # CHECK: PD position servos added for MuJoCo"
        else:
            kp, kv = (", ".join(_num(v) for v in gains) for gains in self.servo)
            servo = (f"servo: {{kp: [{kp}], kv: [{kv}]}}   # CHECK: PD servos added for MuJoCo, "
                     "from each joint's least inertia")
        lines += ["# CHECK: in a cell, where the arm stands (the scene's world frame: metres,",
                  "# radians) and the locations it works at from there; without mount: at the",
                  "# scene's robot_mount frame, working nowhere it would have to drive to",
                  "# mount: {at: [1.45, -0.9, 0.75], yaw: 3.1416, reaches: [station_b, tray]}",
                  "", servo,
                  f"tcp: {self.tcp}" + ("   # " + "; ".join(self.notes) if self.notes else ""),
                  "", "named_poses:"]
        poses = dict(self.poses) or {"home": [_mid(j) for j in self.arm]}
        if "home" not in poses:
            poses = {"home": [_mid(j) for j in self.arm], **poses}
        for pose, values in poses.items():
            note = self.pose_notes.get(pose)
            lines.append(f"  {pose}: [{', '.join(f'{v:.4g}' for v in values)}]" +
                         (f"   # CHECK: {note}" if note else ""))
        lines += [f"  # {pose}: left out: {note}" for pose, note in self.pose_notes.items()
                  if pose not in poses]
        return "\n".join(lines) + "\n"


def _joint(element: ET.Element) -> Joint:
    limit = element.find("limit")

    def number(key: str) -> float | None:
        return None if limit is None or limit.get(key) is None else float(limit.get(key))

    return Joint(element.get("name", ""), element.get("type", "fixed"),
                 element.find("parent").get("link", ""), element.find("child").get("link", ""),
                 number("lower"), number("upper"), number("velocity"))


def _longest_chain(base: str, joints: list[Joint]) -> list[Joint]:
    """The path from the base with the most moving joints."""
    by_parent: dict[str, list[Joint]] = {}
    for j in joints:
        by_parent.setdefault(j.parent, []).append(j)

    def walk(link: str) -> list[Joint]:
        best: list[Joint] = []
        for j in by_parent.get(link, []):
            path = [j, *walk(j.child)]
            if sum(p.kind in _MOVING for p in path) > sum(p.kind in _MOVING for p in best):
                best = path
        return best

    return walk(base)


def _tcp(arm: list[Joint], joints: list[Joint]) -> tuple[str, list[str]]:
    """A fixed link hanging from the arm's last link, named like a tool frame, else that link."""
    last = arm[-1].child if arm else ""
    frontier, seen = [last], set()
    while frontier:
        link = frontier.pop()
        seen.add(link)
        for j in joints:
            if j.parent == link and j.kind == "fixed" and j.child not in seen:
                if any(w in j.child.lower() for w in _TCP_WORDS):
                    return j.child, []
                frontier.append(j.child)
    return last, ["CHECK: the arm's last link; name the frame the tool works at"]


def _group_states(srdf: Path, arm: list[str]) -> dict[str, list[float]]:
    """Named poses from the SRDF's group states that set every arm joint."""
    try:
        root = ET.parse(srdf).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ModelError(f"{srdf}: not a readable SRDF ({exc})") from None
    out = {}
    for state in root.iter("group_state"):
        values = {j.get("name"): float(j.get("value", "0")) for j in state.iter("joint")}
        if all(name in values for name in arm):
            out[state.get("name", f"pose{len(out)}")] = [values[name] for name in arm]
    return out


def _fit_poses(poses: dict[str, list[float]], arm: list[Joint]
               ) -> tuple[dict[str, list[float]], dict[str, str]]:
    """Group states whose angles lie outside a joint's range by a turn brought into it (the
    same link orientation); those that cannot be are left out, each with a note."""
    kept, notes = {}, {}
    for name, values in poses.items():
        fitted, wrapped, bad = [], [], []
        for j, v in zip(arm, values, strict=True):
            lo = -math.inf if j.lower is None else j.lower
            hi = math.inf if j.upper is None else j.upper
            turn = next((v + k * 2 * math.pi for k in (0, 1, -1, 2, -2)
                         if j.kind != "prismatic" and lo <= v + k * 2 * math.pi <= hi), None)
            if lo <= v <= hi:
                fitted.append(v)
            elif turn is not None:
                fitted.append(turn)
                wrapped.append(j.name)
            else:
                fitted.append(v)
                bad.append(f"{j.name} = {v:g} outside [{lo:g}, {hi:g}]")
        if bad:
            notes[name] = "; ".join(bad)
            continue
        kept[name] = fitted
        if wrapped:
            notes[name] = f"{', '.join(wrapped)} brought into range by a full turn"
    return kept, notes


def _num(v: float) -> str:
    """A number as YAML reads it back as one (PyYAML takes '2e+03' for a string)."""
    text = f"{v:.4g}"
    return text if "e" not in text else f"{v:.6f}".rstrip("0").rstrip(".")


def _mid(joint: Joint) -> float:
    if joint.lower is None or joint.upper is None:
        return 0.0
    return 0.0 if joint.lower <= 0.0 <= joint.upper else (joint.lower + joint.upper) / 2


SERVO_OMEGA = 150.0     # rad/s: the servos' bandwidth at each joint's least inertia
_PHYSICS_DT = 0.002     # s: the scenes' timestep (a stiffer servo there integrates unstably)


def servo_gains(path: Path, arm: list[Joint], samples: int = 64, seed: int = 0
                ) -> tuple[list[float], list[float]]:
    """Per-joint PD gains for the servos added to a URDF arm: critically damped at
    ``SERVO_OMEGA`` on the joint's least reflected inertia over seeded configurations, never
    so stiff that MuJoCo's explicit spring goes unstable (the world compensates the joints'
    gravity, friction and damping, as the arm's own firmware would)."""
    import numpy as np
    import pinocchio as pin

    from flexbt.robot.model_file import urdf_text

    model = pin.buildModelFromXML(urdf_text(path, ()))
    data = model.createData()
    ids = [model.getJointId(j.name) for j in arm]
    qi = [model.idx_qs[i] for i in ids]
    vi = [model.idx_vs[i] for i in ids]
    lo = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -np.pi)
    hi = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, np.pi)
    rng, least = np.random.default_rng(seed), np.full(len(arm), np.inf)
    for _ in range(samples):
        q = pin.neutral(model)
        q[qi] = rng.uniform(lo[qi], hi[qi])
        least = np.minimum(least, np.diag(pin.crba(model, data, q))[vi])
    least = np.maximum(least, 1e-6)
    kp = np.minimum(least * SERVO_OMEGA ** 2, least / _PHYSICS_DT ** 2)  # omega dt <= 1
    kv = 2.0 * np.sqrt(kp * least)
    return [float(v) for v in kp], [float(v) for v in kv]
