"""World: one MuJoCo simulation of a scene, its robots and its objects.

``reset(seed)`` is the only place that writes joint or object positions; afterwards everything moves
through actuators and physics. Ground truth lives in :mod:`flexbt.sim.truth`, for scoring only.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import mujoco
import numpy as np

from flexbt.errors import FlexbtError, UnknownNameError
from flexbt.events import EventBus
from flexbt.robot.model_file import compile_spec, load_mjspec
from flexbt.robot.spec import DEFAULT_ROBOT, RobotSpec, load_robot_spec
from flexbt.scene.people import PersonSpec
from flexbt.scene.spec import DEFAULT_SCENE, SceneSpec, load_scene_spec
from flexbt.sim.builder import RobotPlacement, build_model
from flexbt.sim.offscreen import OffscreenRenderer
from flexbt.sim.people import PeopleMotion, check_paths
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.state import CameraImage, Intrinsics


def free_bodies(model: mujoco.MjModel) -> set[int]:
    """The bodies on free joints: objects, tools, a cart."""
    return {int(model.jnt_bodyid[j]) for j in range(model.njnt)
            if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_FREE)}


class BatchController(Protocol):
    """A controller whose servo commands for the next steps are known ahead (a trajectory's
    reference, a base follower between its updates): the world takes them for several steps at
    once and hands back the joint positions each step started from, for its checks, so that a
    physics step costs no Python call of its own."""

    def horizon(self) -> int: ...   # steps it can be given at once from now (its next update)

    def commands(self, n: int) -> tuple[np.ndarray, np.ndarray]: ...  # actuators, n x k

    def observe(self, qpos: np.ndarray, times: np.ndarray) -> None: ...  # n x nq, before each


_SPAWN_MARGIN = 0.02   # free space kept between spawned objects (m)
_SPAWN_TRIES = 2000


class World:
    """A scene with its robots (keyed by instance name: one, or a fleet's)."""

    def __init__(self, robot: str | RobotSpec = DEFAULT_ROBOT,
                 scene: str | SceneSpec = DEFAULT_SCENE,
                 instance: str | None = None,
                 fleet: list[RobotPlacement] | None = None,
                 people: tuple[PersonSpec, ...] | None = None) -> None:
        """One robot (``robot`` as ``instance``), or with ``fleet`` the robots it places, each
        under its instance name, at its start; ``people`` walk their paths besides the scene's
        own, moved by the simulation."""
        self.scene = scene if isinstance(scene, SceneSpec) else load_scene_spec(scene)
        if fleet is None:
            robot_spec = robot if isinstance(robot, RobotSpec) else load_robot_spec(robot)
            fleet = [RobotPlacement(instance or robot_spec.name, robot_spec)]
        if len({p.instance for p in fleet}) != len(fleet):
            raise FlexbtError("robot instance names must differ: "
                              f"{', '.join(p.instance for p in fleet)}")
        people = self.scene.people + tuple(people or ())
        if people:
            check_paths(compile_spec(load_mjspec(self.scene.model_path), self.scene.model_path),
                        people)
        self.model = build_model(self.scene, fleet, people)
        self._check_tools()
        self.data = mujoco.MjData(self.model)
        self.robots = {p.instance: RobotHandle(p.instance, p.spec, self.model, self.data)
                       for p in fleet}
        self._starts = {p.instance: p.start or self.scene.robot_start for p in fleet}
        self.people = PeopleMotion(self.model, people, [
            g for h in self.robots.values() for g in h.geoms()]) if people else None
        self._batched: list[BatchController] = []
        self.monitors: dict[str, Any] = {}  # the safety layer's, by robot, once installed
        self._renderers: dict[tuple[int, int, bool], OffscreenRenderer] = {}
        self.events = EventBus()  # what happens in a run, for observers (the recorder)
        # when a list: the actuator commands (steps x nu) and force ranges of every stepping
        # are appended (a run's controls, for replaying its physics without the executive: the
        # benchmark)
        self.control_log: list[tuple[np.ndarray, np.ndarray]] | None = None
        self.seed = 0
        self.reset(0)

    def _check_tools(self) -> None:
        free = {self.model.body(b).name for b in self._free_bodies()}
        for name, slot in (self.scene.tools.slots.items() if self.scene.tools else ()):
            if slot.body not in free:
                raise FlexbtError(f"scene '{self.scene.name}': tool '{name}' names body "
                                  f"'{slot.body}', which is not a free body of the scene; free "
                                  f"bodies are: {', '.join(sorted(free))}")

    # --- structure ---------------------------------------------------------------------------
    @property
    def robot(self) -> RobotHandle:
        """The robot, when there is one."""
        if len(self.robots) != 1:
            raise FlexbtError(f"this world has {len(self.robots)} robots; name one of: "
                              f"{', '.join(self.robots)}")
        return next(iter(self.robots.values()))

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def camera_names(self) -> list[str]:
        """Every camera: the robots' by role (``head``) and MuJoCo name, and the scene's."""
        names = [self.model.camera(i).name for i in range(self.model.ncam)]
        for handle in self.robots.values():
            names += list(handle.spec.cameras)
        return sorted(set(names))

    def _camera_id(self, camera: str, robot: RobotHandle | None = None) -> int:
        for handle in [robot] if robot is not None else self.robots.values():
            if camera in handle.spec.cameras:
                camera = handle.mj_name(handle.spec.cameras[camera].name)
                break
        cid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cid < 0:
            raise UnknownNameError("camera", camera, self.camera_names())
        return cid

    # --- reset and stepping ------------------------------------------------------------------
    def reset(self, seed: int = 0, base_pose: tuple[float, float, float] | None = None,
              arm_pose: str = "home") -> None:
        """Put the robots at their start (or ``base_pose``) in a named arm pose, and spawn the
        objects (seeded)."""
        self.seed = int(seed)
        mujoco.mj_resetData(self.model, self.data)
        for handle in self.robots.values():
            spec = handle.spec
            if arm_pose in spec.named_poses:
                q_arm = spec.named_pose(arm_pose)
            elif arm_pose == "home":
                q_arm = np.clip(np.zeros(spec.arm.dof), spec.arm.lower, spec.arm.upper)
            else:
                q_arm = spec.named_pose(arm_pose)  # raises with the list of poses
            head = next(iter(spec.head_poses.values()), None) if spec.head else None
            start = self._starts[handle.instance] if base_pose is None else base_pose
            handle.reset_to(np.array(start, float), q_arm,
                            None if head is None else np.array(head))
        self._spawn_objects(np.random.default_rng(self.seed))
        if self.people is not None:
            self.people.reset()
            self.people.apply(self.data, self.time)
        mujoco.mj_forward(self.model, self.data)

    def _spawn_objects(self, rng: np.random.Generator) -> None:
        db = self.scene.objects
        if db is None:
            return
        placed: list[tuple[np.ndarray, float]] = []
        for name, region_name in self.scene.spawn.items():
            obj, region = db.get(name), self.scene.spawn_regions[region_name]
            xy = self._free_spot(rng, region.center, region.half_extents,
                                 obj.footprint_radius, placed, name)
            placed.append((xy, obj.footprint_radius))
            yaw = rng.uniform(-np.pi, np.pi)
            adr = self.model.jnt_qposadr[self.model.joint(name).id]
            z = region.center[2] + obj.height / 2 + 1e-4
            self.data.qpos[adr:adr + 7] = [xy[0], xy[1], z, np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]

    @staticmethod
    def _free_spot(rng: np.random.Generator, center: tuple[float, ...], half: tuple[float, ...],
                   radius: float, placed: list[tuple[np.ndarray, float]], name: str) -> np.ndarray:
        lo = np.array(center[:2]) - np.array(half) + radius
        hi = np.array(center[:2]) + np.array(half) - radius
        for _ in range(_SPAWN_TRIES):
            xy = rng.uniform(lo, hi)
            if all(np.linalg.norm(xy - p) >= radius + r + _SPAWN_MARGIN for p, r in placed):
                return xy
        raise FlexbtError(f"no free spot for '{name}' in its spawn region; make the region larger")

    def reset_object(self, name: str, dx: float, dy: float) -> None:
        """Set one object down ``dx, dy`` from where it stands, at rest (fault injection:
        someone moved it). Besides ``reset``, the only places that write a position are this
        and ``place_body``."""
        if name not in self.scene.spawn:
            raise UnknownNameError("object", name, self.scene.spawn)
        self._set_down(name, lambda xy: xy + np.array([dx, dy]))

    def tip_object(self, name: str, toward: tuple[float, float]) -> None:
        """Lay a round object on its side, fallen ``toward`` (a direction in x, y) over its
        bottom edge, at rest (fault injection: someone knocked it over). Its axis points the
        way it fell; a cup's handle lies level."""
        spec = self.scene.objects.get(name)
        if name not in self.scene.spawn or not spec.rolls:
            rolls = [n for n in self.scene.spawn if self.scene.objects.get(n).rolls]
            raise UnknownNameError("round object", name, rolls)
        self._lay_down(name, spec.size[0] / 2, spec.size[1], toward)

    def tip_fits(self, name: str, dx: float, dy: float) -> bool:
        """Would the object, tipped over toward ``dx, dy``, lie on the fixture it stands on,
        clear of the robots and the other objects? The world is left as it was."""
        spec = self.scene.objects.get(name)
        return self._fits(name, lambda: self._lay_down(name, spec.size[0] / 2, spec.size[1],
                                                        (dx, dy)))

    def _lay_down(self, name: str, radius: float, height: float,
                  toward: tuple[float, float]) -> None:
        dx, dy = np.array(toward, float) / max(float(np.hypot(*toward)), 1e-9)
        jid = int(self.model.body_jntadr[self.model.body(name).id])
        adr, dof = self.model.jnt_qposadr[jid], self.model.jnt_dofadr[jid]
        x, y, z = self.data.qpos[adr:adr + 3]
        along = radius + height / 2  # the centre's way from where it stood
        axes = np.array([[-dy, 0.0, dx], [dx, 0.0, dy], [0.0, 1.0, 0.0]])  # columns x y z
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, axes.ravel())
        self.data.qpos[adr:adr + 7] = [x + along * dx, y + along * dy,
                                       z - height / 2 + radius, *quat]
        self.data.qvel[dof:dof + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def object_fits(self, name: str, dx: float, dy: float) -> bool:
        """Would the object, set down ``dx, dy`` from where it stands, stand on a fixture as it
        does now, clear of the robots and the other objects (and not sunk in)? The world is left
        as it was."""
        if name not in self.scene.spawn:
            raise UnknownNameError("object", name, self.scene.spawn)
        return self._fits(name, lambda: self._set_down(name, lambda xy: xy + np.array([dx, dy])))

    def _fits(self, name: str, put: Callable[[], None]) -> bool:
        """Would the object, where ``put`` puts it, stand on a fixture as it does now, clear of
        the robots and the other objects? The world is left as it was."""
        m, d = self.model, self.data
        body = m.body(name).id
        movers = self._free_bodies() | {i for i in range(m.nbody) if m.body(i).name.startswith(
            tuple(h.prefix for h in self.robots.values()))}
        drop_now = self._drop(body, movers)
        saved = d.qpos.copy(), d.qvel.copy()
        put()
        drop = self._drop(body, movers)
        clear = True
        for c in d.contact[:d.ncon]:
            b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
            if body in (b1, b2) and c.dist < (0.0 if (b2 if b1 == body else b1) in movers
                                              else -0.003):
                clear = False
                break
        d.qpos[:], d.qvel[:] = saved
        mujoco.mj_forward(m, d)
        return clear and drop is not None and drop_now is not None and drop <= drop_now + 0.01

    def _free_bodies(self) -> set[int]:
        return free_bodies(self.model)

    def _drop(self, body: int, movers: set[int]) -> float | None:
        """How far below the body's origin the fixture under it is (None: no fixture)."""
        geom = np.array([-1], np.int32)
        dist = mujoco.mj_ray(self.model, self.data, self.data.xpos[body], np.array([0, 0, -1.0]),
                             None, 1, body, geom)
        if dist < 0 or int(self.model.geom_bodyid[geom[0]]) in movers:
            return None
        return float(dist)

    def place_body(self, name: str, x: float, y: float) -> None:
        """Set a free-standing scene body (not a robot, not an object: a cart) down at ``x, y``,
        at rest (fault injection: someone parked it in the way)."""
        tools = [t.body for t in self.scene.tools.slots.values()] if self.scene.tools else []
        free = sorted(self.model.body(b).name for b in self._free_bodies())
        movable = [b for b in free if b not in self.scene.spawn and b not in tools]
        if name not in movable:
            raise UnknownNameError("movable fixture", name, movable)
        self._set_down(name, lambda xy: np.array([x, y]))

    def _set_down(self, body: str, where: Callable[[np.ndarray], np.ndarray]) -> None:
        """Move a free body's x, y to ``where(x, y)``, at rest."""
        jid = int(self.model.body_jntadr[self.model.body(body).id])
        adr, dof = self.model.jnt_qposadr[jid], self.model.jnt_dofadr[jid]
        self.data.qpos[adr:adr + 2] = where(self.data.qpos[adr:adr + 2].copy())
        self.data.qvel[dof:dof + 6] = 0.0
        mujoco.mj_forward(self.model, self.data)

    def add_batch_controller(self, controller: BatchController) -> None:
        """Feed the servos from ``controller`` while stepping (see :class:`BatchController`)."""
        self._batched.append(controller)

    def remove_batch_controller(self, controller: BatchController) -> None:
        if controller in self._batched:
            self._batched.remove(controller)

    def step(self, n: int = 1) -> None:
        """``n`` physics steps, in runs as long as every controller's horizon allows."""
        handles = list(self.robots.values())
        done = 0
        while done < n:
            k = min([n - done] + [b.horizon() for b in self._batched])
            self._step_ahead(k, handles)
            done += k

    def _step_ahead(self, n: int, handles: list[RobotHandle]) -> None:
        """``n`` steps, each with the commands the batch controllers and the bases' ramps gave
        for it ahead (the other servos hold), then the controllers' checks on the joint
        positions each step started from."""
        m, d = self.model, self.data
        idle = all(h.idle for h in handles)
        people = self.people
        if idle and not self._batched and self.control_log is None and people is None:
            mujoco.mj_step(m, d, n)  # nothing changes between the steps
            return
        ctrl = np.empty((n, m.nu))
        ctrl[:] = d.ctrl  # every servo holds unless a controller or a ramp speaks
        for batched in list(self._batched):
            actuators, rows = batched.commands(n)
            ctrl[:, actuators] = rows
        for handle in handles:  # after the controllers: a base controller may have spoken
            rows = handle.base_commands(n)
            if rows is not None:
                ctrl[:, handle.base_act] = rows
        if self.control_log is not None:
            self.control_log.append((ctrl, m.actuator_forcerange.copy()))
        qpos, times = np.empty((n, m.nq)), np.empty(n)
        qpos_now, ctrl_now, step = d.qpos, d.ctrl, mujoco.mj_step  # views: no lookups per step
        if people is not None:  # where the people are during each step (they set the pace)
            dt = m.opt.timestep
            mpos, mquat = people.advance(d, d.time + (np.arange(n) + 1) * dt, dt)
        for k, row in enumerate(ctrl):  # plain steps cost less than mujoco.rollout's copies
            qpos[k] = qpos_now
            times[k] = d.time
            ctrl_now[:] = row
            if people is not None:
                d.mocap_pos[:], d.mocap_quat[:] = mpos[k], mquat[k]
            step(m, d)
        for batched in list(self._batched):
            batched.observe(qpos, times)

    def replay(self, controls: list[tuple[np.ndarray, np.ndarray]]) -> None:
        """Step with logged actuator commands and force ranges (see ``control_log``): the same
        physics as the run that logged them, with nothing else."""
        m, d = self.model, self.data
        for ctrl, limits in controls:
            m.actuator_forcerange[:] = limits
            for row in ctrl:
                d.ctrl[:] = row
                if self.people is not None:
                    pos, quat = self.people.advance(d, np.array([d.time + m.opt.timestep]),
                                                    m.opt.timestep)
                    d.mocap_pos[:], d.mocap_quat[:] = pos[0], quat[0]
                mujoco.mj_step(m, d)

    def scratch(self) -> mujoco.MjData:
        """A second MjData of the model, for kinematics that must not touch the world's."""
        if not hasattr(self, "_scratch"):
            self._scratch = mujoco.MjData(self.model)
        return self._scratch

    def step_for(self, seconds: float) -> None:
        self.step(max(1, round(seconds / self.timestep)))

    # --- rendering ---------------------------------------------------------------------------
    def intrinsics(self, camera: str, width: int, height: int) -> Intrinsics:
        cid = self._camera_id(camera)
        return Intrinsics.from_fovy(width, height, float(self.model.cam_fovy[cid]))

    def render(self, camera: str, width: int | None = None, height: int | None = None,
               depth: bool | None = None, preview: bool = False,
               robot: RobotHandle | None = None) -> CameraImage:
        """RGB (and metric depth) from one camera, headless; ``preview``: cheaper, for people
        (no shadows, reflections or multisampling), never for perception. A role (``head``)
        is ``robot``'s camera (by default the first robot's that has one)."""
        cid = self._camera_id(camera, robot)
        spec_w, spec_h, spec_depth = self._camera_format(camera)
        width, height = width or spec_w, height or spec_h
        depth = spec_depth if depth is None else depth
        rgb, depth_img = self._renderer(width, height, preview).render(self.data, cid, depth)
        return CameraImage(camera=camera, time=self.time, rgb=rgb, depth=depth_img,
                           intrinsics=Intrinsics.from_fovy(width, height,
                                                           float(self.model.cam_fovy[cid])))

    def prepare_camera(self, camera: str) -> None:
        """Make the camera's render context now (its textures and buffers: tens of ms under a
        software rasteriser), so that its first image costs no more than the next."""
        self._camera_id(camera)
        width, height, _ = self._camera_format(camera)
        self._renderer(width, height)

    def _camera_format(self, camera: str) -> tuple[int, int, bool]:
        """A robot camera's image size and depth, from its spec; a scene camera's default."""
        spec = next((h.spec.cameras[camera] for h in self.robots.values()
                     if camera in h.spec.cameras), None)
        return (spec.width, spec.height, spec.depth) if spec else (640, 480, False)

    def _renderer(self, width: int, height: int, preview: bool = False) -> OffscreenRenderer:
        key = (width, height, preview)
        if key not in self._renderers:
            vis = self.model.vis.global_
            if width > vis.offwidth or height > vis.offheight:
                raise FlexbtError(f"image {width}x{height} is larger than the scene's offscreen "
                                  f"buffer {vis.offwidth}x{vis.offheight}")
            self._renderers[key] = OffscreenRenderer(self.model, width, height, preview=preview)
        return self._renderers[key]

    def close(self) -> None:
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()
