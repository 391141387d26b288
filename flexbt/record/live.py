"""LiveStream: the recording's channels streamed as they are written, over the Foxglove
WebSocket protocol (the official ``foxglove-sdk`` server), so that Foxglove connected to
``ws://127.0.0.1:PORT`` shows the robot, the tree and the cameras while the run goes on.

It binds 127.0.0.1 unless told otherwise. The recorder hands it each message it writes (the same
JSON, with the same schemas): a live view costs no second encoding. The per-tick channels
(``/flexbt/tick``, ``/joint_states``, ``/tf``) are streamed at most ``tick_rate`` times a second of
wall time, and at every tick where a node's status changed; the recording keeps every tick. The
scene, the tree and the planning scene are latched: a client that subscribes late gets their last
message again.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from typing import Any

from flexbt.errors import FlexbtError
from flexbt.record.schemas import json_channel

DEFAULT_PORT = 8765
DEFAULT_TICK_RATE = 30.0  # per second of wall time: a screen's rate; Foxglove draws no faster
# channels whose last message stands until the next (a late client needs it): sent again to
# whoever subscribes
LATCHED = ("/scene", "/flexbt/tree", "/planning_scene")


class LiveStream:
    """A Foxglove WebSocket server with a channel for each topic the recorder writes."""

    def __init__(self, port: int = DEFAULT_PORT, host: str = "127.0.0.1",
                 tick_rate: float = DEFAULT_TICK_RATE,
                 topics: Iterable[tuple[str, str]] = ()) -> None:
        """``tick_rate``: the per-tick channels' most messages a second of wall time (ticks where
        a node's status changed are streamed whatever the rate). ``topics``: (topic, schema
        name) of the channels to make before the server starts: a channel made while a client
        is connected is advertised to it before the SDK's server (0.30) records that it did,
        and the client's subscription, if it comes in between, is refused as to an unknown
        channel (seen in 1 of 12 runs, three at once on two cores)."""
        if not tick_rate > 0:
            raise FlexbtError(f"live tick_rate must be > 0 per second, got {tick_rate}")
        import foxglove

        self.context = foxglove.Context()   # its own channels, apart from any other server's
        self._channels: dict[str, Any] = {}
        for topic, schema_name in topics:
            self.channel(topic, schema_name)
        self._latched: dict[str, tuple[str, bytes, int]] = {}
        self.subscribed: deque[str] = deque()  # topics subscribed to since the last resend
        try:
            self.server = foxglove.start_server(name="flexbt", host=host, port=port,
                                                context=self.context,
                                                server_listener=_listener(self.subscribed))
        except Exception as exc:  # the SDK's own error type: the port is taken, say
            raise FlexbtError(f"live view on {host}:{port}: could not start the server "
                              f"({exc}); choose another port (--live PORT, 0 picks a free "
                              f"one)") from None
        self.host = host
        self.period = 1.0 / tick_rate

    @property
    def port(self) -> int:
        return int(self.server.port)

    @property
    def url(self) -> str:
        return f"ws://{self.host}:{self.port}"

    def channel(self, topic: str, schema_name: str) -> Any:
        """The topic's channel (advertised to clients when it is made)."""
        channel = self._channels.get(topic)
        if channel is None:
            channel = self._channels[topic] = json_channel(self.context, topic, schema_name)
        return channel

    def log(self, topic: str, schema_name: str, data: bytes, ns: int) -> None:
        """One message, as the recording holds it (JSON bytes), at ``ns`` of simulated time."""
        if topic.endswith(LATCHED):
            self._latched[topic] = (schema_name, data, ns)
        self.channel(topic, schema_name).log(data, log_time=ns)

    def resend(self) -> None:
        """The latched channels' last messages again, for the clients that subscribed to them
        since the last call (from the thread that logs: the server's calls only queue)."""
        while self.subscribed:
            topic = self.subscribed.popleft()
            last = self._latched.get(topic)
            if last is not None:
                schema_name, data, ns = last
                self.channel(topic, schema_name).log(data, log_time=ns)

    def close(self) -> None:
        self.server.stop()


def _listener(subscribed: deque[str]) -> Any:
    """A server listener that queues the topic of each subscription (on the server's thread)."""
    from foxglove.websocket import ServerListener

    class Listener(ServerListener):
        """The server's callbacks: only a subscription matters here."""

        def on_subscribe(self, client: Any, channel: Any) -> None:
            subscribed.append(channel.topic)

    return Listener()
