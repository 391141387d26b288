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


def test_a_later_shell_command_resimulates_without_divergence(tmp_path):
    import subprocess
    import sys

    term = Terminal("shell", "--record-dir", str(tmp_path))
    term.expect("flexbt>")
    for command in ("go to station b\r", "go to the tray\r"):
        mark = term.type(command)
        term.expect(r"done in (.|\n)*flexbt>", timeout=60, since=mark)
    term.type(":quit\r")
    assert term.close() == 0
    second = sorted(tmp_path.glob("shell-*.mcap"))[1]
    res = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(second), "--resim"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "no divergence" in res.stdout, res.stdout + res.stderr
    summary = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(second), "--json"],
                             capture_output=True, text=True, timeout=60)
    import json

    assert json.loads(summary.stdout)["duration_s"] < 15  # this command's, not the session's
