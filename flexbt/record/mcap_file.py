"""McapFile: a recording's MCAP file, written by foxglove-sdk's MCAP writer (Rust: a message
costs a third of the ``mcap`` package's pure-Python writer, and chunks are compressed off the
Python thread). Read back with the ``mcap`` package (``Recording``), as any MCAP file.

Its channels live in a context of their own: a live view streams from another (``LiveStream``),
at its own rate. ``NoFile`` takes the same calls and writes nothing (a live stream only)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from flexbt.record.schemas import json_channel


class _NullChannel:
    def log(self, data: bytes, *, log_time: int | None = None) -> None:
        pass


class NoFile:
    """The calls of a file that is not written."""

    def channel(self, topic: str, schema_name: str) -> Any:
        return _NullChannel()

    def metadata(self, name: str, values: dict[str, str]) -> None:
        pass

    def attach(self, name: str, media_type: str, data: bytes) -> None:
        pass

    def flush(self) -> None:
        pass

    def close(self) -> None:
        pass


class McapFile(NoFile):
    """``path``, its header written with ``profile``; a channel per topic, each with its JSON
    schema (registered once per schema name)."""

    def __init__(self, path: Path, profile: str, chunk_size: int) -> None:
        import foxglove
        from foxglove.mcap import MCAPCompression, MCAPWriteOptions

        self.context = foxglove.Context()
        options = MCAPWriteOptions(profile=profile, chunk_size=chunk_size,
                                   compression=MCAPCompression.Zstd)
        self._writer = foxglove.open_mcap(str(path), allow_overwrite=True, context=self.context,
                                          writer_options=options)

    def channel(self, topic: str, schema_name: str) -> Any:
        return json_channel(self.context, topic, schema_name)

    def metadata(self, name: str, values: dict[str, str]) -> None:
        self._writer.write_metadata(name, values)

    def attach(self, name: str, media_type: str, data: bytes) -> None:
        now = time.time_ns()
        self._writer.attach(log_time=0, create_time=now, name=name, media_type=media_type,
                            data=data)

    def flush(self) -> None:
        """Everything logged so far on disk (the chunk in progress is closed)."""
        self._writer.flush()

    def close(self) -> None:
        self._writer.close()
