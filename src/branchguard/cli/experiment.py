"""`branchguard experiment ...`: the security experiments (detection, security-timeline,
attacks; docs/security.md) and the flight experiments (control, flight-attack;
docs/flight.md). The experiments themselves live in branchguard/experiments/."""

from __future__ import annotations

import os
import time

import typer

from branchguard.cli import flying, options
from branchguard.cli.common import check_folder, parse_ints, parse_seeds, warn_fog_share
from branchguard.errors import BranchguardError

experiment_app = typer.Typer(no_args_is_help=True)


def _workdir(out: str | None, default: str) -> str:
    import time

    path = out or time.strftime(f"runs/{default}-%Y%m%d-%H%M%S")
    os.makedirs(path, exist_ok=True)
    return path


@experiment_app.command("detection")
def detection(
    branches: str = typer.Option("2,4,8", help="Branch counts N (random-weight models)."),
    verify: str = typer.Option("1", help="Verified branches K per frame."),
    trials: int = typer.Option(200, help="Independent attack trials per configuration."),
    out: str | None = typer.Option(None, help="Output folder."),
    json_out: str | None = typer.Option(None, "--json", help="Results JSON (default OUT/)."),
    plot: str | None = typer.Option(None, help="Figure (default OUT/detection.png)."),
) -> None:
    """Measured frames/seconds to detect a one-branch attack vs 1 - (1 - K/N)^n (KS test)."""
    import json

    from rich.progress import Progress

    from branchguard.experiments.attacks import (
        detection_figure,
        detection_trials,
        random_model_file,
    )

    ns, ks = parse_ints(branches, "--branches"), parse_ints(verify, "--verify")
    if trials < 2:
        raise BranchguardError("--trials must be at least 2")
    work = _workdir(out, "detection")
    results = []
    configs = [(n, k) for n in ns for k in ks if k <= n]
    with Progress() as bar:
        task = bar.add_task("attack trials", total=trials * len(configs))
        for n, k in configs:
            model = random_model_file(n, work)
            r = detection_trials(model, k, trials, work, lambda: bar.advance(task))
            results.append(r)
            bar.console.print(f"N={n} K={k}: mean {r['mean_frames']:.2f} frames (theory "
                              f"{r['theory_mean_frames']:.2f}), {r['fps']:.1f} fps, P(2 s) "
                              f"{r['p_within']['2.0']:.3f} (theory {r['theory_within']['2.0']:.3f})"
                              f", KS p = {r['ks_pvalue']:.3f}")
    json_out = json_out or os.path.join(work, "detection.json")
    with open(json_out, "w") as f:
        json.dump({"results": results}, f, indent=2)
    detection_figure(results, plot or os.path.join(work, "detection.png"))
    print(f"wrote {json_out} and {plot or os.path.join(work, 'detection.png')}")


@experiment_app.command("security-timeline")
def security_timeline_command(
    model: str = typer.Option("models/mbv2-8.bgm", help="Integer model file."),
    target_x: float = typer.Option(1.0, help="x the attacker wants the head to output [m]."),
    out: str | None = typer.Option(None, help="Output folder."),
) -> None:
    """Normal flight, targeted attack unverified, the same attack verified, attack over."""
    import json

    from branchguard.experiments.attacks import (
        TimelinePhases,
        security_timeline,
        security_timeline_figure,
    )

    work = _workdir(out, "timeline")
    r = security_timeline(model, work, TimelinePhases(), target_x)
    with open(os.path.join(work, "timeline.json"), "w") as f:
        json.dump(r, f, indent=2)
    security_timeline_figure(r, os.path.join(work, "timeline.png"))
    shift = r["x_shift_unverified_m"]
    print(f"unverified attack moved x by {shift:+.2f} m on average" if shift is not None else
          "no fog output during the unverified attack")
    print(f"verified: detected at frame {r['detected_frame']} "
          f"({r['detection_delay_s']:.2f} s after verification came on); fog output during the "
          f"verified attack: {r['fog_frames_while_verified_attack']} frames; trust restored "
          f"at frame {r['trust_restored_frame']} ({r['recovery_s']:.2f} s after the attack)")
    print(f"wrote {work}/timeline.json and {work}/timeline.png")


