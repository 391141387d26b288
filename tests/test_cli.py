"""The flexbt command line: exit codes, JSON fields, messages without tracebacks."""

import contextlib
import json
import os
import subprocess
import sys

import cv2
import numpy as np
import pytest

from flexbt import __version__
from flexbt.cli import main


def run(*args):
    """Run the CLI in a subprocess, as a user would."""
    return subprocess.run([sys.executable, "-m", "flexbt", *args], capture_output=True, text=True,
                          timeout=120)


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert __version__ in capsys.readouterr().out


@pytest.mark.parametrize("args", [["--help"], ["robots", "--help"], ["snapshot", "--help"],
                                  ["bench", "sim", "--help"], ["bench", "plan", "--help"]])
def test_help_everywhere(args, capsys):
    with pytest.raises(SystemExit) as exc:
        main(args)
    assert exc.value.code == 0
    assert "usage: flexbt" in capsys.readouterr().out


def test_robots_json(capsys):
    assert main(["robots", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    flexmm = next(r for r in out["robots"] if r["name"] == "flexmm")
    assert flexmm["dof"] == 12 and flexmm["cameras"] == ["head", "wrist"]
    cell = next(s for s in out["scenes"] if s["name"] == "cell")
    assert "station_a" in cell["locations"] and "red_cup" in cell["objects"]


def test_snapshot_writes_a_picture(tmp_path):
    out = tmp_path / "cell.png"
    assert main(["snapshot", "--out", str(out), "--width", "640", "--height", "480"]) == 0
    img = cv2.imread(str(out))
    assert img.shape == (480, 640, 3)
    assert img.std() > 20


def test_snapshot_from_the_head_camera(tmp_path):
    out = tmp_path / "head.png"
    assert main(["snapshot", "--camera", "head", "--out", str(out), "--width", "320",
                 "--height", "240", "--seed", "4"]) == 0
    assert cv2.imread(str(out)).shape == (240, 320, 3)


@pytest.mark.parametrize("flag,value,kind", [("--scene", "moon", "scene"),
                                             ("--robot", "r2d2", "robot"),
                                             ("--camera", "tail", "camera")])
def test_unknown_name_exits_2_with_the_list(tmp_path, flag, value, kind):
    res = run("snapshot", flag, value, "--out", str(tmp_path / "x.png"))
    assert res.returncode == 2
    assert f"unknown {kind} '{value}'; {kind}s are:" in res.stderr
    assert "Traceback" not in res.stderr


def test_broken_model_exits_2_without_traceback(robot_dir, tmp_path):
    model = robot_dir / "flexmm.xml"
    model.write_text(model.read_text().replace("</mujoco>", ""))
    res = run("robots", "--robot", str(robot_dir / "flexmm.yaml"))
    assert res.returncode == 2
    assert str(model) in res.stderr and "MuJoCo" in res.stderr
    assert "Traceback" not in res.stderr


def test_bench_sim_json(capsys):
    assert main(["bench", "sim", "--json", "--seconds", "0.5"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"steps_per_s", "rtf"} <= set(out)
    assert out["steps_per_s"] > 0 and np.isfinite(out["rtf"])


def test_plan_to_a_named_pose_and_execute(capsys):
    assert main(["plan", "--to", "stow", "--execute", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"] and out["executed"] == "succeeded"
    assert out["max_tracking_error"] < 0.05


def test_plan_to_an_unreachable_pose_exits_1(capsys):
    assert main(["plan", "--pose", "3 3 1"]) == 1
    assert "unreachable" in capsys.readouterr().out


def test_plan_with_bad_joints_exits_2():
    res = run("plan", "--joints", "1 2")
    assert res.returncode == 2 and "expected 7 numbers, got 2" in res.stderr


def test_bench_plan_json_fields(capsys):
    from .conftest import MBM_PANDA

    if not (MBM_PANDA / "problems.tar.bz2").is_file():
        pytest.skip(f"MotionBenchMaker problems are not at {MBM_PANDA}")
    assert main(["bench", "plan", "--suite", "mbm", "--scenes", "table_pick", "--limit", "1",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"solved", "total", "median_ms", "p95_ms", "median_simplify_ms",
            "median_path_length"} <= set(data)
    assert data["total"] == 1


def test_perceive_json_and_annotated_image(tmp_path, capsys):
    out = tmp_path / "seen.png"
    assert main(["perceive", "--seed", "3", "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    names = {d["name"] for d in data["detections"]}
    assert {"red_cup", "green_box"} <= names
    assert all(d["error_mm"] < 10 for d in data["detections"] if "error_mm" in d)
    assert cv2.imread(str(out)).shape == (480, 640, 3)


def test_bench_perceive_json_fields(capsys):
    assert main(["bench", "perceive", "--scenes", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"recall", "precision", "pos_err_median_mm", "pos_err_p95_mm", "yaw_err_median_deg",
            "detect_ms_median", "render_ms_median", "wrist_tag_read_rate",
            "wrist_pos_err_median_mm", "wrist_rot_err_median_deg"} <= set(data)
    assert data["recall"] > 0.9
    assert data["wrist_looks"] > 0 and 0 <= data["wrist_tag_read_rate"] <= 1


def test_run_json_and_exit_codes(tmp_path, capsys):
    good = tmp_path / "ok.tree"
    good.write_text("tree: {say: {text: hello}}\nexpect:\n  - status: success\n")
    assert main(["run", str(good), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"status", "expectations", "sim_time_s", "wall_time_s", "rtf"} <= set(data)
    assert data["status"] == "success" and data["expectations"][0]["ok"]
    bad = tmp_path / "bad.tree"
    bad.write_text("tree: {perceive: {cls: box, colour: blue}}\n")  # no such box
    assert main(["run", str(bad), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["status"] == "failure"


def test_malformed_mission_exits_2_and_runs_nothing(tmp_path):
    bad = tmp_path / "bad.tree"
    bad.write_text("tree:\n  sequence:\n    - grab: {object: red_cup}\n")
    res = run("run", str(bad))
    assert res.returncode == 2
    assert f"{bad}:3:7: unknown node 'grab'" in res.stderr and "Traceback" not in res.stderr


def test_show_prints_the_tree_and_writes_dot(tmp_path, capsys):
    from pathlib import Path

    dot = tmp_path / "t.dot"
    tree = Path(__file__).resolve().parents[1] / "trees" / "survey.tree"
    assert main(["show", str(tree), "--dot", str(dot)]) == 0
    out = capsys.readouterr().out
    assert "navigate" in out and "expect: robot at home" in out
    assert "digraph" in dot.read_text()


def test_skills_lists_parameters(capsys):
    assert main(["skills", "--json"]) == 0
    skills = {s["name"]: s for s in json.loads(capsys.readouterr().out)}
    assert {"navigate", "perceive", "home", "stow", "wait", "say"} <= set(skills)
    assert skills["navigate"]["params"][0]["name"] == "to"


def test_user_skills_folder(tmp_path, capsys):
    (tmp_path / "beep.py").write_text(
        "from flexbt.skill import Skill, Status\n"
        "class Beep(Skill):\n    NAME = 'beep'\n    DOC = 'beep once'\n"
        "    def step(self):\n        return Status.SUCCESS\n"
        "SKILLS = [Beep]\n")
    assert main(["skills", "--skills", str(tmp_path), "--json"]) == 0
    assert "beep" in {s["name"] for s in json.loads(capsys.readouterr().out)}


def test_ctrl_c_halts_the_mission_and_exits_130(tmp_path):
    import signal
    import time
    from pathlib import Path

    tree = Path(__file__).resolve().parents[1] / "trees" / "sort_by_colour.tree"
    rec = tmp_path / "run.mcap"
    # paced to the wall clock: still running when the signal comes, however fast the machine
    proc = subprocess.Popen([sys.executable, "-m", "flexbt", "run", str(tree), "--json",
                             "--realtime", "--record", str(rec)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            # SIGINT stops it, even where the tests run as a background job
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # the signal once the mission ticks (its recording grows past its first ticks), however
    # slow the start: a fixed sleep came, on a loaded machine, before the run had begun, or while
    # numba compiled (whose callbacks swallow a KeyboardInterrupt)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None and \
            (not rec.exists() or rec.stat().st_size < 100_000):
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    data = json.loads(out)
    assert data["interrupted"] and data["status"] == "failure"
    assert "Traceback" not in err


@pytest.mark.parametrize("argv, words", [
    (["run", "trees/survey.tree", "--seed", "-1"], "--seed: '-1': a seed is a whole number >= 0"),
    (["do", "go to the tray", "--seed", "-1"], "--seed: '-1': a seed is a whole number >= 0"),
    (["shell", "--seed", "-1"], "--seed: '-1': a seed is a whole number >= 0"),
    (["snapshot", "--out", "x.png", "--seed", "-1"], "a seed is a whole number >= 0"),
    (["run", "trees/survey.tree", "--rate", "0"], "--rate: '0': give a number > 0"),
    (["test", "--seeds", "-2..1"], "written --flag=VALUE"),
    (["test", "--seeds=-2..1"], "seeds are whole numbers >= 0"),
])
def test_a_bad_argument_is_one_line_and_exit_2(argv, words, capsys):
    with contextlib.suppress(SystemExit):
        assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1, err


def test_a_mission_that_is_not_text_is_one_line_and_exit_2(tmp_path, capsys):
    path = tmp_path / "garbage.tree"
    path.write_bytes(bytes(range(128, 256)) * 3)
    assert main(["run", str(path), "--no-record"]) == 2
    err = capsys.readouterr().err.strip()
    assert f"{path}:1: not UTF-8 text" in err and len(err.splitlines()) == 1


def test_replay_of_a_file_that_is_not_a_recording_says_what_it_is(capsys):
    assert main(["replay", "trees/survey.tree"]) == 2
    err = capsys.readouterr().err
    assert "not an MCAP recording (it holds text: a mission?)" in err and "\\x" not in err


def test_piped_output_keeps_long_lines_whole(tmp_path):
    # a CI log: the reason and the replay command of a failed trial each stay on one line
    mission = tmp_path / "a_mission_with_a_rather_long_name_to_make_the_line_long.tree"
    mission.write_text("tree: {perceive: {cls: box, colour: blue}}\nexpect:\n"
                       "  - status: success\n")
    env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
    res = subprocess.run([sys.executable, "-m", "flexbt", "test", str(mission), "--record-dir",
                          str(tmp_path / "recordings")], capture_output=True, text=True,
                         timeout=120, env=env)
    assert res.returncode == 1
    lines = res.stdout.splitlines()
    failed = next(line for line in lines if line.startswith("FAILED"))
    assert "[perception miss]: perceive: no blue box in view of the head camera; expected" \
        in failed
    replay = next(line for line in lines if "replay: flexbt replay" in line)
    assert replay.strip().endswith(".mcap")


def test_do_save_says_it_saved(tmp_path, capsys):
    saved = tmp_path / "go.tree"
    assert main(["do", "go to station b", "--dry-run", "--save", str(saved)]) == 0
    assert f"saved {saved} (run it with: flexbt run {saved})" in capsys.readouterr().err
