"""SkillRegistry: the skills of the ``flexbt.skills`` entry points (flexbt's own among them) and
the user's (``--skills DIR``).

Entry-point group ``flexbt.skills``: each entry names a module whose ``SKILLS`` lists Skill classes.
"""

from __future__ import annotations

import importlib.util
from importlib.metadata import entry_points
from pathlib import Path
from types import ModuleType

from flexbt.errors import ConfigError, UnknownNameError

ENTRY_POINT_GROUP = "flexbt.skills"


BUILTIN = "flexbt.builtin_skills."  # the entry points of flexbt's own skills (skills/)


class SkillRegistry:
    """The skills a mission may name, with where each came from (built-in, an entry point, a
    ``--skills`` folder)."""

    def __init__(self) -> None:
        self.skills: dict[str, type] = {}
        self.origin: dict[str, str] = {}

    @classmethod
    def default(cls, extra_dirs: tuple[Path, ...] = ()) -> SkillRegistry:
        """Every entry point of the ``flexbt.skills`` group (flexbt's own first), then the
        folders given."""
        reg = cls()
        found = sorted(entry_points(group=ENTRY_POINT_GROUP),
                       key=lambda ep: (not ep.value.startswith(BUILTIN), ep.name))
        if not any(ep.value.startswith(BUILTIN) for ep in found):
            raise ConfigError("flexbt's built-in skills are not registered (its entry points "
                              "are missing): reinstall it, e.g. python3 -m pip install -e .")
        for ep in found:
            builtin = ep.value.startswith(BUILTIN)
            reg.add_module(ep.load(), "built-in" if builtin else f"entry point {ep.name}")
        for d in extra_dirs:
            reg.add_dir(Path(d))
        return reg

    def add_module(self, module: ModuleType, origin: str) -> None:
        for skill in getattr(module, "SKILLS", []):
            if skill.NAME in self.skills and self.origin[skill.NAME] != origin:
                raise ConfigError(f"skill '{skill.NAME}' from {origin} is already defined by "
                                  f"{self.origin[skill.NAME]}")
            self.skills[skill.NAME] = skill
            self.origin[skill.NAME] = origin

    def add_dir(self, folder: Path) -> None:
        if not folder.is_dir():
            raise ConfigError(f"--skills {folder}: not a folder")
        for path in sorted(folder.glob("*.py")):
            spec = importlib.util.spec_from_file_location(f"flexbt_user_skills.{path.stem}", path)
            if spec is None or spec.loader is None:
                continue
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)  # the user's own skill code, as a plugin
            self.add_module(module, str(path))

    def get(self, name: str) -> type:
        if name not in self.skills:
            raise UnknownNameError("skill", name, self.skills)
        return self.skills[name]
