"""Snapshot of a recorded run at one moment: the run re-simulated to that tick, a camera
rendered, and what the robot believed drawn in (the perceived objects where it thought they
were, the base and arm paths it had planned), as a PNG."""

from __future__ import annotations

import zlib
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.record.recording import Recording
from flexbt.record.video import overlay, running_path

ESTIMATE = (255, 200, 0)    # BGR: the robot's beliefs
BASE_PATH = (0, 140, 255)
ARM_PATH = (255, 120, 30)


def project(points: np.ndarray, pose: Any, k: Any) -> np.ndarray:
    """Pixels (n x 2) of world points seen by a camera at ``pose`` (OpenCV axes); NaN behind."""
    cam = (np.asarray(points, float) - pose.translation) @ pose.rotation
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = np.stack([k.fx * cam[:, 0] / cam[:, 2] + k.cx, k.fy * cam[:, 1] / cam[:, 2] + k.cy],
                      axis=1)
    uv[cam[:, 2] <= 0.05] = np.nan
    return uv


def _camera_pose(executive: Any, camera: str) -> Any:
    """A robot camera posed by its perception from the joint readings; a scene camera fixed."""
    from flexbt.errors import UnknownNameError
    from flexbt.perception.camera import CameraModel

    world, ctx = executive.world, executive.context
    robot, model = world.robot, executive.context.motion.model
    try:
        spec = robot.spec.camera(camera)
    except UnknownNameError:
        return CameraModel(world.model, camera).pose()
    mounted = ctx.perception.camera(camera) if ctx.perception else CameraModel(
        world.model, robot.mj_name(spec.name), model, robot.prefix)
    return mounted.pose(model.state_configuration(robot.state()))


def _paths(rec: Recording, t: float) -> tuple[list[list[float]], list[list[float]]]:
    """The base path and the arm's TCP path last planned at or before ``t``."""
    base = [e.data for e in rec.topic("/motion/base") if e.time <= t + 1e-9]
    arm: list[list[float]] = []
    for e in rec.topic("/markers"):
        if e.time > t + 1e-9:
            break
        for entity in e.data["entities"]:
            if entity["id"].endswith("arm_path"):
                arm = [[p["x"], p["y"], p["z"]] for line in entity["lines"]
                       for p in line["points"]]
    waypoints = base[-1]["waypoints"] if base else []
    return [[w[0], w[1], 0.02] for w in waypoints], arm


def _draw(image: np.ndarray, executive: Any, rec: Recording, camera: str, t: float) -> None:
    k = executive.world.intrinsics(camera, image.shape[1], image.shape[0])
    pose = _camera_pose(executive, camera)
    for points, colour in zip(_paths(rec, t), (BASE_PATH, ARM_PATH), strict=True):
        uv = project(np.array(points).reshape(-1, 3), pose, k)
        ok = uv[~np.isnan(uv).any(axis=1)].astype(np.int32)
        if len(ok) > 1:
            cv2.polylines(image, [ok.reshape(-1, 1, 2)], False, colour, 2, cv2.LINE_AA)
    perception = executive.context.perception
    estimates = list(perception.world_model.objects.values()) if perception else []
    if estimates:
        uv = project(np.array([e.position for e in estimates]), pose, k)
        for e, (u, v) in zip(estimates, uv, strict=True):
            if not np.isnan(u):
                cv2.circle(image, (int(u), int(v)), 9, ESTIMATE, 2, cv2.LINE_AA)
                cv2.putText(image, e.name, (int(u) + 11, int(v) - 6), cv2.FONT_HERSHEY_SIMPLEX,
                            0.45, ESTIMATE, 1, cv2.LINE_AA)


def _ticks_to(executive: Any, tick: dict[str, Any], index: int) -> int:
    """Ticks to run to reach ``tick``: a robot of a fleet ticks only while it has work, the
    fleet at its rate all along (a shift's robot waits parked between steps)."""
    if hasattr(executive, "fleet"):
        return round(tick["time"] * executive.rate) + 1
    return index + 1


def snapshot(rec: Recording, out: str | Path, index: int, camera: str = "overview",
             size: tuple[int, int] = (1280, 960), skills: tuple[Path, ...] = ()
             ) -> dict[str, Any]:
    """The run at its ``index``-th tick from ``camera``, with beliefs and plans, into ``out``."""
    from flexbt.record.replay import executive_as_recorded

    out = Path(out)
    if out.suffix.lower() != ".png":
        raise FlexbtError(f"{out}: the snapshot is a PNG; give a name ending in .png")
    tick = rec.ticks[index]
    executive = executive_as_recorded(rec, skills)
    try:
        executive.world._camera_id(camera)  # an unknown camera says so before the re-run
        executive.run(max_ticks=_ticks_to(executive, tick, index))
        world = executive.world
        image = world.render(camera, size[0], size[1], depth=False)
        path, feedback = running_path(executive.tree.root)
        lines = [f"tick {tick['tick']}  t = {world.time:.2f} s  {executive.mission.name}",
                 " > ".join(path[-3:]) or executive.tree.root.status.name.lower()]
        if feedback:
            lines.append(feedback[:110])
        bgr = overlay(np.ascontiguousarray(image.rgb[:, :, ::-1]), lines)
        _draw(bgr, executive, rec, camera, world.time)
        d = world.data
        same = tick.get("state_hash") == zlib.crc32(d.qpos.tobytes() + d.qvel.tobytes())
    finally:
        executive.world.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), bgr):
        raise FlexbtError(f"{out}: could not write the image")
    return {"snapshot": str(out), "tick": tick["tick"], "time": tick["time"], "camera": camera,
            "width": size[0], "height": size[1], "matches_recording": same}
