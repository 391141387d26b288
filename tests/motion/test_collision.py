"""CollisionChecker: obstacles, filtered self-collision pairs, reasons."""

import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker, self_collision_pairs
from flexbt.motion.obstacle import Obstacle


@pytest.fixture(scope="module")
def checker(flexmm_model):
    return CollisionChecker(flexmm_model)


def _q(model, pose="home", width=0.08):
    return model.configuration(model.spec.named_pose(pose), gripper_width=width)


@pytest.mark.parametrize("pose", ["home", "stow", "ready", "look"])
def test_named_poses_are_collision_free(checker, flexmm_model, pose):
    q = _q(flexmm_model, pose)
    assert checker.is_valid(q), checker.describe_collision(q)


def test_closed_fingers_are_not_a_collision(checker, flexmm_model):
    assert checker.is_valid(_q(flexmm_model, width=0.0))


def test_arm_folded_into_the_mast_collides(checker, flexmm_model):
    q = flexmm_model.configuration(np.array([0.0, -1.5, 0.0, -2.95, 0.0, 1.75, 0.785]),
                                   gripper_width=0.08)
    assert not checker.is_valid(q)
    assert "mast" in checker.describe_collision(q)


def test_obstacle_at_the_hand_collides(flexmm_model):
    q = _q(flexmm_model)
    tcp = flexmm_model.tcp_pose(q).translation
    box = Obstacle("crate", "box", (0.1, 0.1, 0.1), tuple(tcp))
    checker = CollisionChecker(flexmm_model, [box])
    assert not checker.is_valid(q)
    assert "obstacle/crate" in checker.describe_collision(q)
    far = Obstacle("crate", "box", (0.1, 0.1, 0.1), (5.0, 5.0, 0.5))
    assert CollisionChecker(flexmm_model, [far]).is_valid(q)


def test_adjacent_links_are_never_paired(flexmm_model):
    model = flexmm_model.model
    objs = flexmm_model.collision_model.geometryObjects
    for i, j in self_collision_pairs(flexmm_model):
        a, b = objs[i].parentJoint, objs[j].parentJoint
        assert a != b and model.parents[a] != b and model.parents[b] != a


def test_pair_filter_is_deterministic_and_cached(flexmm_model):
    assert self_collision_pairs(flexmm_model) == self_collision_pairs(flexmm_model)


def test_bad_obstacle_names_the_shapes():
    with pytest.raises(FlexbtError, match="unknown shape 'cone'; shapes are: box"):
        Obstacle("x", "cone", (1.0,), (0, 0, 0))
    with pytest.raises(FlexbtError, match="a box needs 3 positive size values"):
        Obstacle("x", "box", (1.0, 2.0), (0, 0, 0))
