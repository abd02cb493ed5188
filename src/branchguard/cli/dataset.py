"""`branchguard dataset ...`: render synthetic data and inspect dataset files."""

from __future__ import annotations

import os

import numpy as np
import typer
from rich.console import Console

from branchguard.cli.common import parse_seeds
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
    generator: str = typer.Option("synth-7", help="synth-7: people as anny's body meshes "
                                  "in lab-like rooms through the AI-deck camera model "
                                  "(docs/data.md; needs the 'people' extra); synth-6: the "
                                  "same scenes through version 1 of the camera profile (a "
                                  "lens blur twice as wide); synth-5: synth-6's scenes with "
                                  "capsule-and-sphere people; "
                                  "synth-2: the states a follow-me flight visits in the first "
                                  "world; synth-3: synth-2 with a fifth of the subjects 3.5-8 m "
                                  "away; synth-4: synth-3 with patterned floors, walls, clutter "
                                  "and clothes; synth-1: the first, uniform generator."),
    split: str = typer.Option("train", help="synth-5 to synth-7: train (subjects 0-13, rooms "
                              "lab-a and lab-b) or test (held-out subjects 14-16 in room lab-c)."),
) -> None:
    """Render a synthetic follow-me dataset with pybullet (progress bar; both cores by default)."""
    from tqdm import tqdm

    from branchguard.data.loaders import save_dataset
    from branchguard.data.synth import (
        GENERATOR_VERSIONS,
        LAB_PEOPLE,
        default_ranges,
        generate,
        metadata,
    )
    from branchguard.data.synth5 import SPLITS

    if generator not in GENERATOR_VERSIONS:
        raise BranchguardError(f"--generator {generator}: one of {', '.join(GENERATOR_VERSIONS)}")
    if split not in SPLITS:
        raise BranchguardError(f"--split {split}: one of {', '.join(SPLITS)}")
    if split != "train" and generator not in LAB_PEOPLE:
        raise BranchguardError(f"--split {split}: only synth-5 to synth-7 have splits")
    ranges = default_ranges(generator, split)
    if LAB_PEOPLE.get(generator) == "mesh":
        from branchguard.data.meshpeople import require_anny

        require_anny()                       # before any work: one line, exit 2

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
        for im, po, vi in generate(n, seed, workers, ranges, version=generator):
            k = len(im)
            images[done:done + k], poses[done:done + k], visible[done:done + k] = im, po, vi
            done += k
            bar.update(k)
    save_dataset(out, images, poses, metadata(n, seed, ranges, version=generator), visible)
    console.print(f"wrote {out}: {n} frames, seed {seed}, generator {generator}"
                  f"{f' ({split} split)' if generator in LAB_PEOPLE else ''}, subject in view "
                  f"in {visible.mean():.0%}")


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
    for key in ("generator", "seed", "seeds", "predictor"):
        if key in ds.meta:
            console.print(f"  {key}: {ds.meta[key]}")


@app.command()
def flights(
    predictor: str = typer.Option("mocap", help="Who flies: mocap (round 0: the truth, with "
                                                "a perturbed target), frontnet or mbv2 "
                                                "(rounds 1+: the learned predictor, the truth "
                                                "taking over when the drone is far off)."),
    model: str = typer.Option("models/mbv2-8.bgm", help="frontnet / mbv2: the model file."),
    seeds: str = typer.Option(..., help="Flight seeds: 40, 40,41 or 40-49 (10 and above)."),
    duration: float = typer.Option(30.0, help="Simulated seconds per flight."),
    path: str = typer.Option("follow", help="The subject's path: follow or stand."),
    every: int = typer.Option(5, help="Keep every N-th captured frame (mocap captures at "
                                      "100 Hz: 5 keeps 20 frames per second)."),
    perturb_every: float = typer.Option(3.0, help="Redraw the target offset (distance, "
                                                  "lateral, altitude, yaw) every this many "
                                                  "seconds; 0: the nominal target."),
    expert_takeover: float = typer.Option(1.5, help="frontnet / mbv2: the truth steers while "
                                                    "the drone is more than this many metres "
                                                    "off its nominal target (0: never)."),
    out: str = typer.Option(..., help="Output file (.h5 or .npz)."),
    force: bool = typer.Option(False, help="Overwrite an existing output file."),
    world: str = typer.Option("lab:train", help="Where to fly: lab:train (training people "
                              "in a training-materials hall, through the camera model, as "
                              "synth-5), lab-mesh:train (the same with synth-6's mesh "
                              "people), lab-7:train (the same through synth-7's camera), "
                              "plain or textured (the first world)."),
) -> None:
    """Frames rendered along flown trajectories, labelled with the true pose and whether the
    head is in view (docs/data.md: on-policy data)."""
    import tempfile

    from branchguard.data.loaders import save_dataset
    from branchguard.flightsim.flight import PREDICTORS, FlightConfig, run_flight

    if world in ("lab", "lab-mesh", "lab-7"):
        raise BranchguardError(f"--world {world} is the held-out room and people: training "
                               f"data flies in {world}:train")

    seed_list = parse_seeds(seeds)
    if predictor not in PREDICTORS:
        raise BranchguardError(f"--predictor must be one of {', '.join(PREDICTORS)}, got "
                               f"{predictor!r}")
    if every < 1:
        raise BranchguardError(f"--every must be at least 1, got {every}")
    if perturb_every < 0 or expert_takeover < 0:
        raise BranchguardError("--perturb-every and --expert-takeover must be >= 0")
    if not out.endswith((".h5", ".hdf5", ".npz")):
        raise BranchguardError(f"--out {out}: use a .h5 or .npz file name")
    if os.path.exists(out) and not force:
        raise BranchguardError(f"{out} exists; pass --force to overwrite it")
    takeover = 0.0 if predictor == "mocap" else expert_takeover
    images, poses, visible, per_seed = [], [], [], []
    with tempfile.TemporaryDirectory(prefix="bg-flights-") as tmp:
        cfgs = [FlightConfig(predictor, model, s, duration, out=os.path.join(tmp, str(s)),
                             video=False, path=path, perturb_every_s=perturb_every,
                             expert_takeover_m=takeover, world=world) for s in seed_list]
        for cfg in cfgs:
            cfg.check()  # every flight's options before the first one flies
        def keep(image, truth, seen):
            images.append(image)
            poses.append(truth)
            visible.append(seen)

        for cfg in cfgs:
            before = len(images)
            summary = run_flight(cfg, on_frame=keep, frame_every=every)
            per_seed.append({"seed": cfg.seed, "frames": len(images) - before,
                             "crashed": summary.get("crashed"),
                             "expert_frames": summary.get("expert_frames")})
            console.print(f"seed {cfg.seed}: {len(images) - before} frames"
                          + (f", crashed at {summary['crashed']['t']} s"
                             if summary.get("crashed") else ""))
    if not images:
        raise BranchguardError("no frame was captured (every flight crashed at once?)")
    meta = {"format": "branchguard-poses", "generator": "flights-1", "predictor": predictor,
            "seeds": seed_list, "duration_s": duration, "path": path, "every": every,
            "perturb_every_s": perturb_every, "expert_takeover_m": takeover,
            "flights": per_seed, "n": len(images), "world": world}
    vis = np.array(visible, np.uint8)
    save_dataset(out, np.stack(images), np.stack(poses).astype(np.float32), meta, vis)
    console.print(f"wrote {out}: {len(images)} frames from {len(seed_list)} flights, subject "
                  f"in view in {vis.mean():.0%}")
