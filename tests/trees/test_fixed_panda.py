"""A fixed arm nobody here wrote picks and places in the cell: the example-robot-data Panda,
mounted on station B (examples/fixed_panda), its jaws and wrist camera added by its config."""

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

MISSION = Path(__file__).resolve().parents[2] / "examples" / "fixed_panda" / "pick_to_tray.tree"


@pytest.mark.parametrize("seed", [0, 1])
def test_the_mounted_panda_puts_the_cup_in_the_tray_held_by_friction(seed):
    executive = Executive(load_mission(MISSION), seed=seed)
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
    root = world.model.body(world.robot.mj_name("panda_link0")).id
    np.testing.assert_allclose(world.data.xpos[root], mount, atol=1e-9)  # it never moved
