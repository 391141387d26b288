"""Blackboard references: "{key}" parameters read what an earlier skill wrote."""

from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


def _run(tmp_path, tree):
    path = tmp_path / "bb.tree"
    path.write_text(f"mission: {{time_limit: 60}}\ntree:\n{tree}")
    return Executive(load_mission(path)).run()


def test_perceive_writes_what_grasp_reads(tmp_path):
    result = _run(tmp_path, "  sequence:\n    - set: {key: station, value: station_a}\n"
                  "    - navigate: {to: \"{station}\"}\n"
                  "    - perceive: {cls: cylinder, as: target}\n"
                  "    - grasp: {object: \"{target}\"}\n")
    assert result.status == "success", result.failures


def test_reading_an_unwritten_key_fails_with_the_reason(tmp_path):
    result = _run(tmp_path, "  navigate: {to: \"{nowhere}\"}\n")
    assert result.status == "failure"
    assert "nothing has written 'nowhere' yet" in result.failures[-1]["reason"]


def test_a_value_of_the_wrong_type_is_refused_when_read(tmp_path):
    result = _run(tmp_path, "  sequence:\n    - set: {key: t, value: long}\n"
                  "    - wait: {seconds: \"{t}\"}\n")
    assert "blackboard 't'" in result.failures[-1]["reason"]
    assert "must be a float" in result.failures[-1]["reason"]


def test_skills_register_the_keys_they_read_and_write(tmp_path):
    # through blackboard clients: py_trees knows who writes and who reads each key
    import py_trees

    path = tmp_path / "bb.tree"
    path.write_text("tree:\n  sequence:\n    - set: {key: station, value: station_a}\n"
                    "    - navigate: {to: \"{station}\"}\n")
    executive = Executive(load_mission(path))
    nodes = {n.name: n for n in executive.tree.root.iterate()}
    meta = py_trees.blackboard.Blackboard.metadata["/station"]
    assert meta.write == {nodes["set"].blackboard.id()}
    assert meta.read == {nodes["navigate"].blackboard.id()}
