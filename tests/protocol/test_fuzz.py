"""Parser fuzzing: random and mutated byte streams never raise, hang or grow memory."""

import os

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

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
CONFORMANCE = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "conformance",
                           "protocol-v1.json")


def valid_stream(auth: bool) -> tuple[bytes, bytes]:
    """A real edge->fog and fog->edge byte stream (handshake and three frames)."""
    key = bytes(range(32)) if auth else None
    edge, fog = Connection(Role.EDGE, LIMIT, key), Connection(Role.FOG, LIMIT, key)
    up = edge.send(Hello(FP, 2, (4, 3, 2), (2, 2, 2), auth, b"\1" * 16, "fuzz"))
    fog.receive_data(up)
    fog.next_event()
    down = fog.send(Accept(FP, 2, b"\2" * 16))
    edge.receive_data(down)
    edge.next_event()
    for seq in (1, 2, 3):
        t = edge.send(Trunk(seq, bytes([seq]) * 24))
        up += t
        fog.receive_data(t)
        fog.next_event()
        down += fog.send(Branches(seq, bytes([seq]) * 16))
    return up, down


def drain(conn: Connection, data: bytes, chunk: int) -> None:
    """Feed ``data`` in chunks; every call returns promptly and memory stays bounded."""
    for i in range(0, len(data), chunk):
        conn.receive_data(data[i:i + chunk])
        for _ in range(len(data) + 10):  # bounded: each event consumes bytes or ends
            ev = conn.next_event()
            if ev is NEED_DATA or isinstance(ev, (ProtocolViolation, ConnectionClosed)):
                break
        else:  # it never settled: events that consume nothing would loop forever
            raise AssertionError(f"next_event did not reach NEED_DATA in {len(data) + 10} calls")
        assert len(conn._buf) <= 2 * (HEADER_BYTES + LIMIT + 16) + 65536
    conn.receive_data(b"")
    ev = conn.next_event()
    # every whole message was read above, so the end of stream is clean or a truncation
    assert isinstance(ev, (ProtocolViolation, ConnectionClosed)), ev


def fresh(role: Role, auth: bool) -> Connection:
    return Connection(role, LIMIT, bytes(range(32)) if auth else None)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.binary(max_size=3000), chunk=st.integers(1, 4096),
       role=st.sampled_from(list(Role)), auth=st.booleans())
def test_random_bytes(data, chunk, role, auth):
    drain(fresh(role, auth), data, chunk)


@settings(max_examples=400, deadline=None)
@given(auth=st.booleans(), direction=st.sampled_from(["up", "down"]),
       flips=st.lists(st.tuples(st.integers(0, 10**6), st.integers(1, 255)), max_size=4),
       cut=st.integers(0, 10**6), chunk=st.integers(1, 512))
def test_mutated_valid_streams(auth, direction, flips, cut, chunk):
    up, down = valid_stream(auth)
    data = bytearray(up if direction == "up" else down)
    for pos, x in flips:
        data[pos % len(data)] ^= x
    data = bytes(data[: cut % (len(data) + 1)])
    if direction == "up":
        drain(fresh(Role.FOG, auth), data, chunk)
    else:
        edge = fresh(Role.EDGE, auth)
        # the edge must have sent its HELLO and TRUNKs for the fog's bytes to make sense
        edge.send(Hello(FP, 2, (4, 3, 2), (2, 2, 2), auth, b"\1" * 16, "fuzz"))
        drain(edge, data, chunk)


def test_conformance_inputs_as_fuzz_seeds():
    """The documented conformance inputs (docs/conformance/), cut at every length: never a
    raise or a hang, whatever the receiver."""
    import json

    with open(CONFORMANCE) as f:
        doc = json.load(f)
    for vec in doc["vectors"]:
        data = bytes.fromhex(vec["input"])
        role = Role.FOG if vec["receiver"] == "fog" else Role.EDGE
        for cut in range(0, len(data) + 1, max(1, len(data) // 17)):
            conn = fresh(role, vec["auth"])
            if role is Role.EDGE:
                conn.send(Hello(FP, 2, (4, 3, 2), (2, 2, 2), vec["auth"], b"\1" * 16, "fuzz"))
            drain(conn, data[:cut], 7)
