"""The live stream under both names of Foxglove's WebSocket protocol.

The foxglove SDK's server negotiates only ``foxglove.sdk.v1`` and answers HTTP 400 to a client
that offers just the older name ``foxglove.websocket.v1`` (older Foxglove and Lichtblick builds,
the ``foxglove-websocket`` client libraries). The framing is the same (serverInfo, advertise,
subscribe, binary messageData), so :class:`Relay` listens on the user's port, accepts either
name, and relays every frame both ways to the SDK server on a private loopback port. Runs its
own asyncio loop in a daemon thread; localhost only, like the server it fronts.
"""

from __future__ import annotations

import asyncio
import threading
from typing import Any

SUBPROTOCOLS = ("foxglove.websocket.v1", "foxglove.sdk.v1")
"""What the relay accepts from a viewer; it speaks ``foxglove.sdk.v1`` to the SDK's server."""


class Relay:
    """Accept viewers on ``host:port`` (0: any free port, read :attr:`port`) and relay them to the
    SDK server on ``host:upstream``. Raises OSError when the port cannot be bound."""

    def __init__(self, host: str, port: int, upstream: int) -> None:
        self.host, self.upstream = host, int(upstream)
        self.port = 0
        self._loop = asyncio.new_event_loop()
        self._server: Any = None
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, args=(int(port),), name="homebot-live-relay", daemon=True)
        self._thread.start()
        self._ready.wait(timeout=10.0)
        if self._error is not None:
            raise self._error
        if not self._ready.is_set():
            raise OSError(f"the live relay did not start on {host}:{port}")

    def _run(self, port: int) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self._start(port))
        except BaseException as exc:  # noqa: BLE001 - raised in the constructor's thread
            self._error = exc
            self._ready.set()
            return
        self._ready.set()
        self._loop.run_forever()

    async def _start(self, port: int) -> None:
        from websockets.asyncio.server import serve

        self._server = await serve(self._serve, self.host, port, subprotocols=list(SUBPROTOCOLS),  # type: ignore[arg-type]
                                   max_size=None, compression=None)
        self.port = int(next(iter(self._server.sockets)).getsockname()[1])

    async def _serve(self, viewer: Any) -> None:
        from websockets.asyncio.client import connect

        try:
            async with connect(f"ws://{self.host}:{self.upstream}", subprotocols=["foxglove.sdk.v1"],  # type: ignore[list-item]
                               max_size=None, compression=None) as sdk:
                pumps = [asyncio.ensure_future(_pump(viewer, sdk)), asyncio.ensure_future(_pump(sdk, viewer))]
                _, pending = await asyncio.wait(pumps, return_when=asyncio.FIRST_COMPLETED)
                for p in pending:
                    p.cancel()
        except OSError:
            await viewer.close(code=1011, reason="the live stream is not available")

    def close(self) -> None:
        async def stop() -> None:
            if self._server is not None:
                self._server.close()
                await self._server.wait_closed()

        if self._thread.is_alive():
            try:
                asyncio.run_coroutine_threadsafe(stop(), self._loop).result(timeout=5.0)
            except Exception:  # noqa: BLE001, S110 - closing anyway
                pass
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(timeout=5.0)


async def _pump(src: Any, dst: Any) -> None:
    from websockets.exceptions import ConnectionClosed

    try:
        async for frame in src:
            await dst.send(frame)
    except ConnectionClosed:
        pass
