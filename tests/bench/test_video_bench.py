"""bench video: a mission recorded, then filmed from its recording, timed against the run."""

from flexbt.bench.video import bench_video
from flexbt.record.video import VideoOptions

SHORT = """
mission: {name: short, seed: 1, time_limit: 30}
tree:
  sequence:
    - navigate: {to: station_a}
expect:
  - status: success
"""


def test_the_video_is_timed_against_the_mission_it_films(tmp_path):
    path = tmp_path / "short.tree"
    path.write_text(SHORT)
    out = bench_video(path, 1, VideoOptions(fps=5, width=96, height=64, workers=0))
    assert out["ticks_diverged"] == 0 and out["frames"] >= 5
    assert out["ratio"] == out["video_wall_s"] / out["mission_wall_s"] > 0
