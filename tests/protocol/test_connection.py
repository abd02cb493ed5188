"""Protocol state machines wired through an in-memory 'network' (no sockets)."""

import struct

import pytest

from branchguard.protocol import (
    NEED_DATA,
    Accept,
    Branches,
    Close,
    Code,
    Connection,
    ConnectionClosed,
    Error,
    Hello,
    LocalProtocolError,
    Offer,
    ProtocolViolation,
    Refuse,
    Role,
    State,
    Trunk,
    refusal,
)
from branchguard.protocol.connection import HEADER

FP = bytes(range(32))
T_SHAPE, B_SHAPE, N = (4, 2, 3), (2, 1, 2), 3
KEY = bytes(32)


def events(conn: Connection, data: bytes) -> list:
    conn.receive_data(data)
    out = []
    while (ev := conn.next_event()) is not NEED_DATA:
        out.append(ev)
        if isinstance(ev, (ProtocolViolation, ConnectionClosed)):
            break
    return out


def handshake(auth=False, edge_key=None, fog_key=None):
    edge = Connection(Role.EDGE, key=edge_key if edge_key is not None else (KEY if auth else None))
    fog = Connection(Role.FOG, key=fog_key if fog_key is not None else (KEY if auth else None))
    hello = Hello(FP, N, T_SHAPE, B_SHAPE, auth, bytes(16), "drone-1")
    [ev] = events(fog, edge.send(hello))
    assert ev == hello and fog.state is State.HELLO_RECEIVED
    [ev] = events(edge, fog.send(Accept(FP, N, b"\1" * 16)))
    assert isinstance(ev, Accept) and edge.state is fog.state is State.READY
    return edge, fog


def one_frame(edge, fog, seq, payload=b"\x01" * 24):
    [t] = events(fog, edge.send(Trunk(seq, payload)))
    assert t == Trunk(seq, payload)
    data = bytes(range(N * 4))
    [b] = events(edge, fog.send(Branches(seq, data, fog_us=1234)))
    assert b == Branches(seq, data, 1234)


@pytest.mark.parametrize("auth", [False, True])
def test_frames_flow_and_close(auth):
    edge, fog = handshake(auth)
    assert edge.authenticated == auth
    for seq in (1, 2, 3):
        one_frame(edge, fog, seq)
    assert events(fog, edge.send(Close())) == [Close(0)]
    assert fog.state is State.CLOSED
    assert events(fog, b"") == [ConnectionClosed()]


def test_byte_at_a_time_and_pipelining():
    edge, fog = handshake()
    wire = edge.send(Trunk(1, b"\2" * 24)) + edge.send(Trunk(2, b"\3" * 24))
    got = []
    for i in range(len(wire)):
        got += events(fog, wire[i:i + 1])
    assert [e.seq for e in got] == [1, 2]


def test_refusal_reaches_the_edge():
    edge = Connection(Role.EDGE)
    fog = Connection(Role.FOG)
    events(fog, edge.send(Hello(FP, N, T_SHAPE, B_SHAPE)))
    [ev] = events(edge, fog.send(Refuse(1, "model fingerprint differs: fog has abc")))
    assert ev == Refuse(1, "model fingerprint differs: fog has abc")
    assert edge.state is State.CLOSED


def expect_violation(conn, data, match):
    evs = events(conn, data)
    assert isinstance(evs[-1], ProtocolViolation), evs
    assert match in evs[-1].reason, evs[-1].reason
    assert conn.state is State.ERROR
    return evs[-1]


def header(mtype, seq, length, magic=b"BG", version=1, flags=0, reserved=b"\0\0\0"):
    return HEADER.pack(magic, version, mtype, flags, reserved, seq, length)


