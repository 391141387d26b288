import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

from flexbt.cli import main
from flexbt.record import replay
from flexbt.record.recording import Recording


def test_summary_json_fields(recorded, capsys):
    path, result = recorded
    assert main(["replay", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "success" and out["complete"] is True
    assert out["ticks"] == result.ticks
    assert out["duration_s"] == pytest.approx(result.sim_time_s, abs=0.03)
    assert out["failures"] == []
    assert [r["skill"] for r in out["timeline"]] == ["navigate", "perceive"]


def test_state_at_a_tick_and_a_time(recorded):
    rec = Recording.open(recorded[0])
    state = replay.state_at(rec, replay.tick_index(rec, tick=10))
    assert state["tick"] == 10 and state["active"] == ["sequence", "navigate"]
    assert "truth/red_cup" in state["frames"] and len(state["joints"]) >= 10
    later = replay.state_at(rec, replay.tick_index(rec, time=rec.ticks[-1]["time"]))
    assert later["status"] == "SUCCESS"


def test_node_history_and_unknown_node(recorded, capsys):
    rec = Recording.open(recorded[0])
    history = replay.node_history(rec, "perceive")
    assert history[0]["status"] == "INVALID" and history[-1]["status"] == "SUCCESS"
    assert main(["replay", str(recorded[0]), "--node", "nope"]) == 2
    assert "nodes are: sequence, navigate, perceive" in capsys.readouterr().err


def test_step_reads_commands(recorded, monkeypatch, capsys):
    import io

    monkeypatch.setattr(sys, "stdin", io.StringIO("n\nc\nf\nwhat\nq\n"))
    assert main(["replay", str(recorded[0]), "--step"]) == 0
    out = capsys.readouterr().out
    assert "tick 2 " in out and "unknown command 'what'" in out and "no later failure" in out


def test_resim_reports_no_divergence(recorded, capsys):
    assert main(["replay", "--resim", str(recorded[0]), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["diverged"] is False and out["ticks_compared"] == recorded[1].ticks
    assert out["versions_changed"] == {}


def test_a_recording_names_the_versions_it_was_made_with(recorded, monkeypatch):
    """The metadata names MuJoCo's version (and the others'); a re-simulation on another one
    is told what changed."""
    import mujoco

    from flexbt.record import versions

    rec = Recording.open(recorded[0])
    made = json.loads(rec.info["versions"])
    assert made["mujoco"] == mujoco.__version__ and set(made) == set(versions.PACKAGES)
    monkeypatch.setattr(versions, "installed", lambda: {**made, "mujoco": "9.9.9"})
    assert versions.changed(rec.info["versions"]) == {"mujoco": [mujoco.__version__, "9.9.9"]}
    assert versions.changed(None) == {}


def test_diff_finds_the_first_differing_tick(recorded, short_mission, tmp_path, capsys):
    other = tmp_path / "other.mcap"
    assert main(["run", str(short_mission), "--seed", "3", "--record", str(other)]) == 0
    capsys.readouterr()
    assert main(["replay", "--diff", str(other), str(recorded[0]), "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["diverged"] and out["first_difference"]["tick"] == 1


def test_truncated_file_is_recovered_and_said(recorded, tmp_path, capsys):
    data = recorded[0].read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])
    assert main(["replay", str(cut), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complete"] is False and out["status"] == "incomplete" and out["ticks"] > 0


def test_corrupted_or_foreign_files_give_a_clear_message(recorded, tmp_path, capsys):
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    assert main(["replay", str(junk)]) == 2
    err = capsys.readouterr().err
    assert "not an MCAP recording" in err and "Traceback" not in err
    bad = tmp_path / "bad.mcap"
    data = bytearray(recorded[0].read_bytes())
    data[len(data) // 2: len(data) // 2 + 64] = os.urandom(64)
    bad.write_bytes(bytes(data))
    code = main(["replay", str(bad), "--json"])
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    if code == 0:  # damage in an index is harmless: then every tick is still there
        out = json.loads(captured.out)
        assert out["complete"] is False or out["ticks"] == len(Recording.open(recorded[0]).ticks)
    else:
        assert code == 2 and "error:" in captured.err
    assert main(["replay", str(tmp_path / "missing.mcap")]) == 2


@pytest.mark.skipif(shutil.which("flexbt") is None, reason="needs the installed command")
def test_a_killed_run_leaves_a_recoverable_file(short_mission, tmp_path):
    path = tmp_path / "killed.mcap"
    proc = subprocess.Popen(["flexbt", "run", str(short_mission), "--realtime", "--record",
                             str(path)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:  # until a chunk with ticks is on disk
            time.sleep(0.3)
            if path.exists() and path.stat().st_size > 0:
                try:
                    if len(Recording.open(path).ticks) > 20:
                        break
                except Exception:
                    pass
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(10)
    rec = Recording.open(path)
    assert not rec.complete and len(rec.ticks) > 20
    assert replay.summary(rec)["status"] == "incomplete"


@pytest.mark.skipif(shutil.which("flexbt") is None, reason="needs the installed command")
def test_sigterm_halts_and_finishes_the_file(short_mission, tmp_path):
    path = tmp_path / "term.mcap"
    proc = subprocess.Popen(["flexbt", "run", str(short_mission), "--realtime", "--record",
                             str(path)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (path.exists() and path.stat().st_size > 2000):
        time.sleep(0.2)
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(30) == 143
    rec = Recording.open(path)
    assert rec.complete and rec.outcome["interrupted"] is True


def _shell_recordings(tmp_path, prelude_of_second):
    """Two shell commands, each recorded; the second's prelude as given (None: the session's)."""
    from flexbt.language.session import CommandSession
    from flexbt.record.recorder import Recorder

    session = CommandSession()
    paths = []
    for k, text in enumerate(("go to station b", "go to the tray")):
        parse = session.parse(text)
        executive = session.start(parse)
        paths.append(tmp_path / f"cmd{k}.mcap")
        recorder = Recorder(paths[-1])
        prelude = session.prelude() if k == 0 or prelude_of_second is None else prelude_of_second
        recorder.start(executive, text, [s.to_json() for s in parse.steps], prelude)
        result = executive.run()
        recorder.finish(result)
        session.finish(parse, result)
    session.close()
    return paths


def test_a_shell_command_resimulates_from_the_state_it_started_in(tmp_path):
    second = _shell_recordings(tmp_path, None)[1]
    out = replay.resimulate(Recording.open(second))
    assert not out["diverged"] and out["ticks_compared"] > 50


def test_a_start_state_the_prelude_does_not_reach_is_said(tmp_path):
    second = _shell_recordings(tmp_path, [])[1]  # the first command left out
    out = replay.resimulate(Recording.open(second))
    assert out["diverged"] and out["first_difference"]["tick"] == 0
    assert "do not bring the world to the state this command started from" in \
        out["first_difference"]["detail"]
