"""The edge runtime: trunk -> send T -> verify K random branches while waiting -> head or fallback.

Blocking sockets with deadlines: the reply is read only after the verification branches are
computed, so the link and the edge's own computation overlap as in the paper's latency model.
The verified branches are chosen with ``secrets``, so a fog or a man in the middle cannot
predict them.
"""

from __future__ import annotations

import contextlib
import secrets
import socket
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from branchguard.engine import Engine, IntegerModel
from branchguard.errors import BranchguardError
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
from branchguard.runtime.trust import TrustMonitor, TrustState

ON_ALARM = ("fallback", "hover")
_rng = secrets.SystemRandom()


class FogRefused(BranchguardError):
    """The fog refused the handshake; the reason names the difference."""


@dataclass
class EdgeConfig:
    host: str = "127.0.0.1"
    port: int = 5005
    verify: int = 1                 # K branches recomputed per frame (0: no verification,
                                    # trusting the fog blindly: for experiments only)
    deadline_ms: float = 250.0      # reply later than this after sending T = link loss
    on_alarm: str = "fallback"      # fallback (onboard Frontnet) or hover
    recovery_frames: int = 30       # consecutive verified frames before trust returns
    key: bytes | None = None        # pre-shared key: authenticated mode
    backend: str = "fast"
    name: str = "edge"
    backoff_s: tuple[float, float] = (0.1, 2.0)  # reconnect backoff: first, max


@dataclass
class FrameRecord:
    seq: int                        # edge frame number, from 1
    t: float                        # seconds since the run started
    state: str
    source: str                     # fog, fallback or hover
    branches_checked: list[int] = field(default_factory=list)
    match: bool | None = None
    link: bool = False
    pose: list[float] | None = None
    truth: list[float] | None = None
    ms: dict = field(default_factory=dict)  # trunk, tx, verify, wait, fog, head, fallback, e2e
    error: str = ""                 # why the link was lost, when it was


