"""Conformance vectors for docs/protocol.md: bytes a peer sends, and what a conforming
receiver must do with them (docs/protocol.md section 9).

The expected outcomes below are written by hand from the document, not computed by this
implementation; the input bytes are assembled field by field (sealed ones with the
document's HKDF and ChaCha20-Poly1305, from fixed keys and nonces).

    python -m branchguard.protocol.vectors --out docs/conformance/protocol-v1.json
    python -m branchguard.protocol.vectors --check docs/conformance/protocol-v1.json
"""

from __future__ import annotations

import argparse
import json
import struct
import sys
from dataclasses import dataclass, field

from branchguard.protocol import crypto
from branchguard.protocol.connection import _HELLO_FIXED, HEADER, Connection, Role
from branchguard.protocol.events import (
    NEED_DATA,
    Accept,
    Branches,
    Close,
    ConnectionClosed,
    Decline,
    Error,
    Hello,
    ProtocolViolation,
    Refuse,
    Trunk,
)
from branchguard.protocol.handshake import Offer, refusal

REVISION = 3
FP = bytes(range(32))
OTHER_FP = bytes(range(1, 33))
N, T_SHAPE, B_SHAPE = 3, (4, 2, 3), (2, 1, 2)
T_BYTES, B_BYTES = 24, 3 * 4
MAX_PAYLOAD = 4096
PSK = bytes(range(0x40, 0x60))
WRONG_PSK = bytes(range(0x60, 0x80))
EDGE_NONCE = bytes(range(0xA0, 0xB0))
FOG_NONCE = bytes(range(0xB0, 0xC0))


def header(mtype: int, seq: int, length: int, flags: int = 0, magic: bytes = b"BG",
           version: int = 1, reserved: bytes = b"\0\0\0") -> bytes:
    return HEADER.pack(magic, version, mtype, flags, reserved, seq, length)


def msg(mtype: int, seq: int, payload: bytes, **kw) -> bytes:
    return header(mtype, seq, len(payload), **kw) + payload


def hello_payload(fp=FP, n=N, t=T_SHAPE, b=B_SHAPE, auth=0, nonce=EDGE_NONCE,
                  name=b"drone-1") -> bytes:
    return _HELLO_FIXED.pack(fp, n, *t, *b, auth, nonce, len(name)) + name


def accept_payload(fp=FP, n=N, nonce=FOG_NONCE) -> bytes:
    return struct.pack("<32sH16s", fp, n, nonce)


def code_reason(code: int, reason: bytes) -> bytes:
    return struct.pack("<HH", code, len(reason)) + reason


def hello(**kw) -> bytes:
    return msg(1, 0, hello_payload(**kw))


def session(auth_hello: bytes, accept: bytes, psk: bytes = PSK) -> crypto.Sealer:
    return crypto.Sealer(crypto.session_key(psk, EDGE_NONCE, FOG_NONCE, auth_hello, accept))


def sealed(s: crypto.Sealer, direction: int, mtype: int, seq: int, plaintext: bytes) -> bytes:
    h = header(mtype, seq, len(plaintext) + crypto.TAG_BYTES, flags=1)
    return h + s.seal(direction, seq, plaintext, h)


def trunk(seq: int, fill: int = 1) -> bytes:
    return msg(4, seq, bytes([fill]) * T_BYTES)


def branches(seq: int, fill: int = 2) -> bytes:
    return msg(5, seq, (1234).to_bytes(4, "little") + bytes([fill]) * B_BYTES)


@dataclass
class _Keys:
    """The authenticated handshake every sealed vector shares, and its sealed messages."""

    ah: bytes = field(default_factory=lambda: hello_payload(auth=1))
    ap: bytes = field(default_factory=accept_payload)

    def __post_init__(self):
        self.s = session(self.ah, self.ap)
        self.wrong = session(self.ah, self.ap, WRONG_PSK)
        self.auth_hello = msg(1, 0, self.ah)
        self.t1s = sealed(self.s, E2F, 4, 1, b"\1" * T_BYTES)
        self.t2s = sealed(self.s, E2F, 4, 2, b"\2" * T_BYTES)
        self.b1 = (1234).to_bytes(4, "little") + b"\2" * B_BYTES


