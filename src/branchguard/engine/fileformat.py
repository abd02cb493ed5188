"""The .bgm model file: magic, version, canonical JSON header, SHA-256, tensor data.

Layout and checks are specified in docs/integer-spec.md section 10. Loading never executes
anything from the file, and every inconsistency is reported as a BranchguardError.
"""

from __future__ import annotations

import hashlib
import json
import struct

import numpy as np

from branchguard.engine.model import IntegerModel
from branchguard.engine.ops import (
    Conv,
    Flatten,
    GlobalAvgPool,
    Linear,
    MaxPool,
    Residual,
    Stage,
)
from branchguard.errors import BranchguardError

MAGIC = b"BGMODEL\0"
VERSION = 1
MAX_HEADER = 16 * 2**20
_DTYPES = {"int8": np.int8, "int32": np.int32, "int64": np.int64, "float64": np.float64}
_OPS = {"conv": Conv, "residual": Residual, "maxpool": MaxPool, "gap": GlobalAvgPool,
        "flatten": Flatten, "linear": Linear}
_OP_NAMES = {v: k for k, v in _OPS.items()}
_ARRAYS = {"conv": ("weight", "bias", "mult", "shift"),
           "residual": ("mult_x", "mult_body", "shift"), "gap": ("mult", "shift"),
           "linear": ("weight", "bias", "mult", "shift"),
           "maxpool": (), "flatten": ()}
_EXPECTED_DTYPE = {"weight": "int8", "bias": "int32", "mult": "int64", "shift": "int64",
                   "mult_x": "int64", "mult_body": "int64"}
_INTS = {"conv": ("stride", "padding", "groups", "lo", "hi"), "maxpool": ("kernel", "stride"),
         "linear": ("lo", "hi"), "residual": (), "gap": (), "flatten": ()}


class _Writer:
    def __init__(self) -> None:
        self.chunks: list[bytes] = []
        self.offset = 0

    def tensor(self, a: np.ndarray) -> dict:
        a = np.ascontiguousarray(a)
        name = next(k for k, v in _DTYPES.items() if v == a.dtype.type)
        data = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
        ref = {"dtype": name, "shape": list(a.shape), "offset": self.offset, "nbytes": len(data)}
        self.chunks.append(data)
        self.offset += len(data)
        return ref


def _encode_ops(ops, w: _Writer) -> list:
    out = []
    for op in ops:
        kind = _OP_NAMES[type(op)]
        d: dict = {"op": kind}
        for name in _INTS[kind]:
            d[name] = int(getattr(op, name))
        for name in _ARRAYS[kind]:
            value = getattr(op, name)
            d[name] = None if value is None else w.tensor(value)
        if kind == "linear":
            d["requant"] = bool(op.requant)
        if kind == "residual":
            d["body"] = _encode_ops(op.body, w)
        out.append(d)
    return out


def _encode_stage(s: Stage, w: _Writer) -> dict:
    return {"ops": _encode_ops(s.ops, w), "in_shape": list(s.in_shape),
            "out_shape": list(s.out_shape), "out_dtype": s.out_dtype}


def encode(model: IntegerModel) -> tuple[bytes, bytes, str]:
    """(header bytes, tensor data, fingerprint hex) in canonical form."""
    w = _Writer()
    header = {
        "format": "branchguard-model", "version": VERSION, "config": model.config,
        "trunk": _encode_stage(model.trunk, w),
        "branches": [_encode_stage(b, w) for b in model.branches],
        "head": _encode_stage(model.head, w), "head_scale": w.tensor(model.head_scale),
        "fallback": _encode_stage(model.fallback, w) if model.fallback else None,
        "fallback_scale": w.tensor(model.fallback_scale) if model.fallback else None,
        "extra": model.extra,
    }
    hbytes = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
    data = b"".join(w.chunks)
    return hbytes, data, hashlib.sha256(hbytes + data).hexdigest()


def save_model(model: IntegerModel, path: str) -> str:
    """Write ``model`` to ``path`` (atomically); returns and sets its fingerprint."""
    import os

    hbytes, data, fp = encode(model)
    tmp = path + ".partial"
    with open(tmp, "wb") as f:
        f.write(MAGIC + struct.pack("<II", VERSION, len(hbytes)) + hbytes + bytes.fromhex(fp))
        f.write(data)
    os.replace(tmp, path)
    model.fingerprint = fp
    return fp


def _fail(path: str, why: str) -> BranchguardError:
    return BranchguardError(f"{path}: {why}")


def load_model(path: str) -> IntegerModel:
    """Read and fully check a .bgm file; errors name the problem."""
    try:
        with open(path, "rb") as f:
            blob = f.read()
    except OSError as exc:
        raise _fail(path, f"cannot read model file ({exc.strerror})") from None
    return parse_model(blob, path)


