"""Fuzzing every input surface: random bytes and random YAML as missions, random text as
commands, random values for the command line's arguments. Bad input is a FlexbtError (a one-line
message, exit 2), never another exception."""

import contextlib
import io
import string

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexbt.cli import build_parser
from flexbt.errors import FlexbtError
from flexbt.trees.loader import load_mission
from flexbt.trees.registry import SkillRegistry

REGISTRY = SkillRegistry.default()
FUZZ = settings(max_examples=300, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])
WORDS = st.sampled_from(["tree", "sequence", "selector", "navigate", "to", "tray", "grasp",
                         "object", "red_cup", "mission", "seed", "expect", "faults", "retry",
                         "times", "include", "file", "status", "success", "-1", "{x}", ""])
SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-5, 10 ** 12), st.floats(),
                    st.text(max_size=12), WORDS)
YAML_DATA = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.one_of(WORDS, st.text(max_size=6)), inner,
                                                 max_size=4)), max_leaves=25)


def _load(tmp_path, content: bytes):
    path = tmp_path / "fuzz.tree"
    path.write_bytes(content)
    try:
        load_mission(path, REGISTRY)
    except FlexbtError as exc:
        assert "\n" not in str(exc).strip() and str(exc)


@FUZZ
@given(st.binary(max_size=400))
def test_random_bytes_as_a_mission_are_refused_cleanly(tmp_path, content):
    _load(tmp_path, content)


@FUZZ
@given(YAML_DATA)
def test_random_yaml_as_a_mission_is_refused_cleanly(tmp_path, data):
    _load(tmp_path, yaml.safe_dump(data, allow_unicode=True).encode())


ROBOT_WORDS = st.sampled_from(["r1", "r2", "R2", "robot", "start", "tree", "park_1", "park_9",
                               "breakdown", ""])


@FUZZ
@given(st.dictionaries(st.one_of(ROBOT_WORDS, st.text(max_size=6)), YAML_DATA, max_size=3),
       st.one_of(st.none(), YAML_DATA))
def test_a_fleet_with_random_robots_is_refused_cleanly(tmp_path, robots, faults):
    data = {"mission": {"scene": "fleet_cell"}, "robots": robots}
    if faults is not None:
        data["faults"] = faults
    _load(tmp_path, yaml.safe_dump(data, allow_unicode=True).encode())


@FUZZ
@given(st.sampled_from(["r1", "r2"]), YAML_DATA, YAML_DATA)
def test_a_fleet_robot_with_a_random_start_or_tree_is_refused_cleanly(tmp_path, name, start,
                                                                      tree):
    body = {"start": start, "tree": tree}
    _load(tmp_path, yaml.safe_dump({"mission": {"scene": "fleet_cell"},
                                    "robots": {name: body}}).encode())


@FUZZ
@given(st.dictionaries(WORDS, YAML_DATA, max_size=3), st.sampled_from(
    ["navigate", "grasp", "place", "perceive", "change_tool", "move_arm", "wait", "at"]))
def test_a_skill_with_random_parameters_is_refused_cleanly(tmp_path, params, skill):
    _load(tmp_path, yaml.safe_dump({"tree": {skill: params}}).encode())


ARGS = [("run", "M.tree", "--seed"), ("run", "M.tree", "--rate"), ("do", "x", "--seed"),
        ("shell", "--seed"), ("snapshot", "--out", "x.png", "--seed"),
        ("snapshot", "--out", "x.png", "--width"), ("test", "--seeds"), ("test", "-j"),
        ("test", "--min-rate"), ("replay", "F.mcap", "--tick"), ("replay", "F.mcap", "--time"),
        ("bench", "mission", "--repeats"), ("bench", "plan", "--time-limit"),
        ("bench", "sim", "--seconds"), ("perceive", "--tilt")]
VALUES = st.one_of(st.text(alphabet=string.printable, max_size=10), st.integers().map(str),
                   st.floats().map(str), st.sampled_from(["-1", "0", "nan", "inf", "-2..1", ""]))


@FUZZ
@given(st.sampled_from(ARGS), VALUES)
def test_random_argument_values_parse_or_give_one_line(args, value):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            build_parser().parse_args([*args, value])
        except SystemExit as exc:
            assert exc.code == 2
            lines = err.getvalue().strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("error: flexbt"), lines


@FUZZ
@given(st.text(max_size=60))
def test_random_text_never_breaks_the_command_parser(text):
    from flexbt.language.session import CommandSession

    parse = _session().parse(text)
    assert parse.ok or parse.error or parse.question is not None
    del CommandSession


_SESSION = []


def _session():
    if not _SESSION:
        from flexbt.language.session import CommandSession

        _SESSION.append(CommandSession(registry=REGISTRY))
    return _SESSION[0]


@pytest.fixture(scope="module", autouse=True)
def _close_session():
    yield
    for s in _SESSION:
        s.close()


@FUZZ
@given(YAML_DATA, st.sampled_from(["robot", "scene"]))
def test_random_yaml_as_a_robot_or_scene_config_is_refused_cleanly(tmp_path, data, kind):
    from flexbt.robot.spec import load_robot_spec
    from flexbt.scene.spec import load_scene_spec

    path = tmp_path / f"fuzz_{kind}.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    with contextlib.suppress(FlexbtError):
        (load_robot_spec if kind == "robot" else load_scene_spec)(str(path))


