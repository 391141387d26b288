"""Fixtures for the trees' tests."""

import pytest

from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


@pytest.fixture()
def pick(tmp_path):
    """``pick(obj, seed=None, then="")``: an executive for navigate to station A, perceive and
    grasp ``obj`` (then the steps in ``then``, YAML list items), not yet run."""

    def make(obj: str, seed: int | None = None, then: str = "") -> Executive:
        head = f"mission: {{seed: {seed}, time_limit: 60}}\n" if seed is not None else ""
        path = tmp_path / "pick.tree"
        path.write_text(f"{head}tree:\n  sequence:\n    - navigate: {{to: station_a}}\n"
                        f"    - perceive: {{object: {obj}}}\n    - grasp: {{object: {obj}}}\n"
                        f"{then}")
        return Executive(load_mission(path))

    return make
