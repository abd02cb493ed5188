"""Train a pose model with the PULP-Frontnet recipe; resumable, logged, checkpointed.

Recipe: Adam lr 1e-3, summed L1 loss over (x, y, z, phi) (phi's wrapped, frames without the
subject in view left out), batch 64, ReduceLROnPlateau
(factor sqrt(0.1), patience 5), early stopping (patience 10), horizontal flip p = 0.5
negating y and phi, 90/10 train/validation split unless a validation file is given.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch import nn

from branchguard.data.loaders import PoseDataset, load_dataset
from branchguard.errors import BranchguardError
from branchguard.models.config import ModelConfig
from branchguard.train.metrics import pose_metrics, residuals, visibility_metrics, visible_only


@dataclass
class TrainConfig:
    arch: str = "mbv2"              # mbv2 | frontnet
    branches: int = 8               # mbv2: number of branches N
    trunk_cut: int = 3              # mbv2: cut IDs (docs/models.md)
    head_cut: int = 8
    branch_width: str = "budget"    # mbv2: budget | split
    frontnet_config: str = "160x32"
    data: str = "data/synth-train.h5"
    val: str | None = None          # validation file; None -> split off val_fraction
    val_fraction: float = 0.1
    max_train: int | None = None    # use only the first N training frames
    epochs: int = 100
    batch_size: int = 64
    lr: float = 1e-3
    lr_factor: float = math.sqrt(0.1)
    lr_patience: int = 5
    early_stop_patience: int = 10
    flip_probability: float = 0.5
    seed: int = 0
    threads: int | None = None      # torch intra-op threads; None = torch's default
    out: str = "runs/default"
    init: str | None = None         # warm start: weights from this checkpoint, fresh optimizer
    visibility: bool = False        # a fifth output, "subject in view", with a logistic loss
    visibility_weight: float = 1.0  # its loss's weight beside the summed L1
    phi_weight: float = 1.0         # phi's term in the summed L1 (1: the Frontnet recipe)


def build_model(model_config: dict) -> nn.Module:
    """A float model from the ``config`` dict every branchguard model carries."""
    from branchguard.models import build_model as build

    return build(ModelConfig.from_dict(model_config))


def model_config_of(cfg: TrainConfig) -> dict:
    return ModelConfig(cfg.arch, cfg.branches, cfg.trunk_cut, cfg.head_cut, cfg.branch_width,
                       cfg.frontnet_config, cfg.visibility).as_dict()


def images_to_tensor(images: np.ndarray) -> torch.Tensor:
    """uint8 (n, H, W) -> float (n, 1, H, W) in [-1, 1): (v - 128) / 128.

    This normalisation is exact in integers (int8 = v - 128, scale 1/128), so the quantized
    trunk sees the same input the float model was trained on.
    """
    return (torch.from_numpy(np.ascontiguousarray(images)).float().unsqueeze(1) - 128.0) / 128.0


def flip_batch(x: torch.Tensor, y: torch.Tensor, mask: torch.Tensor) -> tuple[torch.Tensor,
                                                                                torch.Tensor]:
    """Mirror the images where ``mask`` is set; a mirrored scene has y and phi negated."""
    x = torch.where(mask[:, None, None, None], x.flip(-1), x)
    sign = torch.ones_like(y)
    sign[:, 1] = sign[:, 3] = -1.0
    y = torch.where(mask[:, None], y * sign, y)
    return x, y


def summed_l1(pred: torch.Tensor, target: torch.Tensor,
              visible: torch.Tensor | None = None, phi_weight: float = 1.0) -> torch.Tensor:
    """Sum over (x, y, z, phi) of the mean absolute error, phi's wrapped onto the circle (a
    prediction of +3.1 for -3.1 costs 0.08 rad, not 6.2) and weighted by ``phi_weight``,
    over the frames whose subject is in view (``visible``; all when None): a frame without
    a head has no pose to learn."""
    d = pred[:, :4] - target
    d = torch.cat([d[:, :3], torch.remainder(d[:, 3:4] + math.pi, 2 * math.pi) - math.pi], 1)
    d = d.abs()
    if phi_weight != 1.0:
        d = d * d.new_tensor([1.0, 1.0, 1.0, phi_weight])
    if visible is None:
        return d.mean(dim=0).sum()
    w = visible.to(d.dtype)[:, None]
    return (d * w).sum(dim=0).sum() / w.sum().clamp(min=1.0)


def visibility_loss(pred: torch.Tensor, visible: torch.Tensor) -> torch.Tensor:
    """Logistic loss of the fifth output (a logit) against the "subject in view" label."""
    return nn.functional.binary_cross_entropy_with_logits(pred[:, 4], visible.to(pred.dtype))


def training_loss(pred: torch.Tensor, target: torch.Tensor, visible: torch.Tensor,
                  visibility_weight: float = 1.0, phi_weight: float = 1.0) -> torch.Tensor:
    """summed_l1 on the frames with the subject in view, plus the visibility loss where the
    model has a fifth output."""
    loss = summed_l1(pred, target, visible, phi_weight)
    if pred.shape[1] == 5:
        loss = loss + visibility_weight * visibility_loss(pred, visible)
    return loss


def summed_l1_np(pred: np.ndarray, target: np.ndarray, visible: np.ndarray,
                 phi_weight: float = 1.0) -> float:
    """summed_l1 in NumPy, for validation."""
    keep = np.asarray(visible, bool)
    if not keep.any():
        return 0.0
    mae = np.abs(residuals(target[keep], pred[keep])).mean(axis=0)
    return float((mae * np.array([1.0, 1.0, 1.0, phi_weight])).sum())


def predict(model: nn.Module, images: np.ndarray, batch_size: int = 256) -> np.ndarray:
    model.eval()
    out = []
    with torch.no_grad():
        for s in range(0, len(images), batch_size):
            out.append(model(images_to_tensor(images[s:s + batch_size])).numpy())
    return np.concatenate(out) if out else np.zeros((0, 4), np.float32)


def load_checkpoint(path: str) -> tuple[nn.Module, dict]:
    """(float model in eval mode, checkpoint dict) from a best.pt/last.pt file."""
    if not os.path.exists(path):
        raise BranchguardError(f"{path}: no such checkpoint")
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for a damaged file
        raise BranchguardError(f"{path}: not a readable branchguard checkpoint ({exc})") from None
    if not isinstance(ckpt, dict) or "model_config" not in ckpt or "model" not in ckpt:
        raise BranchguardError(f"{path}: not a branchguard checkpoint (no model_config/model)")
    model = build_model(ckpt["model_config"])
    model.load_state_dict(ckpt["model"])
    return model.eval(), ckpt


def _split(cfg: TrainConfig) -> tuple[PoseDataset, PoseDataset]:
    data = load_dataset(cfg.data)
    if cfg.max_train:
        data = data.subset(np.arange(min(cfg.max_train, len(data))))
    if cfg.val:
        return data, load_dataset(cfg.val)
    if not 0 < cfg.val_fraction < 1:
        raise BranchguardError(f"val_fraction must be in (0, 1), got {cfg.val_fraction}")
    order = np.random.default_rng(cfg.seed).permutation(len(data))
    n_val = max(1, int(round(cfg.val_fraction * len(data))))
    return data.subset(np.sort(order[n_val:])), data.subset(np.sort(order[:n_val]))


def train(cfg: TrainConfig, resume: bool = False, progress: bool = True) -> dict:
    """Run (or resume) training; returns the final validation metrics of the best model."""
    from tqdm import tqdm

    if cfg.epochs < 1 or cfg.batch_size < 1:
        raise BranchguardError("epochs and batch_size must be at least 1")
    if not (math.isfinite(cfg.phi_weight) and cfg.phi_weight > 0):
        raise BranchguardError(f"phi_weight must be a positive number, got {cfg.phi_weight}")
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    os.makedirs(cfg.out, exist_ok=True)
    last_path, best_path = os.path.join(cfg.out, "last.pt"), os.path.join(cfg.out, "best.pt")
    log_path = os.path.join(cfg.out, "log.csv")
    torch.manual_seed(cfg.seed)
    # channels_last: oneDNN's convolutions (forward and backward) run ~20 % faster on CPU in
    # NHWC than in NCHW for these depthwise-heavy networks (measured, docs/models.md).
    model = build_model(model_config_of(cfg)).to(memory_format=torch.channels_last)
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr)
    sched = torch.optim.lr_scheduler.ReduceLROnPlateau(opt, factor=cfg.lr_factor,
                                                       patience=cfg.lr_patience)
    state = {"epoch": 0, "best_val": math.inf, "since_best": 0}
    if cfg.init and not resume:
        _warm_start(model, cfg)
    if resume:
        state = _restore(last_path, model, opt, sched)
    elif os.path.exists(log_path):
        os.remove(log_path)
    with open(os.path.join(cfg.out, "config.json"), "w") as f:
        json.dump(asdict(cfg), f, indent=2)
    train_ds, val_ds = _split(cfg)
    for epoch in range(state["epoch"] + 1, cfg.epochs + 1):
        if state["since_best"] >= cfg.early_stop_patience:
            break
        t0 = time.time()
        bar = tqdm(desc=f"epoch {epoch}/{cfg.epochs}", unit="batch", disable=not progress,
                   leave=False, total=math.ceil(len(train_ds) / cfg.batch_size))
        # each epoch's order and flips from (seed, epoch) alone: a resumed run is the
        # uninterrupted one, bit for bit
        order = np.random.default_rng([cfg.seed, epoch]).permutation(len(train_ds))
        gen = torch.Generator().manual_seed(cfg.seed * 1000 + epoch)
        train_loss = _train_epoch(model, opt, train_ds, order, gen, cfg, bar)
        bar.close()
        val_loss, metrics = _validate(model, val_ds, cfg)
        sched.step(val_loss)
        improved = val_loss < state["best_val"]
        state.update(epoch=epoch, best_val=min(val_loss, state["best_val"]),
                     since_best=0 if improved else state["since_best"] + 1)
        row = {"epoch": epoch, "train_loss": train_loss, "val_loss": val_loss,
               "val_r2_mean": metrics["r2"]["mean"], "lr": opt.param_groups[0]["lr"],
               "seconds": time.time() - t0}
        _append_log(log_path, row)
        ckpt = {"model_config": model_config_of(cfg), "model": model.state_dict(),
                "optimizer": opt.state_dict(), "scheduler": sched.state_dict(), "state": state,
                "torch_rng": torch.get_rng_state(), "train_config": asdict(cfg),
                "val_metrics": metrics}
        _atomic_save(ckpt, last_path)
        if improved:
            _atomic_save({k: ckpt[k] for k in ("model_config", "model", "train_config",
                                              "val_metrics", "state")}, best_path)
        if progress:
            print(f"epoch {epoch}: train {row['train_loss']:.4f} val {val_loss:.4f} "
                  f"R2 {metrics['r2']['mean']:.3f} lr {row['lr']:.2g} ({row['seconds']:.0f} s)",
                  flush=True)
    best, _ = load_checkpoint(best_path)
    return _validate(best, val_ds, cfg)[1]


def _restore(last_path: str, model: nn.Module, opt, sched) -> dict:
    """--resume: model, optimizer, schedule and torch's generator from last.pt; its state."""
    if not os.path.exists(last_path):
        raise BranchguardError(f"--resume: {last_path} does not exist")
    ckpt = torch.load(last_path, map_location="cpu", weights_only=True)
    model.load_state_dict(ckpt["model"])
    opt.load_state_dict(ckpt["optimizer"])
    sched.load_state_dict(ckpt["scheduler"])
    torch.set_rng_state(ckpt["torch_rng"])
    return ckpt["state"]