@FUZZ
@given(st.binary(max_size=300))
def test_random_bytes_as_a_recording_are_refused_cleanly(tmp_path, content):
    from flexbt.record.recording import Recording

    path = tmp_path / "fuzz.mcap"
    path.write_bytes(content)
    with contextlib.suppress(FlexbtError):
        Recording.open(path)


PEOPLE_WORDS = st.sampled_from(["name", "path", "speed", "start", "at", "dwell", "reach", "face",
                                "random", "ann", "mode", "ssm", "stop_only", "off", "max_stop"])
PEOPLE_DATA = st.recursive(st.one_of(SCALARS, PEOPLE_WORDS), lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(PEOPLE_WORDS, inner, max_size=4)),
    max_leaves=20)


@FUZZ
@given(PEOPLE_DATA, st.one_of(st.none(), PEOPLE_DATA))
def test_random_people_and_safety_sections_are_refused_cleanly(tmp_path, people, safety):
    data = {"tree": {"wait": {"seconds": 1}}, "people": people}
    if safety is not None:
        data["safety"] = safety
    _load(tmp_path, yaml.safe_dump(data, allow_unicode=True).encode())


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.floats(-4, 4), st.floats(-4, 4)), min_size=1, max_size=4),
       st.floats(0.1, 1.6))
def test_any_path_builds_a_world_or_is_refused_cleanly(points, speed):
    from flexbt.scene.people import PersonSpec, Waypoint
    from flexbt.sim import World

    try:
        World(people=(PersonSpec("p", tuple(Waypoint(p) for p in points), speed=speed),))
    except FlexbtError as exc:
        assert "\n" not in str(exc) and "people walk round fixtures" in str(exc)


def _maybe(strategy):
    return st.one_of(SCALARS, strategy)


NUMBERS = st.lists(st.one_of(st.floats(-3, 3), st.integers(-2, 2), SCALARS), max_size=7)
VALUES = st.one_of(st.floats(-3, 3), st.integers(-2, 2))
MOUNT = st.fixed_dictionaries({"at": st.one_of(st.lists(VALUES, min_size=3, max_size=3), NUMBERS)},
                              optional={"yaw": st.one_of(VALUES, SCALARS), "reaches": _maybe(
                                  st.lists(st.sampled_from(["station_b", "tray", "nowhere", ""]),
                                           max_size=3))})
HAND = st.fixed_dictionaries(
    {"model": st.one_of(st.just("JAWS"), st.just("JAWS"), st.sampled_from(
        ["tiny.urdf", "missing.xml", "package://x/y.xml"]), SCALARS),
     "at": st.one_of(st.sampled_from(["tool0", "l3", "base", "hand", "nowhere"]), SCALARS)},
    optional={"pos": st.one_of(st.lists(VALUES, min_size=3, max_size=3), NUMBERS),
              "quat": st.one_of(st.just([1, 0, 0, 0]), st.just([0, 0, 0, 1]), NUMBERS),
              "prefix": st.one_of(st.sampled_from(["hand/", "j:", ""]), SCALARS)})
CAMERA = st.fixed_dictionaries({"link": st.one_of(st.sampled_from(
    ["l3", "tool0", "hand/hand", "nowhere"]), SCALARS)}, optional={
    "name": SCALARS, "pos": _maybe(NUMBERS), "fovy": st.one_of(VALUES, st.floats(0, 360), SCALARS),
    "xyaxes": st.one_of(st.lists(VALUES, min_size=6, max_size=6), NUMBERS)})
CAMERAS = st.dictionaries(st.sampled_from(["wrist", "head"]), _maybe(CAMERA), max_size=2)


@FUZZ
@given(st.one_of(st.none(), MOUNT, MOUNT, SCALARS), st.one_of(st.none(), HAND, HAND, SCALARS),
       st.one_of(st.none(), CAMERAS, CAMERAS, SCALARS))
def test_random_mounts_hands_and_cameras_load_or_are_refused_cleanly(tmp_path, mount, hand,
                                                                      cameras):
    from pathlib import Path

    from flexbt.robot.model import RobotModel
    from flexbt.robot.spec import load_robot_spec
    from tests.robot.test_template import URDF

    jaws = Path(__file__).resolve().parents[1] / "examples" / "fixed_ur5" / "jaws.xml"
    (tmp_path / "tiny.urdf").write_text(URDF)
    config = {"name": "tiny", "model": "tiny.urdf", "root_body": "base", "tcp": "tool0",
              "arm": {"joints": ["j1", "j2", "j3"], "velocity_limits": [1, 1, 1],
                      "acceleration_limits": [2, 2, 2], "jerk_limits": [50, 50, 50]}}
    if isinstance(hand, dict) and hand.get("model") == "JAWS":
        hand["model"] = str(jaws)
    for key, value in (("mount", mount), ("hand", hand), ("cameras", cameras)):
        if value is not None:
            config[key] = value
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(config, allow_unicode=True), encoding="utf-8")
    try:
        RobotModel(load_robot_spec(path))
    except FlexbtError as exc:
        assert str(exc).strip() and "\n" not in str(exc).strip(), str(exc)
