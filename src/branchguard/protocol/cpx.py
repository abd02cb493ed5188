"""The CPX transport (docs/protocol.md section 11): protocol messages in Bitcraze CPX packets,
as the AI-deck's ESP32 carries them over TCP. Sans-IO, standard library only.

Over TCP each CPX packet is ``u16 LE length`` (of what follows: the 2-byte CPX header and the
data), the header (byte 0: destination bits 0-2, source bits 3-5, last-packet flag bit 6,
bit 7 zero; byte 1: function bits 0-5, version bits 6-7) and at most MTU - 2 = 1,020 data
bytes. Every protocol message is cut into packets of function APP (5), version 0, the last
of them flagged; the receiver joins the data of the packets addressed to it into the
protocol's byte stream.
"""

from __future__ import annotations

MTU = 1022                     # CPX header + data
MAX_DATA = MTU - 2
STM32, ESP32, WIFI_HOST, GAP8 = 1, 2, 3, 4
APP = 5
VERSION = 0
LAST = 0x40


class CpxViolation(Exception):
    """Bad CPX input: the connection is closed (docs/protocol.md section 11)."""


def header(dst: int, src: int, last: bool) -> bytes:
    return bytes([(dst & 7) | (src & 7) << 3 | (LAST if last else 0), APP | VERSION << 6])


def pack(message: bytes, dst: int, src: int) -> bytes:
    """One protocol message as CPX packets over TCP (an empty message: one empty packet)."""
    out = bytearray()
    chunks = [message[i:i + MAX_DATA] for i in range(0, len(message), MAX_DATA)] or [b""]
    for i, chunk in enumerate(chunks):
        out += (2 + len(chunk)).to_bytes(2, "little")
        out += header(dst, src, i == len(chunks) - 1)
        out += chunk
    return bytes(out)


class Deframer:
    """CPX packets in, the protocol byte stream out; raises CpxViolation on a packet that is
    not for ``me`` (destination), not APP version 0, shorter than its header, over the MTU,
    or with bit 7 of byte 0 set."""

    def __init__(self, me: int):
        self.me = me
        self.buf = bytearray()

    def feed(self, data: bytes) -> bytes:
        self.buf += data
        out = bytearray()
        while len(self.buf) >= 2:
            n = int.from_bytes(self.buf[:2], "little")
            if n < 2 or n > MTU:
                raise CpxViolation(f"CPX packet length {n} outside 2..{MTU}")
            if len(self.buf) < 2 + n:
                break
            b0, b1 = self.buf[2], self.buf[3]
            if b0 & 0x80:
                raise CpxViolation("CPX header bit 7 set")
            if b0 & 7 != self.me:
                raise CpxViolation(f"CPX packet for target {b0 & 7}, not {self.me}")
            if b1 & 0x3F != APP or b1 >> 6 != VERSION:
                raise CpxViolation(f"CPX function {b1 & 0x3F} version {b1 >> 6}: expected "
                                   f"APP ({APP}) version {VERSION}")
            out += self.buf[4:2 + n]
            del self.buf[:2 + n]
        return bytes(out)

    @property
    def partial(self) -> bool:
        """A packet has started and not finished (the stream ending now truncates it)."""
        return bool(self.buf)
