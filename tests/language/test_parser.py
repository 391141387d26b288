"""The parser over the built-in cell: phrasings in English and Chinese, to skill steps."""

import pytest

from flexbt.language.lexicon import Lexicon
from flexbt.language.parser import CommandParser
from flexbt.language.view import SceneView
from flexbt.scene.spec import load_scene_spec
from flexbt.trees.registry import SkillRegistry

SCENE = load_scene_spec("cell")
PARSER = CommandParser(Lexicon.build(SCENE, set(SkillRegistry.default().skills)))

PICK_RED = [("navigate", "station_a"), ("perceive", "red_cup"), ("grasp", "red_cup")]
PICK_BLUE = [("navigate", "station_b"), ("perceive", "blue_cup"), ("grasp", "blue_cup")]
RED_TO_TRAY = [*PICK_RED, ("navigate", "tray"), ("place", "tray")]
BLUE_TO_BIN_A = [*PICK_BLUE, ("navigate", "bin_a"), ("place", "bin_a")]
GO_B = [("navigate", "station_b")]


def steps(text, **view):
    result = PARSER.parse(text, SceneView(SCENE, **view))
    assert result.ok, (text, result.error, result.question)
    return [(s.skill, next(iter(s.args.values()))) for s in result.steps]


@pytest.mark.parametrize("text", [
    "pick up the red cup and put it on the tray",
    "Pick up the red cup, then put it on the tray.",
    "please pick up the red cup and place it in the tray",
    "Could you grab the red cup and drop it in the tray?",
    "take the red cup then put it on the tray",
    "put the red cup on the tray",
    "place the red cup onto the tray please",
    "PUT THE RED CUP IN THE TRAY",
    "can you put the red cup on the tray",
    "put red_cup on tray",
    "grab the red cup and then place it on the tray",
    "pick the red cup on station a and put it on the tray",
    "put the cup on station a on the tray",
    "pick up the red mug and put it in the tray",
    "把红色杯子放到托盘上",
    "把红杯子放在托盘上",
    "请把红色的杯子放到托盘里",
    "拿起红色杯子然后放到托盘上",
    "抓起红杯子，再放到托盘上",
    "请帮我把A站的红杯子放到托盘上",
    "拿红色杯子，然后把它放到托盘上",
    "取红色杯子然后放进托盘",
])
def test_red_cup_to_the_tray(text):
    assert steps(text) == RED_TO_TRAY


@pytest.mark.parametrize("text", [
    "pick up the blue cup and put it in bin a",
    "grab the cup on station b and drop it into bin a",
    "put the blue cup in bin_a",
    "place the blue cup in bin a please",
    "拿起蓝色杯子然后放到A料箱",
    "把蓝杯子放进料箱A",
    "把B工位的杯子放到A号料箱里",
])
def test_blue_cup_to_bin_a(text):
    assert steps(text) == BLUE_TO_BIN_A


@pytest.mark.parametrize("text", [
    "go to station b", "Go to Station B.", "move to station b", "drive to station b please",
    "navigate to station_b", "去工位B", "移动到B工位", "请去B站", "到工位b", "前往B号工位",
])
def test_go(text):
    assert steps(text) == GO_B


@pytest.mark.parametrize(("text", "want"), [
    ("pick up the red cup", PICK_RED),
    ("grab the red cup", PICK_RED),
    ("拿起红色杯子", PICK_RED),
    ("抓红杯子", PICK_RED),
    ("find the blue cup", [("navigate", "station_b"), ("perceive", "blue_cup")]),
    ("look for the cup on station b", [("navigate", "station_b"), ("perceive", "blue_cup")]),
    ("找蓝色杯子", [("navigate", "station_b"), ("perceive", "blue_cup")]),
    ("inspect the yellow box", [("navigate", "station_a"), ("perceive", "yellow_box"),
                                ("inspect", "yellow_box")]),
    ("check the yellow box", [("navigate", "station_a"), ("perceive", "yellow_box"),
                              ("inspect", "yellow_box")]),
    ("检查黄色盒子", [("navigate", "station_a"), ("perceive", "yellow_box"),
                      ("inspect", "yellow_box")]),
    ("质检黄色的箱子", [("navigate", "station_a"), ("perceive", "yellow_box"),
                        ("inspect", "yellow_box")]),
    ("bring me the green box", [("navigate", "station_a"), ("perceive", "green_box"),
                                ("grasp", "green_box"), ("navigate", "home")]),
    ("fetch the green block", [("navigate", "station_a"), ("perceive", "green_box"),
                               ("grasp", "green_box"), ("navigate", "home")]),
    ("把绿色盒子拿过来", [("navigate", "station_a"), ("perceive", "green_box"),
                          ("grasp", "green_box"), ("navigate", "home")]),
    ("拿给我橙色圆柱", [("navigate", "station_a"), ("perceive", "orange_cylinder"),
                        ("grasp", "orange_cylinder"), ("navigate", "home")]),
    ("go to the low shelf", [("navigate", "shelf_low")]),
    ("move to the top shelf", [("navigate", "shelf_high")]),
    ("去下层货架", [("navigate", "shelf_low")]),
    ("go home", [("navigate", "home")]),
    ("回到原点", [("navigate", "home")]),
])
def test_other_intents(text, want):
    at = None if want[-1] == ("navigate", "home") else "home"
    assert steps(text, at=at) == want


