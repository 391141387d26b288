"""FleetDrive: a base drive to a goal under the fleet's rules, one step per tick, never blocking.

In order: ask for the destination's resource (waiting, at the robot's parking spot if it stands
at another work place, until it is granted); give back the place it leaves; take the fixtures-only
path if no other robot's claim lies on it, else a way around them (tried every few seconds),
else wait for the way to clear; claim the path's floor, drive, and hold the floor it stops on.
A robot asked to break a deadlock drives aside first.
"""

from __future__ import annotations

import numpy as np

from flexbt.fleet.coordinator import FleetCoordinator
from flexbt.motion.navigation import BaseFollower, BasePlan
from flexbt.motion.pipeline import MotionPipeline
from flexbt.motion.status import MotionStatus
from flexbt.sim.robot_handle import RobotHandle

_AT_WORK_POSE = 0.3  # m: a robot this near a place's base pose stands in that place's way


class FleetDrive:
    """Drive ``robot`` to ``goal`` (a location's pose: ``destination`` names it) in a fleet."""

    def __init__(self, fleet: FleetCoordinator, robot: RobotHandle, motion: MotionPipeline,
                 goal: np.ndarray, destination: str, resource: str | None,
                 release_others: bool) -> None:
        self.fleet, self.robot, self.motion = fleet, robot, motion
        self.me = robot.instance
        self.goal = np.asarray(goal, float)
        self.destination = destination
        self.resource = resource
        self.release_others = release_others  # it leaves the place it works at
        self.status = MotionStatus.RUNNING
        self.reason = ""
        self.feedback = ""
        self.waiting = False
        self._phase = "request" if resource else "plan"
        self._after = self._phase        # where an aside drive returns to
        self._target, self._label = self.goal, destination
        self._follower: BaseFollower | None = None
        self._direct: BasePlan | None = None
        self._direct_from: np.ndarray | None = None
        self._direct_sweep: np.ndarray | None = None
        self._next_detour = -np.inf

    # --- the step -------------------------------------------------------------------------------
    def step(self) -> MotionStatus:
        if self.status != MotionStatus.RUNNING:
            return self.status
        self.waiting = False
        if self._follower is not None:
            return self._driving()
        if self.me in self.fleet.yield_to and self._phase != "aside":
            return self._aside()
        if self._phase == "request":
            return self._request()
        return self._plan()

    def _request(self) -> MotionStatus:
        fleet, res = self.fleet, self.resource
        if fleet.resources.request(self.me, res):
            fleet.end_wait(self.me)
            self._phase = self._after = "plan"
            return self._plan()
        fleet.resources.release_all(self.me, keep=res)
        park = fleet.parking.get(self.me)
        pose = self.robot.base_pose()
        if park is not None and self._at_a_work_pose(pose) and \
                np.hypot(*(pose[:2] - np.array(park[:2]))) > _AT_WORK_POSE:
            # not in front of another place while waiting: to the parking spot, then ask again
            self._target, self._label, self._phase = np.array(park), f"park ({res} is busy)", \
                "plan"
            self._after = "request"
            return self._plan()
        return self._wait("resource", res, fleet.resources.holders[res])

    def _at_a_work_pose(self, pose: np.ndarray) -> bool:
        return any(loc.is_resource and loc.base_distance(pose) < _AT_WORK_POSE
                   for loc in self.fleet.scene.locations.values())

    def _plan(self) -> MotionStatus:
        fleet = self.fleet
        if self.release_others:
            fleet.resources.release_all(self.me, keep=self.resource)
        state = self.robot.state()
        if self._direct is None or not np.allclose(self._direct_from, state.base_pose, atol=1e-3):
            self._direct = self.motion.plan_base(state, self._target)
            self._direct_from = state.base_pose.copy()
            if self._direct.success:  # stamped once: a waiting robot checks it every tick
                self._direct_sweep = fleet.traffic.footprint_sweep(self.me,
                                                                   self._direct.waypoints)
        if not self._direct.success:
            return self._fail(self._direct.reason)
        blockers = fleet.traffic.blockers(self.me, sweep=self._direct_sweep)
        if not blockers and self._go(self._direct):
            return MotionStatus.RUNNING
        now = fleet.clock()
        if now >= self._next_detour:
            self._next_detour = now + fleet.options.retry_detour_s
            around = self.motion.plan_base(state, self._target, fleet.traffic.free_check(self.me),
                                           fleet.options.detour_time)
            if around.success and self._go(around):
                return MotionStatus.RUNNING
        fleet.wanted[self.me] = self._direct.waypoints
        return self._wait("traffic", self._label, blockers or
                          fleet.traffic.conflicts(self.me, fleet.traffic.others(self.me)))

    def _go(self, plan: BasePlan) -> bool:
        fleet = self.fleet
        if fleet.traffic.claim_path(self.me, self.robot.base_pose(), plan.waypoints):
            return False
        fleet.end_wait(self.me)
        fleet.wanted.pop(self.me, None)
        fleet.driving.add(self.me)
        self._follower = self.motion.follower(plan)
        self._follower.start()
        self.feedback = f"driving to {self._label} ({plan.length:.2f} m)"
        return True

    def _driving(self) -> MotionStatus:
        follower = self._follower
        if follower.status == MotionStatus.RUNNING:
            return MotionStatus.RUNNING
        self._follower = None
        self.fleet.driving.discard(self.me)
        self.fleet.traffic.hold(self.me, self.robot.base_pose())
        if follower.status != MotionStatus.SUCCEEDED:
            return self._fail(follower.reason)
        if self._phase == "aside" or self._after == "request":
            self.fleet.yield_to.pop(self.me, None)
            self._phase = self._after
            self._target, self._label = self.goal, self.destination
            return MotionStatus.RUNNING
        self.status = MotionStatus.SUCCEEDED
        return self.status

    def _aside(self) -> MotionStatus:
        """Break a deadlock: drive to the nearest spot reachable now that is off the way of
        the robots this one blocks; none: the deadlock stands, and the drive fails."""
        fleet, state = self.fleet, self.robot.state()
        others = fleet.yield_to[self.me]
        free = fleet.traffic.free_check(self.me)
        for spot in fleet.aside_poses(self.me):
            if any(o in fleet.wanted and fleet.traffic.in_the_way(self.me, spot, o,
                                                                   fleet.wanted[o])
                   for o in others):
                continue
            plan = self.motion.plan_base(state, spot, free, fleet.options.detour_time)
            if plan.success and not fleet.traffic.claim_path(self.me, state.base_pose,
                                                             plan.waypoints):
                self._phase = "aside"
                self._label = f"aside for {', '.join(others)}"
                fleet.end_wait(self.me)
                fleet.driving.add(self.me)
                self._follower = self.motion.follower(plan)
                self._follower.start()
                self.feedback = f"driving aside for {', '.join(others)}"
                return MotionStatus.RUNNING
        return self._fail(f"deadlock: {', '.join((self.me, *others))} wait for each other and "
                          f"{self.me} has no way aside")

    def _wait(self, kind: str, what: str, blockers: list[str]) -> MotionStatus:
        wait = self.fleet.wait(self.me, kind, what, blockers)
        self.waiting = True
        self.feedback = wait.describe()
        limit = self.fleet.options.max_wait_s
        if self.fleet.waited(self.me) > limit:
            cause = "resource starvation" if kind == "resource" else "traffic"
            return self._fail(f"{cause}: {wait.describe()} for more than {limit:g} s")
        return MotionStatus.RUNNING

    def _fail(self, reason: str) -> MotionStatus:
        self.fleet.end_wait(self.me)
        self.fleet.wanted.pop(self.me, None)
        if self.resource is not None and self.resource not in \
                self.fleet.resources.held_by(self.me):
            self.fleet.resources.release(self.me, self.resource)
        self.status, self.reason = MotionStatus.FAILED, reason
        return self.status

    def halt(self, reason: str = "halted") -> None:
        if self.status != MotionStatus.RUNNING:
            return
        if self._follower is not None:
            self._follower.halt(reason)
            self._follower = None
            self.fleet.driving.discard(self.me)
            self.fleet.traffic.hold(self.me, self.robot.base_pose())
        self._fail(reason)
