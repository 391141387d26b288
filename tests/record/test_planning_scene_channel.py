"""/planning_scene: what the arm's planner avoided besides the fixtures, recorded with each arm
motion, so that a replay shows what it believed."""

from flexbt.motion.obstacle import Obstacle
from flexbt.record.recording import Recording
from flexbt.record.scene_geometry import planning_scene_update

PICK = """
mission: {name: pick, seed: 0, time_limit: 60}
tree:
  sequence:
    - navigate: {to: station_a}
    - perceive: {object: red_cup}
    - grasp: {object: red_cup}
"""


def test_each_obstacle_is_drawn_as_its_shape_in_the_world_frame():
    update = planning_scene_update("r1/planning_scene", [
        Obstacle("perceived/box", "box", (0.1, 0.2, 0.3), (1.0, 0.0, 0.8)),
        Obstacle("perceived/cup", "cylinder", (0.04, 0.1), (1.0, 0.3, 0.8)),
        Obstacle("r2/base", "sphere", (0.3,), (2.0, 0.0, 0.3))], {"sec": 1, "nsec": 0})
    (entity,) = update["entities"]
    assert entity["id"] == "r1/planning_scene" and entity["frame_id"] == "world"
    assert entity["cubes"][0]["size"] == {"x": 0.1, "y": 0.2, "z": 0.3}
    assert entity["cylinders"][0]["size"] == {"x": 0.08, "y": 0.08, "z": 0.1}
    assert entity["spheres"][0]["pose"]["position"] == {"x": 2.0, "y": 0.0, "z": 0.3}


def test_a_grasp_records_the_perceived_neighbours_its_plans_kept_clear_of(tmp_path, recording):
    mission = tmp_path / "pick.tree"
    mission.write_text(PICK)
    executive, result = recording(mission, tmp_path / "pick.mcap")
    assert result.ok, result.failures
    rec = Recording.open(tmp_path / "pick.mcap")
    assert rec.schemas["/planning_scene"] == "foxglove.SceneUpdate"
    believed = set(executive.context.perception.world_model.objects) - {"red_cup"}
    assert believed  # the head camera saw the red cup's neighbours on station A
    shown = [len(e["cubes"]) + len(e["cylinders"]) for m in rec.topic("/planning_scene")
             for e in m.data["entities"]]
    # the approach avoided every perceived object but the one held in the end
    assert max(shown) >= len(believed)