@pytest.mark.parametrize("text", ["put all the boxes in bin b", "put every box in bin_b",
                                  "把所有的盒子放到B料箱"])
def test_all_expands_to_each(text):
    got = steps(text)
    assert [a for s, a in got if s == "grasp"] == ["green_box", "yellow_box", "red_box"]
    assert [a for s, a in got if s == "place"] == ["bin_b"] * 3


def test_two_objects_share_one_destination():
    got = steps("put the red cup and the blue cup on the tray")
    assert [a for s, a in got if s == "place"] == ["tray", "tray"]
    assert [a for s, a in got if s == "grasp"] == ["red_cup", "blue_cup"]


def test_pronouns_refer_to_what_was_named_or_held():
    assert steps("put it on the tray", held_object="red_cup") == [("navigate", "tray"),
                                                                  ("place", "tray")]
    assert steps("把它放到托盘上", referents=["blue_cup"]) == [
        *PICK_BLUE, ("navigate", "tray"), ("place", "tray")]


def test_already_at_the_place_skips_the_drive():
    assert steps("pick up the red cup", at="station_a")[0] == ("perceive", "red_cup")


@pytest.mark.parametrize(("text", "asked"), [
    ("pick up the red one", "which red one? 1) red_cup on station_a 2) red_box on station_b"),
    ("grab the cup", "which cup? 1) red_cup on station_a 2) blue_cup on station_b"),
    ("go to the shelf", "which shelf? 1) shelf_low 2) shelf_high"),
    ("拿起红色的东西", "which 红色的东西?"),
])
def test_ambiguity_is_asked_not_guessed(text, asked):
    result = PARSER.parse(text, SceneView(SCENE))
    assert result.question is not None and result.steps == []
    assert result.question.text.startswith(asked)


def test_an_answer_resolves_the_question():
    result = PARSER.parse("pick up the red one and put it on the tray", SceneView(SCENE))
    again = PARSER.parse(result.question.answer(2), SceneView(SCENE))
    assert [s.args for s in again.steps if s.skill == "grasp"] == [{"object": "red_box"}]


@pytest.mark.parametrize(("text", "word", "hint"), [
    ("pick up the purple cup", "purple", ""),
    ("pick up the red cpu", "cpu", "cup"),
    ("go to staton b", "staton", "station"),
    ("fly to the tray", "fly", ""),
    ("把红色杯子扔到托盘上", "扔", ""),
])
def test_unknown_words_are_pointed_at(text, word, hint):
    result = PARSER.parse(text, SceneView(SCENE))
    assert not result.ok and result.steps == []
    assert f"'{word}'" in result.error and hint in result.error
    assert "^" in result.pointer


@pytest.mark.parametrize(("text", "message"), [
    ("the red cup", "what should I do?"),
    ("put the red cup", "put it where?"),
    ("pick the red cup and the blue cup", "I am holding red_cup"),
    ("pick up the green cup", "there is no green cup here"),
    ("", "nothing to do"),
    ("please", "nothing to do"),
])
def test_incomplete_commands_say_what_is_missing(text, message):
    result = PARSER.parse(text, SceneView(SCENE))
    assert message in result.error and result.steps == []


@pytest.mark.parametrize("text", ["stop", "Stop!", "停", "停下", "halt"])
def test_stop(text):
    result = PARSER.parse(text, SceneView(SCENE))
    assert result.ok and result.stop and result.steps == []


def test_size_attribute_picks_the_extreme():
    # the cups are the same size: "the small cup" is still ambiguous; of the objects on
    # station a, the red cup holds the most and the yellow box the least
    assert PARSER.parse("pick the small cup", SceneView(SCENE)).question is not None
    assert steps("pick the big one on station a")[-1] == ("grasp", "red_cup")
    assert steps("拿起A站上最小的东西".replace("最", ""))[-1] == ("grasp", "yellow_box")


@pytest.mark.parametrize("text", ["change tool to suction", "change the tool to the suction cup",
                                  "换工具为吸盘", "请更换工具：吸盘", "switch tool to vacuum"])
def test_change_tool(text):
    assert steps(text) == [("navigate", "tool_stand"), ("change_tool", "suction")]
