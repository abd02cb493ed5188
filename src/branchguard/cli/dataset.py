"""`branchguard dataset ...`: render synthetic data and inspect dataset files."""

from __future__ import annotations

import os

import numpy as np
import typer
from rich.console import Console

from branchguard.errors import BranchguardError

app = typer.Typer(no_args_is_help=True)
console = Console()


@app.command()
def synth(
    n: int = typer.Option(10000, "--n", help="Number of frames."),
    seed: int = typer.Option(0, help="Seed: the same seed gives the same bytes."),
    out: str = typer.Option("data/synth-train.h5", help="Output file (.h5 or .npz)."),
    workers: int = typer.Option(2, help="Rendering processes (1 = in this process)."),
    force: bool = typer.Option(False, help="Overwrite an existing output file."),
) -> None:
    """Render a synthetic follow-me dataset with pybullet (progress bar; both cores by default)."""
    from tqdm import tqdm

    from branchguard.data.loaders import save_dataset
    from branchguard.data.synth import generate, metadata

    if n < 1:
        raise BranchguardError(f"--n must be at least 1, got {n}")
    if workers < 1:
        raise BranchguardError(f"--workers must be at least 1, got {workers}")
    if not out.endswith((".h5", ".hdf5", ".npz")):
        raise BranchguardError(f"--out {out}: use a .h5 or .npz file name")
    if os.path.exists(out) and not force:
        raise BranchguardError(f"{out} exists; pass --force to overwrite it")
    images = np.empty((n, 96, 160), np.uint8)
    poses = np.empty((n, 4), np.float32)
    done = 0
    with tqdm(total=n, unit="img", desc="rendering") as bar:
        for im, po in generate(n, seed, workers):
            images[done:done + len(im)], poses[done:done + len(po)] = im, po
            done += len(im)
            bar.update(len(im))
    save_dataset(out, images, poses, metadata(n, seed))
    console.print(f"wrote {out}: {n} frames, seed {seed}")


@app.command()
def info(path: str = typer.Argument(..., help="Dataset file.")) -> None:
    """Count, shapes and per-output ranges of a dataset file."""
    from branchguard.data.loaders import load_dataset

    ds = load_dataset(path, image_shape=None)
    console.print(f"{path}: {len(ds)} frames, images {ds.images.shape[1]}x{ds.images.shape[2]}")
    for i, name in enumerate(("x", "y", "z", "phi")):
        v = ds.poses[:, i]
        console.print(f"  {name:>3}: min {v.min():+.3f} mean {v.mean():+.3f} max {v.max():+.3f}")
    for key in ("generator", "seed"):
        if key in ds.meta:
            console.print(f"  {key}: {ds.meta[key]}")
