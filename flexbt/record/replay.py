"""What a recording says: a summary, the state at a tick, one node's history, and where two runs
(a recording and its re-simulation, or two recordings) first differ."""

from __future__ import annotations

import base64
import bisect
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from flexbt.errors import FlexbtError
from flexbt.record import versions
from flexbt.record.recording import Recording

# How a recording that is not one mission's runs again, by the key of its metadata that says
# so: ``RERUNS["shift"]`` (an orders shift) is filled in by ``flexbt.orders.cell``, a layer up.
RERUNS: dict[str, Callable[[dict[str, str]], Any]] = {}

STATUS_NAME = {"S": "SUCCESS", "F": "FAILURE", "R": "RUNNING", "-": "INVALID"}


def status_of(rec: Recording) -> str:
    outcome = rec.outcome
    if outcome is not None:
        return str(outcome.get("status", "unknown"))
    return "incomplete"


def timeline(rec: Recording) -> list[dict[str, Any]]:
    """One row per skill execution: start, end, result and the reason of a failure."""
    rows: list[dict[str, Any]] = []
    open_rows: dict[str, dict[str, Any]] = {}
    for e in rec.topic("/flexbt/skill_events"):
        d = e.data
        if d["event"] == "start":
            row = {"node": d["node"], "skill": d["skill"], "start": d["time"], "end": None,
                   "result": "running", "reason": ""}
            rows.append(row)
            open_rows[d["node"]] = row
        elif d["node"] in open_rows:
            row = open_rows.pop(d["node"])
            row.update(end=d["time"], result=d["event"], reason=d.get("reason", ""))
    return rows


def failures(rec: Recording) -> list[dict[str, Any]]:
    out = [{"node": e.data["node"], "skill": e.data["skill"], "reason": e.data["reason"],
            "time": e.data["time"], "tick": e.data["tick"]}
           for e in rec.topic("/flexbt/skill_events") if e.data["event"] == "failure"]
    outcome = rec.outcome or {}
    for f in outcome.get("failures", []):  # the mission's own (time limit, interrupt)
        if not any(o["node"] == f["node"] and o["reason"] == f["reason"] for o in out):
            out.append({"node": f["node"], "skill": "", "reason": f["reason"],
                        "time": float(f["time"]), "tick": None})
    if outcome.get("error"):
        out.append({"node": rec.tree.get("mission", ""), "skill": "", "reason":
                    outcome["error"], "time": rec.entries[-1].time, "tick": None})
    return out


def summary(rec: Recording) -> dict[str, Any]:
    ticks = rec.ticks
    outcome = rec.outcome or {}
    return {
        "status": status_of(rec), "ticks": len(ticks),
        "duration_s": ticks[-1]["time"] - _start_time(rec) if ticks else 0.0,
        "complete": rec.complete, "problem": rec.problem,
        "mission": rec.tree["mission"], "seed": rec.info.get("seed"),
        "robot": _robot_of(rec), "scene": rec.info.get("scene"),
        "flexbt_version": rec.info.get("version"),
        "wall_time_s": outcome.get("wall_time_s"),
        "failures": failures(rec), "timeline": timeline(rec),
        "faults": [e.data for e in rec.topic("/flexbt/faults")],
        "expectations": outcome.get("expectations", []),
        "images": sum(1 for e in rec.entries if e.topic.startswith("/camera/")),
        **({"safety": s} if (s := safety_summary(rec)) else {}),
    }


def safety_summary(rec: Recording) -> dict[str, Any] | None:
    """What the safety layer did (``/flexbt/safety``): stops, time in each zone, the nearest
    separation seen, contacts and violations; None where it did not run."""
    events = [e.data for e in rec.topic("/flexbt/safety")]
    if not events:
        return None
    zones = [e for e in events if e["kind"] == "zone"]
    seen = [e["separation_m"] for e in events if e["separation_m"] >= 0]
    return {"stops": sum(1 for e in zones if e["zone"] == "stop"),
            "zones": [[round(e["time"], 2), e["zone"]] for e in zones],
            "min_separation_m": round(min(seen), 3) if seen else None,
            "contacts": sum(1 for e in events if e["kind"] == "contact"),
            "violations": [e["detail"] for e in events if e["kind"] == "violation"]}


