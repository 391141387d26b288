"""TaskType: a kind of order step, a ``.tree`` template under ``trees/tasks/`` with parameters.

```yaml
task:
  doc: pick an object up where it is and put it on or in a place
  params:
    object: {names: object}
    to: {names: place}
  end_effectors: [gripper]   # the tools it works with (default: any)
tree: {sequence: [...]}      # ${object}, ${to}, and ${at}: where the object is now
```
A factory adds a step type by adding a file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, UnknownNameError
from flexbt.paths import robots_dir

NAME_KINDS = ("object", "place", "location", "tool")
GIVEN = ("at",)  # what the cell fills in: where the step's object is now


def tasks_dir() -> Path:
    """The built-in step types: ``trees/tasks/``."""
    return robots_dir().parent / "trees" / "tasks"


@dataclass(frozen=True)
class TaskParam:
    """A step parameter: what it names, and its default (None: required)."""

    name: str
    names: str
    default: str | None = None


@dataclass(frozen=True)
class TaskType:
    """One step type: its template file, parameters and the tools it works with."""

    name: str
    path: Path
    doc: str
    params: dict[str, TaskParam] = field(default_factory=dict)
    end_effectors: tuple[str, ...] = ()   # () : any

    @property
    def uses_object(self) -> bool:
        return "object" in self.params


def load_task(path: Path) -> TaskType:
    data = yamlio.load(path)
    top = Section(data, "task file", str(path))
    top.check_keys(("task", "tree"))
    if not top.has("tree"):
        raise ConfigError(f"{path}:1:1: a step type needs 'tree:' (its template)")
    sec = Section(top.mapping("task"), "task", str(path))
    sec.check_keys(("doc", "params", "end_effectors"))
    params = {}
    for name, spec in Section(sec.mapping("params", {}), "task.params", str(path)).data.items():
        one = Section(spec, f"task.params.{name}", str(path))
        one.check_keys(("names", "default"))
        kind = one.str("names")
        if kind not in NAME_KINDS:
            raise one.error("names", str(UnknownNameError("kind of name", kind, NAME_KINDS)))
        params[str(name)] = TaskParam(str(name), kind, one.str("default") if one.has("default")
                                      else None)
    return TaskType(path.stem, path, sec.str("doc", ""), params,
                    sec.strs("end_effectors", ()))


def load_tasks(folder: Path | None = None) -> dict[str, TaskType]:
    folder = folder or tasks_dir()
    return {p.stem: load_task(p) for p in sorted(Path(folder).glob("*.tree"))}


def step_tree_text(task: TaskType, values: dict[str, Any], name: str, scene: str) -> str:
    """A one-step mission that includes the task's template with the step's values."""
    import json

    return json.dumps({"mission": {"name": name, "scene": scene},
                       "tree": {"include": {"file": str(task.path.resolve()),
                                            "params": values}}})