class _Book:
    """The vector list being written: ``fog(...)`` and ``edge(...)`` add one."""

    def __init__(self):
        self.v: list[dict] = []

    def fog(self, name, data, expect, auth=False, note=""):
        self.v.append({"name": name, "receiver": "fog", "auth": auth, "input": data.hex(),
                       "expect": expect, "note": note})

    def edge(self, name, data, expect, sent=0, auth=False, note=""):
        self.v.append({"name": name, "receiver": "edge", "auth": auth,
                       "edge_sent_trunks": sent, "input": data.hex(), "expect": expect,
                       "note": note})


E2F, F2E = crypto.EDGE_TO_FOG, crypto.FOG_TO_EDGE
ACC = ["accept"]


def vectors() -> list[dict]:
    """Every vector: receiver role, its auth mode, what the edge sent first (edge receivers),
    the input (followed by the end of the stream), and the outcomes in order."""
    book, k = _Book(), _Keys()
    _fog_vectors(book, k)
    _fog_closing_and_sealing_vectors(book, k)
    _edge_vectors(book, k)
    _authenticated_edge_vectors(book, k)
    return book.v


def _fog_vectors(book: _Book, k: _Keys) -> None:
    fog, acc = book.fog, ACC
    s, auth_hello, t1s, t2s = k.s, k.auth_hello, k.t1s, k.t2s
    # --- the fog receives ---------------------------------------------------------------
    fog("plain_session", hello() + trunk(1) + trunk(2) + msg(7, 3, b"\0\0"),
        acc + ["trunk 1", "trunk 2", "close 0", "closed"])
    fog("plain_session_then_end_of_stream", hello() + trunk(1), acc + ["trunk 1", "closed"])
    fog("authenticated_session", auth_hello + t1s + t2s + sealed(s, E2F, 7, 3, b"\0\0"),
        acc + ["trunk 1", "trunk 2", "close 0", "closed"], auth=True)
    fog("authenticated_unsealed_close_is_accepted", auth_hello + t1s + msg(7, 2, b"\0\0"),
        acc + ["trunk 1", "close 0", "closed"], auth=True,
        note="an unsealed CLOSE or ERROR only ends the session")
    fog("bad_magic", msg(1, 0, hello_payload(), magic=b"HT"), ["error 6"])
    fog("version_9", msg(1, 0, hello_payload(), version=9), ["error 3"])
    fog("unknown_type_42", header(42, 0, 0), ["error 6"])
    fog("reserved_byte_set", msg(1, 0, hello_payload(), reserved=b"\0\1\0"), ["error 6"])
    fog("flag_bit_1_set", msg(1, 0, hello_payload(), flags=2), ["error 6"])
    fog("length_over_limit", header(4, 1, MAX_PAYLOAD + 1), ["error 6"],
        note="refused from the header alone, before any payload arrives")
    fog("truncated_header", hello()[:5], ["error 6"], note="stream ends mid-header")
    fog("truncated_payload", hello()[:30], ["error 6"], note="stream ends mid-payload")
    fog("hello_seq_1", msg(1, 1, hello_payload()), ["error 8"])
    fog("hello_name_64_bytes_utf8", hello(name="é".encode() * 32) + trunk(1),
        acc + ["trunk 1", "closed"], note="32 two-byte characters: the longest name")
    fog("hello_name_cut_mid_character", hello(name="é".encode() * 31 + b"\xc3"), ["error 6"],
        note="a sender that cuts a name in the middle of a character makes it not UTF-8")
    fog("hello_too_short", msg(1, 0, hello_payload()[:40]), ["error 6"])
    fog("hello_name_length_mismatch", msg(1, 0, hello_payload()[:-1]), ["error 6"])
    fog("hello_name_not_utf8", hello(name=b"\xff\xfe"), ["error 6"])
    fog("hello_name_too_long", hello(name=b"x" * 65), ["error 6"])
    fog("hello_branches_0", hello(n=0), ["refuse 2"])
    fog("hello_dimension_0", hello(t=(4, 0, 3)), ["refuse 2"])
    fog("hello_dimension_4097", hello(b=(4097, 1, 2)), ["refuse 2"])
    fog("hello_tensors_over_payload_limit", hello(n=N, b=(2, 64, 64)), ["refuse 2"],
        note="3 branches of 2x64x64 need 24,580 bytes, over the 4,096-byte limit")
    fog("hello_auth_2", hello(auth=2), ["refuse 4"])
    fog("hello_other_fingerprint", hello(fp=OTHER_FP), ["refuse 1"])
    fog("hello_other_fingerprint_and_n", hello(fp=OTHER_FP, n=4), ["refuse 1"],
        note="the lowest code of all differences; the reason names both")
    fog("hello_other_branch_shape", hello(b=(2, 2, 1)), ["refuse 2"])
    fog("hello_authenticated_to_plain_fog", auth_hello, ["refuse 4"])
    fog("hello_plain_to_authenticated_fog", hello(), ["refuse 4"], auth=True)
    fog("trunk_before_hello", trunk(1), ["error 6"])
    fog("close_before_hello", msg(7, 0, b"\0\0"), ["error 6"])
    fog("branches_from_the_edge", hello() + branches(1), acc + ["error 6"])
    fog("refuse_from_the_edge", hello() + msg(3, 0, code_reason(1, b"no")), acc + ["error 6"])
    fog("second_hello", hello() + hello(), acc + ["error 6"])
    fog("trunk_seq_5_first", hello() + trunk(5), acc + ["error 8"])
    fog("trunk_seq_gap", hello() + trunk(1) + trunk(3), acc + ["trunk 1", "error 8"])
    fog("trunk_wrong_length", hello() + msg(4, 1, b"\0" * (T_BYTES - 1)), acc + ["error 6"])
    fog("close_wrong_length", hello() + msg(7, 1, b"\0"), acc + ["error 6"])
    fog("error_from_the_edge", hello() + msg(6, 1, code_reason(9, b"edge broke")),
        acc + ["peer-error 9", "closed"])


