"""change_tool at the cell's tool stand."""

from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


def _run(tmp_path, tree):
    path = tmp_path / "t.tree"
    path.write_text(f"mission: {{time_limit: 90}}\ntree:\n{tree}")
    executive = Executive(load_mission(path))
    return executive, executive.run()


def test_the_new_tool_is_mounted(tmp_path):
    executive, result = _run(tmp_path, "  sequence:\n    - navigate: {to: tool_stand}\n"
                             "    - change_tool: {tool: suction}\n")
    assert result.status == "success", result.failures
    assert executive.context.tool == "suction"


def test_away_from_the_stand_or_an_unknown_tool_fails_with_the_reason(tmp_path):
    executive, result = _run(tmp_path, "  change_tool: {tool: suction}\n")
    assert "not at the tool stand: navigate to tool_stand first" in result.failures[-1]["reason"]
    assert executive.context.tool == "gripper"
    _, result = _run(tmp_path, "  change_tool: {tool: welder}\n")
    assert "unknown tool 'welder'; tools are: gripper, suction" in result.failures[-1]["reason"]
