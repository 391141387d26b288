"""RobotHandle: one robot in the world, driven only through its actuators.

Commands set actuator controls; the base's ramp turns base velocity or pose targets into the
velocity servos' commands, step by step within the base's acceleration limits (what a base
controller does; the world asks for them a run of steps at a time, :meth:`base_commands`).
Joint positions are written only by :meth:`reset_to`, which the world calls from ``reset``.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numba
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.robot.spec import RobotSpec
from flexbt.sim.speed_override import SpeedOverride
from flexbt.sim.state import RobotState


class RobotHandle:
    """One robot in the world: its actuators (commands) and sensors (joint readings, the TCP
    pose)."""

    def __init__(self, instance: str, spec: RobotSpec, model: mujoco.MjModel,
                 data: mujoco.MjData) -> None:
        self.instance = instance
        self.spec = spec
        self.prefix = f"{instance}/"
        self._m = model
        self._d = data
        arm = spec.arm
        self.arm_qadr = self._qadr(arm.joints)
        self.arm_dadr = self._dadr(arm.joints)
        self.arm_act = self._actuators(arm.actuators or arm.joints)
        self.arm_lower = np.array(arm.lower)
        self.arm_upper = np.array(arm.upper)
        # ctrl = q + kv/kp * dq turns a PD servo into one that tracks a velocity reference too.
        self._arm_ff = np.array([-model.actuator_biasprm[a, 2] / model.actuator_gainprm[a, 0]
                                 for a in self.arm_act])
        self.base_qadr = self._qadr(spec.base.joints) if spec.base else np.zeros(0, int)
        self.base_dadr = self._dadr(spec.base.joints) if spec.base else np.zeros(0, int)
        self.base_act = self._actuators(spec.base.actuators) if spec.base else np.zeros(0, int)
        self.head_qadr = self._qadr(spec.head.joints) if spec.head else np.zeros(0, int)
        self.head_act = self._actuators(spec.head.actuators) if spec.head else np.zeros(0, int)
        self.grip_qadr = self._qadr(spec.gripper.joints) if spec.gripper else np.zeros(0, int)
        self.grip_act = (self._actuators((spec.gripper.actuator,))[0] if spec.gripper else -1)
        self._tcp_site, self._tcp_body = self._frame(spec.tcp)
        # the safety layer's speed override (None: always full speed), and the arm motion
        # playing now (for what speed it plans next)
        self.override: SpeedOverride | None = None
        self.safety: Any = None  # its SafetyMonitor, once the safety layer is installed
        self.motion: Any = None
        self._base_mode = "velocity"
        self._base_cmd = np.zeros(3)  # body-frame twist target, or world pose target
        self._base_vel = np.zeros(3)  # the ramped world-frame velocity being commanded
        if spec.base:
            self._base_vmax = np.array(spec.base.velocity_limits, float)
            self._base_dv = np.array(spec.base.acceleration_limits, float) * model.opt.timestep

    # --- name lookup -------------------------------------------------------------------------
    def _id(self, obj: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(self._m, obj, self.prefix + name)
        if i < 0:
            raise FlexbtError(f"robot '{self.instance}': no {obj.name[5:].lower()} '{name}'")
        return i

    def _qadr(self, joints: tuple[str, ...]) -> np.ndarray:
        return np.array([self._m.jnt_qposadr[self._id(mujoco.mjtObj.mjOBJ_JOINT, j)]
                         for j in joints])

    def _dadr(self, joints: tuple[str, ...]) -> np.ndarray:
        return np.array([self._m.jnt_dofadr[self._id(mujoco.mjtObj.mjOBJ_JOINT, j)]
                         for j in joints])

    def _actuators(self, names: tuple[str, ...]) -> np.ndarray:
        return np.array([self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in names])

    def _frame(self, name: str) -> tuple[int, int]:
        site = mujoco.mj_name2id(self._m, mujoco.mjtObj.mjOBJ_SITE, self.prefix + name)
        if site >= 0:
            return site, -1
        return -1, self._id(mujoco.mjtObj.mjOBJ_BODY, name)

    def mj_name(self, name: str) -> str:
        """The MuJoCo name of one of this robot's elements."""
        return self.prefix + name

    # --- commands ----------------------------------------------------------------------------
    def set_arm_target(self, q: np.ndarray, dq: np.ndarray | None = None) -> None:
        """Position target (clamped to the joint ranges), with an optional velocity reference."""
        q = np.asarray(q, float)
        self._d.ctrl[self.arm_act] = self.arm_commands(q, 0.0 if dq is None else
                                                       np.asarray(dq, float))

    def arm_commands(self, q: np.ndarray, dq: np.ndarray | float) -> np.ndarray:
        """The servo commands :meth:`set_arm_target` would send, for rows of targets."""
        return np.clip(q, self.arm_lower, self.arm_upper) + self._arm_ff * dq

    def arm_target(self) -> np.ndarray:
        return self._d.ctrl[self.arm_act].copy()

    def set_base_velocity(self, vx: float, vy: float, wz: float, frame: str = "base") -> None:
        """Twist target, in the base frame (like ``cmd_vel``) or the world frame."""
        if frame not in ("base", "world"):
            raise FlexbtError(f"unknown frame '{frame}'; frames are: base, world")
        cmd = [float(vx), float(vy), float(wz)]
        if frame == "world":
            yaw = float(self.base_pose()[2])
            c, s = math.cos(yaw), math.sin(yaw)
            cmd[:2] = [c * cmd[0] + s * cmd[1], -s * cmd[0] + c * cmd[1]]
        self._base_mode, self._base_cmd = "velocity", np.array(cmd)

    def set_base_target(self, x: float, y: float, yaw: float) -> None:
        """World pose target, reached by a limited P controller on the velocity servos."""
        self._base_mode, self._base_cmd = "pose", np.array([x, y, yaw], float)

    def set_gripper(self, width: float, force: float | None = None) -> None:
        """Jaw gap target (m); closing on an object squeezes with at most ``force`` (N)."""
        g = self.spec.gripper
        if g is None:
            raise FlexbtError(f"robot '{self.instance}' has no gripper")
        force = g.max_force if force is None else float(np.clip(force, 0.0, g.max_force))
        self._m.actuator_forcerange[self.grip_act] = (-force, force)
        self._d.ctrl[self.grip_act] = np.clip(width, 0.0, g.open_width) * g.per_joint

    def set_head(self, pan: float, tilt: float) -> None:
        if self.spec.head is None:
            raise FlexbtError(f"robot '{self.instance}' has no head")
        self._d.ctrl[self.head_act] = (pan, tilt)

    # --- the base's ramp -----------------------------------------------------------------------
    @property
    def idle(self) -> bool:
        """Nothing to do per step: the base (if any) stands, commanded to stand."""
        return self.spec.base is None or (self._base_mode == "velocity" and
                                          not self._base_cmd.any() and not self._base_vel.any())

    def base_wanted_twist(self) -> np.ndarray:
        """The world-frame twist the base's ramp heads for now, within the base's limits (its
        velocity target, or the P control toward its pose target)."""
        if self.spec.base is None or self.idle:
            return np.zeros(3)
        x, y, yaw = self._d.qpos[self.base_qadr]
        cmd = self._base_cmd
        if self._base_mode == "pose":
            want = np.array([2.0 * (cmd[0] - x), 2.0 * (cmd[1] - y),
                             2.0 * ((cmd[2] - yaw + math.pi) % (2 * math.pi) - math.pi)])
        else:
            c, s = math.cos(yaw), math.sin(yaw)
            want = np.array([c * cmd[0] - s * cmd[1], s * cmd[0] + c * cmd[1], cmd[2]])
        return np.clip(want, -self._base_vmax, self._base_vmax)

    @property
    def base_velocity(self) -> np.ndarray:
        """The world-frame twist the base's ramp commands now (its servos follow it)."""
        return self._base_vel.copy() if self.spec.base is not None else np.zeros(3)

    def base_lag(self) -> np.ndarray:
        """How far (s) each base axis's velocity servo runs behind its command: its inertia
        as the robot stands now over the servo's gain (a first-order lag)."""
        if self.spec.base is None:
            return np.zeros(3)
        m = self._m
        dofs = self.base_dadr  # the diagonal ends each row of MuJoCo's sparse inertia
        inertia = self._d.M[m.M_rowadr[dofs] + m.M_rownnz[dofs] - 1]
        return inertia / m.actuator_gainprm[self.base_act, 0]

    def base_commands(self, n: int) -> np.ndarray | None:
        """The ramp's servo commands for the next ``n`` steps (None when standing still), from
        where the base is and where those commands will take it (the servos follow them
        closely): what a base controller sends between its updates."""
        if self.idle:
            return None
        x, y, yaw = self._d.qpos[self.base_qadr]
        cap, radius = math.inf, 0.0
        if self.override is not None:  # no point faster than s times what safety allowed for
            radius = self.override.radius
            cap = self.override.state(float(self._d.time))[0] * self.override.base_speed
        # the ramp carries self._base_vel along (in place) to the last step's velocity
        return _ramp(n, self._base_mode == "pose", x, y, yaw, self._base_cmd, self._base_vel,
                     self._base_vmax, self._base_dv, float(self._m.opt.timestep), cap, radius)

    # --- state -------------------------------------------------------------------------------
    def base_pose(self) -> np.ndarray:
        if self.spec.base is None:
            return np.zeros(3)
        return self._d.qpos[self.base_qadr].copy()

    def arm_q(self) -> np.ndarray:
        """Arm joint positions (no state object built: cheap)."""
        return self._d.qpos[self.arm_qadr]

    def arm_shapes(self) -> list[tuple[int, np.ndarray, np.ndarray, np.ndarray]]:
        """The arm's collision geoms where they are now: (MuJoCo geom type, size, position,
        quaternion w x y z) each; what a fleet shares of a robot's configuration."""
        m, d = self._m, self._d
        out = []
        for g in self.arm_geoms():
            quat = np.empty(4)
            mujoco.mju_mat2Quat(quat, d.geom_xmat[g])
            out.append((int(m.geom_type[g]), m.geom_size[g].copy(), d.geom_xpos[g].copy(), quat))
        return out

    def arm_geoms(self) -> list[int]:
        """The collision geoms of the arm (its links, hand and fingers)."""
        m = self._m
        if not hasattr(self, "_arm_geoms"):
            first = int(m.jnt_bodyid[self._id(mujoco.mjtObj.mjOBJ_JOINT, self.spec.arm.joints[0])])
            def under(body: int) -> bool:
                while body not in (0, first):
                    body = int(m.body_parentid[body])
                return body == first
            self._arm_geoms = [g for g in range(m.ngeom) if under(int(m.geom_bodyid[g]))
                               and (m.geom_contype[g] or m.geom_conaffinity[g])]
        return self._arm_geoms

    def geoms(self) -> list[int]:
        """Every collision geom of the robot."""
        m = self._m
        if not hasattr(self, "_geoms"):
            self._geoms = [g for g in range(m.ngeom)
                           if m.body(int(m.geom_bodyid[g])).name.startswith(self.prefix)
                           and (m.geom_contype[g] or m.geom_conaffinity[g])]
        return self._geoms

    def wrist_force(self) -> np.ndarray | None:
        """The external force on the hand (N, world frame) from the wrist force/torque sensor:
        the sensor's reading less what the hand's own weight and motion take (its links' masses
        times their accelerations, as a controller knows them from its model); what the hand
        holds or touches. None without a sensor."""
        if self.spec.force_torque is None:
            return None
        m, d = self._m, self._d
        if not hasattr(self, "_ft"):
            sid = self._id(mujoco.mjtObj.mjOBJ_SENSOR, self.spec.force_torque[0])
            site = int(m.sensor_objid[sid])
            top = int(m.site_bodyid[site])
            subtree = [b for b in range(m.nbody) if _under(m, b, top)]
            self._ft = (int(m.sensor_adr[sid]), site, subtree, m.body_mass[subtree].copy())
        adr, site, subtree, masses = self._ft
        parent = d.site_xmat[site].reshape(3, 3) @ d.sensordata[adr:adr + 3]
        acc, res = np.zeros(3), np.zeros(6)
        for body, mass in zip(subtree, masses, strict=True):  # accelerations less gravity
            mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_BODY, body, res, 0)
            acc += mass * res[3:]
        return acc - parent

    def gripper_width(self) -> float:
        if self.spec.gripper is None:
            return 0.0
        return float(np.sum(self._d.qpos[self.grip_qadr]))

    def tcp_views(self, data: Any = None) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """The TCP's position (3), rotation matrix (9, row-major) and, where MuJoCo holds it,
        quaternion (w x y z; a site turned on its body has none) as views into the
        simulation's arrays (or ``data``'s, arrays named as MjData's): current after every
        step, for a per-tick reader (no copies)."""
        m, d = self._m, self._d if data is None else data
        if self._tcp_site >= 0:
            s = self._tcp_site
            turned = not np.array_equal(m.site_quat[s], [1.0, 0.0, 0.0, 0.0])
            return (d.site_xpos[s], d.site_xmat[s],
                    None if turned else d.xquat[m.site_bodyid[s]])
        return d.xpos[self._tcp_body], d.xmat[self._tcp_body], d.xquat[self._tcp_body]

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        if self._tcp_site >= 0:
            return (self._d.site_xpos[self._tcp_site].copy(),
                    self._d.site_xmat[self._tcp_site].reshape(3, 3).copy())
        return (self._d.xpos[self._tcp_body].copy(),
                self._d.xmat[self._tcp_body].reshape(3, 3).copy())

    def state(self) -> RobotState:
        pos, rot = self.tcp_pose()
        return RobotState(
            time=float(self._d.time),
            q_arm=self._d.qpos[self.arm_qadr].copy(),
            dq_arm=self._d.qvel[self.arm_dadr].copy(),
            base_pose=self.base_pose(),
            base_velocity=self._d.qvel[self.base_dadr].copy() if self.spec.base else np.zeros(3),
            gripper_width=self.gripper_width(),
            q_head=self._d.qpos[self.head_qadr].copy(),
            tcp_position=pos,
            tcp_rotation=rot,
        )

    # --- reset (called by World.reset only) --------------------------------------------------
    def reset_to(self, base_pose: np.ndarray, q_arm: np.ndarray,
                 q_head: np.ndarray | None = None) -> None:
        d = self._d
        if self.spec.base is not None:
            d.qpos[self.base_qadr] = base_pose
        d.qpos[self.arm_qadr] = q_arm
        if q_head is not None and self.spec.head is not None:
            d.qpos[self.head_qadr] = q_head
            d.ctrl[self.head_act] = q_head
        self.set_arm_target(q_arm)
        if self.spec.gripper is not None:
            d.qpos[self.grip_qadr] = self.spec.gripper.open_width * self.spec.gripper.per_joint
            self.set_gripper(self.spec.gripper.open_width)
        self._base_mode, self._base_cmd, self._base_vel = "velocity", np.zeros(3), np.zeros(3)
        if self.spec.base is not None:
            d.ctrl[self.base_act] = 0.0


