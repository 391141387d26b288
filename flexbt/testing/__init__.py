"""Missions as tests: trials, campaigns over seeds, failure classes, JUnit, the pytest plugin."""
