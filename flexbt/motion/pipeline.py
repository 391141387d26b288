"""MotionPipeline: the motion layer for one robot in one world, assembled once.

It binds the robot's Pinocchio model, the scene's fixed obstacles, IK, arm and base planners,
trajectory timing and placement, with the options of a :class:`MotionConfig`. Queries return
values (an :class:`ArmMotion`: plan and trajectory) to inspect before anything moves.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError
from flexbt.events import ArmMotionEvent, BasePathEvent, EventBus
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.config import MotionConfig, load_motion_config
from flexbt.motion.executor import TrajectoryExecutor
from flexbt.motion.ik import IKResult, IKSolver
from flexbt.motion.navigation import BaseFollower, BasePlan, BasePlanner, FloorCheck
from flexbt.motion.obstacle import Obstacle
from flexbt.motion.placement import BasePlacement, Placement
from flexbt.motion.plan_cache import PlanCache
from flexbt.motion.planner import ArmPlanner, Plan
from flexbt.motion.planning_scene import PREFIX, PlanningScene
from flexbt.motion.scene_obstacles import fixed_obstacles
from flexbt.motion.spheres import SphereChecker, has_meshes
from flexbt.motion.trajectory import JointTrajectory, Limits, time_parameterize
from flexbt.robot.model import RobotModel
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.state import RobotState
from flexbt.sim.world import World


@dataclass(frozen=True)
class ArmMotion:
    """A planned arm motion: the path and its timed trajectory, or why it failed."""

    success: bool
    reason: str
    plan: Plan | None = None
    trajectory: JointTrajectory | None = None
    goal: np.ndarray | None = None

    @property
    def duration(self) -> float:
        return self.trajectory.duration if self.trajectory else 0.0


class MotionPipeline:
    """One robot's motion layer in one world: queries return values to inspect before anything
    moves."""
    def __init__(self, world: World, robot: RobotHandle | None = None,
                 config: MotionConfig | None = None, events: EventBus | None = None) -> None:
        """``events``: where motions are announced (the world's by default; a fleet's robot
        has its own)."""
        self._world = world  # the motion layer's own: skills reach it through none of this
        self.robot = robot or world.robot
        self.events = events or world.events
        spec = self.robot.spec
        self.config = config or load_motion_config(spec.motion_config)
        self.model = RobotModel(spec)
        # in a fleet: the other robots' bodies where they are now, for the arm's queries
        self.others: Callable[[], list[Obstacle]] | None = None
        # the objects perception found, for the arm's queries (set with the robot's perception)
        self.scene: PlanningScene | None = None
        self._among_others = False
        obstacles = fixed_obstacles(world.model, own=frozenset(self.robot.geoms()))
        self.checker = CollisionChecker(self.model, obstacles)
        self.cache = PlanCache(self.config.plan_cache) if self.config.plan_cache.enabled else None
        self.ik = IKSolver(self.model, self.checker, self.config.ik)
        self.limits = Limits(np.array(spec.arm.velocity_limits),
                             np.array(spec.arm.acceleration_limits), np.array(spec.arm.jerk_limits),
                             np.array(spec.arm.lower), np.array(spec.arm.upper))
        self.base_planner: BasePlanner | None = None
        self.placement: BasePlacement | None = None
        if spec.base is not None:
            nav_checker = CollisionChecker(self.model, obstacles,
                                           padding=self.config.navigation.padding)
            self.base_planner = BasePlanner(nav_checker, self.config.navigation)
            self.placement = BasePlacement(self.ik, self.base_planner, self.config.placement)

    # --- configurations -----------------------------------------------------------------------
    def configuration(self, state: RobotState) -> np.ndarray:
        """The full Pinocchio configuration for what the robot reports."""
        return self.model.state_configuration(state)

    def arm_validity(self, q_full: np.ndarray):
        q = q_full.copy()
        idx = self.model.arm_idx
        checker = self.checker

        def valid(q_arm: np.ndarray) -> bool:
            q[idx] = q_arm
            return checker.is_valid(q)

        return valid

    def link_speed(self, q_full: np.ndarray):
        """The top speed of any point of the arm, ``speed(q_arm, dq_arm)``: each collision
        shape's centre speed plus its bounding radius times its link's turn rate (what ISO
        10218-1's reduced speed limits: every link, not only the TCP)."""
        model, data, v_idx = self.model.model, self.model.model.createData(), self.ik.v_idx
        first = model.getJointId(self.model.spec.arm.joints[0])
        shapes = []
        for g in self.model.collision_model.geometryObjects:
            if first in model.supports[g.parentJoint].tolist():
                g.geometry.computeLocalAABB()
                shapes.append((g.parentJoint, g.placement.translation.copy(),
                               float(g.geometry.aabb_radius)))
        q, v = q_full.copy(), np.zeros(model.nv)

        def speed(q_arm: np.ndarray, dq_arm: np.ndarray) -> float:
            q[self.model.arm_idx], v[v_idx] = q_arm, dq_arm
            pin.forwardKinematics(model, data, q, v)
            best = 0.0
            for joint, r, radius in shapes:
                twist = data.v[joint]
                point = twist.linear + np.cross(twist.angular, r)
                best = max(best, float(np.linalg.norm(point) +
                                       radius * np.linalg.norm(twist.angular)))
            return best

        return speed

    # --- arm queries --------------------------------------------------------------------------
    @contextmanager
    def _with_others(self, state: RobotState | None = None, keep_touched: bool = False
                     ) -> Iterator[set[str]]:
        """The other robots of a fleet and the perceived objects in the arm's collision scene,
        for one query; yields the perceived objects the robot already touches where it stands
        (``state``). They are left out (the query is how to move away from them), unless
        ``keep_touched``: a plan then starts from a free state beside the contact (the
        planner's start fix) and keeps clear of them the rest of the way. Nested in another
        query, the outer one's scene holds and nothing is yielded as touched."""
        if self._among_others:
            yield set()
            return
        others = self.others() if self.others is not None else []
        perceived = self.scene.obstacles() if self.scene is not None else []
        if not others and not perceived:
            yield set()
            return
        self._among_others = True
        try:
            touched = self._touched(state, perceived) if perceived and state is not None \
                else set()
            if not keep_touched:
                perceived = [o for o in perceived if o.name not in touched]
            with self.checker.with_obstacles([*others, *perceived]):
                yield touched
        finally:
            self._among_others = False

    def scene_obstacles(self) -> list[Obstacle]:
        """What the arm's queries avoid now besides the fixtures: the other robots of a fleet
        and the perceived objects (padded), less what is held or allowed."""
        others = self.others() if self.others is not None else []
        return [*others, *(self.scene.obstacles() if self.scene is not None else [])]

    def _touched(self, state: RobotState, perceived: list[Obstacle]) -> set[str]:
        """The perceived objects the robot's shapes meet at ``state``."""
        q = self.configuration(state)
        with self.checker.with_obstacles(perceived):
            if not self.checker.in_collision(q):  # the broad phase: most often all is clear
                return set()
            pairs = self.checker.colliding_pairs(q)
        cut = len("obstacle/")
        return {name[cut:] for pair in pairs for name in pair
                if name.startswith("obstacle/" + PREFIX)}

    def plan_to_joints(self, state: RobotState, goal: np.ndarray, seed: int | None = None
                       ) -> ArmMotion:
        """A planned motion to ``goal``. What the arm (or the part it holds) touches at the
        start stays in the scene, the plan leaving the contact first: left out, a carry motion
        swept a held box through the cup it stood beside (an order shift, seed 2). Where no
        plan is found so, planned without what it touches, as a retreat is."""
        with self._with_others(state, keep_touched=True) as touched:
            motion = self._plan_to_joints(state, goal, seed)
        if motion.success or not touched:  # the same query again would plan the same
            return motion
        with self._with_others(state):
            return self._plan_to_joints(state, goal, seed)

    def _plan_to_joints(self, state: RobotState, goal: np.ndarray, seed: int | None
                        ) -> ArmMotion:
        q_full = self.configuration(state)
        options = self.config.planner if seed is None else replace(self.config.planner, seed=seed)
        valid = self.arm_validity(q_full)
        spec = self.model.spec.arm
        fast = self._sphere_checker(q_full)
        if fast is not None:  # spheres that contain the primitives: as safe, far faster
            planner = ArmPlanner(fast.is_valid, np.array(spec.lower), np.array(spec.upper),
                                 options, fast.motion_valid,
                                 lambda new: getattr(fast.against(new), "motion_valid", None))
        else:
            planner = ArmPlanner(valid, np.array(spec.lower), np.array(spec.upper), options)
        fixed = np.delete(q_full, self.model.arm_idx).tobytes()  # base, head, gripper: as now
        plan = planner.plan(state.q_arm, np.asarray(goal, float), self.cache,
                            self.cache_context(state), frozenset(self.checker.obstacles), fixed)
        if not plan.success:
            return ArmMotion(False, plan.reason, plan, goal=np.asarray(goal, float))
        if fast is not None:  # clear of the spheres is clear of what they contain: exact only
            exact = valid     # where the spheres are in doubt

            def valid(q_arm: np.ndarray) -> bool:
                return fast.is_valid(q_arm) or exact(q_arm)

        traj = time_parameterize(plan.waypoints, self.limits, self.config.trajectory, valid,
                                 self.link_speed(q_full))
        return ArmMotion(True, "", plan, traj, np.asarray(goal, float))

    def cache_context(self, state: RobotState) -> tuple:
        """What a stored arm path is filed under: where the base stands (to 5 cm and 0.05 rad:
        the fixtures are fixed relative to the arm there) and what the hand holds. Anything
        else that moves is caught when a stored path is checked again."""
        x, y, yaw = state.base_pose
        return (round(x / 0.05), round(y / 0.05), round(yaw / 0.05),
                tuple(sorted(self.checker.attached)))

    def _sphere_checker(self, q_full: np.ndarray) -> SphereChecker | None:
        """The compiled checker, where the robot's geometry is primitives and nothing is held.
        Meshes stay with the exact checker: their sphere cover, grown up to a cube's
        half-diagonal past them, left the exact meshes to decide so often among MotionBenchMaker's
        shelves that planning took 2.3x as long and solved 62 of 70 against 70 (``flexbt bench
        plan --suite mbm --checker cover --limit 10``)."""
        if self.checker.attached or has_meshes(self.model):
            return None
        try:
            return SphereChecker(self.model, self.checker.obstacles, q_full,
                                 self.checker.self_pairs)
        except FlexbtError:  # a joint the compiled chain does not take
            return None

    def plan_cartesian(self, state: RobotState, direction: np.ndarray, distance: float,
                       speed: float = 1.0, at_least: float | None = None) -> ArmMotion:
        """A straight TCP line (approach, retreat), each small IK step checked, then timed
        (``speed``: a fraction of the configured speeds, for a slow, guarded move); with
        ``at_least``, one that stops after that far goes as far as it can (its reason says
        where it stopped)."""
        q_full = self.configuration(state)
        with self._with_others(state):
            path, reason = self.ik.cartesian_path(q_full, np.asarray(direction, float), distance,
                                                  at_least=at_least)
        if path is None:
            return ArmMotion(False, reason)
        opts = self.config.trajectory
        traj = time_parameterize(path, self.limits, replace(
            opts, blend=False, velocity_scaling=opts.velocity_scaling * speed,
            acceleration_scaling=opts.acceleration_scaling * speed))
        return ArmMotion(True, reason, None, traj, path[-1])

    def plan_to_named(self, state: RobotState, name: str) -> ArmMotion:
        return self.plan_to_joints(state, self.model.spec.named_pose(name))

    def plan_to_pose(self, state: RobotState, target: pin.SE3, free_axis: bool = False
                     ) -> ArmMotion:
        with self._with_others(state):
            result = self.solve_ik(state, target, free_axis)
        if not result.success:
            return ArmMotion(False, f"IK: {result.reason}")
        return self.plan_to_joints(state, result.q_arm)

    def solve_ik(self, state: RobotState, target: pin.SE3, free_axis: bool = False) -> IKResult:
        """IK for ``target`` from where the robot is, clear of all the arm's plans avoid (the
        fixtures, the other robots, the perceived objects)."""
        with self._with_others(state):
            return self.ik.solve(target, self.configuration(state), free_axis=free_axis)

    # --- base and whole body ------------------------------------------------------------------
    def _mobile(self) -> tuple[BasePlanner, BasePlacement]:
        if self.base_planner is None or self.placement is None:
            raise FlexbtError(f"robot '{self.model.spec.name}' has no mobile base")
        return self.base_planner, self.placement

    def plan_base(self, state: RobotState, goal: np.ndarray, free: FloorCheck | None = None,
                  time_limit: float | None = None) -> BasePlan:
        """A base path for the robot as it is now held (stow the arm first); ``free``: the
        floor other robots leave it (see :meth:`BasePlanner.plan`)."""
        planner, _ = self._mobile()
        return planner.plan(self.configuration(state), np.asarray(goal, float), free,
                            time_limit)

    def place_for(self, state: RobotState, target: pin.SE3, free_axis: bool = True) -> Placement:
        """Where to stand (and the arm configuration there) to reach ``target``."""
        _, placement = self._mobile()
        stow = self.model.spec.named_poses.get("stow")
        return placement.choose(target, self.configuration(state), free_axis,
                                None if stow is None else np.array(stow))

    def follower(self, plan: BasePlan) -> BaseFollower:
        if not plan.success:
            raise FlexbtError(f"cannot follow a failed base plan: {plan.reason}")
        self.events.emit(BasePathEvent(plan, self.robot.instance))
        return BaseFollower(self._world, self.robot, plan.waypoints, self.config.navigation)

    def executor(self, motion: ArmMotion) -> TrajectoryExecutor:
        if not motion.success or motion.trajectory is None:
            raise FlexbtError(f"cannot execute a failed motion: {motion.reason}")
        if self.events.active:
            self.events.emit(ArmMotionEvent(motion, self.robot.instance, self.model,
                                            self.robot.state(), tuple(self.scene_obstacles())))
        return TrajectoryExecutor(self._world, self.robot, motion.trajectory, self.limits,
                                  self.config.execution)

