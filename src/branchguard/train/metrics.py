"""Regression metrics with sklearn's definitions, in NumPy."""

from __future__ import annotations

import numpy as np

OUTPUT_NAMES = ("x", "y", "z", "phi")


def r2_score(y_true: np.ndarray, y_pred: np.ndarray) -> np.ndarray:
    """Coefficient of determination per column: 1 - SS_res / SS_tot (sklearn's r2_score).

    A constant column scores 1.0 when predicted exactly and 0.0 otherwise, as in sklearn.
    """
    y_true, y_pred = np.asarray(y_true, np.float64), np.asarray(y_pred, np.float64)
    if y_true.ndim == 1:
        y_true, y_pred = y_true[:, None], y_pred[:, None]
    ss_res = ((y_true - y_pred) ** 2).sum(axis=0)
    ss_tot = ((y_true - y_true.mean(axis=0)) ** 2).sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        r2 = 1.0 - ss_res / ss_tot
    return np.where(ss_tot > 0, r2, np.where(ss_res == 0, 1.0, 0.0))


def pose_metrics(y_true: np.ndarray, y_pred: np.ndarray) -> dict:
    """{"r2": {x, y, z, phi, mean}, "mae": {...}, "n"}."""
    r2 = r2_score(y_true, y_pred)
    mae = np.abs(np.asarray(y_true, np.float64) - np.asarray(y_pred, np.float64)).mean(axis=0)
    out = {"r2": {}, "mae": {}, "n": int(len(y_true))}
    for key, values in (("r2", r2), ("mae", mae)):
        out[key] = {name: float(v) for name, v in zip(OUTPUT_NAMES, values, strict=True)}
        out[key]["mean"] = float(np.mean(values))
    return out
