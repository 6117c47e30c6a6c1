"""A small Foxglove WebSocket protocol client for the tests (asyncio + `websockets`).

Written from the protocol's spec (https://github.com/foxglove/ws-protocol, docs/spec.md) and
the byte layouts of the Foxglove SDK 0.30.3 that headsteer's server runs
(`foxglove-0.30.3/src/protocol/`), subprotocol `foxglove.sdk.v1`:

- server → client, text (JSON, field `op`): `serverInfo`, `advertise` (`channels`: id, topic,
  encoding, schemaName, schema, schemaEncoding), `unadvertise` (`channelIds`), `status`, ...
- server → client, binary: opcode 1 *message data* = u8 1, u32 LE subscription id, u64 LE log
  time (ns), payload; opcode 2 *time* = u8 2, u64 LE timestamp (ns).
- client → server, text: `subscribe` (`subscriptions`: [{id, channelId}]), `unsubscribe`,
  `advertise` (client channels: [{id, topic, encoding, schemaName}]), `unadvertise`.
- client → server, binary: opcode 1 *client message data* = u8 1, u32 LE client channel id,
  payload.

Only JSON payloads are decoded (every channel of headsteer is JSON). Usage::

    async with FoxgloveClient.connect(url) as fx:
        await fx.subscribe("/tf", "/controller/state")
        await asyncio.sleep(2)
        states = fx.of("/controller/state")       # [Message(topic, log_time, data, received)]
        ch = await fx.advertise("/cockpit/input", "headsteer.CockpitInput")
        await fx.publish(ch, {"token": token, "sequence": 1, "axes": [1, 0, 0, 0, 0, 0]})
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import struct
import time
from dataclasses import dataclass, field

from websockets.asyncio.client import connect as ws_connect

SUBPROTOCOL = "foxglove.sdk.v1"
OP_MESSAGE_DATA = 1
OP_TIME = 2


@dataclass
class Message:
    """One message received on a subscribed channel."""

    topic: str
    log_time: int  # ns (sim time for headsteer)
    data: object  # the JSON payload, decoded (the raw bytes with `decode=False`)
    received: float  # time.monotonic() on arrival


@dataclass
class FoxgloveClient:
    """A connected client. Messages and time broadcasts are collected by a reader task."""

    ws: object
    server_info: dict | None = None
    channels: dict = field(default_factory=dict)  # topic -> advertised channel (dict)
    messages: list = field(default_factory=list)  # [Message]
    times: list = field(default_factory=list)  # [(received monotonic, timestamp ns)]
    statuses: list = field(default_factory=list)  # `status` ops from the server
    closed: BaseException | None = None  # why the reader stopped, once it has
    decode: bool = True  # False: keep payloads as bytes (cheaper, for load tests)
    _subs: dict = field(default_factory=dict)  # subscription id -> topic
    _next_sub: int = 1
    _next_channel: int = 1
    _changed: asyncio.Event = field(default_factory=asyncio.Event)
    _reader: asyncio.Task | None = None

    @classmethod
    @contextlib.asynccontextmanager
    async def connect(cls, url: str, origin: str | None = None, headers: dict | None = None,
                      timeout: float = 10.0, decode: bool = True):
        """Connects with subprotocol foxglove.sdk.v1 (`origin`: an Origin header to send,
        `headers`: any others) and waits for serverInfo."""
        ws = await ws_connect(url, subprotocols=[SUBPROTOCOL], origin=origin,
                              additional_headers=headers, max_size=None, open_timeout=timeout)
        client = cls(ws, decode=decode)
        client._reader = asyncio.create_task(client._read())
        try:
            await client.wait_for(lambda: client.server_info is not None, timeout, "serverInfo")
            yield client
        finally:
            await client.close()

    async def close(self):
        await self.ws.close()
        if self._reader is not None:
            self._reader.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await self._reader

    async def _read(self):
        try:
            async for m in self.ws:
                now = time.monotonic()
                if isinstance(m, str):
                    self._on_json(json.loads(m))
                elif m and m[0] == OP_MESSAGE_DATA:
                    sub, log_time = struct.unpack_from("<IQ", m, 1)
                    topic = self._subs.get(sub)
                    if topic is not None:
                        data = json.loads(m[13:]) if self.decode else bytes(m[13:])
                        self.messages.append(Message(topic, log_time, data, now))
                elif m and m[0] == OP_TIME:
                    self.times.append((now, struct.unpack_from("<Q", m, 1)[0]))
                self._changed.set()
        except BaseException as e:  # the connection closed (or the task was cancelled)
            self.closed = e
            self._changed.set()
            raise

    def _on_json(self, j: dict):
        op = j.get("op")
        if op == "serverInfo":
            self.server_info = j
        elif op == "advertise":
            for c in j["channels"]:
                self.channels[c["topic"]] = c
        elif op == "unadvertise":
            gone = set(j.get("channelIds", []))
            self.channels = {t: c for t, c in self.channels.items() if c["id"] not in gone}
        elif op == "status":
            self.statuses.append(j)

    async def wait_for(self, predicate, timeout: float, what: str = "condition"):
        """Waits until `predicate()` holds (checked on every received message)."""
        deadline = time.monotonic() + timeout
        while not predicate():
            if self.closed is not None:
                raise ConnectionError(f"connection closed waiting for {what}: {self.closed!r}")
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"no {what} within {timeout} s")
            self._changed.clear()
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(self._changed.wait(), min(left, 0.5))

    async def subscribe(self, *topics: str, timeout: float = 10.0):
        """Subscribes to the topics by name (waiting for their advertisement)."""
        await self.wait_for(lambda: all(t in self.channels for t in topics), timeout,
                            f"advertisement of {topics}")
        subs = []
        for t in topics:
            sid = self._next_sub
            self._next_sub += 1
            self._subs[sid] = t
            subs.append({"id": sid, "channelId": self.channels[t]["id"]})
        await self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    async def advertise(self, topic: str, schema_name: str, encoding: str = "json") -> int:
        """Advertises a client channel; returns its id for `publish`."""
        cid = self._next_channel
        self._next_channel += 1
        await self.ws.send(json.dumps({"op": "advertise", "channels": [
            {"id": cid, "topic": topic, "encoding": encoding, "schemaName": schema_name}]}))
        return cid

    async def publish(self, channel_id: int, payload):
        """Publishes one message on a client channel (a dict is sent as JSON)."""
        if not isinstance(payload, (bytes, bytearray)):
            payload = json.dumps(payload).encode()
        await self.ws.send(struct.pack("<BI", OP_MESSAGE_DATA, channel_id) + payload)

    async def publish_for(self, channel_id: int, seconds: float, payload, hz: float = 100.0,
                          first_sequence: int = 1) -> int:
        """Publishes `payload(sequence)` every 1/hz s for `seconds`, on an absolute schedule
        (sequence from `first_sequence`, +1 each); returns how many were sent."""
        loop = asyncio.get_running_loop()
        start, n = loop.time(), 0
        while (due := start + n / hz) < start + seconds:
            await asyncio.sleep(max(0.0, due - loop.time()))
            await self.publish(channel_id, payload(first_sequence + n))
            n += 1
        return n

    def of(self, topic: str) -> list:
        """The messages received so far on `topic`."""
        return [m for m in self.messages if m.topic == topic]

    def latest(self, topic: str):
        """The last message's decoded data on `topic`, or None."""
        for m in reversed(self.messages):
            if m.topic == topic:
                return m.data
        return None
