"""A Foxglove WebSocket client (Python's ``websockets``, subprotocol ``foxglove.sdk.v1``) for the live server of a
running orr-daemon (``run --foxglove``). The end-to-end tests in tests/tests/e2e/live.rs run it.

Usage:
  python foxglove_client.py check PORT ROWS COLS
      Subscribes to /orr/field and checks that a foxglove.Grid of ROWS x COLS cells arrives; gets the
      parameters; subscribes to updates of recognizer.field.h, sets it to -0.2 and waits for the new value,
      in the answer and as an update; sets recognizer.field.tau_secs to -1 and recognizer.table.cell_size_m to
      0.02 and waits for each refusal (an error status naming the key); checks that neither changed.
  python foxglove_client.py get PORT NAME...
      Prints the values of the parameters as one JSON object.
  python foxglove_client.py watch PORT NAME VALUE
      Subscribes to updates of the parameter NAME, prints "ready", and waits for an update to VALUE (a JSON
      value): another client's set, or a SIGHUP reload.
  python foxglove_client.py stall PORT SECS
      Subscribes to every channel with a tiny receive buffer and then reads nothing for SECS seconds.

Each step prints a line; exit 0 when every check passed, 1 with the reason otherwise.
"""

from __future__ import annotations

import asyncio
import base64
import json
import socket
import struct
import sys
from typing import Any, Callable, Dict, List, Optional

import websockets
from websockets.typing import Subprotocol

SUBPROTOCOL = Subprotocol("foxglove.sdk.v1")
TIMEOUT_SECS = 20.0


class Failure(Exception):
    """A check that did not pass."""


class Client:
    """One connection: JSON ops in both directions, binary message data from the server."""

    def __init__(self, ws: Any) -> None:
        self.ws = ws
        self.channels: Dict[str, Dict[str, Any]] = {}
        self.statuses: List[Dict[str, Any]] = []
        self.next_id = 1

    async def receive(self, want: Callable[[Any], Optional[Any]], what: str) -> Any:
        """Reads messages until ``want`` returns something for one; remembers advertisements and statuses."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + TIMEOUT_SECS
        while True:
            left = deadline - loop.time()
            if left <= 0:
                raise Failure(f"timed out waiting for {what}")
            try:
                raw = await asyncio.wait_for(self.ws.recv(), left)
            except asyncio.TimeoutError:
                raise Failure(f"timed out waiting for {what}") from None
            if isinstance(raw, bytes):
                msg: Any = raw
            else:
                msg = json.loads(raw)
                if msg.get("op") == "advertise":
                    for ch in msg["channels"]:
                        self.channels[ch["topic"]] = ch
                elif msg.get("op") == "status":
                    self.statuses.append(msg)
            got = want(msg)
            if got is not None:
                return got

    async def send(self, op: str, **fields: Any) -> None:
        """Sends one JSON op."""
        await self.ws.send(json.dumps({"op": op, **fields}))

    async def channel(self, topic: str) -> Dict[str, Any]:
        """The advertisement of ``topic``, waiting for it."""
        if topic not in self.channels:
            await self.receive(lambda _m: self.channels.get(topic), f"the advertisement of {topic}")
        return self.channels[topic]

    async def subscribe(self, topic: str) -> int:
        """Subscribes to ``topic``; returns the subscription id."""
        ch = await self.channel(topic)
        sub = self.next_id
        self.next_id += 1
        await self.send("subscribe", subscriptions=[{"id": sub, "channelId": ch["id"]}])
        return sub

    async def get_parameters(self, names: List[str]) -> Dict[str, Any]:
        """The values of ``names`` (all parameters for none)."""
        rid = f"get-{self.next_id}"
        self.next_id += 1
        await self.send("getParameters", parameterNames=names, id=rid)
        msg = await self.receive(
            lambda m: m if isinstance(m, dict) and m.get("op") == "parameterValues" and m.get("id") == rid else None,
            f"the answer to {rid}",
        )
        return {p["name"]: p.get("value") for p in msg["parameters"]}

    async def set_parameter(self, name: str, value: Any) -> Dict[str, Any]:
        """Sets one parameter; returns the values the server answered with."""
        rid = f"set-{self.next_id}"
        self.next_id += 1
        await self.send("setParameters", parameters=[{"name": name, "value": value}], id=rid)
        msg = await self.receive(
            lambda m: m if isinstance(m, dict) and m.get("op") == "parameterValues" and m.get("id") == rid else None,
            f"the answer to {rid}",
        )
        return {p["name"]: p.get("value") for p in msg["parameters"]}

    async def refusal(self, key: str) -> str:
        """The error status that names ``key``, waiting for it."""

        def match(_m: Any) -> Optional[str]:
            for s in self.statuses:
                if s.get("level") == 2 and key in s.get("message", ""):
                    return str(s["message"])
            return None

        found = match(None)
        return found if found is not None else await self.receive(match, f"an error status naming {key}")


def grid_of(sub: int) -> Callable[[Any], Optional[Dict[str, Any]]]:
    """Picks the JSON payload of a message-data frame of subscription ``sub``."""

    def pick(m: Any) -> Optional[Dict[str, Any]]:
        if isinstance(m, bytes) and len(m) >= 13 and m[0] == 0x01:
            (got,) = struct.unpack_from("<I", m, 1)
            if got == sub:
                return dict(json.loads(m[13:]))
        return None

    return pick


async def check(port: int, rows: int, cols: int) -> None:
    """The whole check (see the module's doc)."""
    async with websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], max_size=None) as ws:
        if ws.subprotocol != SUBPROTOCOL:
            raise Failure(f"negotiated {ws.subprotocol!r}, not {SUBPROTOCOL}")
        c = Client(ws)
        field = await c.channel("/orr/field")
        if field["schemaName"] != "foxglove.Grid" or field["encoding"] != "json":
            raise Failure(f"/orr/field is {field['schemaName']} in {field['encoding']}")
        for topic in ["/orr/scene", "/orr/referents", "/orr/status"]:
            await c.channel(topic)
        sub = await c.subscribe("/orr/field")
        grid = await c.receive(grid_of(sub), "a grid on /orr/field")
        data = base64.b64decode(grid["data"])
        if grid["column_count"] != cols or len(data) != rows * cols * 4:
            raise Failure(f"grid has {grid['column_count']} columns and {len(data)} bytes, not {cols} and {rows * cols * 4}")
        print(f"ok: grid {rows} x {cols}, cell {grid['cell_size']['x']} m")

        params = await c.get_parameters([])
        for name in ["recognizer.field.h", "recognizer.field.tau_secs", "recognizer.recognition.n_consecutive",
                     "recognizer.modalities[0].variance_m2", "recognizer.modalities[1].weight"]:
            if name not in params:
                raise Failure(f"{name} is not among the parameters {sorted(params)}")
        print(f"ok: {len(params)} parameters, recognizer.field.h = {params['recognizer.field.h']}")

        await c.send("subscribeParameterUpdates", parameterNames=["recognizer.field.h"])
        answer = await c.set_parameter("recognizer.field.h", -0.2)
        if answer.get("recognizer.field.h") != -0.2:
            raise Failure(f"the set of recognizer.field.h was answered with {answer}")
        await c.receive(
            lambda m: m
            if isinstance(m, dict) and m.get("op") == "parameterValues" and "id" not in m
            and any(p["name"] == "recognizer.field.h" and p.get("value") == -0.2 for p in m["parameters"])
            else None,
            "the update of recognizer.field.h",
        )
        now = await c.get_parameters(["recognizer.field.h"])
        if now != {"recognizer.field.h": -0.2}:
            raise Failure(f"after the set: {now}")
        print("ok: recognizer.field.h set to -0.2, answered, updated and read back")

        tau = params["recognizer.field.tau_secs"]
        answer = await c.set_parameter("recognizer.field.tau_secs", -1.0)
        reason = await c.refusal("recognizer.field.tau_secs")
        if answer.get("recognizer.field.tau_secs") != tau:
            raise Failure(f"the refused set was answered with {answer}, not the old value {tau}")
        print(f"ok: {reason}")
        cell = params["recognizer.table.cell_size_m"]
        await c.set_parameter("recognizer.table.cell_size_m", 0.02)
        reason = await c.refusal("recognizer.table")
        print(f"ok: {reason}")
        now = await c.get_parameters(["recognizer.field.tau_secs", "recognizer.table.cell_size_m"])
        if now != {"recognizer.field.tau_secs": tau, "recognizer.table.cell_size_m": cell}:
            raise Failure(f"a refused set changed something: {now}")
        print("ok: the refused sets changed nothing")


