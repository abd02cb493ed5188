"""Golden vectors: (layer, input, expected output) cases computed by the reference backend.

A port (C, GPU, another language) proves itself by reproducing every case bit for bit.
Each case is one ``.bgm``-encoded single-stage model plus ``input`` and ``expected`` arrays
in a ``.npz`` beside it.

    python -m branchguard.engine.golden --out tests/engine/golden
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from branchguard.engine import reference
from branchguard.engine.fileformat import load_model, save_model
from branchguard.engine.model import IntegerModel
from branchguard.engine.ops import Conv, Flatten, GlobalAvgPool, Linear, MaxPool, Residual, Stage


def _rq(rng, c):
    return rng.integers(2**29, 2**31, c, dtype=np.int64), rng.integers(24, 34, c, dtype=np.int64)


def _conv(rng, cin, cout, k, stride=1, groups=1, lo=-128):
    w = rng.integers(-127, 128, (cout, cin // groups, k, k)).astype(np.int8)
    return Conv(w, rng.integers(-2**16, 2**16, cout).astype(np.int32), *_rq(rng, cout), stride,
                k // 2, groups, lo, 127)


def cases() -> dict[str, tuple[tuple, np.ndarray]]:
    """Named (ops, input) cases covering every op kind, rounding ties and saturation."""
    rng = np.random.default_rng(20230101)
    x = rng.integers(-128, 128, (2, 8, 9, 11)).astype(np.int8)
    body = (_conv(rng, 8, 16, 1, lo=0), _conv(rng, 16, 16, 3, groups=16, lo=0),
            _conv(rng, 16, 8, 1))
    lin = Linear(rng.integers(-127, 128, (4, 8)).astype(np.int8),
                 rng.integers(-999, 999, 4).astype(np.int32), requant=False)
    hidden = Linear(rng.integers(-127, 128, (6, 8 * 4 * 5)).astype(np.int8),
                    rng.integers(-999, 999, 6).astype(np.int32), *_rq(rng, 6))
    ties = Conv(np.ones((1, 1, 1, 1), np.int8), np.zeros(1, np.int32),
                np.array([2**30]), np.array([31]))  # multiply by exactly 0.5: every odd input ties
    return {
        "conv3x3_s1": ((_conv(rng, 8, 12, 3),), x),
        "conv5x5_s2_relu": ((_conv(rng, 8, 6, 5, stride=2, lo=0),), x),
        "pointwise_relu6": ((_conv(rng, 8, 24, 1, lo=0),), x),
        "depthwise_s2": ((_conv(rng, 8, 8, 3, stride=2, groups=8, lo=0),), x),
        "grouped_pointwise": ((_conv(rng, 8, 12, 1, groups=4),), x),
        "residual_block": ((Residual(body, *_rq(rng, 8)[:1], *_rq(rng, 8)),), x),
        "maxpool_gap": ((MaxPool(2, 2), GlobalAvgPool(*_rq(rng, 8))), x),
        "gap_linear_final": ((GlobalAvgPool(*_rq(rng, 8)), lin), x),
        "maxpool_flatten_linear": ((MaxPool(2, 2), Flatten(), hidden), x),
        "rounding_ties": ((ties,), np.arange(-128, 128, dtype=np.int8).reshape(1, 1, 16, 16)),
        # a 3 x 3 depthwise layer of 64 + 8 channels after a ReLU: the kernels that pair taps
        # (spec section 9), a whole block of 64 channels and a partial one
        "depthwise_wide_relu": ((_conv(rng, 8, 72, 1, lo=0),
                                 _conv(rng, 72, 72, 3, groups=72, lo=0)), x),
    }


def _tiny_conv(rng, cin, cout, k, stride, groups=1, lo=-128):
    w = rng.integers(-127, 128, (cout, cin // groups, k, k)).astype(np.int8)
    return Conv(w, rng.integers(-999, 999, cout).astype(np.int32),
                rng.integers(2**29, 2**31, cout, dtype=np.int64),
                rng.integers(24, 30, cout, dtype=np.int64), stride, k // 2, groups, lo, 127)


def tiny_split_model(branches: int = 2, seed: int = 0):
    """A split model of a few hundred weights on the real 96x160 input: trunk, N branches,
    head and fallback, each one or two layers, so a frame costs well under a millisecond
    (tests, benchmarks/soak.py)."""
    rng = np.random.default_rng(seed)

    def rq(c):
        return (rng.integers(2**29, 2**31, c, dtype=np.int64),
                rng.integers(24, 30, c, dtype=np.int64))

    def final(cin):
        return Linear(rng.integers(-127, 128, (4, cin)).astype(np.int8),
                      rng.integers(-999, 999, 4).astype(np.int32), requant=False)

    trunk = Stage((_tiny_conv(rng, 1, 2, 3, 8, lo=0),), (1, 96, 160), (2, 12, 20))
    branch = [Stage((_tiny_conv(rng, 2, 2, 3, 4),), (2, 12, 20), (2, 3, 5))
              for _ in range(branches)]
    head = Stage((GlobalAvgPool(*rq(2 * branches)), final(2 * branches)),
                 (2 * branches, 3, 5), (4,), "int32")
    fallback = Stage((_tiny_conv(rng, 1, 2, 3, 8, lo=0), GlobalAvgPool(*rq(2)), final(2)),
                     (1, 96, 160), (4,), "int32")
    return IntegerModel({"tiny": branches}, trunk, branch, head, np.full(4, 1e-3), fallback,
                        np.full(4, 1e-3), extra={"seed": seed})


def _as_model(ops: tuple, x: np.ndarray) -> IntegerModel:
    y = reference.run_ops(ops, x)
    stage = Stage(ops, x.shape[1:], y.shape[1:], str(y.dtype))
    return IntegerModel(config={"golden": True}, trunk=stage, branches=[stage], head=stage,
                        head_scale=np.ones(1))


def write(out: str) -> list[str]:
    os.makedirs(out, exist_ok=True)
    names = []
    for name, (ops, x) in cases().items():
        save_model(_as_model(ops, x), os.path.join(out, f"{name}.bgm"))
        np.savez(os.path.join(out, f"{name}.npz"), input=x, expected=reference.run_ops(ops, x))
        names.append(name)
    return names


def load(out: str, name: str) -> tuple[Stage, np.ndarray, np.ndarray]:
    model = load_model(os.path.join(out, f"{name}.bgm"))
    with np.load(os.path.join(out, f"{name}.npz")) as f:
        return model.trunk, f["input"], f["expected"]


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="tests/engine/golden")
    print("\n".join(write(ap.parse_args().out)))
