"""The plan cache benchmark: repeated queries reuse paths, and none it reuses collides."""

from flexbt.bench.plan_cache import bench_cache

FIELDS = {"queries", "hit_rate", "p95_ms_cold", "p95_ms_warm", "cached_in_collision"}


def test_repeats_reuse_stored_paths_and_none_collides():
    result = bench_cache(repeats=1, limit=12)
    assert set(result) >= FIELDS
    assert result["queries"] == 24
    assert result["cached_in_collision"] == 0
    assert result["hit_rate"] > 0.5
