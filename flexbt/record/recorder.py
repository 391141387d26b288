"""Recorder: an executive observer that writes every tick of a run to an MCAP file.

JSON messages in zstd chunks. The open chunk is flushed to disk about every ``flush_interval`` s of
wall time, so a killed run loses at most that much; ``finish`` closes the file properly (the CLI
calls it on success, failure, exceptions, SIGINT and SIGTERM).

The simulation's thread copies what a tick or an event holds and hands it to a ``WriterThread``,
which formats and writes it, in order, while the simulation steps (MuJoCo releases the GIL).
"""

from __future__ import annotations

import base64
import hashlib
import json
import math
import sys
import time
import zlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, ClassVar

import mujoco
import numpy as np
import py_trees

from flexbt import __version__
from flexbt.errors import InvalidValueError
from flexbt.events import (
    ArmMotionEvent,
    BasePathEvent,
    Event,
    FaultEvent,
    LogEvent,
    LookEvent,
    SafetyEvent,
    SkillEvent,
    WorldModelEvent,
)
from flexbt.record import versions
from flexbt.record.data_snapshot import DataSnapshot
from flexbt.record.live import LiveStream
from flexbt.record.mcap_file import McapFile, NoFile
from flexbt.record.robot_transforms import RobotTransforms, reader
from flexbt.record.scene_geometry import planning_scene_update, scene_update
from flexbt.record.schemas import CHANNELS, IMAGE_SCHEMA
from flexbt.record.writer_thread import WriterThread

_JSON = json.JSONEncoder(separators=(",", ":"), check_circular=False)
_TICK = ('{"tick":%d,"time":%r,"status":"%s","statuses":"%s","active":[%s],"feedback":%s,'
         '"state_hash":%d}')
START_STATE = mujoco.mjtState.mjSTATE_INTEGRATION  # all that the next step depends on
LINK_EVERY = 5  # ticks between the robot links' transforms (10 Hz: Foxglove interpolates)
LIVE_REFRESH_S = 1.0  # s of wall time between live frames of everything (late clients)
STATUS_LETTER = {"SUCCESS": "S", "FAILURE": "F", "RUNNING": "R", "INVALID": "-"}
_LETTER = {py_trees.common.Status[name]: letter for name, letter in STATUS_LETTER.items()}
_RUNNING, _INVALID = py_trees.common.Status.RUNNING, py_trees.common.Status.INVALID
PROFILE = "flexbt"


@dataclass(frozen=True)
class RecorderOptions:
    """How a run is recorded: flush interval, images and their quality, chunk size."""

    flush_interval: float = 1.0   # s of wall time between flushes (bounds the loss on a kill)
    images: bool = True           # camera images at each perceive (JPEG)
    jpeg_quality: int = 80
    chunk_size: int = 4 * 1024 * 1024

    def __post_init__(self) -> None:
        if self.flush_interval <= 0:
            raise InvalidValueError(f"flush_interval must be > 0 s, got {self.flush_interval}")
        if not 1 <= self.jpeg_quality <= 100:
            raise InvalidValueError(f"jpeg_quality must be in 1..100, got {self.jpeg_quality}")


def world_state(world: Any) -> bytes:
    """The world's full physics state (MuJoCo's integration state: time, positions,
    velocities, controls, applied forces, warm start), as bytes."""
    state = np.empty(mujoco.mj_stateSize(world.model, START_STATE))
    mujoco.mj_getState(world.model, world.data, state, START_STATE)
    return state.tobytes()


def default_path(mission: str, folder: str | Path = "recordings") -> Path:
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S-%f")
    return Path(folder) / f"{mission}-{stamp}.mcap"


def stamp(t: float) -> dict[str, int]:
    ns = round(t * 1e9)
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def _image_topic(camera: str) -> str:
    return f"/camera/{camera}/compressed"


