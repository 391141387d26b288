"""A fixed camera's layers: what cannot move drawn once, the rest each frame, the same picture."""

import mujoco
import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.sim.layered_camera import LayeredCamera, layers_apply, moving_bodies
from flexbt.sim.offscreen import OffscreenRenderer


def _moved(model, data):
    data.qpos[0], data.qpos[1] = 0.9, 0.05   # the arm turned, the hand raised
    data.qpos[2:5] = 0.0, 0.2, 0.25           # the cup pushed over the table's edge
    data.mocap_pos[0] = -0.2, 0.0, 0.4        # the person stepped in front
    mujoco.mj_fwdPosition(model, data)


def test_moving_bodies_are_those_with_a_joint_above_them_or_mocap(moving_world):
    model, _ = moving_world
    moving = moving_bodies(model)
    assert [model.body(b).name for b in range(model.nbody) if moving[b]] == \
        ["arm", "hand", "cup", "person"]


def test_the_layers_picture_is_the_full_render(moving_world):
    model, data = moving_world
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


def test_a_camera_on_a_moving_body_has_no_fixed_layer(moving_world):
    model, _ = moving_world
    assert layers_apply(model, model.camera("fixed").id)
    assert not layers_apply(model, model.camera("on_hand").id)
    with pytest.raises(FlexbtError, match="has no fixed layer"):
        LayeredCamera(model, model.camera("on_hand").id, 64, 48)
