"""Sans-IO protocol state machine: ``receive_data`` bytes in, ``next_event`` events out,
``send`` events to bytes. No sockets, no asyncio, no threads (docs/protocol.md).

Which message may be sent or received in which state is one table, ``TRANSITIONS``, read by
both directions (as h11's ``_state.py``). Peer misbehaviour never raises: it becomes a
``ProtocolViolation`` event and the connection is dead. Misuse by the local caller (sending
out of turn) raises ``LocalProtocolError``.
"""

from __future__ import annotations

import enum
import struct
from collections import deque
from math import prod

from branchguard.protocol import crypto
from branchguard.protocol.events import (
    NEED_DATA,
    Accept,
    Branches,
    Close,
    Code,
    ConnectionClosed,
    Decline,
    Error,
    Hello,
    ProtocolViolation,
    Refuse,
    Trunk,
)
from branchguard.protocol.events import MessageType as T

MAGIC = b"BG"
VERSION = 1
HEADER = struct.Struct("<2sBBB3sII")  # magic, version, type, flags, reserved, seq, length
HEADER_BYTES = HEADER.size
DEFAULT_MAX_PAYLOAD = 1 << 20
MAX_DIM = 4096
MAX_NAME = 64
MAX_REASON = 1024
SEALED = 0x01
_HELLO_FIXED = struct.Struct("<32sH3H3HB16sB")
_ACCEPT = struct.Struct("<32sH16s")
_CODE_REASON = struct.Struct("<HH")
_DECLINE = struct.Struct("<HH")   # code, retry after (ms)
_EVENT_TYPES = {Hello: T.HELLO, Accept: T.ACCEPT, Refuse: T.REFUSE, Trunk: T.TRUNK,
                Branches: T.BRANCHES, Error: T.ERROR, Close: T.CLOSE, Decline: T.DECLINE}


class Role(enum.Enum):
    EDGE = "edge"
    FOG = "fog"


class State(enum.Enum):
    START = "START"
    AWAIT_ACCEPT = "AWAIT_ACCEPT"
    HELLO_RECEIVED = "HELLO_RECEIVED"
    READY = "READY"
    CLOSED = "CLOSED"
    ERROR = "ERROR"          # this side received a protocol violation


class Direction(enum.Enum):
    SEND = "send"
    RECEIVE = "receive"


SEND, RECEIVE = Direction.SEND, Direction.RECEIVE