def test_strictness():
    _, fog = handshake()
    expect_violation(fog, header(4, 1, 10**9), "exceeds")
    _, fog = handshake()
    expect_violation(fog, header(4, 1, 24, magic=b"HT"), "bad magic")
    _, fog = handshake()
    expect_violation(fog, header(4, 1, 24, version=9), "version 9 is not supported")
    _, fog = handshake()
    expect_violation(fog, header(42, 1, 0), "unknown message type 42")
    _, fog = handshake()
    expect_violation(fog, header(4, 2, 24) + b"\0" * 24, "TRUNK seq 2, expected 1")
    _, fog = handshake()
    expect_violation(fog, header(4, 1, 23) + b"\0" * 23, "agreed trunk tensor has 24")
    _, fog = handshake()
    expect_violation(fog, header(1, 0, 0), "unexpected HELLO")
    _, fog = handshake()
    assert events(fog, header(4, 1, 24) + b"\0" * 10) == []  # partial message: NEED_DATA
    edge, fog = handshake()
    events(fog, edge.send(Trunk(1, b"\0" * 24)))
    expect_violation(edge, header(5, 7, 4 + 12) + b"\0" * 16, "BRANCHES seq 7, expected 1")


def test_truncated_stream_and_trailing_garbage():
    edge, fog = handshake()
    fog.receive_data(edge.send(Trunk(1, b"\0" * 24))[:-3])
    fog.receive_data(b"")
    ev = fog.next_event()
    assert isinstance(ev, ProtocolViolation) and "truncated" in ev.reason



def test_nothing_after_close_is_interpreted_or_answered():
    """Sections 1 and 7: after CLOSE or ERROR a side discards what still arrives (no ERROR 6)
    and reports the stream's end."""
    for tail in (b"junk-after-close" + b"\0" * 10, header(4, 1, 24) + b"\0" * 24,
                 header(4, 1, 24) + b"\0" * 5):  # a TRUNK, a truncated one
        edge, fog = handshake()
        fog.receive_data(edge.send(Close()) + tail)
        assert isinstance(fog.next_event(), Close)
        assert fog.next_event() is NEED_DATA
        fog.receive_data(tail)
        fog.receive_data(b"")
        assert isinstance(fog.next_event(), ConnectionClosed)
    edge, fog = handshake()
    edge_error = edge.send(Error(9, "edge broke"))
    fog.receive_data(edge_error + header(4, 1, 24) + b"\0" * 24)
    assert isinstance(fog.next_event(), Error)
    fog.receive_data(b"")
    assert isinstance(fog.next_event(), ConnectionClosed)


def test_hello_out_of_range_is_refused_not_an_error():
    """A well-formed HELLO with N = 0, a dimension of 0 or 4097, an unknown auth mode or
    tensors over the payload limit is refused (REFUSE 2 / 4), naming the problem."""
    offer = Offer(FP, N, T_SHAPE, B_SHAPE, False, 1000)
    cases = [((FP, 0, *T_SHAPE, *B_SHAPE, 0), Code.SHAPE_MISMATCH, "N=0 is outside 1..4096"),
             ((FP, N, 0, 2, 3, *B_SHAPE, 0), Code.SHAPE_MISMATCH, "outside 1..4096"),
             ((FP, N, 4097, 2, 3, *B_SHAPE, 0), Code.SHAPE_MISMATCH, "outside 1..4096"),
             ((FP, 8, 64, 64, 64, 1, 1, 1, 0), Code.SHAPE_MISMATCH, "over this fog's 1000-byte"),
             ((FP, N, *T_SHAPE, *B_SHAPE, 2), Code.AUTH_MISMATCH, "unknown auth mode 2")]
    for fields, code, text in cases:
        fog = Connection(Role.FOG, max_payload=1000)
        payload = struct.pack("<32sH3H3HB16sB", *fields, bytes(16), 0)
        [hello] = events(fog, header(1, 0, len(payload)) + payload)
        refuse = refusal(hello, offer)
        assert refuse is not None and refuse.code == code and text in refuse.reason
        edge_side = Connection(Role.EDGE)
        edge_side.send(Hello(FP, N, T_SHAPE, B_SHAPE))
        assert events(edge_side, fog.send(refuse)) == [refuse]
        assert fog.state is State.CLOSED
    fog = Connection(Role.FOG)
    payload = struct.pack("<32sH3H3HB16sB", FP, N, *T_SHAPE, *B_SHAPE, 2, bytes(16), 0)
    events(fog, header(1, 0, len(payload)) + payload)
    with pytest.raises(LocalProtocolError, match="must be refused"):
        fog.send(Accept(FP, N))


