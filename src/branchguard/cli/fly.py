"""`branchguard fly`, `branchguard experiment control` and `experiment flight-attack`."""

from __future__ import annotations

import os
import time

import typer

from branchguard.errors import BranchguardError

PREDICTOR_HELP = "mocap (ground truth + noise), frontnet (onboard), mbv2 (the split system)."


def _split(verify, on_alarm, deadline_ms, recovery_frames, key_file, attack, attack_via,
           set_, device, link):
    from branchguard.sim.predictors import SplitOptions

    return SplitOptions(verify, on_alarm, deadline_ms, recovery_frames, key_file, attack,
                        attack_via, tuple(set_), device, link)


PATH_HELP = ("The subject's path: follow (of increasing difficulty), follow-mirror (left and "
             "right swapped), stand, or a .toml / .json path file (docs/flight.md).")
FEEDFORWARD_HELP = ("Velocity feed-forward: subject (nanocockpit: the subject's velocity) or "
                    "target (the target's own, with the turn of the 1.5 m arm; docs/flight.md).")

def fly_command(
    predictor: str = typer.Option("mbv2", help=PREDICTOR_HELP),
    model: str = typer.Option("models/mbv2-8.bgm", help="Integer model file (.bgm): the split "
                                                        "model and its Frontnet fallback."),
    seed: int = typer.Option(0, help="Flight seed: the scene's appearance and noise."),
    duration: float | None = typer.Option(None, help="Simulated seconds (default: the whole "
                                                     "path, 73.8 s; stand: 60 s)."),
    path: str = typer.Option("follow", help=PATH_HELP),
    verify: int = typer.Option(1, help="mbv2: branches verified per frame (K; 0: off)."),
    on_alarm: str = typer.Option("fallback", help="mbv2: fallback (Frontnet) or hover on an "
                                                  "alarm or a lost link."),
    deadline_ms: float = typer.Option(250.0, help="mbv2: a later reply is link loss."),
    recovery_frames: int = typer.Option(30, help="mbv2: verified frames before trust returns."),
    key_file: str | None = typer.Option(None, help="mbv2: authenticated mode with this key."),
    attack: str | None = typer.Option(None, help="mbv2: attack mode (docs/security.md), e.g. "
                                                 "targeted, tamper-one, drop."),
    attack_from: float | None = typer.Option(None, help="--attack: start (simulated s)."),
    attack_to: float | None = typer.Option(None, help="--attack: end (simulated s)."),
    attack_via: str = typer.Option("fog", help="--attack: fog (a compromised fog) or proxy "
                                               "(a man in the middle)."),
    set_: list[str] = typer.Option([], "--set", help="--attack parameter KEY=VALUE, e.g. "
                                                     "target_x=1.0."),
    timing: str = typer.Option("model", help="model (the planner's target hardware) or host "
                                             "(this machine's wall clock)."),
    device: str = typer.Option("gap8", help="--timing model: the drone's device profile."),
    link: str = typer.Option("aideck-wifi", help="--timing model: the link profile."),
    video: bool = typer.Option(True, help="Write flight.gif and flight.mp4 (onboard camera + "
                                          "top view)."),
    record: str | None = typer.Option(None, help="Also write an MCAP recording here (for "
                                                 "Foxglove; the record extra; docs/flight.md)."),
    out: str | None = typer.Option(None, help="Output folder (default runs/fly-<predictor>-"
                                              "<timestamp>)."),
    feedforward: str = typer.Option("subject", help=FEEDFORWARD_HELP),
) -> None:
    """Fly the simulated drone after the walking subject on one predictor (docs/flight.md)."""
    from branchguard.sim.flight import FlightConfig, run_flight

    out = out or time.strftime(f"runs/fly-{predictor}-%Y%m%d-%H%M%S")
    cfg = FlightConfig(predictor, model, seed, duration, timing,
                       _split(verify, on_alarm, deadline_ms, recovery_frames, key_file, attack,
                              attack_via, set_, device, link), attack_from, attack_to, out, video,
                       path=path, record=record, feedforward=feedforward)
    if attack is not None:
        from branchguard.attacks.transforms import MODES, attack_config

        if attack not in MODES:
            raise BranchguardError(f"--attack must be one of {', '.join(MODES)}, got "
                                   f"{attack!r}")
        attack_config(attack, 1, None, list(set_))  # checks every --set
    cfg.check()
    s = run_flight(cfg)
    _print_flight(s)
    _warn_fog_share(s.get("fog_share"), "this split flight")
    typer.echo(f"wrote {out}/flight.json, summary.json, trajectory.png, errors.png"
               + (", flight.gif" if s.get("video") else "")
               + (", flight.mp4" if s.get("mp4") else "") + (f", {record}" if record else ""))


def _warn_fog_share(share: float | None, what: str) -> None:
    from branchguard.experiments.flight import FOG_SHARE_MIN

    if share is not None and share < FOG_SHARE_MIN:
        typer.echo(f"warning: only {100 * share:.0f} % of {what}'s poses came from the fog; it "
                   "flew mostly on the fallback or hovered: not a split flight", err=True)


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


