"""Inspection: a flawed part fails with the reason and is set aside; good parts pass."""

from pathlib import Path

import pytest

from flexbt.errors import ConfigError
from flexbt.scene.spec import load_scene_spec
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

TREES = Path(__file__).resolve().parents[2] / "trees"


def _inspect(tmp_path, name):
    path = tmp_path / "i.tree"
    path.write_text(f"tree:\n  sequence:\n    - navigate: {{to: station_a}}\n"
                    f"    - perceive: {{object: {name}}}\n    - inspect: {{object: {name}}}\n")
    return Executive(load_mission(path)).run()


def test_good_part_passes(tmp_path):
    assert _inspect(tmp_path, "green_box").status == "success"


def test_flawed_part_fails_with_the_reason(tmp_path):
    result = _inspect(tmp_path, "yellow_box")  # the cell's flawed part (cell.yaml: defects)
    assert result.status == "failure"
    assert "yellow_box fails inspection" in result.failures[-1]["reason"]
    assert "marks" in result.failures[-1]["reason"]


def test_unknown_defect_kind_lists_the_kinds(tmp_path):
    from flexbt.paths import scenes_dir

    src = scenes_dir() / "cell"
    for f in src.iterdir():
        (tmp_path / f.name).write_text(f.read_text())
    cfg = tmp_path / "cell.yaml"
    cfg.write_text(cfg.read_text().replace("yellow_box: marks", "yellow_box: dents"))
    with pytest.raises(ConfigError, match="unknown defect 'dents'; defects are: marks"):
        load_scene_spec(cfg)


def test_a_good_cup_against_a_dark_tray_shows_no_marks_at_its_outline():
    """r2's head on the red cup set in the tray at a turn that puts the handle at its outline
    (state saved from an order shift): the edge pixels blend the red with the dark tray, and
    counted, they failed a good part (25 'marks')."""
    import json

    import mujoco

    from flexbt.orders.cell import OrderCell
    from flexbt.orders.queue import OrderQueue
    from flexbt.trees.context import perception_session
    from skills.inspect import MARK_PIXELS, side_marks

    state = json.loads((Path(__file__).parent / "red_cup_in_tray_r2.json").read_text())
    world = OrderCell(OrderQueue(":memory:")).ex.world
    assert world.model.nq == len(state["qpos"]), "the cell changed: save the state again"
    world.data.qpos[:] = state["qpos"]
    world.data.qvel[:] = 0.0
    mujoco.mj_forward(world.model, world.data)
    robot = world.robots["r2"]
    session = perception_session(world, robot)
    look = session.look("head")
    cup = next(d for d in look.detections if d.name == "red_cup")
    pose = session.camera("head").pose(session.model.state_configuration(robot.state()))
    assert side_marks(look.image, pose, cup, world.scene.objects.get("red_cup").height) < \
        MARK_PIXELS


def test_the_retreat_from_a_part_just_set_aside_may_touch_it():
    """inspection_loop seed 94: the flawed yellow box set in bin B, the pads start inside its
    believed (padded) box, and the retreat was refused at 0.000 m as a collision with it."""
    result = Executive(load_mission(TREES / "inspection_loop.tree"), seed=94).run()
    assert result.ok, (result.failures, result.expectations)
