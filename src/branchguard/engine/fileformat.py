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
    walk,
)
from branchguard.engine.shapes import stage_output
from branchguard.errors import BranchguardError

MAGIC = b"BGMODEL\0"
VERSION = 1          # heads of 4 outputs (x, y, z, phi), and every test-vector file
VISIBILITY_VERSION = 2  # the same format; the head's 5th output is "subject in view"
VERSIONS = (VERSION, VISIBILITY_VERSION)


def version_of(model: IntegerModel) -> int:
    """The version a model is written with: 2 exactly when its head has 5 outputs."""
    return VISIBILITY_VERSION if tuple(model.head.out_shape) == (5,) else VERSION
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
        "format": "branchguard-model", "version": version_of(model), "config": model.config,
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
        f.write(MAGIC + struct.pack("<II", version_of(model), len(hbytes)) + hbytes
                + bytes.fromhex(fp))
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
    if version not in VERSIONS:
        raise _fail(path, f"model file version {version} is not supported (this branchguard "
                          f"reads versions {VERSION} and {VISIBILITY_VERSION})")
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
    if isinstance(header, dict) and header.get("version") in VERSIONS \
            and header["version"] != version:
        raise _fail(path, f"malformed model file: the file says version {version}, its header "
                          f"{header['version']}")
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


_TOP_KEYS = {"format", "version", "config", "trunk", "branches", "head", "head_scale",
             "fallback", "fallback_scale", "extra"}
_STAGE_KEYS = {"ops", "in_shape", "out_shape", "out_dtype"}
_TENSOR_KEYS = {"dtype", "shape", "offset", "nbytes"}


def _keys(d, expected: set, what: str) -> None:
    if not isinstance(d, dict):
        raise ValueError(f"{what} must be a JSON object")
    if set(d) != expected:
        missing, unknown = sorted(expected - set(d)), sorted(set(d) - expected)
        raise ValueError(f"{what} has " + "; ".join(
            x for x in (f"missing keys {missing}" if missing else "",
                        f"unknown keys {unknown}" if unknown else "") if x))


def _int(d: dict, name: str, what: str) -> int:
    v = d[name]
    if not isinstance(v, int) or isinstance(v, bool):
        raise ValueError(f"{what}: {name} must be an integer, got {v!r}")
    return v


class _Tensors:
    """Reads tensor entries and remembers their byte ranges, which must tile the data."""

    def __init__(self, data: bytes):
        self.data, self.ranges = data, []

    def read(self, ref: dict, expected: str | None, what: str) -> np.ndarray:
        _keys(ref, _TENSOR_KEYS, f"{what} tensor entry")
        dtype = ref["dtype"]
        if dtype not in _DTYPES or (expected and dtype != expected):
            raise ValueError(f"{what}: tensor dtype {dtype!r} where "
                             f"{expected or 'a known dtype'} is required")
        if not isinstance(ref["shape"], list) or not all(
                isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in ref["shape"]):
            raise ValueError(f"{what}: tensor shape must be a list of integers >= 0, got "
                             f"{ref['shape']!r}")
        shape = tuple(ref["shape"])
        itemsize = np.dtype(_DTYPES[dtype]).itemsize
        nbytes, offset = _int(ref, "nbytes", what), _int(ref, "offset", what)
        if nbytes != int(np.prod(shape, dtype=np.int64)) * itemsize:
            raise ValueError(f"{what}: a tensor of shape {shape} cannot hold {nbytes} bytes")
        if offset < 0 or offset + nbytes > len(self.data):
            raise ValueError(f"{what}: tensor data outside the file")
        self.ranges.append((offset, nbytes, what))
        return np.frombuffer(self.data, np.dtype(_DTYPES[dtype]).newbyteorder("<"),
                             count=nbytes // itemsize, offset=offset).reshape(shape).astype(
            _DTYPES[dtype])

    def check_tiling(self) -> None:
        """Tensors may not overlap, and together cover the data exactly (no gap, no
        trailing bytes): every byte the fingerprint covers is one tensor's."""
        end, last = 0, "the start of the tensor data"
        for offset, nbytes, what in sorted(self.ranges):
            if offset < end:
                raise ValueError(f"tensors overlap: {what} starts at byte {offset}, inside "
                                 f"{last}")
            if offset > end:
                raise ValueError(f"{offset - end} bytes of tensor data at offset {end} belong "
                                 f"to no tensor")
            end, last = offset + nbytes, what
        if end != len(self.data):
            raise ValueError(f"{len(self.data) - end} trailing bytes after the last tensor")