@experiment_app.command("attacks")
def attacks_command(
    model: str | None = typer.Option(None, help="Model file (default: random N=8)."),
    frames: int = typer.Option(200, help="Frames per attack mode."),
    out: str | None = typer.Option(None, help="Output folder."),
) -> None:
    """Every attack mode via the MITM proxy (plain and authenticated) and from a malicious fog."""
    import json

    from rich.progress import Progress

    from branchguard.attacks.transforms import MODES
    from branchguard.experiments.attacks import attack_matrix, random_model_file
    from branchguard.protocol.crypto import write_key

    work = _workdir(out, "attacks")
    model = model or random_model_file(8, work)
    key = os.path.join(work, "psk.key")
    if not os.path.exists(key):
        write_key(key)
    runs = [("proxy", None), ("proxy", key), ("fog", None)]
    fog_modes = [m for m in MODES if m != "reorder"]
    rows = []
    with Progress() as bar:
        task = bar.add_task("attack frames", total=frames * (2 * len(MODES) + len(fog_modes)))
        for where, k in runs:
            rows += attack_matrix(model, work, frames, k, list(MODES) if where == "proxy"
                                  else fog_modes, where, lambda: bar.advance(task))
    with open(os.path.join(work, "attacks.json"), "w") as f:
        json.dump(rows, f, indent=2)
    print(f"{'where':<6} {'auth':<5} {'mode':<11} {'touched':>7} {'detected':>8} {'rejected':>8} "
          f"{'link lost':>9} {'fog out':>7} {'first':>6} {'delay s':>8}")
    for r in rows:
        d = "-" if r["first_reaction_s"] is None else f"{r['first_reaction_s']:.3f}"
        print(f"{r['where']:<6} {str(r['auth']):<5} {r['mode']:<11} {r['touched']:>7} "
              f"{r['detected']:>8} "
              f"{r['rejected']:>8} {r['link_lost']:>9} {r['fog_output']:>7} "
              f"{r['first_reaction_frame'] or '-':>6} {d:>8}")
    print(f"wrote {work}/attacks.json")

def _predictors(value: str) -> list[str]:
    from branchguard.flightsim.predictors import PREDICTORS

    names = [v.strip() for v in value.split(",") if v.strip()]
    bad = [n for n in names if n not in PREDICTORS]
    if not names or bad:
        raise BranchguardError(f"--predictors: choose from {', '.join(PREDICTORS)} "
                               f"(comma-separated), got {value!r}")
    return names


