"""MotionBenchMaker problems (MoveIt scene / request YAML pairs) and the Panda they are for."""

from __future__ import annotations

import hashlib
import os
import tarfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import yaml

from flexbt.errors import ConfigError
from flexbt.motion.obstacle import Obstacle
from flexbt.paths import robots_dir
from flexbt.robot.spec import ArmSpec, RobotSpec
from flexbt.yamlio import SafeLoader

PANDA_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))


@dataclass(frozen=True)
class Problem:
    """One MotionBenchMaker problem: its obstacles and the start and goal configurations."""

    scene: str
    index: int
    obstacles: tuple[Obstacle, ...]
    start: np.ndarray
    goal: np.ndarray


def default_mbm_dir() -> Path:
    return robots_dir().parent.parent / "shared" / "benchmarks" / "motionbenchmaker"


def panda_spec(mbm_dir: Path) -> RobotSpec:
    from flexbt.robot.model_file import compile_spec, load_mjspec

    panda = mbm_dir / "panda"
    urdf = panda / "panda.urdf"
    if not urdf.is_file():
        raise ConfigError(f"{urdf}: MotionBenchMaker Panda not found; point --mbm-dir at the "
                          "folder that holds panda/ (../shared/benchmarks/motionbenchmaker)")
    model = compile_spec(load_mjspec(urdf, (panda,)), urdf)
    ranges = [model.joint(j).range for j in PANDA_JOINTS]
    return RobotSpec(
        name="panda", description="MotionBenchMaker Panda", config_path=urdf, model_path=urdf,
        root_body="panda_link0", tcp="panda_grasptarget", package_dirs=(panda,),
        srdf_path=panda / "panda.srdf",
        arm=ArmSpec(joints=PANDA_JOINTS, actuators=None, velocity_limits=(2.175,) * 7,
                    acceleration_limits=(15.0,) * 7, jerk_limits=(7500.0,) * 7,
                    lower=tuple(float(r[0]) for r in ranges),
                    upper=tuple(float(r[1]) for r in ranges)),
    )


def _problems_dir(mbm_dir: Path) -> Path:
    archive = mbm_dir / "panda" / "problems.tar.bz2"
    if not archive.is_file():
        raise ConfigError(f"{archive}: MotionBenchMaker problems not found")
    key = hashlib.sha256(f"{archive.resolve()}:{archive.stat().st_size}".encode()).hexdigest()[:12]
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    base = cache / "flexbt" / f"mbm-{key}"
    done = base / ".complete"
    if not done.exists():
        base.mkdir(parents=True, exist_ok=True)
        with tarfile.open(archive) as tar:
            tar.extractall(base, filter="data")
        done.touch()
    found = [p for p in base.rglob("*_panda") if p.is_dir()]
    if not found:
        raise ConfigError(f"{archive}: no '<scene>_panda' folders inside")
    return found[0].parent


def _quat_wxyz(xyzw: list[float]) -> tuple[float, float, float, float]:
    x, y, z, w = xyzw
    return (w, x, y, z)


def _se3(pose: dict) -> pin.SE3:
    x, y, z, w = (float(v) for v in pose["orientation"])
    return pin.SE3(pin.Quaternion(w, x, y, z).matrix(), np.array(pose["position"], float))


def _obstacles(scene: dict) -> tuple[Obstacle, ...]:
    """The scene's collision objects; a primitive's pose is relative to its object's own
    ``pose:`` where it has one (MoveIt's convention)."""
    out = []
    for obj in scene["world"]["collision_objects"]:
        base = _se3(obj["pose"]) if obj.get("pose") else pin.SE3.Identity()
        for k, (prim, pose) in enumerate(zip(obj["primitives"], obj["primitive_poses"],
                                             strict=True)):
            dims = [float(v) for v in prim["dimensions"]]
            shape = prim["type"]
            if shape == "cylinder":  # MoveIt: [height, radius]
                size = (dims[1], dims[0])
            elif shape == "sphere":
                size = (dims[0],)
            else:
                size = tuple(dims)
            position, quat = tuple(pose["position"]), _quat_wxyz(pose["orientation"])
            if obj.get("pose"):
                placed = base * _se3(pose)
                q = pin.Quaternion(placed.rotation)
                position = tuple(float(v) for v in placed.translation)
                quat = (float(q.w), float(q.x), float(q.y), float(q.z))
            out.append(Obstacle(f"{obj['id']}_{k}", shape, size, position, quat))
    return tuple(out)


def load_problems(mbm_dir: Path, scenes: list[str] | None = None, limit: int | None = None
                  ) -> list[Problem]:
    root = _problems_dir(mbm_dir)
    problems = []
    for folder in sorted(root.glob("*_panda")):
        name = folder.name.removesuffix("_panda")
        if scenes and name not in scenes:
            continue
        requests = sorted(folder.glob("request*.yaml"))[:limit]
        for req_path in requests:
            index = int(req_path.stem.removeprefix("request"))
            scene = yaml.load((folder / f"scene{index:04d}.yaml").read_text(), Loader=SafeLoader)
            req = yaml.load(req_path.read_text(), Loader=SafeLoader)
            js = req["start_state"]["joint_state"]
            start = dict(zip(js["name"], js["position"], strict=True))
            goal = {c["joint_name"]: c["position"]
                    for c in req["goal_constraints"][0]["joint_constraints"]}
            problems.append(Problem(
                scene=name, index=index, obstacles=_obstacles(scene),
                start=np.array([start[j] for j in PANDA_JOINTS]),
                goal=np.array([goal[j] for j in PANDA_JOINTS])))
    return problems
