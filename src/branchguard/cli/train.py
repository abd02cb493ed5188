"""`branchguard train` and `branchguard evaluate`."""

from __future__ import annotations

import json
import os

import typer
from rich.console import Console

from branchguard.cli import options
from branchguard.errors import BranchguardError

console = Console()


def train_command(
    arch: str = options.ARCH,
    branches: int = options.BRANCHES,
    trunk_cut: int = options.TRUNK_CUT,
    head_cut: int = options.HEAD_CUT,
    branch_width: str = options.BRANCH_WIDTH,
    config: str = options.FRONTNET_CONFIG,
    data: str | None = typer.Option(None, help="Training dataset file (with --resume: the "
                                               "run's own)."),
    val: str | None = typer.Option(None, help="Validation file (default: 10 % of --data)."),
    max_train: int | None = typer.Option(None, help="Use only the first N training frames."),
    epochs: int = typer.Option(100, help="Maximum epochs (early stopping may end sooner)."),
    batch_size: int = typer.Option(64, help="Batch size."),
    lr: float = typer.Option(1e-3, help="Adam learning rate."),
    seed: int = typer.Option(0, help="Seed for init, split, shuffling and augmentation."),
    threads: int | None = typer.Option(None, help="torch CPU threads."),
    out: str = typer.Option(..., help="Run folder: config.json, log.csv, best.pt, last.pt."),
    resume: bool = typer.Option(False, help="Continue from OUT/last.pt."),
    init: str | None = typer.Option(None, help="Warm start: begin from this checkpoint's "
                                               "weights (same architecture) with a fresh "
                                               "optimizer, schedule and early stopping; "
                                               "a 4-output checkpoint can start a "
                                               "--visibility model)."),
    visibility: bool = typer.Option(False, help="A fifth output, 'subject in view' (a logit, "
                                                "logistic loss); the pose loss leaves out "
                                                "frames without the subject (docs/models.md)."),
    phi_weight: float = typer.Option(1.0, help="Weight of phi's term in the summed L1 "
                                               "(1: the Frontnet recipe; docs/models.md)."),
) -> None:
    """Train with the PULP-Frontnet recipe (docs/models.md)."""
    from branchguard.train.trainer import TrainConfig, train

    saved_config = os.path.join(out, "config.json")
    if data is None and not (resume and os.path.exists(saved_config)):
        raise BranchguardError("--data is required (only --resume of a run folder with a "
                               "config.json may leave it out)")
    cfg = TrainConfig(arch=arch, branches=branches, trunk_cut=trunk_cut, head_cut=head_cut,
                      branch_width=branch_width, frontnet_config=config, data=data, val=val,
                      max_train=max_train, epochs=epochs, batch_size=batch_size, lr=lr,
                      seed=seed, threads=threads, out=out, init=init, visibility=visibility,
                      phi_weight=phi_weight)
    if resume and os.path.exists(saved_config):
        with open(saved_config) as f:
            saved = json.load(f)
        # the run's recipe is what it was; only the epoch budget and the CPU threads (which
        # change speed, not the recipe) come from this command line
        saved["epochs"] = epochs
        if threads is not None:
            saved["threads"] = threads
        cfg = TrainConfig(**saved)
    metrics = train(cfg, resume=resume)
    seen = metrics.get("visibility")
    console.print(f"best validation R2: {metrics['r2']}"
                  + (f", visibility accuracy {seen['accuracy']:.3f}" if seen else "")
                  + f" -> {out}/best.pt")


def _evaluation_set(data: str | None, images: str | None, labels: str | None):
    """The frames to score: a dataset file, or real frames and their labels."""
    if data and (images or labels):
        raise BranchguardError("give --data, or --images with --labels, not both")
    if images or labels:
        if not (images and labels):
            raise BranchguardError("--images and --labels go together")
        from branchguard.data.frames import load_labelled_frames

        return load_labelled_frames(images, labels)
    if not data:
        raise BranchguardError("give --data FILE, or --images DIR --labels FILE")
    from branchguard.data.loaders import load_dataset

    ds = load_dataset(data)
    if not len(ds):
        raise BranchguardError(f"{data}: no frames to evaluate")
    return ds


