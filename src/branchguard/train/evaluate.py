"""Evaluation: predictions from a checkpoint, metrics, and the paper's scatter figure."""

from __future__ import annotations

import numpy as np

from branchguard.data.loaders import PoseDataset
from branchguard.errors import BranchguardError
from branchguard.train.metrics import OUTPUT_NAMES, pose_metrics


def predict_any(model_path: str, ds: PoseDataset, part: str = "split",
                batch: int = 16) -> np.ndarray:
    """Predictions of a float checkpoint (.pt) or of an integer model file (.bgm).

    For a .bgm file ``part`` picks the split model (trunk, branches, head) or the fallback.
    """
    if model_path.endswith(".pt"):
        from branchguard.train.trainer import load_checkpoint, predict

        model, _ = load_checkpoint(model_path)
        return predict(model, ds.images)
    if model_path.endswith(".bgm"):
        from branchguard.engine import Engine, fastest_cpu_backend, load_model

        qm = load_model(model_path)
        engine = Engine(qm, fastest_cpu_backend(qm))
        out = []
        for s in range(0, len(ds), batch):
            x = ds.images[s:s + batch]
            if part == "fallback":
                out.append(engine.model.fallback_pose(engine.fallback(x)))
            else:
                out.append(engine.infer(x))
        return np.concatenate(out).astype(np.float32) if out else np.zeros((0, 4), np.float32)
    raise BranchguardError(f"{model_path}: expected a .pt checkpoint or a .bgm model file")


def scatter_figure(y_true: np.ndarray, y_pred: np.ndarray, path: str, title: str = "") -> None:
    """Prediction vs truth per output (x, y, z and phi, or the first three where
    ``y_true`` has three columns), with the identity line and R2 in each panel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_out = y_true.shape[1]
    if n_out < 4:                      # no phi labels: a zero column keeps the metrics' shape
        y_true = np.concatenate([y_true, np.zeros((len(y_true), 4 - n_out))], axis=1)
        y_pred = np.concatenate([y_pred[:, :n_out], np.zeros((len(y_pred), 4 - n_out))], axis=1)
    m = pose_metrics(y_true, y_pred)
    fig, axes = plt.subplots(1, n_out, figsize=(4 * n_out, 4))
    units = ("m", "m", "m", "rad")
    for i, ax in enumerate(axes):
        t, p = y_true[:, i], y_pred[:, i]
        ax.scatter(t, p, s=3, alpha=0.4)
        lo, hi = float(min(t.min(), p.min())), float(max(t.max(), p.max()))
        ax.plot([lo, hi], [lo, hi], "k--", lw=1)
        name = OUTPUT_NAMES[i]
        ax.set_title(f"{name}: R2 = {m['r2'][name]:.3f}, MAE = {m['mae'][name]:.3f}")
        ax.set_xlabel(f"true {name} [{units[i]}]")
        ax.set_ylabel(f"predicted {name} [{units[i]}]")
    mean_r2 = float(np.mean([m["r2"][k] for k in OUTPUT_NAMES[:n_out]]))
    fig.suptitle(f"{title} (n = {m['n']}, mean R2 = {mean_r2:.3f})")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
