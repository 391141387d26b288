"""SafetyMonitor: speed and separation monitoring of one robot, every scan.

Each scan of the robot's laser scanner (:mod:`flexbt.sim.scanner`), once its reading arrives, the
monitor takes the nearest intrusion to any of the robot's collision shapes, the robot's measured
speed and the speed its motion plans next, and the protective separation distance S_p
(:mod:`flexbt.safety.separation`) at full speed, at ISO 10218-1's reduced speed (every point of
the robot at most 250 mm/s) and at the speed now. It sets the robot's speed override
(:mod:`flexbt.sim.speed_override`): full speed where there is room to stop from full speed, the
reduced speed where there is room to stop from that, slower still where that is what fits, else a
protective stop (category 2: the motion decelerates along its path within the joint limits and
holds, powered). It resumes once
the room has been there for ``resume_delay``. A stop that lasts ``max_stop`` while a motion waits
fails that motion with the reason. Stopping times and distances are the override's own profile
(the same one the robot then follows), times the planned top speed of any point of the robot.

``mode="stop_only"`` is the baseline that SSM is measured against: stop whenever anything is in
the scanner's field.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.events import SafetyEvent
from flexbt.motion.config import load_motion_config
from flexbt.safety.options import SafetyOptions
from flexbt.safety.separation import SeparationParams, intrusion_distance
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.scanner import CELL_SCANNER_RANGE, LaserScanner, Scan
from flexbt.sim.shape_extents import ShapeExtents
from flexbt.sim.speed_override import BaseStop, SpeedOverride, rate_limits
from flexbt.sim.world import World

ZONES = ("clear", "full", "scaled", "reduced", "stop")
# m of separation above S_p at the reduced speed held at that speed before scaling up (a band,
# not a margin: the full zone and the scaled speeds fit S_p itself)
_REDUCED_BAND = 0.3
_CREEP = 0.05       # the slowest override worth moving at, rather than stopping
_NO_ACTUATORS = np.zeros(0, int)
BASE_REACH = 1.0   # m: the radius the base's top speed is reckoned at (its turn times this)


@dataclass
class SafetyStats:
    """What one robot's monitor saw over a run."""

    scans: int = 0
    stops: int = 0
    stopped_s: float = 0.0
    held_s: float = 0.0  # of stopped_s: someone nearer than S_p at standstill (no speed fits)
    reduced_s: float = 0.0
    min_margin_m: float = math.inf       # separation - S_p now, while moving
    max_reduced_speed_mps: float = 0.0   # measured, once in the reduced zone
    max_speed_mps: float = 0.0

    def to_json(self) -> dict[str, float | int]:
        return {k: (None if isinstance(v, float) and math.isinf(v) else round(v, 4))
                for k, v in self.__dict__.items()}


