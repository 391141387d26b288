"""``flexbt bench plan --suite cell``: fixed arm queries in the built-in cell.

From each work location's base pose: top-down TCP targets over the surface (table and shelf reach;
over the tray and bin walls; into the shelf from the side, under the board above), and moves
between named poses. Each query is IK plus planning from ``stow`` (as the robot arrives), with the
scene's fixtures as obstacles.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from flexbt.bench.plan import summarize
from flexbt.motion.frames import DOWN
from flexbt.motion.pipeline import MotionPipeline
from flexbt.motion.planner import Plan
from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import DEFAULT_SCENE
from flexbt.sim import World

_OFFSETS = [(-0.1, -0.12), (-0.1, 0.0), (-0.1, 0.12), (0.0, -0.12), (0.0, 0.0), (0.0, 0.12)]
_HEIGHTS = (0.06, 0.16)


@dataclass(frozen=True)
class CellQuery:
    """One query of the cell suite: stand at a location, reach a TCP pose or a named pose."""

    name: str
    location: str
    target: pin.SE3 | None = None
    named: str | None = None


def _side(forward: np.ndarray, pitch: float = np.radians(25)) -> np.ndarray:
    """Tool axis along ``forward``, pitched down a little; fingers opening sideways."""
    z = np.array([forward[0] * np.cos(pitch), forward[1] * np.cos(pitch), -np.sin(pitch)])
    y = np.array([-forward[1], forward[0], 0.0])
    return np.column_stack([np.cross(y, z), y, z])


def cell_queries(world: World) -> list[CellQuery]:
    queries = []
    for loc_name in ("station_a", "station_b", "tray", "shelf_low", "shelf_high", "bin_a",
                     "bin_b"):
        loc = world.scene.location(loc_name)
        yaw = loc.base_pose[2]
        forward = np.array([np.cos(yaw), np.sin(yaw)])
        left = np.array([-forward[1], forward[0]])
        centre = np.array(loc.center)
        shelf = loc_name.startswith("shelf")  # boards above: reach in from the side
        rot = _side(forward) if shelf else DOWN @ pin.rpy.rpyToMatrix(0, 0, -yaw)
        for du, dv in _OFFSETS if loc.kind == "surface" else _OFFSETS[3:]:
            for h in (0.06, 0.12) if shelf else _HEIGHTS:
                xy = centre[:2] + du * forward + dv * left
                queries.append(CellQuery(f"{loc_name}/{du:+.2f},{dv:+.2f},{h:.2f}", loc_name,
                                         pin.SE3(rot, np.array([xy[0], xy[1], centre[2] + h]))))
    for name in ("home", "ready", "look"):
        queries.append(CellQuery(f"stow->{name}", "station_a", named=name))
    return queries


def bench_cell(seed: int = 0, robot: str = DEFAULT_ROBOT,
               scene: str = DEFAULT_SCENE) -> dict[str, object]:
    world = World(robot, scene)
    pipeline = MotionPipeline(world)
    queries = cell_queries(world)
    plans: list[Plan] = []
    failures = []
    ik_ms = []
    for k, query in enumerate(queries):
        # the robot arrives stowed, as after driving there
        world.reset(seed, base_pose=world.scene.location(query.location).base_pose,
                    arm_pose="stow")
        state = world.robot.state()
        if query.named is not None:
            motion = pipeline.plan_to_joints(state, pipeline.model.spec.named_pose(query.named),
                                             seed=seed + k)
        else:
            t0 = time.perf_counter()
            ik = pipeline.ik.solve(query.target, pipeline.configuration(state))
            ik_ms.append((time.perf_counter() - t0) * 1000)
            if not ik.success:
                plans.append(Plan(False, f"IK: {ik.reason}"))
                failures.append(f"{query.name}: IK: {ik.reason}")
                continue
            motion = pipeline.plan_to_joints(state, ik.q_arm, seed=seed + k)
        plans.append(motion.plan if motion.plan else Plan(False, motion.reason))
        if not motion.success:
            failures.append(f"{query.name}: {motion.reason}")
    world.close()
    result = summarize(plans)
    result["median_ik_ms"] = float(np.median(ik_ms)) if ik_ms else 0.0
    result["failures"] = failures
    return result
