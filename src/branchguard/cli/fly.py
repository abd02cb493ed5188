"""`branchguard fly`: one closed-loop flight (docs/flight.md)."""

from __future__ import annotations

import time

import typer

from branchguard.cli import flying, options
from branchguard.cli.common import split_options, warn_fog_share
from branchguard.cli.options import PREDICTOR_HELP
from branchguard.errors import BranchguardError


def fly_command(
    predictor: str = typer.Option("mbv2", help=PREDICTOR_HELP),
    model: str = flying.MODEL,
    seed: int = typer.Option(0, help="Flight seed: the scene's appearance and noise."),
    duration: float | None = typer.Option(None, help="Simulated seconds (default: the whole "
                                                     "path, 73.8 s; stand: 60 s)."),
    path: str = flying.PATH,
    verify: int = options.VERIFY,
    on_alarm: str = options.ON_ALARM,
    deadline_ms: float = options.DEADLINE_MS,
    recovery_frames: int = options.RECOVERY_FRAMES,
    key_file: str | None = typer.Option(None, help="mbv2: authenticated mode with this key."),
    attack: str | None = typer.Option(None, help="mbv2: attack mode (docs/security.md), e.g. "
                                                 "targeted, tamper-one, drop."),
    attack_from: float | None = typer.Option(None, help="--attack: start (simulated s)."),
    attack_to: float | None = typer.Option(None, help="--attack: end (simulated s)."),
    attack_via: str = typer.Option("fog", help="--attack: fog (a compromised fog) or proxy "
                                               "(a man in the middle)."),
    set_: list[str] = typer.Option([], "--set", help="--attack parameter KEY=VALUE, e.g. "
                                                     "target_x=1.0."),
    timing: str = flying.TIMING,
    device: str = typer.Option("gap8", help="--timing model: the drone's device profile."),
    link: str = typer.Option("aideck-wifi", help="--timing model: the link profile."),
    video: bool = typer.Option(True, help="Write flight.gif and flight.mp4 (onboard camera + "
                                          "top view)."),
    record: str | None = typer.Option(None, help="Also write an MCAP recording here (for "
                                                 "Foxglove; the record extra; docs/flight.md)."),
    out: str | None = typer.Option(None, help="Output folder (default runs/fly-<predictor>-"
                                              "<timestamp>)."),
    feedforward: str = flying.FEEDFORWARD,
    lost: str = flying.LOST,
    pose_time: str = flying.POSE_TIME,
    geofence: float = flying.GEOFENCE,
    world: str = flying.WORLD,
    synthetic: str | None = typer.Option(None, help="--predictor synthetic: what it delivers, "
                                                    "e.g. 'latency_ms=18.3 sd=0.1,0.05,0.05,"
                                                    "0.2 corr_s=0.3 view=camera' (x, y, z "
                                                    "in m, phi in rad; docs/flight.md)."),
) -> None:
    """Fly the simulated drone after the walking subject on one predictor (docs/flight.md)."""
    from branchguard.flightsim.flight import run_flight
    from branchguard.flightsim.predictors import parse_synthetic

    spec = parse_synthetic(synthetic) if synthetic is not None else None
    out = out or time.strftime(f"runs/fly-{predictor}-%Y%m%d-%H%M%S")
    cfg = flying.flight_config(
        model=model, duration=duration, timing=timing, path=path, feedforward=feedforward,
        lost=lost, pose_time=pose_time, geofence=geofence, world=world,
        split=split_options(verify, on_alarm, deadline_ms, recovery_frames, key_file, attack,
                            attack_via, set_, device, link),
        predictor=predictor, seed=seed, attack_from_s=attack_from, attack_to_s=attack_to,
        out=out, video=video, record=record, synthetic=spec)
    if attack is not None:
        from branchguard.attacks.transforms import MODES, attack_config

        if attack not in MODES:
            raise BranchguardError(f"--attack must be one of {', '.join(MODES)}, got "
                                   f"{attack!r}")
        attack_config(attack, 1, None, list(set_))  # checks every --set
    cfg.check()
    s = run_flight(cfg)
    _print_flight(s)
    warn_fog_share(s.get("fog_share"), "this split flight")
    typer.echo(f"wrote {out}/flight.json, summary.json, trajectory.png, errors.png"
               + (", flight.gif" if s.get("video") else "")
               + (", flight.mp4" if s.get("mp4") else "") + (f", {record}" if record else ""))


def _print_flight(s: dict) -> None:
    line = (f"{s['predictor']} seed {s['seed']}: {s['duration_s']:.1f} s, e_xy {s['e_xy']:.3f} "
            f"m, e_theta {s['e_theta']:.3f} rad, {s['timing']['fps']:.1f} frames/s, "
            f"{s['sim_per_wall']:.2f} sim s per wall s")
    if s.get("crashed"):
        line += f"; crashed at {s['crashed']['t']:.1f} s ({s['crashed']['why']})"
    typer.echo(line)
    a = s.get("attack")
    if a:
        det = "never detected" if a["detected_s"] is None else \
            f"detected at {a['detected_s']:.2f} s ({a['detection_delay_s']:.2f} s after start)"
        typer.echo(f"attack {a['mode']} {a['from_s']:g}-{a['to_s']:g} s: {det}; hover "
                   f"{a['hover_s']:.1f} s; max e_xy during it {a['max_e_xy_during_attack']} m; "
                   f"trust restored at {a['trust_restored_s']}")