class SafetyMonitor:
    """Speed and separation monitoring of one robot (a world batch controller with no
    actuators: it runs between the world's steps, once per scan)."""

    def __init__(self, world: World, robot: RobotHandle, options: SafetyOptions | None = None
                 ) -> None:
        options = options or SafetyOptions()
        if robot.spec.base is None:
            raise FlexbtError(f"robot '{robot.instance}' has no base to carry a safety scanner; "
                              "speed and separation monitoring needs one")
        self.world, self.robot, self.options = world, robot, options
        index = list(world.robots).index(robot.instance)
        self.scanner = LaserScanner(world.model, world.data, robot, world.scene.model_path,
                                    options.scanner, seed=world.seed * 101 + index)
        # the cell's own scanners, which see behind what hides people from the base's
        cell = dataclasses.replace(options.scanner, range=CELL_SCANNER_RANGE,
                                   resolution_deg=options.scanner.resolution_deg / 2)
        self.cell_scanners = [
            LaserScanner(world.model, world.data, None, world.scene.model_path,
                         dataclasses.replace(cell, fov_deg=fov),
                         seed=world.seed * 101 + index + 17 * (k + 1), pose=(x, y, yaw))
            for k, (x, y, yaw, fov) in enumerate(world.scene.scanners)]
        arm, traj = robot.spec.arm, load_motion_config(robot.spec.motion_config).trajectory
        rate, jerk = rate_limits(np.array(arm.velocity_limits), np.array(arm.acceleration_limits),
                                 np.array(arm.jerk_limits), traj.velocity_scaling,
                                 traj.acceleration_scaling)
        self.override = SpeedOverride(rate, jerk)
        self.override.watcher = self.update
        robot.override = self.override
        robot.safety = self
        sc = options.scanner
        self.params = SeparationParams(
            reaction_time=sc.response_time + options.processing_time,
            intrusion=intrusion_distance(sc.height),
            sensor_uncertainty=sc.tolerance + 3 * sc.noise,
            robot_uncertainty=options.robot_uncertainty)
        m = world.model
        self._geoms = np.array(robot.geoms())
        self._extents = ShapeExtents(m, self._geoms)
        self._bodies, self._geom_body = np.unique(_carriers(m, robot, self._geoms),
                                                  return_inverse=True)
        self._accel = np.array(robot.spec.base.acceleration_limits, float)
        vmax = robot.spec.base.velocity_limits
        self.override.base_speed = float(np.hypot(vmax[0], vmax[1]) + BASE_REACH * vmax[2])
        self._next = world.time
        self._last_status = -math.inf
        self._room_since: float | None = None
        self._last_seen: tuple[float, np.ndarray] | None = None  # (time, intrusions) last seen
        self._enabled = False
        self.override.set_target(0.0, world.time)  # held until the first reading
        self.override.settle(world.time)
        self._stop_since: float | None = None
        self.zone = "clear"
        self.zone_since, self.transition = world.time, 0.0
        self._plan: tuple[float, BaseStop] = (0.0, self.override.base_stop(
            np.zeros(3), np.zeros(3), self._accel, 0.0, np.zeros(3)))
        self.separation = math.inf
        self.protective = 0.0
        self.speed = 0.0
        self.stats = SafetyStats()

    # --- as the world's batch controller ---------------------------------------------------
    def horizon(self) -> int:
        return max(1, round((self._next - self.world.time) / self.world.timestep))

    def commands(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        return _NO_ACTUATORS, np.zeros((n, 0))

    def observe(self, qpos: np.ndarray, times: np.ndarray) -> None:
        now = self.world.time
        if now + 1e-9 < self._next:
            return
        while self._next <= now + 1e-9:
            self._next += self.options.scanner.period
        self.scanner.scan()
        for scanner in self.cell_scanners:
            scanner.scan()
        self.stats.scans += 1
        self.update()

    def close(self) -> None:
        self.world.remove_batch_controller(self)
        self.world.monitors.pop(self.robot.instance, None)
        self.robot.override = None

    # --- measuring ---------------------------------------------------------------------------
    def _shapes(self) -> tuple[np.ndarray, np.ndarray]:
        """The robot's collision shapes' centres (n x 3) and top surface speeds (n)."""
        m, d = self.world.model, self.world.data
        res = np.zeros(6)
        vel = np.empty((len(self._bodies), 6))
        for i, b in enumerate(self._bodies):
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, int(b), res, 0)
            vel[i] = res
        centres = d.geom_xpos[self._geoms]
        w, v = vel[self._geom_body, :3], vel[self._geom_body, 3:]
        arm = centres - d.xipos[self._bodies][self._geom_body]  # its velocity is the body's CoM's
        speed = self._extents.point_speeds(v + np.cross(w, arm), w, d.geom_xmat[self._geoms])
        return centres, speed

    def _intrusions(self, reading: Scan | None, now: float) -> np.ndarray:
        """The intrusions of the newest readings, the base scanner's and the cell scanners',
        less what falls on a robot's base (this one's or a fleet's other robots', whose poses
        the cell knows): inside its footprint, padded by the scanner's tolerance."""
        points = [reading.points] if reading is not None else [np.zeros((0, 2))]
        for scanner in self.cell_scanners:
            cell = scanner.reading(now)
            if cell is not None:
                points.append(cell.points)
        found = np.concatenate(points)
        for robot in self.world.robots.values():
            if robot.spec.base is None or not len(found):
                continue
            x, y, yaw = robot.base_pose()
            c, s = math.cos(yaw), math.sin(yaw)
            dx, dy = found[:, 0] - x, found[:, 1] - y
            half = np.array(robot.spec.base.footprint) / 2 + self.options.scanner.tolerance
            inside = (np.abs(c * dx + s * dy) <= half[0]) & (np.abs(-s * dx + c * dy) <= half[1])
            found = found[~inside]
        return found

    def _base_plan(self, centres: np.ndarray) -> BaseStop:
        """How the base would stop from each override, as it drives and is told to drive now
        (and the radius its shapes sweep when it turns, for its ramp). At override ``s`` the
        ramp holds every point of the robot to ``s`` times the base's top point speed (a
        constant: the share stays the same whatever the base is told next)."""
        radius = self._extents.floor_reach(self.robot.base_pose()[:2], centres,
                                           self.world.data.geom_xmat[self._geoms])
        self.override.radius = radius
        return self.override.base_stop(self.robot.base_velocity, self.robot.base_wanted_twist(),
                                       self._accel, radius, self.robot.base_lag())

    # --- deciding ---------------------------------------------------------------------------
    def _stopping(self, s: float, arm1: float, base: BaseStop) -> tuple[float, float, float]:
        """At override ``s``: the robot's top point speed, its stopping time and distance."""
        t_ov, dtau = self.override.stop(s)
        v_base, t_base, s_base = self.override.base_at(base, s)
        t_arm = t_ov if arm1 > 0 else 0.0
        return s * arm1 + v_base, max(t_arm, t_base), dtau * arm1 + s_base

    def override_at(self, speed: float) -> float:
        """The override at which the motions planned now move the robot's top point at
        ``speed`` (1 where even full speed is slower): the base's share is capped, not scaled,
        so this is no plain ratio."""
        lo, hi = 0.0, 1.0
        if self._stopping(1.0, *self._plan)[0] <= speed:
            return 1.0
        for _ in range(20):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if self._stopping(mid, *self._plan)[0] < speed else (lo, mid)
        return hi

    def stopping(self, s: float) -> tuple[float, float]:
        """Stopping time and distance from override ``s`` (the motions planned now)."""
        _, t, dist = self._stopping(s, *self._plan)
        return t, dist

    def _sp(self, s: float, arm1: float, base: BaseStop,
            floor: float = 0.0) -> float:
        v, t, dist = self._stopping(s, arm1, base)
        return self.params.distance(max(v, floor), t, dist)

    def update(self) -> None:
        """Decide the override from the newest reading (each scan, and when a motion starts)."""
        now = self.world.time
        reading = self.scanner.reading(now)
        centres, speeds = self._shapes()
        points = self._intrusions(reading, now)
        self.speed = float(speeds.max())
        measured = self._nearest(points, centres)
        sep, seen = self._held(measured, points, centres, now)
        self.separation = sep
        motion = self.robot.motion
        window = self.params.reaction_time + self.override.stop(1.0)[0]
        arm1 = motion.speed_ahead(window) if motion is not None else 0.0
        base = self._base_plan(centres)
        self._plan = arm1, base
        s_now = self.override.state(now)[0]
        self.protective = self._sp(s_now, arm1, base, self.speed)
        total1 = arm1 + (self.override.base_speed if base.speed > 0 else 0.0)
        aim = self.options.reduced_speed * (1.0 - self.options.tracking_margin)
        s_red = min(1.0, aim / total1) if total1 > 0 else 1.0
        if reading is None:  # nothing measured yet: held, as a safety controller starts
            want, zone = 0.0, "stop"
        else:
            want, zone = self._decide(sep, seen, s_now, arm1, base, s_red)
            if ZONES.index(zone) < ZONES.index(self.zone) and self._enabled:
                # toward less restriction only with the margin to spare: no flapping
                want, zone = self._decide(sep - self.options.resume_margin, seen,
                                          s_now, arm1, base, s_red)
            if not self._enabled:  # the first reading enables motion at once
                self._enabled, self._room_since = True, -math.inf
        self._apply(want, zone, now, s_red)
        moving = self.speed > 0.01
        if moving and len(points):
            self.stats.min_margin_m = min(self.stats.min_margin_m, measured - self.protective)
        self.stats.max_speed_mps = max(self.stats.max_speed_mps, self.speed)
        if self.zone == "reduced" and self.in_force(now):
            self.stats.max_reduced_speed_mps = max(self.stats.max_reduced_speed_mps, self.speed)
        if now - self._last_status >= self.options.status_period - 1e-9:
            self._emit("status", now)

    @property
    def standstill(self) -> float:
        """S_p of the robot standing still: a person nearer than this (less their approach in
        one scan) holds it whatever its speed would be."""
        return self.params.distance(0.0, 0.0, 0.0)

    @property
    def has_read(self) -> bool:
        """Has a scan been read yet (before it, the robot is held and no one is known)?"""
        return self._enabled

    def nearest_person(self, xy: np.ndarray) -> float:
        """How far (m, on the floor) from ``xy`` the nearest intrusion the scanners saw is: the
        newest seen, less 1.6 m/s times its age (kept ``intrusion_hold``); inf: no one seen."""
        if self._last_seen is None:
            return math.inf
        t_seen, points = self._last_seen
        age = self.world.time - t_seen
        if age > self.options.intrusion_hold:
            return math.inf
        gap = float(np.min(np.linalg.norm(points - np.asarray(xy, float)[None, :2], axis=1)))
        return max(0.0, gap - self.params.human_speed * age)

    def _nearest(self, points: np.ndarray, centres: np.ndarray) -> float:
        """The horizontal distance from intrusion ``points`` to the robot's nearest shape's
        outline on the floor (the shapes at ``centres``, turned as they are now)."""
        return self._extents.floor_distance(points, centres,
                                            self.world.data.geom_xmat[self._geoms])

    def _held(self, measured: float, points: np.ndarray, centres: np.ndarray, now: float
              ) -> tuple[float, bool]:
        """The separation to decide on, and whether anyone is there: the newest intrusions'
        (``measured``, from ``points``), or
        for ``intrusion_hold`` after the last reading that saw any, those points from the robot
        as it stands now, less the human speed times the time since (a person seen at 3 m and
        missed by the next scans is not gone: one missed scan must not clear the zone and let
        the robot speed up into them)."""
        if len(points):
            self._last_seen = (now, points)
            return measured, True
        if self._last_seen is not None and now - self._last_seen[0] <= self.options.intrusion_hold:
            t_seen, last = self._last_seen
            near = self._nearest(last, centres) - self.params.human_speed * (now - t_seen)
            return max(0.0, near), True
        return math.inf, False

    def _decide(self, sep: float, seen: bool, s_now: float, arm1: float,
                base: BaseStop, s_red: float) -> tuple[float, str]:
        """The override wanted for a nearest intrusion ``sep`` away, and its zone."""
        if not seen:
            return 1.0, "clear"
        if self.options.mode == "stop_only":
            return 0.0, "stop"
        room = self._room(sep)
        if room >= self._sp(1.0, arm1, base):
            want, zone = 1.0, "full"
        elif room >= self._sp(s_red, arm1, base) + _REDUCED_BAND:
            want, zone = self._fastest(s_red, 1.0, room, arm1, base), "scaled"
        elif room >= self._sp(s_red, arm1, base):
            want, zone = s_red, "reduced"
        else:  # slower than the reduced speed where S_p fits at all, else a stop
            want = self._fastest(0.0, s_red, room, arm1, base)
            if want < _CREEP:
                return 0.0, "stop"
            zone = "reduced"
        if want < s_now - 1e-9 and sep < self.protective:
            return 0.0, "stop"  # no room to stop from the speed now: stop, do not just slow
        return want, zone

    def _room(self, sep: float) -> float:
        """The separation that S_p must fit in: ``sep`` less how far a person comes before the
        next decision (S_h has the rest)."""
        return sep - self.params.human_speed * self.options.scanner.period

    def _fastest(self, lo: float, hi: float, room: float, arm1: float,
                 base: BaseStop) -> float:
        """The fastest override in [lo, hi] with S_p inside ``room`` (S_p rises with s; S_p at
        ``lo`` is taken to fit: the caller checked, or ``lo`` is 0 and the answer is checked)."""
        for _ in range(12):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if self._sp(mid, arm1, base) <= room else (lo, mid)
        return lo

    def _apply(self, want: float, zone: str, now: float, s_red: float) -> None:
        ov, opts = self.override, self.options
        if want > ov.target + 1e-9:  # speeding up: only once the room has lasted
            if self._room_since is None:
                self._room_since = now
            if now - self._room_since < opts.resume_delay or \
                    self.separation < self.protective + opts.resume_margin:
                want, zone = ov.target, self.zone
                if zone == "reduced":  # held there, its promise holds: a new motion that is
                    want = min(want, s_red)  # faster at this override is slowed to it
        else:
            self._room_since = None
        if want <= 0 < ov.target and self._enabled:
            self.stats.stops += 1
        ov.set_target(want, now)
        waiting = self.robot.motion is not None or not self.robot.idle
        if ov.target <= 0 and waiting:
            self._stop_since = self._stop_since if self._stop_since is not None else now
            if now - self._stop_since >= opts.max_stop and not ov.fault:
                ov.fault = (f"protective stop for {opts.max_stop:g} s: something "
                            f"{self.separation:.2f} m from the robot, inside its protective "
                            f"separation distance {self.protective:.2f} m (speed and separation "
                            "monitoring); clear the robot's surroundings")
        else:
            self._stop_since = None
            if ov.target > 0:
                ov.fault = ""
        period = opts.scanner.period
        if zone == "stop" and waiting:
            self.stats.stopped_s += period
            if self._room(self.separation) < self.standstill:
                self.stats.held_s += period
        elif zone == "reduced":
            self.stats.reduced_s += period
        if zone != self.zone:
            self.zone, self.zone_since = zone, now
            # until the robot has slowed from whatever speed it had, a zone is not yet in force
            self.transition = self._stopping(1.0, *self._plan)[1]
            self._emit("zone", now)

    def in_force(self, now: float) -> bool:
        """Has the zone's speed taken effect (the slow-down from the last has had time)?"""
        return now - self.zone_since >= self.transition and self.override.settled(now)

    def _emit(self, kind: str, now: float) -> None:
        self._last_status = now
        scan = None
        reading = self.scanner.latest
        if kind == "status" and reading is not None:
            a = self.scanner.angles
            scan = (*reading.origin, reading.yaw, float(a[0]), float(a[-1]), reading.ranges)
        self.world.events.emit(SafetyEvent(
            now, self.robot.instance, kind, self.zone, self.override.target,
            self.separation, self.protective, self.speed, scan=scan))


