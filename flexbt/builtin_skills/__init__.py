"""flexbt's built-in skills: the modules of the top-level ``skills/`` folder, imported as
``flexbt.builtin_skills.<module>`` (no top-level ``skills`` import name is installed).

They are registered like any other package's skills, through the ``flexbt.skills`` entry-point
group (``pyproject.toml``). A built-in skill is one module in ``skills/`` and one entry there.
"""

from flexbt.paths import skills_dir

__path__ = [str(skills_dir())]  # a package whose modules live in skills/ (or _data/skills)
