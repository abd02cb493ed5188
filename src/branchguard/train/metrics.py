"""Regression metrics with sklearn's definitions, in NumPy; phi's on the circle."""

from __future__ import annotations

import math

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


PHI = OUTPUT_NAMES.index("phi")


def wrap(a: np.ndarray) -> np.ndarray:
    """Angles to [-pi, pi): the shortest signed difference on the circle."""
    return np.mod(np.asarray(a, np.float64) + np.pi, 2 * np.pi) - np.pi


def residuals(y_true: np.ndarray, y_pred: np.ndarray) -> np.ndarray:
    """pred - true per column, phi's wrapped: +3.1 for a truth of -3.1 is off by 0.08 rad,
    not 6.2."""
    y_true = np.asarray(y_true, np.float64)
    r = np.asarray(y_pred, np.float64)[:, :y_true.shape[1]] - y_true
    r[:, PHI] = wrap(r[:, PHI])
    return r


def wrapped_r2(true_phi: np.ndarray, pred_phi: np.ndarray) -> float:
    """R2 of an angle: 1 - SS_res / SS_tot with the residual wrapped and the spread taken
    around the circular mean (wrapped too), so both sums live on the circle."""
    t = np.asarray(true_phi, np.float64)
    ss_res = float((wrap(np.asarray(pred_phi, np.float64) - t) ** 2).sum())
    mean = math.atan2(np.sin(t).mean(), np.cos(t).mean()) if len(t) else 0.0
    ss_tot = float((wrap(t - mean) ** 2).sum())
    if ss_tot > 0:
        return 1.0 - ss_res / ss_tot
    return 1.0 if ss_res == 0 else 0.0


def pose_metrics(y_true: np.ndarray, y_pred: np.ndarray) -> dict:
    """{"r2": {x, y, z, phi, mean}, "mae": {...}, "n"}; phi's errors are wrapped (R2 on the
    wrapped residual around the circular mean, MAE of the wrapped difference)."""
    y_true = np.asarray(y_true, np.float64)
    y_pred = np.asarray(y_pred, np.float64)[:, :len(OUTPUT_NAMES)]
    r2 = r2_score(y_true, y_pred)
    r2[PHI] = wrapped_r2(y_true[:, PHI], y_pred[:, PHI])
    mae = np.abs(residuals(y_true, y_pred)).mean(axis=0)
    out = {"r2": {}, "mae": {}, "n": int(len(y_true))}
    for key, values in (("r2", r2), ("mae", mae)):
        out[key] = {name: float(v) for name, v in zip(OUTPUT_NAMES, values, strict=True)}
        out[key]["mean"] = float(np.mean(values))
    return out


# a subject whose back is to the camera: |phi| above this (132 deg: the face out of sight)
BACK_RAD = 2.3


def facing_metrics(true_phi: np.ndarray, pred_phi: np.ndarray) -> dict:
    """What phi's MAE hides: the share of frames whose half (facing the camera, |phi| <
    pi/2, or turned away) the prediction gets right, and of the frames showing the
    subject's back (|phi| > BACK_RAD) the share predicted as turned away. A constant 0
    scores the facing share on the first and 0 on the second."""
    t = np.abs(wrap(true_phi))
    p = np.abs(wrap(pred_phi))
    back = t > BACK_RAD
    return {"half_right": float(((t < math.pi / 2) == (p < math.pi / 2)).mean()) if len(t)
            else 1.0, "facing_share": float((t < math.pi / 2).mean()) if len(t) else 1.0,
            "backs": int(back.sum()),
            "backs_seen": float((p[back] > math.pi / 2).mean()) if back.any() else float("nan")}


def visible_only(ds, pred: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(true poses, predictions) of the frames of ``ds`` whose subject is in view: a pose
    error means nothing where there is no head to locate."""
    keep = np.asarray(ds.visible, bool)
    return ds.poses[keep], np.asarray(pred)[keep]


def visibility_metrics(visible: np.ndarray, logit: np.ndarray) -> dict:
    """Accuracy of "subject in view" (logit > 0), the rates of both errors and the mean
    logistic loss."""
    v = np.asarray(visible, bool)
    z = np.asarray(logit, np.float64)
    said = z > 0
    # log(1 + exp(-z)) for visible frames, log(1 + exp(z)) for the others, stably
    log_loss = float(np.mean(np.logaddexp(0.0, np.where(v, -z, z)))) if len(z) else 0.0
    return {"accuracy": float((said == v).mean()) if len(v) else 1.0,
            "missed": float((~said & v).sum() / max(1, v.sum())),        # in view, said not
            "false_subject": float((said & ~v).sum() / max(1, (~v).sum())),  # not, said in view
            "log_loss": log_loss, "n": int(len(v)), "in_view": int(v.sum())}
