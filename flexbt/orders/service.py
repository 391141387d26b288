"""OrderService: the cell behind the HTTP API, its queue durable, its clock simulated.

The fleet runs in a thread of its own, paced to the wall clock (``speed`` simulated seconds per
second); requests meet it under one lock, in the orchestrator's hooks between ticks, so that a
request never sees a half-made decision. Times are the cell's simulated seconds.
"""

from __future__ import annotations

import threading
from typing import Any

from flexbt.orders.cell import OrderCell
from flexbt.orders.order import OrderChecker, OrderError, dependency_cycle
from flexbt.orders.queue import ENDED, STATES, OrderConflict, OrderQueue
from flexbt.orders.task import load_tasks
from flexbt.scene.spec import load_scene_spec


class OrderService:
    """Submissions, queries and changes of orders, and the robots' state, for the API."""

    def __init__(self, db: str, robots: int = 3, scene: str = "fleet_cell", seed: int = 0,
                 speed: float = 1.0, live_port: int | None = None) -> None:
        """``live_port``: the port of a live stream of the cell (every robot, the decisions;
        0: a free one), started with the cell (its channels made before a client can
        connect)."""
        self.lock = threading.RLock()
        self.queue = OrderQueue(db)
        self.checker = OrderChecker(load_scene_spec(scene), load_tasks())
        self.recovered = self.queue.recover(0.0)
        self._cell_args = (robots, scene, seed, speed)
        self.cell: OrderCell | None = None
        self.robots: list[dict[str, Any]] = []
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._stop = False
        self.error = ""
        self.live_port = live_port
        self.live: Any = None         # the LiveStream, once the cell has started
        self.live_error = ""          # why it could not start (a port taken, say)
        self.recorder: Any = None
        self.mes: Any = None  # a MesLink, when the server polls an MES

    def _make_cell(self) -> OrderCell:
        """The cell, made in its own thread: its renderers' GL contexts belong to it."""
        robots, scene, seed, speed = self._cell_args
        cell = OrderCell(self.queue, robots, scene, seed, time_limit=1e12)
        ex = cell.ex
        ex.realtime, ex.speed = True, speed
        work, ended = ex.work, ex.ended
        ex.work = lambda e: self._tick(work, e)
        ex.ended = lambda r: self._locked(ended, r)
        return cell

    # --- the cell's thread ------------------------------------------------------------------------
    def _tick(self, work: Any, ex: Any) -> bool:
        with self.lock:
            work(ex)
            self.robots = self._robots()
        return not self._stop  # the cell runs until the server stops

    def _locked(self, fn: Any, *args: Any) -> Any:
        with self.lock:
            return fn(*args)

    def _robots(self) -> list[dict[str, Any]]:
        out = []
        for name, robot in self.cell.ex.robots.items():
            job = self.cell.jobs.get(name)
            step = None
            if job is not None and job.assignment is not None:
                step = {"order": job.assignment.order_id, "seq": job.assignment.seq,
                        "type": job.assignment.step.type}
            x, y, yaw = robot.context.robot.base_pose()
            state = "broken" if robot.status == "broken" else (
                "working" if step else ("parking" if job else "idle"))
            out.append({"name": name, "state": state, "tool": robot.context.tool,
                        "holding": robot.context.held, "step": step,
                        "pose": [round(float(x), 3), round(float(y), 3), round(float(yaw), 3)]})
        return out

    def start(self) -> None:
        def run() -> None:
            try:
                with self.lock:
                    self.cell = self._make_cell()
                    self.robots = self._robots()
                    if self.live_port is not None and not self._stream():
                        self._ready.set()
                        return
                self._ready.set()
                self.cell.ex.run()
            except Exception as exc:  # the API says so at /health; the queue keeps its state
                self.error = f"{type(exc).__name__}: {str(exc).splitlines()[0]}"
                self._ready.set()
                raise

        self._thread = threading.Thread(target=run, name="flexbt-cell", daemon=True)
        self._thread.start()
        self._ready.wait(timeout=120)

    def _stream(self) -> bool:
        """The cell streamed live, not recorded (a server runs for days); False where the
        stream could not start (``live_error`` says why)."""
        from flexbt.errors import FlexbtError
        from flexbt.record.fleet_recorder import FleetRecorder, live_topics
        from flexbt.record.live import LiveStream

        try:
            self.live = LiveStream(int(self.live_port),
                                   topics=live_topics(self.cell.ex.world, True))
        except FlexbtError as exc:
            self.live_error = str(exc)
            return False
        self.recorder = FleetRecorder(None, live=self.live)
        self.recorder.start(self.cell.ex, "flexbt serve")
        self.cell.recorder = self.recorder
        return True

    def stop(self) -> None:
        self._stop = True
        if self.cell is not None:
            self.cell.ex.stop_requested = True
        if self._thread is not None:
            self._thread.join(timeout=10)
        if self.recorder is not None:
            self.recorder.finish()
        if self.live is not None:
            self.live.close()
        self.queue.close()

    @property
    def now(self) -> float:
        return self.cell.ex.world.time if self.cell is not None else 0.0

    # --- requests ---------------------------------------------------------------------------------
    def submit(self, body: Any) -> tuple[int, dict[str, Any]]:
        """201 new, 200 an idempotent repeat, 409 a conflicting id or a cycle, 422 bad fields."""
        try:
            order = self.checker.check(body)
        except OrderError as exc:
            return 422, {"detail": [{"field": e.field, "message": e.message} for e in exc.errors]}
        with self.lock:
            graph = {o["id"]: o["depends_on"] for o in self.queue.orders()}
            if order.id not in graph:
                graph[order.id] = order.depends_on
                cycle = dependency_cycle(graph)
                if cycle:
                    return 409, {"detail": [{"field": "depends_on", "message":
                                             f"makes a cycle: {' -> '.join(cycle)}"}]}
            try:
                created = self.queue.submit(order, self.now)
            except OrderConflict as exc:
                return 409, {"detail": [{"field": "id", "message": str(exc)}]}
            return (201 if created else 200), self.queue.order(order.id)

    def order(self, oid: str) -> dict[str, Any] | None:
        with self.lock:
            return self.queue.order(oid)

    def orders(self, status: str | None) -> tuple[int, Any]:
        if status is not None and status not in STATES:
            return 422, {"detail": [{"field": "status", "message": f"unknown status "
                                     f"'{status}'; statuses are: {', '.join(STATES)}"}]}
        with self.lock:
            return 200, self.queue.orders(status)

    def _not_open(self, oid: str) -> tuple[int, Any] | None:
        """404 for no such order, 409 for one that has ended; None for one open to change."""
        order = self.queue.order(oid)
        if order is None:
            return 404, {"detail": f"no order '{oid}'"}
        if order["state"] in ENDED:
            return 409, {"detail": f"order '{oid}' is {order['state']} already"}
        return None

    def cancel(self, oid: str) -> tuple[int, Any]:
        with self.lock:
            refused = self._not_open(oid)
            if refused is not None:
                return refused
            self.queue.cancel(oid, self.now)
            return 200, self.queue.order(oid)

    def set_priority(self, oid: str, body: Any) -> tuple[int, Any]:
        priority = body.get("priority") if isinstance(body, dict) else None
        if not isinstance(body, dict) or set(body) != {"priority"}:
            return 422, {"detail": [{"field": "(body)", "message": "a JSON object with "
                                     "'priority' only (1-10)"}]}
        if isinstance(priority, bool) or not isinstance(priority, int) or not 1 <= priority <= 10:
            return 422, {"detail": [{"field": "priority", "message": f"a whole number 1-10, "
                                     f"got {priority!r}"}]}
        with self.lock:
            refused = self._not_open(oid)
            if refused is not None:
                return refused
            self.queue.set_priority(oid, priority, self.now)
            return 200, self.queue.order(oid)

    def health(self) -> dict[str, Any]:
        return {"status": "error" if self.error else "ok", "error": self.error,
                "mes_errors": list(self.mes.errors) if self.mes is not None else [],
                "sim_time_s": round(self.now, 3), "robots": len(self.robots),
                "recovered_steps": [f"{o}/{s}" for o, s in self.recovered]}
