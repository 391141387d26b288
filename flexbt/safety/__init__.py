"""The safety layer: speed and separation monitoring from a base laser scanner, ISO 10218-1's
reduced speed on every link, protective stops that pause a motion (docs/safety.md)."""

from flexbt.safety.monitor import SafetyMonitor, install_safety
from flexbt.safety.options import SafetyOptions, read_safety
from flexbt.safety.separation import SeparationParams, intrusion_distance

__all__ = ["SafetyMonitor", "SafetyOptions", "SeparationParams", "install_safety",
           "intrusion_distance", "read_safety"]
