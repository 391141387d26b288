import json

import mujoco
import numpy as np
import pytest

from flexbt.record.robot_transforms import RobotTransforms, reader


def _frames(text):
    return {f["child_frame_id"]: f for f in json.loads(text)["transforms"]}


def test_base_and_tcp_every_tick_links_only_when_asked(world):
    tf = RobotTransforms(world, world.robot)
    last = tf.fresh()
    first = _frames(tf.text(1, 0, last, links=False))
    assert {"flexmm/base", "flexmm/tcp"} <= set(first)
    assert not any(f.startswith("links/") for f in first)
    assert any(f.startswith("truth/") for f in first)            # objects: at the first call
    again = _frames(tf.text(1, 0, last, links=True))
    assert {"flexmm/base", "flexmm/tcp"} <= set(again)
    assert any(f.startswith("links/") for f in again)
    assert not any(f.startswith("truth/") for f in again)          # nothing moved since


def test_the_tcp_frame_is_the_robots_tcp_pose(world):
    world.data.qpos[world.robot.arm_qadr] += 0.2
    mujoco.mj_forward(world.model, world.data)
    tf = RobotTransforms(world, world.robot)
    tcp = _frames(tf.text(0, 0, tf.fresh(), False))["flexmm/tcp"]
    pos, rot = world.robot.tcp_pose()
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, rot.reshape(-1))
    assert [tcp["translation"][k] for k in "xyz"] == pytest.approx(pos, abs=1e-5)
    got = np.array([tcp["rotation"][k] for k in "wxyz"])
    assert abs(got @ quat) == pytest.approx(1.0, abs=1e-5)


def test_a_run_of_indices_is_read_in_place_and_any_other_index_by_indexing():
    a = np.arange(10.0)
    run, scattered = reader(a, np.array([3, 4, 5])), reader(a, np.array([3, 5]))
    assert np.shares_memory(run(), a) and not np.shares_memory(scattered(), a)
    a[4], a[5] = -1, -2
    assert run().tolist() == [3, -1, -2] and scattered().tolist() == [3, -2]
    assert reader(a, np.array([], int))().tolist() == []


def test_object_frames_are_the_bodies_true_poses(world):
    m, d = world.model, world.data
    d.qpos[world.robot.arm_qadr] += 0.1
    mujoco.mj_forward(m, d)
    tf = RobotTransforms(world, world.robot)
    frames = _frames(tf.text(0, 0, tf.fresh(), True))
    bodies = [b for b in range(m.nbody) if f"truth/{m.body(b).name}" in frames
              or f"links/{m.body(b).name}" in frames]
    assert len(bodies) > 10
    for b in bodies:
        name = m.body(b).name
        frame = frames.get(f"truth/{name}") or frames[f"links/{name}"]
        assert [frame["translation"][k] for k in "xyz"] == pytest.approx(d.xpos[b], abs=1e-5)
        quat = np.array([frame["rotation"][k] for k in "wxyz"])
        assert abs(quat @ d.xquat[b]) == pytest.approx(1.0, abs=1e-5)
