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
    ConnectionClosed,
    Error,
    Hello,
    ProtocolViolation,
    Refuse,
    Trunk,
)

__all__ = ["DEFAULT_MAX_PAYLOAD", "NEED_DATA", "Accept", "Branches", "Close", "Connection",
           "ConnectionClosed", "Error", "Hello", "LocalProtocolError", "ProtocolViolation",
           "Refuse", "Role", "State", "Trunk"]
