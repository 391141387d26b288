"""Robot descriptions: the spec (YAML) and the kinematic / collision model (Pinocchio)."""

from flexbt.robot.spec import RobotSpec, available_robots, load_robot_spec

__all__ = ["RobotSpec", "available_robots", "load_robot_spec"]
