"""The layers of docs/architecture.md hold: imports point down, ground truth stays with the
scorers, and no module or function outgrows a newcomer's reading."""

import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# a unit may import from its own rank or a lower one (docs/architecture.md, "Layers")
RANK = {
    "flexbt": 0, "errors": 0, "yamlio": 0, "config": 0, "paths": 0, "seeds": 0, "events": 0,
    "robot": 1, "scene": 1,
    "sim": 2,
    "motion": 3, "perception": 3, "fleet": 3, "safety": 3,
    "skill": 4,
    "skills": 5, "builtin_skills": 5,
    "trees": 6,
    "record": 7, "language": 7,
    "running": 8, "shell": 8, "testing": 8, "bench": 8, "orders": 8,
    "cli": 9, "__main__": 9,
}
# ground truth is for expectations, benchmarks and tests: never for skills or perception
TRUTH = "flexbt.sim.truth"
TRUTH_READERS = {"trees", "testing", "bench", "cli"}
# what of the simulator the lower layers may hold: a robot's handle and its readings' types
SIM_FOR_PERCEPTION = {"flexbt.sim.state", "flexbt.sim.robot_handle"}


def _sources() -> list[Path]:
    return sorted([*(ROOT / "flexbt").rglob("*.py"), *(ROOT / "skills").glob("*.py")])


def _unit(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("").parts
    if rel[0] == "skills":
        return "skills"
    return rel[1] if len(rel) > 1 else "flexbt"


def _imports(path: Path) -> list[tuple[str, int]]:
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out += [(node.module, node.lineno)]
        elif isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
    return [(m, line) for m, line in out if m == "flexbt" or m.startswith(("flexbt.", "skills"))]


def _target(module: str) -> str:
    parts = module.split(".")
    if parts[0] == "skills":
        return "skills"
    return parts[1] if len(parts) > 1 else "flexbt"


def _crossings() -> list[str]:
    bad = []
    for path in _sources():
        unit = _unit(path)
        for module, line in _imports(path):
            target = _target(module)
            where = f"{path.relative_to(ROOT)}:{line}: {unit} imports {module}"
            if target not in RANK:
                bad.append(f"{where} (a unit with no layer: add it to RANK and the doc)")
            elif RANK[target] > RANK[unit]:
                bad.append(f"{where} (a higher layer)")
            elif module.startswith(TRUTH) and unit not in TRUTH_READERS:
                bad.append(f"{where} (ground truth)")
            elif unit in ("perception", "skill", "skills") and target == "sim" and \
                    module not in SIM_FOR_PERCEPTION:
                bad.append(f"{where} (the simulator itself)")
            elif module == "skills" or module.startswith("skills."):
                bad.append(f"{where} (no top-level 'skills' package is installed)")
    return bad


def test_imports_point_down_the_layers():
    assert _crossings() == []


def test_the_layer_check_fails_on_a_crossing(tmp_path, monkeypatch):
    # a skill that reads ground truth, and motion that imports a skill: both are caught
    fake = tmp_path / "flexbt" / "motion"
    fake.mkdir(parents=True)
    (fake / "bad.py").write_text("from flexbt.skill import Skill\n")
    skills = tmp_path / "skills"
    skills.mkdir()
    (skills / "peek.py").write_text("from flexbt.sim.truth import GroundTruth\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    found = _crossings()
    assert any("motion imports flexbt.skill (a higher layer)" in b for b in found), found
    assert any("skills imports flexbt.sim.truth" in b for b in found), found


def _functions(tree: ast.AST):
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield node


MAX_FILE_LINES, MAX_FUNCTION_LINES = 600, 80


def test_no_source_file_or_function_is_too_long():
    long_files, long_functions = [], []
    for path in _sources():
        text = path.read_text(encoding="utf-8")
        rel = path.relative_to(ROOT)
        if text.count("\n") > MAX_FILE_LINES:
            long_files.append(f"{rel}: {text.count(chr(10))} lines")
        for fn in _functions(ast.parse(text)):
            length = fn.end_lineno - fn.lineno + 1
            if length > MAX_FUNCTION_LINES:
                long_functions.append(f"{rel}:{fn.lineno} {fn.name}: {length} lines")
    assert long_files == [] and long_functions == []


def test_every_public_class_says_what_it_is_for():
    missing = [f"{path.relative_to(ROOT)}:{node.lineno} {node.name}" for path in _sources()
               for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
               if isinstance(node, ast.ClassDef) and not node.name.startswith("_")
               and ast.get_docstring(node) is None]
    assert missing == []
