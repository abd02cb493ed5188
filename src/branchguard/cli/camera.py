"""`branchguard camera ...`: the AI-deck camera model's profile and its calibration against
real frames (docs/camera.md)."""

from __future__ import annotations

import json
import math
import os
from dataclasses import replace

import numpy as np
import typer
from rich.console import Console

from branchguard.errors import BranchguardError

app = typer.Typer(no_args_is_help=True)
console = Console(soft_wrap=True)     # a markdown table stays one line a row
# Two real AI-deck frames shipped for the calibration (data/realframes/README.md)
DEFAULT_REAL = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data", "realframes")


def read_frames(folder: str) -> dict[str, np.ndarray]:
    """Every 160x96 frame of a folder: raw .u8 (15,360 bytes) or binary PGM (P5); a .pgm
    with a .u8 of the same name is read once."""
    from branchguard.data.frames import read_frame

    if not os.path.isdir(folder):
        raise BranchguardError(f"--real {folder}: no such folder")
    out = {}
    for name in sorted(os.listdir(folder)):
        stem, ext = os.path.splitext(name)
        if ext.lower() in (".u8", ".pgm", ".png", ".raw") and stem not in out:
            out[stem] = read_frame(os.path.join(folder, name))
    if not out:
        raise BranchguardError(f"--real {folder}: no .u8, .raw, .pgm or .png frames in it")
    return out


def run_meta() -> dict:
    """Where a measurement was made: the CPU, the commit, the command line."""
    import subprocess
    import sys

    from branchguard.engine.choose import cpu_name

    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=10, cwd=os.path.dirname(__file__)
                                ).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    return {"machine": f"{cpu_name()}, {os.cpu_count()} cores{_flags()}", "commit": commit,
            "command": "branchguard " + " ".join(sys.argv[1:])}


def _flags() -> str:
    """The x86 SIMD flags that decide the engine's paths, as /proc/cpuinfo lists them."""
    try:
        with open("/proc/cpuinfo") as f:
            words = set(f.read().split())
    except OSError:
        return ""
    have = [w for w in ("avx2", "avx512bw", "avx512_vnni") if w in words]
    return ", " + " ".join(have) if have else ""


def _cell(v: float) -> str:
    return "nan" if not math.isfinite(v) else (f"{v:.4f}" if abs(v) < 10 else f"{v:.2f}")