def _predictors(value: str) -> list[str]:
    from branchguard.sim.predictors import PREDICTORS

    names = [v.strip() for v in value.split(",") if v.strip()]
    bad = [n for n in names if n not in PREDICTORS]
    if not names or bad:
        raise BranchguardError(f"--predictors: choose from {', '.join(PREDICTORS)} "
                               f"(comma-separated), got {value!r}")
    return names


def control_command(
    flights: int = typer.Option(3, help="Flights per predictor (seeds 0..F-1)."),
    duration: float | None = typer.Option(None, help="Simulated seconds per flight (default: "
                                                     "the whole path)."),
    predictors: str = typer.Option("mocap,frontnet,mbv2", help="Comma-separated predictors."),
    model: str = typer.Option("models/mbv2-8.bgm", help="Integer model file (.bgm)."),
    verify: int = typer.Option(1, help="mbv2: branches verified per frame."),
    timing: str = typer.Option("model", help="model or host."),
    json_out: str = typer.Option("runs/control.json", "--json", help="Results (JSON); a "
                                                                     "markdown table beside it."),
    plot: str = typer.Option("runs/control.png", help="Bar chart of e_xy and e_theta."),
    out: str | None = typer.Option(None, help="Folder for the flights (default: beside "
                                              "--json)."),
    feedforward: str = typer.Option("subject", help=FEEDFORWARD_HELP),
    path: str = typer.Option("follow", help=PATH_HELP),
    seeds: str | None = typer.Option(None, help="Flight seeds, e.g. 3-7 or 0,4,9 (default: "
                                                "0..F-1)."),
) -> None:
    """The paper's control table: F flights per predictor on the same path."""
    from branchguard.experiments.flight import control_experiment

    names = _predictors(predictors)
    if flights < 1:
        raise BranchguardError(f"--flights must be at least 1, got {flights}")
    from branchguard.cli.runtime import _check_folder

    _check_folder(json_out, "--json")
    _check_folder(plot, "--plot")
    work = out or os.path.splitext(json_out)[0] + "-flights"
    from branchguard.sim.followme import FEEDFORWARDS

    if feedforward not in FEEDFORWARDS:
        raise BranchguardError(f"--feedforward must be one of {', '.join(FEEDFORWARDS)}, got "
                               f"{feedforward!r}")
    from branchguard.cli.dataset import parse_seeds
    from branchguard.sim import path as paths

    paths.route(path)  # a bad path or path file: one line, before any flight
    chosen = parse_seeds(seeds, allow_low=True) if seeds else None
    result = control_experiment(names, flights, duration, model, verify, timing, work, json_out,
                                plot, feedforward, path, chosen)
    for r in result["results"]:
        typer.echo(f"{r['predictor']:9s} e_xy {r['e_xy_mean']:.3f} +- {r['e_xy_std']:.3f} m, "
                   f"e_theta {r['e_theta_mean']:.3f} +- {r['e_theta_std']:.3f} rad "
                   f"({len(r['flights'])} flights, {r['crashes']} crashed)")
        for f in r["flights"]:
            _warn_fog_share(f.get("fog_share"), f"{r['predictor']} seed {f['seed']}")
    typer.echo(f"wrote {json_out}, {os.path.splitext(json_out)[0]}.md and {plot}")


def flight_attack_command(
    model: str = typer.Option("models/mbv2-8.bgm", help="Integer model file (.bgm)."),
    seed: int = typer.Option(0, help="Flight seed."),
    duration: float = typer.Option(60.0, help="Simulated seconds of each flight."),
    attack_from: float = typer.Option(20.0, help="Attack start (simulated s)."),
    attack_to: float = typer.Option(40.0, help="Attack end (simulated s)."),
    target_x: float = typer.Option(1.0, help="The targeted attack's fake distance x (m)."),
    attack_via: str = typer.Option("fog", help="fog (compromised) or proxy (man in the "
                                               "middle)."),
    path: str = typer.Option("stand", help=PATH_HELP),
    timing: str = typer.Option("model", help="model or host."),
    out: str | None = typer.Option(None, help="Output folder (default runs/flight-attack-"
                                              "<timestamp>)."),
) -> None:
    """The targeted attack in flight, verification off (K=0) and on (K=1, hover on alarm)."""
    from branchguard.experiments.flight import flight_attack_experiment

    if not 0 <= attack_from < attack_to <= duration:
        raise BranchguardError("need 0 <= --attack-from < --attack-to <= --duration")
    out = out or time.strftime("runs/flight-attack-%Y%m%d-%H%M%S")
    result = flight_attack_experiment(model, seed, duration, attack_from, attack_to, target_x,
                                      attack_via, timing, out, path)
    for s in result["flights"]:
        a = s["attack"]
        det = "-" if a["detected_s"] is None else f"{a['detection_delay_s']:.2f} s"
        typer.echo(f"K={s['verify']}: e_xy {s['e_xy']:.3f} m; during the attack max "
                   f"{a['max_e_xy_during_attack']} m, mean {a['mean_e_xy_during_attack']} m; "
                   f"detected after {det}; hovered {a['hover_s']:.1f} s; trust restored at "
                   f"{a['trust_restored_s']}")
    typer.echo(f"wrote {out}/flight-attack.json and {out}/flight-attack.png")
