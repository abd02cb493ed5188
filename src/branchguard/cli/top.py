"""`branchguard fog top`: a live terminal view of a running fog (runtime/top.py)."""

from __future__ import annotations

import json
import time

import typer

from branchguard.errors import BranchguardError


def _ms(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}"


def _table(url: str, v):
    from rich.table import Table

    t = Table(title=f"fog {url.split('://', 1)[1].split('/', 1)[0]}, last {v.interval_s:.1f} s",
              title_justify="left", expand=False)
    t.add_column("")
    t.add_column("now", justify="right")
    t.add_column("since start", justify="right")
    t.add_row("sessions", str(v.sessions), "")
    t.add_row("replicas", str(v.replicas), "")
    for o in ("served", "declined", "dropped", "failed"):
        t.add_row(f"frames {o}", f"{v.rates[o]:.1f}/s", str(v.totals[o]))
    t.add_row("declined share", f"{100 * v.declined_share:.1f} %", "")
    t.add_row("connections", f"{v.connections_per_s:.2f}/s", "")
    for name, qs in v.latency_ms.items():
        t.add_row(f"{name} p50 / p95 / p99 (ms)",
                  " / ".join(_ms(qs[k]) for k in ("p50", "p95", "p99")), "")
    t.add_row("mean batch", "-" if v.batch_mean is None else f"{v.batch_mean:.2f}", "")
    t.add_row("auth failures", "", str(v.auth_failures))
    t.add_row("protocol errors", "", ", ".join(f"ERROR {c}: {n}" for c, n in
                                                sorted(v.errors.items())) or "0")
    t.add_row("refusals", "", ", ".join(f"REFUSE {c}: {n}" for c, n in
                                         sorted(v.refusals.items())) or "0")
    return t


def _edges(v):
    """One row per edge: open sessions with their rate, then the recently closed and how."""
    from rich.table import Table

    t = Table(title="edges (the fog's view: the edges' own verdicts stay on the edges)",
              title_justify="left", expand=False)
    for col, right in (("edge", False), ("peer", False), ("mode", False), ("state", False),
                       ("age s", True), ("served/s", True), ("served", True),
                       ("declined", True), ("ended", False)):
        t.add_column(col, justify="right" if right else "left")
    for r in v.edges:
        rate = r["served_per_s"]
        t.add_row(r["name"] or "-", r["peer"], "auth" if r["auth"] else "plain", r["state"],
                  f"{r['age_s']:.0f}", "-" if rate is None else f"{rate:.1f}", str(r["served"]),
                  str(r["declined"]), r["ended"] or "")
    return t


def _screen(url: str, v):
    from rich.console import Group

    return Group(_table(url, v), _edges(v)) if v.edges else _table(url, v)


def top_command(
    metrics: str = typer.Option(..., help="The fog's metrics endpoint: HOST:PORT (fog serve "
                                          "--metrics-port) or a URL."),
    interval: float = typer.Option(1.0, help="Seconds between refreshes (0.2-60)."),
    count: int = typer.Option(0, help="Stop after this many refreshes (0: until Ctrl-C)."),
    as_json: bool = typer.Option(False, "--json", help="One JSON object per refresh on "
                                                       "stdout instead of the live table."),
) -> None:
    """Sessions, frames/s by outcome, declines, latency percentiles (per replica too), errors,
    and one row per edge (name, peer, mode, frames/s, how its session ended) of a running
    fog, refreshed like htop. The edges' own verdicts (alarms, trust) never reach the fog;
    they are in each edge's run report (docs/runtime.md)."""
    from dataclasses import asdict

    from branchguard.runtime import top

    if not 0.2 <= interval <= 60:
        raise BranchguardError(f"--interval must be 0.2..60 s, got {interval}")
    if count < 0:
        raise BranchguardError(f"--count must be 0 or more, got {count}")
    url = top.metrics_url(metrics)
    prev = top.scrape(url)  # unreachable: one line, exit 2, before anything is drawn
    shown = 0

    def step():
        nonlocal prev
        time.sleep(interval)
        cur = top.scrape(url)
        v = top.view(prev, cur)
        prev = cur
        return v

    if as_json:
        try:
            while count == 0 or shown < count:
                typer.echo(json.dumps(asdict(step())), nl=True)
                shown += 1
        except KeyboardInterrupt:
            pass
        return
    from rich.live import Live

    try:
        with Live(_screen(url, top.view(prev, prev)), auto_refresh=False) as live:
            while count == 0 or shown < count:
                live.update(_screen(url, step()), refresh=True)
                shown += 1
    except KeyboardInterrupt:
        pass
