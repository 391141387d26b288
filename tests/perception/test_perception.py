"""Perception: objects found in rendered images, posed in the world, matched to the database."""

import dataclasses

import mujoco
import numpy as np
import pytest

from flexbt.perception.session import PerceptionSession
from flexbt.perception.world_model import WorldModel
from flexbt.sim import World
from flexbt.sim.truth import GroundTruth
from flexbt.trees.context import perception_session


@pytest.fixture(scope="module")
def cell_world():
    w = World("flexmm", "cell")
    yield w
    w.close()


def _look(world, seed=3, at="station_a", tilt=0.8, yaw=0.0, back=0.0):
    base = world.scene.location(at).base_pose
    world.reset(seed, base_pose=(base[0] - back, base[1], base[2] + yaw), arm_pose="look")
    world.robot.set_head(0.0, tilt)
    world.step_for(1.0)
    session = perception_session(world)
    return session, session.look("head")


def _errors(world, detections):
    truth = GroundTruth(world)
    return {d.name: float(np.linalg.norm(d.position - truth.object_pose(d.name).position))
            for d in detections if d.known}


def test_camera_pose_from_kinematics_matches_the_simulator(cell_world):
    session, _ = _look(cell_world)
    mujoco.mj_forward(cell_world.model, cell_world.data)  # camera matrices for this state
    state = cell_world.robot.state()
    q = session.model.configuration(state.q_arm, state.base_pose, state.q_head,
                                    state.gripper_width)
    pose = session.camera("head").pose(q)
    cam = cell_world.model.camera(cell_world.robot.mj_name("head_camera")).id
    np.testing.assert_allclose(pose.translation, cell_world.data.cam_xpos[cam], atol=1e-6)
    gl = cell_world.data.cam_xmat[cam].reshape(3, 3)
    np.testing.assert_allclose(pose.rotation, gl @ np.diag([1, -1, -1]), atol=1e-6)


def test_finds_every_object_on_the_station_within_5_mm(cell_world):
    _, look = _look(cell_world)
    errors = _errors(cell_world, look.detections)
    assert set(errors) == {"red_cup", "green_box", "orange_cylinder", "yellow_box"}
    assert max(errors.values()) < 0.005


def test_same_colour_objects_are_kept_apart(cell_world):
    """The red cup and the red box, both in view from between the stations."""
    cell_world.reset(0, base_pose=(0.0, -0.15, 0.0), arm_pose="look")
    cell_world.robot.set_head(0.0, 0.6)
    cell_world.step_for(1.0)
    look = perception_session(cell_world).look("head")
    errors = _errors(cell_world, look.detections)
    assert {"red_cup", "red_box"} <= set(errors)
    assert errors["red_cup"] < 0.01 and errors["red_box"] < 0.01


def test_nothing_in_view_is_no_detection_and_a_clear_message(cell_world):
    _, look = _look(cell_world, at="shelf_low")
    assert [d for d in look.detections if d.known] == []
    assert PerceptionSession.missing("head", cls="cup", colour="red") == \
        "no red cup in view of the head camera"


@pytest.mark.parametrize("scale", [0.35, 1.5])
def test_lighting_changes(cell_world, scale):
    base = cell_world.model.light_diffuse.copy()
    try:
        cell_world.model.light_diffuse[:] = base * scale
        _, look = _look(cell_world)
        errors = _errors(cell_world, look.detections)
        assert len(errors) == 4 and max(errors.values()) < 0.006
    finally:
        cell_world.model.light_diffuse[:] = base


def test_object_at_the_image_edge(cell_world):
    # turned right, station_b's objects come in at the right edge of the image
    _, look = _look(cell_world, yaw=-0.5)
    width = look.image.rgb.shape[1]
    edge = [d for d in look.detections if d.pixel[0] + d.pixel[2] >= width - 2]
    assert edge, "no detection at the image edge in this view"
    errors = _errors(cell_world, edge)
    assert errors and all(e < 0.01 for e in errors.values())
    assert all(d.confidence < 0.9 for d in edge)  # cut by the border: less sure


def test_partial_occlusion(cell_world):
    """Seed 10 puts the green box in front of the yellow one: both are still found."""
    _, look = _look(cell_world, seed=10, back=0.3, tilt=0.7)
    errors = _errors(cell_world, look.detections)
    assert {"green_box", "yellow_box"} <= set(errors)
    assert errors["yellow_box"] < 0.01


def test_unknown_object_is_not_forced_onto_an_entry(cell_world):
    """With the green box missing from the database, it is reported as unknown."""
    session, _ = _look(cell_world)
    db = cell_world.scene.objects
    objects = {k: v for k, v in db.objects.items() if k != "green_box"}
    session.perceiver.objects = dataclasses.replace(db, objects=objects)
    look = session.look("head")
    names = [d.name for d in look.detections]
    assert "green_box" not in names
    assert any(not d.known and d.colour == "green" for d in look.detections)


