"""`branchguard demo`: the main job (what `make demo` runs)."""

from __future__ import annotations

import time

import typer

from branchguard.cli import options
from branchguard.errors import BranchguardError


def demo_command(
    model: str = typer.Option("models/mbv2-8.bgm", help="Integer model file (.bgm)."),
    frames: int = typer.Option(300, help="Frames in the sequence."),
    attack_from: int = typer.Option(100, help="First frame the fog tampers with."),
    attack_to: int = typer.Option(200, help="First frame after the tampering."),
    verify: int = options.VERIFY,
    recovery_frames: int = options.RECOVERY_FRAMES,
    seed: int = typer.Option(0, help="Seed of the rendered sequence."),
    out: str | None = typer.Option(None, help="Output folder (default runs/demo-<timestamp>)."),
    source: str = typer.Option("synth", help="synth: a follow-me sequence rendered in the "
                                             "first world (fast); lab: held-out people in the "
                                             "held-out lab through the AI-deck camera model, "
                                             "the world the shipped models were trained for "
                                             "(each frame rendered: ~0.1-0.3 s)."),
) -> None:
    """Fog and edge processes on loopback; the fog tampers mid-run; the edge detects it."""
    from branchguard.sim.demo import DemoConfig, run_demo

    if frames < 1 or not 1 <= attack_from < attack_to:
        raise BranchguardError("need frames >= 1 and 1 <= --attack-from < --attack-to")
    if source not in ("synth", "lab"):
        raise BranchguardError(f"--source must be synth or lab, got {source!r}")
    out = out or time.strftime("runs/demo-%Y%m%d-%H%M%S")
    run_demo(DemoConfig(model, frames, attack_from, attack_to, verify,
                        recovery_frames=recovery_frames, seed=seed, out=out, source=source))