# (this side's role, direction, message type, state before) -> state after.
# Anything not in the table is illegal: received, it is a protocol violation (ERROR 6);
# sent, it raises LocalProtocolError.
TRANSITIONS: dict[tuple[Role, Direction, T, State], State] = {
    (Role.EDGE, SEND, T.HELLO, State.START): State.AWAIT_ACCEPT,
    (Role.EDGE, RECEIVE, T.ACCEPT, State.AWAIT_ACCEPT): State.READY,
    (Role.EDGE, RECEIVE, T.REFUSE, State.AWAIT_ACCEPT): State.CLOSED,
    (Role.EDGE, SEND, T.TRUNK, State.READY): State.READY,
    (Role.EDGE, RECEIVE, T.BRANCHES, State.READY): State.READY,
    (Role.EDGE, RECEIVE, T.DECLINE, State.READY): State.READY,
    (Role.FOG, RECEIVE, T.HELLO, State.START): State.HELLO_RECEIVED,
    (Role.FOG, SEND, T.ACCEPT, State.HELLO_RECEIVED): State.READY,
    (Role.FOG, SEND, T.REFUSE, State.HELLO_RECEIVED): State.CLOSED,
    (Role.FOG, RECEIVE, T.TRUNK, State.READY): State.READY,
    (Role.FOG, SEND, T.BRANCHES, State.READY): State.READY,
    (Role.FOG, SEND, T.DECLINE, State.READY): State.READY,
}
for _role in Role:
    for _dir in Direction:
        TRANSITIONS[(_role, _dir, T.CLOSE, State.READY)] = State.CLOSED
        for _state in (State.START, State.AWAIT_ACCEPT, State.HELLO_RECEIVED, State.READY):
            TRANSITIONS[(_role, _dir, T.ERROR, _state)] = State.CLOSED
    # after a violation this side may still report it
    TRANSITIONS[(_role, SEND, T.ERROR, State.ERROR)] = State.CLOSED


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
        self._final_sent = False
        self.hello: Hello | None = None
        self.trunk_bytes = self.branches_bytes = 0
        self.next_trunk_seq = 1           # edge: seq of the next TRUNK it sends
        self._last_trunk_seq = 0          # fog: last TRUNK seq received
        self._unanswered: deque[int] = deque()  # TRUNK seqs without a BRANCHES/DECLINE yet
        self._out_dir = crypto.EDGE_TO_FOG if role is Role.EDGE else crypto.FOG_TO_EDGE
        self._in_dir = 1 - self._out_dir

    @property
    def authenticated(self) -> bool:
        return self._sealer is not None

    @property
    def outstanding(self) -> int:
        """TRUNKs sent (edge) or received (fog) that have no BRANCHES or DECLINE yet."""
        return len(self._unanswered)

    @property
    def next_seq(self) -> int:
        """The seq this side's CLOSE or ERROR carries (docs/protocol.md section 4)."""
        return self.next_trunk_seq if self.role is Role.EDGE else self._last_trunk_seq + 1

    def skip(self, seq: int) -> None:
        """Fault injection only: forget TRUNK ``seq`` without answering it, which breaks
        section 4 on purpose (the edge's deadline expires or it sees a sequence error)."""
        if self.role is not Role.FOG or not self._unanswered or self._unanswered[0] != seq:
            raise LocalProtocolError(f"TRUNK {seq} is not the oldest unanswered one")
        self._unanswered.popleft()

    # ---- receiving ---------------------------------------------------------------------

    def receive_data(self, data: bytes) -> None:
        """Feed bytes from the peer; b"" means end of stream."""
        if not data:
            self._eof = True
            return
        if self._violation is not None:
            return
        if self.state is State.CLOSED:  # section 7: nothing more is interpreted, or kept
            return
        self._buf += data
        # Events are drained after every receive, so more than one message plus one read
        # means the caller is not reading events: refuse to grow without bound.
        if len(self._buf) > 2 * (HEADER_BYTES + self.max_payload + crypto.TAG_BYTES) + (1 << 16):
            self._fail(Code.MALFORMED, "receive buffer limit exceeded")

    def next_event(self):
        """The next event, or NEED_DATA. Call until NEED_DATA after every receive_data."""
        if self._violation is not None:
            return self._violation
        if self.state is State.CLOSED:
            # after CLOSE, REFUSE or ERROR (sent or received) a side reads nothing more
            # (sections 1 and 7): what still arrives is discarded, unanswered, until the end
            # of the stream
            self._buf.clear()
            return ConnectionClosed() if self._eof else NEED_DATA
        if len(self._buf) < HEADER_BYTES:
            if self._eof:
                if self._buf:
                    return self._fail(Code.MALFORMED, f"truncated message: stream ended after "
                                                      f"{len(self._buf)} header bytes")
                self.state = State.CLOSED
                return ConnectionClosed()
            return NEED_DATA
        magic, version, mtype, flags, reserved, seq, length = HEADER.unpack_from(self._buf)
        problem = self._check_header(magic, version, mtype, flags, reserved, length)
        if problem:
            return self._fail(*problem)
        mtype = T(mtype)
        if len(self._buf) < HEADER_BYTES + length:
            if self._eof:
                return self._fail(Code.MALFORMED, f"truncated message: {mtype.name} announces "
                                                  f"{length} payload bytes, stream ended after "
                                                  f"{len(self._buf) - HEADER_BYTES}")
            return NEED_DATA
        header = bytes(self._buf[:HEADER_BYTES])
        payload = bytes(self._buf[HEADER_BYTES:HEADER_BYTES + length])
        del self._buf[:HEADER_BYTES + length]
        if flags & SEALED:
            if self._sealer is None:
                return self._fail(Code.AUTH_FAILED, f"sealed {mtype.name} but no authenticated "
                                                     f"session")
            opened = self._sealer.open(self._in_dir, seq, payload, header)
            if opened is None:
                return self._fail(Code.AUTH_FAILED, f"authentication failed on {mtype.name} "
                                                     f"seq {seq}: wrong key, or a tampered or "
                                                     f"forged message")
            payload = opened
        elif self._sealer is not None and mtype not in (T.ERROR, T.CLOSE):
            return self._fail(Code.AUTH_FAILED, f"unsealed {mtype.name} in authenticated mode")
        after = TRANSITIONS.get((self.role, RECEIVE, mtype, self.state))
        if after is None:
            return self._fail(Code.MALFORMED, f"unexpected {mtype.name} from the {self._peer} "
                                              f"in state {self.state.value}")
        ev = _PARSERS[mtype](self, seq, payload)
        if isinstance(ev, ProtocolViolation):
            return ev
        self.state = after
        return ev

    def _check_header(self, magic, version, mtype, flags, reserved, length):
        if magic != MAGIC:
            return Code.MALFORMED, f"bad magic {magic!r} (not a branchguard peer?)"
        if version != VERSION:
            return Code.UNSUPPORTED_VERSION, f"protocol version {version} is not supported " \
                                             f"(this side speaks version {VERSION})"
        if mtype not in T._value2member_map_:
            return Code.MALFORMED, f"unknown message type {mtype}"
        if flags & ~SEALED or reserved != b"\0\0\0":
            return Code.MALFORMED, "reserved header bits are not zero"
        limit = self.max_payload + (crypto.TAG_BYTES if flags & SEALED else 0)
        if length > limit:
            return Code.MALFORMED, f"{T(mtype).name} payload of {length} bytes exceeds the " \
                                   f"{self.max_payload}-byte limit"
        return None

    def _fail(self, code: int, reason: str) -> ProtocolViolation:
        self._violation = ProtocolViolation(Code(code), reason)
        self.state = State.ERROR
        self._buf.clear()
        return self._violation

    @property
    def _peer(self) -> str:
        return "fog" if self.role is Role.EDGE else "edge"

    # ---- parsers: called once the message is legal in this state --------------------------

    def _parse_code_reason(self, seq: int, payload: bytes, cls):
        name = cls.__name__.upper()
        if cls is Refuse and seq != 0:
            return self._fail(Code.SEQUENCE_ERROR, f"REFUSE seq must be 0, got {seq}")
        if len(payload) < _CODE_REASON.size:
            return self._fail(Code.MALFORMED, f"{name} payload too short")
        code, n = _CODE_REASON.unpack_from(payload)
        if n > MAX_REASON or len(payload) != _CODE_REASON.size + n:
            return self._fail(Code.MALFORMED, f"{name} reason length {n} does not match the "
                                              f"payload")
        try:
            reason = payload[_CODE_REASON.size:].decode()
        except UnicodeDecodeError:
            return self._fail(Code.MALFORMED, f"{name} reason is not UTF-8")
        return cls(code, reason)

    def _parse_refuse(self, seq: int, payload: bytes):
        return self._parse_code_reason(seq, payload, Refuse)

    def _parse_error(self, seq: int, payload: bytes):
        return self._parse_code_reason(seq, payload, Error)

    def _parse_close(self, seq: int, payload: bytes):
        if len(payload) != 2:
            return self._fail(Code.MALFORMED, f"CLOSE payload must be 2 bytes, got {len(payload)}")
        return Close(int.from_bytes(payload, "little"))

    def _parse_hello(self, seq: int, payload: bytes):
        fixed = _HELLO_FIXED.size
        if seq != 0:
            return self._fail(Code.SEQUENCE_ERROR, f"HELLO seq must be 0, got {seq}")
        if len(payload) < fixed:
            return self._fail(Code.MALFORMED, f"HELLO payload of {len(payload)} bytes is too "
                                              f"short")
        fp, n, tc, th, tw, bc, bh, bw, auth, nonce, name_len = _HELLO_FIXED.unpack_from(payload)
        if len(payload) != fixed + name_len or name_len > MAX_NAME:
            return self._fail(Code.MALFORMED, "HELLO name length does not match the payload")
        try:
            name = payload[fixed:].decode()
        except UnicodeDecodeError:
            return self._fail(Code.MALFORMED, "HELLO name is not UTF-8")
        # Values out of range make a well-formed HELLO that the fog refuses (handshake.py).
        self.hello = Hello(fp, n, (tc, th, tw), (bc, bh, bw), auth, nonce, name)
        self._hello_payload = payload
        self.trunk_bytes, self.branches_bytes = tc * th * tw, n * bc * bh * bw
        return self.hello

    def _parse_accept(self, seq: int, payload: bytes):
        if seq != 0:
            return self._fail(Code.SEQUENCE_ERROR, f"ACCEPT seq must be 0, got {seq}")
        if len(payload) != _ACCEPT.size:
            return self._fail(Code.MALFORMED, f"ACCEPT payload must be {_ACCEPT.size} bytes")
        fp, n, nonce = _ACCEPT.unpack(payload)
        if fp != self.hello.fingerprint or n != self.hello.branches:
            return self._fail(Code.FINGERPRINT_MISMATCH, "ACCEPT names another model than HELLO")
        if self.hello.auth:
            self._start_session(nonce, payload)
        return Accept(fp, n, nonce)

    def _parse_trunk(self, seq: int, payload: bytes):
        if seq != self._last_trunk_seq + 1:
            return self._fail(Code.SEQUENCE_ERROR, f"TRUNK seq {seq}, expected "
                                                   f"{self._last_trunk_seq + 1}")
        if len(payload) != self.trunk_bytes:
            return self._fail(Code.MALFORMED, f"TRUNK payload is {len(payload)} bytes, the "
                                              f"agreed trunk tensor has {self.trunk_bytes}")
        self._last_trunk_seq = seq
        self._unanswered.append(seq)
        return Trunk(seq, payload)

    def _check_answer(self, name: str, seq: int):
        if not self._unanswered or seq != self._unanswered[0]:
            expected = self._unanswered[0] if self._unanswered else "none outstanding"
            return self._fail(Code.SEQUENCE_ERROR, f"{name} seq {seq}, expected {expected}")
        return None

    def _parse_branches(self, seq: int, payload: bytes):
        if bad := self._check_answer("BRANCHES", seq):
            return bad
        if len(payload) != 4 + self.branches_bytes:
            return self._fail(Code.MALFORMED, f"BRANCHES payload is {len(payload)} bytes, "
                                              f"expected {4 + self.branches_bytes}")
        self._unanswered.popleft()
        return Branches(seq, payload[4:], int.from_bytes(payload[:4], "little"))

    def _parse_decline(self, seq: int, payload: bytes):
        if bad := self._check_answer("DECLINE", seq):
            return bad
        if len(payload) != _DECLINE.size:
            return self._fail(Code.MALFORMED, f"DECLINE payload must be {_DECLINE.size} bytes, "
                                              f"got {len(payload)}")
        self._unanswered.popleft()
        return Decline(seq, *_DECLINE.unpack(payload))

    def _start_session(self, fog_nonce: bytes, accept_payload: bytes) -> None:
        if self.key is None:
            raise LocalProtocolError("authenticated mode needs a key")
        key = crypto.session_key(self.key, self.hello.nonce, fog_nonce, self._hello_payload,
                                 accept_payload)
        self._sealer = crypto.Sealer(key)

    # ---- sending -----------------------------------------------------------------------

    def send(self, event) -> bytes:
        """Bytes to write for ``event``; updates the state machine."""
        mtype = _EVENT_TYPES.get(type(event))
        if mtype is None:
            raise LocalProtocolError(f"cannot send {type(event).__name__}")
        after = None if self._final_sent else TRANSITIONS.get((self.role, SEND, mtype,
                                                               self.state))
        if after is None:
            raise LocalProtocolError(f"{self.role.value} cannot send {mtype.name} in state "
                                     f"{self.state.value}")
        seq, payload = _BUILDERS[mtype](self, event)
        data = self._frame(mtype, seq, payload,
                           seal=not (mtype is T.ERROR and event.code == Code.AUTH_FAILED))
        if mtype is T.ACCEPT and self.hello.auth:
            self._start_session(event.nonce, payload)
        self.state = after
        self._final_sent = mtype in (T.REFUSE, T.ERROR, T.CLOSE)
        return data

    def _build_hello(self, h: Hello):
        if h.auth not in (0, 1):
            raise LocalProtocolError(f"HELLO auth must be 0 or 1, got {h.auth}")
        if h.auth and self.key is None:
            raise LocalProtocolError("authenticated HELLO needs a key")
        name = utf8_prefix(h.name, MAX_NAME)
        payload = _HELLO_FIXED.pack(h.fingerprint, h.branches, *h.trunk_shape, *h.branch_shape,
                                    int(h.auth), h.nonce, len(name)) + name
        self.hello, self._hello_payload = h, payload
        self.trunk_bytes, self.branches_bytes = prod(h.trunk_shape), h.branches * prod(
            h.branch_shape)
        return 0, payload

    def _build_accept(self, a: Accept):
        if self.hello.auth not in (0, 1):
            raise LocalProtocolError("a HELLO with an unknown auth mode must be refused")
        if self.hello.auth and self.key is None:
            raise LocalProtocolError("authenticated HELLO accepted without a key")
        return 0, _ACCEPT.pack(a.fingerprint, a.branches, a.nonce)

    def _build_refuse(self, r: Refuse):
        return 0, _code_reason(r.code, r.reason)

    def _build_trunk(self, t: Trunk):
        if t.seq != self.next_trunk_seq:
            raise LocalProtocolError(f"TRUNK seq must be {self.next_trunk_seq}")
        if len(t.data) != self.trunk_bytes:
            raise LocalProtocolError(f"TRUNK must carry {self.trunk_bytes} bytes")
        self.next_trunk_seq += 1
        self._unanswered.append(t.seq)
        return t.seq, t.data

    def _answer(self, name: str, seq: int) -> None:
        if not self._unanswered or seq != self._unanswered[0]:
            raise LocalProtocolError(f"{name} must answer the oldest unanswered TRUNK")
        self._unanswered.popleft()

    def _build_branches(self, b: Branches):
        if len(b.data) != self.branches_bytes:
            raise LocalProtocolError(f"BRANCHES must carry {self.branches_bytes} bytes")
        self._answer("BRANCHES", b.seq)
        return b.seq, min(b.fog_us, 2**32 - 1).to_bytes(4, "little") + b.data

    def _build_decline(self, d: Decline):
        self._answer("DECLINE", d.seq)
        return d.seq, _DECLINE.pack(int(d.code), min(max(int(d.retry_after_ms), 0), 65535))

    def _build_error(self, e: Error):
        return self.next_seq, _code_reason(e.code, e.reason)

    def _build_close(self, c: Close):
        return self.next_seq, int(c.code).to_bytes(2, "little")

    def _frame(self, mtype: T, seq: int, payload: bytes, seal: bool = True) -> bytes:
        if self._sealer is not None and seal:
            header = HEADER.pack(MAGIC, VERSION, mtype, SEALED, b"\0\0\0", seq,
                                 len(payload) + crypto.TAG_BYTES)
            return header + self._sealer.seal(self._out_dir, seq, payload, header)
        return HEADER.pack(MAGIC, VERSION, mtype, 0, b"\0\0\0", seq, len(payload)) + payload


