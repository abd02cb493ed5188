"""Authenticated mode: HKDF session keys and ChaCha20-Poly1305 sealing (docs/protocol.md s. 6).

``cryptography`` is imported only when authenticated mode is used.
"""

from __future__ import annotations

import hashlib
import os
import string

from branchguard.errors import BranchguardError

KEY_BYTES = 32
TAG_BYTES = 16
EDGE_TO_FOG, FOG_TO_EDGE = 0, 1


def session_key(psk: bytes, edge_nonce: bytes, fog_nonce: bytes, hello_payload: bytes,
                accept_payload: bytes) -> bytes:
    from cryptography.hazmat.primitives import hashes
    from cryptography.hazmat.primitives.kdf.hkdf import HKDF

    info = b"branchguard v1" + hashlib.sha256(hello_payload + accept_payload).digest()
    return HKDF(hashes.SHA256(), KEY_BYTES, edge_nonce + fog_nonce, info).derive(psk)


def nonce(direction: int, seq: int) -> bytes:
    return bytes([direction, 0, 0, 0]) + seq.to_bytes(8, "little")


class Sealer:
    def __init__(self, key: bytes):
        from cryptography.hazmat.primitives.ciphers.aead import ChaCha20Poly1305

        self.aead = ChaCha20Poly1305(key)

    def seal(self, direction: int, seq: int, plaintext: bytes, header: bytes) -> bytes:
        return self.aead.encrypt(nonce(direction, seq), plaintext, header)

    def open(self, direction: int, seq: int, ciphertext: bytes, header: bytes) -> bytes | None:
        from cryptography.exceptions import InvalidTag

        try:
            return self.aead.decrypt(nonce(direction, seq), ciphertext, header)
        except InvalidTag:
            return None


def load_key(path: str) -> bytes:
    """A pre-shared key file: 64 hexadecimal digits (32 bytes), either case; ASCII whitespace
    anywhere (a trailing newline, spaces between groups) is ignored (docs/protocol.md s. 6)."""
    try:
        with open(path, "rb") as f:
            raw = f.read(4096)
    except OSError as exc:
        raise BranchguardError(f"{path}: cannot read key file ({exc.strerror})") from None
    return parse_key(raw, path)


def parse_key(raw: bytes, path: str = "<key>") -> bytes:
    """The bytes of a key file (load_key) -> the key; BranchguardError naming the problem."""
    text = b"".join(raw.split())  # bytes.split() splits on ASCII whitespace only
    if not text.isascii() or not all(chr(c) in string.hexdigits for c in text):
        raise BranchguardError(f"{path}: a key file holds 64 hexadecimal digits (0-9, a-f), "
                               f"found other bytes") from None
    if len(text) != 2 * KEY_BYTES:
        raise BranchguardError(f"{path}: key file has {len(text)} hexadecimal digits, "
                               f"expected {2 * KEY_BYTES} ({KEY_BYTES} bytes)")
    return bytes.fromhex(text.decode())


def write_key(path: str) -> None:
    import secrets

    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(secrets.token_hex(KEY_BYTES) + "\n")