def _decode_ops(items: list, tensors: _Tensors, where: str) -> tuple:
    if not isinstance(items, list):
        raise ValueError(f"{where}: ops must be a list")
    ops = []
    for i, d in enumerate(items):
        what = f"{where} op {i}"
        if not isinstance(d, dict) or d.get("op") not in _OPS:
            raise ValueError(f"{what}: unknown op {d.get('op') if isinstance(d, dict) else d!r}")
        kind = d["op"]
        what = f"{where} op {i} ({kind})"
        expected = {"op", *_INTS[kind], *_ARRAYS[kind]} | (
            {"requant"} if kind == "linear" else set()) | ({"body"} if kind == "residual"
                                                          else set())
        _keys(d, expected, what)
        kwargs = {name: _int(d, name, what) for name in _INTS[kind]}
        if kind == "linear":
            if not isinstance(d["requant"], bool):
                raise ValueError(f"{what}: requant must be true or false")
            kwargs["requant"] = d["requant"]
        for name in _ARRAYS[kind]:
            final = kind == "linear" and not kwargs["requant"] and name in ("mult", "shift")
            if final:
                if d[name] is not None:
                    raise ValueError(f"{what}: a final linear layer (requant false) has "
                                     f"{name} null")
                kwargs[name] = None
            else:
                kwargs[name] = tensors.read(d[name], _EXPECTED_DTYPE[name], f"{what} {name}")
        if "weight" in kwargs and kwargs["weight"].size and kwargs["weight"].min() < -127:
            raise ValueError(f"{what}: weight -128 found; weights are -127..127 "
                             f"(docs/integer-spec.md section 2)")
        if kind == "residual":
            kwargs["body"] = _decode_ops(d["body"], tensors, f"{what} body")
        ops.append(_OPS[kind](**kwargs))
    return tuple(ops)


def _decode_stage(d: dict, tensors: _Tensors, name: str) -> Stage:
    _keys(d, _STAGE_KEYS, f"stage {name}")
    for key in ("in_shape", "out_shape"):
        if not isinstance(d[key], list) or not d[key] or not all(
                isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in d[key]):
            raise ValueError(f"stage {name}: {key} must be a list of integers >= 1")
    ops = _decode_ops(d["ops"], tensors, f"stage {name}")
    final = [isinstance(op, Linear) and not op.requant for op in walk(ops)]
    if any(final[:-1]) or (final and final[-1] and not isinstance(ops[-1], Linear)):
        raise ValueError(f"stage {name}: a final linear layer (requant false) must be the "
                         f"stage's last op")
    want = "int32" if final and final[-1] else "int8"
    if d["out_dtype"] != want:
        raise ValueError(f"stage {name}: out_dtype is {d['out_dtype']!r}, its last op makes "
                         f"{want}")
    stage = Stage(ops, tuple(d["in_shape"]), tuple(d["out_shape"]), d["out_dtype"])
    _check_shapes(stage, name)
    return stage


def _check_shapes(stage: Stage, name: str) -> None:
    """Shape inference (engine/shapes.py): inconsistent shapes fail here, not in flight."""
    out = stage_output(stage.ops, stage.in_shape, f"stage {name}")
    if out != tuple(stage.out_shape):
        raise BranchguardError(f"stage {name}: its ops make {out}, the header says "
                               f"{tuple(stage.out_shape)}")


def _decode(h: dict, data: bytes) -> IntegerModel:
    if not isinstance(h, dict) or h.get("format") != "branchguard-model":
        raise ValueError("header is not a branchguard model header (format "
                         "'branchguard-model')")
    if h.get("version") not in VERSIONS or isinstance(h.get("version"), bool):
        raise BranchguardError(f"model header version {h.get('version')!r} is not supported "
                               f"(this branchguard reads versions {VERSION} and "
                               f"{VISIBILITY_VERSION})")
    _keys(h, _TOP_KEYS, "header")
    if not isinstance(h["branches"], list) or not h["branches"]:
        raise ValueError("model has no branches")
    if not isinstance(h["config"], dict) or not isinstance(h["extra"], dict):
        raise ValueError("config and extra must be JSON objects")
    if (h["fallback"] is None) != (h["fallback_scale"] is None):
        raise ValueError("fallback and fallback_scale are both present or both null")
    tensors = _Tensors(data)
    parts = dict(
        config=h["config"], trunk=_decode_stage(h["trunk"], tensors, "trunk"),
        branches=[_decode_stage(b, tensors, f"branch {i}") for i, b in enumerate(h["branches"])],
        head=_decode_stage(h["head"], tensors, "head"),
        head_scale=tensors.read(h["head_scale"], "float64", "head_scale"),
        fallback=_decode_stage(h["fallback"], tensors, "fallback") if h["fallback"] else None,
        fallback_scale=tensors.read(h["fallback_scale"], "float64", "fallback_scale")
        if h["fallback"] else None,
        extra=h["extra"])
    tensors.check_tiling()  # before any value is trusted
    if h["version"] == VISIBILITY_VERSION and (
            tuple(parts["head"].out_shape) != (5,)
            or (parts["fallback"] is not None and tuple(parts["fallback"].out_shape) != (5,))):
        raise ValueError("a version 2 model's head and fallback have 5 outputs (x, y, z, phi, "
                         "subject in view)")
    return IntegerModel(**parts)
