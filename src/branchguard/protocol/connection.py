"""Sans-IO protocol state machine: ``receive_data`` bytes in, ``next_event`` events out,
``send`` events to bytes. No sockets, no asyncio, no threads (docs/protocol.md).

Peer misbehaviour never raises: it becomes a ``ProtocolViolation`` event and the connection
is dead. Misuse by the local caller (sending out of turn) raises ``LocalProtocolError``.
"""

from __future__ import annotations

import enum
import struct
from collections import deque
from math import prod

from branchguard.protocol import crypto
from branchguard.protocol.events import (
    AUTH_FAILED,
    FINGERPRINT_MISMATCH,
    MALFORMED,
    NEED_DATA,
    SEQUENCE_ERROR,
    UNSUPPORTED_VERSION,
    Accept,
    Branches,
    Close,
    ConnectionClosed,
    Error,
    Hello,
    ProtocolViolation,
    Refuse,
    Trunk,
)

MAGIC = b"BG"
VERSION = 1
HEADER = struct.Struct("<2sBBB3sII")  # magic, version, type, flags, reserved, seq, length
HEADER_BYTES = HEADER.size
DEFAULT_MAX_PAYLOAD = 1 << 20
MAX_DIM = 4096
MAX_NAME = 64
MAX_REASON = 1024
SEALED = 0x01

HELLO, ACCEPT, REFUSE, TRUNK, BRANCHES, ERROR, CLOSE = 1, 2, 3, 4, 5, 6, 7
TYPE_NAMES = {HELLO: "HELLO", ACCEPT: "ACCEPT", REFUSE: "REFUSE", TRUNK: "TRUNK",
              BRANCHES: "BRANCHES", ERROR: "ERROR", CLOSE: "CLOSE"}
_HELLO_FIXED = struct.Struct("<32sH3H3HB16sB")
_ACCEPT = struct.Struct("<32sH16s")
_CODE_REASON = struct.Struct("<HH")


class Role(enum.Enum):
    EDGE = "edge"
    FOG = "fog"


class State(enum.Enum):
    START = "START"
    AWAIT_ACCEPT = "AWAIT_ACCEPT"
    HELLO_RECEIVED = "HELLO_RECEIVED"
    READY = "READY"
    CLOSED = "CLOSED"
    ERROR = "ERROR"


class LocalProtocolError(RuntimeError):
    """The local program tried to send something the protocol does not allow now."""


