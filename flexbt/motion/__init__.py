"""Motion: collision checking, planning (and, next, IK, trajectories, execution, navigation)."""
