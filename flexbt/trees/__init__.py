"""Missions as behavior trees: the skill contract, registry, .tree loader and executive."""
