import numpy as np
import pytest


@pytest.fixture(scope="module")
def cell():
    """The cell's world, the robot's model, and a checker with the cell's fixtures."""
    from flexbt.motion.collision import CollisionChecker
    from flexbt.motion.scene_obstacles import fixed_obstacles
    from flexbt.robot.model import RobotModel
    from flexbt.sim import World

    world = World("flexmm", "cell")
    model = RobotModel(world.robot.spec)
    checker = CollisionChecker(model, fixed_obstacles(world.model))
    yield world, model, checker
    world.close()


@pytest.fixture()
def at_station_a(cell):
    _, model, _ = cell
    return model.configuration(model.spec.named_pose("home"), base_pose=np.array([0.5, 0.55, 0]),
                               gripper_width=0.08)
