"""A fleet's robots share what they see: beliefs, and what a look found gone."""

from types import SimpleNamespace

import numpy as np

from flexbt.events import LookEvent
from flexbt.perception.world_model import ObjectEstimate, WorldModel
from flexbt.trees.fleet_executive import FleetExecutive


def _estimate(name, t):
    return ObjectEstimate(name, "cup", "red", np.zeros(3), None, np.full(3, 0.07), 1.0, "head", t)


def _robot(held=None):
    wm = WorldModel()
    return SimpleNamespace(context=SimpleNamespace(perception=SimpleNamespace(world_model=wm),
                                                   held=held)), wm


def _look(wm, t):
    return LookEvent(SimpleNamespace(image=SimpleNamespace(time=t)), [], wm)


def test_what_one_robot_found_gone_the_others_forget_unless_they_know_better():
    (r1, seer), (r2, other), (r3, newer) = _robot(), _robot(), _robot()
    seer.forgotten = ["red_cup"]
    other.objects["red_cup"] = _estimate("red_cup", 3.0)   # believed before the look
    newer.objects["red_cup"] = _estimate("red_cup", 9.0)   # seen since
    fleet = SimpleNamespace(robots={"r1": r1, "r2": r2, "r3": r3})
    FleetExecutive._share(fleet, "r1", _look(seer, 5.0))
    assert "red_cup" not in other.objects and "red_cup" in newer.objects


def test_the_robot_holding_it_keeps_it():
    (r1, seer), (r2, holder) = _robot(), _robot(held="red_cup")
    seer.forgotten = ["red_cup"]
    holder.objects["red_cup"] = _estimate("red_cup", 3.0)
    FleetExecutive._share(SimpleNamespace(robots={"r1": r1, "r2": r2}), "r1", _look(seer, 5.0))
    assert "red_cup" in holder.objects
