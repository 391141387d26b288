"""OrderQueue: orders, their steps, every state change and each result, durable in SQLite.

WAL journal, full sync: an order is on disk before ``submit`` returns, so a crash loses no accepted
order. The states are ISA-95's job states: stored, dispatched, running, completed, failed,
cancelled. A step's order of work: stored -> dispatched (to a robot) -> running -> completed, or
failed (retried: back to stored, up to a limit). On a restart, steps that were dispatched or
running go back to stored and run again from the start of the step (see :meth:`recover`).
"""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path
from typing import Any

from flexbt.errors import FlexbtError
from flexbt.orders.order import Order, OrderStep, body_digest

STATES = ("stored", "dispatched", "running", "completed", "failed", "cancelled")
ENDED = ("completed", "failed", "cancelled")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS orders (
  id TEXT PRIMARY KEY, digest TEXT NOT NULL, body TEXT NOT NULL, priority INTEGER NOT NULL,
  due_s REAL, depends_on TEXT NOT NULL, submitted REAL NOT NULL, state TEXT NOT NULL,
  updated REAL NOT NULL, reason TEXT NOT NULL DEFAULT '');
CREATE TABLE IF NOT EXISTS steps (
  order_id TEXT NOT NULL REFERENCES orders(id), seq INTEGER NOT NULL, type TEXT NOT NULL,
  vals TEXT NOT NULL, end_effector TEXT, state TEXT NOT NULL, robot TEXT,
  attempts INTEGER NOT NULL DEFAULT 0, reasons TEXT NOT NULL DEFAULT '[]',
  updated REAL NOT NULL, PRIMARY KEY (order_id, seq));
CREATE TABLE IF NOT EXISTS events (
  id INTEGER PRIMARY KEY AUTOINCREMENT, time REAL NOT NULL, order_id TEXT NOT NULL,
  seq INTEGER, state TEXT NOT NULL, robot TEXT, detail TEXT NOT NULL DEFAULT '');
