"""CollisionChecker: obstacles, filtered self-collision pairs, reasons."""

import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.obstacle import Obstacle
from flexbt.robot.self_pairs import self_collision_pairs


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


def _held_box():
    import pinocchio as pin

    return Obstacle("box", "box", (0.05, 0.05, 0.05), (0, 0, 0)), pin.SE3(np.eye(3), np.zeros(3))


def test_attached_object_moves_with_the_hand(flexmm_model):
    q = _q(flexmm_model)
    tcp = flexmm_model.tcp_pose(q).translation
    shape, at_tcp = _held_box()
    # a thin plate just under the TCP: the fingers clear it, a held 5 cm box does not
    plate = Obstacle("plate", "box", (0.3, 0.3, 0.01), (tcp[0], tcp[1], tcp[2] - 0.028))
    checker = CollisionChecker(flexmm_model, [plate])
    assert checker.is_valid(q)
    checker.attach("box", shape, "tcp", at_tcp,
                   touching=("pad_left", "pad_right", "finger_left_c", "finger_right_c"))
    assert not checker.is_valid(q)
    assert checker.describe_collision(q) == "obstacle/plate with attached/box"
    checker.detach("box")
    assert checker.is_valid(q)


def test_attached_object_collides_with_the_arm(flexmm_model):
    shape, _ = _held_box()
    import pinocchio as pin

    checker = CollisionChecker(flexmm_model)
    q = _q(flexmm_model)
    # put the object (in the TCP frame) where link4 is
    link4 = flexmm_model.frame_pose(q, "link4").translation
    tcp = flexmm_model.tcp_pose(q)
    checker.attach("box", shape, "tcp", pin.SE3(np.eye(3), tcp.actInv(link4)))
    assert not checker.is_valid(q)
    assert "attached/box" in checker.describe_collision(q)


def test_attach_names_unknown_geometry(flexmm_model):
    shape, at_tcp = _held_box()
    checker = CollisionChecker(flexmm_model)
    with pytest.raises(FlexbtError, match="unknown robot geometry 'thumb'; robot geometrys are"):
        checker.attach("box", shape, "tcp", at_tcp, touching=("thumb",))


def test_obstacles_come_and_go_and_a_held_object_stays(flexmm_model):
    q = _q(flexmm_model)
    tcp = flexmm_model.tcp_pose(q).translation
    shape, at_tcp = _held_box()
    plate = Obstacle("plate", "box", (0.3, 0.3, 0.01), (tcp[0], tcp[1], tcp[2] - 0.028))
    crate = Obstacle("crate", "box", (0.1, 0.1, 0.1), tuple(tcp))
    checker = CollisionChecker(flexmm_model)
    checker.attach("box", shape, "tcp", at_tcp,
                   touching=("pad_left", "pad_right", "finger_left_c", "finger_right_c"))
    assert checker.is_valid(q)
    checker.add_obstacle(plate)  # the held box meets it: the attachment survived the rebuild
    assert checker.describe_collision(q) == "obstacle/plate with attached/box"
    with pytest.raises(FlexbtError, match="obstacle 'plate' is already there"):
        checker.add_obstacle(plate)
    checker.remove_obstacle("plate")
    assert checker.is_valid(q)
    with checker.with_obstacles([crate]):
        assert not checker.is_valid(q)
    assert checker.is_valid(q) and [o.name for o in checker.obstacles] == []
    with pytest.raises(FlexbtError, match="unknown obstacle 'plate'; obstacles are: "):
        checker.remove_obstacle("plate")


def test_the_broad_phase_answers_as_every_pair_does(cell):
    """Random arm configurations and base poses near the fixtures, with a padding and a held
    box: the broad phase (which skips pairs whose boxes are apart) agrees with the pair-by-pair
    check every time, the padding included."""
    import pinocchio as pin

    world, model, _ = cell
    from flexbt.motion.scene_obstacles import fixed_obstacles

    checker = CollisionChecker(model, fixed_obstacles(world.model), padding=0.05)
    shape, placement = _held_box()
    checker.attach("box", shape, "tcp", placement,
                   touching=("pad_left", "pad_right", "finger_left_c", "finger_right_c"))
    rng = np.random.default_rng(7)
    spec = model.spec
    data = model.model.createData()
    hits = 0
    for _ in range(400):
        q = model.configuration(rng.uniform(spec.arm.lower, spec.arm.upper),
                                rng.uniform([-2.0, -2.0, -np.pi], [2.0, 2.0, np.pi]))
        every_pair = pin.computeCollisions(model.model, data, checker.geom_model,
                                           checker.geom_data, q, True)
        assert checker.in_collision(q) == every_pair
        hits += every_pair
    assert 50 < hits < 350  # both answers were tested


def test_a_pair_always_near_but_only_sometimes_touching_is_kept():
    # flexmm's wrist and its last link are within the 3 cm margin in nearly every sampled
    # configuration but in real contact in only some: they can collide, so they are checked
    # (counted from margin hits, the pair was dropped as "touching by design")
    from flexbt.robot.model import RobotModel
    from flexbt.robot.self_pairs import PairFilterOptions, _compute_pairs
    from flexbt.robot.spec import load_robot_spec

    robot = RobotModel(load_robot_spec("flexmm"))
    names = [o.name for o in robot.collision_model.geometryObjects]
    kept = {frozenset((names[a], names[b])) for a, b in _compute_pairs(robot, PairFilterOptions())}
    assert frozenset(("link5_wrist_c", "link7_c")) in kept
    assert frozenset(("finger_left_c", "finger_right_c")) not in kept  # the jaws touch by design
