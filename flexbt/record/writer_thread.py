"""WriterThread: a recording's formatting and writing, on a thread of its own.

The simulation's thread hands over copies of what a tick or an event holds (``put``) and goes
on; this thread formats and writes them, in the order they were put, while the simulation
thread is inside MuJoCo (``mj_step`` and rendering release the GIL). A tick's copy costs a few
microseconds; its formatting and writing costs a few hundred.

After each ``SLICE_S`` of work it lets the GIL go (``time.sleep(0)``), so the simulation thread,
back from a step, waits at most that long, not the interpreter's 5 ms switch interval (measured:
never yielding cost the run 0.098 of its time, yielding 0.055-0.064; yielding after every item
wrote one item per switch interval while the simulation ran Python). An error in an item is a
bug: the items after it are still written (the file keeps what it can), and ``close`` raises
the first error.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from typing import Any

SLICE_S = 0.0005  # s of work between yields of the GIL (a tick's messages take about 0.3 ms)
MAX_BACKLOG = 2000  # items waiting: beyond this, ``put`` waits for the thread to catch up
_CHECK_EVERY = 256  # puts between looks at the backlog (qsize costs more than a put)


class WriterThread:
    """A queue of calls, run in order on one thread until ``close``."""

    def __init__(self, name: str = "flexbt-recorder") -> None:
        self._queue: queue.SimpleQueue[tuple[Callable[..., Any], tuple[Any, ...]] | None] = (
            queue.SimpleQueue())
        self._error: BaseException | None = None
        self._puts = 0
        self._closed = False
        self.busy_s = 0.0  # this thread's time in the calls
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def put(self, call: Callable[..., Any], *args: Any) -> None:
        """``call(*args)`` on the writer's thread, after everything put before it."""
        if self._closed:
            raise RuntimeError("the recording's writer is closed")
        self._queue.put((call, args))
        self._puts += 1
        if self._puts % _CHECK_EVERY == 0 and self._queue.qsize() > MAX_BACKLOG:
            self.drain()

    def drain(self) -> None:
        """Wait until everything put so far is written (from the writer's own thread: a call
        that puts more, nothing to wait for)."""
        if self._closed or threading.current_thread() is self._thread:
            return
        done = threading.Event()
        self._queue.put((done.set, ()))
        done.wait()

    def close(self) -> None:
        """Write what is queued, end the thread; raise the first error an item raised."""
        if not self._closed:
            self._closed = True
            self._queue.put(None)
            self._thread.join()
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def _run(self) -> None:
        get, empty, clock, yield_gil = (self._queue.get, self._queue.empty, time.perf_counter,
                                        time.sleep)
        held = clock()  # since when this thread has run without letting the GIL go
        while True:
            waits = empty()
            item = get()  # an empty queue: the GIL let go while it waits
            if waits:
                held = clock()
            if item is None:
                break
            began = clock()
            call, args = item
            try:
                call(*args)
            except BaseException as exc:  # a bug: kept for close(), the rest still written
                if self._error is None:
                    self._error = exc
            done = clock()
            self.busy_s += done - began
            if done - held >= SLICE_S:
                yield_gil(0)
                held = clock()
