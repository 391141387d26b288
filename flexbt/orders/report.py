"""The figures of a shift, from the durable queue's events and the cell's log."""

from __future__ import annotations

from typing import Any

from flexbt.orders.queue import OrderQueue


def order_line(order: dict[str, Any]) -> str:
    """One order as a line: its id, priority, state, each step's state and robot, the reason."""
    steps = ", ".join(f"{s['seq']} {s['type']} {s['state']}" +
                      (f" ({s['robot']})" if s["robot"] else "") for s in order["steps"])
    reason = f"  {order['reason']}" if order.get("reason") else ""
    return f"{order['id']} (priority {order['priority']}): {order['state']}  [{steps}]{reason}"


def dependency_violations(queue: OrderQueue) -> int:
    """Steps that ran before what they wait for had completed: an earlier step of their order,
    or an order they depend on."""
    events = queue.events()
    done: dict[tuple[str, int | None], float] = {}
    order_done: dict[str, float] = {}
    bad = 0
    for e in events:
        key = (e["order_id"], e["seq"])
        if e["state"] == "completed" and e["seq"] is not None:
            done[key] = e["time"]
        if e["state"] == "running" and e["seq"] is not None:
            order = queue.order(e["order_id"])
            earlier = [s["seq"] for s in order["steps"] if s["seq"] < e["seq"]]
            bad += sum(1 for s in earlier if (e["order_id"], s) not in done)
            bad += sum(1 for d in order["depends_on"] if d not in order_done)
        if e["state"] == "completed":
            order = queue.order(e["order_id"])
            if all((e["order_id"], s["seq"]) in done for s in order["steps"]):
                order_done.setdefault(e["order_id"], e["time"])
    return bad


def shift_report(queue: OrderQueue, log: Any, robots: list[str]) -> dict[str, Any]:
    """``{"orders", "completed", "failed", "makespan_s", "dependency_violations",
    "priority_inversions", "tool_changes", "robot_utilization", "per_order"}``."""
    orders = queue.orders()
    events = queue.events()
    ended = [e["time"] for e in events if e["state"] in ("completed", "failed", "cancelled")]
    makespan = max(ended, default=0.0)
    per_order = []
    for o in orders:
        mine = [e for e in events if e["order_id"] == o["id"]]
        started = min((e["time"] for e in mine if e["state"] == "running"), default=None)
        per_order.append({"id": o["id"], "priority": o["priority"], "state": o["state"],
                          "reason": o["reason"], "submitted_s": round(o["submitted"], 2),
                          "started_s": None if started is None else round(started, 2),
                          "ended_s": round(o["updated"], 2) if o["state"] in
                          ("completed", "failed", "cancelled") else None,
                          "robots": sorted({s["robot"] for s in o["steps"] if s["robot"]}),
                          "attempts": sum(s["attempts"] for s in o["steps"])})
    rush = [{"id": o["id"], "waited_s": round(o["started_s"] - o["submitted_s"], 2),
             **getattr(log, "rush", {}).get(o["id"], {})}
            for o in per_order if o["priority"] >= 10 and o["started_s"] is not None]
    return {"orders": len(orders), "rush": rush,
            "completed": sum(o["state"] == "completed" for o in orders),
            "failed": sum(o["state"] == "failed" for o in orders),
            "makespan_s": round(makespan, 2),
            "dependency_violations": dependency_violations(queue),
            "priority_inversions": log.priority_inversions,
            "tool_changes": log.tool_changes,
            "robot_utilization": {r: round(log.busy_s.get(r, 0.0) / makespan, 3)
                                  if makespan else 0.0 for r in robots},
            "out_of_service": dict(log.out_of_service),
            "per_order": per_order}
