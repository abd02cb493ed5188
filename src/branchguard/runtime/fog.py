"""The fog server: asyncio, many edges at once, branch computation micro-batched across edges
and shed so that every frame it computes can still be answered in time.

Each connection runs the sans-IO protocol. TRUNK tensors from all sessions go into one
queue in arrival order; a scheduler computes them in batches in a worker thread and
predicts, from the measured cost of a batch, when each queued frame would be answered. A
frame that would wait behind others past ``budget_ms`` from its arrival is declined at once
(DECLINE, server busy, with a hint of when to try again) instead of being computed for an
edge that has stopped waiting; when several frames compete, the one whose session was served
most in the last second goes, so an overloaded fog shares its capacity fairly. A frame that
finds a compute slot idle is always computed, whatever the cost model says: on a machine too
slow for the budget the fog still serves what it can, and every computed batch corrects the
cost model, so a wrong start-up measurement heals with the next frames. Work for closed
connections is dropped.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import math
import secrets
import signal
import socket
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from branchguard.engine import Engine, IntegerModel, backends
from branchguard.protocol import (
    DEFAULT_MAX_PAYLOAD,
    NEED_DATA,
    Accept,
    Close,
    Code,
    Connection,
    ConnectionClosed,
    Error,
    Hello,
    LocalProtocolError,
    Offer,
    ProtocolViolation,
    Refuse,
    Role,
    State,
    Trunk,
    cpx,
    refusal,
)
from branchguard.runtime.metrics import FogMetrics, NoMetrics
from branchguard.runtime.pool import ComputePool, LocalPool
from branchguard.runtime.scheduler import CostModel, Job, Scheduler
from branchguard.runtime.session import MAX_PENDING, ReplyHook, Session
from branchguard.runtime.transport import CpxStreamReader, CpxStreamWriter

log = logging.getLogger("branchguard.fog")
LINGER_S = 2.0            # on stopping: how long a connection drains before it is closed


@dataclass
class FogConfig:
    backend: str                    # decided once by whoever makes the config (cli: --backend,
    #                                 torch on a GPU, or the measured fastest exact CPU one)
    key: bytes | None = None        # pre-shared key: authenticated mode only
    max_batch: int = 16             # most frames computed in one batch
    max_payload: int = DEFAULT_MAX_PAYLOAD
    budget_ms: float = 200.0        # a frame not answerable within this of arrival: DECLINE
    max_sessions: int = 512         # further HELLOs are refused with code 5 (server busy)
    threads: int = 1                # compute threads of the engine
    transport: str = "tcp"          # tcp, or cpx: messages in CPX packets (protocol/cpx.py)
    device: str = "cpu"             # the torch backend on CUDA: "cuda" or "cuda:N"
    cost_scale: float = 1.0         # fault injection: multiplies the start-up cost measurement


def _ending(ev) -> str:
    """How a session the edge ended ended, for the edge book."""
    if isinstance(ev, Error):
        return f"ERROR {int(ev.code)} from the edge: {ev.reason}"
    return f"CLOSE {ev.code}" if isinstance(ev, Close) else "connection closed"


class FogServer:
    def __init__(self, model: IntegerModel, cfg: FogConfig,
                 reply_hook: ReplyHook | None = None,
                 on_event: Callable[[dict], None] | None = None, pool: ComputePool | None = None,
                 metrics: FogMetrics | None = None):
        """``pool`` computes the branches (default: a LocalPool on this process's engine; the
        fleet package has a Ray Serve pool); ``metrics``: Prometheus metrics to update."""
        model.check_split()
        self.model, self.cfg = model, cfg
        self.reply_hook = reply_hook
        self._on_event = on_event
        self.metrics = metrics = metrics if metrics is not None else NoMetrics()
        self.metrics_port: int | None = None  # set by whoever serves the metrics
        if pool is None:
            engine = Engine(model, self.cfg.backend, self.cfg.device, self.cfg.threads)
            engine.warm_up()
            pool = LocalPool(engine)
        self.pool = pool
        self.native_isa = backends.code_path(self.cfg.backend)
        self.backend_label = self.cfg.backend + (f" ({self.native_isa})" if self.native_isa
                                                 else "")
        self.trunk_shape = tuple(model.trunk.out_shape)
        self.cost = CostModel.measure(pool.compute_blocking, self.trunk_shape,
                                      self.cfg.max_batch)
        if self.cfg.cost_scale != 1.0:  # fault injection: a wrong start-up measurement
            self.cost.a *= self.cfg.cost_scale
            self.cost.c *= self.cfg.cost_scale
        metrics.replicas.set(pool.replicas)
        if metrics.enabled:
            pool.observe = lambda replica, s: metrics.replica_compute.labels(replica).observe(s)
        self.offer = Offer.for_model(model, self.cfg.key is not None, self.cfg.max_payload)
        self.sessions: set[Session] = set()
        self.connections = self.refused_busy = 0
        self._handlers: set[asyncio.Task] = set()
        self._stopping = False

    def emit(self, event: str, **fields) -> None:
        """One structured event (``--events``: a JSON line) for programs that watch the fog."""
        if self._on_event is not None:
            self._on_event({"event": event, **fields})

    def check_hello(self, h: Hello) -> Refuse | None:
        """A refusal naming every difference, or server busy, or None to accept."""
        refuse = refusal(h, self.offer)
        if refuse is None and len(self.sessions) >= self.cfg.max_sessions:
            self.refused_busy += 1
            refuse = Refuse(Code.BUSY, f"server busy: {len(self.sessions)} sessions open, the "
                                       f"most this fog serves (--max-sessions)")
        if refuse is not None:
            self.metrics.refusals.labels(str(int(refuse.code))).inc()
        return refuse

    async def handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        self._handlers.add(asyncio.current_task())
        try:
            await self._handle(reader, writer)
        except asyncio.CancelledError:  # shutdown (see _shutdown): end quietly
            pass
        finally:
            try:
                if self._stopping:
                    await self._linger(reader, writer)
            finally:
                self._handlers.discard(asyncio.current_task())
                writer.close()

    async def _linger(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        """A goodbye that arrives: hand what is written (CLOSE last) to the kernel, half-close,
        and discard what the edge still sends until it closes too, for at most LINGER_S.
        Closing a TCP socket that holds unread bytes answers with RST, and an RST makes the
        peer discard what it has not read yet: the CLOSE."""
        deadline = time.monotonic() + LINGER_S
        reading = asyncio.ensure_future(self._discard(reader))
        try:
            with contextlib.suppress(ConnectionError, OSError, asyncio.TimeoutError):
                await asyncio.wait_for(writer.drain(), max(0.0, deadline - time.monotonic()))
                if writer.can_write_eof():
                    writer.write_eof()
                await asyncio.wait_for(asyncio.shield(reading),
                                       max(0.0, deadline - time.monotonic()))
        finally:
            reading.cancel()

    @staticmethod
    async def _discard(reader: asyncio.StreamReader) -> None:
        with contextlib.suppress(ConnectionError, OSError):
            while await reader.read(1 << 16):
                pass

    async def _handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        host, port = writer.get_extra_info("peername")[:2]
        peer = f"{host}:{port}"
        if self.cfg.transport == "cpx":
            reader, writer = CpxStreamReader(reader), CpxStreamWriter(writer)
        conn = Connection(Role.FOG, self.cfg.max_payload, self.cfg.key)
        self.connections += 1
        self.metrics.connections.inc()
        session: Session | None = None
        budget = self.cfg.budget_ms / 1000
        high_water = 4 * (conn.max_payload + 64)
        log.info("edge %s connected", peer)
        try:
            while True:
                data = await reader.read(1 << 16)
                if self._stopping:
                    return  # CLOSE is written; _linger discards the rest
                conn.receive_data(data)
                while (ev := conn.next_event()) is not NEED_DATA:
                    if isinstance(ev, Trunk):
                        t = np.frombuffer(ev.data, np.int8).reshape(self.trunk_shape)
                        now = time.monotonic()
                        self.scheduler.submit(Job(session, ev.seq, t, now, now + budget,
                                                  session.open_slot(ev.seq)))
                    elif isinstance(ev, Hello):
                        if self._stopping:
                            return
                        session = self._greet(conn, writer, peer, ev)
                        if session is None:
                            return
                    elif isinstance(ev, ProtocolViolation):
                        self._violation(conn, writer, peer, ev, session)
                        return
                    elif isinstance(ev, (Close, ConnectionClosed, Error)):
                        why = f": {ev.reason}" if isinstance(ev, Error) else ""
                        if session is not None:
                            session.ended = _ending(ev)
                        log.info("edge %s closed after %d frames%s", peer,
                                 session.served if session else 0, why)
                        self.emit("closed", peer=peer, frames=session.served if session else 0,
                                  how=type(ev).__name__)
                        return
                if not data:
                    return
                # an edge that does not read its replies: stop reading its frames until it does
                if writer.transport.get_write_buffer_size() > high_water:
                    await writer.drain()
                while (session is not None and session.pending() >= MAX_PENDING
                       and not session.sender.done()):
                    session.room.clear()
                    await session.room.wait()
        except cpx.CpxViolation as exc:     # bad transport input: as bad protocol input
            with contextlib.suppress(Exception):
                writer.write(conn.send(Error(Code.MALFORMED, f"CPX: {exc}")))
            log.warning("edge %s CPX error: %s", peer, exc)
            if session is not None:
                session.ended = f"ERROR {int(Code.MALFORMED)} sent: CPX: {exc}"
            self.metrics.errors.labels(str(int(Code.MALFORMED))).inc()
            self.emit("protocol-error", peer=peer, code=int(Code.MALFORMED),
                      reason=f"CPX: {exc}", frames=session.served if session else 0)
        except (ConnectionError, OSError) as exc:
            log.info("edge %s dropped after %d frames (%s)", peer,
                     session.served if session else 0, type(exc).__name__)
            if session is not None:
                session.ended = f"dropped ({type(exc).__name__})"
            self.emit("closed", peer=peer, frames=session.served if session else 0,
                      how=type(exc).__name__)
        finally:
            if session is not None:
                session.close()
                self.sessions.discard(session)
                self.scheduler.forget(session)
                self.metrics.sessions.set(len(self.sessions))
                if session.book is not None:
                    self.metrics.edges.closed(session.book, session.ended or
                                              ("fog stopped" if self._stopping else
                                               "connection closed"))

    def _greet(self, conn: Connection, writer, peer: str, ev: Hello) -> Session | None:
        """Answer a HELLO: REFUSE (None), or ACCEPT and the new session."""
        refuse = self.check_hello(ev)
        if refuse:
            writer.write(conn.send(refuse))
            log.info("edge %s refused: %s", peer, refuse.reason)
            self.emit("refused", peer=peer, code=int(refuse.code), reason=refuse.reason)
            return None
        writer.write(conn.send(Accept(self.offer.fingerprint, self.offer.branches,
                                      secrets.token_bytes(16))))
        session = Session(conn, writer, peer, ev.name, self.model.num_branches,
                          self.reply_hook)
        session.auth = bool(ev.auth)
        self.sessions.add(session)
        self.metrics.sessions.set(len(self.sessions))
        session.book = self.metrics.edges.opened(session)
        log.info("edge %s (%s) accepted, %s mode", peer, ev.name or "unnamed",
                 "authenticated" if ev.auth else "plain")
        self.emit("accepted", peer=peer, name=ev.name, auth=bool(ev.auth))
        return session

    def _violation(self, conn: Connection, writer, peer: str, ev: ProtocolViolation,
                   session: Session | None) -> None:
        """The edge broke the protocol: ERROR with the code, counted and reported."""
        writer.write(conn.send(Error(ev.code, ev.reason)))
        log.warning("edge %s protocol error: %s", peer, ev.reason)
        if session is not None:
            session.ended = f"ERROR {int(ev.code)} sent: {ev.reason}"
        self.metrics.errors.labels(str(int(ev.code))).inc()
        if ev.code == Code.AUTH_FAILED:
            self.metrics.auth_failures.inc()
        self.emit("protocol-error", peer=peer, code=int(ev.code), reason=ev.reason,
                  frames=session.served if session else 0)

    def close(self) -> None:
        """Release the pool (its threads, or its Ray Serve app); after serve() has returned."""
        self.pool.close()

    async def serve(self, sock: socket.socket, ready: Callable[[int], None] | None = None) -> None:
        """Serve on the listening ``sock`` until SIGINT/SIGTERM (or cancellation); ``ready``
        is called with the port once serving. Stopping closes the listener, sends CLOSE to
        every open session and ends without a traceback."""
        self.scheduler = Scheduler(self.pool, self.cost, self.cfg.max_batch, self.metrics)
        warm = getattr(self.pool, "warm", None)  # a pool whose first call sets up a transport
        if warm is not None:
            await warm(np.zeros((1, *self.trunk_shape), np.int8))
        batch_task = asyncio.create_task(self.scheduler.run())
        server = await asyncio.start_server(self.handle, sock=sock)
        host, bound = sock.getsockname()[:2]
        log.info("fog listening on %s:%d, model %s, %d branches, backend %s, budget %.0f ms "
                 "(a batch of 1 takes %.1f ms, each further frame %.1f ms)", host, bound,
                 self.model.fingerprint[:16], self.model.num_branches, self.backend_label,
                 self.cfg.budget_ms, 1000 * self.cost.predict(1), 1000 * self.cost.c)
        frame_ms = 1000 * self.cost.predict(1)
        if frame_ms > self.cfg.budget_ms:
            log.warning("one frame takes %.0f ms on this machine, more than the %.0f ms budget: "
                        "the fog computes every frame that finds it idle and declines those "
                        "that would queue behind it; --budget-ms %d lets frames wait their "
                        "turn", frame_ms, self.cfg.budget_ms, math.ceil(3 * frame_ms))
        self.emit("listening", host=host, port=bound, backend=self.cfg.backend,
                  native_isa=self.native_isa, frame_ms=round(frame_ms, 2),
                  fingerprint=self.model.fingerprint, budget_ms=self.cfg.budget_ms,
                  pool=type(self.pool).__name__, replicas=self.pool.replicas,
                  pool_shared=getattr(self.pool, "shared", False),
                  metrics_port=self.metrics_port)
        if ready:
            ready(bound)
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            with contextlib.suppress(NotImplementedError, RuntimeError):  # not the main thread
                loop.add_signal_handler(sig, stop.set)
        start = getattr(self.reply_hook, "start", None)
        if start is not None:   # the hook's own wiring (an attack's signal switch, ...)
            start(loop, self.emit)
        try:
            await stop.wait()
        finally:
            await self._shutdown(server, batch_task)

    async def _shutdown(self, server: asyncio.base_events.Server, batch_task: asyncio.Task) -> None:
        self._stopping = True
        server.close()
        closed = 0
        for s in list(self.sessions):
            with contextlib.suppress(LocalProtocolError, ConnectionError, RuntimeError):
                if s.conn.state is State.READY:
                    s.writer.write(s.conn.send(Close(0)))
                    closed += 1
            s.close()   # its replies not yet written are dropped: CLOSE is next on the wire
        for t in list(self._handlers):
            t.cancel()  # each stops reading frames and lingers (handle, _linger)
        if self._handlers:
            await asyncio.wait(list(self._handlers), timeout=LINGER_S + 1.0)
        for t in list(self._handlers):
            t.cancel()
        batch_task.cancel()
        with contextlib.suppress(asyncio.CancelledError):
            await batch_task
        await self.scheduler.stop()
        sc = self.scheduler
        log.info("fog stopped: %d connections (%d sessions closed with CLOSE, %d refused busy), "
                 "%d frames computed in %d batches, %d declined (busy), %d dropped (edge gone)",
                 self.connections, closed, self.refused_busy, sc.computed, sc.batches,
                 sc.declined, sc.dropped)
        self.emit("stopped", connections=self.connections, closed_sessions=closed,
                  refused_busy=self.refused_busy, computed=sc.computed, batches=sc.batches,
                  declined=sc.declined, dropped=sc.dropped)
