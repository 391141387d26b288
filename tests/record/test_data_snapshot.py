import mujoco
import numpy as np

from flexbt.record.data_snapshot import FIELDS, DataSnapshot

_XML = """<mujoco><worldbody>
  <body name="box" pos="0 0 1"><freejoint/><geom type="box" size=".1 .1 .1"/>
    <site name="s" pos=".1 0 0"/></body>
  <body name="hand" mocap="true" pos="1 0 1"/>
  <geom type="plane" size="2 2 .1"/></worldbody></mujoco>"""


def test_a_loaded_copy_reads_as_the_data_did_when_it_was_captured():
    m = mujoco.MjModel.from_xml_string(_XML)
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 20)
    snap = DataSnapshot(d)
    copy = snap.capture()
    before = {name: getattr(d, name).copy() for name in FIELDS}
    mujoco.mj_step(m, d, 50)  # the simulation goes on: the copy does not
    snap.load(copy)
    for name in FIELDS:
        assert getattr(snap, name).shape == before[name].shape
        assert np.array_equal(getattr(snap, name), before[name]), name
    assert not np.array_equal(snap.qpos, d.qpos)
