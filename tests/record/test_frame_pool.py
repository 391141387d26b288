"""Video frames rendered by worker processes: the pictures rendered in line, in order."""

import mujoco
import pytest

from flexbt.errors import FlexbtError
from flexbt.record.frame_pool import FrameJob, FramePool, frame_renderer
from flexbt.record.video import overlay


def _jobs(model):
    data = mujoco.MjData(model)
    for k in range(5):
        data.qpos[0] = 0.4 * k
        data.mocap_pos[0, 0] = -0.5 + 0.1 * k
        yield FrameJob(data.qpos.copy(), data.mocap_pos.copy(), data.mocap_quat.copy(),
                       (f"frame {k}",), repeats=1 + (k == 2))


def test_frames_from_workers_are_the_in_line_pictures_in_order(moving_world):
    model, _ = moving_world
    camera = model.camera("fixed").id
    jobs = list(_jobs(model))
    data = mujoco.MjData(model)
    render = frame_renderer(model, camera, 96, 64)
    want = []
    for job in jobs:
        data.qpos[:], data.mocap_pos[:] = job.qpos, job.mocap_pos
        mujoco.mj_fwdPosition(model, data)
        want += [overlay(render(data), list(job.lines)).tobytes()] * job.repeats
    got = []
    pool = FramePool(model, camera, 96, 64, got.append, workers=2, ahead=2)
    for job in jobs:
        pool.submit(job)
    pool.close()
    assert len(got) == 6 and got == want
    assert len({frame for frame in got}) == 5  # each state its own picture


def test_a_worker_that_cannot_start_fails_the_video_with_the_reason(moving_world):
    model, _ = moving_world
    pool = FramePool(model, model.ncam + 3, 96, 64, lambda frame: None, workers=1)
    with pytest.raises(FlexbtError, match="a render worker could not start"):
        for job in _jobs(model):
            pool.submit(job)
        pool.close()
    pool.abort()


def test_a_pool_needs_a_worker(moving_world):
    model, _ = moving_world
    with pytest.raises(FlexbtError, match="at least one worker"):
        FramePool(model, 0, 96, 64, lambda frame: None, workers=0)
