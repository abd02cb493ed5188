"""Fuzz targets: every parser that reads bytes from a peer or a file (docs/security.md,
"Fuzzing"). Each target takes arbitrary bytes and must return without raising anything but
the parser's own documented error; anything else is a finding. benchmarks/fuzz.py runs them
coverage-guided with atheris (the `fuzz` extra); tests/test_fuzzing.py runs a short
seeded mutation of their seed corpora.

Targets:
- ``protocol``: the sans-IO codec (protocol/connection.py) in every state of both roles, plain
  and authenticated: byte 0 picks the role, the state reached first by a real exchange and
  the mode, byte 1 how the rest is chunked; every event is drained after every chunk, within a
  bound, and the receive buffer stays bounded. No exception may escape receive_data or
  next_event.
- ``cpx``: the CPX reassembler (protocol/cpx.py); CpxViolation is its error.
- ``bgm``: the model file reader (engine/fileformat.py parse_model); BranchguardError.
- ``key``: the key file reader (protocol/crypto.py parse_key); BranchguardError.
"""

from __future__ import annotations

import contextlib
import json
import os

from branchguard.errors import BranchguardError
from branchguard.protocol import (
    NEED_DATA,
    Accept,
    Branches,
    Connection,
    ConnectionClosed,
    Hello,
    ProtocolViolation,
    Role,
    Trunk,
)
from branchguard.protocol.connection import HEADER_BYTES

FP = bytes(32)
LIMIT = 4096
KEY = bytes(range(32))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _pair(auth: bool):
    key = KEY if auth else None
    return Connection(Role.EDGE, LIMIT, key), Connection(Role.FOG, LIMIT, key)


def _hello(auth: bool) -> Hello:
    return Hello(FP, 2, (4, 3, 2), (2, 2, 2), int(auth), b"\1" * 16, "fuzz")


def _receiver(selector: int) -> Connection:
    """A connection in the state that ``selector`` names (role, state, mode)."""
    auth = bool(selector & 4)
    state = selector & 3  # 0: fog START, 1: fog READY, 2: edge AWAIT_ACCEPT, 3: edge READY
    edge, fog = _pair(auth)
    hello = edge.send(_hello(auth))
    if state == 0:
        return fog
    fog.receive_data(hello)
    fog.next_event()
    accept = fog.send(Accept(FP, 2, b"\2" * 16))
    if state == 1:
        return fog
    if state == 2:
        return edge
    edge.receive_data(accept)
    edge.next_event()
    fog.receive_data(edge.send(Trunk(1, b"\1" * 24)))  # one TRUNK outstanding
    fog.next_event()
    return edge


def protocol(data: bytes) -> None:
    if len(data) < 2:
        return
    conn = _receiver(data[0])
    chunk = 1 + data[1] % 64
    body = data[2:]
    for i in range(0, len(body) + 1, chunk):
        piece = body[i:i + chunk]
        conn.receive_data(piece if piece else b"")
        for _ in range(len(body) + 8):
            ev = conn.next_event()
            if ev is NEED_DATA or isinstance(ev, (ProtocolViolation, ConnectionClosed)):
                break
        else:
            raise AssertionError("next_event never settled")
        if len(conn._buf) > 2 * (HEADER_BYTES + LIMIT + 16) + 65536:
            raise AssertionError(f"receive buffer grew to {len(conn._buf)} bytes")
        if not piece:
            break


def cpx(data: bytes) -> None:
    from branchguard.protocol.cpx import CpxViolation, Deframer

    d = Deframer(data[0] & 7 if data else 3)
    try:
        for i in range(1, len(data), 97):
            out = d.feed(data[i:i + 97])
            if not isinstance(out, bytes):
                raise AssertionError("feed returned no bytes")
    except CpxViolation:
        pass


def bgm(data: bytes) -> None:
    from branchguard.engine.fileformat import parse_model

    with contextlib.suppress(BranchguardError):
        parse_model(data)


def key(data: bytes) -> None:
    from branchguard.protocol.crypto import parse_key

    try:
        k = parse_key(data)
    except BranchguardError:
        return
    if len(k) != 32:
        raise AssertionError(f"a key of {len(k)} bytes was accepted")


TARGETS = {"protocol": protocol, "cpx": cpx, "bgm": bgm, "key": key}


def seeds(name: str) -> list[bytes]:
    """The seed corpus of a target: the conformance vectors' inputs in every receiver state,
    real streams, the golden model files, example key files."""
    if name == "protocol":
        out = []
        path = os.path.join(ROOT, "docs", "conformance", "protocol-v1.json")
        vectors = []
        if os.path.exists(path):
            with open(path) as f:
                vectors = json.load(f)["vectors"]
        for v in vectors:
            sel = (0 if v["receiver"] == "fog" else 2) | (4 if v["auth"] else 0)
            out.append(bytes([sel, 7]) + bytes.fromhex(v["input"]))
        for auth in (False, True):
            edge, fog = _pair(auth)
            up = edge.send(_hello(auth))
            fog.receive_data(up)
            fog.next_event()
            down = fog.send(Accept(FP, 2, b"\2" * 16))
            edge.receive_data(down)
            edge.next_event()
            for seq in (1, 2):
                t = edge.send(Trunk(seq, bytes([seq]) * 24))
                up += t
                fog.receive_data(t)
                fog.next_event()
                down += fog.send(Branches(seq, bytes([seq]) * 16))
            a = 4 if auth else 0
            out += [bytes([a, 0]) + up, bytes([a | 2, 5]) + down]
        return out
    if name == "cpx":
        from branchguard.protocol.cpx import GAP8, WIFI_HOST, pack

        return [bytes([WIFI_HOST]) + pack(b"BG" + bytes(40), WIFI_HOST, GAP8),
                bytes([GAP8]) + pack(bytes(3000), GAP8, WIFI_HOST)]
    if name == "bgm":
        folder = os.path.join(ROOT, "tests", "engine", "golden")
        files = sorted(f for f in os.listdir(folder) if f.endswith(".bgm")) \
            if os.path.isdir(folder) else []
        out = []
        for name_ in files[:4]:
            with open(os.path.join(folder, name_), "rb") as f:
                out.append(f.read())
        return out
    if name == "key":
        return [bytes(range(32)).hex().encode() + b"\n", b"00 11 22 33\n" * 8, b""]
    raise KeyError(name)
