"""A friction grip holds still: it does not chatter and let the part creep out."""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

ROOT = Path(__file__).resolve().parents[2]
# Saved from `trees/visitors.tree` seed 138 at 19.8 s, the red cup held at 40 N during a
# protective stop: with the pads' contact time constant at 2 time steps the fingers were in a
# 33 Hz limit cycle (1.5 mm peak to peak) there, and the cup crept out of the grip.
CHATTER = Path(__file__).parent / "data" / "visitors_138_chatter.txt"
GRIP_FORCE = 40.0
STEPS = 1000  # 2 s


@pytest.fixture(scope="module")
def held():
    world = Executive(load_mission(ROOT / "trees" / "visitors.tree"), seed=138).world
    state = np.loadtxt(CHATTER)
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    assert state.size == mujoco.mj_stateSize(world.model, kind), (
        "visitors.tree's world has changed: save the state again as this file's header says")
    yield world, state, kind
    world.close()


def _restore(world, state, kind) -> tuple[int, int, int, int]:
    world.robot.set_gripper(0.0, force=GRIP_FORCE)  # the force limit is the model's, not state
    mujoco.mj_setState(world.model, world.data, state, kind)
    mujoco.mj_forward(world.model, world.data)
    m = world.model
    left, right = m.joint("flexmm/finger_left"), m.joint("flexmm/finger_right")
    return (int(left.qposadr[0]), int(left.dofadr[0]), int(right.dofadr[0]),
            int(m.body("red_cup").id))


def _hold(world, state, kind, knock: float) -> tuple[float, float]:
    """The fingers' peak-to-peak travel over the last 0.3 s and the cup's slip in the hand (m)
    over 2 s, after the fingers are knocked open at ``knock`` m/s."""
    q, left, right, cup = _restore(world, state, kind)
    m, d = world.model, world.data
    hand = m.body("flexmm/hand").id
    start = d.xpos[cup][2] - d.xpos[hand][2]
    d.qvel[[left, right]] += knock
    travel = []
    for _ in range(STEPS):
        mujoco.mj_step(m, d)
        travel.append(float(d.qpos[q]))
    return float(np.ptp(travel[-150:])), float(abs(d.xpos[cup][2] - d.xpos[hand][2] - start))


@pytest.mark.parametrize("knock", [0.0, 0.5])
def test_a_grip_that_chattered_holds_still(held, knock):
    chatter, slip = _hold(*held, knock=knock)
    assert chatter < 1e-5
    assert slip < 5e-4