async def get(port: int, names: List[str]) -> None:
    """Prints the values of ``names``."""
    async with websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], max_size=None) as ws:
        print(json.dumps(await Client(ws).get_parameters(names)))


async def watch(port: int, name: str, value: Any) -> None:
    """Waits for an update of ``name`` to ``value``."""
    async with websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], max_size=None) as ws:
        c = Client(ws)
        await c.send("subscribeParameterUpdates", parameterNames=[name])
        # A get after the subscription: once it is answered, the subscription is in place.
        await c.get_parameters([name])
        print("ready", flush=True)
        await c.receive(
            lambda m: m
            if isinstance(m, dict) and m.get("op") == "parameterValues" and "id" not in m
            and any(p["name"] == name and p.get("value") == value for p in m["parameters"])
            else None,
            f"an update of {name} to {value}",
        )
        print(f"ok: {name} updated to {value}")


async def stall(port: int, secs: float) -> None:
    """Subscribes to everything, then reads nothing for ``secs``."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    sock.connect(("127.0.0.1", port))
    async with websockets.connect(
        f"ws://127.0.0.1:{port}", sock=sock, subprotocols=[SUBPROTOCOL], max_size=None, max_queue=1
    ) as ws:
        c = Client(ws)
        for topic in ["/orr/field", "/orr/scene", "/orr/referents", "/orr/status"]:
            await c.subscribe(topic)
        print(f"ok: subscribed to {len(c.channels)} channels, now reading nothing for {secs} s", flush=True)
        # The websockets library reads into its own queue in the background: pause the transport so that
        # nothing is read, as with a client that hangs.
        ws.transport.pause_reading()
        await asyncio.sleep(secs)
    print("ok: stalled client closed")


def main(argv: List[str]) -> int:
    """Runs a subcommand."""
    try:
        if len(argv) == 4 and argv[0] == "check":
            asyncio.run(check(int(argv[1]), int(argv[2]), int(argv[3])))
        elif len(argv) >= 2 and argv[0] == "get":
            asyncio.run(get(int(argv[1]), argv[2:]))
        elif len(argv) == 4 and argv[0] == "watch":
            asyncio.run(watch(int(argv[1]), argv[2], json.loads(argv[3])))
        elif len(argv) == 3 and argv[0] == "stall":
            asyncio.run(stall(int(argv[1]), float(argv[2])))
        else:
            print(__doc__)
            return 2
    except Failure as e:
        print(f"failed: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