def test_world_model_marks_a_moved_object(cell_world):
    session, _ = _look(cell_world)
    assert "red_cup" in session.world_model.objects
    # push the cup 5 cm (a test writes the state; nothing in flexbt does this)
    adr = cell_world.model.jnt_qposadr[cell_world.model.joint("red_cup").id]
    cell_world.data.qpos[adr] += 0.05
    mujoco.mj_forward(cell_world.model, cell_world.data)
    session.look("head")
    est = session.world_model.objects["red_cup"]
    assert est.moved and est.seen == 2
    session.world_model.acknowledge("red_cup")
    assert not session.world_model.objects["red_cup"].moved


def test_world_model_find():
    wm = WorldModel()
    assert wm.find(cls="cup") == []


def test_tag_gives_a_full_pose(cell_world):
    _, look = _look(cell_world)  # seed 3: the red cup's tag is readable from here
    tagged = [d for d in look.detections if d.tag is not None]
    assert tagged
    for d in tagged:
        truth = GroundTruth(cell_world).object_pose(d.name)
        assert d.rotation is not None
        assert d.rotation[:, 2] @ np.array([0.0, 0.0, 1.0]) > np.cos(np.radians(15))
        dyaw = (d.yaw - truth.yaw + np.pi) % (2 * np.pi) - np.pi
        assert abs(dyaw) < np.radians(5)


def test_fixed_scene_camera_pose_is_its_mounting(cell_world):
    from flexbt.perception.camera import CameraModel

    cam = CameraModel(cell_world.model, "overview")
    cid = cell_world.model.camera("overview").id
    np.testing.assert_allclose(cam.pose().translation, cell_world.data.cam_xpos[cid], atol=1e-9)


def _take_away(world, name):
    """The object lifted off to the floor behind the robot (a test writes the state)."""
    adr = world.model.jnt_qposadr[world.model.joint(name).id]
    world.data.qpos[adr:adr + 3] = [-3.0, -3.0, 0.1]
    mujoco.mj_forward(world.model, world.data)


def test_an_object_gone_from_where_the_camera_sees_is_forgotten(cell_world):
    session, _ = _look(cell_world)
    assert "red_cup" in session.world_model.objects
    _take_away(cell_world, "red_cup")
    session.look("head")
    assert "red_cup" not in session.world_model.objects
    assert session.world_model.forgotten == ["red_cup"]
    assert "green_box" in session.world_model.objects  # still there, still believed


def test_the_held_object_and_what_the_camera_does_not_see_are_kept(cell_world):
    session, _ = _look(cell_world)
    session.held = lambda: "red_cup"
    _take_away(cell_world, "red_cup")
    session.look("head")
    assert "red_cup" in session.world_model.objects
    believed = set(session.world_model.objects)
    cell_world.robot.set_head(0.0, -0.3)  # up, over the station
    cell_world.step_for(1.0)
    session.look("head")
    assert set(session.world_model.objects) == believed


def test_a_glance_forgets_nothing(cell_world):
    session, _ = _look(cell_world)
    _take_away(cell_world, "red_cup")
    session.look("head", fold=False)
    assert "red_cup" in session.world_model.objects and session.world_model.forgotten == []


def test_a_cup_on_its_side_is_named_and_posed_lying(cell_world):
    """Tipped over, the red cup's top is a band as long as it is tall: it is still the red
    cup, lying, its axis the way it fell, its centre where it lies."""
    _look(cell_world)
    cell_world.tip_object("red_cup", (1.0, 0.0))
    cell_world.step_for(0.5)
    session = perception_session(cell_world)
    look = session.look("head")
    cup = next(d for d in look.detections if d.name == "red_cup")
    truth = GroundTruth(cell_world).object_pose("red_cup")
    assert cup.lying
    assert float(np.linalg.norm(cup.position - truth.position)) < 0.008
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, truth.quaternion)
    axis = rot.reshape(3, 3)[:, 2]
    assert abs(float(np.cos(cup.yaw) * axis[0] + np.sin(cup.yaw) * axis[1])) > np.cos(0.1)
    assert session.world_model.objects["red_cup"].lying
    # the others still stand
    assert not any(d.lying for d in look.detections if d.name != "red_cup")


