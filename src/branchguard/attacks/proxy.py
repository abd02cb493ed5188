"""A man in the middle between edge and fog that speaks the protocol's framing.

It forwards edge->fog bytes untouched and rewrites fog->edge BRANCHES messages per attack
mode. It has no key: against authenticated mode it can only alter, replay, reorder, delay
or drop sealed bytes, all of which the edge must reject or treat as link loss.
"""

from __future__ import annotations

import asyncio
import logging
import struct

from branchguard.attacks.transforms import AttackConfig, Targeted, transform_reply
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
    def __init__(self, cfg: AttackConfig, upstream: tuple[str, int], model=None):
        self.cfg, self.upstream = cfg, upstream
        self.targeted = Targeted(model, cfg.target_x) if cfg.mode == "targeted" else None
        self.n = model.num_branches if model is not None else None
        self.touched = 0

    def _touch(self, seq: int) -> None:
        self.touched += 1
        log.info("touched frame %d (%s)", seq, self.cfg.mode)

    def _rewrite(self, msg: bytes) -> bytes:
        """One BRANCHES message after a byte-level attack."""
        magic, version, mtype, flags, reserved, seq, length = HEADER.unpack_from(msg)
        payload = msg[HEADER_BYTES:]
        cfg = self.cfg
        if flags & SEALED:  # no key: alter the ciphertext blindly, or replay old ciphertext
            cfg.history.append((seq, payload))
            if cfg.mode in ("replay", "stale"):
                lag = cfg.replay_lag if cfg.mode == "replay" else 1
                old = [d for s, d in cfg.history if s == seq - lag]
                return msg[:HEADER_BYTES] + old[0] if old else msg
            i = cfg.rng.randrange(4, len(payload))
            return msg[:HEADER_BYTES] + payload[:i] + bytes([payload[i] ^ 1]) + payload[i + 1:]
        n = self.n or 1
        data = transform_reply(cfg, seq, payload[4:], n, self.targeted)
        return msg[:HEADER_BYTES] + payload[:4] + data

    async def _down(self, fog_r, edge_w) -> None:
        cfg, held = self.cfg, None
        async for msg in _messages(fog_r):
            mtype, seq = msg[3], HEADER.unpack_from(msg)[5]
            if mtype != MessageType.BRANCHES or not cfg.active(seq):
                if mtype == MessageType.BRANCHES:
                    cfg.history.append((seq, msg[HEADER_BYTES:] if msg[4] & SEALED else
                                        msg[HEADER_BYTES + 4:]))
                edge_w.write(msg)
                await edge_w.drain()
                continue
            mode = cfg.mode
            if mode in ("drop", "delay", "reorder", "garbage"):
                self._touch(seq)
            if mode == "drop":
                if cfg.rng.random() < cfg.drop_fraction:
                    continue
            elif mode == "delay":
                await asyncio.sleep((cfg.delay_ms + cfg.rng.uniform(0, cfg.jitter_ms)) / 1000)
            elif mode == "reorder":
                if held is None:
                    held = msg
                    continue
                edge_w.write(msg)
                msg, held = held, None
            elif mode == "garbage":
                if cfg.garbage == "truncate":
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

    async def serve(self, host: str, port: int, ready=None) -> None:
        server = await asyncio.start_server(self.handle, host, port)
        bound = server.sockets[0].getsockname()[1]
        log.info("attack proxy %s on %s:%d -> %s:%d", self.cfg.mode, host, bound, *self.upstream)
        if ready:
            ready(bound)
        async with server:
            await server.serve_forever()
