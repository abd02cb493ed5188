"""The edge-fog wire protocol, sans-IO (docs/protocol.md): bytes in, events out.

Standard library only, except ``cryptography`` for the optional authenticated mode.
"""

from branchguard.protocol.connection import (
    DEFAULT_MAX_PAYLOAD,
    Connection,
    LocalProtocolError,
    Role,
    State,
)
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
    MessageType,
    ProtocolViolation,
    Refuse,
    Trunk,
)
from branchguard.protocol.handshake import Offer, refusal

__all__ = ["DEFAULT_MAX_PAYLOAD", "NEED_DATA", "Accept", "Branches", "Close", "Code",
           "Connection", "ConnectionClosed", "Decline", "Error", "Hello", "LocalProtocolError",
           "MessageType", "Offer", "ProtocolViolation", "Refuse", "Role", "State", "Trunk",
           "refusal"]