def _fog_closing_and_sealing_vectors(book: _Book, k: _Keys) -> None:
    fog, acc = book.fog, ACC
    s, wrong, ah, auth_hello, t1s, t2s = k.s, k.wrong, k.ah, k.auth_hello, k.t1s, k.t2s
    flipped = bytearray(t1s)
    flipped[20] ^= 1
    renumbered = bytearray(t2s)
    renumbered[8:12] = (1).to_bytes(4, "little")
    # after CLOSE, REFUSE or ERROR nothing more is interpreted or answered (sections 1, 7)
    fog("data_after_close", hello() + msg(7, 1, b"\0\0") + trunk(1),
        acc + ["close 0", "closed"], note="a TRUNK after CLOSE is discarded, not answered")
    fog("bytes_after_close", hello() + msg(7, 1, b"\0\0") + b"not a message",
        acc + ["close 0", "closed"], note="not even a header is checked after CLOSE")
    fog("trunk_after_error_from_the_edge", hello() + msg(6, 1, code_reason(9, b"edge broke"))
        + trunk(1), acc + ["peer-error 9", "closed"])
    fog("authenticated_sealed_trunk_after_close",
        auth_hello + t1s + sealed(s, E2F, 7, 2, b"\0\0") + sealed(s, E2F, 4, 3, b"\3" * T_BYTES),
        acc + ["trunk 1", "close 0", "closed"], auth=True,
        note="a well-sealed TRUNK after CLOSE is discarded too")
    fog("unsealed_trunk_in_authenticated_mode", auth_hello + trunk(1), acc + ["error 7"],
        auth=True)
    fog("unsealed_hello_in_authenticated_session", auth_hello + t1s + hello(auth=1),
        acc + ["trunk 1", "error 7"], auth=True,
        note="the sealing check comes before the state check (section 1)")
    fog("sealed_trunk_in_plain_mode", hello() + t1s, acc + ["error 7"])
    fog("sealed_hello", sealed(s, E2F, 1, 0, ah), ["error 7"], auth=True,
        note="no session exists before the handshake")
    fog("authenticated_flipped_bit", auth_hello + bytes(flipped), acc + ["error 7"], auth=True)
    fog("authenticated_verbatim_replay", auth_hello + t1s + t1s, acc + ["trunk 1", "error 8"],
        auth=True, note="a verbatim copy opens (same key, nonce and header); its seq is old")
    fog("authenticated_seq_rewritten", auth_hello + bytes(renumbered), acc + ["error 7"],
        auth=True, note="TRUNK 2 relabelled seq 1: header and nonce differ, it fails to open")
    fog("authenticated_wrong_key", auth_hello + sealed(wrong, E2F, 4, 1, b"\1" * T_BYTES),
        acc + ["error 7"], auth=True)


