import json

from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.record.recorder import Recorder, RecorderOptions
from flexbt.record.recording import Recording
from flexbt.record.schemas import CHANNELS

_json = st.recursive(
    st.none() | st.booleans() | st.integers(-2**53, 2**53) | st.text(max_size=20)
    | st.floats(allow_nan=False, allow_infinity=False),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.text(max_size=8), children, max_size=4), max_leaves=12)


@settings(max_examples=25, deadline=None)
@given(messages=st.lists(st.tuples(st.sampled_from(sorted(CHANNELS)),
                                   st.floats(0, 1e4, allow_nan=False),
                                   st.dictionaries(st.text(max_size=8), _json, max_size=4)),
                         max_size=30))
def test_what_is_written_reads_back_equal(tmp_path_factory, messages):
    path = tmp_path_factory.mktemp("prop") / "p.mcap"
    recorder = Recorder(path, command_line=["test"])
    for topic, t, data in messages:
        recorder.write(topic, data, t)
    recorder.close()  # no outcome message: exactly what was written
    rec = Recording.open(path)
    assert rec.complete
    got = sorted((e.topic, e.time, json.dumps(e.data, sort_keys=True)) for e in rec.entries)
    want = sorted((topic, round(t * 1e9) / 1e9, json.dumps(json.loads(json.dumps(data)),
                                                           sort_keys=True))
                  for topic, t, data in messages)
    assert got == want


def test_options_are_checked():
    import pytest

    with pytest.raises(ValueError, match="flush_interval"):
        RecorderOptions(flush_interval=0)


def test_a_run_records_tree_ticks_joints_frames_and_metadata(recorded):
    path, result = recorded
    rec = Recording.open(path)
    assert rec.complete and rec.problem == ""
    assert len(rec.ticks) == result.ticks
    assert rec.info["seed"] == "2" and rec.info["mission"] == "short"
    assert {"robot_hash", "scene_hash", "version", "command_line"} <= set(rec.info)
    assert any(name.startswith("robot model") for name in rec.attachments)
    assert rec.schemas["/joint_states"] == "foxglove.JointStates"
    assert rec.schemas["/tf"] == "foxglove.FrameTransforms"
    assert rec.schemas["/camera/head/compressed"] == "foxglove.CompressedImage"
    assert rec.schemas["/log"] == "foxglove.Log"
    assert rec.schemas["/markers"] == "foxglove.SceneUpdate"
    tree = rec.tree
    assert [n["name"] for n in tree["nodes"]] == ["sequence", "navigate", "perceive"]
    assert "perceive" in tree["source"]
    last = rec.ticks[-1]
    assert last["statuses"] == "SSS" and last["status"] == "SUCCESS"
    joints = rec.topic("/joint_states")[-1].data["joints"]
    assert any(j["name"].endswith("joint1") for j in joints)
    detections = rec.first("/perception/detections")
    assert detections is not None and any(d["name"] == "red_cup"
                                          for d in detections["detections"])
    events = [(e.data["node"], e.data["event"]) for e in rec.topic("/flexbt/skill_events")]
    assert events == [("navigate", "start"), ("navigate", "success"), ("perceive", "start"),
                      ("perceive", "success")]
    assert rec.outcome["status"] == "success"


def test_each_tick_records_the_statuses_and_feedback_of_that_tick(tmp_path, short_mission):
    from flexbt.record.recorder import STATUS_LETTER
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    executive = Executive(load_mission(short_mission))
    recorder = Recorder(tmp_path / "t.mcap", command_line=["test"])
    recorder.start(executive)
    seen = []  # what the nodes held after each tick, read as the recorder's observer is
    executive.observers.append(lambda ex: seen.append((
        "".join(STATUS_LETTER[n.status.name] for n in recorder._nodes),
        {str(i): n.feedback_message for i, n in enumerate(recorder._nodes)
         if n.feedback_message and n.status.name != "INVALID"})))
    recorder.finish(executive.run())
    ticks = Recording.open(tmp_path / "t.mcap").ticks
    assert [(t["statuses"], t["feedback"]) for t in ticks] == seen
    assert len({json.dumps(t["feedback"]) for t in ticks}) > 3  # the feedback did change


def test_every_kind_of_event_has_a_handler():
    # a new event type without a place in the recording is caught here, not lost at run time
    import inspect

    from flexbt import events
    from flexbt.record.recorder import Recorder

    kinds = {c for _, c in inspect.getmembers(events, inspect.isclass)
             if issubclass(c, events.Event) and c is not events.Event}
    assert kinds and kinds == set(Recorder.HANDLERS)


