"""Shape inference and attribute checks for the integer ops (docs/integer-spec.md sections
4-7 and 10): what each op makes of its input shape, without running anything.

Every backend and the file reader rely on these rules; a violation raises BranchguardError
naming the op and the problem.
"""

from __future__ import annotations

from math import prod

from branchguard.engine.ops import Conv, Flatten, GlobalAvgPool, Linear, MaxPool, Residual
from branchguard.errors import BranchguardError


def conv_output(size: int, kernel: int, stride: int, padding: int) -> int:
    """Output length of a convolution or pooling window along one axis (spec section 4/6)."""
    return (size + 2 * padding - kernel) // stride + 1


def _vector(name: str, a, length: int, where: str) -> None:
    if a is None or a.shape != (length,):
        got = None if a is None else tuple(a.shape)
        raise BranchguardError(f"{where}: {name} must have shape ({length},), got {got}")


def _clamp(op, where: str) -> None:
    if not -128 <= op.lo <= op.hi <= 127:
        raise BranchguardError(f"{where}: lo {op.lo} and hi {op.hi} must satisfy "
                               f"-128 <= lo <= hi <= 127")


def op_output(op, shape: tuple[int, ...], where: str = "op") -> tuple[int, ...]:
    """The per-sample output shape of ``op`` on an input of per-sample ``shape``."""
    if isinstance(op, Conv):
        if len(shape) != 3:
            raise BranchguardError(f"{where}: conv needs a (C, H, W) input, got {shape}")
        c, h, w = shape
        if op.weight.ndim != 4:
            raise BranchguardError(f"{where}: conv weight must be 4-D (Cout, Cin/g, kh, kw)")
        cout, cg, kh, kw = op.weight.shape
        if op.stride < 1 or op.padding < 0 or op.groups < 1:
            raise BranchguardError(f"{where}: stride >= 1, padding >= 0 and groups >= 1 "
                                   f"(got {op.stride}, {op.padding}, {op.groups})")
        if c % op.groups or cout % op.groups or cg * op.groups != c:
            raise BranchguardError(f"{where}: weight {tuple(op.weight.shape)} with groups "
                                   f"{op.groups} does not fit {c} input channels")
        for name in ("bias", "mult", "shift"):
            _vector(name, getattr(op, name), cout, where)
        _clamp(op, where)
        ho, wo = conv_output(h, kh, op.stride, op.padding), conv_output(w, kw, op.stride,
                                                                         op.padding)
        if ho < 1 or wo < 1:
            raise BranchguardError(f"{where}: a {kh}x{kw} kernel does not fit a {h}x{w} input "
                                   f"with padding {op.padding}")
        return cout, ho, wo
    if isinstance(op, Residual):
        if any(isinstance(b, Residual) for b in op.body):
            raise BranchguardError(f"{where}: a residual body cannot hold a residual")
        out = stage_output(op.body, shape, f"{where} body")
        if out != tuple(shape):
            raise BranchguardError(f"{where}: the body makes {out} from {tuple(shape)}; a "
                                   f"residual add needs the same shape")
        for name in ("mult_x", "mult_body", "shift"):
            _vector(name, getattr(op, name), shape[0], where)
        return tuple(shape)
    if isinstance(op, MaxPool):
        if len(shape) != 3:
            raise BranchguardError(f"{where}: maxpool needs a (C, H, W) input, got {shape}")
        if op.kernel < 1 or op.stride < 1:
            raise BranchguardError(f"{where}: maxpool kernel and stride must be >= 1")
        c, h, w = shape
        if h < op.kernel or w < op.kernel:
            raise BranchguardError(f"{where}: a {op.kernel}x{op.kernel} window does not fit "
                                   f"{h}x{w}")
        return c, conv_output(h, op.kernel, op.stride, 0), conv_output(w, op.kernel, op.stride,
                                                                        0)
    if isinstance(op, GlobalAvgPool):
        if len(shape) != 3:
            raise BranchguardError(f"{where}: gap needs a (C, H, W) input, got {shape}")
        _vector("mult", op.mult, shape[0], where)
        _vector("shift", op.shift, shape[0], where)
        return (shape[0],)
    if isinstance(op, Flatten):
        return (prod(shape),)
    if isinstance(op, Linear):
        if len(shape) != 1:
            raise BranchguardError(f"{where}: linear needs a flat input (flatten or gap first), "
                                   f"got {shape}")
        if op.weight.ndim != 2 or op.weight.shape[1] != shape[0]:
            raise BranchguardError(f"{where}: weight {tuple(op.weight.shape)} does not take "
                                   f"{shape[0]} inputs")
        out = op.weight.shape[0]
        _vector("bias", op.bias, out, where)
        if op.requant:
            _vector("mult", op.mult, out, where)
            _vector("shift", op.shift, out, where)
            _clamp(op, where)
        return (out,)
    raise BranchguardError(f"{where}: unknown op {type(op).__name__}")


def stage_output(ops, in_shape: tuple[int, ...], where: str = "stage") -> tuple[int, ...]:
    shape = tuple(in_shape)
    for i, op in enumerate(ops):
        shape = op_output(op, shape, f"{where} op {i} ({type(op).__name__})")
    return shape
