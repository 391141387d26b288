"""Assembling a robot's :class:`~flexbt.skill.context.SkillContext` in a world: the one place
where the simulator is handed to the layers that need it (motion, the cameras) and kept from
the skills."""

from __future__ import annotations

from flexbt.events import EventBus
from flexbt.motion.pipeline import MotionPipeline
from flexbt.motion.planning_scene import PlanningScene
from flexbt.perception.session import PerceptionSession
from flexbt.robot.model import RobotModel
from flexbt.sim.cameras import RobotCameras
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.world import World
from flexbt.skill.context import SkillContext, docked_tool


def perception_session(world: World, robot: RobotHandle | None = None,
                       model: RobotModel | None = None,
                       events: EventBus | None = None) -> PerceptionSession:
    """A robot's perception in ``world``: its cameras, its readings and the scene's object
    database, with the world's events (or the robot's own, ``events``)."""
    robot = robot or world.robot
    return PerceptionSession(RobotCameras(world, robot), robot, world.scene, model,
                             events or world.events)


def skill_context(world: World, robot: RobotHandle | None = None,
                  events: EventBus | None = None) -> SkillContext:
    """The context of ``robot`` (the world's one robot by default), cameras prepared and docked
    tools in the planning scene, at setup rather than at a skill's first use. ``events``: the
    robot's own bus (a fleet's robot); the world's by default."""
    robot = robot or world.robot
    events = events or world.events
    motion = MotionPipeline(world, robot, events=events)
    perception = None
    if world.scene.objects:
        perception = perception_session(world, robot, motion.model, events)
        for camera in robot.spec.cameras:
            world.prepare_camera(camera)
    tools = world.scene.tools
    for name in (tools.slots if tools else ()):
        motion.checker.add_obstacle(docked_tool(world.scene, name))
    ctx = SkillContext(robot, world.scene, events, lambda: world.time, motion, perception,
                       tool=tools.mounted if tools else None)
    if perception is not None and world.scene.objects is not None:
        motion.scene = PlanningScene(lambda: perception.world_model.objects.values(),
                                     world.scene.objects.objects)
        motion.scene.held = lambda: ctx.held
    if perception is not None:
        perception.held = lambda: ctx.held
    return ctx
