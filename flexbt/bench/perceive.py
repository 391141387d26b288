"""``flexbt bench perceive``: seeded, randomized scenes (object poses, lighting, viewpoint), scored
against ground truth (which only this benchmark, the command and the tests read)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from flexbt.bench.wrist_tags import rotation_error, wrist_at_pregrasp
from flexbt.perception.session import Look, PerceptionSession
from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import DEFAULT_SCENE
from flexbt.sim import World
from flexbt.sim.truth import GroundTruth
from flexbt.trees.context import perception_session

MIN_VISIBLE_PIXELS = 150   # an object "in view" shows at least this many pixels (640x480)
MATCH_RADIUS = 0.03        # m: a detection farther than this from its object is wrong
_STATIONS = ("station_a", "station_b")


@dataclass(frozen=True)
class Scored:
    """One look scored against ground truth: what was in view, found, wrong or unknown."""

    in_view: set[str]
    correct: dict[str, tuple[float, float | None]]   # name -> (position error m, yaw error rad)
    false_positives: int
    unknown: int
    rotation_errors: list[float]                     # rad, tagged detections (full 3-D)


def visible_objects(world: World, camera: str, width: int, height: int) -> dict[str, int]:
    """Pixels of each object in a camera's view (segmentation render; scoring only)."""
    renderer = mujoco.Renderer(world.model, height, width)
    renderer.enable_segmentation_rendering()
    renderer.update_scene(world.data, camera=world.robot.mj_name(world.robot.spec.camera(
        camera).name))
    seg = renderer.render()
    renderer.close()
    geoms = seg[:, :, 0][seg[:, :, 1] == mujoco.mjtObj.mjOBJ_GEOM]
    bodies = world.model.geom_bodyid[geoms[geoms >= 0]]
    counts: dict[str, int] = {}
    for name in world.scene.spawn:
        bid = world.model.body(name).id
        counts[name] = int(np.count_nonzero(bodies == bid))
    return counts


def yaw_error(world: World, name: str, measured: float, true: float, tagged: bool) -> float:
    obj = world.scene.objects.get(name)
    period = 2 * np.pi
    if obj.shape == "box" and not tagged:
        period = np.pi / 2 if abs(obj.size[0] - obj.size[1]) < 1e-6 else np.pi
    err = (measured - true) % period
    return float(min(err, period - err))


def score(world: World, session: PerceptionSession, look, camera: str) -> Scored:
    truth = GroundTruth(world).object_poses()
    pixels = visible_objects(world, camera, look.image.rgb.shape[1], look.image.rgb.shape[0])
    in_view = {n for n, c in pixels.items() if c >= MIN_VISIBLE_PIXELS}
    correct: dict[str, tuple[float, float | None]] = {}
    rotation_errors = []
    false_pos = 0
    for d in look.detections:
        if not d.known:
            continue
        pose = truth[d.name]
        err = float(np.linalg.norm(d.position - pose.position))
        if err > MATCH_RADIUS or d.name in correct:
            false_pos += 1
            continue
        yaw = None if d.yaw is None else yaw_error(world, d.name, d.yaw, pose.yaw,
                                                    d.tag is not None)
        correct[d.name] = (err, yaw)
        if d.rotation is not None:
            rotation_errors.append(rotation_error(d.rotation, pose.quaternion))
    return Scored(in_view, correct, false_pos, sum(not d.known for d in look.detections),
                  rotation_errors)


def look_at(world: World, at: str, tilt: float, camera: str, seed: int
            ) -> tuple[PerceptionSession, Look]:
    """``flexbt perceive``: the robot stands at a location, arm folded, head tilted, and looks."""
    world.reset(seed, base_pose=world.scene.base_pose_at(at), arm_pose="look")
    if world.robot.spec.head is not None:
        world.robot.set_head(0.0, tilt)
    world.step_for(1.0)
    session = perception_session(world)
    return session, session.look(camera)


