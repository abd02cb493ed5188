"""The firmware's C kernels and stage interpreter on every golden vector, per op, as every
engine backend is (tests/engine/test_golden.py): one kernel family, one set of per-op tests."""

import ctypes
import os
import shutil
import subprocess

import numpy as np
import pytest

from branchguard.engine.golden import cases, load
from branchguard.engine.prepare import prepare
from branchguard.firmware.export import export_stage_c

GOLDEN = os.path.join(os.path.dirname(__file__), "..", "engine", "golden")
FLAGS = ["-std=c99", "-O1", "-Wall", "-Wextra", "-pedantic", "-Werror", "-shared", "-fPIC"]
pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")


@pytest.mark.parametrize("name", sorted(cases()))
def test_c_stage_reproduces_the_golden_vector(name, tmp_path):
    stage, x, expected = load(GOLDEN, name)
    export_stage_c(prepare(stage), str(tmp_path))
    lib = tmp_path / "libstage.so"
    subprocess.run(["gcc", *FLAGS, "-o", str(lib), *(str(tmp_path / f) for f in (
        "bg_kernels.c", "bg_model.c", "bg_stage_data.c"))], check=True)
    run = ctypes.CDLL(str(lib)).bg_stage_run
    run.restype = ctypes.c_int
    for xi, want in zip(x, expected, strict=True):       # the C runs one sample at a time
        xi = np.ascontiguousarray(xi, np.int8)
        got = np.empty_like(want)
        assert run(xi.ctypes.data_as(ctypes.c_void_p), got.ctypes.data_as(ctypes.c_void_p)) == 0
        assert np.array_equal(got, want), name