def _train_epoch(model: nn.Module, opt, train_ds: PoseDataset, order: np.ndarray,
                 gen: torch.Generator, cfg: TrainConfig, bar) -> float:
    """One pass over ``train_ds`` in ``order`` (batches sorted for the HDF5 reads, random
    left-right flips); the mean training loss per frame."""
    model.train()
    total, seen = 0.0, 0
    for s in range(0, len(order), cfg.batch_size):
        idx = np.sort(order[s:s + cfg.batch_size])
        x = images_to_tensor(train_ds.images[idx])
        y = torch.from_numpy(train_ds.poses[idx])
        seen_subject = torch.from_numpy(train_ds.visible[idx])
        flip = torch.rand(len(idx), generator=gen) < cfg.flip_probability
        x, y = flip_batch(x, y, flip)
        x = x.contiguous(memory_format=torch.channels_last)
        loss = training_loss(model(x), y, seen_subject, cfg.visibility_weight,
                             cfg.phi_weight)
        opt.zero_grad()
        loss.backward()
        opt.step()
        total, seen = total + loss.item() * len(idx), seen + len(idx)
        bar.update(1)
        bar.set_postfix(loss=f"{total / seen:.4f}")
    return total / seen


def _validate(model: nn.Module, val_ds: PoseDataset, cfg: TrainConfig) -> tuple[float, dict]:
    """(the loss early stopping and the schedule follow, the validation metrics)."""
    pred = predict(model, val_ds.images)
    val_loss = summed_l1_np(pred, val_ds.poses, val_ds.visible, cfg.phi_weight)
    metrics = pose_metrics(*visible_only(val_ds, pred))
    if cfg.visibility:
        metrics["visibility"] = visibility_metrics(val_ds.visible, pred[:, 4])
        val_loss += cfg.visibility_weight * metrics["visibility"]["log_loss"]
    return val_loss, metrics


