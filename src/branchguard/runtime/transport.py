"""Transports under the protocol: the fog's listening socket, and CPX framing (protocol/cpx.py,
docs/protocol.md section 11) for both ends, the fog's asyncio streams and the edge's
blocking socket."""

from __future__ import annotations

import asyncio
import errno
import socket

from branchguard.errors import BranchguardError
from branchguard.protocol import cpx


def listen(host: str, port: int) -> socket.socket:
    """A listening TCP socket, or a BranchguardError that names why there is none."""
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM,
                                   flags=socket.AI_PASSIVE)
    except (socket.gaierror, UnicodeError) as exc:
        raise BranchguardError(f"--host {host!r}: cannot resolve this address ({exc})") from None
    family, _, _, _, addr = infos[0]
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(addr)
        sock.listen(128)
    except OSError as exc:
        sock.close()
        if exc.errno == errno.EADDRINUSE:
            why = "the port is already in use (another fog?); pick another --port or 0"
        elif exc.errno == errno.EADDRNOTAVAIL:
            why = "the address is not on this machine"
        else:
            why = exc.strerror or str(exc)
        raise BranchguardError(f"cannot listen on {host}:{port}: {why}") from None
    sock.setblocking(False)
    return sock


def _unframe(deframer: cpx.Deframer, data: bytes) -> bytes | None:
    """The protocol bytes in the transport bytes ``data``: b"" when the stream has ended,
    None while no packet is complete yet; CpxViolation on bad CPX input."""
    if not data:
        if deframer.partial:
            raise cpx.CpxViolation("the stream ended inside a CPX packet")
        return b""
    return deframer.feed(data) or None


class CpxStreamReader:
    """The fog's side: the protocol byte stream out of the CPX packets an edge sends (to the
    Wi-Fi host)."""

    def __init__(self, reader: asyncio.StreamReader):
        self.reader, self.deframer = reader, cpx.Deframer(cpx.WIFI_HOST)

    async def read(self, n: int) -> bytes:
        while (out := _unframe(self.deframer, await self.reader.read(n))) is None:
            pass
        return out


class CpxStreamWriter:
    """The fog's side: each write is one protocol message, sent as CPX packets to the edge's
    GAP8."""

    def __init__(self, writer: asyncio.StreamWriter):
        self._writer = writer

    def write(self, data: bytes) -> None:
        self._writer.write(cpx.pack(data, cpx.GAP8, cpx.WIFI_HOST))

    def __getattr__(self, name: str):
        return getattr(self._writer, name)


class CpxSocket:
    """The edge's side: a blocking socket whose sendall sends one protocol message as CPX
    packets (from GAP8 to the Wi-Fi host) and whose recv returns the protocol bytes of the
    CPX packets received; bad CPX input raises OSError (the edge drops the session, as for
    any broken link)."""

    def __init__(self, sock: socket.socket):
        self.sock, self.deframer = sock, cpx.Deframer(cpx.GAP8)

    def sendall(self, data: bytes) -> None:
        self.sock.sendall(cpx.pack(data, cpx.WIFI_HOST, cpx.GAP8))

    def recv(self, n: int) -> bytes:
        while True:
            try:
                out = _unframe(self.deframer, self.sock.recv(n))
            except cpx.CpxViolation as exc:
                raise OSError(f"CPX: {exc}") from None
            if out is not None:
                return out

    def settimeout(self, t) -> None:
        self.sock.settimeout(t)

    def close(self) -> None:
        self.sock.close()