def _robot_of(rec: Recording) -> str | None:
    """The robot's config (a fleet recording's robot: its name and config)."""
    if rec.robot_name:
        configs = json.loads(rec.info.get("robots", "{}"))
        return f"{rec.robot_name} ({configs.get(rec.robot_name, '?')})"
    return rec.info.get("robot")


def _start_time(rec: Recording) -> float:
    """Simulated time when the recording began (a shell command starts where the last one
    ended; a mission at 0)."""
    start = rec.first("/flexbt/start")
    return float(start["time"]) if start else 0.0


def tick_index(rec: Recording, tick: int | None = None, time: float | None = None) -> int:
    ticks = rec.ticks
    if not ticks:
        raise FlexbtError(f"{rec.path}: the recording holds no ticks")
    if tick is not None:
        numbers = [t["tick"] for t in ticks]
        if tick not in numbers:
            raise FlexbtError(f"--tick {tick}: the recording has ticks {numbers[0]}.."
                              f"{numbers[-1]}")
        return numbers.index(tick)
    assert time is not None
    times = [t["time"] for t in ticks]
    if time < times[0] or time > times[-1]:
        raise FlexbtError(f"--time {time:g}: the recording covers {times[0]:.2f}.."
                          f"{times[-1]:.2f} s")
    return max(0, bisect.bisect_right(times, time) - 1)


def state_at(rec: Recording, index: int) -> dict[str, Any]:
    """The tree (statuses, feedback) and the robot (joints, frames) at the ``index``-th tick."""
    tick = rec.ticks[index]
    nodes = rec.tree_at(tick["time"])["nodes"]
    statuses = tick["statuses"]
    tree = [{"id": n["id"], "parent": n["parent"], "name": n["name"], "kind": n["kind"],
             "status": STATUS_NAME[statuses[n["id"]]] if n["id"] < len(statuses) else "INVALID",
             "feedback": tick["feedback"].get(str(n["id"]), ""), "params": n.get("params", {})}
            for n in nodes]
    joints = _at(rec, "/joint_states", tick["time"])
    frames: dict[str, list[float]] = {}
    for e in rec.topic("/tf"):  # each frame's latest transform (objects: when they move)
        if e.time > tick["time"] + 1e-9:
            break
        for f in e.data["transforms"]:
            frames[f["child_frame_id"]] = [f["translation"][k] for k in "xyz"]
    return {"tick": tick["tick"], "time": tick["time"], "status": tick["status"],
            "active": [nodes[i]["name"] for i in tick["active"]], "tree": tree,
            "joints": {j["name"]: j["position"] for j in (joints or {}).get("joints", [])},
            "frames": frames}


def _at(rec: Recording, topic: str, time: float) -> dict[str, Any] | None:
    """The last message on ``topic`` at or before ``time``."""
    entries = rec.topic(topic)
    k = bisect.bisect_right([e.time for e in entries], time + 1e-9)
    return entries[k - 1].data if k else None


def node_history(rec: Recording, name: str) -> list[dict[str, Any]]:
    """Each change of one node's status or feedback, tick by tick (in each tree that has it:
    an orders shift gives a robot a tree per step)."""
    seen: set[str] = set()
    out, last = [], None
    for t in rec.ticks:
        nodes = rec.tree_at(t["time"])["nodes"]
        seen.update(n["name"] for n in nodes)
        i = next((n["id"] for n in nodes if n["name"] == name), None)
        if i is None or i >= len(t["statuses"]):
            last = None
            continue
        now = (t["statuses"][i], t["feedback"].get(str(i), ""))
        if now != last:
            out.append({"tick": t["tick"], "time": t["time"], "status": STATUS_NAME[now[0]],
                        "feedback": now[1]})
            last = now
    if not out and name not in seen:
        names = ", ".join(n["name"] for n in rec.tree["nodes"])
        raise FlexbtError(f"unknown node '{name}'; nodes are: {names}")
    return out


def changes(rec: Recording) -> list[int]:
    """Indices of ticks where any node's status changed (for stepping)."""
    ticks = rec.ticks
    return [k for k in range(1, len(ticks)) if ticks[k]["statuses"] != ticks[k - 1]["statuses"]]


