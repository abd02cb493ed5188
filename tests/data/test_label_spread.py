"""benchmarks/label_spread.py: a constant guess's MAE per output, phi's on the circle."""

import math

import numpy as np
import pytest

from tests.benchmark_tools import load_tool


def test_spread_is_the_constant_guess_mae_with_phi_wrapped():
    tool = load_tool("label_spread")
    poses = np.array([[1.0, -1.0, 1.0, math.pi - 0.1], [3.0, 1.0, 1.0, -math.pi + 0.1]])
    x, y, z, phi = tool.spread(poses)
    assert (x, y, z) == (1.0, 1.0, 0.0)
    assert phi == pytest.approx(0.1)            # around pi, not 3.04 around 0


def test_a_file_that_is_not_there_is_one_line_and_status_2(tmp_path, capsys):
    tool = load_tool("label_spread")
    assert tool.main([str(tmp_path / "none.h5"), "--no-record"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such file" in err[0]