class Connection:
    """One side of one TCP connection. ``key`` (32 bytes) enables authenticated mode."""

    def __init__(self, role: Role, max_payload: int = DEFAULT_MAX_PAYLOAD,
                 key: bytes | None = None):
        if key is not None and len(key) != crypto.KEY_BYTES:
            raise ValueError("authentication key must be 32 bytes")
        self.role, self.max_payload, self.key = role, max_payload, key
        self.state = State.START
        self._buf = bytearray()
        self._eof = False
        self._violation: ProtocolViolation | None = None
        self._sealer: crypto.Sealer | None = None
        self._hello_payload = b""
        self.hello: Hello | None = None
        self.trunk_bytes = self.branches_bytes = 0
        self.next_trunk_seq = 1           # edge: seq of the next TRUNK it sends
        self._last_trunk_seq = 0          # fog: last TRUNK seq received
        self.unanswered: deque[int] = deque()  # TRUNK seqs without a BRANCHES yet
        self._out_dir = crypto.EDGE_TO_FOG if role is Role.EDGE else crypto.FOG_TO_EDGE
        self._in_dir = 1 - self._out_dir

    # ---- receiving ---------------------------------------------------------------------

    @property
    def authenticated(self) -> bool:
        return self._sealer is not None

    def receive_data(self, data: bytes) -> None:
        """Feed bytes from the peer; b"" means end of stream."""
        if not data:
            self._eof = True
            return
        if self._violation is not None:
            return
        self._buf += data
        # Events are drained after every receive, so more than one message plus one read
        # means the caller is not reading events: refuse to grow without bound.
        if len(self._buf) > 2 * (HEADER_BYTES + self.max_payload + crypto.TAG_BYTES) + (1 << 16):
            self._fail(MALFORMED, "receive buffer limit exceeded")

    def next_event(self):
        """The next event, or NEED_DATA. Call until NEED_DATA after every receive_data."""
        if self._violation is not None:
            return self._violation
        if len(self._buf) < HEADER_BYTES:
            if self._eof:
                if self._buf:
                    return self._fail(MALFORMED, f"truncated message: stream ended after "
                                                 f"{len(self._buf)} header bytes")
                if self.state is not State.CLOSED:
                    self.state = State.CLOSED
                return ConnectionClosed()
            return NEED_DATA
        if self.state is State.CLOSED:
            return self._fail(MALFORMED, "data after the connection was closed")
        magic, version, mtype, flags, reserved, seq, length = HEADER.unpack_from(self._buf)
        problem = self._check_header(magic, version, mtype, flags, reserved, length)
        if problem:
            return self._fail(*problem)
        if len(self._buf) < HEADER_BYTES + length:
            if self._eof:
                return self._fail(MALFORMED, f"truncated message: {TYPE_NAMES[mtype]} announces "
                                             f"{length} payload bytes, stream ended after "
                                             f"{len(self._buf) - HEADER_BYTES}")
            return NEED_DATA
        header = bytes(self._buf[:HEADER_BYTES])
        payload = bytes(self._buf[HEADER_BYTES:HEADER_BYTES + length])
        del self._buf[:HEADER_BYTES + length]
        if flags & SEALED:
            if self._sealer is None:
                return self._fail(AUTH_FAILED, "sealed message but no authenticated session")
            opened = self._sealer.open(self._in_dir, seq, payload, header)
            if opened is None:
                return self._fail(AUTH_FAILED, f"authentication failed on {TYPE_NAMES[mtype]} "
                                               f"seq {seq}: wrong key, tampered, replayed or "
                                               f"reordered message")
            payload = opened
        elif self._sealer is not None and mtype not in (ERROR, CLOSE):
            return self._fail(AUTH_FAILED, f"unsealed {TYPE_NAMES[mtype]} in authenticated mode")
        return self._dispatch(mtype, seq, payload)

    def _check_header(self, magic, version, mtype, flags, reserved, length):
        if magic != MAGIC:
            return MALFORMED, f"bad magic {magic!r} (not a branchguard peer?)"
        if version != VERSION:
            return UNSUPPORTED_VERSION, f"protocol version {version} is not supported (this " \
                                        f"side speaks version {VERSION})"
        if mtype not in TYPE_NAMES:
            return MALFORMED, f"unknown message type {mtype}"
        if flags & ~SEALED or reserved != b"\0\0\0":
            return MALFORMED, "reserved header bits are not zero"
        limit = self.max_payload + (crypto.TAG_BYTES if flags & SEALED else 0)
        if length > limit:
            return MALFORMED, f"{TYPE_NAMES[mtype]} payload of {length} bytes exceeds the " \
                              f"{self.max_payload}-byte limit"
        return None

    def _fail(self, code: int, reason: str) -> ProtocolViolation:
        self._violation = ProtocolViolation(code, reason)
        self.state = State.ERROR
        self._buf.clear()
        return self._violation

    def _dispatch(self, mtype: int, seq: int, payload: bytes):
        name = TYPE_NAMES[mtype]
        if mtype in (ERROR, REFUSE):
            ev = self._parse_code_reason(payload, name)
            if isinstance(ev, ProtocolViolation):
                return ev
            if mtype == REFUSE and not (self.role is Role.EDGE and
                                        self.state is State.AWAIT_ACCEPT):
                return self._fail(MALFORMED, f"unexpected REFUSE in state {self.state.value}")
            self.state = State.CLOSED
            return Refuse(*ev) if mtype == REFUSE else Error(*ev)
        if mtype == CLOSE:
            if len(payload) != 2:
                return self._fail(MALFORMED, f"CLOSE payload must be 2 bytes, got {len(payload)}")
            self.state = State.CLOSED
            return Close(int.from_bytes(payload, "little"))
        if self.role is Role.FOG and self.state is State.START and mtype == HELLO:
            return self._parse_hello(seq, payload)
        if self.role is Role.EDGE and self.state is State.AWAIT_ACCEPT and mtype == ACCEPT:
            return self._parse_accept(seq, payload)
        if self.role is Role.FOG and self.state is State.READY and mtype == TRUNK:
            if seq != self._last_trunk_seq + 1:
                return self._fail(SEQUENCE_ERROR, f"TRUNK seq {seq}, expected "
                                                  f"{self._last_trunk_seq + 1}")
            if len(payload) != self.trunk_bytes:
                return self._fail(MALFORMED, f"TRUNK payload is {len(payload)} bytes, the agreed "
                                             f"trunk tensor has {self.trunk_bytes}")
            self._last_trunk_seq = seq
            self.unanswered.append(seq)
            return Trunk(seq, payload)
        if self.role is Role.EDGE and self.state is State.READY and mtype == BRANCHES:
            if not self.unanswered or seq != self.unanswered[0]:
                expected = self.unanswered[0] if self.unanswered else "none outstanding"
                return self._fail(SEQUENCE_ERROR, f"BRANCHES seq {seq}, expected {expected}")
            if len(payload) != 4 + self.branches_bytes:
                return self._fail(MALFORMED, f"BRANCHES payload is {len(payload)} bytes, "
                                             f"expected {4 + self.branches_bytes}")
            self.unanswered.popleft()
            return Branches(seq, payload[4:], int.from_bytes(payload[:4], "little"))
        return self._fail(MALFORMED, f"unexpected {name} from the {self._peer} in state "
                                     f"{self.state.value}")

    @property
    def _peer(self) -> str:
        return "fog" if self.role is Role.EDGE else "edge"

    def _parse_code_reason(self, payload: bytes, name: str):
        if len(payload) < _CODE_REASON.size:
            return self._fail(MALFORMED, f"{name} payload too short")
        code, n = _CODE_REASON.unpack_from(payload)
        if n > MAX_REASON or len(payload) != _CODE_REASON.size + n:
            return self._fail(MALFORMED, f"{name} reason length {n} does not match the payload")
        try:
            reason = payload[_CODE_REASON.size:].decode()
        except UnicodeDecodeError:
            return self._fail(MALFORMED, f"{name} reason is not UTF-8")
        return code, reason

    def _parse_hello(self, seq: int, payload: bytes):
        fixed = _HELLO_FIXED.size
        if seq != 0:
            return self._fail(SEQUENCE_ERROR, f"HELLO seq must be 0, got {seq}")
        if len(payload) < fixed:
            return self._fail(MALFORMED, f"HELLO payload of {len(payload)} bytes is too short")
        fp, n, tc, th, tw, bc, bh, bw, auth, nonce, name_len = _HELLO_FIXED.unpack_from(payload)
        if len(payload) != fixed + name_len or name_len > MAX_NAME:
            return self._fail(MALFORMED, "HELLO name length does not match the payload")
        try:
            name = payload[fixed:].decode()
        except UnicodeDecodeError:
            return self._fail(MALFORMED, "HELLO name is not UTF-8")
        shapes = ((tc, th, tw), (bc, bh, bw))
        if not 1 <= n <= MAX_DIM or any(not 1 <= d <= MAX_DIM for s in shapes for d in s):
            return self._fail(MALFORMED, "HELLO branch count or shape out of range 1..4096")
        if auth not in (0, 1):
            return self._fail(MALFORMED, f"HELLO auth must be 0 or 1, got {auth}")
        if prod(shapes[0]) > self.max_payload or 4 + n * prod(shapes[1]) > self.max_payload:
            return self._fail(MALFORMED, "HELLO tensors exceed the payload limit")
        self.hello = Hello(fp, n, shapes[0], shapes[1], bool(auth), nonce, name)
        self._hello_payload = payload
        self.trunk_bytes, self.branches_bytes = prod(shapes[0]), n * prod(shapes[1])
        self.state = State.HELLO_RECEIVED
        return self.hello

    def _parse_accept(self, seq: int, payload: bytes):
        if seq != 0:
            return self._fail(SEQUENCE_ERROR, f"ACCEPT seq must be 0, got {seq}")
        if len(payload) != _ACCEPT.size:
            return self._fail(MALFORMED, f"ACCEPT payload must be {_ACCEPT.size} bytes")
        fp, n, nonce = _ACCEPT.unpack(payload)
        assert self.hello is not None
        if fp != self.hello.fingerprint or n != self.hello.branches:
            return self._fail(FINGERPRINT_MISMATCH, "ACCEPT names another model than HELLO")
        if self.hello.auth:
            self._start_session(nonce, payload)
        self.state = State.READY
        return Accept(fp, n, nonce)

    def _start_session(self, fog_nonce: bytes, accept_payload: bytes) -> None:
        assert self.hello is not None and self.key is not None
        key = crypto.session_key(self.key, self.hello.nonce, fog_nonce, self._hello_payload,
                                 accept_payload)
        self._sealer = crypto.Sealer(key)

    # ---- sending -----------------------------------------------------------------------

    def send(self, event) -> bytes:
        """Bytes to write for ``event``; updates the state machine."""
        if self.state in (State.CLOSED, State.ERROR) and not isinstance(event, (Error, Close)):
            raise LocalProtocolError(f"cannot send {type(event).__name__}: connection is "
                                     f"{self.state.value}")
        if isinstance(event, Hello):
            return self._send_hello(event)
        if isinstance(event, Accept):
            self._expect(Role.FOG, State.HELLO_RECEIVED, "ACCEPT")
            payload = _ACCEPT.pack(event.fingerprint, event.branches, event.nonce)
            data = self._frame(ACCEPT, 0, payload)
            if self.hello.auth:
                if self.key is None:
                    raise LocalProtocolError("authenticated HELLO accepted without a key")
                self._start_session(event.nonce, payload)
            self.state = State.READY
            return data
        if isinstance(event, Refuse):
            self._expect(Role.FOG, State.HELLO_RECEIVED, "REFUSE")
            self.state = State.CLOSED
            return self._frame(REFUSE, 0, _code_reason(event.code, event.reason))
        if isinstance(event, Trunk):
            self._expect(Role.EDGE, State.READY, "TRUNK")
            if event.seq != self.next_trunk_seq:
                raise LocalProtocolError(f"TRUNK seq must be {self.next_trunk_seq}")
            if len(event.data) != self.trunk_bytes:
                raise LocalProtocolError(f"TRUNK must carry {self.trunk_bytes} bytes")
            self.next_trunk_seq += 1
            self.unanswered.append(event.seq)
            return self._frame(TRUNK, event.seq, event.data)
        if isinstance(event, Branches):
            self._expect(Role.FOG, State.READY, "BRANCHES")
            if not self.unanswered or event.seq != self.unanswered[0]:
                raise LocalProtocolError("BRANCHES must answer the oldest unanswered TRUNK")
            if len(event.data) != self.branches_bytes:
                raise LocalProtocolError(f"BRANCHES must carry {self.branches_bytes} bytes")
            self.unanswered.popleft()
            payload = min(event.fog_us, 2**32 - 1).to_bytes(4, "little") + event.data
            return self._frame(BRANCHES, event.seq, payload)
        if isinstance(event, (Error, Close)):
            seq = self.next_trunk_seq if self.role is Role.EDGE else self._last_trunk_seq + 1
            self.state = State.CLOSED
            if isinstance(event, Close):
                return self._frame(CLOSE, seq, event.code.to_bytes(2, "little"))
            # An authentication failure is reported unsealed so the peer can read why.
            return self._frame(ERROR, seq, _code_reason(event.code, event.reason),
                               seal=event.code != AUTH_FAILED)
        raise LocalProtocolError(f"cannot send {type(event).__name__}")

    def _send_hello(self, h: Hello) -> bytes:
        self._expect(Role.EDGE, State.START, "HELLO")
        if h.auth and self.key is None:
            raise LocalProtocolError("authenticated HELLO needs a key")
        name = h.name.encode()[:MAX_NAME]
        payload = _HELLO_FIXED.pack(h.fingerprint, h.branches, *h.trunk_shape, *h.branch_shape,
                                    int(h.auth), h.nonce, len(name)) + name
        self.hello, self._hello_payload = h, payload
        self.trunk_bytes, self.branches_bytes = prod(h.trunk_shape), h.branches * prod(
            h.branch_shape)
        self.state = State.AWAIT_ACCEPT
        return self._frame(HELLO, 0, payload)

    def _expect(self, role: Role, state: State, what: str) -> None:
        if self.role is not role or self.state is not state:
            raise LocalProtocolError(f"{self.role.value} cannot send {what} in state "
                                     f"{self.state.value}")

    def _frame(self, mtype: int, seq: int, payload: bytes, seal: bool = True) -> bytes:
        if self._sealer is not None and seal:
            header = HEADER.pack(MAGIC, VERSION, mtype, SEALED, b"\0\0\0", seq,
                                 len(payload) + crypto.TAG_BYTES)
            return header + self._sealer.seal(self._out_dir, seq, payload, header)
        return HEADER.pack(MAGIC, VERSION, mtype, 0, b"\0\0\0", seq, len(payload)) + payload


def _code_reason(code: int, reason: str) -> bytes:
    r = reason.encode()[:MAX_REASON]
    return _CODE_REASON.pack(code, len(r)) + r
