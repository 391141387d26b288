"""change_tool at the cell's tool stand: the suction tool is a body, held by the jaws' friction."""

import numpy as np
import pytest

from flexbt.errors import ConfigError
from flexbt.scene.spec import load_scene_spec
from flexbt.sim.truth import GroundTruth
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

SLOT = np.array([-1.2, -0.15])
SURFACE = 0.75


def _run(tmp_path, tree, limit=90):
    path = tmp_path / "t.tree"
    path.write_text(f"mission: {{time_limit: {limit}}}\ntree:\n{tree}")
    executive = Executive(load_mission(path))
    return executive, executive.run()


def _tool(executive):
    return GroundTruth(executive.world).object_pose("suction_tool").position


def test_the_tool_is_taken_from_its_slot_and_carried_in_the_jaws(tmp_path):
    executive, result = _run(tmp_path, "  sequence:\n    - navigate: {to: tool_stand}\n"
                             "    - change_tool: {tool: suction}\n")
    assert result.status == "success", result.failures
    ctx = executive.context
    assert ctx.tool == "suction"
    tcp = ctx.robot.tcp_pose()[0]
    # it hangs from the jaws, which hold its handle 2 cm below the top (0.11 m above its bottom)
    np.testing.assert_allclose(_tool(executive), tcp - [0.0, 0.0, 0.09], atol=0.01)
    assert np.linalg.norm(_tool(executive)[:2] - SLOT) > 0.1  # away from the stand
    assert ctx.robot.gripper_width() == pytest.approx(0.04, abs=0.005)  # on the handle
    assert "suction_tool" in ctx.motion.checker.attached
    assert "suction_tool" not in [o.name for o in ctx.motion.checker.obstacles]


def test_the_tool_is_set_back_in_its_slot(tmp_path):
    executive, result = _run(tmp_path, "  sequence:\n    - navigate: {to: tool_stand}\n"
                             "    - change_tool: {tool: suction}\n"
                             "    - change_tool: {tool: gripper}\n", limit=150)
    assert result.status == "success", result.failures
    ctx = executive.context
    assert ctx.tool == "gripper" and not ctx.motion.checker.attached
    pos = _tool(executive)
    assert pos[2] == pytest.approx(SURFACE, abs=0.003)  # standing on the stand, upright
    assert np.linalg.norm(pos[:2] - SLOT) < 0.02
    assert "suction_tool" in [o.name for o in ctx.motion.checker.obstacles]


def test_grasping_needs_the_gripper(tmp_path):
    _, result = _run(tmp_path, "  sequence:\n    - navigate: {to: tool_stand}\n"
                             "    - change_tool: {tool: suction}\n"
                             "    - grasp: {object: red_cup}\n")
    assert result.failures[-1]["reason"] == ("the suction tool is mounted: grasping needs the "
                                             "gripper (change_tool first)")


def test_away_from_the_stand_or_an_unknown_tool_fails_with_the_reason(tmp_path):
    executive, result = _run(tmp_path, "  change_tool: {tool: suction}\n")
    assert "not at the tool stand: navigate to tool_stand first" in result.failures[-1]["reason"]
    assert executive.context.tool == "gripper"
    # a name read from the blackboard is checked when the skill starts (a literal one at load)
    _, result = _run(tmp_path, "  sequence:\n    - set: {key: t, value: welder}\n"
                     "    - change_tool: {tool: \"{t}\"}\n")
    assert "unknown tool 'welder'; tools are: gripper, suction" in result.failures[-1]["reason"]


def test_an_unknown_tool_is_refused_at_load(tmp_path):
    with pytest.raises(ConfigError, match=r"t.tree:3:23: unknown tool 'welder'; tools are: "
                                          r"gripper, suction"):
        _run(tmp_path, "  change_tool: {tool: welder}\n")


def test_a_slot_for_the_robots_own_tool_is_an_error(tmp_path):
    cell = load_scene_spec("cell").config_path
    text = cell.read_text().replace("    suction: {at:", "    gripper: {at:")
    (tmp_path / "cell.yaml").write_text(text)
    for f in cell.parent.iterdir():
        if f.name != "cell.yaml":
            (tmp_path / f.name).write_bytes(f.read_bytes())
    with pytest.raises(ConfigError, match="'gripper' is the robot's own tool: it has no slot"):
        load_scene_spec(str(tmp_path / "cell.yaml"))


def test_a_take_tried_again_after_a_failed_one_does_not_lose_the_docked_tool():
    # a failed take leaves the docked tool out of the planning scene; the next try (a retry, a
    # work order given to the robot again) must not fail on taking it out again
    from flexbt.builtin_skills.change_tool import ChangeTool

    from flexbt.sim.world import World
    from flexbt.trees.context import skill_context

    ctx = skill_context(World())
    skill = ChangeTool(tool="suction")
    skill.setup(context=ctx)
    names = lambda: [o.name for o in ctx.motion.checker.obstacles]  # noqa: E731
    assert "suction_tool" in names()
    skill._undock("suction_tool")
    skill._undock("suction_tool")
    assert "suction_tool" not in names()
    skill._dock("suction")
    skill._dock("suction")
    assert names().count("suction_tool") == 1
