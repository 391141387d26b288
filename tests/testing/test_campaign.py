import json
import xml.etree.ElementTree as ET

import pytest

from flexbt.cli import main
from flexbt.errors import ConfigError
from flexbt.seeds import parse_seeds, read_seeds
from flexbt.testing.campaign import (
    CampaignOptions,
    discover,
    mission_seeds,
    percentile,
    run_campaign,
    wilson,
)
from flexbt.testing.classify import classify, classify_reason
from flexbt.testing.trial import Trial

PASS = "mission: {name: quick}\nseeds: 0..1\ntree:\n  wait: {seconds: 0.3}\nexpect:\n" \
       "  - status: success\n"
FAIL = "mission: {name: slow}\ntree:\n  wait: {seconds: 0.5}\nexpect:\n  - sim_time_below: 0.2\n"


@pytest.fixture()
def missions(tmp_path):
    (tmp_path / "quick.tree").write_text(PASS)
    (tmp_path / "slow.tree").write_text(FAIL)
    (tmp_path / "no_expect.tree").write_text("tree:\n  wait: {seconds: 0.1}\n")
    return tmp_path


def test_wilson_interval():
    lo, hi = wilson(198, 200)
    assert lo == pytest.approx(0.9642, abs=1e-3) and hi == pytest.approx(0.9973, abs=1e-3)
    assert wilson(0, 0) == (0.0, 1.0)
    assert percentile([1.0, 2.0, 3.0, 4.0], 0.5) == 2.5


@pytest.mark.parametrize(("reason", "cls"), [
    ("no red cup in view of the head camera", "perception miss"),
    ("grasp red_cup: close: the fingers closed to 2 mm: nothing held", "grasp slip"),
    ("check the hold: red_cup is no longer in the hand: the fingers are open at 80 mm (it was "
     "held at 70 mm)", "grasp slip"),
    ("IK: no solution within tolerance", "IK / planning failure"),
    ("no collision-free path found within 1 s (RRTConnect)", "IK / planning failure"),
    ("the base is blocked at (1.00, 2.00): no progress", "collision"),
    ("took longer than 120 s", "timeout"),
    ("something new", "other"),
])
def test_failure_classes(reason, cls):
    assert classify_reason(reason) == cls


def test_the_latest_classified_failure_decides():
    failures = [{"reason": "no red cup in view of the head camera"},
                {"reason": "the fingers closed to 2 mm: nothing held"}, {"reason": "help!"}]
    assert classify(failures, []) == "grasp slip"
    assert classify([], [{"ok": False}]) == "expectation not met"


def test_seeds_parse_and_complain():
    assert parse_seeds("0..3") == [0, 1, 2, 3] and parse_seeds("4,7") == [4, 7]
    with pytest.raises(ValueError, match="N..M"):
        parse_seeds("zero")
    with pytest.raises(ValueError, match="ends before"):
        parse_seeds("5..2")
    with pytest.raises(ConfigError, match="m.tree:3:8: seeds"):
        read_seeds("x", "m.tree:3:8")


def test_discover_finds_missions_with_expectations(missions):
    assert [p.name for p in discover([missions])] == ["quick.tree", "slow.tree"]
    assert mission_seeds(missions / "quick.tree") == [0, 1]
    assert mission_seeds(missions / "slow.tree") == [0]
    with pytest.raises(ConfigError, match="no such file"):
        discover([missions / "nope"])


def test_campaign_in_two_workers_equals_one(missions):
    trials = [Trial(str(missions / "quick.tree"), s) for s in (0, 1)] + \
             [Trial(str(missions / "slow.tree"), 0)]
    one = run_campaign(trials, CampaignOptions(workers=1))
    two = run_campaign(trials, CampaignOptions(workers=2))
    assert [(r.seed, r.ok, r.sim_time_s) for r in one] == [(r.seed, r.ok, r.sim_time_s)
                                                            for r in two]
    assert [r.ok for r in one] == [True, True, False]
    assert one[2].failure_class == "expectation not met"


def test_workers_run_a_mission_as_this_process_does():
    """Workers (forked, or spawned where this process has rendered) give the same outcome."""
    from flexbt.paths import robots_dir

    # driving and seeing through rendered images: what a worker must do as this process does
    survey = str(robots_dir().parent / "trees" / "survey.tree")
    trials = [Trial(survey, s) for s in (3, 4)]
    here = run_campaign(trials[:1], CampaignOptions(workers=1)) + \
        run_campaign(trials[1:], CampaignOptions(workers=1))
    forked = run_campaign(trials, CampaignOptions(workers=2))
    assert [(r.ok, r.sim_time_s) for r in here] == [(r.ok, r.sim_time_s) for r in forked]
    assert all(r.ok for r in here)


def test_workers_are_forked_only_with_no_other_thread_and_no_gl(monkeypatch):
    import threading

    from flexbt.sim import offscreen
    from flexbt.testing.campaign import _start_method

    monkeypatch.setattr(offscreen, "_gl_pid", [])
    assert _start_method() == ("fork" if threading.active_count() == 1 else "spawn")
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert _start_method() == "spawn"
    finally:
        stop.set()
        t.join()
    monkeypatch.setattr(offscreen, "_gl_pid", [1])
    assert _start_method() == "spawn"


def test_flexbt_test_json_junit_and_kept_recording(missions, tmp_path, capsys):
    junit = tmp_path / "out" / "junit.xml"
    code = main(["test", str(missions), "-j", "1", "--stats", "--json", "--junit", str(junit),
                 "--record-dir", str(tmp_path / "rec")])
    assert code == 1
    out = json.loads(capsys.readouterr().out)
    assert out["trials"] == 3 and out["successes"] == 2
    assert out["rate"] == pytest.approx(2 / 3)
    assert len(out["rate_ci95"]) == 2 and out["failures"] == {"expectation not met": 1}
    assert {"sim_time_mean_s", "sim_time_p95_s", "missions_per_minute"} <= set(out)
    failed = out["failed"][0]
    assert failed["recording"].endswith("slow-seed0.mcap")
    kept = list((tmp_path / "rec").rglob("*.mcap"))
    assert [p.name for p in kept] == ["slow-seed0.mcap"]  # passing runs' recordings go
    suites = ET.parse(junit).getroot()
    assert suites.get("tests") == "3" and suites.get("failures") == "1"
    assert "flexbt replay" in ET.tostring(suites, encoding="unicode")


def test_flexbt_test_min_rate_and_bad_input(missions, tmp_path, capsys):
    assert main(["test", str(missions), "-j", "1", "--no-record", "--min-rate", "0.6"]) == 0
    assert "flexbt replay" not in capsys.readouterr().out
    assert main(["test", str(tmp_path / "missing.tree")]) == 2
    (missions / "broken.tree").write_text("tree:\n  grab: {}\nexpect:\n  - status: success\n")
    assert main(["test", str(missions / "broken.tree"), "--no-record"]) == 2


def test_ray_gives_the_same_results(missions):
    pytest.importorskip("ray")
    trials = [Trial(str(missions / "quick.tree"), s) for s in (0, 1)]
    local = run_campaign(trials, CampaignOptions(workers=1))
    on_ray = run_campaign(trials, CampaignOptions(workers=2, ray_address="local"))
    assert [(r.seed, r.ok, r.sim_time_s) for r in local] == [(r.seed, r.ok, r.sim_time_s)
                                                              for r in on_ray]
