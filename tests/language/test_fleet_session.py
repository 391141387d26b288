"""FleetSession: commands addressed to a robot by name, number or in Chinese, else the nearest."""

import subprocess
import sys

import pytest

from flexbt.errors import FlexbtError
from flexbt.language.fleet_session import FleetSession


@pytest.fixture(scope="module")
def fleet():
    session = FleetSession(2)
    yield session
    session.close()


@pytest.mark.parametrize("text,robot,rest", [
    ("r2: go to the tray", "r2", "go to the tray"),
    ("r1, go to station a", "r1", "go to station a"),
    ("robot 2, go to the tray", "r2", "go to the tray"),
    ("robot two go to the tray", "r2", "go to the tray"),
    ("二号机器人把红色杯子放到托盘上", "r2", "把红色杯子放到托盘上"),
    ("机器人一号去工位A", "r1", "去工位A"),
    ("go to the tray", None, "go to the tray"),
    ("pick up the red cup, then go home", None, "pick up the red cup, then go home"),
])
def test_an_address_names_the_robot(fleet, text, robot, rest):
    assert fleet.address(text) == (robot, rest)


def test_a_robot_that_is_not_there_is_named_with_the_fleet(fleet):
    with pytest.raises(FlexbtError, match="r1, r2"):
        fleet.address("三号机器人去工位A")


def test_an_unaddressed_command_goes_to_the_nearest_robot(fleet):
    # r1 parks at the north-west, r2 at the north-east: station B is r2's side
    parse = fleet.robots["r1"].parse("pick up the blue cup and put it on the tray")
    assert not parse.error and fleet.best_for(parse) == "r2"
    parse = fleet.robots["r1"].parse("go to the tool stand")
    assert fleet.best_for(parse) == "r1"


def test_more_robots_than_parking_spots_is_refused():
    with pytest.raises(FlexbtError, match="1 to 3 robots"):
        FleetSession(4)


def test_the_fleet_shell_runs_addressed_commands_and_lists_the_robots(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "flexbt", "shell", "--robots", "2",
                           "--no-record"], input="r2: go to the tray\n:robots\n",
                          capture_output=True, text=True, timeout=240,
                          env={**__import__("os").environ, "XDG_STATE_HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr
    assert "-> r2" in proc.stdout and "done in" in proc.stdout
    assert "r2 <-: at tray" in proc.stdout and "resources tray" in proc.stdout
