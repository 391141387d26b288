"""pytest plugin: ``.tree`` missions with ``expect:`` are collected as test items, one per seed,
so ``pytest trees/`` runs them. Registered through the ``pytest11`` entry point.

Options: ``--flexbt-seeds N..M`` (instead of each mission's seeds), ``--flexbt-record DIR``
(where a failure's recording is kept; default: the test's tmp folder).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("flexbt")
    group.addoption("--flexbt-seeds", default=None,
                    help="run each .tree mission over these seeds (N, N..M or N,M,...)")
    group.addoption("--flexbt-record", default=None, metavar="DIR",
                    help="keep the recordings of failed missions here")


def pytest_collect_file(parent: pytest.Collector, file_path: Path) -> pytest.Collector | None:
    if file_path.suffix == ".tree":
        from flexbt.testing.campaign import has_expectations

        if has_expectations(file_path):
            return MissionFile.from_parent(parent, path=file_path)
    return None


class MissionFile(pytest.File):
    """A .tree file with expectations, collected by pytest as one item per seed."""
    def collect(self):  # type: ignore[override]
        from flexbt.errors import FlexbtError
        from flexbt.seeds import parse_seeds
        from flexbt.testing.campaign import mission_seeds

        option = self.config.getoption("--flexbt-seeds")
        try:
            seeds = parse_seeds(option) if option else mission_seeds(self.path)
        except (ValueError, FlexbtError) as exc:
            raise self.CollectError(str(exc)) from None
        for seed in seeds:
            yield MissionItem.from_parent(self, name=f"seed{seed}", seed=seed)


class MissionFailed(Exception):
    """A mission trial that failed (pytest reports its reason)."""

    pass


class MissionItem(pytest.Item):
    """One mission at one seed, run as a pytest test."""
    def __init__(self, *, seed: int, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.seed = seed
        self.result = None

    def runtest(self) -> None:
        from flexbt.testing.trial import Trial, run_trial

        folder = self.config.getoption("--flexbt-record")
        if folder is None:
            folder = str(self.config._tmp_path_factory.mktemp("flexbt"))
        self.result = run_trial(Trial(str(self.path), self.seed, folder))
        if not self.result.ok:
            raise MissionFailed(self.result)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style=None) -> str:
        if isinstance(excinfo.value, MissionFailed) and self.result is not None:
            r = self.result
            lines = [f"mission {r.name} (seed {r.seed}) failed [{r.failure_class}]: {r.reason}"]
            for e in r.expectations:
                lines.append(f"  {'ok' if e['ok'] else 'FAILED'} {e['expectation']}: "
                             f"{e['measured']}")
            if r.recording:
                lines.append(f"recording: {r.recording}  (flexbt replay {r.recording})")
            return "\n".join(lines)
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, f"{self.path.name}[seed {self.seed}]"