def test_refusal_names_every_difference():
    offer = Offer(FP, 4, T_SHAPE, B_SHAPE, True, 1 << 20)
    r = refusal(Hello(bytes(32), 8, T_SHAPE, (3, 1, 2)), offer)
    assert r.code == Code.FINGERPRINT_MISMATCH
    for text in ("model fingerprint mismatch", "edge N=8, fog N=4", "branch shape mismatch: "
                 "edge 3x1x2, fog 2x1x2", "requires authenticated mode"):
        assert text in r.reason
    assert refusal(Hello(FP, 4, T_SHAPE, B_SHAPE, True), offer) is None


def test_local_misuse_raises():
    edge = Connection(Role.EDGE)
    with pytest.raises(LocalProtocolError):
        edge.send(Trunk(1, b""))
    edge, fog = handshake()
    with pytest.raises(LocalProtocolError, match="seq must be 1"):
        edge.send(Trunk(5, b"\0" * 24))


def test_auth_rejects_flipped_byte_replay_reorder_and_wrong_key():
    edge, fog = handshake(auth=True)
    wire = bytearray(edge.send(Trunk(1, b"\5" * 24)))
    wire[20] ^= 0x01
    expect_violation(fog, bytes(wire), "authentication failed")

    edge, fog = handshake(auth=True)
    first = edge.send(Trunk(1, b"\5" * 24))
    events(fog, first)
    fog.send(Branches(1, b"\0" * 12))
    expect_violation(fog, first, "TRUNK seq 1, expected 2")  # replay of an old frame
    edge, fog = handshake(auth=True)
    edge.send(Trunk(1, b"\5" * 24))  # frame 1 is dropped by the attacker
    f2 = edge.send(Trunk(2, b"\6" * 24))
    forged = bytearray(f2)
    forged[8:12] = (1).to_bytes(4, "little")  # reorder: claim f2 is frame 1
    expect_violation(fog, bytes(forged), "authentication failed")

    edge, fog = handshake(auth=True, edge_key=b"\7" * 32)
    expect_violation(fog, edge.send(Trunk(1, b"\5" * 24)), "authentication failed")
    reply = fog.send(Error(7, "authentication failed"))
    assert events(edge, reply) == [Error(7, "authentication failed")]


def test_auth_rejects_unsealed_data_and_cross_session_replay():
    edge, fog = handshake(auth=True)
    expect_violation(fog, header(4, 1, 24) + b"\0" * 24, "unsealed TRUNK")
    edge1, _ = handshake(auth=True)
    old = edge1.send(Trunk(1, b"\5" * 24))
    edge2 = Connection(Role.EDGE, key=KEY)
    fog2 = Connection(Role.FOG, key=KEY)
    events(fog2, edge2.send(Hello(FP, N, T_SHAPE, B_SHAPE, True, b"\2" * 16)))
    events(edge2, fog2.send(Accept(FP, N, b"\3" * 16)))
    expect_violation(fog2, old, "authentication failed")


def test_a_long_name_is_cut_on_a_character_boundary():
    """A 70-byte name of two-byte characters: the HELLO carries 64 bytes, valid UTF-8 (cut
    at byte 64 of 'é' * 35 it would be 32 whole characters; 'a' + 'é' * 35 would split one)."""
    from branchguard.protocol.connection import MAX_NAME, utf8_prefix

    for name in ("é" * 35, "a" + "é" * 35, "x" * 70, "ok"):
        b = utf8_prefix(name, MAX_NAME)
        assert len(b) <= MAX_NAME and name.startswith(b.decode())
        assert len(b) >= MAX_NAME - 3 or b == name.encode()
    edge = Connection(Role.EDGE, 4096)
    data = edge.send(Hello(FP, N, T_SHAPE, B_SHAPE, 0, bytes(16), "a" + "é" * 35))
    fog = Connection(Role.FOG, 4096)
    fog.receive_data(data)
    ev = fog.next_event()
    assert isinstance(ev, Hello) and ev.name == "a" + "é" * 31