def _edge_vectors(book: _Book, k: _Keys) -> None:
    edge, acc, s, ap, b1 = book.edge, ACC, k.s, k.ap, k.b1
    # --- the edge receives (it sent HELLO and ``edge_sent_trunks`` TRUNKs) ----------------
    a = msg(2, 0, accept_payload())
    edge("accept_then_branches", a + branches(1) + branches(2),
         acc + ["branches 1", "branches 2", "closed"], sent=2)
    edge("decline_keeps_the_session", a + msg(8, 1, b"\5\0\xfa\0") + branches(2),
         acc + ["decline 1 5 250", "branches 2", "closed"], sent=2,
         note="DECLINE: code 5 (busy), retry after 250 ms")
    edge("accept_other_fingerprint", msg(2, 0, accept_payload(fp=OTHER_FP)), ["error 1"])
    edge("accept_seq_1", msg(2, 1, accept_payload()), ["error 8"])
    edge("accept_wrong_length", msg(2, 0, accept_payload()[:-1]), ["error 6"])
    edge("refuse_busy", msg(3, 0, code_reason(5, b"server busy")), ["refuse 5", "closed"])
    edge("bytes_after_refuse", msg(3, 0, code_reason(5, b"server busy")) + b"\0" * 7,
         ["refuse 5", "closed"])
    edge("refuse_seq_3", msg(3, 3, code_reason(5, b"server busy")), ["error 8"])
    edge("refuse_reason_not_utf8", msg(3, 0, code_reason(1, b"\xff")), ["error 6"])
    edge("refuse_after_accept", a + msg(3, 0, code_reason(1, b"late")), acc + ["error 6"])
    edge("branches_wrong_seq", a + branches(2), acc + ["error 8"], sent=2)
    edge("branches_none_outstanding", a + branches(1), acc + ["error 8"], sent=0)
    edge("branches_wrong_length", a + msg(5, 1, b"\0" * 4), acc + ["error 6"], sent=1)
    edge("decline_wrong_length", a + msg(8, 1, b"\5\0"), acc + ["error 6"], sent=1)
    edge("decline_wrong_seq", a + msg(8, 2, b"\5\0\0\0"), acc + ["error 8"], sent=2)
    edge("close_from_the_fog", a + branches(1) + msg(7, 2, b"\0\0"),
         acc + ["branches 1", "close 0", "closed"], sent=2)
    edge("branches_after_close_from_the_fog", a + msg(7, 1, b"\0\0") + branches(1),
         acc + ["close 0", "closed"], sent=1)
    edge("authenticated_branches", msg(2, 0, ap) + sealed(s, F2E, 5, 1, b1),
         acc + ["branches 1", "closed"], sent=1, auth=True)
    edge("authenticated_unsealed_branches", msg(2, 0, ap) + branches(1), acc + ["error 7"],
         sent=1, auth=True)
    edge("authenticated_unsealed_error_7", msg(2, 0, ap) + msg(6, 2, code_reason(7, b"bad")),
         acc + ["peer-error 7", "closed"], sent=1, auth=True,
         note="ERROR 7 is sent unsealed: its sender could not authenticate its peer")
    edge("authenticated_branches_sealed_edge_to_fog", msg(2, 0, ap) + sealed(s, E2F, 5, 1, b1),
         acc + ["error 7"], sent=1, auth=True, note="the direction byte is part of the nonce")


