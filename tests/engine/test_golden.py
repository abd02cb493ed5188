"""Every backend reproduces the committed golden vectors bit for bit."""

import importlib.util
import os

import numpy as np
import pytest

from branchguard.engine import reference
from branchguard.engine.backends import stage_runner
from branchguard.engine.golden import cases, load
from branchguard.engine.prepare import prepare

GOLDEN = os.path.join(os.path.dirname(__file__), "golden")
NAMES = sorted(cases())


def backends():
    yield "reference"
    yield "fast"
    if importlib.util.find_spec("torch"):
        yield "torch"
        if importlib.util.find_spec("numba"):
            yield "int8"
    from branchguard.engine import native

    if native.available():
        yield "native"


@pytest.mark.parametrize("name", NAMES)
def test_golden(name):
    stage, x, expected = load(GOLDEN, name)
    plan = prepare(stage)
    for backend in backends():
        out = stage_runner(plan, backend)(x)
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