@app.command()
def calibrate(
    real: str = typer.Option(DEFAULT_REAL, show_default=False,
                             help="Folder of real 160x96 frames (.u8/.raw/.pgm/.png); "
                                  "default: the two shipped with branchguard."),
    n: int = typer.Option(60, "--n", help="Simulated frames to compare."),
    seed: int = typer.Option(0, help="Seed of the simulated frames."),
    split: str = typer.Option("train", help="Split of the simulated frames: train or test."),
    generator: str = typer.Option("synth-7", help="synth-7 (mesh people: the people extra; "
                                  "camera profile version 2), synth-6 (the same people, "
                                  "version 1) or synth-5 (capsule people, version 1)."),
    widen: float = typer.Option(0.3, help="Widen the real frames' span by this share of its "
                                "width (half each side) for the check."),
    json_out: str = typer.Option("", "--json", help="Also write the table as JSON."),
    figure: str = typer.Option("", help="Also draw the real frames, simulated ones and "
                               "their brightness against the radius (PNG)."),
    blur_sigma: float | None = typer.Option(None, help="Render with this lens blur sd "
                                            "(binned px) in place of the profile's, to fit "
                                            "it (docs/camera.md)."),
) -> None:
    """Image statistics of real frames beside simulated ones: one table, and whether each
    checked statistic's simulated median lies inside the real frames' widened span."""
    from tqdm import tqdm

    from branchguard.data import imagestats as st
    from branchguard.data.synth5 import SPLITS, LabRanges, LabRenderer

    if n < 1:
        raise BranchguardError(f"--n must be at least 1, got {n}")
    if split not in SPLITS:
        raise BranchguardError(f"--split {split}: one of {', '.join(SPLITS)}")
    if widen < 0:
        raise BranchguardError(f"--widen must be >= 0, got {widen}")
    if blur_sigma is not None and not (math.isfinite(blur_sigma) and blur_sigma >= 0):
        raise BranchguardError(f"--blur-sigma must be a number >= 0, got {blur_sigma}")
    from branchguard.data.synth import LAB_PEOPLE, LAB_PROFILE

    people = LAB_PEOPLE.get(generator)
    if people is None:
        raise BranchguardError(f"--generator {generator}: synth-5, synth-6 or synth-7")
    if people == "mesh":
        from branchguard.data.meshpeople import require_anny

        require_anny()
    frames = read_frames(real)
    real_stats = {k: st.frame_stats(v) for k, v in frames.items()}
    sigma = {k: st.fit_vignette_sigma(v) for k, v in frames.items()}
    rend = LabRenderer(seed, LabRanges(split=split), people=people,
                       profile=LAB_PROFILE[generator])
    if blur_sigma is not None:     # the same scenes and draws; only the lens's blur differs
        rend.camera.profile = replace(rend.camera.profile, blur_sigma_px=blur_sigma)
    blur = rend.camera.profile.blur_sigma_px
    images = [rend.render(i)[0] for i in tqdm(range(n), desc="rendering", unit="img",
                                              leave=False)]
    sims = [st.frame_stats(im) for im in images]
    rows, ok_all = [], True
    head = ["statistic", *frames, "span (widened)", "simulated median (p10-p90)", "inside"]
    console.print("| " + " | ".join(head) + " |")
    console.print("|" + "---|" * len(head))
    for key, what in st.STATS.items():
        reals = [real_stats[f][key] for f in frames]
        sim = np.array([s[key] for s in sims], np.float64)
        sim = sim[np.isfinite(sim)]
        med = float(np.median(sim)) if len(sim) else math.nan
        lo, hi = st.widened_span(reals, widen)
        inside = lo <= med <= hi if key in st.CHECKED else None
        ok_all &= inside is not False
        p10, p90 = (np.percentile(sim, (10, 90)) if len(sim) else (math.nan, math.nan))
        mark = {True: "yes", False: "NO", None: "-"}[inside]
        console.print(f"| {key} | " + " | ".join(_cell(v) for v in reals)
                      + f" | {_cell(lo)}..{_cell(hi)} | {_cell(med)} ({_cell(p10)}-{_cell(p90)})"
                      f" | {mark} |", highlight=False)
        rows.append({"statistic": key, "what": what, "real": dict(zip(frames, reals, strict=False)),
                     "span": [lo, hi], "sim_median": med, "sim_p10": float(p10),
                     "sim_p90": float(p90), "inside": inside})
    console.print("vignette sigma fitted to the real frames (px): "
                  + ", ".join(f"{k} {v:.1f}" for k, v in sigma.items()), highlight=False)
    console.print(f"{'all checked statistics inside' if ok_all else 'NOT all inside'} "
                  f"({', '.join(st.CHECKED)}; {n} {generator} {split} frames, seed {seed}, "
                  f"lens blur sd {blur:g} px)")
    if json_out:
        with open(json_out, "w") as f:
            json.dump({"rows": rows, "vignette_sigma_px": sigma, "n": n, "seed": seed,
                       "split": split, "generator": generator, "widen": widen,
                       "blur_sigma_px": blur, "all_inside": ok_all,
                       "meta": run_meta()}, f, indent=1)
    if figure:
        calibration_figure(frames, images, figure)
        console.print(f"figure: {figure}")
    if not ok_all:
        raise typer.Exit(1)


def calibration_figure(real: dict[str, np.ndarray], sims: list[np.ndarray], path: str) -> None:
    """Real frames, the first simulated ones, and the radial 95th-percentile brightness of
    each real frame beside the simulated frames' median and 10-90 % band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from branchguard.data.imagestats import radial_envelope

    shown = list(real.items()) + [(f"simulated {i}", im) for i, im in enumerate(sims[:4])]
    fig = plt.figure(figsize=(13, 6.5))
    for k, (name, im) in enumerate(shown):
        ax = fig.add_subplot(3, 3, k + 1)
        ax.imshow(im, cmap="gray", vmin=0, vmax=255)
        ax.set_title(name, fontsize=9)
        ax.axis("off")
    ax = fig.add_subplot(3, 3, (7, 9))
    for name, im in real.items():
        r, v = radial_envelope(im)
        ax.plot(r, v, lw=2, label=f"real: {name}")
    curves = [radial_envelope(im) for im in sims]
    length = min(len(c[0]) for c in curves)
    stack = np.array([c[1][:length] for c in curves])
    r = curves[0][0][:length]
    ax.fill_between(r, *np.percentile(stack, (10, 90), axis=0), alpha=0.3, color="gray",
                    label="simulated, 10-90 %")
    ax.plot(r, np.median(stack, axis=0), "k--", label="simulated, median")
    ax.set_xlabel("radius from the image centre [px]")
    ax.set_ylabel("95th-percentile brightness")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


@app.command()
def profile(name: str = typer.Argument("aideck-hm01b0-v2", help="Profile name or .toml path "
                                       "(aideck-hm01b0: version 1, synth-5 and synth-6's).")
            ) -> None:
    """The camera profile's numbers and the source of each."""
    from branchguard.data.camera import load_profile

    try:
        prof = load_profile(name)
    except FileNotFoundError:
        raise BranchguardError(f"camera profile {name}: no such profile") from None
    console.print(f"{prof.name}: full well {prof.full_well_e:.0f} e-, read noise "
                  f"{prof.read_noise_e:.2f} e-, {prof.e_per_dn:.2f} e-/DN at "
                  f"{prof.analog_gain:g}x gain", highlight=False)
    for key, src in prof.sources.items():
        console.print(f"  {key}: {src}", highlight=False)
