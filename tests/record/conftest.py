"""A short recorded mission shared by the recording tests."""

import pytest

SHORT = """
mission: {name: short, seed: 2, time_limit: 60}
tree:
  sequence:
    - navigate: {to: station_a}
    - perceive: {object: red_cup}
expect:
  - status: success
"""


@pytest.fixture(scope="session")
def short_mission(tmp_path_factory):
    path = tmp_path_factory.mktemp("missions") / "short.tree"
    path.write_text(SHORT)
    return path


def record(mission, path, options=None):
    """Run ``mission`` (a .tree path) recorded to ``path``: (its executive, the run result)."""
    from flexbt.record.recorder import Recorder, RecorderOptions
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    executive = Executive(load_mission(mission))
    recorder = Recorder(path, options or RecorderOptions(), command_line=["test"])
    recorder.start(executive)
    result = executive.run()
    recorder.finish(result)
    return executive, result


@pytest.fixture(scope="session")
def recording():
    """``record(mission, path, options=None)``: a mission run and recorded."""
    return record


@pytest.fixture(scope="session")
def recorded(short_mission, tmp_path_factory):
    """(recording path, run result) of the short mission, recorded."""
    from flexbt.record.recorder import RecorderOptions

    path = tmp_path_factory.mktemp("rec") / "short.mcap"
    # flushed often, so that a cut file still holds whole chunks
    _, result = record(short_mission, path, RecorderOptions(flush_interval=0.02))
    return path, result