@experiment_app.command("control")
def control_command(
    flights: int = typer.Option(3, help="Flights per predictor (seeds 0..F-1)."),
    duration: float | None = typer.Option(None, help="Simulated seconds per flight (default: "
                                                     "the whole path)."),
    predictors: str = typer.Option("mocap,frontnet,mbv2", help="Comma-separated predictors."),
    model: str = flying.MODEL,
    verify: int = options.VERIFY,
    timing: str = flying.TIMING,
    json_out: str = typer.Option("runs/control.json", "--json", help="Results (JSON); a "
                                                                     "markdown table beside it."),
    plot: str | None = typer.Option(None, help="Bar chart of e_xy and e_theta (default: "
                                               "beside --json, .png)."),
    out: str | None = typer.Option(None, help="Folder for the flights (default: beside "
                                              "--json)."),
    feedforward: str = flying.FEEDFORWARD,
    lost: str = flying.LOST,
    pose_time: str = flying.POSE_TIME,
    geofence: float = flying.GEOFENCE,
    path: str = flying.PATH,
    seeds: str | None = typer.Option(None, help="Flight seeds, e.g. 3-7 or 0,4,9 (default: "
                                                "0..F-1)."),
    world: str = flying.WORLD,
    jobs: int = flying.JOBS,
    resume: bool = flying.RESUME,
) -> None:
    """The paper's control table: F flights per predictor on the same path."""
    from dataclasses import replace

    from branchguard.experiments.flight import control_experiment
    from branchguard.flightsim.predictors import SplitOptions

    names = _predictors(predictors)
    flying.check_jobs(jobs)
    if flights < 1:
        raise BranchguardError(f"--flights must be at least 1, got {flights}")
    base = flying.flight_config(model=model, duration=duration, timing=timing, path=path,
                                feedforward=feedforward, lost=lost, pose_time=pose_time,
                                geofence=geofence, world=world,
                                split=SplitOptions(verify=verify))
    for name in names:              # every flight's options, before the first flies
        replace(base, predictor=name).check()
    chosen = parse_seeds(seeds, allow_low=True) if seeds else list(range(flights))
    check_folder(json_out, "--json", create=True)  # runs/ is not in a fresh clone
    plot = plot or os.path.splitext(json_out)[0] + ".png"
    check_folder(plot, "--plot", create=True)
    work = out or os.path.splitext(json_out)[0] + "-flights"
    result = control_experiment(base, names, chosen, work, json_out, plot, jobs, resume,
                                _reused)
    for r in result["results"]:
        typer.echo(f"{r['predictor']:9s} e_xy {r['e_xy_mean']:.3f} +- {r['e_xy_std']:.3f} m, "
                   f"e_theta {r['e_theta_mean']:.3f} +- {r['e_theta_std']:.3f} rad "
                   f"({len(r['flights'])} flights, {r['crashes']} crashed)")
        for f in r["flights"]:
            warn_fog_share(f.get("fog_share"), f"{r['predictor']} seed {f['seed']}")
    typer.echo(f"wrote {json_out}, {os.path.splitext(json_out)[0]}.md and {plot}")


def _reused(cfg, summary: dict, reused: bool) -> None:
    if reused:
        typer.echo(f"{cfg.predictor} seed {cfg.seed}: finished before, reused ({cfg.out})")


def _recovery(value: str) -> int | str:
    """--recovery-frames: a number >= 1 or 'plan'."""
    v = value.strip()
    if v != "plan" and not (v.isdigit() and int(v) >= 1):
        raise BranchguardError(f"--recovery-frames must be a number >= 1 or 'plan', got "
                               f"{value!r}")
    return v if v == "plan" else int(v)


def _arms(verify: str, model: str, target_detect: float, within: float
          ) -> tuple[list[int], dict | None]:
    """--verify's arms (numbers and 'plan', in order, each K once) and the planner's choice."""
    from branchguard.experiments.flight import planner_k

    ks, planner = [], None
    for part in verify.split(","):
        part = part.strip()
        if part == "plan":
            k, planner = planner_k(model, target_detect, within)
        elif part.isdigit():
            k = int(part)
        else:
            raise BranchguardError(f"--verify {verify!r}: numbers and 'plan', e.g. 0,plan,1")
        if k not in ks:
            ks.append(k)
    if planner is not None:
        typer.echo(f"the planner picks K = {planner['verify']} of {planner['branches']} for "
                   f"P(detect within {within:g} s) >= {target_detect:g}: "
                   f"{planner['p_detect']:.3f} at {planner['fps']:.2f} frames/s, e2e "
                   f"{planner['e2e_ms']:.1f} ms")
    return ks, planner


def _attack_progress(k: int, seed: int, s: dict) -> None:
    a = s["attack"]
    det = "-" if a["detected_s"] is None else f"{a['detection_delay_s']:.2f} s"
    typer.echo(f"K={k} seed {seed}: e_xy {s['e_xy']:.3f} m; during the attack max "
               f"{a['max_e_xy_during_attack']} m; detected after {det}; hovered "
               f"{a['hover_s']:.1f} s; crashed {s['crashed'] or 'no'}")


def _print_arm(arm: dict) -> None:
    d = arm["detection_delay_s"]
    typer.echo(f"K={arm['verify']} (trust back after {arm['recovery_frames']} verified "
               f"frames): detected {arm['detected']}/{arm['flights']}"
               + (f", delay median {d['median']:.2f} s, max {d['max']:.2f} s" if d else "")
               + f" (theory P(<= 1 s) {arm['theory_p_detect_within_1s']:.3f}); follow "
               f"again {arm['follow_again_s']['per_flight']} s after; "
               f"{arm['crashes']} crashed")


