"""``flexbt bench record``: the demo mission with and without recording, in the same process,
alternating, and the bytes each minute of simulated time costs (with and without images)."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from flexbt.bench.mission import DEMO
from flexbt.record.fleet_recorder import live_topics
from flexbt.record.live import LiveStream
from flexbt.record.recorder import Recorder, RecorderOptions
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


def timed_run(mission_path: Path, seed: int, path: Path | None, images: bool = True,
              live: LiveStream | None = None) -> tuple[float, float, int, float, int, float]:
    """The mission run (recorded to ``path`` unless None): (wall s, simulated s, file bytes,
    the recorder's own wall s on the simulation's thread, ticks, its writer thread's s)."""
    executive = Executive(load_mission(mission_path), seed=seed)
    recorder = None
    if path is not None:
        recorder = Recorder(path, RecorderOptions(images=images), command_line=["bench"],
                            live=live)
        recorder.start(executive)
    result = executive.run()
    if recorder is not None:
        recorder.finish(result)
        return (result.wall_time_s, result.sim_time_s, path.stat().st_size, recorder.busy_s,
                result.ticks, recorder.writer_s)
    return result.wall_time_s, result.sim_time_s, 0, 0.0, result.ticks, 0.0


def _run_live(mission_path: Path, seed: int, path: Path) -> float:
    """Recorded and streamed to one Foxglove client (another process, subscribed to every
    channel): the run's wall time."""
    probe = Executive(load_mission(mission_path), seed=seed)  # the channels the run opens
    topics = live_topics(probe.world, False)
    probe.world.close()
    live = LiveStream(0, topics=topics)  # made before the client connects, as flexbt run does
    client = subprocess.Popen([sys.executable, "-m", "flexbt.bench.live_client", live.url],
                              stdout=subprocess.PIPE, text=True)
    try:
        client.stdout.readline()  # "connected": it subscribes as the channels are advertised
        wall = timed_run(mission_path, seed, path, live=live)[0]
    finally:
        live.close()
        client.communicate(timeout=30)
    return wall


def bench_record(mission_path: Path = DEMO, seed: int = 0, repeats: int = 3) -> dict[str, object]:
    """Each way ``repeats`` times, alternating; the fastest of each kept (a shared machine's slow
    runs measure its neighbours, as ``timeit`` says)."""
    timed_run(mission_path, seed, None)  # warm-up: GL context, compiled checker cache
    plain, recorded, streamed, sizes, sims, busy, written = [], [], [], [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeats):
            plain.append(timed_run(mission_path, seed, None)[0])
            wall, sim, size, spent, ticks, writing = timed_run(mission_path, seed,
                                                               Path(tmp) / f"r{k}.mcap")
            recorded.append(wall)
            busy.append(spent)
            written.append(writing)
            sizes.append(size)
            sims.append(sim)
            streamed.append(_run_live(mission_path, seed, Path(tmp) / f"l{k}.mcap"))
        _, sim_ni, size_ni, *_ = timed_run(mission_path, seed, Path(tmp) / "noimg.mcap",
                                             images=False)
    per_minute = sum(sizes) / sum(sims) * 60.0
    return {"overhead_ratio": min(recorded) / min(plain) - 1.0,
            "overhead_ratio_live": min(streamed) / min(plain) - 1.0,
            "bytes_per_sim_minute": per_minute,
            "bytes_per_sim_minute_no_images": size_ni / sim_ni * 60.0,
            "wall_s_without": min(plain), "wall_s_with": min(recorded),
            "wall_s_live": min(streamed),
            # the recorder's own time on the simulation's thread (the copies it hands over,
            # the events' encoding), timed inside the run: steadier than a difference of two
            # runs' wall times on a shared machine; and its writer thread's, beside it
            "recorder_s": min(busy), "recorder_us_per_tick": min(busy) / ticks * 1e6,
            "writer_s": min(written),
            "sim_time_s": sims[0], "repeats": repeats, "mission": str(mission_path.stem)}
