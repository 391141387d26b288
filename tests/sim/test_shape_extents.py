"""ShapeExtents: horizontal distances to shapes' outlines on the floor, the farthest reach and the
points' speeds, never better than the truth and close to it (brute force over points filling
each shape)."""

import math

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.sim.shape_extents import ShapeExtents

SHAPES = """
<mujoco><worldbody>
  <body pos="0 0 1" euler="{e1} {e2} {e3}"><geom name="box" type="box" size="0.3 0.25 0.13"/></body>
  <body pos="0 0 1" euler="{e1} {e2} {e3}"><geom name="cap" type="capsule" size="0.04 0.49"/></body>
  <body pos="0 0 1"><geom name="ball" type="sphere" size="0.1"/></body>
</worldbody></mujoco>
"""


def _filled(kind: str, rng: np.random.Generator, n: int = 40000) -> np.ndarray:
    """Points filling a shape, in its own frame."""
    if kind == "box":
        return rng.uniform(-1, 1, (n, 3)) * (0.3, 0.25, 0.13)
    if kind == "cap":
        axis = rng.uniform(-0.49, 0.49, n)
        ball = rng.normal(size=(n, 3))
        ball *= (0.04 * rng.uniform(0, 1, n) ** (1 / 3) / np.linalg.norm(ball, axis=1))[:, None]
        return ball + np.stack([np.zeros(n), np.zeros(n), axis], 1)
    ball = rng.normal(size=(n, 3))
    return ball * (0.1 / np.linalg.norm(ball, axis=1))[:, None]


@settings(max_examples=25, deadline=None)
@given(st.tuples(*[st.floats(-math.pi, math.pi)] * 3),
       st.sampled_from(["box", "cap", "ball"]),
       st.floats(0.0, 2 * math.pi), st.floats(0.0, 1.5))
def test_the_outline_distance_is_never_longer_than_the_true_one_and_close_to_it(euler, kind,
                                                                             bearing, reach):
    model = mujoco.MjModel.from_xml_string(SHAPES.format(e1=euler[0], e2=euler[1], e3=euler[2]))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, kind)
    extents = ShapeExtents(model, np.array([g]))
    point = np.array([[reach * math.cos(bearing), reach * math.sin(bearing)]])
    got = extents.floor_distance(point, data.geom_xpos[[g]], data.geom_xmat[[g]])
    rng = np.random.default_rng(0)
    world = _filled(kind, rng) @ data.geom_xmat[g].reshape(3, 3).T + data.geom_xpos[g]
    brute = max(0.0, float(np.min(np.linalg.norm(world[:, :2] - point, axis=1))))
    assert got <= brute + 1e-9        # the true distance is at most the samples'
    assert got >= brute - 0.01        # and the samples fill the shape to within a few mm
    bound = float(np.linalg.norm(point[0] - data.geom_xpos[g, :2]) - model.geom_rbound[g])
    assert got >= bound - 1e-9        # never nearer than the bounding circle said


def test_a_vertical_capsule_is_as_wide_as_its_radius_not_its_length():
    model = mujoco.MjModel.from_xml_string(SHAPES.format(e1=0, e2=0, e3=0))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "cap")
    extents = ShapeExtents(model, np.array([g]))
    got = extents.floor_distance(np.array([[1.0, 0.0]]), data.geom_xpos[[g]], data.geom_xmat[[g]])
    spin = extents.point_speeds(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]),
                                 data.geom_xmat[[g]])[0]
    assert spin == pytest.approx(0.04)
    assert abs(got - 0.96) < 1e-3 and extents.floor_distance(np.zeros((0, 2)), data.geom_xpos[[g]],
                                                        data.geom_xmat[[g]]) == math.inf


def _placed(euler, kind):
    model = mujoco.MjModel.from_xml_string(SHAPES.format(e1=euler[0], e2=euler[1], e3=euler[2]))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, kind)
    rot = data.geom_xmat[g].reshape(3, 3)
    filled = _filled(kind, np.random.default_rng(0)) @ rot.T + data.geom_xpos[g]
    return model, data, g, filled


@settings(max_examples=25, deadline=None)
@given(st.tuples(*[st.floats(-math.pi, math.pi)] * 3), st.sampled_from(["box", "cap", "ball"]),
       st.tuples(*[st.floats(-1.0, 1.0)] * 2))
def test_the_floor_reach_is_never_short_and_close(euler, kind, origin):
    model, data, g, filled = _placed(euler, kind)
    got = ShapeExtents(model, np.array([g])).floor_reach(np.array(origin), data.geom_xpos[[g]],
                                                          data.geom_xmat[[g]])
    brute = float(np.max(np.linalg.norm(filled[:, :2] - np.array(origin), axis=1)))
    assert brute - 1e-9 <= got <= brute * 1.002 + 0.01


@settings(max_examples=25, deadline=None)
@given(st.tuples(*[st.floats(-math.pi, math.pi)] * 3), st.sampled_from(["box", "cap", "ball"]),
       st.tuples(*[st.floats(-1.0, 1.0)] * 3), st.tuples(*[st.floats(-2.0, 2.0)] * 3))
def test_point_speeds_bound_every_point_and_not_by_much(euler, kind, linear, angular):
    model, data, g, filled = _placed(euler, kind)
    v, w = np.array(linear), np.array(angular)
    got = ShapeExtents(model, np.array([g])).point_speeds(v[None], w[None],
                                                           data.geom_xmat[[g]])[0]
    brute = float(np.max(np.linalg.norm(v + np.cross(w, filled - data.geom_xpos[g]), axis=1)))
    assert brute - 1e-9 <= got
    # never above the bounding sphere's bound, and for a capsule turning about its own axis
    # (the mast with the base) its radius, not its length
    assert got <= np.linalg.norm(v) + model.geom_rbound[g] * np.linalg.norm(w) + 1e-9
