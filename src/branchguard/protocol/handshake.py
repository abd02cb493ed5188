"""The fog's answer to a well-formed HELLO: accept, or refuse naming every difference
(docs/protocol.md section 3)."""

from __future__ import annotations

from dataclasses import dataclass
from math import prod

from branchguard.protocol.connection import MAX_DIM
from branchguard.protocol.events import Code, Hello, Refuse


@dataclass(frozen=True)
class Offer:
    """What a fog serves: the model's fingerprint, branch count N and tensor shapes, whether
    it requires authenticated mode, and its payload limit."""

    fingerprint: bytes
    branches: int
    trunk_shape: tuple[int, int, int]
    branch_shape: tuple[int, int, int]
    auth: bool
    max_payload: int

    @classmethod
    def for_model(cls, model, auth: bool, max_payload: int) -> Offer:
        """The offer of an ``engine.IntegerModel``: N and both shapes from its header."""
        return cls(bytes.fromhex(model.fingerprint), model.num_branches,
                   tuple(model.trunk.out_shape), tuple(model.branches[0].out_shape), auth,
                   max_payload)


def _shape(s) -> str:
    return "x".join(str(d) for d in s)


def refusal(h: Hello, offer: Offer) -> Refuse | None:
    """None to accept ``h``; otherwise a REFUSE whose code is the lowest of the differences
    found and whose reason names every one of them."""
    found: list[tuple[int, str]] = []
    dims = (*h.trunk_shape, *h.branch_shape)
    if not 1 <= h.branches <= MAX_DIM:
        found.append((Code.SHAPE_MISMATCH, f"branch count N={h.branches} is outside 1..{MAX_DIM}"))
    if any(not 1 <= d <= MAX_DIM for d in dims):
        found.append((Code.SHAPE_MISMATCH, f"tensor shapes T={_shape(h.trunk_shape)} "
                                           f"B={_shape(h.branch_shape)} have a dimension "
                                           f"outside 1..{MAX_DIM}"))
    trunk_bytes, branches_bytes = prod(h.trunk_shape), 4 + h.branches * prod(h.branch_shape)
    if max(trunk_bytes, branches_bytes) > offer.max_payload:
        found.append((Code.SHAPE_MISMATCH, f"the tensors need {max(trunk_bytes, branches_bytes)}"
                                           f"-byte payloads, over this fog's "
                                           f"{offer.max_payload}-byte limit"))
    if h.fingerprint != offer.fingerprint:
        found.append((Code.FINGERPRINT_MISMATCH,
                      f"model fingerprint mismatch: edge has {h.fingerprint.hex()[:16]}..., "
                      f"fog serves {offer.fingerprint.hex()[:16]}..."))
    if h.branches != offer.branches:
        found.append((Code.SHAPE_MISMATCH, f"branch count mismatch: edge N={h.branches}, fog "
                                           f"N={offer.branches}"))
    if tuple(h.trunk_shape) != tuple(offer.trunk_shape):
        found.append((Code.SHAPE_MISMATCH, f"trunk shape mismatch: edge {_shape(h.trunk_shape)}, "
                                           f"fog {_shape(offer.trunk_shape)}"))
    if tuple(h.branch_shape) != tuple(offer.branch_shape):
        found.append((Code.SHAPE_MISMATCH, f"branch shape mismatch: edge "
                                           f"{_shape(h.branch_shape)}, fog "
                                           f"{_shape(offer.branch_shape)}"))
    if h.auth not in (0, 1):
        found.append((Code.AUTH_MISMATCH, f"unknown auth mode {h.auth} (0 plain, "
                                          f"1 authenticated)"))
    elif h.auth and not offer.auth:
        found.append((Code.AUTH_MISMATCH, "edge asks for authenticated mode; this fog has no "
                                          "key (--key-file)"))
    elif not h.auth and offer.auth:
        found.append((Code.AUTH_MISMATCH, "this fog requires authenticated mode; start the "
                                          "edge with --key-file"))
    if not found:
        return None
    return Refuse(min(code for code, _ in found), "; ".join(text for _, text in found))
