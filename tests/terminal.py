"""A real terminal for tests: a program run in a pseudo-terminal, typed at and read back, as a
person at a keyboard would use it (prompt_toolkit and Rich's live display both need one). What
it shows is kept by a terminal emulator (pyte), so a test can read the screen as a person sees
it, not only the stream of bytes."""

from __future__ import annotations

import contextlib
import os
import pty
import re
import select
import signal
import sys
import time

import pyte

ANSI = re.compile(rb"\x1b\[[0-9;?]*[A-Za-z]|\x1b[()][A-Z0-9]|\x1b[>=]|\r")


class Terminal:
    """``flexbt ARGS`` in a pseudo-terminal of 120 x 40."""

    def __init__(self, *args: str, env: dict[str, str] | None = None) -> None:
        pid, fd = pty.fork()
        if pid == 0:  # the child: the program, in the terminal
            # Ctrl-C as a user has it, even where the tests were started as a background job
            # (those ignore SIGINT, and an ignored signal stays ignored across exec)
            signal.signal(signal.SIGINT, signal.SIG_DFL)
            os.environ.update({"TERM": "xterm", "COLUMNS": "120", "LINES": "40",
                               "PROMPT_TOOLKIT_NO_CPR": "1", **(env or {})})
            os.execvp(sys.executable, [sys.executable, "-m", "flexbt", *args])
        self.pid, self.fd = pid, fd
        self.output = b""
        self.status: int | None = None   # the exit status, once it has ended
        self._screen = pyte.Screen(120, 40)
        self._stream = pyte.ByteStream(self._screen)
        self.closed = False

    def read(self, timeout: float) -> bytes:
        """Everything printed within ``timeout`` s."""
        start = len(self.output)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if not self._read_some(end - time.monotonic()):
                break
        return self.output[start:]

    def expect(self, pattern: str, timeout: float = 60.0, since: int | None = None) -> str:
        """Wait until the text printed since ``since`` (default: now) matches ``pattern``
        (ANSI codes stripped); the text, or AssertionError with what was printed."""
        start = len(self.output) if since is None else since
        end = time.monotonic() + timeout
        while True:
            text = self.text(start)
            if re.search(pattern, text):
                return text
            left = end - time.monotonic()
            if left <= 0 or not self._read_some(left):
                raise AssertionError(f"no {pattern!r} within {timeout} s; the terminal showed:"
                                     f"\n{text[-3000:]}")

    def text(self, since: int = 0) -> str:
        return ANSI.sub(b"", self.output[since:]).decode("utf-8", "replace")

    def _read_some(self, timeout: float) -> bool:
        if self.closed:
            return False
        ready, _, _ = select.select([self.fd], [], [], max(0.0, min(timeout, 0.2)))
        if ready:
            try:
                chunk = os.read(self.fd, 65536)
            except OSError:
                return False
            if not chunk:
                return False
            self.output += chunk
            self._stream.feed(chunk)
        return True

    def screen(self) -> str:
        """The screen's lines as shown now."""
        return "\n".join(line.rstrip() for line in self._screen.display)

    def expect_screen(self, pattern: str, timeout: float = 30.0) -> str:
        """Wait until the screen shows ``pattern``; the screen, or AssertionError with it."""
        end = time.monotonic() + timeout
        while not re.search(pattern, self.screen()):
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError(f"the screen does not show {pattern!r}:\n{self.screen()}")
            self._read_some(left)
        return self.screen()

    def type(self, text: str) -> int:
        """Type ``text`` (``\\r`` for Enter, ``\\x03`` for Ctrl-C); where the output stood."""
        mark = len(self.output)
        os.write(self.fd, text.encode())
        return mark

    def close(self) -> int | None:
        """End the program (if it has not ended); its exit status."""
        if self.closed:
            return self.status
        for sig in (None, signal.SIGTERM, signal.SIGKILL):
            if sig is not None:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(self.pid, sig)
            end = time.monotonic() + 5
            while time.monotonic() < end:
                self.read(0.1)
                done, status = os.waitpid(self.pid, os.WNOHANG)
                if done:
                    os.close(self.fd)
                    self.closed, self.status = True, os.waitstatus_to_exitcode(status)
                    return self.status
        return None