@experiment_app.command("flight-attack")
def flight_attack_command(
    model: str = flying.MODEL,
    seeds: str = typer.Option("0", help="Flight seeds: a seed, a list (0,1,2) or a range "
                                        "(0-4); every K flies every seed."),
    verify: str = typer.Option("0,plan,1", help="Branches verified per frame, one arm each: "
                                                "numbers, and 'plan' for the K the planner "
                                                "picks for --target-detect within --within."),
    target_detect: float = typer.Option(0.95, help="'plan': P(detect a one-branch attacker) "
                                                   "at least this..."),
    within: float = typer.Option(1.0, help="... within this many seconds."),
    duration: float = typer.Option(60.0, help="Simulated seconds of each flight."),
    attack_from: float = typer.Option(20.0, help="Attack start (simulated s)."),
    attack_to: float = typer.Option(40.0, help="Attack end (simulated s)."),
    target_x: float = typer.Option(1.0, help="The targeted attack's fake distance x (m)."),
    attack_via: str = typer.Option("fog", help="fog (compromised) or proxy (man in the "
                                               "middle)."),
    path: str = flying.PATH,
    timing: str = flying.TIMING,
    out: str | None = typer.Option(None, help="Output folder (default runs/flight-attack-"
                                              "<timestamp>)."),
    lost: str = flying.LOST,
    pose_time: str = flying.POSE_TIME,
    geofence: float = flying.GEOFENCE,
    on_alarm: str = typer.Option(options.EDGE_DEFAULTS.on_alarm,
                                 help="What a verifying edge does on an alarm: watch (the "
                                      "edge's default: hover, turning to keep Frontnet's "
                                      "subject in view), hover (the paper's demonstration) "
                                      "or fallback (Frontnet onboard goes on following; "
                                      "docs/flight.md)."),
    recovery_frames: str = typer.Option("30", help="Verified frames before trust returns: a "
                                                   "number, or 'plan': per K, the fewest after "
                                                   "which a one-branch attacker still at work "
                                                   "would have been caught with "
                                                   "--target-detect probability."),
    world: str = flying.WORLD,
    feedforward: str = flying.FEEDFORWARD,
    jobs: int = flying.JOBS,
    resume: bool = flying.RESUME,
) -> None:
    """The targeted attack in flight on every seed, verification off (K = 0) and on (hover,
    or with --on-alarm fallback Frontnet, on alarm), with detection delays against the
    theory."""
    from branchguard.experiments.flight import flight_attack_experiment
    from branchguard.flightsim.predictors import SplitOptions

    flying.check_jobs(jobs)
    if not 0 <= attack_from < attack_to <= duration:
        raise BranchguardError("need 0 <= --attack-from < --attack-to <= --duration")
    chosen = parse_seeds(seeds, allow_low=True)
    split = SplitOptions(on_alarm=on_alarm, attack="targeted", attack_via=attack_via,
                         attack_settings=(f"target_x={target_x}",))
    base = flying.flight_config(model=model, duration=duration, timing=timing, path=path,
                                feedforward=feedforward, lost=lost, pose_time=pose_time,
                                geofence=geofence, world=world, split=split,
                                predictor="mbv2", attack_from_s=attack_from,
                                attack_to_s=attack_to)
    base.check()                    # every option, against the model's N, before any flight
    recovery = _recovery(recovery_frames)
    if not 0 < target_detect < 1:
        raise BranchguardError(f"--target-detect must be in (0, 1), got {target_detect}")
    ks, planner = _arms(verify, model, target_detect, within)
    out = out or time.strftime("runs/flight-attack-%Y%m%d-%H%M%S")
    result = flight_attack_experiment(base, chosen, ks, out, planner, _attack_progress,
                                      recovery, target_detect, jobs, resume)
    for arm in result["arms"]:
        _print_arm(arm)
    typer.echo(f"wrote {out}/flight-attack.json and {out}/flight-attack.png")
