"""Crowd: random people, from a seed, round the fixtures and off the robots' work places."""

import numpy as np
import pytest

from flexbt.errors import ConfigError, FlexbtError
from flexbt.scene.people import RandomPerson, read_people
from flexbt.scene.spec import load_scene_spec
from flexbt.sim.crowd import EDGE, KEEP_OFF, WALKWAY, WORK_OFF, Crowd, resolve_people
from flexbt.sim.people import check_paths


@pytest.fixture(scope="module")
def crowd():
    return Crowd(load_scene_spec("cell"))


def test_the_same_seed_draws_the_same_people(crowd):
    assert crowd.people(5) == crowd.people(5)
    assert crowd.people(5) != crowd.people(6)


def test_routes_go_round_fixtures_and_keep_off_the_work_places(crowd):
    for seed in range(15):
        people = crowd.people(seed)
        check_paths(crowd.model, people)  # raises on a route through a fixture
        for person in people:
            for wp in person.path[2:-2]:
                assert np.min(np.hypot(*(crowd.stands - np.array(wp.xy)).T)) >= KEEP_OFF


def test_a_mission_names_random_people_and_the_run_seed_draws_them():
    people = read_people([{"name": "v", "random": True}, {"name": "w", "path": [[0, 3]]}],
                         "people", "m.tree", random=True)
    assert people[0] == RandomPerson("v")
    scene = load_scene_spec("cell")
    a, b = resolve_people(people, scene, 1), resolve_people(people, scene, 2)
    assert a[1] == b[1] == people[1] and a[0] != b[0] and a[0].name == "v"
    with pytest.raises(ConfigError, match="random: true"):
        read_people([{"name": "v", "random": True, "path": [[0, 0]]}], "people", "m.tree",
                    random=True)
    with pytest.raises(ConfigError, match="unknown key in people"):
        read_people([{"name": "v", "random": True}], "people", "scene.yaml")


def test_coworkers_work_away_from_the_robots_and_leave_the_cell(crowd):
    for seed in range(10):
        for person in crowd.people(seed, kind="coworker"):
            check_paths(crowd.model, (person,))
            assert person.walks_in
            for wp in person.path[2:-2]:  # between the walkways in and out
                assert np.min(np.hypot(*(crowd.stands - np.array(wp.xy)).T)) >= WORK_OFF
                assert wp.dwell >= 10.0
            assert max(abs(v) for v in person.path[-2].xy) == pytest.approx(EDGE)
            assert max(abs(v) for v in person.path[-1].xy) == pytest.approx(EDGE + WALKWAY)


def test_people_walk_up_to_the_floor_from_outside_it(crowd):
    # they do not appear at the floor's edge: a walk in from WALKWAY further out, seen on the way
    for person in crowd.people(3) + crowd.people(4, kind="coworker"):
        first, edge = np.array(person.path[0].xy), np.array(person.path[1].xy)
        assert max(abs(edge)) == pytest.approx(EDGE)
        assert np.linalg.norm(first - edge) == pytest.approx(WALKWAY)
        assert max(abs(first)) == pytest.approx(EDGE + WALKWAY)


def test_an_unknown_kind_of_person_lists_the_kinds(crowd):
    with pytest.raises(FlexbtError, match="person kinds are: coworker, visitor"):
        crowd.people(0, kind="inspector")
