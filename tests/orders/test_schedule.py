"""Schedules: the optimum is never worse than the dispatcher's, which keeps every dependency."""

from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.bench.orders import _distance, allocation_ms, instance
from flexbt.orders.dispatcher import DispatchOptions
from flexbt.orders.schedule import dispatcher_schedule, optimal_schedule, remaining_work
from flexbt.scene.spec import load_scene_spec

OPTIONS = DispatchOptions()
DISTANCE = _distance(load_scene_spec("fleet_cell"), OPTIONS)
HOME = ["park_1", "park_2", "park_3"]


@settings(max_examples=6, deadline=None, derandomize=True)
@given(st.integers(0, 10_000))
def test_the_proven_optimum_is_no_worse_than_the_dispatcher(seed):
    jobs = instance(seed, OPTIONS)[:8]
    greedy = dispatcher_schedule(jobs, 3, DISTANCE, HOME, OPTIONS)
    best = optimal_schedule(jobs, 3, DISTANCE, HOME, OPTIONS, time_limit=10)
    assert greedy["violations"] == 0 and len(greedy["started"]) == len(jobs)
    if best["optimal"]:
        assert best["makespan_s"] <= greedy["makespan_s"] + 0.1  # tenths: CP-SAT's unit


def test_remaining_work_follows_the_longest_chain_of_waiting_orders():
    ahead = remaining_work({"A": [10.0], "B": [5.0, 5.0], "C": [30.0]},
                           {"A": (), "B": ("A",), "C": ("A",)})
    assert ahead == {"A": 40.0, "B": 10.0, "C": 30.0}


def test_allocation_is_timed_with_100_orders_and_10_robots():
    times = allocation_ms(OPTIONS, repeats=5)
    assert len(times) == 5 and all(t > 0 for t in times)


@settings(max_examples=4, deadline=None, derandomize=True)
@given(st.integers(0, 10_000))
def test_priority_first_ends_the_top_priority_no_later_than_the_dispatcher(seed):
    """The priority-first optimum: its highest priority ends no later than in the dispatcher's
    play-out, and its makespan is no shorter than the optimum that ignores priorities."""
    jobs = instance(seed, OPTIONS)[:8]
    top = max(j.priority for j in jobs)
    greedy = dispatcher_schedule(jobs, 3, DISTANCE, HOME, OPTIONS)
    first = optimal_schedule(jobs, 3, DISTANCE, HOME, OPTIONS, time_limit=10, priorities=True)
    blind = optimal_schedule(jobs, 3, DISTANCE, HOME, OPTIONS, time_limit=10)
    if first["optimal"] and blind["optimal"]:
        assert first["makespan_s"] >= blind["makespan_s"] - 0.1
        if top in first["last_end_s"]:
            dispatched = [greedy["ended"][j.key] for j in jobs if j.priority == top]
            assert first["last_end_s"][top] <= max(dispatched) + 0.1