"""


class OrderConflict(FlexbtError):
    """An order id already taken by a different body."""


class OrderQueue:
    """The durable queue at ``path`` (``:memory:`` for a throwaway one)."""

    def __init__(self, path: str | Path = ":memory:") -> None:
        if str(path) != ":memory:":
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        self.path = str(path)
        self.db = sqlite3.connect(self.path, isolation_level=None, check_same_thread=False)
        self.db.row_factory = sqlite3.Row
        self.db.execute("PRAGMA journal_mode=WAL")
        self.db.execute("PRAGMA synchronous=FULL")
        self.db.executescript(_SCHEMA)
        self.version = 0  # counts the changes (each is an event): readers skip re-reading

    def close(self) -> None:
        self.db.close()

    # --- orders -----------------------------------------------------------------------------------
    def submit(self, order: Order, now: float) -> bool:
        """Store the order (True), or find it stored with the same body (False: an idempotent
        repeat); the same id with another body is an :class:`OrderConflict`."""
        row = self.db.execute("SELECT digest FROM orders WHERE id = ?", (order.id,)).fetchone()
        if row is not None:
            if row["digest"] != order.digest:
                raise OrderConflict(f"order '{order.id}' exists with a different body; give "
                                    "the new order another id")
            return False
        with self._tx():
            self.db.execute(
                "INSERT INTO orders VALUES (?, ?, ?, ?, ?, ?, ?, 'stored', ?, '')",
                (order.id, order.digest, json.dumps(order.body), order.priority, order.due_s,
                 json.dumps(list(order.depends_on)), now, now))
            for step in order.steps:
                self.db.execute(
                    "INSERT INTO steps (order_id, seq, type, vals, end_effector, state, "
                    "updated) VALUES (?, ?, ?, ?, ?, 'stored', ?)",
                    (order.id, step.seq, step.type, json.dumps(step.values), step.end_effector,
                     now))
            self._event(now, order.id, None, "stored", None, f"priority {order.priority}")
        return True

    def order(self, oid: str) -> dict[str, Any] | None:
        row = self.db.execute("SELECT * FROM orders WHERE id = ?", (oid,)).fetchone()
        if row is None:
            return None
        steps = self.db.execute("SELECT * FROM steps WHERE order_id = ? ORDER BY seq",
                                (oid,)).fetchall()
        return {"id": row["id"], "priority": row["priority"], "due_s": row["due_s"],
                "depends_on": json.loads(row["depends_on"]), "state": row["state"],
                "submitted": row["submitted"], "updated": row["updated"],
                "reason": row["reason"], "steps": [_step_json(s) for s in steps]}

    def orders(self, state: str | None = None) -> list[dict[str, Any]]:
        if state is not None and state not in STATES:
            raise FlexbtError(f"unknown state '{state}'; states are: {', '.join(STATES)}")
        ids = [r["id"] for r in self.db.execute(
            "SELECT id FROM orders" + (" WHERE state = ?" if state else "") +
            " ORDER BY submitted, id", (state,) if state else ())]
        return [self.order(i) for i in ids]  # type: ignore[misc]

    def set_priority(self, oid: str, priority: int, now: float) -> None:
        with self._tx():
            self.db.execute("UPDATE orders SET priority = ?, updated = ? WHERE id = ?",
                            (priority, now, oid))
            self._event(now, oid, None, self._state(oid), None, f"priority {priority}")

    def cancel(self, oid: str, now: float) -> bool:
        """Cancel an order not yet ended (its steps not yet running stay undone)."""
        if self._state(oid) in ENDED:
            return False
        with self._tx():
            self.db.execute("UPDATE orders SET state = 'cancelled', updated = ? WHERE id = ?",
                            (now, oid))
            self.db.execute("UPDATE steps SET state = 'cancelled', updated = ? WHERE order_id = ? "
                            "AND state = 'stored'", (now, oid))
            self._event(now, oid, None, "cancelled", None, "")
        return True

    def _state(self, oid: str) -> str:
        row = self.db.execute("SELECT state FROM orders WHERE id = ?", (oid,)).fetchone()
        if row is None:
            raise FlexbtError(f"no order '{oid}'")
        return row["state"]

    # --- steps ------------------------------------------------------------------------------------
    def ready(self) -> list[tuple[dict[str, Any], OrderStep]]:
        """Steps that may start now: stored, of a live order, after its earlier steps, after the
        orders it depends on completed. Highest priority first, then the oldest."""
        done = {r["id"] for r in self.db.execute("SELECT id FROM orders WHERE state = "
                                                 "'completed'")}
        out = []
        for row in self.db.execute("SELECT * FROM orders WHERE state IN ('stored', 'dispatched',"
                                   " 'running') ORDER BY priority DESC, submitted, id"):
            if any(d not in done for d in json.loads(row["depends_on"])):
                continue
            step = self.db.execute("SELECT * FROM steps WHERE order_id = ? AND state != "
                                   "'completed' ORDER BY seq LIMIT 1", (row["id"],)).fetchone()
            if step is not None and step["state"] == "stored":
                out.append((dict(row), OrderStep(step["seq"], step["type"],
                                                 json.loads(step["vals"]),
                                                 step["end_effector"])))
        return out

    def waiting(self) -> list[tuple[dict[str, Any], OrderStep, list[tuple[str, int]]]]:
        """Steps of live orders that may not start yet, each with the steps it waits for (its
        order's earlier steps not completed, those of the orders it depends on)."""
        live = {r["id"]: dict(r) for r in self.db.execute(
            "SELECT * FROM orders WHERE state IN ('stored', 'dispatched', 'running')")}
        left: dict[str, list[sqlite3.Row]] = {}
        for step in self.db.execute("SELECT * FROM steps WHERE state NOT IN ('completed', "
                                    "'failed', 'cancelled') ORDER BY order_id, seq"):
            left.setdefault(step["order_id"], []).append(step)
        ready = {(o["id"], st.seq) for o, st in self.ready()}
        out = []
        for oid, row in live.items():
            deps = [(d, st["seq"]) for d in json.loads(row["depends_on"])
                    for st in left.get(d, [])]
            for k, step in enumerate(left.get(oid, [])):
                if step["state"] != "stored" or (oid, step["seq"]) in ready:
                    continue
                needs = [(oid, st["seq"]) for st in left[oid][:k]] + deps
                out.append((row, OrderStep(step["seq"], step["type"], json.loads(step["vals"]),
                                           step["end_effector"]), needs))
        return out

    def step_state(self, oid: str, seq: int, state: str, now: float, robot: str | None = None,
                   detail: str = "") -> None:
        """A step's change of state (and its order's: running with its first step, completed
        with its last, failed with any)."""
        if state not in STATES:
            raise FlexbtError(f"unknown state '{state}'; states are: {', '.join(STATES)}")
        with self._tx():
            self.db.execute("UPDATE steps SET state = ?, robot = COALESCE(?, robot), updated = ?,"
                            " attempts = attempts + ? WHERE order_id = ? AND seq = ?",
                            (state, robot, now, int(state == "running"), oid, seq))
            if state == "failed" and detail:
                reasons = json.loads(self.db.execute(
                    "SELECT reasons FROM steps WHERE order_id = ? AND seq = ?",
                    (oid, seq)).fetchone()["reasons"])
                self.db.execute("UPDATE steps SET reasons = ? WHERE order_id = ? AND seq = ?",
                                (json.dumps([*reasons, f"{robot}: {detail}"]), oid, seq))
            self._order_follows(oid, state, now, detail)
            self._event(now, oid, seq, state, robot, detail)

    def _order_follows(self, oid: str, state: str, now: float, detail: str) -> None:
        left = self.db.execute("SELECT COUNT(*) FROM steps WHERE order_id = ? AND state != "
                               "'completed'", (oid,)).fetchone()[0]
        new = {"dispatched": "dispatched", "running": "running", "failed": "failed"}.get(state)
        if state == "completed":
            new = "completed" if left == 0 else "running"
        if state == "stored":
            new = "stored"
        if new is not None:
            self.db.execute("UPDATE orders SET state = ?, updated = ?, reason = ? WHERE id = ?",
                            (new, now, detail if new == "failed" else "", oid))

    def retry(self, oid: str, seq: int, now: float, reason: str, robot: str) -> int:
        """A failed attempt given back to the queue (another robot may take it): the attempts
        so far."""
        self.step_state(oid, seq, "failed", now, robot, reason)
        with self._tx():
            self.db.execute("UPDATE steps SET state = 'stored', robot = NULL WHERE order_id = ? "
                            "AND seq = ?", (oid, seq))
            self.db.execute("UPDATE orders SET state = 'stored', reason = '' WHERE id = ?",
                            (oid,))
            self._event(now, oid, seq, "stored", None, f"retry after: {reason}")
        return self.db.execute("SELECT attempts FROM steps WHERE order_id = ? AND seq = ?",
                               (oid, seq)).fetchone()[0]

    def recover(self, now: float) -> list[tuple[str, int]]:
        """After a crash: steps left dispatched or running go back to stored, to run again
        from the step's start (the cell re-plans from where things are: every step template
        begins by driving to and perceiving its object)."""
        rows = self.db.execute("SELECT order_id, seq FROM steps WHERE state IN ('dispatched', "
                               "'running')").fetchall()
        for row in rows:
            self.step_state(row["order_id"], row["seq"], "stored", now, None,
                            "resumed after a restart: the step runs again from its start")
        return [(r["order_id"], r["seq"]) for r in rows]

    def events(self, oid: str | None = None) -> list[dict[str, Any]]:
        rows = self.db.execute("SELECT * FROM events" + (" WHERE order_id = ?" if oid else "")
                               + " ORDER BY id", (oid,) if oid else ())
        return [dict(r) for r in rows]

    # --- plumbing ---------------------------------------------------------------------------------
    def _event(self, now: float, oid: str, seq: int | None, state: str, robot: str | None,
               detail: str) -> None:
        self.db.execute("INSERT INTO events (time, order_id, seq, state, robot, detail) "
                        "VALUES (?, ?, ?, ?, ?, ?)", (now, oid, seq, state, robot, detail))
        self.version += 1

    def _tx(self) -> _Transaction:
        return _Transaction(self.db)


class _Transaction:
    """BEGIN IMMEDIATE ... COMMIT (ROLLBACK on an exception); nested ones join the outer."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self.db, self.outer = db, False

    def __enter__(self) -> None:
        if not self.db.in_transaction:
            self.db.execute("BEGIN IMMEDIATE")
            self.outer = True

    def __exit__(self, kind: Any, *rest: Any) -> None:
        if self.outer:
            self.db.execute("ROLLBACK" if kind else "COMMIT")


def _step_json(row: sqlite3.Row) -> dict[str, Any]:
    return {"seq": row["seq"], "type": row["type"], **json.loads(row["vals"]),
            "end_effector": row["end_effector"], "state": row["state"], "robot": row["robot"],
            "attempts": row["attempts"], "reasons": json.loads(row["reasons"])}


__all__ = ["ENDED", "STATES", "OrderConflict", "OrderQueue", "body_digest"]
