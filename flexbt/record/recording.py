"""Recording: an MCAP file read back, finished or not.

One pass with a stream reader: a file whose writer was killed keeps its completed chunks, and
reading stops at the first incomplete record (``complete`` is then false and ``problem`` says why).
"""

from __future__ import annotations

import bisect
import io
import json
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import zstandard
from mcap.exceptions import EndOfFile
from mcap.records import Attachment, Channel, Chunk, Footer, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from flexbt.errors import FlexbtError


def _records(data: bytes) -> list[object]:
    out = []
    try:
        for record in StreamReader(io.BytesIO(data), skip_magic=True).records:
            out.append(record)
    except EndOfFile:  # a chunk holds no footer: its end is the end of the stream
        pass
    return out

MCAP_MAGIC = b"\x89MCAP0\r\n"  # every MCAP file starts so (the spec's magic)


@dataclass(frozen=True)
class Entry:
    """One message of a recording: its channel, simulated time and data."""

    topic: str
    time: float          # s of simulated time (the message's log time)
    data: dict[str, Any]


@dataclass
class Recording:
    """An MCAP recording read back (an incomplete one recovered as far as it goes)."""

    path: Path
    profile: str = ""
    entries: list[Entry] = field(default_factory=list)
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)
    schemas: dict[str, str] = field(default_factory=dict)   # topic -> schema name
    complete: bool = False
    problem: str = ""
    skipped_chunks: int = 0
    robot_name: str = ""    # a fleet recording read as one robot's (for_robot)
    _schema_names: dict[int, str] = field(default_factory=dict, repr=False)
    _topics: dict[int, str] = field(default_factory=dict, repr=False)
    _orphans: list[Message] = field(default_factory=list, repr=False)
    _by_topic: dict[str, list[Entry]] = field(default_factory=dict, repr=False)

    @classmethod
    def open(cls, path: str | Path) -> Recording:
        path = Path(path)
        if not path.is_file():
            raise FlexbtError(f"{path}: no such recording")
        with open(path, "rb") as f:
            head = f.read(len(MCAP_MAGIC))
        if head != MCAP_MAGIC:
            raise FlexbtError(f"{path}: not an MCAP recording ({_what_it_is(path)}); flexbt "
                              f"records runs as .mcap files in recordings/")
        rec = cls(path)
        with open(path, "rb") as f:
            try:
                for record in StreamReader(f, emit_chunks=True).records:
                    if isinstance(record, Chunk):
                        rec._chunk(record)
                    else:
                        rec._record(record)
            except Exception as exc:
                rec.problem = f"{type(exc).__name__}: {exc}".rstrip(": ")
        if rec.profile == "" and not rec.entries:
            raise FlexbtError(f"{path}: not an MCAP recording ({rec.problem or 'empty'})")
        if rec.profile not in ("flexbt", ""):
            raise FlexbtError(f"{path}: an MCAP file, but not a flexbt recording (profile "
                              f"'{rec.profile}')")
        for m in rec._orphans:
            if m.channel_id in rec._topics:
                rec.entries.append(Entry(rec._topics[m.channel_id], m.log_time / 1e9,
                                         json.loads(m.data)))
        rec._orphans.clear()
        if rec.problem == "EndOfFile":
            rec.problem = "the file ends mid-record (the run was cut short)"
        if rec.complete and rec.skipped_chunks:
            rec.complete = False
        if not rec.complete and not rec.problem:
            rec.problem = "the file ends before its footer (the run did not finish)"
        rec.entries.sort(key=lambda e: e.time)  # stable: ticks keep their order
        for e in rec.entries:
            rec._by_topic.setdefault(e.topic, []).append(e)
        return rec

    def _chunk(self, chunk: Chunk) -> None:
        """One chunk's records; a damaged chunk is skipped (and said), the rest still read."""
        try:
            data = chunk.data
            if chunk.compression == "zstd":
                data = zstandard.ZstdDecompressor().decompress(
                    data, max_output_size=chunk.uncompressed_size)
            elif chunk.compression:
                raise ValueError(f"unsupported chunk compression '{chunk.compression}'")
            if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
                raise ValueError("CRC mismatch")
            records = _records(data)
        except Exception as exc:
            self.skipped_chunks += 1
            self.problem = self.problem or f"a damaged chunk was skipped ({type(exc).__name__})"
            return
        for record in records:
            self._record(record)

    def _record(self, record: object) -> None:
        if isinstance(record, Header):
            self.profile = record.profile
        elif isinstance(record, Schema):
            self._schema_names[record.id] = record.name
        elif isinstance(record, Channel):
            self._topics[record.id] = record.topic
            self.schemas[record.topic] = self._schema_names.get(record.schema_id, "")
        elif isinstance(record, Message):
            topic = self._topics.get(record.channel_id)
            if topic is not None:
                self.entries.append(Entry(topic, record.log_time / 1e9, json.loads(record.data)))
            else:  # its channel was in a damaged chunk: the summary may name it again
                self._orphans.append(record)
        elif isinstance(record, Metadata):
            self.metadata[record.name] = dict(record.metadata)
        elif isinstance(record, Attachment):
            self.attachments[record.name] = bytes(record.data)
        elif isinstance(record, Footer):
            self.complete = True

    # --- views -----------------------------------------------------------------------------------
    @property
    def robots(self) -> list[str]:
        """A fleet recording's robots (each one's channels under ``/<robot>``); [] for one."""
        tree = self.first("/flexbt/tree") or {}
        return list(tree.get("robots", []))

    def for_robot(self, robot: str) -> Recording:
        """One robot of a fleet recording, read as a one-robot recording: its channels without
        the ``/<robot>`` prefix, the fleet's own where it has none (the starting state)."""
        if robot not in self.robots:
            from flexbt.errors import UnknownNameError

            raise UnknownNameError("robot", robot, self.robots or ["(not a fleet recording)"])
        prefix = f"/{robot}"
        view = Recording(self.path, self.profile, [], self.metadata, self.attachments, {},
                         self.complete, self.problem, self.skipped_chunks, robot)
        for topic, entries in self._by_topic.items():
            if topic.startswith(prefix + "/"):
                own = topic[len(prefix):]
                view._by_topic[own] = [Entry(own, e.time, e.data) for e in entries]
                view.schemas[own] = self.schemas.get(topic, "")
        robots = tuple(f"/{r}/" for r in self.robots)
        for topic, entries in self._by_topic.items():
            if not topic.startswith(robots) and topic not in view._by_topic:
                view._by_topic[topic] = entries
        view.entries = sorted((e for es in view._by_topic.values() for e in es),
                              key=lambda e: e.time)
        return view

    def topic(self, topic: str) -> list[Entry]:
        return self._by_topic.get(topic, [])

    def first(self, topic: str) -> dict[str, Any] | None:
        entries = self.topic(topic)
        return entries[0].data if entries else None

    @property
    def info(self) -> dict[str, str]:
        return self.metadata.get("flexbt", {})

    @property
    def tree(self) -> dict[str, Any]:
        tree = self.first("/flexbt/tree")
        if tree is None:
            raise FlexbtError(f"{self.path}: the recording holds no tree definition "
                              f"({self.problem or 'it was cut short'})")
        return tree

    def tree_at(self, time: float) -> dict[str, Any]:
        """The tree that ran at ``time``: the last one given before it (an orders shift gives
        each robot a tree per step; a mission has one)."""
        trees = self.topic("/flexbt/tree")
        k = bisect.bisect_right([e.time for e in trees], time + 1e-9)
        return trees[k - 1].data if k else self.tree

    @property
    def ticks(self) -> list[dict[str, Any]]:
        return [e.data for e in self.topic("/flexbt/tick")]

    @property
    def outcome(self) -> dict[str, Any] | None:
        return self.first("/flexbt/outcome")


def _what_it_is(path: Path) -> str:
    """A word on a file that is not a recording, for the error."""
    data = path.read_bytes()[:4096]
    if not data:
        return "it is empty"
    try:
        data.decode("utf-8")
    except UnicodeDecodeError:
        return "it holds other binary data"
    return "it holds text" + (": a mission?" if path.suffix == ".tree" else "")
