"""Words: the corpus of phrasings gives its steps (flexbt bench words), nonsense is refused with
nothing run, several typos are reported at once, particles and deictic words mean what they say,
and the locations have Chinese names."""

import json

import pytest

from flexbt.bench.words import CORPUS, bench_words, load_corpus
from flexbt.cli import main
from flexbt.language.lexicon import Lexicon
from flexbt.language.parser import CommandParser
from flexbt.language.view import SceneView
from flexbt.scene.spec import load_scene_spec
from flexbt.trees.registry import SkillRegistry

SCENE = load_scene_spec("cell")
LEXICON = Lexicon.build(SCENE, set(SkillRegistry.default().skills))
PARSER = CommandParser(LEXICON)


def _steps(text, **view):
    result = PARSER.parse(text, SceneView(SCENE, **view))
    assert result.ok, (text, result.error)
    return [f"{s.skill} {next(iter(s.args.values()))}" for s in result.steps]


def test_the_corpus_is_large_and_bilingual():
    phrasings, nonsense = load_corpus(CORPUS)
    assert len(phrasings) >= 400 and len(nonsense) >= 20
    assert sum(not p.text.isascii() for p in phrasings) >= 100


def test_bench_words_covers_the_corpus_and_refuses_nonsense(capsys):
    assert main(["bench", "words", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"phrasings", "correct", "coverage", "rejected_correctly",
            "latency_ms_median"} <= set(out)
    assert out["coverage"] >= 0.97, out["misses"]
    assert out["rejected_correctly"] == out["nonsense"], out["nonsense_accepted"]


def test_a_corpus_with_a_wrong_step_counts_it_missed(tmp_path):
    corpus = tmp_path / "c.yaml"
    corpus.write_text("groups:\n  - steps: navigate station_a\n    said: [go to station b]\n"
                      "nonsense: [dance]\n")
    out = bench_words(corpus)
    assert out["correct"] == 0 and out["misses"][0]["got"] == ["navigate station_b"]


def test_several_typos_are_reported_at_once():
    result = PARSER.parse("pik up the red cupp and put it on the trey", SceneView(SCENE))
    assert "'pik' (did you mean: pick" in result.error and "'cupp' (did you mean: cup" in \
        result.error and "'trey' (did you mean: tray" in result.error
    assert result.pointer.splitlines()[1].count("^") == len("pik") + len("cupp") + len("trey")


@pytest.mark.parametrize("text, want", [
    ("move the cup from station b to bin a", ["navigate station_b", "perceive blue_cup",
                                               "grasp blue_cup", "navigate bin_a",
                                               "place bin_a"]),
    ("take the red cup to the tray", ["navigate station_a", "perceive red_cup",
                                      "grasp red_cup", "navigate tray", "place tray"]),
    ("把红杯子从A工位拿到托盘", ["navigate station_a", "perceive red_cup", "grasp red_cup",
                                "navigate tray", "place tray"]),
])
def test_particles_say_where_from_and_where_to(text, want):
    assert _steps(text) == want


def test_here_and_there():
    assert _steps("put it here", held_object="red_cup", at="station_b") == ["place station_b"]
    assert _steps("放到那里", held_object="red_cup", at="station_a", place="bin_a") == [
        "navigate bin_a", "place bin_a"]
    result = PARSER.parse("put it there", SceneView(SCENE, held_object="red_cup"))
    assert "no place was named before it" in result.error


def test_every_location_and_tool_has_a_chinese_name():
    for name in SCENE.locations:
        assert LEXICON.chinese("location", name), name
    for tool in SCENE.tools.names:
        assert LEXICON.chinese("tool", tool), tool
    assert LEXICON.chinese("location", "station_a")[0] == "A工位"
