"""LaserScanner: intrusions into the taught contour, seen late by the latency."""

import numpy as np
import pytest

from flexbt.scene.people import PersonSpec, Waypoint
from flexbt.sim import World
from flexbt.sim.scanner import LaserScanner, ScannerOptions


def _scanner(world, **kw):
    return LaserScanner(world.model, world.data, world.robot, world.scene.model_path,
                        ScannerOptions(**kw))


def test_the_empty_cell_has_no_intrusions():
    world = World()
    sc = _scanner(world)
    sc.scan()
    assert len(sc.reading(1.0).points) == 0


def test_a_person_is_seen_where_their_legs_are():
    world = World(people=(PersonSpec("ann", (Waypoint((0.0, 1.2)),)),))
    sc = _scanner(world, noise=0.0)
    sc.scan()
    pts = sc.reading(1.0).points
    assert len(pts) >= 4
    assert np.all(np.abs(pts[:, 1] - 1.2) < 0.2) and np.all(np.abs(pts[:, 0]) < 0.2)


def test_readings_arrive_after_the_latency():
    world = World(people=(PersonSpec("ann", (Waypoint((0.0, 1.2)),)),))
    sc = _scanner(world, latency=0.04)
    sc.scan()
    assert sc.reading(world.time + 0.03) is None
    assert sc.reading(world.time + 0.04) is not None


def test_a_moved_cart_is_an_intrusion_and_its_old_place_is_not():
    world = World()
    world.place_body("cart", -1.8, 0.0)
    sc = _scanner(world, noise=0.0)
    sc.scan()
    pts = sc.reading(1.0).points
    assert len(pts) and np.all(pts[:, 0] < -1.4)


def test_detection_capability_grows_with_range():
    opts = ScannerOptions(resolution_deg=1.0)
    assert opts.detection_capability(4.0) == pytest.approx(0.0698, abs=1e-3)
    assert opts.response_time == pytest.approx(opts.period + opts.latency)
