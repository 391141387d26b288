"""Encoder: H.264 MP4 from RGB frames, with the ffmpeg that the ``imageio-ffmpeg`` wheel ships
(every browser plays it; no system install), fed from its own thread.

ffmpeg reads a frame only between encoding others, so writing to its pipe from the thread that
makes the frames would hold that thread for most of the encoding; a queue between them lets the
re-simulation and the renders go on meanwhile.
"""

from __future__ import annotations

import queue
import threading
from pathlib import Path

from flexbt.errors import FlexbtError

_END = b""


class Encoder:
    """``send(frame)`` (RGB bytes, height x width x 3) in order, then ``close()``."""

    def __init__(self, out: Path, width: int, height: int, fps: float,
                 queued: int = 64) -> None:
        import imageio_ffmpeg

        self._writer = imageio_ffmpeg.write_frames(
            str(out), (width, height), fps=fps, codec="libx264", pix_fmt_out="yuv420p",
            quality=None, ffmpeg_log_level="error", macro_block_size=2,
            output_params=["-preset", "superfast", "-crf", "23"])
        self._writer.send(None)  # start ffmpeg
        self._frames: queue.Queue[bytes] = queue.Queue(queued)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._feed, name="encoder", daemon=True)
        self._thread.start()

    def _feed(self) -> None:
        while (frame := self._frames.get()) is not _END:
            if self._error is None:
                try:
                    self._writer.send(frame)
                except BaseException as error:  # given to the sender's thread
                    self._error = error

    def send(self, frame: bytes) -> None:
        if self._error is not None:
            raise FlexbtError(f"encoding the video failed: {self._error}") from self._error
        self._frames.put(frame)

    def close(self) -> None:
        """Encode what was sent and finish the file."""
        self._frames.put(_END)
        self._thread.join()
        self._writer.close()
        if self._error is not None:
            raise FlexbtError(f"encoding the video failed: {self._error}") from self._error
