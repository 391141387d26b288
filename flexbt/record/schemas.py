"""JSON schemas of the recorded channels.

Where a Foxglove well-known schema fits, its exact name and fields are used so that Foxglove shows
the channel without setup; flexbt's own messages are named ``flexbt.*``.
"""

from __future__ import annotations

import json
from typing import Any

_NUM = {"type": "number"}
_STR = {"type": "string"}
_INT = {"type": "integer"}
_TIME = {"type": "object", "properties": {"sec": _INT, "nsec": _INT}}
_VEC3 = {"type": "object", "properties": {"x": _NUM, "y": _NUM, "z": _NUM}}
_QUAT = {"type": "object", "properties": {"x": _NUM, "y": _NUM, "z": _NUM, "w": _NUM}}
_POSE = {"type": "object", "properties": {"position": _VEC3, "orientation": _QUAT}}
_COLOR = {"type": "object", "properties": {"r": _NUM, "g": _NUM, "b": _NUM, "a": _NUM}}
_ANY_OBJECT = {"type": "object"}
_ANY_ARRAY = {"type": "array"}


def _obj(**props: Any) -> dict[str, Any]:
    return {"type": "object", "properties": props}


def _arr(items: dict[str, Any]) -> dict[str, Any]:
    return {"type": "array", "items": items}


FOXGLOVE: dict[str, dict[str, Any]] = {
    "foxglove.JointStates": _obj(timestamp=_TIME, joints=_arr(_obj(
        name=_STR, position=_NUM, velocity=_NUM, effort=_NUM))),
    "foxglove.FrameTransforms": _obj(transforms=_arr(_obj(
        timestamp=_TIME, parent_frame_id=_STR, child_frame_id=_STR, translation=_VEC3,
        rotation=_QUAT))),
    "foxglove.CompressedImage": _obj(timestamp=_TIME, frame_id=_STR,
                                     data={"type": "string", "contentEncoding": "base64"},
                                     format=_STR),
    "foxglove.LaserScan": _obj(timestamp=_TIME, frame_id=_STR, pose=_POSE, start_angle=_NUM,
                               end_angle=_NUM, ranges=_arr(_NUM), intensities=_arr(_NUM)),
    "foxglove.Log": _obj(timestamp=_TIME, level=_INT, message=_STR, name=_STR, file=_STR,
                         line=_INT),
    "foxglove.SceneUpdate": _obj(
        deletions=_arr(_obj(timestamp=_TIME, type=_INT, id=_STR)),
        entities=_arr(_obj(
            timestamp=_TIME, frame_id=_STR, id=_STR, lifetime=_TIME, frame_locked={
                "type": "boolean"},
            metadata=_ANY_ARRAY,
            cubes=_arr(_obj(pose=_POSE, size=_VEC3, color=_COLOR)),
            spheres=_arr(_obj(pose=_POSE, size=_VEC3, color=_COLOR)),
            cylinders=_arr(_obj(pose=_POSE, size=_VEC3, bottom_scale=_NUM, top_scale=_NUM,
                                color=_COLOR)),
            triangles=_arr(_obj(pose=_POSE, points=_arr(_VEC3), color=_COLOR,
                                colors=_ANY_ARRAY, indices=_ANY_ARRAY)),
            arrows=_ANY_ARRAY, models=_ANY_ARRAY,
            lines=_arr(_obj(type=_INT, pose=_POSE, thickness=_NUM,
                            scale_invariant={"type": "boolean"}, points=_arr(_VEC3),
                            color=_COLOR, colors=_ANY_ARRAY, indices=_ANY_ARRAY)),
            texts=_arr(_obj(pose=_POSE, billboard={"type": "boolean"}, font_size=_NUM,
                            scale_invariant={"type": "boolean"}, color=_COLOR, text=_STR)),
        ))),
}

