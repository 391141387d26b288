"""Video frames rendered by worker processes: the pictures rendered in line, in order."""

import mujoco
import pytest

from flexbt.errors import FlexbtError
from flexbt.record.frame_pool import FrameJob, FramePool, frame_renderer
from flexbt.record.video import overlay

XML = """
<mujoco>
  <worldbody>
    <light pos="0 0 3"/>
    <geom type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>
    <body name="arm" pos="0 0 0.1">
      <joint type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.4 0 0.3" size="0.04" rgba="1 0 0 1"/>
    </body>
    <body name="person" mocap="true" pos="-0.5 0.2 0.4">
      <geom type="capsule" size="0.1 0.3" rgba="0.9 0.6 0.4 1"/>
    </body>
    <camera name="fixed" pos="0 -1.5 1.2" xyaxes="1 0 0 0 0.6 0.8"/>
  </worldbody>
</mujoco>
"""


def _jobs(model):
    data = mujoco.MjData(model)
    for k in range(5):
        data.qpos[0] = 0.4 * k
        data.mocap_pos[0, 0] = -0.5 + 0.1 * k
        yield FrameJob(data.qpos.copy(), data.mocap_pos.copy(), data.mocap_quat.copy(),
                       (f"frame {k}",), repeats=1 + (k == 2))


def test_frames_from_workers_are_the_in_line_pictures_in_order():
    model = mujoco.MjModel.from_xml_string(XML)
    jobs = list(_jobs(model))
    data = mujoco.MjData(model)
    render = frame_renderer(model, 0, 96, 64)
    want = []
    for job in jobs:
        data.qpos[:], data.mocap_pos[:] = job.qpos, job.mocap_pos
        mujoco.mj_fwdPosition(model, data)
        want += [overlay(render(data), list(job.lines)).tobytes()] * job.repeats
    got = []
    pool = FramePool(model, 0, 96, 64, got.append, workers=2, ahead=2)
    for job in jobs:
        pool.submit(job)
    pool.close()
    assert len(got) == 6 and got == want
    assert len({frame for frame in got}) == 5  # each state its own picture


def test_a_pool_needs_a_worker():
    model = mujoco.MjModel.from_xml_string(XML)
    with pytest.raises(FlexbtError, match="at least one worker"):
        FramePool(model, 0, 96, 64, lambda frame: None, workers=0)
