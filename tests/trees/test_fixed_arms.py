"""Fixed arms nobody here wrote pick and place in the cell, mounted on station B: the
example-robot-data Panda, its jaws and wrist camera added by its config (examples/fixed_panda),
and the package's UR5 with an MJCF hand bolted to its flange (examples/fixed_ur5)."""

import importlib.metadata
from pathlib import Path

import mujoco
import numpy as np
import pytest

from flexbt.sim.truth import GroundTruth
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

try:
    importlib.metadata.distribution("example-robot-data")
    HAVE_ERD = True
except importlib.metadata.PackageNotFoundError:
    HAVE_ERD = False

pytestmark = pytest.mark.skipif(not HAVE_ERD, reason="example-robot-data is not installed "
                                "(a test extra: pip install -e '.[test]')")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROOTS = {"fixed_panda": "panda_link0", "fixed_ur5": "base_link"}


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("example", sorted(ROOTS))
def test_the_mounted_arm_puts_the_cup_in_the_tray_held_by_friction(example, seed):
    executive = Executive(load_mission(EXAMPLES / example / "pick_to_tray.tree"), seed=seed)
    world = executive.world
    mount = np.array(world.robot.spec.mount.at)
    lifted = []

    def watch(_event=None):
        z = GroundTruth(world).object_pose("blue_cup").position[2]
        lifted.append(z)

    world.events.subscribe(watch)
    result = executive.run()
    assert result.ok, (result.failures, result.expectations)
    assert max(lifted) > 0.795 + 0.05  # carried through the air, not pushed along the table
    assert world.model.neq == 1 and world.model.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT  # no weld
    root = world.model.body(world.robot.mj_name(ROOTS[example])).id
    np.testing.assert_allclose(world.data.xpos[root], mount, atol=1e-9)  # it never moved