def evaluate_command(
    model: str = typer.Option(..., help="Checkpoint (.pt) or quantized model (.bgm)."),
    data: str | None = typer.Option(None, help="Test dataset file (.h5/.npz)."),
    images: str | None = typer.Option(None, help="Real 160x96 frames: a folder of .png, "
                                      ".pgm or raw .u8 files, or one raw file of N frames."),
    labels: str | None = typer.Option(None, help="Their labels: CSV (header: file, x, y, z"
                                      "[, phi][, visible]) or JSON (a list of such objects)."),
    json_out: str | None = typer.Option(None, "--json", help="Write metrics JSON here."),
    plot: str | None = typer.Option(None, help="Scatter figure path (default: beside --json "
                                               "or MODEL's folder)."),
    part: str = typer.Option("split", help="For a .bgm file: split (trunk+branches+head) or "
                                           "fallback (Frontnet)."),
) -> None:
    """Per-output R2, MAE and bias, the share of frames seen as showing the subject, and a
    prediction-vs-truth scatter figure; on a dataset file or on real labelled frames."""
    import numpy as np

    from branchguard.train.evaluate import predict_any, scatter_figure
    from branchguard.train.metrics import (
        facing_metrics,
        pose_metrics,
        visibility_metrics,
        visible_only,
    )

    if part not in ("split", "fallback"):
        raise BranchguardError(f"--part must be split or fallback, got {part!r}")
    if not os.path.isfile(model):
        raise BranchguardError(f"--model {model}: no such file")
    ds = _evaluation_set(data, images, labels)
    pred = predict_any(model, ds, part)
    seen = visibility_metrics(ds.visible, pred[:, 4]) if pred.shape[1] == 5 else None
    truth, pred = visible_only(ds, pred)
    if not len(truth):
        raise BranchguardError("no frame shows the subject (visible is 0 everywhere)")
    has_phi = not np.isnan(truth[:, 3]).any()
    if not has_phi:          # labels without phi: score x, y, z; phi is not reported
        truth = truth.copy()
        truth[:, 3] = 0.0
    metrics = pose_metrics(truth, pred)
    metrics["bias"] = {k: float(v) for k, v in zip(
        ("x", "y", "z", "phi"), (pred[:, :4] - truth).mean(axis=0), strict=False)}
    if not has_phi:
        for key in ("r2", "mae", "bias"):
            metrics[key].pop("phi")
            if "mean" in metrics[key]:
                metrics[key]["mean"] = float(np.mean([metrics[key][k] for k in "xyz"]))
    if has_phi:
        metrics["facing"] = facing_metrics(truth[:, 3], pred[:, 3])
    metrics["frames_without_subject"] = int(len(ds) - len(truth))
    if seen is not None:
        metrics["visibility"] = seen
        metrics["seen_share"] = float((pred[:, 4] > 0).mean())
    if json_out:
        os.makedirs(os.path.dirname(os.path.abspath(json_out)), exist_ok=True)
        with open(json_out, "w") as f:
            json.dump(metrics, f, indent=2)
    plot = plot or os.path.join(os.path.dirname(os.path.abspath(json_out or model)),
                                "scatter.png")
    scatter_figure(truth if has_phi else truth[:, :3], pred if has_phi else pred[:, :3],
                   plot, title=os.path.basename(model))
    for key in ("r2", "mae", "bias"):
        console.print(f"{key.upper():>4}: " + "  ".join(f"{k} {v:+.3f}" if key == "bias" else
                                                        f"{k} {v:.3f}"
                                                        for k, v in metrics[key].items()))
    if has_phi:
        f = metrics["facing"]
        console.print(f"phi: facing or turned away right on {f['half_right']:.1%} (facing the "
                      f"camera in {f['facing_share']:.1%}); {f['backs_seen']:.1%} of the "
                      f"{f['backs']} backs (|phi| > 2.3) seen as turned away")
    if seen is not None:
        console.print(f"subject seen on {metrics['seen_share']:.1%} of the {len(truth)} frames "
                      f"that show it; visibility accuracy {seen['accuracy']:.3f} on "
                      f"{seen['n']} frames ({seen['false_subject']:.1%} of the others said "
                      "in view)")
    console.print(f"n = {metrics['n']} frames with the subject in view (phi's errors wrapped "
                  f"onto the circle; {metrics['frames_without_subject']} frames without the "
                  f"subject left out); scatter figure: {plot}")
