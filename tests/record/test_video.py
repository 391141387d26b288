"""Seeing a run: a video re-simulated from its recording, a picture of one moment with the
robot's beliefs drawn in, the tree at a tick, and a picture of each failed trial."""

import json
import xml.etree.ElementTree as ET

import cv2
import pytest

from flexbt.cli import main
from flexbt.errors import InvalidValueError
from flexbt.record.recording import Recording
from flexbt.record.video import VideoOptions, render_video


def _frames(path):
    cap = cv2.VideoCapture(str(path))
    count, size = 0, None
    ok, frame = cap.read()
    while ok:
        count, size = count + 1, frame.shape[:2]
        ok, frame = cap.read()
    return count, size, int(cap.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little")


def test_the_video_decodes_with_the_frames_and_size_asked(recorded, tmp_path):
    path, _ = recorded
    rec = Recording.open(path)
    out = render_video(rec, tmp_path / "v.mp4", VideoOptions(fps=10, width=160, height=120,
                                                             start=1.0, end=3.0))
    count, size, codec = _frames(tmp_path / "v.mp4")
    assert out["ticks_diverged"] == 0 and count == out["frames"] == 21  # 1.0 .. 3.0 s at 10 fps
    assert size == (120, 160) and codec in (b"avc1", b"h264", b"H264")


def test_a_video_rendered_by_worker_processes_has_every_frame(recorded, tmp_path):
    path, _ = recorded
    out = render_video(Recording.open(path), tmp_path / "w.mp4",
                       VideoOptions(fps=10, width=160, height=120, start=1.0, end=2.0, workers=2))
    assert out["render_workers"] == 2 and out["ticks_diverged"] == 0
    assert out["frames"] == 10  # 1.0 .. 1.9 s
    assert _frames(tmp_path / "w.mp4")[:2] == (10, (120, 160))


def test_bad_video_options_are_refused():
    with pytest.raises(InvalidValueError, match="even numbers"):
        VideoOptions(width=161)
    with pytest.raises(InvalidValueError, match="the end comes before the start"):
        VideoOptions(start=3.0, end=1.0)
    with pytest.raises(InvalidValueError, match="render workers"):
        VideoOptions(workers=-1)


def test_a_snapshot_draws_the_moment_with_its_beliefs(recorded, tmp_path, capsys):
    path, _ = recorded
    ticks = Recording.open(path).ticks
    assert main(["replay", str(path), "--tick", str(ticks[-1]["tick"]), "--snapshot",
                 str(tmp_path / "s.png"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["matches_recording"]
    image = cv2.imread(str(tmp_path / "s.png"))
    assert image.shape == (960, 1280, 3)
    # the perceived red cup's circle, in the colour of beliefs (BGR 255, 200, 0)
    assert ((image[:, :, 0] == 255) & (image[:, :, 1] == 200) & (image[:, :, 2] == 0)).any()


def test_the_tree_at_a_tick_as_a_picture(recorded, tmp_path):
    path, _ = recorded
    assert main(["replay", str(path), "--tick", "3", "--tree-png", str(tmp_path / "t.png")]) == 0
    assert cv2.imread(str(tmp_path / "t.png")) is not None
    assert main(["replay", str(path), "--tree-png", str(tmp_path / "t.svg")]) == 0
    svg = (tmp_path / "t.svg").read_text()
    assert svg.startswith("<svg") and "navigate: success" in svg


def test_a_failed_trial_leaves_a_picture_named_in_the_summary_and_junit(tmp_path, capsys):
    mission = tmp_path / "miss.tree"
    mission.write_text("mission: {time_limit: 30}\ntree:\n  sequence:\n"
                       "    - navigate: {to: station_b}\n"
                       "    - perceive: {cls: box, colour: blue}\nexpect:\n  - status: success\n")
    junit = tmp_path / "j.xml"
    assert main(["test", str(mission), "--record-dir", str(tmp_path / "rec"), "--junit",
                 str(junit), "-j", "1"]) == 1
    pictures = list((tmp_path / "rec").rglob("*.png"))
    assert len(pictures) == 1 and cv2.imread(str(pictures[0])) is not None
    assert f"picture of the failure: {pictures[0]}" in capsys.readouterr().out
    text = ET.parse(junit).getroot().find(".//system-out").text
    assert f"[[ATTACHMENT|{pictures[0]}]]" in text