def test_a_cup_lying_with_its_handle_up_is_named_lying(cell_world):
    """Lying with its handle up (order shift seed 2, in the tray), the cup's top is the
    handle, a sliver: the band below it still says it is the red cup on its side, and its
    centre is the body's, not the handle's (it was "an unidentified red object")."""
    _look(cell_world)
    cell_world.tip_object("red_cup", (1.0, 0.0))
    jid = int(cell_world.model.body_jntadr[cell_world.model.body("red_cup").id])
    adr = cell_world.model.jnt_qposadr[jid]
    # columns: the handle's axis (local x) up, the cup's axis (local z) the way it fell
    axes = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    mujoco.mju_mat2Quat(cell_world.data.qpos[adr + 3:adr + 7], axes.ravel())
    mujoco.mj_forward(cell_world.model, cell_world.data)
    cell_world.step_for(0.5)
    look = perception_session(cell_world).look("head")
    cup = next(d for d in look.detections if d.name == "red_cup")
    truth = GroundTruth(cell_world).object_pose("red_cup").position
    assert cup.lying
    assert float(np.linalg.norm(cup.position - truth)) < 0.012
    assert abs(float(np.cos(cup.yaw))) > np.cos(0.15)  # its axis along x, the way it fell


def test_standing_objects_are_not_taken_for_lying_ones(cell_world):
    _, look = _look(cell_world)
    assert look.detections and not any(d.lying for d in look.detections)


def test_a_lying_cup_seen_in_part_is_posed_from_the_tag_on_its_end(cell_world):
    """Above a grasp 2 cm off the lying cup's middle (fallen_cup seed 70, its state saved: the
    run that leads there changes with the physics version), the wrist camera sees part of it
    (its blob runs off the image) and the tag on its end face: the tag facing sideways says it
    lies (it was posed upright from the tag, 47 mm off)."""
    import json
    from pathlib import Path

    state = json.loads((Path(__file__).parent / "fallen_cup_70_wrist.json").read_text())
    world = cell_world
    world.reset(70)
    assert world.model.nq == len(state["qpos"]), "the cell changed: save the state again"
    world.data.qpos[:] = state["qpos"]
    world.data.qvel[:] = 0.0
    mujoco.mj_forward(world.model, world.data)
    look = perception_session(world).look("wrist")
    cups = [d for d in look.detections if d.name == "red_cup"]
    assert cups, "the wrist camera did not see the cup"
    d, truth = cups[0], GroundTruth(world).object_pose("red_cup").position
    assert d.pixel[1] == 0, "the cup's blob should run off the image"
    assert d.lying and d.tag == 0
    assert float(np.linalg.norm(d.position - truth)) < 0.005


def test_two_objects_of_one_colour_touching_are_told_apart_by_their_tags(cell_world):
    """The red box set down against the red cup (order shift seed 23): one red blob, with both
    tags on it. Split by the nearest tag, each is perceived where it is; it was the cup alone,
    and every order on the box failed "no red_box in view"."""
    base = cell_world.scene.location("station_a").base_pose
    cell_world.reset(3, base_pose=base, arm_pose="look")
    cup = GroundTruth(cell_world).object_pose("red_cup").position
    joint = cell_world.model.body("red_box").jntadr[0]
    adr = cell_world.model.jnt_qposadr[joint]
    cell_world.data.qpos[adr:adr + 3] = [cup[0], cup[1] + 0.061, 0.776]  # side to side
    cell_world.data.qpos[adr + 3:adr + 7] = [1.0, 0.0, 0.0, 0.0]
    cell_world.robot.set_head(0.0, 0.8)
    cell_world.step_for(1.0)
    look = perception_session(cell_world).look("head")
    errors = _errors(cell_world, look.detections)
    assert {"red_cup", "red_box"} <= set(errors), [d.name for d in look.detections]
    assert errors["red_cup"] < 0.01 and errors["red_box"] < 0.01


def test_an_untagged_object_beside_another_of_its_colour_is_found_in_their_blob(cell_world,
                                                                                  monkeypatch):
    """The same two, their tags unread (small, far: order shift seed 23's tray): the cup is
    found in the blob, and what lies outside its footprint, a good part of the blob, is
    perceived again as the box."""
    base = cell_world.scene.location("station_a").base_pose
    cell_world.reset(3, base_pose=base, arm_pose="look")
    cup = GroundTruth(cell_world).object_pose("red_cup").position
    joint = cell_world.model.body("red_box").jntadr[0]
    adr = cell_world.model.jnt_qposadr[joint]
    cell_world.data.qpos[adr:adr + 3] = [cup[0], cup[1] + 0.061, 0.776]
    cell_world.data.qpos[adr + 3:adr + 7] = [1.0, 0.0, 0.0, 0.0]
    cell_world.robot.set_head(0.0, 0.8)
    cell_world.step_for(1.0)
    session = perception_session(cell_world)
    monkeypatch.setattr(session.perceiver.tags, "detect", lambda gray: [])
    monkeypatch.setattr(session.perceiver.tags, "detect_in", lambda gray, box: [])
    errors = _errors(cell_world, session.look("head").detections)
    assert {"red_cup", "red_box"} <= set(errors)
    assert errors["red_cup"] < 0.01 and errors["red_box"] < 0.015