FLEXBT: dict[str, dict[str, Any]] = {
    "flexbt.TreeDefinition": _obj(mission=_STR, source=_STR, command=_STR, nodes=_arr(_obj(
        id=_INT, parent=_INT, name=_STR, kind=_STR, skill=_STR, params=_ANY_OBJECT))),
    "flexbt.TreeTick": _obj(tick=_INT, time=_NUM, status=_STR, statuses=_STR,
                            active=_arr(_INT), feedback=_ANY_OBJECT),
    "flexbt.SkillEvent": _obj(tick=_INT, time=_NUM, node=_STR, skill=_STR, event=_STR,
                              reason=_STR, params=_ANY_OBJECT),
    "flexbt.WorldModel": _obj(time=_NUM, changed=_arr(_STR), forgotten=_arr(_STR),
                              objects=_ANY_ARRAY),
    "flexbt.ArmMotion": _obj(time=_NUM, robot=_STR, joints=_arr(_STR), waypoints=_ANY_ARRAY,
                             samples=_ANY_ARRAY, duration=_NUM, planner=_STR),
    "flexbt.BasePath": _obj(time=_NUM, robot=_STR, waypoints=_ANY_ARRAY),
    "flexbt.Detections": _obj(time=_NUM, camera=_STR, detections=_ANY_ARRAY,
                              render_ms=_NUM, detect_ms=_NUM),
    "flexbt.Fault": _obj(time=_NUM, fault=_STR, kind=_STR, params=_ANY_OBJECT),
    "flexbt.Command": _obj(time=_NUM, text=_STR, steps=_ANY_ARRAY),
    "flexbt.StartState": _obj(time=_NUM, spec=_INT, physics=_STR, prelude=_ANY_ARRAY),
    "flexbt.OrderDecision": _obj(time=_NUM, kind=_STR, order=_STR, seq=_INT, type=_STR,
                                 robot=_STR, priority=_INT, travel_s=_NUM, tool_s=_NUM,
                                 tool_change=_STR, cost_s=_NUM, reason=_STR, attempts=_INT),
    "flexbt.Safety": _obj(time=_NUM, robot=_STR, kind=_STR, zone=_STR, override=_NUM,
                          separation_m=_NUM, protective_m=_NUM, link_speed_mps=_NUM,
                          detail=_STR),
    "flexbt.Outcome": _obj(status=_STR, tree_status=_STR, ticks=_INT, sim_time_s=_NUM,
                           wall_time_s=_NUM, failures=_ANY_ARRAY, expectations=_ANY_ARRAY,
                           interrupted={"type": "boolean"}, error=_STR),
}

# channel topic -> schema name
CHANNELS: dict[str, str] = {
    "/flexbt/tree": "flexbt.TreeDefinition",
    "/flexbt/tick": "flexbt.TreeTick",
    "/flexbt/skill_events": "flexbt.SkillEvent",
    "/flexbt/world_model": "flexbt.WorldModel",
    "/flexbt/faults": "flexbt.Fault",
    "/flexbt/command": "flexbt.Command",
    "/flexbt/start": "flexbt.StartState",
    "/flexbt/outcome": "flexbt.Outcome",
    "/motion/arm": "flexbt.ArmMotion",
    "/motion/base": "flexbt.BasePath",
    "/perception/detections": "flexbt.Detections",
    "/joint_states": "foxglove.JointStates",
    "/tf": "foxglove.FrameTransforms",
    "/markers": "foxglove.SceneUpdate",
    "/scene": "foxglove.SceneUpdate",
    "/planning_scene": "foxglove.SceneUpdate",
    "/log": "foxglove.Log",
    "/flexbt/safety": "flexbt.Safety",
    "/safety/scan": "foxglove.LaserScan",
}
IMAGE_SCHEMA = "foxglove.CompressedImage"  # one channel per camera: /camera/<role>/compressed


def schema(name: str) -> dict[str, Any]:
    found = FOXGLOVE.get(name) or FLEXBT.get(name)
    if found is None:
        raise KeyError(name)
    return {"title": name, **found}


def json_channel(context: Any, topic: str, schema_name: str) -> Any:
    """A foxglove-sdk channel of JSON messages on ``topic`` in ``context``, with the JSON
    schema ``schema_name`` (the recording's file and the live view each have a context)."""
    import foxglove

    return foxglove.Channel(topic, message_encoding="json", context=context,
                            schema=foxglove.Schema(name=schema_name, encoding="jsonschema",
                                                   data=json.dumps(schema(schema_name)).encode()))
