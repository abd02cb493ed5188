"""The edge runtime: trunk -> send T -> verify K random branches while waiting -> head or fallback.

Blocking sockets with deadlines: the reply is read only after the verification branches are
computed, so the link and the edge's own computation overlap as in the paper's latency model.
The verified branches are chosen with ``secrets``, so a fog or a man in the middle cannot
predict them. Nothing the link or the fog does stops the edge: a lost link, a refusal, a
declined frame or an authentication failure each yields a pose from the fallback (or hover)
and a reason, and the edge keeps reconnecting with backoff.
"""

from __future__ import annotations

import contextlib
import logging
import secrets
import socket
import time
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from branchguard.engine import Engine, IntegerModel, fastest_cpu_backend
from branchguard.errors import BranchguardError
from branchguard.protocol import (
    DEFAULT_MAX_PAYLOAD,
    NEED_DATA,
    Accept,
    Branches,
    Close,
    Code,
    Connection,
    ConnectionClosed,
    Decline,
    Error,
    Hello,
    ProtocolViolation,
    Refuse,
    Role,
    State,
    Trunk,
)
from branchguard.runtime.options import EdgeOptions, OnAlarm  # noqa: F401 - re-exported
from branchguard.runtime.transport import CpxSocket
from branchguard.runtime.trust import TrustMonitor, TrustState

_rng = secrets.SystemRandom()
log = logging.getLogger("branchguard.edge")


class FogRefused(BranchguardError):
    """The fog refused the handshake; the reason names the difference."""

    def __init__(self, code: int, reason: str):
        super().__init__(f"fog refused the connection: {reason}")
        self.code, self.reason = code, reason

    @property
    def transient(self) -> bool:
        """Server busy: trying again later may succeed; every other refusal is a mismatch."""
        return self.code == Code.BUSY


_EDGE = EdgeOptions()


@dataclass
class EdgeConfig:
    host: str = "127.0.0.1"
    port: int = 5005
    verify: int = _EDGE.verify      # EdgeOptions: the defaults, the meaning, the check
    deadline_ms: float = _EDGE.deadline_ms
    on_alarm: OnAlarm = OnAlarm(_EDGE.on_alarm)
    recovery_frames: int = _EDGE.recovery_frames
    key: bytes | None = None        # pre-shared key: authenticated mode
    backend: str | None = None      # None: engine.fastest_cpu_backend() when the runtime
                                    # starts (the CLI passes the measured choice); building
                                    # a config does no work
    name: str = "edge"
    backoff_s: tuple[float, float] = (0.1, 2.0)  # reconnect backoff: first, max
    max_payload: int = DEFAULT_MAX_PAYLOAD
    threads: int = 1                # compute threads of the engine
    transport: str = "tcp"          # tcp, or cpx: messages in CPX packets (protocol/cpx.py)

    @property
    def options(self) -> EdgeOptions:
        return EdgeOptions(self.verify, getattr(self.on_alarm, "value", self.on_alarm),
                           self.deadline_ms, self.recovery_frames)

    def check(self, model: IntegerModel) -> None:
        """Every option a user can get wrong, checked before any work starts."""
        model.check_split()
        self.on_alarm = self.options.check(model.num_branches, model.fallback is not None)
        if self.transport not in ("tcp", "cpx"):
            raise BranchguardError(f"--transport must be tcp or cpx, got {self.transport!r}")
        need = max(int(np.prod(model.trunk.out_shape)),
                   4 + model.num_branches * int(np.prod(model.branches[0].out_shape)))
        if need > self.max_payload:
            raise BranchguardError(f"--max-payload {self.max_payload} is below this model's "
                                   f"{need}-byte messages")


@dataclass
class FrameRecord:
    seq: int                        # edge frame number, from 1
    t: float                        # seconds since the run started
    state: str
    source: str                     # fog, fallback, hover or watch
    verified: list[int] = field(default_factory=list)  # the branches recomputed and compared
    match: bool | None = None
    link: bool = False              # a BRANCHES reply arrived before the deadline
    pose: list[float] | None = None
    truth: list[float] | None = None
    ms: dict = field(default_factory=dict)  # trunk, tx, verify, wait, fog, head, fallback, e2e
    error: str = ""                 # why there was no usable reply, when there was none
    subject: bool | None = None     # the model saw the subject (None: hover, nothing ran);
                                    # False: no pose, the drone's filter predicts


@dataclass
class LinkStats:
    """What happened to the link over a run (the report's counters)."""

    timely: int = 0                 # BRANCHES before the deadline
    declined: int = 0               # DECLINE: the fog was too busy for the frame
    waited: int = 0                 # frames not sent because a DECLINE said to wait
    late: int = 0                   # no reply before the deadline
    reconnects: int = 0             # successful handshakes after the first
    refusals: Counter = field(default_factory=Counter)   # reason -> count
    auth_failures: int = 0
    errors: Counter = field(default_factory=Counter)     # why frames had no fog reply