def test_the_scene_and_the_robot_are_in_the_recording_as_geometry(tmp_path):
    # one SceneUpdate of the fixtures, objects and links; every frame it uses is posed in /tf
    from flexbt.record.recorder import Recorder
    from flexbt.record.recording import Recording
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    path = tmp_path / "m.tree"
    path.write_text("mission: {time_limit: 20}\ntree:\n  move_arm: {pose: ready}\n")
    executive = Executive(load_mission(path))
    recorder = Recorder(tmp_path / "r.mcap")
    recorder.start(executive)
    recorder.finish(executive.run())
    rec = Recording.open(tmp_path / "r.mcap")
    entities = {e["id"]: e for e in rec.first("/scene")["entities"]}
    assert entities["scene/fixtures"]["frame_id"] == "world"
    assert len(entities["scene/fixtures"]["cubes"]) > 10          # tables, stations, bins
    assert entities["truth/red_cup"]["cylinders"]                   # an object, in its frame
    links = [e for e in entities if e.startswith("links/flexmm/")]
    assert len(links) >= 8 and all(entities[e]["frame_locked"] for e in links)
    posed = {f["child_frame_id"] for m in rec.topic("/tf") for f in m.data["transforms"]}
    assert {e["frame_id"] for e in entities.values()} - {"world"} <= posed


def test_people_and_the_safety_layer_are_recorded(tmp_path):
    # people move in /tf like objects; the monitor's zones, stops and scans on their channels
    from flexbt.record.recorder import Recorder
    from flexbt.record.recording import Recording
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    path = tmp_path / "m.tree"
    path.write_text("mission: {time_limit: 30}\n"
                    "people: [{name: ann, path: [[0.45, 3.0], {at: [0.45, 0.8], dwell: 2},"
                    " [0.45, 3.0]]}]\n"
                    "tree:\n  sequence:\n    - move_arm: {pose: look}\n"
                    "    - move_arm: {pose: ready}\n")
    executive = Executive(load_mission(path))
    recorder = Recorder(tmp_path / "r.mcap")
    recorder.start(executive)
    recorder.finish(executive.run())
    rec = Recording.open(tmp_path / "r.mcap")
    zones = [m.data["zone"] for m in rec.topic("/flexbt/safety") if m.data["kind"] == "zone"]
    assert "stop" in zones and zones[-1] in ("full", "scaled", "clear")  # moving again
    scan = rec.first("/safety/scan")
    assert len(scan["ranges"]) == 360 and scan["start_angle"] < 0 < scan["end_angle"]
    entities = {e["id"] for e in rec.first("/scene")["entities"]}
    assert any("person/ann" in e for e in entities)
    from flexbt.record.replay import summary

    safety = summary(rec)["safety"]
    assert safety["stops"] >= 1 and safety["violations"] == [] and safety["min_separation_m"] < 2


def test_the_world_model_channel_says_what_a_look_forgot(tmp_path):
    from types import SimpleNamespace

    from flexbt.events import LookEvent
    from flexbt.perception.world_model import WorldModel

    recorder = Recorder(tmp_path / "w.mcap", command_line=["test"])
    recorder._executive = SimpleNamespace(world=SimpleNamespace(time=2.0))
    wm = WorldModel()
    wm.forgotten = ["red_cup"]
    look = SimpleNamespace(camera="head", detections=[], render_ms=1.0, detect_ms=1.0,
                           image=SimpleNamespace(time=2.0))
    recorder.options = RecorderOptions(images=False)
    recorder.on_event(LookEvent(look, [], wm))
    recorder.close()
    message = Recording.open(tmp_path / "w.mcap").first("/flexbt/world_model")
    assert message["forgotten"] == ["red_cup"] and message["objects"] == []


def test_each_tick_is_written_as_the_simulation_stood_at_it(tmp_path, short_mission):
    """The writer thread formats a tick after the simulation has gone on: what it writes is the
    copy taken at the tick (joint positions and the state's hash), not the arrays later."""
    import zlib

    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    executive = Executive(load_mission(short_mission))
    recorder = Recorder(tmp_path / "t.mcap", command_line=["test"])
    recorder.start(executive)
    truth = []
    arm = executive.world.robot.arm_qadr
    executive.observers.append(lambda e: truth.append((
        zlib.crc32(e.world.data.qpos.tobytes() + e.world.data.qvel.tobytes()),
        e.world.data.qpos[arm].round(6).tolist())))
    recorder.finish(executive.run())
    rec = Recording.open(tmp_path / "t.mcap")
    assert [t["state_hash"] for t in rec.ticks] == [h for h, _ in truth]
    joints = [e.data for e in rec.entries if e.topic == "/joint_states"]
    names = [j["name"] for j in joints[0]["joints"]]
    arm_names = [executive.world.model.joint(j).name for j in range(executive.world.model.njnt)
                 if executive.world.model.jnt_qposadr[j] in set(arm.tolist())]
    got = [[j["position"] for j in msg["joints"] if j["name"] in arm_names] for msg in joints]
    assert len(got) == len(truth) and set(arm_names) <= set(names)
    assert all(abs(a - b) < 2e-6 for g, (_, q) in zip(got, truth, strict=True)
               for a, b in zip(g, q, strict=True))