class EdgeRuntime:
    def __init__(self, model: IntegerModel, cfg: EdgeConfig):
        if not 0 <= cfg.verify <= model.num_branches:
            raise BranchguardError(f"--verify must be in 1..{model.num_branches} (0 disables "
                                   f"verification), got {cfg.verify}")
        if cfg.on_alarm not in ON_ALARM:
            raise BranchguardError(f"--on-alarm must be fallback or hover, got {cfg.on_alarm!r}")
        if cfg.on_alarm == "fallback" and model.fallback is None:
            raise BranchguardError("--on-alarm fallback needs a model file with a fallback")
        if cfg.deadline_ms <= 0:
            raise BranchguardError(f"--deadline-ms must be positive, got {cfg.deadline_ms}")
        self.model, self.cfg = model, cfg
        self.engine = Engine(model, cfg.backend)
        self.engine.warm_up()
        self.monitor = TrustMonitor(cfg.recovery_frames)
        self.trunk_shape = tuple(model.trunk.out_shape)
        self.branch_shape = tuple(model.branches[0].out_shape)
        self.branch_bytes = int(np.prod(self.branch_shape))
        self.sock: socket.socket | None = None
        self.conn: Connection | None = None
        self.frames = 0
        self.reconnects = 0
        self._backoff = cfg.backoff_s[0]
        self._next_attempt = 0.0
        self._t0 = time.perf_counter()

    # ---- connection --------------------------------------------------------------------

    def connect(self, timeout: float = 2.0) -> None:
        """Connect and handshake; raises FogRefused or OSError."""
        self.close()
        sock = socket.create_connection((self.cfg.host, self.cfg.port), timeout=timeout)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        conn = Connection(Role.EDGE, key=self.cfg.key)
        hello = Hello(bytes.fromhex(self.model.fingerprint), self.model.num_branches,
                      self.trunk_shape, self.branch_shape, self.cfg.key is not None,
                      secrets.token_bytes(16), self.cfg.name)
        sock.sendall(conn.send(hello))
        ev = self._read_event(sock, conn, time.perf_counter() + timeout)
        if isinstance(ev, Refuse):
            sock.close()
            raise FogRefused(f"fog refused the connection: {ev.reason}")
        if not isinstance(ev, Accept):
            sock.close()
            raise OSError(f"handshake failed: {_describe(ev)}")
        self.sock, self.conn = sock, conn
        self._backoff = self.cfg.backoff_s[0]

    def close(self) -> None:
        if self.sock is not None:
            with contextlib.suppress(OSError):
                if self.conn is not None:
                    self.sock.sendall(self.conn.send(Close()))
            self.sock.close()
        self.sock = self.conn = None

    def _drop(self) -> None:
        if self.sock is not None:
            self.sock.close()
        self.sock = self.conn = None
        self._next_attempt = time.perf_counter() + self._backoff

    def _maybe_reconnect(self) -> None:
        now = time.perf_counter()
        if self.sock is not None or now < self._next_attempt:
            return
        try:
            self.connect(timeout=min(0.5, self.cfg.deadline_ms / 1000))
            self.reconnects += 1
        except OSError:
            self._backoff = min(self._backoff * 2, self.cfg.backoff_s[1])
            self._next_attempt = time.perf_counter() + self._backoff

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
        link, match, checked, fog_branches, error = False, None, [], None, "no connection"
        if self.sock is not None:
            try:
                link, match, checked, fog_branches, error = self._exchange(t, ms)
            except OSError as exc:
                link, error = False, f"socket: {exc}"
            if not link:
                self._drop()
        state = self.monitor.update(link, match)
        pose, source = None, self.cfg.on_alarm
        t_out = time.perf_counter()
        if state is TrustState.TRUSTED:
            b = fog_branches.reshape(1, -1, *self.branch_shape[1:])
            pose, source = self.model.pose(self.engine.head(b))[0], "fog"
            ms["head"] = _ms(t_out)
        elif self.cfg.on_alarm == "fallback":
            pose = self.model.fallback_pose(self.engine.fallback(image[None]))[0]
            ms["fallback"] = _ms(t_out)
        ms["e2e"] = _ms(t_start)
        return FrameRecord(self.frames, time.perf_counter() - self._t0, state.value, source,
                           checked, match, link,
                           None if pose is None else [float(v) for v in pose],
                           None if truth is None else [float(v) for v in truth], ms,
                           "" if link else error)

    def _exchange(self, t: np.ndarray, ms: dict):
        conn, sock = self.conn, self.sock
        t_send = time.perf_counter()
        deadline = t_send + self.cfg.deadline_ms / 1000
        wire = conn.send(Trunk(conn.next_trunk_seq, t.tobytes()))
        ms["serialize"] = _ms(t_send)
        sock.settimeout(max(1e-3, deadline - time.perf_counter()))
        sock.sendall(wire)
        ms["tx"] = _ms(t_send)
        t_verify = time.perf_counter()
        checked = sorted(_rng.sample(range(self.model.num_branches), self.cfg.verify))
        # (verify = 0 checks nothing: the fog is trusted blindly)
        expected = {i: self.engine.branch(t, i).tobytes() for i in checked}
        ms["verify"] = _ms(t_verify)
        t_wait = time.perf_counter()
        ev = self._read_event(sock, conn, deadline)
        ms["wait"] = _ms(t_wait)
        if not isinstance(ev, Branches):
            if isinstance(ev, ProtocolViolation):
                with contextlib.suppress(OSError):
                    sock.sendall(conn.send(Error(ev.code, ev.reason)))
            return False, None, checked, None, _describe(ev)
        ms["fog"] = ev.fog_us / 1000
        n = self.branch_bytes
        # None when nothing was checked (verify = 0): an unverified reply is no evidence
        match = all(ev.data[i * n:(i + 1) * n] == expected[i] for i in checked) if checked \
            else None
        branches = np.frombuffer(ev.data, np.int8).reshape(self.model.num_branches,
                                                           *self.branch_shape)
        return True, match, checked, branches, ""


def _ms(t0: float) -> float:
    return 1000 * (time.perf_counter() - t0)


def _describe(ev) -> str:
    if ev is None:
        return "no reply before the deadline"
    if isinstance(ev, ProtocolViolation):
        return f"protocol: {ev.reason}"
    if isinstance(ev, Error):
        return f"fog error: {ev.reason}"
    if isinstance(ev, ConnectionClosed):
        return "the fog closed the connection"
    return f"unexpected {type(ev).__name__}"


def record_dict(r: FrameRecord) -> dict:
    return asdict(r)
