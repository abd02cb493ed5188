"""Protocol events: small frozen dataclasses, one per message type (docs/protocol.md), and the
message types and refusal/error codes as IntEnums."""

from __future__ import annotations

import enum
from dataclasses import dataclass


class MessageType(enum.IntEnum):
    """The header's type byte (docs/protocol.md section 2)."""

    HELLO = 1
    ACCEPT = 2
    REFUSE = 3
    TRUNK = 4
    BRANCHES = 5
    ERROR = 6
    CLOSE = 7
    DECLINE = 8


class Code(enum.IntEnum):
    """REFUSE, ERROR and DECLINE codes (docs/protocol.md section 2)."""

    FINGERPRINT_MISMATCH = 1
    SHAPE_MISMATCH = 2
    UNSUPPORTED_VERSION = 3
    AUTH_MISMATCH = 4
    BUSY = 5
    MALFORMED = 6
    AUTH_FAILED = 7
    SEQUENCE_ERROR = 8
    INTERNAL = 9


@dataclass(frozen=True)
class Hello:
    fingerprint: bytes            # 32 bytes
    branches: int
    trunk_shape: tuple[int, int, int]
    branch_shape: tuple[int, int, int]
    auth: int = 0                 # 0 plain, 1 authenticated (a received byte may be anything)
    nonce: bytes = b"\0" * 16
    name: str = ""


@dataclass(frozen=True)
class Accept:
    fingerprint: bytes
    branches: int
    nonce: bytes = b"\0" * 16


@dataclass(frozen=True)
class Refuse:
    code: int
    reason: str


@dataclass(frozen=True)
class Trunk:
    seq: int
    data: bytes                   # C*H*W int8 values


@dataclass(frozen=True)
class Branches:
    seq: int
    data: bytes                   # N*C*H*W int8 values, branch order
    fog_us: int = 0               # fog compute time, microseconds


@dataclass(frozen=True)
class Decline:
    """The fog answers TRUNK ``seq`` without branches (e.g. BUSY: it could not compute them
    before the deadline); the session stays open. ``retry_after_ms``: how long the fog
    expects this edge to wait before its next TRUNK is served (0: no estimate)."""

    seq: int
    code: int = Code.BUSY
    retry_after_ms: int = 0


@dataclass(frozen=True)
class Error:
    code: int
    reason: str


@dataclass(frozen=True)
class Close:
    code: int = 0


@dataclass(frozen=True)
class ConnectionClosed:
    """The peer ended the stream between messages."""


@dataclass(frozen=True)
class ProtocolViolation:
    """The peer broke the protocol; the connection is dead. ``code`` is for the ERROR reply."""

    code: int
    reason: str


class _NeedData:
    def __repr__(self) -> str:
        return "NEED_DATA"


NEED_DATA = _NeedData()

Event = Hello | Accept | Refuse | Trunk | Branches | Decline | Error | Close | \
    ConnectionClosed | ProtocolViolation