def robot_topics(cameras: Iterable[str], images: bool = True) -> list[tuple[str, str]]:
    """The channels a robot's recording opens at its start, each with its schema name: every
    channel, and each camera's where images are recorded."""
    topics = list(CHANNELS.items())
    if images:
        topics += [(_image_topic(camera), IMAGE_SCHEMA) for camera in cameras]
    return topics


def _vec(p: Any, digits: int = 5) -> dict[str, float]:
    x, y, z = np.round(np.asarray(p, float)[:3], digits).tolist()
    return {"x": x, "y": y, "z": z}


def file_hash(*paths: Path) -> str:
    h = hashlib.sha256()
    for p in paths:
        if p is not None and Path(p).is_file():
            h.update(Path(p).read_bytes())
    return h.hexdigest()[:16]


def tree_nodes(root: py_trees.behaviour.Behaviour) -> list[py_trees.behaviour.Behaviour]:
    """Pre-order: a node's id is its index here (stable for one tree definition)."""
    out: list[py_trees.behaviour.Behaviour] = []

    def walk(node: py_trees.behaviour.Behaviour) -> None:
        out.append(node)
        for child in node.children:
            walk(child)

    walk(root)
    return out


def describe_nodes(root: py_trees.behaviour.Behaviour) -> list[dict[str, Any]]:
    nodes = tree_nodes(root)
    index = {id(n): i for i, n in enumerate(nodes)}
    return [{"id": i, "parent": index.get(id(n.parent), -1) if n.parent else -1,
             "name": n.name, "kind": type(n).__name__, "skill": getattr(n, "NAME", ""),
             "params": _plain(getattr(n, "params", {}))} for i, n in enumerate(nodes)]


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


