"""The fog server: asyncio, many edges at once, branch computation micro-batched across edges.

Each connection runs the sans-IO protocol; TRUNK tensors from all connections go into one
queue, and a batcher runs every tensor waiting there as one batch of the grouped
all-branches computation in a worker thread, so the event loop stays responsive.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import contextlib
import logging
import secrets
import signal
import time
from dataclasses import dataclass

import numpy as np

from branchguard.engine import Engine, IntegerModel
from branchguard.protocol import (
    NEED_DATA,
    Accept,
    Branches,
    Close,
    Connection,
    ConnectionClosed,
    Error,
    Hello,
    ProtocolViolation,
    Refuse,
    Role,
    Trunk,
)
from branchguard.protocol import events as codes

log = logging.getLogger("branchguard.fog")


@dataclass(frozen=True)
class Tamper:
    """Fault injection: alter branch ``branch`` (-1: a random branch per reply) of every reply
    whose seq is in [from_frame, to_frame) (to_frame 0: forever), flipping every value's LSB."""

    branch: int = -1
    from_frame: int = 1
    to_frame: int = 0

    def active(self, seq: int) -> bool:
        return seq >= self.from_frame and (self.to_frame == 0 or seq < self.to_frame)

    def apply(self, data: bytes, n: int, seq: int) -> bytes:
        if not self.active(seq):
            return data
        k = self.branch if self.branch >= 0 else secrets.randbelow(n)
        out = np.frombuffer(data, np.uint8).reshape(n, -1).copy()
        out[k] ^= 1
        return out.tobytes()


class Batcher:
    """Collects (trunk tensor, future) pairs and computes all branches batch by batch."""

    def __init__(self, engine: Engine, max_batch: int = 16):
        self.engine, self.max_batch = engine, max_batch
        self.queue: asyncio.Queue = asyncio.Queue()
        self.pool = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="fog-branches")
        self.batches = self.items = 0

    async def compute(self, t: np.ndarray) -> tuple[np.ndarray, int]:
        fut = asyncio.get_running_loop().create_future()
        await self.queue.put((t, fut))
        return await fut

    async def run(self) -> None:
        loop = asyncio.get_running_loop()
        while True:
            items = [await self.queue.get()]
            while len(items) < self.max_batch and not self.queue.empty():
                items.append(self.queue.get_nowait())
            x = np.stack([t for t, _ in items])
            t0 = time.perf_counter()
            try:
                out = await loop.run_in_executor(self.pool, self.engine.branches, x)
            except Exception as exc:  # an engine bug must not kill the server
                for _, fut in items:
                    if not fut.done():
                        fut.set_exception(exc)
                continue
            us = int(1e6 * (time.perf_counter() - t0))
            self.batches, self.items = self.batches + 1, self.items + len(items)
            for i, (_, fut) in enumerate(items):
                if not fut.done():
                    fut.set_result((out[i], us))


