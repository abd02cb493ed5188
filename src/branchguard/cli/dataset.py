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
    generator: str = typer.Option("synth-2", help="synth-2: the states a follow-me flight "
                                  "visits (docs/data.md); synth-1: the first, uniform "
                                  "generator, for files made before 2026-12-16."),
) -> None:
    """Render a synthetic follow-me dataset with pybullet (progress bar; both cores by default)."""
    from tqdm import tqdm

    from branchguard.data.loaders import save_dataset
    from branchguard.data.synth import GENERATOR_VERSIONS, generate, metadata

    if generator not in GENERATOR_VERSIONS:
        raise BranchguardError(f"--generator {generator}: one of {', '.join(GENERATOR_VERSIONS)}")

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
    visible = np.empty(n, np.uint8)
    done = 0
    with tqdm(total=n, unit="img", desc="rendering") as bar:
        for im, po, vi in generate(n, seed, workers, version=generator):
            k = len(im)
            images[done:done + k], poses[done:done + k], visible[done:done + k] = im, po, vi
            done += k
            bar.update(k)
    save_dataset(out, images, poses, metadata(n, seed, version=generator), visible)
    console.print(f"wrote {out}: {n} frames, seed {seed}, generator {generator}, subject in "
                  f"view in {visible.mean():.0%}")


@app.command()
def info(path: str = typer.Argument(..., help="Dataset file.")) -> None:
    """Count, shapes and per-output ranges of a dataset file."""
    from branchguard.data.loaders import load_dataset

    ds = load_dataset(path, image_shape=None)
    console.print(f"{path}: {len(ds)} frames, images {ds.images.shape[1]}x{ds.images.shape[2]}")
    for i, name in enumerate(("x", "y", "z", "phi")):
        v = ds.poses[:, i]
        console.print(f"  {name:>3}: min {v.min():+.3f} mean {v.mean():+.3f} max {v.max():+.3f}")
    console.print(f"  subject in view: {int(ds.visible.sum())} of {len(ds)} frames "
                  f"({ds.visible.mean():.1%})")
    for key in ("generator", "seed"):
        if key in ds.meta:
            console.print(f"  {key}: {ds.meta[key]}")