def _append_log(log_path: str, row: dict) -> None:
    new_log = not os.path.exists(log_path)
    with open(log_path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(row))
        if new_log:
            w.writeheader()
        w.writerow(row)


def _warm_start(model: nn.Module, cfg: TrainConfig) -> None:
    """Load ``cfg.init``'s weights into ``model``; the optimizer, learning-rate schedule and
    early stopping start afresh (a new stage of training, e.g. on more data)."""
    _, ckpt = load_checkpoint(cfg.init)
    mine = model_config_of(cfg)
    theirs = dict(ckpt["model_config"])
    grow = cfg.visibility and not theirs.pop("visibility", False)
    if (theirs | {"visibility": True} if grow else ckpt["model_config"]) != mine:
        raise BranchguardError(f"--init {cfg.init}: its model {ckpt['model_config']} is not "
                               f"the one being trained {mine}")
    weights = dict(ckpt["model"])
    if grow:  # a 4-output checkpoint: its pose rows, and a fresh visibility row
        own = model.state_dict()
        for key in [k for k, v in weights.items() if own[k].shape != v.shape]:
            grown = own[key].clone()
            grown[:4] = weights[key]
            weights[key] = grown
    model.load_state_dict(weights)


def _atomic_save(obj: dict, path: str) -> None:
    torch.save(obj, path + ".partial")
    os.replace(path + ".partial", path)


