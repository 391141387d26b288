"""ResourceTable: capacities, first come first served, everything given back."""

import pytest

from flexbt.errors import FlexbtError
from flexbt.fleet.resources import ResourceTable


def test_a_place_of_capacity_one_is_held_by_one_robot():
    table = ResourceTable({"tray": 1})
    assert table.request("r1", "tray")
    assert not table.request("r2", "tray")
    assert table.holders["tray"] == ["r1"] and table.queues["tray"] == ["r2"]


def test_the_queue_is_first_come_first_served():
    table = ResourceTable({"tray": 1})
    table.request("r1", "tray")
    table.request("r3", "tray")      # r3 asked first
    table.request("r2", "tray")
    table.release("r1", "tray")
    assert not table.request("r2", "tray")  # r2 may not overtake r3
    assert table.request("r3", "tray")


def test_capacity_two_admits_two():
    table = ResourceTable({"station": 2})
    assert table.request("r1", "station") and table.request("r2", "station")
    assert not table.request("r3", "station")


def test_release_all_gives_back_holdings_and_queue_places_but_the_kept_one():
    table = ResourceTable({"a": 1, "b": 1, "c": 1})
    table.request("r1", "a")
    table.request("r1", "b")
    table.request("r2", "c")
    table.request("r1", "c")          # queued
    assert table.release_all("r1", keep="b") == ["a"]
    assert table.held_by("r1") == ["b"] and table.waiting_for("r1") is None


def test_unknown_resource_lists_the_known_ones():
    with pytest.raises(FlexbtError, match="tray"):
        ResourceTable({"tray": 1}).request("r1", "bin")