class EdgeRuntime:
    def __init__(self, model: IntegerModel, cfg: EdgeConfig, on_problem=None, clock=None):
        """``clock``: seconds for the reconnect backoff and a DECLINE's wait (default the
        wall clock, time.perf_counter); a simulation whose time is not the host's passes its
        own, so that a slow or fast host does not change when the edge tries again. Reply
        deadlines stay on the wall clock: they wait on real sockets."""
        cfg.check(model)
        self._clock = clock or time.perf_counter
        self.model, self.cfg = model, cfg
        self.engine = Engine(model, cfg.backend or fastest_cpu_backend(), threads=cfg.threads)
        self.engine.warm_up()
        self.monitor = TrustMonitor(cfg.recovery_frames)
        self.trunk_shape = tuple(model.trunk.out_shape)
        self.branch_shape = tuple(model.branches[0].out_shape)
        self.branch_bytes = int(np.prod(self.branch_shape))
        self.sock: socket.socket | None = None
        self.conn: Connection | None = None
        self.frames = 0
        self.stats = LinkStats()
        self._announced: set[str] = set()
        self._on_problem = on_problem or (lambda msg: log.warning("%s", msg))
        self._handshakes = 0
        self._backoff = cfg.backoff_s[0]
        self._next_attempt = 0.0
        self._quiet_until = 0.0      # a DECLINE's retry hint: send nothing before this
        self._t0 = time.perf_counter()

    @property
    def reconnects(self) -> int:
        return self.stats.reconnects

    def _announce(self, key: str, msg: str) -> None:
        """Say a problem once (per distinct key), loudly: a drone log is read afterwards."""
        if key not in self._announced:
            self._announced.add(key)
            self._on_problem(msg)

    # ---- connection --------------------------------------------------------------------

    def connect(self, timeout: float = 2.0) -> None:
        """Connect and handshake; raises FogRefused or OSError."""
        self.close()
        sock = socket.create_connection((self.cfg.host, self.cfg.port), timeout=timeout)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        if self.cfg.transport == "cpx":
            sock = CpxSocket(sock)
        conn = Connection(Role.EDGE, self.cfg.max_payload, key=self.cfg.key)
        hello = Hello(bytes.fromhex(self.model.fingerprint), self.model.num_branches,
                      self.trunk_shape, self.branch_shape, int(self.cfg.key is not None),
                      secrets.token_bytes(16), self.cfg.name)
        try:
            sock.sendall(conn.send(hello))
            ev = self._read_event(sock, conn, time.perf_counter() + timeout)
        except OSError:
            sock.close()
            raise
        if isinstance(ev, Refuse):
            sock.close()
            raise FogRefused(ev.code, ev.reason)
        if not isinstance(ev, Accept):
            sock.close()
            raise OSError(f"handshake failed: {_describe(ev)}")
        self.sock, self.conn = sock, conn
        self._handshakes += 1
        if self._handshakes > 1:
            self.stats.reconnects += 1

    def close(self) -> None:
        if self.sock is not None:
            with contextlib.suppress(OSError):
                if self.conn is not None and self.conn.state is State.READY:
                    self.sock.sendall(self.conn.send(Close()))
            self.sock.close()
        self.sock = self.conn = None

    def _schedule_retry(self) -> None:
        """Wait before the next connection attempt: the backoff with jitter (so edges that
        lost the same fog do not come back in step), then double it. Only a timely reply
        resets it, not a handshake: a fog that accepts but cannot answer is not usable."""
        self._next_attempt = self._clock() + self._backoff * _rng.uniform(0.5, 1.0)
        self._backoff = min(self._backoff * 2, self.cfg.backoff_s[1])

    def _drop(self) -> None:
        if self.sock is not None:
            self.sock.close()
        self.sock = self.conn = None
        self._schedule_retry()

    def _maybe_reconnect(self) -> None:
        if self.sock is not None or self._clock() < self._next_attempt:
            return
        try:
            self.connect(timeout=min(0.5, self.cfg.deadline_ms / 1000))
        except FogRefused as exc:
            self.stats.refusals[exc.reason] += 1
            self._announce(f"refused:{exc.reason}",
                           f"the fog at {self.cfg.host}:{self.cfg.port} refused this edge: "
                           f"{exc.reason}; flying on the {self.cfg.on_alarm.value} and "
                           f"retrying")
            self._schedule_retry()
        except OSError:
            self._schedule_retry()

    @staticmethod
    def _read_event(sock: socket.socket, conn: Connection, deadline: float):
        while True:
            ev = conn.next_event()
            if ev is not NEED_DATA:
                return ev
            left = deadline - time.perf_counter()
            if left <= 0:
                return None
            sock.settimeout(left)
            try:
                data = sock.recv(1 << 16)
            except TimeoutError:
                return None
            conn.receive_data(data)

    # ---- one frame ---------------------------------------------------------------------

    def step(self, image: np.ndarray, truth: np.ndarray | None = None) -> FrameRecord:
        self.frames += 1
        ms: dict[str, float] = {}
        t_start = time.perf_counter()
        t = self.engine.trunk(image[None])
        ms["trunk"] = _ms(t_start)
        self._maybe_reconnect()
        link, match, verified, fog_branches, error = False, None, [], None, "no connection"
        if self.sock is not None and self._clock() < self._quiet_until:
            # the fog said when it could serve this edge again: do not ask before then
            self.stats.waited += 1
            error = "declined: waiting as the busy fog asked"
        elif self.sock is not None:
            try:
                link, match, verified, fog_branches, error, keep = self._exchange(t, ms)
            except OSError as exc:
                link, error, keep = False, f"socket: {exc}", False
            if not keep:
                self._drop()
        if not link:
            self.stats.errors[error.split(":")[0]] += 1
        state = self.monitor.update(link, match)
        pose, source, subject = None, self.cfg.on_alarm.value, None
        t_out = time.perf_counter()
        if state is TrustState.TRUSTED:
            b = fog_branches.reshape(1, -1, *self.branch_shape[1:])
            (pose, subject), source = self.model.read(self.engine.head(b)[0]), "fog"
            ms["head"] = _ms(t_out)
        elif self.cfg.on_alarm is not OnAlarm.HOVER:   # fallback or watch: Frontnet's pose
            pose, subject = self.model.read(self.engine.fallback(image[None])[0], fallback=True)
            ms["fallback"] = _ms(t_out)
        ms["e2e"] = _ms(t_start)
        return FrameRecord(self.frames, time.perf_counter() - self._t0, state.value, source,
                           verified, match, link,
                           None if pose is None else [float(v) for v in pose],
                           None if truth is None else [float(v) for v in truth], ms,
                           "" if link else error, subject)

    def _exchange(self, t: np.ndarray, ms: dict):
        """(link, match, verified branches, fog branches, error, keep the session)."""
        conn, sock = self.conn, self.sock
        t_send = time.perf_counter()
        deadline = t_send + self.cfg.deadline_ms / 1000
        wire = conn.send(Trunk(conn.next_trunk_seq, t.tobytes()))
        ms["serialize"] = _ms(t_send)
        sock.settimeout(max(1e-3, deadline - time.perf_counter()))
        sock.sendall(wire)
        ms["tx"] = _ms(t_send)
        t_verify = time.perf_counter()
        verified = sorted(_rng.sample(range(self.model.num_branches), self.cfg.verify))
        # (verify = 0 checks nothing: the fog is trusted blindly)
        expected = {i: self.engine.branch(t, i).tobytes() for i in verified}
        ms["verify"] = _ms(t_verify)
        t_wait = time.perf_counter()
        ev = self._read_event(sock, conn, deadline)
        ms["wait"] = _ms(t_wait)
        if isinstance(ev, Decline):
            self.stats.declined += 1
            self._quiet_until = self._clock() + min(ev.retry_after_ms, 2000) / 1000
            why = "server busy" if ev.code == Code.BUSY else f"code {ev.code}"
            return False, None, verified, None, f"declined: the fog declined the frame ({why})", \
                True
        if not isinstance(ev, Branches):
            self._classify_failure(ev)
            if isinstance(ev, ProtocolViolation):
                with contextlib.suppress(OSError):
                    sock.sendall(conn.send(Error(ev.code, ev.reason)))
            return False, None, verified, None, _describe(ev), False
        self.stats.timely += 1
        self._backoff = self.cfg.backoff_s[0]
        ms["fog"] = ev.fog_us / 1000
        n = self.branch_bytes
        # None when nothing was verified (verify = 0): an unverified reply is no evidence
        match = all(ev.data[i * n:(i + 1) * n] == expected[i] for i in verified) if verified \
            else None
        branches = np.frombuffer(ev.data, np.int8).reshape(self.model.num_branches,
                                                           *self.branch_shape)
        return True, match, verified, branches, "", True

    def _classify_failure(self, ev) -> None:
        if ev is None:
            self.stats.late += 1
        auth_code = getattr(ev, "code", None) == Code.AUTH_FAILED
        if isinstance(ev, Error) and auth_code:
            self.stats.auth_failures += 1
            self._announce("auth", "authentication fails: the fog cannot open this edge's "
                                   "sealed messages (do edge and fog use the same --key-file?)")
        elif isinstance(ev, ProtocolViolation) and auth_code:
            self.stats.auth_failures += 1
            self._announce("auth", "authentication fails: the fog's replies do not open with "
                                   "this edge's key (do edge and fog use the same --key-file?)")


def _ms(t0: float) -> float:
    return 1000 * (time.perf_counter() - t0)


def _describe(ev) -> str:
    if ev is None:
        return "late: no reply before the deadline"
    if isinstance(ev, ProtocolViolation):
        return f"protocol: {ev.reason}"
    if isinstance(ev, Error):
        return f"fog error: {ev.reason}"
    if isinstance(ev, Close):
        return "closed: the fog closed the session"
    if isinstance(ev, ConnectionClosed):
        return "closed: the fog closed the connection"
    return f"unexpected: {type(ev).__name__}"
