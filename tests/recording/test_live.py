"""``homebot run --live``: a WebSocket client speaking Foxglove's protocol connects to 127.0.0.1,
sees the channels advertised, subscribes and receives messageData frames while the mission runs.

The foxglove SDK's server negotiates ``foxglove.sdk.v1``, the current name of the ws-protocol
(``foxglove.websocket.v1``'s advertise/subscribe/messageData framing); the client offers both,
as Foxglove's app does."""

from __future__ import annotations

import json
import socket
import struct
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("foxglove")
ws_client = pytest.importorskip("websockets.sync.client")

from engine.cli import main

ROOT = Path(__file__).resolve().parents[2]
PROTOCOLS = ["foxglove.websocket.v1", "foxglove.sdk.v1"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _connect(port: int, deadline: float):  # type: ignore[no-untyped-def]
    while True:
        try:
            return ws_client.connect(f"ws://127.0.0.1:{port}", subprotocols=PROTOCOLS, open_timeout=2)
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.05)


def test_live_stream_advertises_and_sends_messages() -> None:
    port = _free_port()
    rc: list[int] = []
    run = threading.Thread(target=lambda: rc.append(main([
        "run", str(ROOT / "missions/examples/patrol.yaml"), "--backend", "dry", "--stub", "navigate=succeeded@0.5",
        "--live", "--port", str(port), "--realtime", "--period", "0.1"])), daemon=True)  # ~3 s, 20 state changes
    run.start()
    ws = _connect(port, time.monotonic() + 20)
    assert ws.subprotocol in PROTOCOLS
    channels: dict[int, dict] = {}
    received: dict[str, list[int]] = {}
    subscribed: dict[int, str] = {}
    deadline = time.monotonic() + 20
    with ws:
        while time.monotonic() < deadline and not ("/mission/active" in received and len(received["/mission/active"]) >= 2):
            try:
                frame = ws.recv(timeout=0.5)
            except TimeoutError:
                if not run.is_alive():
                    break
                continue
            if isinstance(frame, str):
                msg = json.loads(frame)
                if msg["op"] == "serverInfo":
                    assert msg["name"]
                elif msg["op"] == "advertise":
                    subs = []
                    for ch in msg["channels"]:
                        channels[ch["id"]] = ch
                        sid = len(subscribed) + 1
                        subscribed[sid] = ch["topic"]
                        subs.append({"id": sid, "channelId": ch["id"]})
                    ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
            else:  # binary messageData: opcode 1, subscription id (u32), log time (u64 ns), payload
                assert frame[0] == 0x01
                sid, log_time = struct.unpack_from("<IQ", frame, 1)
                received.setdefault(subscribed[sid], []).append(log_time)
                if subscribed[sid] == "/mission/active":
                    payload = json.loads(frame[13:])
                    assert abs(payload["t"] - log_time / 1e9) < 1e-6  # stamped with the run's time
    run.join(timeout=30)
    topics = {ch["topic"]: ch for ch in channels.values()}
    assert "/mission/active" in topics and topics["/mission/active"]["encoding"] == "json"
    assert topics["/mission/active"]["schemaName"] == "homebot.ActiveStates"
    assert len(received.get("/mission/active", [])) >= 2
    assert received["/mission/active"] == sorted(received["/mission/active"])
    assert rc == [0]


def test_live_listens_on_localhost_only() -> None:
    from engine.recording import Recorder

    rec = Recorder(live_port=0)
    try:
        assert rec.port
        with socket.socket() as s:  # reachable on loopback
            s.settimeout(2)
            s.connect(("127.0.0.1", rec.port))
        from engine.recording.recorder import LIVE_HOST

        assert LIVE_HOST == "127.0.0.1"
    finally:
        rec.close()


def test_live_accepts_the_older_protocol_name() -> None:
    """A viewer that offers only ``foxglove.websocket.v1`` (which the SDK's own server refuses)
    is served through the relay: serverInfo, the advertised channels, and their messages."""
    from engine.recording import Recorder
    from engine.recording.recorder import ACTIVE_SCHEMA

    rec = Recorder(live_port=0)
    try:
        rec.log_json("/mission/active", ACTIVE_SCHEMA, {"tick": 0, "t": 0.0, "status": "running", "active": ["a"]})
        with _connect_only(rec.port, ["foxglove.websocket.v1"]) as ws:
            assert ws.subprotocol == "foxglove.websocket.v1"
            info = json.loads(ws.recv(timeout=5))
            assert info["op"] == "serverInfo"
            adv = json.loads(ws.recv(timeout=5))
            assert adv["op"] == "advertise"
            (ch,) = [c for c in adv["channels"] if c["topic"] == "/mission/active"]
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": ch["id"]}]}))
            time.sleep(0.2)  # the subscription reaches the SDK's server through the relay
            rec.t = 1.25
            rec.log_json("/mission/active", ACTIVE_SCHEMA, {"tick": 25, "t": 1.25, "status": "running", "active": ["b"]})
            frame = ws.recv(timeout=5)
            while isinstance(frame, str):  # status or other text ops
                frame = ws.recv(timeout=5)
            sid, log_time = struct.unpack_from("<IQ", frame, 1)
            assert frame[0] == 0x01 and sid == 7 and log_time == 1_250_000_000
            assert json.loads(frame[13:])["active"] == ["b"]
    finally:
        rec.close()


def _connect_only(port: int, protocols: list[str]):  # type: ignore[no-untyped-def]
    return ws_client.connect(f"ws://127.0.0.1:{port}", subprotocols=protocols, open_timeout=5)
