"""A fixed camera's layers: what cannot move drawn once, the rest each frame, the same picture."""

import mujoco
import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.sim.layered_camera import LayeredCamera, layers_apply, moving_bodies
from flexbt.sim.offscreen import OffscreenRenderer

XML = """
<mujoco>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="64" height="64"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5"
             width="64" height="64"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 3"/>
    <light pos="1 -1 2" dir="-1 1 -2"/>
    <geom type="plane" size="2 2 0.1" material="grid"/>
    <body name="table" pos="0 0.3 0.2">
      <geom type="box" size="0.3 0.2 0.02" rgba="0.8 0.7 0.5 1"/>
    </body>
    <body name="arm" pos="0 0 0.1">
      <joint name="hinge" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.4 0 0.3" size="0.04" rgba="1 0 0 1"/>
      <body name="hand" pos="0.4 0 0.3">
        <joint type="slide" axis="0 0 1"/>
        <geom type="sphere" size="0.06" rgba="0 1 0 1"/>
        <camera name="on_hand" pos="0 0 0.1"/>
      </body>
    </body>
    <body name="cup" pos="0.1 0.3 0.27"><freejoint/><geom type="cylinder" size="0.04 0.05"/></body>
    <body name="person" mocap="true" pos="-0.5 0.2 0.4">
      <geom type="capsule" size="0.1 0.3" rgba="0.9 0.6 0.4 1"/>
    </body>
    <camera name="fixed" pos="0 -1.5 1.2" xyaxes="1 0 0 0 0.6 0.8"/>
  </worldbody>
</mujoco>
"""


@pytest.fixture(scope="module")
def scene():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _moved(model, data):
    data.qpos[0], data.qpos[1] = 0.9, 0.05   # the arm turned, the hand raised
    data.qpos[2:5] = 0.0, 0.2, 0.25           # the cup pushed over the table's edge
    data.mocap_pos[0] = -0.2, 0.0, 0.4        # the person stepped in front
    mujoco.mj_fwdPosition(model, data)


def test_moving_bodies_are_those_with_a_joint_above_them_or_mocap(scene):
    model, _ = scene
    moving = moving_bodies(model)
    assert [model.body(b).name for b in range(model.nbody) if moving[b]] == \
        ["arm", "hand", "cup", "person"]


def test_the_layers_picture_is_the_full_render(scene):
    model, data = scene
    layered = LayeredCamera(model, model.camera("fixed").id, 160, 120)
    full = OffscreenRenderer(model, 160, 120, preview=True)
    _moved(model, data)
    want = full.render(data, model.camera("fixed").id)[0]
    got = layered.render(data)
    assert np.abs(got.astype(int) - want).max() <= 1
    assert (got != full.render(mujoco.MjData(model), model.camera("fixed").id)[0]).any()
    assert list(model.geom_group) == [0] * model.ngeom  # the caller's model is left as it was
    layered.close()
    full.close()


def test_a_camera_on_a_moving_body_has_no_fixed_layer(scene):
    model, _ = scene
    assert layers_apply(model, model.camera("fixed").id)
    assert not layers_apply(model, model.camera("on_hand").id)
    with pytest.raises(FlexbtError, match="has no fixed layer"):
        LayeredCamera(model, model.camera("on_hand").id, 64, 48)
