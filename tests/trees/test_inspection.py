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
