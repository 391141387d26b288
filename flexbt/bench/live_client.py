"""A Foxglove WebSocket client for the live benchmark: connects (subprotocol
``foxglove.sdk.v1``), subscribes to every channel advertised, and reads until the server goes
away; prints how many messages it received. Run as ``python -m flexbt.bench.live_client URL``."""

from __future__ import annotations

import json
import sys


def drain(url: str, timeout: float = 60.0) -> int:
    from websockets.exceptions import ConnectionClosed
    from websockets.sync.client import connect

    received, next_id = 0, 1
    with connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=10) as ws:
        print("connected", flush=True)
        try:
            while True:
                message = ws.recv(timeout=timeout)
                if isinstance(message, bytes):
                    received += message[:1] == b"\x01"
                    continue
                data = json.loads(message)
                if data.get("op") == "advertise":
                    subs = [{"id": next_id + k, "channelId": c["id"]}
                            for k, c in enumerate(data["channels"])]
                    next_id += len(subs)
                    ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
        except (ConnectionClosed, TimeoutError):
            pass
    return received


if __name__ == "__main__":
    print(drain(sys.argv[1]))
