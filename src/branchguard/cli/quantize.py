"""`branchguard quantize` and `branchguard models inspect`."""

from __future__ import annotations

import os

import typer
from rich.console import Console
from rich.table import Table

from branchguard.errors import BranchguardError

console = Console()


def quantize_command(
    model: str = typer.Option(..., help="Float checkpoint of the split model (mbv2 best.pt)."),
    fallback: str | None = typer.Option(None, help="Float Frontnet checkpoint for the fallback."),
    calib: str = typer.Option(..., help="Calibration dataset file."),
    calib_frames: int = typer.Option(256, help="Frames of CALIB used to find activation ranges."),
    out: str = typer.Option(..., help="Output .bgm file."),
) -> None:
    """Post-training quantization to an integer model file (.bgm) with a fingerprint."""
    from branchguard.data.loaders import load_dataset
    from branchguard.engine import save_model
    from branchguard.quant import quantize_models
    from branchguard.train.trainer import load_checkpoint

    if calib_frames < 1:
        raise BranchguardError(f"--calib-frames must be at least 1, got {calib_frames}")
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
                                    "calib_frames": len(images)})
    fp = save_model(qm, out)
    console.print(f"wrote {out} ({os.path.getsize(out):,} bytes), fingerprint {fp}")


def inspect_command(path: str = typer.Argument(..., help="A .bgm model file.")) -> None:
    """Layers, dtypes, sizes and fingerprint of an integer model file."""
    from branchguard.engine import load_model
    from branchguard.engine.ops import Conv, Linear, Residual, walk

    qm = load_model(path)
    console.print(f"[bold]{path}[/]  fingerprint {qm.fingerprint}")
    console.print(f"config: {qm.config}")
    table = Table()
    for col in ("stage", "layers", "weights (int8)", "input", "output"):
        table.add_column(col)
    stages = [("trunk", qm.trunk)] + [(f"branch {i}", b) for i, b in enumerate(qm.branches)] + \
        [("head", qm.head)] + ([("fallback", qm.fallback)] if qm.fallback else [])
    for name, st in stages:
        ops = walk(st.ops)
        weights = sum(op.weight.size for op in ops if isinstance(op, (Conv, Linear)))
        kinds = sum(1 for op in ops if not isinstance(op, Residual))
        table.add_row(name, str(kinds), f"{weights:,}", "x".join(map(str, st.in_shape)),
                      "x".join(map(str, st.out_shape)) + f" {st.out_dtype}")
    console.print(table)
    console.print(f"file size {os.path.getsize(path):,} bytes")
