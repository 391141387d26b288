"""A shift file: the orders a cell works through, each arriving at a time of the shift.

```yaml
orders:                 # all at the start of the shift
  - {id: WO-1, priority: 5, steps: [{seq: 1, type: pick_and_place, object: red_cup, to: tray}]}
arrivals:               # or later: a rush order 40 s in
  - {at_s: 40, order: {id: WO-9, priority: 10, steps: [...]}}
```
Checked before anything moves: each order field by field (the errors name the file, line and
field), the ids unique, every ``depends_on`` an order of the shift, and no dependency cycle.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError
from flexbt.orders.order import Order, OrderChecker, OrderError, dependency_cycle


def read_shift(path: str | Path, checker: OrderChecker) -> list[tuple[float, Order]]:
    """``(arrival s, order)`` pairs, in arrival order."""
    path = Path(path)
    top = Section(yamlio.load(path), "shift", str(path))
    top.check_keys(("orders", "arrivals"))
    items: list[tuple[float, Any, str]] = []
    for i, body in enumerate(top.raw("orders", []) or []):
        items.append((0.0, body, yamlio.where(top.data["orders"], i) or str(path)))
    for i, entry in enumerate(top.raw("arrivals", []) or []):
        where = yamlio.where(top.data["arrivals"], i) or str(path)
        sec = Section(entry, f"arrivals[{i}]", where)
        sec.check_keys(("at_s", "order"))
        at = sec.number("at_s", 0.0)
        if at < 0:
            raise sec.error("at_s", f"seconds into the shift, >= 0, got {at}")
        items.append((at, sec.raw("order"), where))
    if not items:
        raise ConfigError(f"{path}:1:1: a shift has 'orders:' (at its start) or 'arrivals:' "
                          "(each {at_s, order})")
    orders: dict[str, Order] = {}
    out = []
    for at, body, where in items:
        try:
            order = checker.check(yamlio.plain(body))
        except OrderError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        if order.id in orders:
            raise ConfigError(f"{where}: id: order '{order.id}' appears twice in the shift")
        orders[order.id] = order
        out.append((at, order))
    for order in orders.values():
        for dep in order.depends_on:
            if dep not in orders:
                raise ConfigError(f"{path}: order '{order.id}' depends_on '{dep}', which is not "
                                  f"in the shift; orders are: {', '.join(orders)}")
    cycle = dependency_cycle({oid: o.depends_on for oid, o in orders.items()})
    if cycle:
        raise ConfigError(f"{path}: depends_on makes a cycle: {' -> '.join(cycle)}; remove one "
                          "of these dependencies")
    return sorted(out, key=lambda a: a[0])