def _authenticated_edge_vectors(book: _Book, k: _Keys) -> None:
    edge, acc, s, wrong, ap, b1 = book.edge, ACC, k.s, k.wrong, k.ap, k.b1
    a_acc, sb1, sb2 = msg(2, 0, ap), sealed(s, F2E, 5, 1, b1), sealed(s, F2E, 5, 2, b1)
    flipped_b = bytearray(sb1)
    flipped_b[20] ^= 1
    renumbered_b = bytearray(sb2)
    renumbered_b[8:12] = (1).to_bytes(4, "little")
    edge("authenticated_two_branches", a_acc + sb1 + sb2,
         acc + ["branches 1", "branches 2", "closed"], sent=2, auth=True)
    edge("authenticated_sealed_decline", a_acc + sealed(s, F2E, 8, 1, b"\5\0\xfa\0") + sb2,
         acc + ["decline 1 5 250", "branches 2", "closed"], sent=2, auth=True)
    edge("authenticated_sealed_close", a_acc + sealed(s, F2E, 7, 1, b"\0\0"),
         acc + ["close 0", "closed"], auth=True,
         note="the fog's CLOSE carries seq 1 (no TRUNK received), its nonce counter")
    edge("authenticated_unsealed_close_is_accepted", a_acc + msg(7, 1, b"\0\0"),
         acc + ["close 0", "closed"], auth=True, note="an unsealed CLOSE only ends the session")
    edge("authenticated_sealed_error", a_acc + sealed(s, F2E, 6, 2, code_reason(5, b"busy")),
         acc + ["peer-error 5", "closed"], sent=1, auth=True)
    edge("authenticated_branches_flipped_bit", a_acc + bytes(flipped_b), acc + ["error 7"],
         sent=1, auth=True)
    edge("authenticated_branches_replayed", a_acc + sb1 + sb1, acc + ["branches 1", "error 8"],
         sent=2, auth=True, note="the copy opens (same key, nonce and header); its seq is old")
    edge("authenticated_branches_seq_rewritten", a_acc + bytes(renumbered_b), acc + ["error 7"],
         sent=2, auth=True, note="header and nonce change: it fails to open")
    edge("authenticated_branches_wrong_key", a_acc + sealed(wrong, F2E, 5, 1, b1),
         acc + ["error 7"], sent=1, auth=True)
    edge("authenticated_sealed_accept", sealed(s, F2E, 2, 0, ap), ["error 7"], auth=True,
         note="no session exists before ACCEPT: a sealed ACCEPT cannot be opened")
    edge("authenticated_sealed_shorter_than_the_tag", a_acc + msg(5, 1, b"\0" * 15, flags=1),
         acc + ["error 7"], sent=1, auth=True)
    edge("authenticated_unsealed_decline", a_acc + msg(8, 1, b"\5\0\xfa\0"),
         acc + ["error 7"], sent=1, auth=True)
    edge("authenticated_sealed_branches_wrong_length", a_acc + sealed(s, F2E, 5, 1, b"\0" * 4),
         acc + ["error 6"], sent=1, auth=True,
         note="the length rules apply to the plaintext (length - 16)")


def derivation() -> dict:
    """The authenticated handshake of the vectors, with the session key and one sealed TRUNK,
    so an implementation can check its HKDF, nonce and AEAD calls one by one."""
    ah, ap = hello_payload(auth=1), accept_payload()
    key = crypto.session_key(PSK, EDGE_NONCE, FOG_NONCE, ah, ap)
    s = crypto.Sealer(key)
    return {"psk": PSK.hex(), "edge_nonce": EDGE_NONCE.hex(), "fog_nonce": FOG_NONCE.hex(),
            "hello_payload": ah.hex(), "accept_payload": ap.hex(),
            "hkdf_info": (b"branchguard v1" + __import__("hashlib").sha256(ah + ap).digest()
                          ).hex(),
            "hkdf_salt": (EDGE_NONCE + FOG_NONCE).hex(), "session_key": key.hex(),
            "trunk_1_plaintext": (b"\1" * T_BYTES).hex(),
            "trunk_1_nonce": crypto.nonce(crypto.EDGE_TO_FOG, 1).hex(),
            "trunk_1_message": sealed(s, crypto.EDGE_TO_FOG, 4, 1, b"\1" * T_BYTES).hex()}


