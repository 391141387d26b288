import io
import json
import shutil
import subprocess

import pytest

from flexbt.cli import main


def test_do_dry_run_json_prints_steps_and_tree(capsys):
    assert main(["do", "pick up the red cup and put it on the tray", "--dry-run", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [s["skill"] for s in out["steps"]] == ["navigate", "perceive", "grasp", "navigate",
                                                  "place"]
    assert out["steps"][2] == {"skill": "grasp", "args": {"object": "red_cup"}}
    assert out["tree"]["sequence"][4] == {"place": {"on": "tray"}}


def test_do_saves_a_mission_that_run_runs(tmp_path, capsys):
    saved = tmp_path / "go.tree"
    assert main(["do", "去工位B", "--dry-run", "--save", str(saved)]) == 0
    assert "去工位B" in saved.read_text(encoding="utf-8")
    capsys.readouterr()
    assert main(["run", str(saved), "--no-record", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "success"


def test_do_runs_and_records_the_command(tmp_path, capsys):
    rec = tmp_path / "do.mcap"
    assert main(["do", "go to station b", "--record", str(rec), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "success" and out["steps"] == [{"skill": "navigate",
                                                            "args": {"to": "station_b"}}]
    from flexbt.record.recording import Recording

    command = Recording.open(rec).first("/flexbt/command")
    assert command["text"] == "go to station b" and command["steps"] == out["steps"]


@pytest.mark.parametrize(("text", "words"), [
    ("pick up the purple cup", ["'purple'"]),
    ("pick up the red one", ["which red one?", "red_box on station_b", "nothing ran"]),
])
def test_do_refuses_what_did_not_parse(text, words, capsys):
    assert main(["do", text]) == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words) and "Traceback" not in err


def _shell(lines, capsys, monkeypatch, tmp_path):
    from rich.console import Console

    from flexbt.language.session import CommandSession
    from flexbt.shell import Shell

    session = CommandSession()
    console = Console(file=io.StringIO(), width=120)
    shell = Shell(session, console, None)
    for line in lines:
        shell.handle(line)
    session.close()
    return shell, console.file.getvalue()


def test_shell_keeps_the_world_between_commands(tmp_path, capsys, monkeypatch):
    saved = tmp_path / "session.tree"
    shell, out = _shell(["pick up the red one", "1", ":objects", "put it on the tray",
                         f":save {saved}", ":tree", ":locations", ":bogus", ":record"],
                        capsys, monkeypatch, tmp_path)
    assert "which red one?" in out and out.count("done in") == 2
    assert "red_cup: red cup" in out and "(held)" in out
    assert "tray (container) <- robot" in out
    assert "unknown meta-command ':bogus'" in out and "recording is off" in out
    text = saved.read_text(encoding="utf-8")
    assert "grasp" in text and "place" in text  # both commands, replayable from the reset
    assert shell.session.context.held is None


def test_shell_unknown_words_run_nothing(capsys, monkeypatch, tmp_path):
    shell, out = _shell(["fly to the moon", ":reset 3", ":help"], capsys, monkeypatch, tmp_path)
    assert "I did not understand 'fly'" in out and "nothing ran" in out
    assert "world reset (seed 3)" in out and ":listen" in out
    assert shell.session.last_mission is None


def test_shell_completes_verbs_objects_locations_and_meta(capsys, monkeypatch, tmp_path):
    from flexbt.language.session import CommandSession
    from flexbt.shell import Shell

    session = CommandSession()
    words = Shell(session).completions()
    session.close()
    assert {"pick up", "red cup", "station b", "tray", ":save", "拿起"} <= set(words)


@pytest.mark.skipif(shutil.which("flexbt") is None, reason="needs the installed command")
def test_shell_reads_piped_lines_and_leaves_on_eof(tmp_path):
    proc = subprocess.run(["flexbt", "shell", "--no-record"], input=":locations\ngo to station b\n",
                          capture_output=True, text=True, timeout=120,
                          env={**__import__("os").environ, "XDG_STATE_HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr
    assert "station_a" in proc.stdout and "done in" in proc.stdout


def test_latency_bench_fields(capsys, monkeypatch):
    import flexbt.bench.latency as latency

    monkeypatch.setattr(latency, "COMMANDS", ("go to station b", "去工位A"))
    assert main(["bench", "latency", "--repeats", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["latency_ms_median"] > 0 and out["latency_ms_p95"] >= out["latency_ms_median"]
    assert set(out["commands"]) == {"go to station b", "去工位A"}



def test_save_leaves_out_a_command_that_was_interrupted(tmp_path):
    # Ctrl-C during "go to station b" (a KeyboardInterrupt at tick 20), then a command that ends
    from flexbt.language.session import CommandSession

    session = CommandSession()

    def ctrl_c(executive):
        if executive.ticks == 20:
            raise KeyboardInterrupt

    for text, observers in (("go to station b", [ctrl_c]), ("go to the tray", [])):
        parse = session.parse(text)
        session.finish(parse, session.start(parse, observers).run())
    text = session.session_text()
    session.close()
    assert "# left out (interrupted): go to station b" in text
    assert "station_b" not in text.split("tree:")[1] and "tray" in text.split("tree:")[1]


def test_shell_orders_lists_the_queue_that_serve_keeps(capsys, monkeypatch, tmp_path):
    from flexbt.orders.order import OrderChecker
    from flexbt.orders.queue import OrderQueue
    from flexbt.orders.task import load_tasks
    from flexbt.scene.spec import load_scene_spec

    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    _, before = _shell([":orders"], capsys, monkeypatch, tmp_path)
    assert "no order queue at" in before
    check = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())
    queue = OrderQueue(tmp_path / "state" / "flexbt" / "orders.db")
    queue.submit(check.check({"id": "WO-7", "priority": 9, "steps": [
        {"seq": 1, "type": "quality_inspection", "object": "red_cup"}]}), 0.0)
    queue.close()
    _, out = _shell([":orders", ":orders WO-7", ":orders WO-8"], capsys, monkeypatch, tmp_path)
    assert out.count("WO-7 (priority 9): stored  [1 quality_inspection stored]") == 2
    assert "no order 'WO-8'" in out
