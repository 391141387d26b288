"""Recording every tick of a run to MCAP, and reading it back (replay, re-simulation)."""