def document() -> dict:
    return {"protocol": "branchguard", "version": 1, "revision": REVISION,
            "spec": "docs/protocol.md",
            "fog_serves": {"fingerprint": FP.hex(), "branches": N, "trunk_shape": T_SHAPE,
                           "branch_shape": B_SHAPE, "max_payload": MAX_PAYLOAD},
            "edge_hello": {"fingerprint": FP.hex(), "branches": N, "trunk_shape": T_SHAPE,
                           "branch_shape": B_SHAPE, "edge_nonce": EDGE_NONCE.hex(),
                           "name": "drone-1", "max_payload": MAX_PAYLOAD},
            "fog_nonce": FOG_NONCE.hex(), "psk": PSK.hex(),
            "derivation": derivation(), "vectors": vectors()}


# ---- the runner: this implementation against a vector file --------------------------------

_OUTCOMES = {Trunk: lambda e: f"trunk {e.seq}", Branches: lambda e: f"branches {e.seq}",
             Decline: lambda e: f"decline {e.seq} {e.code} {e.retry_after_ms}",
             Close: lambda e: f"close {e.code}",
             Refuse: lambda e: f"refuse {e.code}", Error: lambda e: f"peer-error {e.code}",
             ProtocolViolation: lambda e: f"error {e.code}",
             ConnectionClosed: lambda e: "closed", Accept: lambda e: "accept"}


def run_vector(doc: dict, vec: dict, chunk: int = 0) -> list[str]:
    """The outcomes of this implementation on ``vec`` (input fed whole, or ``chunk`` bytes at
    a time), in the vector format."""
    key = bytes.fromhex(doc["psk"]) if vec["auth"] else None
    data = bytes.fromhex(vec["input"])
    fs = doc["fog_serves"]
    out: list[str] = []
    if vec["receiver"] == "fog":
        conn = Connection(Role.FOG, fs["max_payload"], key)
        offer = Offer(bytes.fromhex(fs["fingerprint"]), fs["branches"], tuple(fs["trunk_shape"]),
                      tuple(fs["branch_shape"]), vec["auth"], fs["max_payload"])
    else:
        eh = doc["edge_hello"]
        conn = Connection(Role.EDGE, eh["max_payload"], key)
        conn.send(Hello(bytes.fromhex(eh["fingerprint"]), eh["branches"], tuple(eh["trunk_shape"]),
                        tuple(eh["branch_shape"]), int(vec["auth"]), bytes.fromhex(
                            eh["edge_nonce"]), eh["name"]))
    pieces = [data] if not chunk else [data[i:i + chunk] for i in range(0, len(data), chunk)]
    for piece in [*pieces, b""]:
        conn.receive_data(piece)
        while (ev := conn.next_event()) is not NEED_DATA:
            if isinstance(ev, Hello):
                refuse = refusal(ev, offer)
                if refuse:
                    out.append(f"refuse {refuse.code}")
                    return out
                conn.send(Accept(offer.fingerprint, offer.branches, bytes.fromhex(
                    doc["fog_nonce"])))
                out.append("accept")
                continue
            if isinstance(ev, Accept):
                for _ in range(vec.get("edge_sent_trunks", 0)):
                    conn.send(Trunk(conn.next_trunk_seq, bytes(conn.trunk_bytes)))
            out.append(_OUTCOMES[type(ev)](ev))
            if isinstance(ev, (ProtocolViolation, ConnectionClosed)):
                return out
    return out


def check(doc: dict) -> list[str]:
    """Names of the vectors this implementation fails (fed whole and byte by byte)."""
    failed = []
    for vec in doc["vectors"]:
        for chunk in (0, 1):
            if run_vector(doc, vec, chunk) != vec["expect"]:
                failed.append(f"{vec['name']} (chunk {chunk or 'whole'}): got "
                              f"{run_vector(doc, vec, chunk)}, expected {vec['expect']}")
    return failed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the vector file here")
    ap.add_argument("--check", help="run this implementation against a vector file")
    args = ap.parse_args()
    if args.out:
        with open(args.out, "w") as f:
            json.dump(document(), f, indent=1)
            f.write("\n")
    if args.check:
        with open(args.check) as f:
            failed = check(json.load(f))
        print("\n".join(failed) or "every vector passes")
        sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
