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
def world():
    world = Executive(load_mission(ROOT / "trees" / "visitors.tree"), seed=138).world
    yield world
    world.close()


def _hold(world, knock: float) -> tuple[float, float]:
    """From the saved state, the fingers' largest peak-to-peak travel over the last 0.3 s and the
    cup's slip in the hand (m) over 2 s, after the fingers are knocked open at ``knock`` m/s."""
    m, d, robot = world.model, world.data, world.robot
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    state = np.loadtxt(CHATTER)
    # Made by running the mission to 19.8 s and saving `mj_getState(..., kind)`.
    assert state.size == mujoco.mj_stateSize(m, kind), "visitors.tree's world has changed"
    robot.set_gripper(0.0, force=GRIP_FORCE)  # the force limit is the model's, not the state's
    mujoco.mj_setState(m, d, state, kind)
    mujoco.mj_forward(m, d)
    cup, hand = m.body("red_cup").id, m.body("flexmm/hand").id
    start = d.xpos[cup][2] - d.xpos[hand][2]
    d.qvel[[m.joint(f"flexmm/{j}").dofadr[0] for j in robot.spec.gripper.joints]] += knock
    travel = []
    for _ in range(STEPS):
        mujoco.mj_step(m, d)
        travel.append(d.qpos[robot.grip_qadr].copy())
    chatter = float(np.ptp(np.array(travel[-150:]), axis=0).max())
    return chatter, float(abs(d.xpos[cup][2] - d.xpos[hand][2] - start))


@pytest.mark.parametrize("knock", [0.0, 0.5])
def test_a_grip_that_chattered_holds_still(world, knock):
    chatter, slip = _hold(world, knock)
    assert chatter < 1e-5
    assert slip < 5e-4
