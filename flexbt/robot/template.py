"""RobotTemplate: a robot config written from a model file (and its SRDF), for a person to check
and edit rather than to write from nothing, as MoveIt's setup assistant does: the arm's joint
chain and limits, the TCP frame, the gripper, named poses from the SRDF's group states, with a
comment wherever a person must decide."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from flexbt.errors import ModelError

_MOVING = ("revolute", "continuous", "prismatic")
_TCP_WORDS = ("tcp", "grasp", "tool", "ee", "end_effector", "flange")
_FINGER_WORDS = ("finger", "jaw", "gripper")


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

    @classmethod
    def from_urdf(cls, path: Path, srdf: Path | None = None) -> RobotTemplate:
        try:
            root = ET.parse(path).getroot()
        except (ET.ParseError, OSError) as exc:
            raise ModelError(f"{path}: not a readable URDF ({exc})") from None
        joints = [_joint(j) for j in root.iter("joint")]
        links = [link.get("name", "") for link in root.iter("link")]
        children = {j.child for j in joints}
        base = next((link for link in links if link not in children), links[0] if links else "")
        chain = _longest_chain(base, joints)
        # the jaws: every moving joint named like a finger (they branch off the arm's end)
        grip = [j for j in joints if j.kind in _MOVING and any(
            w in j.name.lower() for w in _FINGER_WORDS)]
        arm = [j for j in chain if j not in grip and j.kind in _MOVING]
        tcp, notes = _tcp(arm, joints)
        out = cls(root.get("name", path.stem), base, arm, tcp, grip, {}, notes)
        if srdf is not None:
            out.poses = _group_states(srdf, [j.name for j in arm])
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
        if self.gripper:
            joint_names = ", ".join(j.name for j in self.gripper)
            opening = sum((j.upper or 0.04) for j in self.gripper)
            lines += ["# CHECK: the gripper, found by its joints' names; a URDF has no actuators",
                      "# and flexbt adds servos for the arm only: give the model an actuator for",
                      "# the jaws (an MJCF of the robot) and uncomment",
                      "# gripper:",
                      f"#   joints: [{joint_names}]",
                      "#   actuator: ACTUATOR",
                      f"#   open_width: {opening:g}", "#   max_force: 70", ""]
        lines += ["servo: {kp: 800, kv: 80}   # CHECK: PD position servos added for MuJoCo",
                  f"tcp: {self.tcp}" + ("   # " + "; ".join(self.notes) if self.notes else ""),
                  "", "named_poses:"]
        poses = dict(self.poses) or {"home": [_mid(j) for j in self.arm]}
        if "home" not in poses:
            poses = {"home": [_mid(j) for j in self.arm], **poses}
        for pose, values in poses.items():
            lines.append(f"  {pose}: [{', '.join(f'{v:.4g}' for v in values)}]")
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


def _mid(joint: Joint) -> float:
    if joint.lower is None or joint.upper is None:
        return 0.0
    return 0.0 if joint.lower <= 0.0 <= joint.upper else (joint.lower + joint.upper) / 2
