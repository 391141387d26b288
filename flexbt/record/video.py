"""Video of a recorded run: the run re-simulated from the state it started in (bitwise the same
physics), a camera rendered at the video's frame rate, with an overlay (time, the running skill
and its feedback, the tree's active path), encoded as H.264 MP4 with the ffmpeg that the
``imageio-ffmpeg`` wheel ships (every browser plays it; no system install)."""

from __future__ import annotations

import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import py_trees

from flexbt.errors import FlexbtError, InvalidValueError
from flexbt.record.encoder import Encoder
from flexbt.record.frame_pool import FrameJob, FramePool, default_workers, frame_renderer
from flexbt.record.recording import Recording

Status = py_trees.common.Status
POOL_FROM_FRAMES = 150  # a video this long renders in worker processes by default


@dataclass(frozen=True)
class VideoOptions:
    """What to film: the camera, frame rate and size, and the stretch of simulated time."""

    camera: str = "overview"
    fps: float = 30.0
    width: int = 640
    height: int = 480
    start: float | None = None   # s of simulated time (the recording's start by default)
    end: float | None = None
    workers: int | None = None   # render processes (None: by the cores; 0: in line)

    def __post_init__(self) -> None:
        if not 0 < self.fps <= 120:
            raise InvalidValueError(f"--fps {self.fps:g}: give a frame rate in (0, 120]")
        if self.width % 2 or self.height % 2 or self.width < 64 or self.height < 64:
            raise InvalidValueError(f"{self.width}x{self.height}: a video's sides are even "
                                    f"numbers of at least 64 pixels")
        if self.start is not None and self.end is not None and self.end <= self.start:
            raise InvalidValueError(f"--from {self.start:g} --to {self.end:g}: the end comes "
                                    f"before the start")
        if self.workers is not None and self.workers < 0:
            raise InvalidValueError(f"{self.workers} render workers: give 0 (in line) or more")


def overlay(image: np.ndarray, lines: list[str]) -> np.ndarray:
    """Text in the top left corner, on a dark band, drawn into ``image`` (any channel order)."""
    height = 8 + 18 * len(lines)
    image[:height] //= 2
    for k, line in enumerate(lines):
        cv2.putText(image, line.encode("ascii", "replace").decode(), (8, 20 + 18 * k),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    return image


def running_path(root: py_trees.behaviour.Behaviour) -> tuple[list[str], str]:
    """(the names from the root to the deepest running node, that node's feedback)."""
    path, node, leaf = [], root, None
    while node is not None and node.status == Status.RUNNING:
        path.append(node.name)
        leaf, node = node, next((c for c in node.children if c.status == Status.RUNNING), None)
    return path, leaf.feedback_message if leaf is not None else ""


class _Filmer:
    """An executive observer that films a frame each time the video's clock passes (in line,
    or handed to a ``FramePool``), and checks each tick's state against the recording's."""

    def __init__(self, rec: Recording, options: VideoOptions, writer: Any,
                 render: Callable[[Any], np.ndarray] | None = None,
                 pool: FramePool | None = None) -> None:
        """``render``: a posed state's picture (in line); else frames go to ``pool``."""
        self.options, self.writer, self.render, self.pool = options, writer, render, pool
        self.hashes = {t["tick"]: t.get("state_hash") for t in rec.ticks}
        self.next_frame = options.start
        self.frames = self.diverged = 0
        self.render_s = 0.0

    def __call__(self, ex: Any) -> None:
        world = ex.world
        d = world.data
        if self.hashes.get(ex.ticks) not in (None, zlib.crc32(d.qpos.tobytes() +
                                                             d.qvel.tobytes())):
            self.diverged += 1
        o = self.options
        if self.next_frame is None:
            self.next_frame = world.time
        if world.time + 1e-9 < self.next_frame or (o.end is not None and world.time > o.end):
            return
        path, feedback = running_path(ex.tree.root)
        lines = [f"t = {world.time:6.2f} s   {ex.mission.name}",
                 " > ".join(path[-3:]) or str(ex.tree.root.status.name).lower()]
        if feedback:
            lines.append(feedback[:90])
        repeats = 0
        while self.next_frame <= world.time + 1e-9:  # a frame for each period passed
            repeats += 1
            self.next_frame += 1.0 / o.fps
        self.frames += repeats
        if self.pool is not None:
            self.pool.submit(frame_job(d, lines, repeats))
            return
        t0 = time.perf_counter()
        image = self.render(d)
        self.render_s += time.perf_counter() - t0
        frame = overlay(image, lines).tobytes()
        for _ in range(repeats):
            self.writer.send(frame)


def frame_job(data: Any, lines: list[str], repeats: int) -> FrameJob:
    """What a picture of ``data``'s state needs, copied."""
    return FrameJob(data.qpos.copy(), data.mocap_pos.copy(), data.mocap_quat.copy(),
                    tuple(lines), repeats)


def _workers(rec: Recording, options: VideoOptions) -> int:
    """Render processes: as asked; by default one per core beyond two, for videos long enough
    to pay for starting them (a few seconds each), else none."""
    if options.workers is not None:
        return options.workers
    start = options.start if options.start is not None else rec.ticks[0]["time"]
    end = options.end if options.end is not None else rec.ticks[-1]["time"]
    return default_workers() if (end - start) * options.fps >= POOL_FROM_FRAMES else 0


def render_video(rec: Recording, out: str | Path, options: VideoOptions | None = None,
                 skills: tuple[Path, ...] = ()) -> dict[str, Any]:
    """Film a recording into ``out`` (.mp4, H.264); what was made and how long it took."""
    from flexbt.record.replay import executive_as_recorded

    out = Path(out)
    if out.suffix.lower() != ".mp4":
        raise FlexbtError(f"{out}: the video is an MP4 file; give a name ending in .mp4")
    options = options or VideoOptions()
    start_wall = time.perf_counter()
    executive = executive_as_recorded(rec, skills)
    world = executive.world
    camera = world._camera_id(options.camera)  # an unknown camera says so before encoding
    out.parent.mkdir(parents=True, exist_ok=True)
    writer = Encoder(out, options.width, options.height, options.fps)
    workers = _workers(rec, options)
    pool, render = None, None
    if workers:
        pool = FramePool(world.model, camera, options.width, options.height, writer.send,
                         workers)
    else:
        render = frame_renderer(world.model, camera, options.width, options.height)
    filmer = _Filmer(rec, options, writer, render, pool)
    executive.observers.append(filmer)
    try:
        executive.run(max_ticks=len(rec.ticks))
        if pool is not None:
            pool.close()
    except BaseException:
        if pool is not None:
            pool.abort()
        raise
    finally:
        writer.close()
        world.close()
    if filmer.frames == 0:
        out.unlink(missing_ok=True)
        raise FlexbtError(f"{rec.path}: no frame between --from and --to (the run lasted until "
                          f"t={rec.ticks[-1]['time']:.2f} s)")
    return {"video": str(out), "frames": filmer.frames, "fps": options.fps,
            "width": options.width, "height": options.height, "camera": options.camera,
            "seconds": filmer.frames / options.fps, "wall_s": time.perf_counter() - start_wall,
            "render_s": filmer.render_s, "ticks_diverged": filmer.diverged,
            "render_workers": workers}
