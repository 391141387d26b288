"""Tab completion at any position of a command, in both languages, and of meta-commands'
arguments."""

import pytest
from prompt_toolkit.completion import CompleteEvent
from prompt_toolkit.document import Document

from flexbt.language.completer import CommandCompleter
from flexbt.language.lexicon import Lexicon
from flexbt.scene.spec import load_scene_spec
from flexbt.trees.registry import SkillRegistry


@pytest.fixture(scope="module")
def completer():
    lexicon = Lexicon.build(load_scene_spec("cell"), set(SkillRegistry.default().skills))
    return CommandCompleter(lexicon, [":save", ":record", ":reset", ":quit"])


def _complete(completer, text):
    event = CompleteEvent(completion_requested=True)
    return [(c.text, c.start_position) for c in
            completer.get_completions(Document(text, len(text)), event)]


@pytest.mark.parametrize("typed, expected", [
    ("pick up the red c", ("red cup", -5)),
    ("put it on the tra", ("tray", -3)),
    ("go to station", ("station a", -7)),
    ("change tool to suc", ("suction", -3)),
    ("把红色杯子放到托", ("托盘", -1)),
    ("去工", ("工位a", -1)),
    ("换成吸", ("吸盘", -1)),
])
def test_objects_locations_and_tools_complete_anywhere(completer, typed, expected):
    assert expected in _complete(completer, typed)


def test_meta_commands_and_their_arguments_complete(completer, tmp_path):
    assert (":record", -3) in _complete(completer, ":re")
    assert _complete(completer, ":record o") == [("on", -1), ("off", -1)]
    (tmp_path / "session.tree").write_text("")
    assert ("ssion.tree", 0) in _complete(completer, f":save {tmp_path}/se")  # the rest of it