def parse_model(blob: bytes, path: str = "<bytes>") -> IntegerModel:
    if len(blob) < 16 or blob[:8] != MAGIC:
        raise _fail(path, "not a branchguard model file (bad magic; expected a .bgm file)")
    version, hlen = struct.unpack_from("<II", blob, 8)
    if version != VERSION:
        raise _fail(path, f"model file version {version} is not supported (this branchguard "
                          f"reads version {VERSION})")
    if hlen > MAX_HEADER or 16 + hlen + 32 > len(blob):
        raise _fail(path, f"truncated model file: header of {hlen} bytes does not fit in "
                          f"{len(blob)} bytes")
    hbytes = blob[16:16 + hlen]
    stored_fp = blob[16 + hlen:16 + hlen + 32].hex()
    data = blob[16 + hlen + 32:]
    actual = hashlib.sha256(hbytes + data).hexdigest()
    try:
        header = json.loads(hbytes)
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise _fail(path, "corrupted model file: header is not valid JSON") from None
    if actual != stored_fp:
        expected = _expected_data_size(header)
        if expected is not None and expected != len(data):
            raise _fail(path, f"truncated or padded model file: {len(data)} bytes of tensor "
                              f"data, header describes {expected}")
        raise _fail(path, "corrupted model file: SHA-256 fingerprint does not match contents")
    try:
        model = _decode(header, data)
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        if isinstance(exc, BranchguardError):
            raise
        raise _fail(path, f"malformed model file ({type(exc).__name__}: {exc})") from None
    model.fingerprint = actual
    return model


def _expected_data_size(header) -> int | None:
    total = 0

    def visit(node):
        nonlocal total
        if isinstance(node, dict):
            if {"dtype", "shape", "offset", "nbytes"} <= set(node):
                total = max(total, int(node["offset"]) + int(node["nbytes"]))
            for v in node.values():
                visit(v)
        elif isinstance(node, list):
            for v in node:
                visit(v)
    try:
        visit(header)
    except (TypeError, ValueError):
        return None
    return total


def _tensor(ref: dict, data: bytes, expected: str | None = None) -> np.ndarray:
    dtype = ref["dtype"]
    if dtype not in _DTYPES or (expected and dtype != expected):
        raise ValueError(f"tensor dtype {dtype!r} where {expected or 'a known dtype'} is required")
    shape = tuple(int(s) for s in ref["shape"])
    if any(s < 0 for s in shape):
        raise ValueError(f"negative tensor shape {shape}")
    itemsize = np.dtype(_DTYPES[dtype]).itemsize
    nbytes, offset = int(ref["nbytes"]), int(ref["offset"])
    if nbytes != int(np.prod(shape, dtype=np.int64)) * itemsize:
        raise ValueError(f"tensor of shape {shape} cannot hold {nbytes} bytes")
    if offset < 0 or offset + nbytes > len(data):
        raise ValueError("tensor data outside the file")
    return np.frombuffer(data, np.dtype(_DTYPES[dtype]).newbyteorder("<"), count=nbytes // itemsize,
                         offset=offset).reshape(shape).astype(_DTYPES[dtype])


def _decode_ops(items: list, data: bytes) -> tuple:
    ops = []
    for d in items:
        kind = d["op"]
        if kind not in _OPS:
            raise ValueError(f"unknown op {kind!r}")
        kwargs = {name: int(d[name]) for name in _INTS[kind]}
        for name in _ARRAYS[kind]:
            kwargs[name] = None if d.get(name) is None else _tensor(d[name], data,
                                                                    _EXPECTED_DTYPE[name])
        if kind == "linear":
            kwargs["requant"] = bool(d["requant"])
        if kind == "residual":
            kwargs["body"] = _decode_ops(d["body"], data)
        ops.append(_OPS[kind](**kwargs))
    return tuple(ops)


def _decode_stage(d: dict, data: bytes) -> Stage:
    stage = Stage(_decode_ops(d["ops"], data), tuple(d["in_shape"]), tuple(d["out_shape"]),
                  d["out_dtype"])
    _check_shapes(stage)
    return stage


def _check_shapes(stage: Stage) -> None:
    """Run the stage on zeros so inconsistent shapes fail here, not in flight."""
    from branchguard.engine.fast import FastStage

    x = np.zeros((1, *stage.in_shape), np.int8)
    try:
        y = FastStage(stage)(x)
    except (ValueError, IndexError, AssertionError) as exc:
        raise ValueError(f"stage shapes are inconsistent ({exc})") from None
    if tuple(y.shape[1:]) != tuple(stage.out_shape):
        raise ValueError(f"stage produces {tuple(y.shape[1:])}, header says {stage.out_shape}")


def _decode(h: dict, data: bytes) -> IntegerModel:
    if h.get("format") != "branchguard-model":
        raise ValueError("header is not a branchguard model header")
    model = IntegerModel(
        config=h["config"], trunk=_decode_stage(h["trunk"], data),
        branches=[_decode_stage(b, data) for b in h["branches"]],
        head=_decode_stage(h["head"], data),
        head_scale=_tensor(h["head_scale"], data, "float64"),
        fallback=_decode_stage(h["fallback"], data) if h.get("fallback") else None,
        fallback_scale=_tensor(h["fallback_scale"], data, "float64") if h.get("fallback")
        else None,
        extra=h.get("extra", {}))
    if not model.branches:
        raise ValueError("model has no branches")
    return model
