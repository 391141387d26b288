"""Where the parser says an object is: the location it stands on or in, by height too (the high
board of a shelf over the low one, the tray on its station)."""

import numpy as np
import pytest

from flexbt.language.view import SceneView
from flexbt.perception.world_model import ObjectEstimate, WorldModel
from flexbt.scene.spec import load_scene_spec

SCENE = load_scene_spec("cell")


@pytest.mark.parametrize("name, position, where", [
    ("green_box", (-0.35, 1.61, 0.97), "shelf_high"),   # its board at 0.95, the low one at 0.55
    ("green_box", (-0.35, 1.61, 0.575), "shelf_low"),
    ("red_cup", (1.20, -1.10, 0.81), "tray"),           # the tray stands on station_b
    ("red_cup", (1.25, -0.70, 0.79), "station_b"),
])
def test_an_object_is_where_it_stands(name, position, where):
    spec = SCENE.objects.get(name)
    wm = WorldModel()
    wm.objects[name] = ObjectEstimate(name, spec.cls, spec.colour, np.array(position), None,
                                      np.array(spec.size), 0.9, "head", 1.0)
    assert SceneView(SCENE, wm).where(name) == where
