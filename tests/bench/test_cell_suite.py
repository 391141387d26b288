"""The cell suite: at least 50 fixed queries, every one solved, each plan collision-free."""

from flexbt.bench.cell_suite import bench_cell, cell_queries
from flexbt.sim import World


def test_at_least_fifty_queries():
    world = World()
    queries = cell_queries(world)
    assert len(queries) >= 50
    assert {q.location for q in queries} >= {"station_a", "tray", "shelf_low", "bin_a"}


def test_every_cell_query_is_solved():
    result = bench_cell(seed=0)
    assert result["solved"] == result["total"], result["failures"]
