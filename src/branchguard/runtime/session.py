"""One accepted edge on the fog (runtime/fog.py): its protocol connection, its replies in seq
order, and the reply-hook interface through which the attack suite and fault injection
change replies (the runtime knows nothing about them)."""

from __future__ import annotations

import asyncio
import contextlib
from collections import deque
from collections.abc import Awaitable, Callable
from dataclasses import dataclass

from branchguard.protocol import Branches, Connection, Decline, LocalProtocolError, State

MAX_PENDING = 16          # frames of one edge accepted but not yet written: then stop reading


@dataclass(frozen=True)
class Raw:
    """A reply hook's answer: write these bytes instead of the BRANCHES message."""

    data: bytes


class Drop:
    """A reply hook's answer: send nothing for this frame (the edge's deadline expires)."""


DROP = Drop()
ReplyHook = Callable[[int, bytes, int], Awaitable["bytes | Raw | Drop"]]
"""``await hook(seq, branch bytes, N)``: the bytes to send instead (fault injection and the
attack suite plug in here; the runtime knows nothing about them). A hook may also have
``start(loop, emit)``, called once when the fog starts serving, for wiring of its own
(``emit(event, **fields)`` reports a structured event)."""


class Session:
    """One accepted edge: its protocol connection, and its replies written in seq order
    (a frame declined at once waits behind an earlier frame still being computed)."""

    def __init__(self, conn: Connection, writer: asyncio.StreamWriter, peer: str, name: str,
                 num_branches: int, hook: ReplyHook | None = None):
        self.conn, self.writer, self.peer, self.name = conn, writer, peer, name
        self.num_branches, self.hook = num_branches, hook
        self.slots: deque[list] = deque()       # [seq, result or None]
        self.outbox: asyncio.Queue = asyncio.Queue()
        self.room = asyncio.Event()             # set when pending() falls below MAX_PENDING
        self.closed = False
        self.served = self.declined = 0
        self.auth = False                       # set from its HELLO
        self.ended: str | None = None           # how it ended, for the fog's edge book
        self.book: int | None = None            # its key in the metrics' EdgeBook
        self.sender = asyncio.create_task(self._send_loop())

    def pending(self) -> int:
        """Frames accepted and not yet handed to the transport."""
        return len(self.slots) + self.outbox.qsize()

    def open_slot(self, seq: int) -> list:
        slot = [seq, None]
        self.slots.append(slot)
        return slot

    def fill(self, slot: list, result) -> None:
        if self.closed:
            return
        slot[1] = result
        if isinstance(result, Decline):
            self.declined += 1
        else:
            self.served += 1
        while self.slots and self.slots[0][1] is not None:
            self.outbox.put_nowait(self.slots.popleft())

    async def _send_loop(self) -> None:
        try:
            await self._send()
        finally:
            self.room.set()  # the reader waits for room only while this loop runs

    async def _send(self) -> None:
        hook, n = self.hook, self.num_branches
        with contextlib.suppress(asyncio.CancelledError, ConnectionError, LocalProtocolError):
            while True:
                seq, result = await self.outbox.get()
                if self.pending() < MAX_PENDING:
                    self.room.set()
                if self.closed or self.conn.state is not State.READY:
                    return
                # at most the transport's high-water mark (64 KiB) waits in this process;
                # the rest waits here, where stopping can drop it and CLOSE still gets out
                await self.writer.drain()
                if self.closed or self.conn.state is not State.READY:
                    return
                if isinstance(result, Decline):
                    self.writer.write(self.conn.send(result))
                    continue
                data, us = result
                out = data if hook is None else await hook(seq, data, n)
                if self.closed or self.conn.state is not State.READY:
                    return
                if isinstance(out, Drop):
                    self.conn.skip(seq)
                elif isinstance(out, Raw):
                    self.conn.skip(seq)
                    self.writer.write(out.data)
                else:
                    self.writer.write(self.conn.send(Branches(seq, out, us)))

    def close(self) -> None:
        self.closed = True
        self.sender.cancel()