class Recorder:
    """``start(executive)``, then every tick is written; ``finish(result)`` closes the file."""

    def __init__(self, path: str | Path | None, options: RecorderOptions | None = None,
                 command_line: list[str] | None = None, live: LiveStream | None = None, *,
                 writer: WriterThread | None = None) -> None:
        """``path``: the MCAP file (None: none, only the ``live`` stream); ``writer``: the
        thread that writes it (a fleet's robots share the file's)."""
        self.path = None if path is None else Path(path)
        self.options = options or RecorderOptions()
        self.command_line = list(sys.argv if command_line is None else command_line)
        self.live = live
        self._file: NoFile = NoFile()
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = McapFile(self.path, PROFILE, self.options.chunk_size)
        self._channels: dict[str, Any] = {}
        self._last_flush = time.perf_counter()
        self._executive: Any = None
        self._nodes: list[py_trees.behaviour.Behaviour] = []
        self._world_time = 0.0
        self._statuses: list[Any] = []  # the nodes' last statuses and feedback, and from them:
        self._messages: list[str] = []
        self._letters = self._active = ""
        self._feedback: dict[str, str] | None = None
        self._feedback_json = "{}"
        self._live_letters = ""  # the statuses last streamed, and when the next tick is due
        self._live_due = self._live_refresh = 0.0
        self.finished = False
        self.messages = 0
        self.busy_s = 0.0        # the simulation thread's time in the per-tick and event work
        self._writer = writer or WriterThread()
        self.tick = 0
        self.namespace = ""      # a fleet robot's topics: /r1/joint_states, ...
        self._owner = True       # the file is this recorder's (a fleet's robots share one)

    def share(self, namespace: str) -> Recorder:
        """A recorder writing into this one's file under ``namespace`` (a fleet's robot): its
        own channels, the file still this one's to finish."""
        part = Recorder(None, self.options, self.command_line, self.live, writer=self._writer)
        part._file, part._channels = self._file, self._channels
        part._owner, part.namespace = False, namespace
        return part

    @property
    def writer_s(self) -> float:
        """The writer thread's time in formatting and writing (beside the simulation's)."""
        return self._writer.busy_s

    # --- channels: made on the simulation's thread, written on the writer's ----------------------
    def _channel(self, topic: str, schema_name: str | None = None) -> Any:
        """The file's channel for ``topic`` and the live stream's, made where they are not yet,
        on the simulation's thread (made on the writer's, the SDK's server refused a live
        client's subscription to one, as to an unknown channel, in 4 of 11 runs)."""
        key = self.namespace + topic
        channel = self._channels.get(key)
        if channel is None:
            schema_name = schema_name or CHANNELS[topic]
            channel = self._channels[key] = self._file.channel(key, schema_name)
            if self.live is not None:
                self.live.channel(key, schema_name)
        return channel

    def write(self, topic: str, message: dict[str, Any], t: float | None = None,
              schema_name: str | None = None) -> None:
        """``message`` on ``topic`` at ``t`` (the last tick's time if None): encoded now (it may
        change after), written by the writer's thread."""
        t = self._world_time if t is None else t
        self._writer.put(self._log, self._channel(topic, schema_name), topic, schema_name,
                         _JSON.encode(message).encode(), round(t * 1e9), True)

    def _log(self, channel: Any, topic: str, schema_name: str | None, data: bytes, ns: int,
             live: bool) -> None:
        channel.log(data, log_time=ns)
        if live and self.live is not None:
            self.live.log(self.namespace + topic, schema_name or CHANNELS[topic], data, ns)
        self.messages += 1

    def _open_channels(self, cameras: list[str]) -> None:
        """Every channel, even one that stays empty, and each camera's (a live client
        subscribes to them before the first image)."""
        for topic, schema_name in robot_topics(cameras, self.options.images):
            self._channel(topic, schema_name)

    # --- lifecycle -------------------------------------------------------------------------------
    def start(self, executive: Any, command: str = "", steps: list[dict[str, Any]] | None = None,
              prelude: list[dict[str, Any]] | None = None) -> None:
        """Begin with the run's description and the world's full state (and, in a live session,
        the commands that led to it: ``prelude``)."""
        self._executive = executive
        world, mission = executive.world, executive.mission
        self._world_time = world.time
        robot = world.robot
        if self._owner:
            self._metadata(executive)
            for label, path in (("robot model", robot.spec.model_path),
                                ("robot config", robot.spec.config_path),
                                ("scene config", world.scene.config_path)):
                self._attach(label, Path(path))
        self._nodes = tree_nodes(executive.tree.root)
        self.write("/flexbt/tree", {"mission": mission.name, "source": mission.text,
                                    "command": command, "nodes": describe_nodes(
                                        executive.tree.root)})
        if command:
            self.write("/flexbt/command", {"time": world.time, "text": command,
                                           "steps": steps or []})
        if self._owner:
            self.write("/flexbt/start", {"time": world.time, "spec": int(START_STATE),
                                         "physics": base64.b64encode(world_state(world)).decode(),
                                         "prelude": prelude or []})
        self._joints = [j for j in range(world.model.njnt)
                        if world.model.joint(j).name.startswith(robot.prefix)
                        and int(world.model.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE),
                                                              int(mujoco.mjtJoint.mjJNT_SLIDE))]
        self._joint_names = [world.model.joint(j).name for j in self._joints]
        self._joint_fmt = ('{"timestamp":{"sec":%d,"nsec":%d},"joints":[' + ",".join(
            '{"name":' + json.dumps(n) + ',"position":%.6f,"velocity":%.5f}'
            for n in self._joint_names) + "]}")
        self._qadr = np.array([world.model.jnt_qposadr[j] for j in self._joints], int)
        self._dadr = np.array([world.model.jnt_dofadr[j] for j in self._joints], int)
        # the writer reads a copy of the arrays (taken each tick), through views made once
        self._snapshot = snap = DataSnapshot(world.data)
        self._qpos, self._qvel = reader(snap.qpos, self._qadr), reader(snap.qvel, self._dadr)
        self._joint_values = np.empty(2 * len(self._qadr))
        self._transforms = RobotTransforms(world, robot, snap)
        self._last, self._live_last = self._transforms.fresh(), self._transforms.fresh()
        ns = round(world.time * 1e9)
        sec, nsec = divmod(ns, 1_000_000_000)
        self.write("/scene", scene_update(world.model, world.data, robot.prefix,
                                          {"sec": sec, "nsec": nsec}))
        world.events.subscribe(self.on_event)
        executive.observers.append(self.observe)
        self._open_channels(list(robot.spec.cameras))
        self._tick_channels = [self._channels[self.namespace + t]
                               for t in ("/flexbt/tick", "/joint_states", "/tf")]
        self.log(f"mission '{mission.name}' started (robot {robot.spec.name}, scene "
                 f"{world.scene.name}, seed {world.seed})")
        self._flush()

    def _metadata(self, executive: Any) -> None:
        world, mission = executive.world, executive.mission
        spec = world.robot.spec
        self._file.metadata("flexbt", {
            "version": __version__, "mission": mission.name, "mission_path": str(mission.source),
            "mission_hash": hashlib.sha256(mission.text.encode()).hexdigest()[:16],
            "robot": spec.name, "robot_hash": file_hash(spec.model_path, spec.config_path,
                                                        spec.motion_config),
            "scene": world.scene.name, "scene_hash": file_hash(world.scene.config_path,
                                                               world.scene.model_path),
            "seed": str(world.seed), "rate_hz": f"{executive.rate:g}",
            "realtime": str(executive.realtime).lower(),
            "timestep": f"{world.timestep:g}", "time_limit_s": f"{mission.time_limit:g}",
            "command_line": json.dumps(self.command_line),
            "started": datetime.now(UTC).isoformat(timespec="seconds"),
            "versions": json.dumps(versions.installed()),
        })

    def _attach(self, label: str, path: Path) -> None:
        if path.is_file():
            media = "application/xml" if path.suffix in (".xml", ".urdf") else "application/yaml"
            self._file.attach(f"{label}: {path.name}", media, path.read_bytes())

    def observe(self, executive: Any) -> None:
        """Per tick: statuses, active path, feedback; joint states; frames. Here the statuses
        and a copy of the simulation's arrays; the writer's thread formats and writes them."""
        began = time.perf_counter()
        t = self._world_time = executive.world.time
        self.tick = executive.ticks
        self._statuses_of(self._nodes)
        self._writer.put(self._write_tick, self.tick, t, executive.tree.root.status.name,
                         self._letters, self._active, self._feedback_json,
                         self._snapshot.capture())
        if began - self._last_flush >= self.options.flush_interval:
            self._flush()
        self.busy_s += time.perf_counter() - began

    def _write_tick(self, tick: int, t: float, status: str, letters: str, active: str,
                    feedback: str, arrays: np.ndarray) -> None:
        """One tick's messages (on the writer's thread), from ``arrays``: its copy of the
        simulation's."""
        self._snapshot.load(arrays)
        snap, (tick_ch, joints_ch, tf_ch) = self._snapshot, self._tick_channels
        state_hash = zlib.crc32(snap.qpos.tobytes() + snap.qvel.tobytes())
        ns = round(t * 1e9)
        stream = self.live
        live = stream is not None and self._live_tick(letters, stream.period)
        if live and stream.subscribed:
            stream.resend()
        # the per-tick streams are formatted from templates: json.dumps costs 3x more
        self._log(tick_ch, "/flexbt/tick", None, (_TICK % (
            tick, round(float(t), 6), status, letters, active, feedback,
            state_hash)).encode(), ns, live)
        sec, nsec = divmod(ns, 1_000_000_000)
        joint_values = self._joint_values
        joint_values[0::2] = self._qpos()
        joint_values[1::2] = self._qvel()
        # Python floats: %-formatting numpy's costs twice as much
        self._log(joints_ch, "/joint_states", None, (self._joint_fmt % (
            sec, nsec, *joint_values.tolist())).encode(), ns, live)
        links = tick % LINK_EVERY == 0
        self._log(tf_ch, "/tf", None, self._transforms.text(sec, nsec, self._last, links).encode(),
                  ns, False)
        if live:  # what moved since the last streamed tick
            stream.log(self.namespace + "/tf", CHANNELS["/tf"],
                       self._transforms.text(sec, nsec, self._live_last, True).encode(), ns)

    def _statuses_of(self, nodes: list[py_trees.behaviour.Behaviour]) -> None:
        """The tick's status letters, active nodes and feedback, rebuilt only where a node's
        status or message changed (most ticks change neither)."""
        statuses = [node.status for node in nodes]
        messages = [node.feedback_message for node in nodes]
        if statuses == self._statuses and messages == self._messages:
            return
        if statuses != self._statuses:
            self._letters = "".join([_LETTER[s] for s in statuses])
            self._active = ",".join([str(i) for i, s in enumerate(statuses) if s is _RUNNING])
        self._statuses, self._messages = statuses, messages
        feedback = {str(i): m for i, (m, s) in enumerate(zip(messages, statuses, strict=True))
                    if m and s is not _INVALID}
        if feedback != self._feedback:
            self._feedback, self._feedback_json = feedback, _JSON.encode(feedback)

    def _live_tick(self, letters: str, period: float) -> bool:
        """Is this tick streamed? Each whose statuses changed, the others at the stream's rate
        of wall time (a screen's: the recording keeps them all); and every ``LIVE_REFRESH_S``
        every frame again, for a client that connected late."""
        now = time.perf_counter()
        if letters == self._live_letters and now < self._live_due:
            return False
        self._live_letters, self._live_due = letters, now + period
        if now >= self._live_refresh:
            self._live_last = self._transforms.fresh()
            self._live_refresh = now + LIVE_REFRESH_S
        return True

    # --- events ----------------------------------------------------------------------------------
    def on_event(self, event: Event) -> None:
        """An event of the run, written by its type's handler (``HANDLERS``)."""
        began = time.perf_counter()
        for kind in type(event).__mro__:  # a subclass is written as its recorded base
            handler = self.HANDLERS.get(kind)
            if handler is not None:
                handler(self, event)
                break
        self.busy_s += time.perf_counter() - began

    def _on_skill(self, e: SkillEvent) -> None:
        node, skill, event, reason, params = e.node, e.skill, e.event, e.reason, e.params
        t = self._world_time = self._executive.world.time
        self.write("/flexbt/skill_events", {"tick": self._executive.ticks, "time": round(t, 6),
                                            "node": node, "skill": skill, "event": event,
                                            "reason": reason if event == "failure" else "",
                                            "params": _plain(params)})
        if event == "failure":
            self.log(f"{node} failed: {reason}", level="warning", name=node)

    def _on_safety(self, e: SafetyEvent) -> None:
        t = e.time
        sep = e.separation_m if math.isfinite(e.separation_m) else -1.0
        self.write("/flexbt/safety", {"time": round(t, 6), "robot": e.robot, "kind": e.kind,
                                      "zone": e.zone, "override": round(e.override, 4),
                                      "separation_m": round(sep, 4),
                                      "protective_m": round(e.protective_m, 4),
                                      "link_speed_mps": round(e.link_speed_mps, 4),
                                      "detail": e.detail}, t)
        if e.kind in ("zone", "violation"):
            self.log(f"safety: {e.robot} {e.kind} {e.zone or e.detail}",
                     level="warning" if e.kind == "violation" else "info", name="safety")
        if e.scan is not None:
            x, y, yaw, first, last, ranges = e.scan
            self.write("/safety/scan", {
                "timestamp": stamp(t), "frame_id": "world",
                "pose": {"position": {"x": x, "y": y, "z": 0.2},
                         "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2),
                                         "w": math.cos(yaw / 2)}},
                "start_angle": first, "end_angle": last,
                "ranges": np.round(ranges, 3).tolist(), "intensities": []}, t)

    def _on_log(self, e: LogEvent) -> None:
        self.log(e.text, e.level)

    def log(self, text: str, level: str = "info", name: str = "flexbt") -> None:
        levels = {"debug": 1, "info": 2, "warning": 3, "error": 4, "fatal": 5}
        t = self._executive.world.time if self._executive else self._world_time
        self.write("/log", {"timestamp": stamp(t), "level": levels.get(level, 2),
                            "message": text, "name": name, "file": "", "line": 0}, t)

    def _on_fault(self, e: FaultEvent) -> None:
        fault, kind, params = e.fault, e.kind, e.params
        t = self._executive.world.time
        self.write("/flexbt/faults", {"time": round(t, 6), "fault": fault, "kind": kind,
                                      "params": _plain(params)}, t)
        self.log(f"fault injected: {fault}", level="warning", name="faults")

    def _on_arm_motion(self, e: ArmMotionEvent) -> None:
        motion, robot, model, state = e.motion, e.robot, e.model, e.state
        t = self._executive.world.time
        traj = motion.trajectory
        times = [*np.arange(0.0, traj.duration, 0.05).tolist(), traj.duration]
        q = np.round(traj.sample_many(np.array(times))[0], 5).tolist()
        samples = [[round(s, 3), row] for s, row in zip(times, q, strict=True)]
        waypoints = [] if motion.plan is None else [
            [round(float(v), 5) for v in w] for w in motion.plan.waypoints]
        self.write("/motion/arm", {"time": round(t, 6), "robot": robot,
                                   "joints": list(self._executive.world.robot.spec.arm.joints),
                                   "waypoints": waypoints, "samples": samples,
                                   "duration": traj.duration,
                                   "planner": getattr(motion.plan, "planner", "cartesian")}, t)
        points = []
        for _, q_arm in samples[:: max(1, len(samples) // 50)]:
            q = model.configuration(np.array(q_arm), state.base_pose, state.q_head,
                                    state.gripper_width)
            points.append(_vec(model.frame_pose(q, model.spec.tcp).translation, 4))
        self._line(f"{robot}/arm_path", points, (0.1, 0.6, 1.0), t)
        # what the planner believed: a replay shows the perceived objects it kept clear of
        self.write("/planning_scene", planning_scene_update(f"{robot}/planning_scene", e.scene,
                                                            stamp(t)), t)

    def _on_base_path(self, e: BasePathEvent) -> None:
        plan, robot = e.plan, e.robot
        t = self._executive.world.time
        waypoints = [[round(float(v), 4) for v in w] for w in plan.waypoints]
        self.write("/motion/base", {"time": round(t, 6), "robot": robot,
                                    "waypoints": waypoints}, t)
        self._line(f"{robot}/base_path", [{"x": w[0], "y": w[1], "z": 0.01} for w in waypoints],
                   (1.0, 0.6, 0.1), t)

    def _line(self, entity: str, points: list[dict[str, float]], rgb: tuple[float, ...],
              t: float) -> None:
        identity = {"position": {"x": 0, "y": 0, "z": 0},
                    "orientation": {"x": 0, "y": 0, "z": 0, "w": 1}}
        colour = {"r": rgb[0], "g": rgb[1], "b": rgb[2], "a": 1.0}
        self.write("/markers", {"deletions": [], "entities": [{
            "timestamp": stamp(t), "frame_id": "world", "id": entity, "lifetime": stamp(0.0),
            "frame_locked": False, "metadata": [], "cubes": [], "texts": [],
            "lines": [{"type": 0, "pose": identity, "thickness": 0.01, "scale_invariant": False,
                       "points": points, "color": colour, "colors": [], "indices": []}]}]}, t)

    def _on_look(self, e: LookEvent) -> None:
        look = e.look
        t = self._executive.world.time
        if self.options.images:  # encoded on the writer's thread (a render's image is its own)
            self._writer.put(self._write_image, look.camera, look.image.rgb, t,
                             self._channel(_image_topic(look.camera), IMAGE_SCHEMA))
        dets = [{"name": d.name, "class": d.cls, "colour": d.colour,
                 "position": [round(float(v), 4) for v in d.position],
                 "yaw": None if d.yaw is None else round(float(d.yaw), 4),
                 "size": [round(float(v), 4) for v in d.size],
                 "confidence": round(float(d.confidence), 3), "tag": d.tag, "lying": d.lying}
                for d in look.detections]
        self.write("/perception/detections", {"time": round(t, 6), "camera": look.camera,
                                              "detections": dets,
                                              "render_ms": round(look.render_ms, 2),
                                              "detect_ms": round(look.detect_ms, 2)}, t)
        self._world_model(e.world_model, e.changed, e.world_model.forgotten)

    def _write_image(self, camera: str, rgb: np.ndarray, t: float, channel: Any) -> None:
        import cv2

        ok, jpeg = cv2.imencode(".jpg", rgb[:, :, ::-1],
                                [cv2.IMWRITE_JPEG_QUALITY, self.options.jpeg_quality])
        if ok:
            self._log(channel, _image_topic(camera), IMAGE_SCHEMA, _JSON.encode({
                "timestamp": stamp(t), "frame_id": f"camera/{camera}",
                "data": base64.b64encode(jpeg.tobytes()).decode(), "format": "jpeg"}).encode(),
                round(t * 1e9), True)

    def _on_world_model(self, e: WorldModelEvent) -> None:
        self._world_model(e.world_model, e.changed, [])

    def _world_model(self, world_model: Any, changed: list[str], forgotten: list[str]) -> None:
        """The beliefs after a change: every object believed, those that changed, and those a
        look forgot (it should have shown them and did not)."""
        t = self._executive.world.time
        ts = stamp(t)
        objects = [{"name": e.name, "class": e.cls, "colour": e.colour,
                    "position": [round(float(v), 4) for v in e.position],
                    "yaw": None if e.yaw is None else round(float(e.yaw), 4),
                    "time": round(e.time, 3), "moved": e.moved, "seen": e.seen,
                    "source": e.camera, "lying": e.lying} for e in world_model.objects.values()]
        self.write("/flexbt/world_model", {"time": round(t, 6), "changed": changed,
                                           "forgotten": list(forgotten), "objects": objects}, t)
        transforms = []
        for e in world_model.objects.values():
            yaw = e.yaw or 0.0
            transforms.append({"timestamp": ts, "parent_frame_id": "world",
                               "child_frame_id": f"estimate/{e.name}",
                               "translation": _vec(e.position),
                               "rotation": {"x": 0.0, "y": 0.0, "z": round(np.sin(yaw / 2), 6),
                                            "w": round(np.cos(yaw / 2), 6)}})
        if transforms:
            self.write("/tf", {"transforms": transforms}, t)

    HANDLERS: ClassVar[dict[type, Callable[[Recorder, Any], None]]] = {
        SkillEvent: _on_skill, LogEvent: _on_log, FaultEvent: _on_fault,
        ArmMotionEvent: _on_arm_motion, BasePathEvent: _on_base_path, LookEvent: _on_look,
        WorldModelEvent: _on_world_model, SafetyEvent: _on_safety}

    # --- end -------------------------------------------------------------------------------------
    def _flush(self) -> None:
        self._writer.put(self._file.flush)
        self._last_flush = time.perf_counter()

    def close(self) -> None:
        """Everything put so far written, the file closed (``finish`` writes the outcome
        first)."""
        try:
            self._writer.close()
        finally:
            self._file.close()

    def finish(self, result: Any = None, error: str = "") -> None:
        """Write the outcome and close the file (safe to call twice)."""
        if self.finished:
            return
        self.finished = True
        if self._executive is not None:
            self._executive.world.events.unsubscribe(self.on_event)
        outcome: dict[str, Any] = {"status": "error" if error else "unknown", "error": error}
        if result is not None:
            outcome.update(result.to_json())
            outcome["error"] = error
        elif self._executive is not None:
            outcome.update(ticks=self._executive.ticks, sim_time_s=self._executive.world.time)
        self.write("/flexbt/outcome", outcome)
        ended = outcome["status"] + (f": {error}" if error else "")
        self.log(f"mission ended: {ended}", "info" if outcome["status"] == "success" else "error")
        if not self._owner:
            return
        self.close()
