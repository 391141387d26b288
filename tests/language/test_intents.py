"""The table of intents is the one place a verb lives: the lexicon, and the speech grammar read
it, and a verb whose skill is missing is not understood."""

from flexbt.language.intents import INTENTS
from flexbt.language.lexicon import Entry, Lexicon, normalize
from flexbt.language.voice import grammar
from flexbt.scene.spec import load_scene_spec
from flexbt.trees.registry import SkillRegistry

SKILLS = set(SkillRegistry.default().skills)


def test_every_intent_needs_a_registered_skill_or_none():
    assert all(i.skill in SKILLS or i.skill == "" for i in INTENTS.values())


def test_every_phrase_of_an_intent_is_its_verb_in_the_lexicon():
    lex = Lexicon.build(load_scene_spec("cell"), SKILLS)
    for intent in INTENTS.values():
        for phrase in intent.phrases:
            assert Entry("verb", intent.name) in lex.entries[normalize(phrase)], phrase


def test_the_speech_grammar_has_a_rule_for_each_spoken_intent():
    text = grammar(Lexicon.build(load_scene_spec("cell"), SKILLS))
    for intent in INTENTS.values():
        assert (f"<v_{intent.name}> =" in text) == bool(intent.spoken), intent.name


def test_a_verb_whose_skill_is_not_registered_is_not_a_verb():
    lex = Lexicon.build(load_scene_spec("cell"), SKILLS - {"inspect"})
    assert "inspect" not in lex.verbs_available
    assert all(e.kind != "verb" for e in lex.entries.get("examine", []))
