"""``flexbt bench video``: the demo mission run and recorded, then filmed from its recording, in
the same process: the video's wall time against the mission's own."""

from __future__ import annotations

import tempfile
from pathlib import Path

from flexbt.bench.mission import DEMO
from flexbt.bench.record import timed_run
from flexbt.record.recording import Recording
from flexbt.record.video import VideoOptions, render_video
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


def bench_video(mission_path: Path = DEMO, seed: int = 0,
                options: VideoOptions | None = None) -> dict[str, object]:
    options = options or VideoOptions()
    Executive(load_mission(mission_path), seed=seed).run(max_ticks=5)  # warm-up: GL, caches
    with tempfile.TemporaryDirectory() as tmp:
        recording = Path(tmp) / "run.mcap"
        wall, sim = timed_run(mission_path, seed, recording)[:2]
        film = render_video(Recording.open(recording), Path(tmp) / "run.mp4", options)
    return {"mission_wall_s": wall, "video_wall_s": film["wall_s"],
            "ratio": film["wall_s"] / wall, "sim_time_s": sim,
            "frames": film["frames"], "fps": options.fps, "width": options.width,
            "height": options.height, "camera": options.camera,
            "render_workers": film["render_workers"], "ticks_diverged": film["ticks_diverged"],
            "mission": mission_path.stem}
