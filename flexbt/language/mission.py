"""Steps to a mission: the ``.tree`` YAML that ``flexbt run`` runs, and the loaded tree."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from flexbt.errors import FlexbtError
from flexbt.language.parse import Step


def tree_spec(steps: list[Step]) -> dict[str, Any]:
    """The ``tree:`` section: one skill, or a sequence of them."""
    nodes = [{s.skill: dict(s.args)} for s in steps]
    return nodes[0] if len(nodes) == 1 else {"sequence": nodes}


def mission_text(steps: list[Step], command: str, robot: str, scene: str, seed: int,
                 name: str = "command", time_limit: float = 600.0) -> str:
    body = {"mission": {"name": name, "robot": robot, "scene": scene, "seed": seed,
                        "time_limit": time_limit},
            "tree": tree_spec(steps)}
    header = f"# {command.strip()}\n# (made by flexbt from that command)\n"
    return header + yaml.safe_dump(body, sort_keys=False, allow_unicode=True)


def save_mission(path: str | Path, text: str) -> Path:
    path = Path(path)
    if path.suffix != ".tree":
        raise FlexbtError(f"{path}: a mission file ends in .tree")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path
