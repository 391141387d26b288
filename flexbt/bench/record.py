"""``flexbt bench record``: the demo mission with and without recording, in the same process,
alternating, and the bytes each minute of simulated time costs (with and without images)."""

from __future__ import annotations

import tempfile
from pathlib import Path

from flexbt.bench.mission import DEMO
from flexbt.record.recorder import Recorder, RecorderOptions
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


def _run(mission_path: Path, seed: int, path: Path | None, images: bool = True
         ) -> tuple[float, float, int]:
    executive = Executive(load_mission(mission_path), seed=seed)
    recorder = None
    if path is not None:
        recorder = Recorder(path, RecorderOptions(images=images), command_line=["bench"])
        recorder.start(executive)
    result = executive.run()
    if recorder is not None:
        recorder.finish(result)
        # the wall time includes finishing the file
        return result.wall_time_s, result.sim_time_s, path.stat().st_size
    return result.wall_time_s, result.sim_time_s, 0


def bench_record(mission_path: Path = DEMO, seed: int = 0, repeats: int = 3) -> dict[str, object]:
    _run(mission_path, seed, None)  # warm-up: GL context, compiled checker cache
    plain, recorded, sizes, sims = 0.0, 0.0, [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeats):
            wall, _, _ = _run(mission_path, seed, None)
            plain += wall
            wall, sim, size = _run(mission_path, seed, Path(tmp) / f"r{k}.mcap")
            recorded += wall
            sizes.append(size)
            sims.append(sim)
        _, sim_ni, size_ni = _run(mission_path, seed, Path(tmp) / "noimg.mcap", images=False)
    per_minute = sum(sizes) / sum(sims) * 60.0
    return {"overhead_ratio": recorded / plain - 1.0,
            "bytes_per_sim_minute": per_minute,
            "bytes_per_sim_minute_no_images": size_ni / sim_ni * 60.0,
            "wall_s_without": plain / repeats, "wall_s_with": recorded / repeats,
            "sim_time_s": sims[0], "repeats": repeats, "mission": str(mission_path.stem)}
