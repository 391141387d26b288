"""flexbt bench safety: the stopping measurement and the summary of its trials."""

from flexbt.bench.safety import measure_stops, summarize


def test_a_stop_from_the_reduced_speed_stays_within_the_monitors_model():
    stops = measure_stops(n=4)
    assert stops["stops"] >= 3
    assert 0 < stops["stop_distance_max_mm"] <= stops["stop_distance_model_mm"] <= 50.0
    assert stops["speed_at_stop_max_mps"] <= 0.25 * 1.02


def _row(seed, t, ok=True, violations=0, margin=0.5, held=0.0):
    return {"seed": seed, "ok": ok, "sim_time_s": t, "wall_time_s": 1.0, "reason": "",
            "violations": violations,
            "audit": {"min_true_margin_m": margin, "max_reduced_speed_mps": 0.2,
                      "max_contact_force_n": 0.0, "robots": {"flexmm": {"held_s": held}}}}


def test_the_summary_compares_the_same_trials():
    trials = [_row(0, 30.0), _row(1, 40.0, violations=2, margin=-0.1), _row(2, 99.0, ok=False)]
    none = [_row(0, 20.0), _row(1, 20.0), _row(2, 20.0)]
    stop_only = [_row(0, 60.0), _row(1, 40.0), _row(2, 50.0)]
    r = summarize(trials, none, stop_only, [], {"stop_distance_max_mm": 17.0})
    assert r["trials"] == 3 and r["violations"] == 2 and r["trials_failed"] == 1
    assert r["cycle_time_ratio_vs_no_person"] == 1.75      # (30 + 40) / (20 + 20); seed 2 failed
    assert r["cycle_time_ratio_vs_stop_only"] == 0.7       # (30 + 40) / (60 + 40)
    assert r["min_separation_margin_m"] == -0.1 and r["trials_with_violations"] == [1]


def test_the_summary_gives_each_kind_of_crowd_its_own_ratios():
    trials = [_row(0, 30.0), _row(1, 22.0)]  # seed 0 brings visitors, seed 1 coworkers
    none = [_row(0, 20.0), _row(1, 20.0)]
    stop_only = [_row(0, 32.0), _row(1, 44.0)]
    r = summarize(trials, none, stop_only, [], {"stop_distance_max_mm": 17.0})
    assert r["by_crowd"]["visitor"]["cycle_time_ratio_vs_no_person"] == 1.5
    assert r["by_crowd"]["coworker"]["cycle_time_ratio_vs_stop_only"] == 0.5
    assert r["by_crowd"]["coworker"]["compared_trials"] == 1


def test_the_floor_counts_only_the_time_held_inside_the_standstill_distance():
    trials = [_row(0, 30.0, held=6.0), _row(1, 26.0, held=0.0)]  # visitors, coworkers
    none = [_row(0, 20.0), _row(1, 20.0)]
    stop_only = [_row(0, 40.0), _row(1, 40.0)]
    r = summarize(trials, none, stop_only, [], {"stop_distance_max_mm": 17.0})
    assert r["cycle_time_ratio_floor"] == 1.15          # (20 + 6 + 20 + 0) / (20 + 20)
    assert r["by_crowd"]["coworker"]["cycle_time_ratio_floor"] == 1.0
    assert r["cycle_time_ratio_vs_no_person"] == 1.4


def test_all_trials_are_taken_over_the_cycle_with_nobody_of_the_compared_seeds():
    trials = [_row(0, 30.0, held=2.0), _row(1, 22.0), _row(2, 26.0), _row(3, 24.0),
              _row(4, 99.0, ok=False)]  # even seeds bring visitors, odd coworkers
    none = [_row(0, 20.0)]
    stop_only = [_row(0, 40.0)]
    r = summarize(trials, none, stop_only, [], {"stop_distance_max_mm": 17.0})["all_trials"]
    assert r["trials"] == 4 and r["no_person_spread_s"] == 0.0
    assert r["cycle_time_ratio_vs_no_person"] == 1.275   # (30 + 22 + 26 + 24) / 4 / 20
    assert r["cycle_time_ratio_floor"] == 1.025          # (20 + 2 / 4) / 20
    assert r["by_crowd"]["visitor"]["cycle_time_ratio_vs_no_person"] == 1.4
    assert r["by_crowd"]["coworker"]["cycle_time_ratio_vs_no_person"] == 1.15


def test_each_trial_row_reaches_the_sink_as_it_ends(monkeypatch):
    from flexbt.bench import safety

    monkeypatch.setattr(safety, "_job", lambda job: {**_row(job[0], 20.0 + job[0]),
                                                     "mode": job[1]})
    monkeypatch.setattr(safety, "measure_stops", lambda: {"stop_distance_max_mm": 1.0})
    rows = []
    r = safety.bench_safety([0, 1, 2], compare=1, adversarial=0, sink=rows.append)
    assert [(row["stage"], row["seed"]) for row in rows] == [
        ("trial", 0), ("trial", 1), ("trial", 2), ("no_person", 0), ("stop_only", 0)]
    assert r["trials"] == 3 and "audit" not in rows[0]


def test_with_no_trials_compared_the_cycle_times_are_none_and_the_line_is_json():
    import json

    r = summarize([_row(0, 30.0)], [], [], [], {"stop_distance_max_mm": 17.0})
    assert r["cycle_time_ratio_vs_no_person"] is None and r["cycle_time_s"]["ssm"] is None
    assert r["all_trials"]["cycle_time_ratio_vs_no_person"] is None
    json.dumps(r, allow_nan=False)  # no NaN in what --json prints
