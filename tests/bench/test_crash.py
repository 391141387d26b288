"""``flexbt bench crash``: a served shift killed and restarted loses no order."""

import pytest

from flexbt.bench.crash import CrashOptions, bench_crash, shift_orders
from flexbt.errors import FlexbtError

SHIFT = """orders:
  - {id: C-1, steps: [{seq: 1, type: quality_inspection, object: red_box}]}
  - {id: C-2, depends_on: [C-1], steps: [{seq: 1, type: quality_inspection, object: red_box}]}
arrivals:
  - {at_s: 30, order: {id: C-3, priority: 10, steps: [{seq: 1, type: quality_inspection,
                                                       object: red_box}]}}
"""


def test_a_killed_shift_loses_no_order_and_completes_none_twice(tmp_path):
    shift = tmp_path / "shift.yaml"
    shift.write_text(SHIFT)
    out = bench_crash(CrashOptions(kills=1, work_s=(0.5, 1.0), finish_s=120.0), shift)
    assert out["orders"] == out["accepted"] == 3
    assert out["lost"] == 0 and out["duplicated"] == 0
    assert out["completed"] + out["failed"] == 3


def test_the_shift_file_gives_its_orders_and_its_arrivals(tmp_path):
    shift = tmp_path / "shift.yaml"
    shift.write_text(SHIFT)
    assert [o["id"] for o in shift_orders(shift)] == ["C-1", "C-2", "C-3"]


def test_options_are_checked():
    with pytest.raises(FlexbtError, match="kills >= 0"):
        CrashOptions(kills=-1)
    with pytest.raises(FlexbtError, match="work_s"):
        CrashOptions(work_s=(2.0, 1.0))
