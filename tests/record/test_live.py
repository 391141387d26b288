"""The live view: a real WebSocket client (subprotocol foxglove.sdk.v1) connects to `flexbt run
--live`, is told the channels with their schema names, subscribes and receives messages."""

import json
import re
import signal
import subprocess
import sys
import time

import pytest

websockets = pytest.importorskip("websockets.sync.client")


def _sigint_default() -> None:
    """In the child: SIGINT stops it, even where the tests run as a background job (those
    ignore SIGINT, and an ignored signal stays ignored across exec)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(tmp_path, seconds=4):
    mission = tmp_path / "wait.tree"
    mission.write_text("tree:\n  sequence:\n    - move_arm: {pose: ready}\n"
                       f"    - wait: {{seconds: {seconds}}}\n")
    proc = subprocess.Popen([sys.executable, "-m", "flexbt", "run", str(mission), "--no-record",
                             "--live", "0", "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=_sigint_default)
    line = proc.stderr.readline()
    found = re.search(r"ws://127\.0\.0\.1:(\d+)", line)
    assert found, line
    return proc, f"ws://127.0.0.1:{found.group(1)}"


def test_a_foxglove_client_sees_the_channels_and_their_messages(tmp_path):
    proc, url = _start(tmp_path)
    try:
        with websockets.connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
            channels, end = {}, time.monotonic() + 10
            while not {"/flexbt/tick", "/joint_states", "/tf"} <= set(channels) and \
                    time.monotonic() < end:
                message = ws.recv(timeout=5)
                if isinstance(message, str):
                    data = json.loads(message)
                    if data.get("op") == "advertise":
                        channels.update({c["topic"]: c for c in data["channels"]})
            assert channels["/joint_states"]["schemaName"] == "foxglove.JointStates"
            assert channels["/tf"]["schemaName"] == "foxglove.FrameTransforms"
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                {"id": 7, "channelId": channels["/flexbt/tick"]["id"]}]}))
            received = None
            while received is None and time.monotonic() < end + 5:
                message = ws.recv(timeout=5)
                if isinstance(message, bytes) and message[0] == 1:  # a message data frame
                    received = message
            # opcode, subscription id (uint32), log time (uint64), then the payload
            assert int.from_bytes(received[1:5], "little") == 7
            assert json.loads(received[13:])["tick"] >= 1
    finally:
        out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0 and json.loads(out)["status"] == "success"


def _subscribe(ws, channels, topic, sid):
    ws.send(json.dumps({"op": "subscribe", "subscriptions": [
        {"id": sid, "channelId": channels[topic]["id"]}]}))


def _next_message(ws, sid, end):
    """The payload of the next message data frame for subscription ``sid``."""
    while time.monotonic() < end:
        message = ws.recv(timeout=max(0.1, end - time.monotonic()))
        if isinstance(message, bytes) and message[0] == 1 and \
                int.from_bytes(message[1:5], "little") == sid:
            return json.loads(message[13:])
    return None


def test_a_client_subscribing_late_still_gets_the_scene(tmp_path):
    # a run longer than the test, interrupted at the end: on a loaded machine the client may
    # connect seconds after the server starts, and a short run would be over by then
    proc, url = _start(tmp_path, seconds=120)
    try:
        with websockets.connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
            # generous: a loaded machine (or a cold cache) can hold a tick back for seconds
            channels, end = {}, time.monotonic() + 40
            while not {"/flexbt/tick", "/scene"} <= set(channels) and time.monotonic() < end:
                message = ws.recv(timeout=max(0.1, end - time.monotonic()))
                if isinstance(message, str) and json.loads(message).get("op") == "advertise":
                    channels.update({c["topic"]: c for c in json.loads(message)["channels"]})
            _subscribe(ws, channels, "/flexbt/tick", 1)
            tick = _next_message(ws, 1, end)
            while tick is not None and tick["tick"] < 20:  # the scene was sent long ago
                tick = _next_message(ws, 1, end)
            _subscribe(ws, channels, "/scene", 2)
            scene = _next_message(ws, 2, end)
            assert scene is not None and scene["entities"]
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=60)


def test_a_client_offering_only_the_old_subprotocol_is_refused(tmp_path):
    proc, url = _start(tmp_path)
    try:
        with pytest.raises(Exception):  # noqa: B017 (the handshake's own error type)
            websockets.connect(url, subprotocols=["foxglove.websocket.v1"], open_timeout=10)
    finally:
        proc.communicate(timeout=60)


def test_bench_record_measures_the_live_stream_with_a_client(short_mission):
    import math

    from flexbt.bench.record import bench_record

    out = bench_record(short_mission, seed=2, repeats=1)
    assert {"overhead_ratio", "overhead_ratio_live", "wall_s_live"} <= set(out)
    assert math.isfinite(out["overhead_ratio_live"]) and out["wall_s_live"] > 0
    # the recorder's own time is part of the recorded run's
    assert 0 < out["recorder_s"] < out["wall_s_with"] and out["recorder_us_per_tick"] > 0
    assert 0 < out["writer_s"] < out["wall_s_with"]  # the writing, done beside the run


def test_a_fleet_run_streams_each_robot_under_its_name(tmp_path):
    mission = tmp_path / "fleet.tree"
    mission.write_text("mission: {scene: fleet_cell}\nrobots:\n"
                       "  r1: {tree: {sequence: [{move_arm: {pose: ready}},\n"
                       "                         {wait: {seconds: 3}}]}}\n"
                       "  r2: {tree: {wait: {seconds: 3}}}\n")
    proc = subprocess.Popen([sys.executable, "-m", "flexbt", "run", str(mission), "--no-record",
                             "--live", "0", "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=_sigint_default)
    found = re.search(r"ws://127\.0\.0\.1:(\d+)", proc.stderr.readline())
    assert found
    try:
        with websockets.connect(f"ws://127.0.0.1:{found.group(1)}",
                                subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
            channels, end = set(), time.monotonic() + 10
            wanted = {"/r1/joint_states", "/r2/flexbt/tick", "/r1/tf", "/flexbt/tree"}
            while not wanted <= channels and time.monotonic() < end:
                message = ws.recv(timeout=5)
                if isinstance(message, str) and json.loads(message).get("op") == "advertise":
                    channels |= {c["topic"] for c in json.loads(message)["channels"]}
            assert wanted <= channels and "/joint_states" not in channels
    finally:
        out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0 and json.loads(out)["status"] == "success"


class _Stream:
    """What the recorder hands a live stream, kept (a stream whose rate never comes due)."""

    period = 1e9
    subscribed = ()

    def __init__(self) -> None:
        self.messages: list[tuple[str, bytes]] = []

    def channel(self, topic, schema_name):
        return topic

    def log(self, topic, schema_name, data, ns):
        self.messages.append((topic, data))


def test_the_stream_keeps_every_change_of_status_and_thins_the_rest(tmp_path):
    from flexbt.record.recorder import Recorder
    from flexbt.record.recording import Recording
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    mission = tmp_path / "m.tree"
    mission.write_text("tree:\n  sequence:\n    - move_arm: {pose: ready}\n"
                       "    - wait: {seconds: 1}\n    - move_arm: {pose: stow}\n")
    executive, stream = Executive(load_mission(mission)), _Stream()
    recorder = Recorder(tmp_path / "m.mcap", command_line=["test"], live=stream)
    recorder.start(executive)
    recorder.finish(executive.run())
    ticks = Recording.open(tmp_path / "m.mcap").ticks
    streamed = [json.loads(d) for t, d in stream.messages if t == "/flexbt/tick"]
    changes = [t["statuses"] for k, t in enumerate(ticks)
               if k == 0 or t["statuses"] != ticks[k - 1]["statuses"]]
    assert [t["statuses"] for t in streamed] == changes and len(streamed) < len(ticks) / 10
    frames = [json.loads(d)["transforms"] for t, d in stream.messages if t == "/tf"]
    assert len(frames) == len(streamed)
    assert any(f["child_frame_id"].startswith("links/") for f in frames[-1])  # the arm moved


def _channels_made_during(mission_text, tmp_path, fleet):
    """A run of ``mission_text`` streamed live: the topics whose channels the run made after
    the server started (made while a client may be connected)."""
    from flexbt.record.fleet_recorder import FleetRecorder, live_topics
    from flexbt.record.live import LiveStream
    from flexbt.record.recorder import Recorder
    from flexbt.running import run_mission
    from flexbt.trees.fleet_executive import executive_for
    from flexbt.trees.loader import load_mission

    mission = tmp_path / "m.tree"
    mission.write_text(mission_text)
    executive = executive_for(load_mission(mission), seed=0)
    live = LiveStream(0, topics=live_topics(executive.world, fleet))
    before = set(live._channels)
    try:
        run_mission(executive, (FleetRecorder if fleet else Recorder)(None, live=live))
    finally:
        live.close()
    return set(live._channels) - before


def test_a_run_makes_no_channel_after_the_server_started(tmp_path):
    assert _channels_made_during("tree:\n  sequence:\n    - perceive: {object: red_cup}\n"
                                 "    - wait: {seconds: 0.2}\n", tmp_path, False) == set()


def test_a_fleet_run_makes_no_channel_after_the_server_started(tmp_path):
    assert _channels_made_during(
        "mission: {scene: fleet_cell}\nrobots:\n  r1: {tree: {wait: {seconds: 0.2}}}\n"
        "  r2: {tree: {wait: {seconds: 0.2}}}\n", tmp_path, True) == set()


def test_channels_made_first_are_advertised_as_a_client_connects():
    from flexbt.record.live import LiveStream

    live = LiveStream(0, topics=[("/a", "foxglove.Log"), ("/b", "foxglove.Log")])
    try:
        with websockets.connect(live.url, subprotocols=["foxglove.sdk.v1"],
                                open_timeout=10) as ws:
            topics, end = set(), time.monotonic() + 10
            while topics != {"/a", "/b"} and time.monotonic() < end:
                message = ws.recv(timeout=5)
                if isinstance(message, str) and json.loads(message).get("op") == "advertise":
                    topics |= {c["topic"] for c in json.loads(message)["channels"]}
            assert topics == {"/a", "/b"}
    finally:
        live.close()
