"""`branchguard plan`: choose N, cut points and K from the latency model."""

from __future__ import annotations

import json
import os

import typer
from rich.console import Console
from rich.table import Table

from branchguard.cli.common import parse_ints
from branchguard.errors import BranchguardError

app = typer.Typer(invoke_without_command=True)
console = Console()


def _row_table(rows, title: str) -> Table:
    table = Table(title=title)
    cols = ("N", "K", "trunk", "head", "A trunk", "B TX", "C branch", "D RX", "fog", "E head",
            "F e2e", "fps")
    for c in cols:
        table.add_column(c, justify="right")
    for r in rows:
        table.add_row(str(r.branches), str(r.verify), str(r.trunk_cut), str(r.head_cut),
                      *(f"{v:.1f}" for v in (r.trunk_ms, r.tx_ms, r.branch_ms, r.rx_ms,
                                             r.fog_ms, r.head_ms, r.e2e_ms, r.fps)))
    return table


@app.callback()
def plan(
    ctx: typer.Context,
    arch: str = typer.Option("mbv2", help="Only mbv2 (the multi-branch model) is planned."),
    branches: str = typer.Option("1,2,4,8", help="Branch counts N to consider."),
    verify: int = typer.Option(1, help="Branches the edge verifies per frame (K)."),
    branch_width: str = typer.Option("budget", help="budget or split."),
    device: str = typer.Option("gap8", help="Edge device profile: gap8 or host."),
    device_file: str | None = typer.Option(None, help="Your own device profile (TOML)."),
    link: str = typer.Option("aideck-wifi", help="Link profile: aideck-wifi or loopback."),
    link_file: str | None = typer.Option(None, help="Your own link profile (TOML)."),
    fog_device: str | None = typer.Option(None, help="Count fog compute with this device "
                                                     "profile (default: negligible)."),
    fog_device_file: str | None = typer.Option(None, help="...or with your own (TOML)."),
    json_out: str | None = typer.Option(None, "--json", help="Write the grid, best and "
                                                             "detection table here."),
    plot: str | None = typer.Option(None, help="Latency heatmaps PNG; the detection figure "
                                               "goes beside it (-detection.png)."),
    target_detect: float | None = typer.Option(None, help="Goal: P(detect) at least this..."),
    within: float = typer.Option(1.0, help="...within this many seconds..."),
    min_fps: float = typer.Option(0.0, help="...at no fewer frames per second."),
) -> None:
    """Latency of every cut pair and N on a device and link; the best split; detection odds."""
    if ctx.invoked_subcommand is not None:
        return
    from branchguard.planner.costmodel import detection_table, goal_search, grid
    from branchguard.planner.plots import detection_figure, latency_heatmaps
    from branchguard.planner.profiles import load_device, load_link

    if arch != "mbv2":
        raise BranchguardError(f"--arch {arch!r}: only mbv2 has a split to plan")
    ns = parse_ints(branches, "--branches")
    dev = load_device(device, device_file)
    lnk = load_link(link, link_file)
    fog = load_device(fog_device, fog_device_file) if (fog_device or fog_device_file) else None
    with console.status("evaluating every cut pair"):
        rows = grid(ns, verify, dev, lnk, branch_width, fog)
    best = min(rows, key=lambda r: r.e2e_ms)
    per_n = [min((r for r in rows if r.branches == n), key=lambda r: r.e2e_ms)
             for n in sorted({r.branches for r in rows})]
    console.print(_row_table(per_n, f"fastest split per N on {dev.name} + {lnk.name} [ms]"))
    console.print(f"[bold]best:[/] N={best.branches}, K={best.verify}, trunk cut "
                  f"{best.trunk_cut}, head cut {best.head_cut}: e2e {best.e2e_ms:.1f} ms, "
                  f"{best.fps:.1f} frame/s")
    detection = detection_table(rows)
    for d in detection:
        if d["dt_s"] == 2.0:
            console.print(f"  N={d['branches']} K={d['verify']}: P(detect within 2 s) = "
                          f"{d['p_detect']:.3f} at {d['fps']:.1f} frame/s")
    goal = None
    if target_detect is not None:
        hit, closest, p = goal_search(ns, target_detect, within, min_fps, dev, lnk,
                                      branch_width, fog)
        goal = {"target_detect": target_detect, "within_s": within, "min_fps": min_fps,
                "met": hit is not None, "choice": closest.as_dict(), "p_detect": p}
        if hit:
            console.print(f"[green]goal met[/]: N={hit.branches}, K={hit.verify}, trunk "
                          f"{hit.trunk_cut}, head {hit.head_cut}: {hit.fps:.1f} frame/s, "
                          f"P(detect within {within:g} s) = {p:.3f}")
        else:
            console.print(f"[red]no configuration meets the goal[/]; closest: "
                          f"N={closest.branches}, K={closest.verify}, trunk "
                          f"{closest.trunk_cut}, head {closest.head_cut}: {closest.fps:.1f} "
                          f"frame/s, P(detect within {within:g} s) = {p:.3f}")
    if json_out:
        with open(json_out, "w") as f:
            json.dump({"device": dev.name, "link": lnk.name, "branch_width": branch_width,
                       "grid": [r.as_dict() for r in rows], "best": best.as_dict(),
                       "detection": detection, "goal": goal}, f, indent=2)
        console.print(f"wrote {json_out}")
    if plot:
        base, ext = os.path.splitext(plot)
        latency_heatmaps(rows, max(ns), plot, f"{dev.name} + {lnk.name},")
        detection_figure(detection, f"{base}-detection{ext or '.png'}",
                         f"{dev.name} + {lnk.name}: detection within dt and frame rate")
        console.print(f"wrote {plot} and {base}-detection{ext or '.png'}")


@app.command()
def calibrate(
    model: str = typer.Option("models/mbv2-8.bgm", help="Integer model whose layers are timed."),
    out_dir: str = typer.Option(".", help="Where host.toml and loopback.toml are written."),
) -> None:
    """Measure the host (integer engine) and loopback (TCP) profiles on this machine."""
    from branchguard.engine import load_model
    from branchguard.planner.calibrate import calibrate_host, calibrate_loopback, to_toml

    qm = load_model(model)
    os.makedirs(out_dir, exist_ok=True)
    with console.status("timing the integer engine's layers"):
        host = calibrate_host(qm)
    with console.status("timing TCP loopback"):
        loop = calibrate_loopback()
    for name, d in (("host", host), ("loopback", loop)):
        path = os.path.join(out_dir, f"{name}.toml")
        with open(path, "w") as f:
            f.write(to_toml(d))
        console.print(f"wrote {path}")
