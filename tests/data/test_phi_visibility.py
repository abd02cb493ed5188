"""benchmarks/phi_visibility.py's classifier: it finds a planted cue and none in noise."""

import numpy as np

from tests.benchmark_tools import load_tool

pv = load_tool("phi_visibility")


def _pairs(n, cue, seed=0):
    rng = np.random.default_rng(seed)
    base = rng.normal(100, 20, (n, 64))
    x = np.empty((2 * n, 64))
    x[0::2] = base + rng.normal(0, 2, (n, 64))
    x[1::2] = base + rng.normal(0, 2, (n, 64))
    x[0::2, :8] += cue                               # facing: a brighter patch
    return x, np.tile([1.0, 0.0], n)


def test_the_ridge_classifier_finds_a_planted_cue_and_none_in_noise():
    # the patch against pixels that vary 20 grey levels from scene to scene
    x, y = _pairs(60, cue=20.0)
    assert pv._ridge_cv(x, y) > 0.75
    x, y = _pairs(60, cue=0.0)
    assert 0.35 < pv._ridge_cv(x, y) < 0.65