def _carriers(model: mujoco.MjModel, robot: RobotHandle, geoms: np.ndarray) -> np.ndarray:
    """The body whose motion each of the robot's shapes is measured by: its own, but for the
    fingers, measured as the hand carries them. The jaws' own travel is the gripper's, limited
    by its force (``gripper.max_force``) and checked against people by the contact audit;
    counted as the robot's speed, a grip's contact chatter (the fingers trembling 1.5 mm at 0.1
    m/s about a held cup) was the robot moving beside a person throughout a protective stop."""
    bodies = model.geom_bodyid[geoms].copy()
    for joint in robot.spec.gripper.joints if robot.spec.gripper is not None else ():
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, robot.mj_name(joint))
        finger = model.jnt_bodyid[j]
        bodies[bodies == finger] = model.body_parentid[finger]
    return bodies


def install_safety(world: World, options: SafetyOptions | None = None
                   ) -> dict[str, SafetyMonitor]:
    """A monitor on every robot of the world that has a base (its scanner's carrier)."""
    monitors = {}
    for name, robot in world.robots.items():
        if robot.spec.base is None:
            continue
        monitor = SafetyMonitor(world, robot, options)
        world.add_batch_controller(monitor)
        monitors[name] = monitor
    world.monitors.update(monitors)
    return monitors
