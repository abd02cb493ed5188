"""A man in the middle between edge and fog that speaks the protocol's framing.

It forwards edge->fog bytes untouched and rewrites fog->edge BRANCHES messages per attack
mode. It has no key: against authenticated mode it can only alter, replay, reorder, delay
or drop sealed bytes, all of which the edge must reject or treat as link loss.
"""

from __future__ import annotations

import asyncio
import logging
import struct
from collections.abc import Callable

from branchguard.attacks.transforms import (
    AttackConfig,
    AttackMode,
    Garbage,
    Targeted,
    transform_reply,
)
from branchguard.protocol import MessageType
from branchguard.protocol.connection import HEADER, HEADER_BYTES, SEALED

log = logging.getLogger("branchguard.attack")


async def _messages(reader: asyncio.StreamReader):
    """Whole protocol messages (header + payload) from a stream; stops at EOF or garbage."""
    while True:
        try:
            header = await reader.readexactly(HEADER_BYTES)
            length = HEADER.unpack(header)[-1]
            if length > 1 << 24:
                return
            yield header + await reader.readexactly(length)
        except (asyncio.IncompleteReadError, ConnectionError, struct.error):
            return


class MitmProxy:
    def __init__(self, cfg: AttackConfig, upstream: tuple[str, int], model=None,
                 on_event: Callable[[dict], None] | None = None):
        self.cfg, self.upstream = cfg, upstream
        self.targeted = Targeted(model, cfg.target_x) if cfg.mode is AttackMode.TARGETED \
            else None
        self.n = model.num_branches if model is not None else None
        self.touched = 0
        self._on_event = on_event

    def emit(self, event: str, **fields) -> None:
        if self._on_event is not None:
            self._on_event({"event": event, **fields})

    def _touch(self, seq: int) -> None:
        self.touched += 1
        log.info("touched frame %d (%s)", seq, self.cfg.mode.value)
        self.emit("touched", seq=seq, mode=self.cfg.mode.value)

    def _rewrite(self, msg: bytes) -> bytes:
        """One BRANCHES message after a byte-level attack."""
        magic, version, mtype, flags, reserved, seq, length = HEADER.unpack_from(msg)
        payload = msg[HEADER_BYTES:]
        cfg = self.cfg
        if flags & SEALED:  # no key: alter the ciphertext blindly, or replay old ciphertext
            cfg.remember(seq, payload)
            if cfg.mode in (AttackMode.REPLAY, AttackMode.STALE):
                old = cfg.earlier(seq)
                return msg if old is None else msg[:HEADER_BYTES] + old
            i = cfg.rng.randrange(4, len(payload))
            return msg[:HEADER_BYTES] + payload[:i] + bytes([payload[i] ^ 1]) + payload[i + 1:]
        data = transform_reply(cfg, seq, payload[4:], self.n or 1, self.targeted)
        return msg[:HEADER_BYTES] + payload[:4] + data

    async def _down(self, fog_r, edge_w) -> None:
        cfg, held = self.cfg, None
        async for msg in _messages(fog_r):
            mtype, seq = msg[3], HEADER.unpack_from(msg)[5]
            if mtype != MessageType.BRANCHES or not cfg.active(seq):
                if mtype == MessageType.BRANCHES:
                    cfg.remember(seq, msg[HEADER_BYTES:] if msg[4] & SEALED else
                                 msg[HEADER_BYTES + 4:])
                edge_w.write(msg)
                await edge_w.drain()
                continue
            mode = cfg.mode
            if mode in (AttackMode.DROP, AttackMode.DELAY, AttackMode.REORDER,
                        AttackMode.GARBAGE):
                self._touch(seq)
            if mode is AttackMode.DROP:
                if cfg.rng.random() < cfg.drop_fraction:
                    continue
            elif mode is AttackMode.DELAY:
                await asyncio.sleep((cfg.delay_ms + cfg.rng.uniform(0, cfg.jitter_ms)) / 1000)
            elif mode is AttackMode.REORDER:
                if held is None:
                    held = msg
                    continue
                edge_w.write(msg)
                msg, held = held, None
            elif mode is AttackMode.GARBAGE:
                if cfg.garbage is Garbage.TRUNCATE:
                    edge_w.write(msg[:len(msg) // 2])
                    await edge_w.drain()
                    edge_w.close()
                    return
                msg = b"XX" + msg[2:]
            else:
                new = self._rewrite(msg)
                if new != msg:  # replay/stale have nothing to send before enough history
                    self._touch(seq)
                msg = new
            edge_w.write(msg)
            await edge_w.drain()

    async def _up(self, edge_r, fog_w) -> None:
        try:
            while data := await edge_r.read(1 << 16):
                fog_w.write(data)
                await fog_w.drain()
        except ConnectionError:
            pass
        finally:
            fog_w.close()

    async def handle(self, edge_r, edge_w) -> None:
        try:
            fog_r, fog_w = await asyncio.open_connection(*self.upstream)
        except OSError as exc:
            log.warning("upstream %s:%d unreachable (%s)", *self.upstream, exc)
            edge_w.close()
            return
        up = asyncio.create_task(self._up(edge_r, fog_w))
        try:
            await self._down(fog_r, edge_w)
        except ConnectionError:
            pass
        finally:
            up.cancel()
            edge_w.close()
            fog_w.close()

    async def serve(self, sock, ready=None) -> None:
        """Serve on the listening ``sock`` until cancelled; ``ready(port)`` once serving."""
        server = await asyncio.start_server(self.handle, sock=sock)
        host, bound = sock.getsockname()[:2]
        log.info("attack proxy %s on %s:%d -> %s:%d", self.cfg.mode.value, host, bound,
                 *self.upstream)
        self.emit("listening", host=host, port=bound, mode=self.cfg.mode.value)
        if self.cfg.switch:
            from branchguard.attacks.switch import install_switch

            install_switch(asyncio.get_running_loop(), self.cfg, self.emit)
        if ready:
            ready(bound)
        async with server:
            await server.serve_forever()