def _under(model: mujoco.MjModel, body: int, top: int) -> bool:
    while body > 0:
        if body == top:
            return True
        body = int(model.body_parentid[body])
    return False


# --- compiled kernel ------------------------------------------------------------------------
@numba.njit(cache=True)
def _ramp(n, pose_mode, x, y, yaw, cmd, vel, vmax, dv, dt, cap, radius):
    """``n`` steps of the ramp from ``vel`` (updated in place) toward the twist ``cmd`` (body
    frame), or toward the pose ``cmd`` (P control), each step's within the per-step velocity
    change ``dv`` and the limits ``vmax``, and the twist no faster than ``cap`` at a point
    ``radius`` from the centre (the speed override's); the base assumed to follow the commands."""
    rows = np.empty((n, 3))
    want = np.empty(3)
    for k in range(n):
        if pose_mode:
            want[0], want[1] = 2.0 * (cmd[0] - x), 2.0 * (cmd[1] - y)
            want[2] = 2.0 * ((cmd[2] - yaw + math.pi) % (2 * math.pi) - math.pi)
        else:
            c, s = math.cos(yaw), math.sin(yaw)
            want[0], want[1], want[2] = c * cmd[0] - s * cmd[1], s * cmd[0] + c * cmd[1], cmd[2]
        for j in range(3):
            want[j] = min(max(want[j], -vmax[j]), vmax[j])
        top = math.hypot(want[0], want[1]) + radius * abs(want[2])
        if top > cap:
            for j in range(3):
                want[j] *= cap / top
        for j in range(3):
            w = want[j]
            vel[j] = vel[j] + min(max(w - vel[j], -dv[j]), dv[j])
            rows[k, j] = vel[j]
        x, y, yaw = x + vel[0] * dt, y + vel[1] * dt, yaw + vel[2] * dt
    return rows
