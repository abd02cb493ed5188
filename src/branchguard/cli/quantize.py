"""`branchguard quantize` and `branchguard models inspect`."""

from __future__ import annotations

import os

import typer
from rich.console import Console

from branchguard.errors import BranchguardError

console = Console()


def quantize_command(
    model: str = typer.Option(..., help="Float checkpoint of the split model (mbv2 best.pt)."),
    fallback: str | None = typer.Option(None, help="Float Frontnet checkpoint for the fallback."),
    calib: str = typer.Option(..., help="Calibration dataset file."),
    calib_frames: int = typer.Option(256, help="Frames of CALIB used to find activation ranges."),
    out: str = typer.Option(..., help="Output .bgm file."),
    activations: str = typer.Option(
        "per-channel", help="Activation scales: per-channel (one per channel, folded into "
        "the next layer's weights; docs/models.md) or per-tensor (one per tensor: the files "
        "made before this option)."),
) -> None:
    """Post-training quantization to an integer model file (.bgm) with a fingerprint."""
    from branchguard.data.loaders import load_dataset
    from branchguard.engine import save_model
    from branchguard.quant import quantize_models
    from branchguard.quant.quantize import ACTIVATIONS
    from branchguard.train.trainer import load_checkpoint

    if calib_frames < 1:
        raise BranchguardError(f"--calib-frames must be at least 1, got {calib_frames}")
    if activations not in ACTIVATIONS:
        raise BranchguardError(f"--activations must be one of {', '.join(ACTIVATIONS)}, "
                               f"got {activations!r}")
    split, ckpt = load_checkpoint(model)
    if ckpt["model_config"].get("arch") != "mbv2":
        raise BranchguardError(f"{model}: the split model must be an mbv2 checkpoint")
    fb, fb_cfg = None, None
    if fallback:
        fb, fb_ckpt = load_checkpoint(fallback)
        fb_cfg = fb_ckpt["model_config"]
        if fb_cfg.get("arch") != "frontnet":
            raise BranchguardError(f"{fallback}: the fallback must be a frontnet checkpoint")
    ds = load_dataset(calib)
    images = ds.images[:calib_frames]
    with console.status(f"calibrating on {len(images)} frames and quantizing"):
        qm = quantize_models(split, fb, images,
                             {"split": ckpt["model_config"], "fallback": fb_cfg},
                             extra={"source": os.path.basename(model),
                                    "fallback_source": os.path.basename(fallback or ""),
                                    "calib_frames": len(images),
                                    # absent: per-tensor (files from before the option)
                                    **({"activations": activations}
                                       if activations != "per-tensor" else {})},
                             activations=activations)
    fp = save_model(qm, out)
    console.print(f"wrote {out} ({os.path.getsize(out):,} bytes), fingerprint {fp}")
