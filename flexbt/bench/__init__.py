"""Benchmarks: each module measures one thing and returns a plain dict (the ``--json`` output)."""
