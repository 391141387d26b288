"""The fleet's shared services: the cell's resources and the floor's traffic, for robots that run
their trees side by side in one world."""

from flexbt.fleet.coordinator import FleetCoordinator, Wait
from flexbt.fleet.resources import ResourceTable
from flexbt.fleet.traffic import TrafficGrid

__all__ = ["FleetCoordinator", "ResourceTable", "TrafficGrid", "Wait"]