_PARSERS = {T.HELLO: Connection._parse_hello, T.ACCEPT: Connection._parse_accept,
            T.REFUSE: Connection._parse_refuse, T.TRUNK: Connection._parse_trunk,
            T.BRANCHES: Connection._parse_branches, T.ERROR: Connection._parse_error,
            T.CLOSE: Connection._parse_close, T.DECLINE: Connection._parse_decline}
_BUILDERS = {T.HELLO: Connection._build_hello, T.ACCEPT: Connection._build_accept,
             T.REFUSE: Connection._build_refuse, T.TRUNK: Connection._build_trunk,
             T.BRANCHES: Connection._build_branches, T.ERROR: Connection._build_error,
             T.CLOSE: Connection._build_close, T.DECLINE: Connection._build_decline}


def utf8_prefix(text: str, limit: int) -> bytes:
    """``text`` as UTF-8, cut to at most ``limit`` bytes on a character boundary (a sequence
    cut in two is not UTF-8, which the peer answers with ERROR 6)."""
    b = text.encode()
    if len(b) <= limit:
        return b
    return b[:limit].decode("utf-8", "ignore").encode()


def _code_reason(code: int, reason: str) -> bytes:
    r = utf8_prefix(reason, MAX_REASON)
    return _CODE_REASON.pack(code, len(r)) + r