# --- comparing runs ------------------------------------------------------------------------------
def first_difference(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> int | None:
    """The index of the first tick whose simulated state or statuses differ."""
    for k, (x, y) in enumerate(zip(a, b, strict=False)):
        if (x.get("state_hash") != y.get("state_hash") or x["statuses"] != y["statuses"]
                or abs(x["time"] - y["time"]) > 1e-9):
            return k
    return None if len(a) == len(b) else min(len(a), len(b))


def describe_difference(rec_a: Recording, ticks_a: list[dict[str, Any]],
                        joints_b: dict[float, dict[str, float]] | None,
                        ticks_b: list[dict[str, Any]], k: int) -> dict[str, Any]:
    if k >= len(ticks_a) or k >= len(ticks_b):
        shorter = "first" if len(ticks_a) < len(ticks_b) else "second"
        return {"tick": k + 1, "time": (ticks_a if k < len(ticks_a) else ticks_b)[k]["time"],
                "detail": f"the {shorter} run ends after {k} ticks"}
    x, y = ticks_a[k], ticks_b[k]
    nodes = rec_a.tree_at(x["time"])["nodes"]
    differing = [f"{nodes[i]['name']}: {STATUS_NAME[s]} vs {STATUS_NAME[t]}"
                 for i, (s, t) in enumerate(zip(x["statuses"], y["statuses"], strict=False))
                 if s != t and i < len(nodes)]
    detail = "; ".join(differing) if differing else "simulated state differs"
    out: dict[str, Any] = {"tick": x["tick"], "time": x["time"], "detail": detail}
    if joints_b is not None:
        ja = {j["name"]: j["position"] for j in (_at(rec_a, "/joint_states", x["time"]) or {})
              .get("joints", [])}
        jb = joints_b.get(round(y["time"], 6), {})
        diffs = {n: abs(ja[n] - jb[n]) for n in ja if n in jb}
        if diffs:
            worst = max(diffs, key=diffs.__getitem__)
            out["max_joint_difference"] = {"joint": worst, "difference": diffs[worst]}
    return out


def joints_by_time(rec: Recording) -> dict[float, dict[str, float]]:
    return {round(e.time, 6): {j["name"]: j["position"] for j in e.data["joints"]}
            for e in rec.topic("/joint_states")}


def diff(a: Recording, b: Recording) -> dict[str, Any]:
    if a.robots or b.robots:
        return _fleet_diff(a, b)
    ta, tb = a.ticks, b.ticks
    k = first_difference(ta, tb)
    out: dict[str, Any] = {"a": str(a.path), "b": str(b.path), "ticks_a": len(ta),
                           "ticks_b": len(tb), "diverged": k is not None}
    if k is not None:
        out["first_difference"] = describe_difference(a, ta, joints_by_time(b), tb, k)
    return out


def _fleet_diff(a: Recording, b: Recording) -> dict[str, Any]:
    """Two fleet recordings, robot by robot: the earliest difference of any robot."""
    if a.robots != b.robots:
        return {"a": str(a.path), "b": str(b.path), "ticks_a": 0, "ticks_b": 0,
                "diverged": True, "first_difference": {
                    "tick": 0, "time": 0.0,
                    "detail": f"robots differ: {a.robots or 'one'} vs {b.robots or 'one'}"}}
    per = {r: diff(a.for_robot(r), b.for_robot(r)) for r in a.robots}
    out: dict[str, Any] = {"a": str(a.path), "b": str(b.path),
                           "ticks_a": max(p["ticks_a"] for p in per.values()),
                           "ticks_b": max(p["ticks_b"] for p in per.values()),
                           "diverged": any(p["diverged"] for p in per.values()),
                           "robots": {r: p["diverged"] for r, p in per.items()}}
    first = [(p["first_difference"]["time"], r, p["first_difference"])
             for r, p in per.items() if p["diverged"]]
    if first:
        _, robot, what = min(first, key=lambda f: (f[0], f[1]))
        out["first_difference"] = {**what, "robot": robot}
    return out


def resimulate(rec: Recording, skills: tuple[Path, ...] = (), record: Path | None = None
               ) -> dict[str, Any]:
    """Run the recorded mission again from the state it started in (into a fresh recording)
    and compare the two tick by tick. A shell command started where the session's earlier
    commands left the world: those are replayed first, and the state they reach is checked
    against the one recorded, bit for bit, before the command runs again."""
    import tempfile

    from flexbt.record.fleet_recorder import FleetRecorder
    from flexbt.record.recorder import Recorder

    tree = rec.tree
    executive, mismatch = _executive(rec, skills)
    if mismatch:
        return {"a": str(rec.path), "b": "", "ticks_a": len(rec.ticks), "ticks_b": 0,
                "diverged": True, "ticks_compared": 0, "resim_status": "not run",
                "first_difference": {"tick": 0, "time": 0.0, "detail": mismatch},
                "versions_changed": versions.changed(rec.info.get("versions"))}
    with tempfile.TemporaryDirectory() as tmp:
        path = record or Path(tmp) / "resim.mcap"
        recorder = (FleetRecorder if rec.robots else Recorder)(
            path, command_line=["flexbt", "replay", "--resim", str(rec.path)])
        recorder.start(executive, tree.get("command", ""))
        result = None
        ticks = max(len(rec.for_robot(r).ticks) for r in rec.robots) if rec.robots \
            else len(rec.ticks)
        try:
            result = executive.run(max_ticks=ticks)
        finally:
            recorder.finish(result)
            executive.world.close()
        again = Recording.open(path)
    out = diff(rec, again)
    out["ticks_compared"] = min(out["ticks_a"], out["ticks_b"])
    out["resim_status"] = result.status
    out["versions_changed"] = versions.changed(rec.info.get("versions"))
    return out


def _executive(rec: Recording, skills: tuple[Path, ...]) -> tuple[Any, str]:
    from flexbt.trees.loader import load_mission
    from flexbt.trees.registry import SkillRegistry

    info = rec.info
    if not info:
        raise FlexbtError(f"{rec.path}: the recording has no flexbt metadata to re-simulate from")
    for key, rerun in RERUNS.items():  # a run that is not one mission's (an orders shift)
        if key in info:
            return rerun(info), ""
    if "shift" in info:
        raise FlexbtError(f"{rec.path} records an orders shift: import flexbt.orders.cell to "
                          "run it again")
    registry = SkillRegistry.default(skills)
    mission = load_mission(Path(info["mission_path"]), registry, text=rec.tree["source"])
    return _start_as_recorded(rec, mission, registry)


def executive_as_recorded(rec: Recording, skills: tuple[Path, ...] = ()) -> Any:
    """An executive for the recorded mission, in the state it started in (a FlexbtError where
    that state cannot be reached)."""
    executive, mismatch = _executive(rec, skills)
    if mismatch:
        raise FlexbtError(f"{rec.path}: {mismatch}")
    if rec.robot_name:  # one robot of a fleet recording: the fleet runs, that robot is seen
        from flexbt.trees.fleet_executive import RobotView

        return RobotView(executive, rec.robot_name)
    if getattr(executive, "robots", None):
        raise FlexbtError(f"{rec.path} records a fleet ({', '.join(executive.robots)}): choose "
                          "one with --robot NAME")
    return executive


def _start_as_recorded(rec: Recording, mission: Any, registry: Any) -> tuple[Any, str]:
    """An executive for the recorded mission in the world as it was when the recording began:
    a fresh world at the seed, or a live session's world after its earlier commands ('' : it
    is the recorded state; else why not)."""
    from flexbt.language.session import CommandSession
    from flexbt.record.recorder import world_state
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    info, start = rec.info, rec.first("/flexbt/start")
    rate = float(info["rate_hz"])
    if mission.fleet:
        from flexbt.trees.fleet_executive import FleetExecutive

        return FleetExecutive(mission, rate=rate, seed=int(info["seed"])), ""
    if start is None or (not start["prelude"] and start["time"] == 0.0):
        return Executive(mission, rate=rate, seed=int(info["seed"])), ""
    session = CommandSession(mission.robot, mission.scene, int(info["seed"]), registry, rate)
    for prior in start["prelude"]:
        earlier = load_mission(Path(info["mission_path"]), registry, text=prior["source"])
        ex = Executive(earlier, session.world, rate=rate, context=session.context)
        if prior["interrupted"]:  # halted at that tick, as Ctrl-C halts it
            ex.run(max_ticks=prior["ticks"])
            ex.tree.interrupt()
            session.world.step(ex.steps_per_tick)
        else:
            ex.run()
    recorded = base64.b64decode(start["physics"])
    if world_state(session.world) != recorded:
        session.close()
        return None, (f"the session's {len(start['prelude'])} earlier command(s) replayed do not "
                      f"bring the world to the state this command started from (an earlier "
                      f"command was halted mid-step, or the code changed)")
    return Executive(mission, session.world, rate=rate, context=session.context), ""