class FogServer:
    def __init__(self, model: IntegerModel, backend: str = "fast", key: bytes | None = None,
                 tamper: Tamper | None = None, max_batch: int = 16,
                 max_payload: int = 1 << 20, malicious=None):
        self.model, self.key, self.tamper = model, key, tamper
        self.malicious = malicious  # attacks.transforms.AttackConfig: a compromised fog
        self._targeted = None
        if malicious is not None and malicious.mode == "targeted":
            from branchguard.attacks.transforms import Targeted

            self._targeted = Targeted(model, malicious.target_x)
        self.engine = Engine(model, backend)
        self.engine.warm_up()
        self.max_batch, self.max_payload = max_batch, max_payload
        self.fingerprint = bytes.fromhex(model.fingerprint)
        self.trunk_shape = tuple(model.trunk.out_shape)
        self.branch_shape = tuple(model.branches[0].out_shape)
        self.connections = 0
        self._server: asyncio.base_events.Server | None = None

    def check_hello(self, h: Hello) -> Refuse | None:
        """A refusal naming the difference, or None to accept."""
        if h.fingerprint != self.fingerprint:
            return Refuse(codes.FINGERPRINT_MISMATCH,
                          f"model fingerprint mismatch: edge has {h.fingerprint.hex()[:16]}..., "
                          f"fog serves {self.model.fingerprint[:16]}...")
        if h.branches != self.model.num_branches or tuple(h.trunk_shape) != self.trunk_shape or \
                tuple(h.branch_shape) != self.branch_shape:
            return Refuse(codes.SHAPE_MISMATCH,
                          f"shape mismatch: edge N={h.branches} T={h.trunk_shape} "
                          f"B={h.branch_shape}, fog N={self.model.num_branches} "
                          f"T={self.trunk_shape} B={self.branch_shape}")
        if h.auth and self.key is None:
            return Refuse(codes.AUTH_MISMATCH, "edge asks for authenticated mode; this fog has "
                                               "no key (--key-file)")
        if not h.auth and self.key is not None:
            return Refuse(codes.AUTH_MISMATCH, "this fog requires authenticated mode; start the "
                                               "edge with --key-file")
        return None

    async def handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        host, port = writer.get_extra_info("peername")[:2]
        peer = f"{host}:{port}"
        conn = Connection(Role.FOG, self.max_payload, self.key)
        self.connections += 1
        frames = 0
        log.info("edge %s connected", peer)
        try:
            while True:
                data = await reader.read(1 << 16)
                conn.receive_data(data)
                while (ev := conn.next_event()) is not NEED_DATA:
                    if isinstance(ev, Hello):
                        refusal = self.check_hello(ev)
                        if refusal:
                            writer.write(conn.send(refusal))
                            log.info("edge %s refused: %s", peer, refusal.reason)
                            return
                        writer.write(conn.send(Accept(self.fingerprint, self.model.num_branches,
                                                      secrets.token_bytes(16))))
                        log.info("edge %s (%s) accepted, %s mode", peer, ev.name or "unnamed",
                                 "authenticated" if ev.auth else "plain")
                    elif isinstance(ev, Trunk):
                        t = np.frombuffer(ev.data, np.int8).reshape(self.trunk_shape)
                        out, us = await self.batcher.compute(t)
                        reply = out.tobytes()
                        if self.tamper is not None:
                            reply = self.tamper.apply(reply, self.model.num_branches, ev.seq)
                        if self.malicious is not None:
                            wire = await self._malicious_reply(conn, ev.seq, reply, us)
                            if wire is None:
                                continue
                            writer.write(wire)
                        else:
                            writer.write(conn.send(Branches(ev.seq, reply, us)))
                        frames += 1
                    elif isinstance(ev, ProtocolViolation):
                        writer.write(conn.send(Error(ev.code, ev.reason)))
                        log.warning("edge %s protocol error: %s", peer, ev.reason)
                        return
                    elif isinstance(ev, (Close, ConnectionClosed, Error)):
                        why = f": {ev.reason}" if isinstance(ev, Error) else ""
                        log.info("edge %s closed after %d frames%s", peer, frames, why)
                        return
                await writer.drain()
                if not data:
                    return
        except (ConnectionError, asyncio.IncompleteReadError) as exc:
            log.info("edge %s dropped after %d frames (%s)", peer, frames, type(exc).__name__)
        finally:
            writer.close()

    async def _malicious_reply(self, conn: Connection, seq: int, reply: bytes,
                               us: int) -> bytes | None:
        """A compromised fog: it holds the key, so only verification can catch it."""
        from branchguard.attacks.transforms import transform_reply

        cfg = self.malicious
        if not cfg.active(seq):
            cfg.history.append((seq, reply))
            return conn.send(Branches(seq, reply, us))
        if cfg.mode == "delay":
            await asyncio.sleep((cfg.delay_ms + cfg.rng.uniform(0, cfg.jitter_ms)) / 1000)
        elif cfg.mode == "drop" and cfg.rng.random() < cfg.drop_fraction:
            conn.unanswered.popleft()  # never answer: the edge's deadline expires
            return None
        elif cfg.mode == "garbage":
            conn.unanswered.popleft()
            return b"XX" + bytes(30)
        else:  # "reorder" from a fog means answering with the previous frame's branches
            reply = transform_reply(cfg, seq, reply, self.model.num_branches, self._targeted)
        return conn.send(Branches(seq, reply, us))

    async def serve(self, host: str, port: int, ready=None) -> None:
        """Serve until SIGINT/SIGTERM (or cancellation); ``ready(port)`` is called once bound."""
        self.batcher = Batcher(self.engine, self.max_batch)
        batch_task = asyncio.create_task(self.batcher.run())
        self._server = await asyncio.start_server(self.handle, host, port)
        bound = self._server.sockets[0].getsockname()[1]
        log.info("fog listening on %s:%d, model %s, %d branches", host, bound,
                 self.model.fingerprint[:16], self.model.num_branches)
        if ready:
            ready(bound)
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            with contextlib.suppress(NotImplementedError, RuntimeError):  # not the main thread
                loop.add_signal_handler(sig, stop.set)
        try:
            await stop.wait()
        finally:
            self._server.close()
            await self._server.wait_closed()
            batch_task.cancel()
            self.batcher.pool.shutdown(wait=False)
            log.info("fog stopped: %d connections, %d frames in %d batches", self.connections,
                     self.batcher.items, self.batcher.batches)
