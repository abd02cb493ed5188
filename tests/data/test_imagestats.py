"""The calibration's edge statistics on frames whose answer is known."""

import math

import numpy as np
from scipy import ndimage

from branchguard.data.imagestats import edge_widths, frame_stats


def _steps(sigma: float, soft: float = 0.0) -> np.ndarray:
    """A 96x160 frame of vertical bars (60 and 180 DN), blurred by a Gaussian of ``sigma``;
    with ``soft``, every second bar's edges blurred ``soft`` px more (a scene's own soft
    edges beside the lens's)."""
    a = np.full((96, 160), 60.0)
    for c in range(10, 150, 20):
        a[:, c:c + 10] = 180.0
    a = ndimage.gaussian_filter(a, sigma) if sigma else a
    if soft:
        b = ndimage.gaussian_filter(a, (0, soft))
        a[:, 40:80], a[:, 120:150] = b[:, 40:80], b[:, 120:150]
    return np.clip(np.rint(a), 0, 255).astype(np.uint8)


def test_a_crisp_step_is_one_pixel_and_a_blurred_one_two_and_a_half_sigma():
    assert np.median(edge_widths(_steps(0.0))) == 1.0
    for sigma in (1.0, 1.5):
        stats = frame_stats(_steps(sigma))
        assert math.isclose(stats["edge_width_px"], 2.5 * sigma, rel_tol=0.12), stats
        assert math.isclose(stats["sharp_edge_px"], 2.5 * sigma, rel_tol=0.12), stats


def test_the_sharpest_edges_keep_the_lens_where_the_scene_softens_half_of_them():
    stats = frame_stats(_steps(1.0, soft=2.0))
    assert stats["edge_width_px"] > 3.0                  # the median takes the soft edges
    assert math.isclose(stats["sharp_edge_px"], 2.5, rel_tol=0.12), stats


def test_a_flat_frame_has_no_edges():
    stats = frame_stats(np.full((96, 160), 90, np.uint8))
    assert math.isnan(stats["edge_width_px"]) and math.isnan(stats["sharp_edge_px"])
