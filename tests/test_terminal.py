"""The shell and ``flexbt run`` in a real terminal (a pseudo-terminal): Ctrl-C halts the robot and
gives the prompt back, and the interrupted tree is not drawn again."""

import pytest

from .terminal import Terminal

LONG = "pick up the red cup and put it on the tray\r"


@pytest.fixture()
def shell():
    term = Terminal("shell", "--no-record")
    term.expect("flexbt>")
    yield term
    term.close()


def test_ctrl_c_in_the_shell_halts_and_gives_the_prompt_back(shell):
    mark = shell.type(LONG)
    shell.expect("navigate", since=mark)
    shell.read(1.0)
    mark = shell.type("\x03")
    text = shell.expect(r"flexbt>", timeout=20, since=mark)
    assert "interrupted" in text
    # the next command's output holds no redrawn tree of the interrupted one
    mark = shell.type(":locations\r")
    after = shell.expect(r"station_a.*\n(.|\n)*flexbt>", timeout=20, since=mark)
    assert "sequence" not in after and "navigate2" not in after
    shell.type(":quit\r")
    assert shell.close() == 0


def test_ctrl_c_in_run_reports_once(tmp_path):
    term = Terminal("run", "trees/pick_and_place.tree", "--no-record")
    term.expect("navigate", timeout=60)
    term.read(1.0)
    mark = term.type("\x03")
    assert term.close() == 130
    text = term.text(mark)
    report = text.index("mission 'pick_and_place': failure")
    assert "interrupted (Ctrl-C)" in text[report:]
    assert "sequence" not in text[report:]  # no tree drawn again after the report


def test_tab_completes_a_location_after_the_verb(shell):
    shell.type("put it on the tra")
    shell.read(0.5)
    shell.type("\t")
    shell.expect_screen("flexbt> put it on the tray", timeout=10)
    shell.type("\x15把红色杯子放到托")  # Ctrl-U clears the line first
    shell.read(0.5)
    shell.type("\t")
    shell.expect_screen("放到托盘", timeout=10)
    shell.type("\x15:quit\r")
    assert shell.close() == 0
