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


def default_problems(mbm_dir: Path) -> Path:
    return mbm_dir / "panda" / "problems.tar.bz2"


ARCHIVES = (".tar.bz2", ".tar.gz", ".tgz", ".tar.xz", ".tar")


def problems_root(source: Path) -> Path:
    """A folder of problems: ``source`` itself, or an archive of them unpacked once into the
    cache (keyed by its path and size)."""
    if source.is_dir():
        return source
    if not source.is_file():
        raise ConfigError(f"{source}: problems not found (a folder of scene/request YAML pairs, "
                          f"or an archive of one: {', '.join(ARCHIVES)})")
    if not str(source).endswith(ARCHIVES):
        raise ConfigError(f"{source}: not a folder or an archive ({', '.join(ARCHIVES)})")
    key = hashlib.sha256(f"{source.resolve()}:{source.stat().st_size}".encode()).hexdigest()[:12]
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    base = cache / "flexbt" / f"mbm-{key}"
    done = base / ".complete"
    if not done.exists():
        base.mkdir(parents=True, exist_ok=True)
        try:
            with tarfile.open(source) as tar:
                tar.extractall(base, filter="data")
        except (tarfile.TarError, OSError) as exc:
            raise ConfigError(f"{source}: could not unpack the problems: {exc}") from None
        done.touch()
    return base


def _scene_folders(root: Path) -> dict[str, Path]:
    """Each folder holding ``request*.yaml`` files, by scene name: its name, less a suffix all
    of them share (MotionBenchMaker's ``_panda``)."""
    folders = sorted({p.parent for p in root.rglob("request*.yaml")})
    if not folders:
        raise ConfigError(f"{root}: no folder of sceneNNNN.yaml / requestNNNN.yaml pairs")
    names = [f.name for f in folders]
    tails = {n.rsplit("_", 1)[-1] for n in names if "_" in n}
    tail = f"_{tails.pop()}" if len(tails) == 1 and all("_" in n for n in names) else ""
    return {f.name.removesuffix(tail): f for f in folders}


def _arm_values(values: dict[str, float], joints: tuple[str, ...], path: Path) -> np.ndarray:
    """The arm's joint values, by name, from a problem that names its joints."""
    missing = [j for j in joints if j not in values]
    if missing:
        raise ConfigError(f"{path}: the problem has no value for the arm's "
                          f"{', '.join(missing)}; it names {', '.join(sorted(values))}: give "
                          "a robot config whose arm.joints are the problems' joint names")
    return np.array([values[j] for j in joints], float)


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


def load_problems(source: Path, scenes: list[str] | None = None, limit: int | None = None,
                  joints: tuple[str, ...] = PANDA_JOINTS) -> list[Problem]:
    """The problems of a folder or an archive (``source``: the benchmark's is
    :func:`default_problems`), the start and goal of ``joints`` (the robot's arm) read by
    name."""
    folders = _scene_folders(problems_root(source))
    if scenes:
        unknown = [s for s in scenes if s not in folders]
        if unknown:
            raise ConfigError(f"--scenes: unknown scene '{unknown[0]}'; scenes are: "
                              f"{', '.join(folders)}")
    problems = []
    for name, folder in folders.items():
        if scenes and name not in scenes:
            continue
        for req_path in sorted(folder.glob("request*.yaml"))[:limit]:
            index = int(req_path.stem.removeprefix("request"))
            scene_path = folder / f"scene{index:04d}.yaml"
            try:
                scene = yaml.load(scene_path.read_text(), Loader=SafeLoader)
                req = yaml.load(req_path.read_text(), Loader=SafeLoader)
                js = req["start_state"]["joint_state"]
                start = dict(zip(js["name"], js["position"], strict=True))
                goal = {c["joint_name"]: c["position"]
                        for c in req["goal_constraints"][0]["joint_constraints"]}
                obstacles = _obstacles(scene)
            except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError, IndexError) as exc:
                raise ConfigError(f"{req_path}: not a MoveIt scene/request pair "
                                  f"({type(exc).__name__}: {exc})") from None
            problems.append(Problem(
                scene=name, index=index, obstacles=obstacles,
                start=_arm_values(start, joints, req_path),
                goal=_arm_values(goal, joints, req_path)))
    return problems
