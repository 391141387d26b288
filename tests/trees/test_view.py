"""Tree views: each skill with its arguments, a legend for the markers, and a picture without
Graphviz."""

from pathlib import Path

import cv2

from flexbt.cli import main
from flexbt.trees.loader import load_mission
from flexbt.trees.view import LEGEND, tree_png, tree_text

TREES = Path(__file__).resolve().parents[2] / "trees"


def test_the_text_tree_shows_arguments_and_a_legend():
    text = tree_text(load_mission(TREES / "pick_and_place.tree").root)
    assert "--> navigate  to=station_a" in text and "--> place2  on=tray" in text
    assert "[o] pick red_cup" in text and "-^- retry" in text
    assert text.endswith(LEGEND) and "[-] sequence: its children in order" in LEGEND


def test_defaults_are_left_out_of_the_arguments(tmp_path):
    path = tmp_path / "m.tree"
    path.write_text("tree:\n  perceive: {object: red_cup, camera: head}\n")
    assert tree_text(load_mission(path).root, legend=False) == "--> perceive  object=red_cup"


def test_the_picture_is_a_png_of_every_node(tmp_path):
    root = load_mission(TREES / "pick_and_place.tree").root
    image = cv2.imread(str(tree_png(root, tmp_path / "tree.png")))
    def depth(node):
        return 1 + max((depth(c) for c in node.children), default=0)

    assert image is not None and image.shape[0] == depth(root) * (44 + 36) + 36  # a row a level
    assert (image < 250).any()  # drawn on, not blank


def test_show_and_do_dry_run_print_arguments(tmp_path, capsys):
    assert main(["show", str(TREES / "survey.tree"), "--png", str(tmp_path / "s.png")]) == 0
    out = capsys.readouterr().out
    assert "to=" in out and "legend:" in out and (tmp_path / "s.png").is_file()
    assert main(["do", "go to station b", "--dry-run"]) == 0
    assert "--> navigate  to=station_b" in capsys.readouterr().out