def detection_rows(world: World, look: Look) -> list[dict[str, object]]:
    """Each detection as ``flexbt perceive --json`` prints it, scored against ground truth (the
    perception code never sees it)."""
    truth = GroundTruth(world)
    rows = []
    for d in look.detections:
        row = {"name": d.name, "class": d.cls, "colour": d.colour,
               "position": [round(float(v), 4) for v in d.position],
               "yaw_deg": None if d.yaw is None else round(float(np.degrees(d.yaw)), 2),
               "size": [round(float(v), 4) for v in d.size], "confidence": round(d.confidence, 3),
               "tag": d.tag, "camera": d.camera}
        if d.known:
            pose = truth.object_pose(d.name)
            row["error_mm"] = round(float(np.linalg.norm(d.position - pose.position)) * 1000, 2)
            row["true_yaw_deg"] = round(float(np.degrees(pose.yaw)), 2)
        rows.append(row)
    return rows


def bench_perceive(scenes: int = 50, seed: int = 0, camera: str = "head",
                   width: int | None = None, height: int | None = None) -> dict[str, object]:
    world = World(DEFAULT_ROBOT, DEFAULT_SCENE)
    session = perception_session(world)
    base_light = world.model.light_diffuse.copy()
    base_ambient = world.model.vis.headlight.ambient.copy()
    in_view = found = false_pos = unknown = 0
    pos_err, yaw_err, detect_ms, render_ms, distance = [], [], [], [], []
    rot_err: list[float] = []
    misses: list[str] = []
    for k in range(scenes):
        rng = np.random.default_rng(seed + k)
        station = world.scene.location(_STATIONS[k % 2])
        back = rng.uniform(0.0, 0.45)  # 0.5 to 1.5 m from the camera to the objects
        base = (station.base_pose[0] - back, station.base_pose[1] + rng.uniform(-0.1, 0.1),
                rng.uniform(-0.15, 0.15))
        world.reset(seed + k, base_pose=base, arm_pose="look")
        world.model.light_diffuse[:] = base_light * rng.uniform(0.4, 1.4)
        world.model.vis.headlight.ambient[:] = base_ambient * rng.uniform(0.5, 1.5)
        world.robot.set_head(0.0, 0.75 - 0.25 * back + rng.uniform(-0.05, 0.05))
        world.step_for(0.8)
        look = session.look(camera, width, height)
        result = score(world, session, look, camera)
        cam = session.camera(camera).pose(session.model.state_configuration(
            world.robot.state())).translation
        in_view += len(result.in_view)
        found += len(result.correct.keys() & result.in_view)
        false_pos += result.false_positives
        unknown += result.unknown
        misses += [f"seed {seed + k}: {n}" for n in sorted(result.in_view - result.correct.keys())]
        for name, (err, yerr) in result.correct.items():
            pos_err.append(err)
            distance.append(float(np.linalg.norm(GroundTruth(world).object_pose(name).position
                                                 - cam)))
            if yerr is not None:
                yaw_err.append(yerr)
        rot_err += result.rotation_errors
        detect_ms.append(look.detect_ms)
        render_ms.append(look.render_ms)
    world.model.light_diffuse[:] = base_light
    world.model.vis.headlight.ambient[:] = base_ambient
    wrist = wrist_at_pregrasp(world, session, scenes, seed) \
        if "wrist" in world.robot.spec.cameras else {}
    world.close()
    known = sum(len(v) for v in [pos_err]) + false_pos
    return {
        "recall": found / max(in_view, 1),
        "precision": len(pos_err) / max(known, 1),
        "pos_err_median_mm": float(np.median(pos_err) * 1000) if pos_err else None,
        "pos_err_p95_mm": float(np.percentile(pos_err, 95) * 1000) if pos_err else None,
        "yaw_err_median_deg": float(np.degrees(np.median(yaw_err))) if yaw_err else None,
        "yaw_err_p95_deg": float(np.degrees(np.percentile(yaw_err, 95))) if yaw_err else None,
        "yaw_scored": len(yaw_err),
        "tag_rotation_err_median_deg": float(np.degrees(np.median(rot_err))) if rot_err else None,
        "tagged": len(rot_err),
        "detect_ms_median": float(np.median(detect_ms)),
        "render_ms_median": float(np.median(render_ms)),
        "scenes": scenes,
        "objects_in_view": in_view,
        "unknown_detections": unknown,
        "distance_m": [float(np.min(distance)), float(np.max(distance))] if distance else None,
        "misses": misses[:20],
        **wrist,
    }
