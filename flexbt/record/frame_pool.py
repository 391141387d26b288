"""FramePool: a video's frames rendered in worker processes while the run is re-simulated.

A software rasteriser renders one frame on one core (llvmpipe's threads do not help a small
scene), and a frame costs several times a tick's physics: rendered in line, the renders are most
of a video's wall time. Here the re-simulation only copies what a picture depends on (the joint
positions and the mocap bodies' poses: people) and the overlay's lines; each worker, with its own
copy of the model and its own GL context, poses the model from them (``mj_fwdPosition``) and
renders (``frame_renderer``), and the frames come back in order to one writer thread (the
encoder). The pictures are the ones the re-simulating world would render (a test compares them).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from flexbt.errors import FlexbtError

_DONE = None  # the end of the jobs


@dataclass(frozen=True)
class FrameJob:
    """What one frame shows: the state's positions, the overlay's lines, how many times the
    frame is written (a tick that passes several frame periods)."""

    qpos: np.ndarray
    mocap_pos: np.ndarray
    mocap_quat: np.ndarray
    lines: tuple[str, ...]
    repeats: int = 1


def frame_renderer(model: mujoco.MjModel, camera: int, width: int,
                   height: int) -> Callable[[mujoco.MjData], np.ndarray]:
    """A preview picture of a posed state: a camera fixed in the world draws what cannot move
    once (``LayeredCamera``, a quarter of the cost), a moving one draws everything."""
    from flexbt.sim.layered_camera import LayeredCamera, layers_apply
    from flexbt.sim.offscreen import OffscreenRenderer

    if layers_apply(model, camera):
        return LayeredCamera(model, camera, width, height).render
    renderer = OffscreenRenderer(model, width, height, preview=True)
    return lambda posed: renderer.render(posed, camera)[0]


_worker: dict[str, Any] = {}


def _start_worker(model: mujoco.MjModel, camera: int, width: int, height: int) -> None:
    # a failing initializer makes the pool start another worker without end: the failure is
    # kept and raised by the first frame instead
    try:
        _worker.update(model=model, data=mujoco.MjData(model),
                       render=frame_renderer(model, camera, width, height))
    except Exception as error:
        _worker["error"] = error


def _pose(model: mujoco.MjModel, data: mujoco.MjData, job: FrameJob) -> None:
    data.qpos[:], data.mocap_pos[:], data.mocap_quat[:] = job.qpos, job.mocap_pos, job.mocap_quat
    mujoco.mj_fwdPosition(model, data)


def _render(job: FrameJob) -> tuple[bytes, int]:
    from flexbt.record.video import overlay

    if "error" in _worker:
        raise FlexbtError(f"a render worker could not start: {_worker['error']}")
    _pose(_worker["model"], _worker["data"], job)
    return overlay(_worker["render"](_worker["data"]), list(job.lines)).tobytes(), job.repeats


def default_workers() -> int:
    """One per core beyond the two that the re-simulation and the encoder keep busy (none on a
    2-core machine: rendered in line, a video was faster there than with two workers)."""
    return max(0, (os.cpu_count() or 1) - 2)


class FramePool:
    """``submit(job)`` from the re-simulation; ``write(frame_bytes)`` gets each frame in order,
    from a thread of this pool; ``close()`` waits for the last. At most ``ahead`` frames are
    pending at once (the re-simulation waits for the renders beyond that)."""

    def __init__(self, model: mujoco.MjModel, camera: int, width: int, height: int,
                 write: Callable[[bytes], None], workers: int | None = None,
                 ahead: int = 16) -> None:
        workers = default_workers() if workers is None else workers
        if workers < 1 or ahead < 1:
            raise FlexbtError(f"a frame pool needs at least one worker and one frame ahead, got "
                              f"{workers} and {ahead}")
        self._write, self._slots = write, threading.Semaphore(ahead)
        self._jobs: queue.Queue[FrameJob | None] = queue.Queue()
        self._error: BaseException | None = None
        # spawned, not forked: a process forked after GL was used hangs in its first GL call
        self._pool = mp.get_context("spawn").Pool(workers, _start_worker,
                                                  (model, camera, width, height))
        self._writer = threading.Thread(target=self._drain, name="frame-writer", daemon=True)
        self._writer.start()

    def submit(self, job: FrameJob) -> None:
        self._raise()
        while not self._slots.acquire(timeout=0.5):
            self._raise()
        self._jobs.put(job)

    def _each_job(self):
        while (job := self._jobs.get()) is not _DONE:
            yield job

    def _drain(self) -> None:
        try:
            for frame, repeats in self._pool.imap(_render, self._each_job()):
                for _ in range(repeats):
                    self._write(frame)
                self._slots.release()
        except BaseException as error:  # raised in the re-simulation's thread by submit()
            self._error = error

    def _raise(self) -> None:
        if self._error is not None:
            raise FlexbtError(f"rendering a video frame failed: {self._error}") from self._error

    def close(self) -> None:
        """Wait for every submitted frame to be written, then stop the workers."""
        self._jobs.put(_DONE)
        self._writer.join()
        self._pool.close()
        self._pool.join()
        self._raise()

    def abort(self) -> None:
        """Stop at once (the run failed): pending frames are dropped."""
        self._jobs.put(_DONE)
        self._pool.terminate()
        self._writer.join(timeout=5)
