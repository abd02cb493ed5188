"""Every backend reproduces the committed golden vectors bit for bit."""

import os

import numpy as np
import pytest

from branchguard.engine import reference
from branchguard.engine.fast import FastStage
from branchguard.engine.golden import cases, load

GOLDEN = os.path.join(os.path.dirname(__file__), "golden")
NAMES = sorted(cases())


def backends():
    yield "reference", lambda s, x: reference.run_stage(s, x)
    yield "fast", lambda s, x: FastStage(s)(x)
    try:
        from branchguard.engine.torch_backend import TorchStage
    except ImportError:
        return
    yield "torch", lambda s, x: TorchStage(s, "cpu")(x)
    try:
        from branchguard.engine.int8 import Int8Stage
    except ImportError:
        return
    yield "int8", lambda s, x: Int8Stage(s)(x)


@pytest.mark.parametrize("name", NAMES)
def test_golden(name):
    stage, x, expected = load(GOLDEN, name)
    for backend, run in backends():
        out = run(stage, x)
        assert out.dtype == expected.dtype, backend
        assert np.array_equal(out, expected), f"{backend} differs on {name}"


def test_golden_files_match_the_generator():
    """The committed files are what the generator produces (the spec has not drifted)."""
    for name, (ops, x) in cases().items():
        _, x_file, expected = load(GOLDEN, name)
        assert np.array_equal(x, x_file)
        assert np.array_equal(reference.run_ops(ops, x), expected)


def test_rounding_ties_go_up():
    _, x, expected = load(GOLDEN, "rounding_ties")
    # multiply by 0.5, round half up: 3 -> 2, -3 -> -1, -1 -> 0
    flat_x, flat_y = x.ravel().astype(int), expected.ravel().astype(int)
    assert all(y == (v + 1) // 2 for v, y in zip(flat_x, flat_y, strict=True))
