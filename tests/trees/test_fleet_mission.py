"""Fleet missions: ``robots:`` checked at load, run in lockstep, recorded per robot."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from flexbt.errors import ConfigError
from flexbt.trees.loader import load_mission

TREES = Path(__file__).resolve().parents[2] / "trees"
HEAD = "mission: {name: f, scene: fleet_cell}\n"


def mission(tmp_path, text):
    path = tmp_path / "f.tree"
    path.write_text(HEAD + text)
    return load_mission(path)


def test_each_robot_gets_its_tree_and_a_parking_spot(tmp_path):
    m = mission(tmp_path, "robots:\n  r1: {tree: {wait: {seconds: 1}}}\n"
                          "  r2: {start: park_3, tree: {wait: {seconds: 1}}}\n")
    assert m.robots == ["r1", "r2"]
    assert m.fleet["r1"].start == (-0.7, 2.3, -1.5708) and m.fleet["r2"].start[1] == -2.3


WAIT = "{tree: {wait: {seconds: 1}}}"


@pytest.mark.parametrize("text,message", [
    ("robots:\n  r1: {start: dock, tree: {wait: {seconds: 1}}}\n",  # the spots are listed
     "park_1, park_2, park_3"),
    ("robots:\n  r1: {start: [0, 0, 0], tree: {wait: {seconds: 1}}}\n"
     "  r2: {start: [0.3, 0, 0], tree: {wait: {seconds: 1}}}\n", "0.9 m apart"),
    (f"robots:\n  R-1: {WAIT}\n", "lower-case"),
    (f"tree: {{wait: {{seconds: 1}}}}\nrobots:\n  r1: {WAIT}\n", "not both"),
    (f"robots:\n  r1: {WAIT}\nexpect:\n  - {{robot: r9, status: success}}\n",
     "unknown robot 'r9'"),
])
def test_a_bad_fleet_is_refused_with_the_fix(tmp_path, text, message):
    with pytest.raises(ConfigError, match=message):
        mission(tmp_path, text)


# r2 breaks down on its way to station B; r1 drives round it, looks, and goes on to the tray
# (fleet_breakdown.tree without grasps: the fleet's planning, recording and repeat are the point)
BREAKDOWN = HEAD + """robots:
  r1: {start: park_1, tree: {sequence: [{navigate: {to: station_a}},
                                        {perceive: {object: red_cup}}, {navigate: {to: tray}}]}}
  r2: {start: park_2, tree: {navigate: {to: station_b}}}
faults:
  - {at: 5.0, breakdown: {robot: r2}}
expect:
  - {robot: r1, status: success}
  - {robot: r2, status: broken}
"""


def _run(tmp_path, name):
    out = tmp_path / f"{name}.mcap"
    mission = tmp_path / "breakdown.tree"
    mission.write_text(BREAKDOWN)
    proc = subprocess.run([sys.executable, "-m", "flexbt", "run", str(mission), "--record",
                           str(out), "--json"], capture_output=True, text=True, timeout=300)
    return proc, out


def test_a_fleet_run_is_recorded_per_robot_and_repeats_bitwise(tmp_path):
    from flexbt.record.recording import Recording

    proc, first = _run(tmp_path, "a")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    result = json.loads(proc.stdout)
    assert result["fleet"]["robots"]["r2"]["status"] == "broken"
    assert result["fleet"]["contacts"] == 0
    rec = Recording.open(first)
    assert rec.robots == ["r1", "r2"]
    topics = set(rec.schemas)
    assert {"/r1/joint_states", "/r2/flexbt/tick", "/r1/tf", "/flexbt/start"} <= topics
    assert "/joint_states" not in topics
    assert rec.for_robot("r1").ticks and rec.for_robot("r2").outcome["status"] == "broken"
    _, second = _run(tmp_path, "b")
    diff = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(first), "--diff",
                           str(second), "--json"], capture_output=True, text=True, timeout=120)
    assert json.loads(diff.stdout)["diverged"] is False


def test_replay_narrows_to_one_robot_and_asks_for_one_where_it_must(tmp_path):
    mission = tmp_path / "two.tree"  # a short fleet run: what is asked of replay is the point
    mission.write_text(HEAD + "robots:\n  r1: {tree: {wait: {seconds: 4}}}\n"
                              "  r2: {start: park_3, tree: {wait: {seconds: 4}}}\n")
    rec = tmp_path / "two.mcap"
    proc = subprocess.run([sys.executable, "-m", "flexbt", "run", str(mission), "--record",
                           str(rec), "--json"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    one = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(rec), "--robot", "r1",
                          "--json"], capture_output=True, text=True, timeout=120)
    assert json.loads(one.stdout)["status"] == "success"
    whole = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(rec), "--json"],
                           capture_output=True, text=True, timeout=120)
    assert set(json.loads(whole.stdout)["robots"]) == {"r1", "r2"}
    tick = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(rec), "--tick", "5"],
                          capture_output=True, text=True, timeout=120)
    assert tick.returncode == 2 and "--robot" in tick.stderr
    picture = tmp_path / "r2.png"
    shot = subprocess.run([sys.executable, "-m", "flexbt", "replay", str(rec), "--robot", "r2",
                           "--time", "3", "--snapshot", str(picture)], capture_output=True,
                          text=True, timeout=240)
    assert shot.returncode == 0, shot.stderr
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
