"""`branchguard attack proxy` and `branchguard experiment ...`."""

from __future__ import annotations

import contextlib
import logging
import os
import sys

import typer

from branchguard.cli.runtime import _parse_hostport
from branchguard.errors import BranchguardError

attack_app = typer.Typer(no_args_is_help=True)
experiment_app = typer.Typer(no_args_is_help=True)


@attack_app.command("proxy")
def proxy(
    listen: str = typer.Option("127.0.0.1:5006", help="Where edges connect (HOST:PORT)."),
    upstream: str = typer.Option("127.0.0.1:5005", help="The real fog (HOST:PORT)."),
    mode: str = typer.Option(..., help="tamper-one, tamper-all, targeted, replay, reorder, "
                                       "stale, delay, drop or garbage."),
    from_frame: int = typer.Option(1, help="First attacked frame (reply seq)."),
    to_frame: int | None = typer.Option(None, help="First frame after the attack (default: "
                                                   "never stops)."),
    model: str | None = typer.Option(None, help="The model (.bgm): needed by targeted."),
    set_: list[str] = typer.Option([], "--set", help="Attack parameter KEY=VALUE, repeatable: "
                                                     "branch, magnitude, target_x, replay_lag, "
                                                     "delay_ms, jitter_ms, drop_fraction, "
                                                     "garbage, seed."),
    attack_switch: bool = typer.Option(False, help="Attack only between SIGUSR1 and SIGUSR2 "
                                                   "(the frame window is ignored)."),
    port_file: str | None = typer.Option(None, help="Write the bound port here."),
    events: str | None = typer.Option(None, help="Append one JSON line per event here "
                                                 "(listening, touched, attack)."),
) -> None:
    """A man in the middle between edge and fog (for your own test rigs on loopback)."""
    import asyncio

    from branchguard.attacks.proxy import MitmProxy
    from branchguard.attacks.transforms import attack_config
    from branchguard.cli.runtime import _check_folder, event_writer, on_ready
    from branchguard.runtime.transport import listen as listen_on

    cfg = attack_config(mode, from_frame, to_frame, set_, attack_switch)
    host, port = _parse_hostport(listen, "--listen", any_port=True)
    _check_folder(port_file, "--port-file")
    _check_folder(events, "--events")
    qm = None
    if model:
        from branchguard.engine import load_model

        qm = load_model(model)
    if mode in ("targeted", "tamper-one", "tamper-all") and qm is None:
        raise BranchguardError(f"--mode {mode} needs --model (the attacker knows the model)")
    upstream_addr = _parse_hostport(upstream, "--upstream")
    sock = listen_on(host, port)
    logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                        format="%(asctime)s %(name)s: %(message)s")
    proxy_server = MitmProxy(cfg, upstream_addr, qm, event_writer(events))
    with contextlib.suppress(KeyboardInterrupt):
        asyncio.run(proxy_server.serve(sock, on_ready(port_file)))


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

    from branchguard.cli.plan import _ints
    from branchguard.experiments.attacks import (
        detection_figure,
        detection_trials,
        random_model_file,
    )

    ns, ks = _ints(branches, "--branches"), _ints(verify, "--verify")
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
