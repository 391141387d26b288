"""JUnit XML for CI systems: one test suite per mission, one test case per seed."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

from flexbt.testing.trial import TrialResult


def write_junit(results: list[TrialResult], path: str | Path) -> None:
    by_mission: dict[str, list[TrialResult]] = defaultdict(list)
    for r in results:
        by_mission[r.mission].append(r)
    root = ET.Element("testsuites", name="flexbt", tests=str(len(results)),
                      failures=str(sum(not r.ok for r in results)))
    for mission, rs in by_mission.items():
        suite = ET.SubElement(root, "testsuite", name=mission, tests=str(len(rs)),
                              failures=str(sum(not r.ok for r in rs)), errors="0",
                              time=f"{sum(r.wall_time_s for r in rs):.3f}")
        for r in rs:
            case = ET.SubElement(suite, "testcase", classname=r.name, name=f"seed {r.seed}",
                                 time=f"{r.wall_time_s:.3f}", file=mission)
            if not r.ok:
                failure = ET.SubElement(case, "failure", type=r.failure_class,
                                        message=f"{r.failure_class}: {r.reason}"[:500])
                failure.text = r.reason
                if r.recording:
                    out = ET.SubElement(case, "system-out")
                    out.text = f"recording: {r.recording}\nreplay: flexbt replay {r.recording}"
                    if r.picture:  # Jenkins' and GitLab's attachment convention
                        out.text += f"\npicture: {r.picture}\n[[ATTACHMENT|{r.picture}]]"
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
