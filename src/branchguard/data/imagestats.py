"""Image statistics that tell a camera apart: brightness, black and saturated shares,
vignetting, edge width, noise and spectrum, computed the same way on real and simulated
160x96 frames (``branchguard camera calibrate``, docs/camera.md)."""

from __future__ import annotations

import math

import numpy as np

# The statistics the calibration compares, in table order, with what each one means.
STATS = {
    "mean": "mean brightness (0-255)",
    "black": "share of pixels at 0",
    "saturated": "share of pixels at 255",
    "vignetting": "edge columns / centre columns, mean brightness",
    "edge_width_px": "median width of strong edges (step / steepest slope, px)",
    "sharp_edge_px": "10th percentile of the same widths: the sharpest edges (px)",
    "noise_dn": "noise sd, Immerkaer's estimate on unclipped pixels (DN)",
    "high_freq": "share of spectral power above 1/4 cycle per pixel",
}
# Each must fall inside the real frames' span, widened: the acceptance's five, and the
# sharpest edges, which bound the lens's blur (docs/camera.md)
CHECKED = ("mean", "black", "saturated", "vignetting", "edge_width_px", "sharp_edge_px")
EDGE_COLUMNS, CENTRE_COLUMNS = 8, 32


def vignetting_ratio(img: np.ndarray) -> float:
    """Mean of the 8 outermost columns on each side over the mean of the 32 middle ones."""
    a = img.astype(np.float64)
    w = a.shape[1]
    edge = np.concatenate([a[:, :EDGE_COLUMNS], a[:, w - EDGE_COLUMNS:]], axis=1).mean()
    mid = a[:, (w - CENTRE_COLUMNS) // 2:(w + CENTRE_COLUMNS) // 2].mean()
    return float(edge / mid) if mid > 0 else 0.0


def edge_widths(img: np.ndarray, min_step: float = 40.0) -> np.ndarray:
    """Widths of the strong edges along rows (every second) and columns: (step height over
    7 px) / (steepest slope), for steps of ``min_step`` DN or more with neither end clipped;
    1 px for a crisp step, 2.5 sigma for one blurred by a Gaussian of sd sigma."""
    a = img.astype(np.float64)
    widths = []
    for arr in (a, a.T):
        g = np.diff(arr, axis=1)
        for r in range(0, arr.shape[0], 2):
            row, gr = arr[r], g[r]
            for c in range(3, len(gr) - 3):
                s = abs(gr[c])
                if s < 6 or s < abs(gr[c - 1]) or s < abs(gr[c + 1]):
                    continue
                lo, hi = c - 3, c + 4
                step = abs(row[hi] - row[lo])
                sign_ok = np.sign(row[hi] - row[lo]) == np.sign(gr[c])
                clipped = min(row[lo], row[hi]) <= 0 or max(row[lo], row[hi]) >= 255
                if step >= min_step and sign_ok and not clipped:
                    widths.append(step / s)
    return np.asarray(widths, np.float64)


def noise_sd(img: np.ndarray) -> float:
    """Immerkaer's fast noise estimate (1996) over pixels whose 3x3 block is unclipped."""
    a = img.astype(np.float64)
    k = np.array([[1, -2, 1], [-2, 4, -2], [1, -2, 1]], np.float64)
    h, w = a.shape
    resp = sum(k[i, j] * a[i:h - 2 + i, j:w - 2 + j] for i in range(3) for j in range(3))
    block = np.stack([a[i:h - 2 + i, j:w - 2 + j] for i in range(3) for j in range(3)])
    ok = (block.min(axis=0) > 2) & (block.max(axis=0) < 253)
    if ok.sum() < 100:
        return math.nan
    return float(math.sqrt(math.pi / 2) * np.abs(resp[ok]).mean() / 6.0)


def high_frequency_share(img: np.ndarray) -> float:
    a = img.astype(np.float64)
    a = a - a.mean()
    power = np.abs(np.fft.fft2(a)) ** 2
    fy = np.fft.fftfreq(a.shape[0])[:, None]
    fx = np.fft.fftfreq(a.shape[1])[None, :]
    total = power.sum()
    return float(power[np.hypot(fx, fy) > 0.25].sum() / total) if total > 0 else 0.0


def frame_stats(img: np.ndarray) -> dict[str, float]:
    img = np.asarray(img, np.uint8)
    w = edge_widths(img)
    return {"mean": float(img.mean()), "black": float((img == 0).mean()),
            "saturated": float((img == 255).mean()), "vignetting": vignetting_ratio(img),
            "edge_width_px": float(np.median(w)) if len(w) else math.nan,
            "sharp_edge_px": float(np.percentile(w, 10)) if len(w) >= 10 else math.nan,
            "noise_dn": noise_sd(img),
            "high_freq": high_frequency_share(img)}


def radial_envelope(img: np.ndarray, step: float = 5.0, q: float = 95.0
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(radius, q-th percentile brightness) in rings of ``step`` px about the centre."""
    a = img.astype(np.float64)
    yy, xx = np.mgrid[0:a.shape[0], 0:a.shape[1]] + 0.5
    r = np.hypot(xx - a.shape[1] / 2, yy - a.shape[0] / 2)
    radii, levels = [], []
    for lo in np.arange(0.0, r.max(), step):
        m = (r >= lo) & (r < lo + step)
        if m.sum() >= 20:
            radii.append(lo + step / 2)
            levels.append(np.percentile(a[m], q))
    return np.array(radii), np.array(levels)


def fit_vignette_sigma(img: np.ndarray) -> float:
    """The sd of a Gaussian fall-off fitted to the radial envelope where it is neither
    saturated nor black (log-linear least squares in r^2 with a free level)."""
    r, v = radial_envelope(img)
    ok = (v < 250) & (v > 3)
    if ok.sum() < 3:
        return math.nan
    slope, _ = np.polyfit(r[ok] ** 2, np.log(v[ok]), 1)
    return float(math.sqrt(-0.5 / slope)) if slope < 0 else math.inf


def widened_span(values: list[float], widen: float = 0.3) -> tuple[float, float]:
    """The span of ``values`` grown by ``widen`` of its width, half on each side."""
    lo, hi = min(values), max(values)
    pad = widen * (hi - lo) / 2
    return lo - pad, hi + pad
