"""bench mission: the mission against its own commands replayed, and against the idle scene."""

import pytest

from flexbt.bench.mission import bench_mission
from flexbt.errors import FlexbtError


def test_a_short_mission_is_benched_against_its_replay(tmp_path):
    path = tmp_path / "short.tree"
    path.write_text("mission: {seed: 0, time_limit: 30}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n    - home: {}\n")
    result = bench_mission(path, [0])
    assert result["successes"] == 1 and result["failures"] == []
    assert result["overhead_ratio"] == pytest.approx(result["rtf_mission"] /
                                                     result["rtf_sim_only"])
    assert result["overhead_ratio_idle"] == pytest.approx(result["rtf_mission"] /
                                                          result["rtf_sim_idle"])
    assert 0 < result["overhead_ratio"] < 1.5
    assert result["render_s_mean"] == 0.0  # no look in this mission
    assert result["overhead_ratio_no_render"] == pytest.approx(result["overhead_ratio"])
    (seed,) = result["per_seed"]  # one seed: its figures are the totals'
    assert seed["seed"] == 0
    assert seed["overhead_ratio"] == pytest.approx(result["overhead_ratio"])


def test_a_mission_with_faults_cannot_be_replayed(tmp_path):
    path = tmp_path / "faulty.tree"
    path.write_text("mission: {seed: 0, time_limit: 30}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n"
                    "faults:\n  - move: {object: red_cup, by: [0.05, 0.0]}\n"
                    "    when: navigate\n")
    with pytest.raises(FlexbtError, match="cannot be replayed"):
        bench_mission(path, [0])


def test_the_time_spent_rendering_is_reported(tmp_path):
    path = tmp_path / "look.tree"
    path.write_text("mission: {seed: 0, time_limit: 30}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n    - perceive: {object: red_cup}\n")
    result = bench_mission(path, [0])
    assert result["successes"] == 1
    assert 0 < result["render_s_mean"] < 5
    assert result["overhead_ratio_no_render"] > result["overhead_ratio"]


def test_repeats_keep_the_fastest_run_of_the_same_mission(tmp_path):
    path = tmp_path / "short.tree"
    path.write_text("mission: {seed: 0, time_limit: 30}\ntree:\n  home: {}\n")
    result = bench_mission(path, [0], repeats=2)  # and it checks that both ended alike
    assert result["repeats"] == 2 and result["successes"] == 1
    with pytest.raises(FlexbtError, match="at least 1"):
        bench_mission(path, [0], repeats=0)
