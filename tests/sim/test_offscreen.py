import mujoco
import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.sim.offscreen import OffscreenRenderer
from tests.conftest import posed

XML = """
<mujoco>
  <visual><global offwidth="320" offheight="240"/></visual>
  <worldbody>
    <light pos="0 0 3"/>
    <geom type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom type="box" pos="0.2 0 0.1" size="0.1 0.1 0.1" rgba="1 0 0 1"/>
    <geom type="sphere" pos="-0.3 0.2 0.15" size="0.15" rgba="0 0 1 1"/>
    <camera name="cam" pos="0 -1.2 0.8" xyaxes="1 0 0 0 0.6 0.8"/>
  </worldbody>
</mujoco>
"""


@pytest.fixture(scope="module")
def scene():
    return posed(XML)


def test_images_equal_mujocos_renderer(scene):
    model, data = scene
    ours = OffscreenRenderer(model, 160, 120)
    rgb, depth = ours.render(data, 0, depth=True)
    with mujoco.Renderer(model, 120, 160) as ref:
        ref.update_scene(data, camera=0)
        want_rgb = ref.render()
        ref.enable_depth_rendering()
        want_depth = ref.render()
    np.testing.assert_array_equal(rgb, want_rgb)
    np.testing.assert_allclose(depth, want_depth, rtol=1e-6)
    ours.close()


def test_renderers_share_a_context_and_keep_their_own_size(scene):
    model, data = scene
    a, b = OffscreenRenderer(model, 64, 48), OffscreenRenderer(model, 320, 240)
    assert a.render(data, 0)[0].shape == (48, 64, 3)
    assert b.render(data, 0)[0].shape == (240, 320, 3)
    assert model.vis.global_.offwidth == 320  # the model's buffer size is left as it was
    a.close()
    b.close()


def test_render_after_close_is_an_error(scene):
    model, data = scene
    r = OffscreenRenderer(model, 32, 32)
    r.close()
    with pytest.raises(FlexbtError, match="after close"):
        r.render(data, 0)


def test_glfw_without_a_display_is_a_clear_error(scene, monkeypatch):
    from flexbt.sim import offscreen

    monkeypatch.setenv("MUJOCO_GL", "glfw")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setattr(offscreen, "_local", __import__("threading").local())
    with pytest.raises(FlexbtError, match="headless rendering needs MUJOCO_GL=egl"):
        OffscreenRenderer(scene[0], 32, 32)
