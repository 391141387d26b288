"""The wrist camera at the pre-grasp pose reads each object's tag (the bench behind
``flexbt bench perceive``'s ``wrist_*`` fields)."""

from flexbt.bench.perceive import DEFAULT_ROBOT, DEFAULT_SCENE, perception_session
from flexbt.bench.wrist_tags import wrist_at_pregrasp
from flexbt.sim import World


def test_every_tag_is_read_over_each_object_of_a_scene():
    # seed 0's green box, seen from straight above near the top of the image, showed no side
    # (it was taken for a flat painted surface) and its tag's margin was lost by the contour
    # search; the arm was also sent over where the objects had stood in the previous scene
    world = World(DEFAULT_ROBOT, DEFAULT_SCENE)
    try:
        out = wrist_at_pregrasp(world, perception_session(world), scenes=1, seed=0)
    finally:
        world.close()
    assert out["wrist_looks"] == 4 and out["wrist_misses"] == []
    assert out["wrist_tag_read_rate"] == 1.0
    assert out["wrist_pos_err_p95_mm"] < 3.0 and out["wrist_rot_err_p95_deg"] < 2.0
