"""benchmarks/fleet.py's report: the table rows, the medians over rounds, the fleet issue's
criteria and the figure, from the rows fleet.py measured."""

from __future__ import annotations

import numpy as np

HEADER = ("| pool | edges | frames/s in time | p50 ms | p95 ms | p99 ms | late | declined/s | "
          "mismatches | gateway cores | Ray system cores | replica cores |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|")


def table_row(row: dict) -> str:
    def c(k):
        v = row.get(f"{k}_cores")
        return "-" if v is None or (k != "gateway" and not row["pool"].startswith("ray")) \
            else f"{v:.2f}"
    return (f"| {row['pool']} | {row['edges']} | {row['goodput']:.1f} | {row['p50_ms']:.1f} | "
            f"{row['p95_ms']:.1f} | {row['p99_ms']:.1f} | {row['late']} | "
            f"{row['declined']:.1f} | {row['mismatches']} | {c('gateway')} | "
            f"{c('ray_system')} | {c('replicas')} |")


def medians(rows: list[dict]) -> list[dict]:
    """One row per (pool, edges): the median of every number over the rounds; mismatches
    and late replies summed."""
    out = []
    for key in dict.fromkeys((r["pool"], r["edges"]) for r in rows):
        rs = [r for r in rows if (r["pool"], r["edges"]) == key]
        med = {k: float(np.median([r[k] for r in rs])) for k in rs[0]
               if isinstance(rs[0][k], float) and all(r.get(k) is not None for r in rs)}
        out.append({**rs[0], **med, "late": sum(r["late"] for r in rs),
                    "mismatches": sum(r["mismatches"] for r in rs), "rounds": len(rs)})
    return out


def criteria(rows: list[dict], at_edges: int = 8) -> list[dict]:
    """Per round and pool, its saturated rate: the most frames/s in time over the edge
    counts. For a local pool, that as a share of the engine's rate measured just before and
    after that row; for a Ray pool of the same backend, as a share of the local pool's
    (raw, and with each divided by its own row's engine rate: the machine's drift between
    the two rows taken out), and the p50 it adds at ``at_edges`` edges."""
    out = []

    def peak(rnd, pool):
        rs = [r for r in rows if r["round"] == rnd and r["pool"] == pool]
        return max(rs, key=lambda r: r["goodput"]) if rs else None

    def at(rnd, pool):
        return next((r for r in rows if (r["round"], r["pool"], r["edges"])
                     == (rnd, pool, at_edges)), None)
    for rnd in sorted({r["round"] for r in rows}):
        pools = list(dict.fromkeys(r["pool"] for r in rows if r["round"] == rnd))
        for lp in [p for p in pools if p.startswith("local")]:
            loc = peak(rnd, lp)
            out.append({"round": rnd, "pool": lp, "edges": loc["edges"],
                        "engine_rate": loc["engine_rate"], "saturated": loc["goodput"],
                        "share_of_engine": loc["goodput"] / loc["engine_rate"]})
            for rp in [p for p in pools if p.startswith("ray")]:
                ray = peak(rnd, rp)
                if ray["backend"] != loc["backend"]:
                    continue
                lm, rm = at(rnd, lp), at(rnd, rp)
                out.append({"round": rnd, "pool": rp, "vs": lp, "edges": ray["edges"],
                            "saturated": ray["goodput"],
                            "share_of_local": ray["goodput"] / loc["goodput"],
                            "share_of_local_drift_free": (ray["goodput"] / ray["engine_rate"])
                            / (loc["goodput"] / loc["engine_rate"]),
                            "added_p50_ms": rm["p50_ms"] - lm["p50_ms"] if lm and rm else None})
    return out


def print_criteria(crit: list[dict], at_edges: int = 8) -> None:
    print("\ncriteria per round (saturated: the most frames/s in time over the edge counts):")
    for c in crit:
        if "share_of_engine" in c:
            print(f"  round {c['round'] + 1} {c['pool']}: {c['saturated']:.1f} frames/s at "
                  f"{c['edges']} edges = {100 * c['share_of_engine']:.1f} % of the engine's "
                  f"{c['engine_rate']:.1f}")
        else:
            added = "-" if c["added_p50_ms"] is None else f"{c['added_p50_ms']:+.1f} ms"
            print(f"  round {c['round'] + 1} {c['pool']}: {c['saturated']:.1f} frames/s at "
                  f"{c['edges']} edges = {100 * c['share_of_local']:.1f} % of {c['vs']} "
                  f"({100 * c['share_of_local_drift_free']:.1f} % drift-free); p50 at "
                  f"{at_edges} edges {added}")
    for pool in dict.fromkeys(c["pool"] for c in crit):
        cs = [c for c in crit if c["pool"] == pool]
        if "share_of_engine" in cs[0]:
            print(f"  median {pool}: {100 * np.median([c['share_of_engine'] for c in cs]):.1f} "
                  f"% of the engine")
        else:
            added = [c["added_p50_ms"] for c in cs if c["added_p50_ms"] is not None]
            print(f"  median {pool}: {100 * np.median([c['share_of_local'] for c in cs]):.1f} "
                  f"% of {cs[0]['vs']} ("
                  f"{100 * np.median([c['share_of_local_drift_free'] for c in cs]):.1f} % "
                  f"drift-free)" + (f"; adds {np.median(added):+.1f} ms p50 at {at_edges} "
                                    f"edges" if added else ""))


def engine_rates(rows: list[dict]) -> dict:
    """Per backend: the median, least and most of every engine rate this run measured."""
    out = {}
    for be in dict.fromkeys(r["backend"] for r in rows):
        v = [x for r in rows if r["backend"] == be
             for x in (r.get("engine_before"), r.get("engine_after"), r["engine_rate"])
             if x is not None]
        out[be] = (float(np.median(v)), min(v), max(v))
    return out


def plot(rows: list[dict], path: str, deadline_ms: float, rates: dict) -> None:
    """Throughput and p95 latency against the number of edges (the median rows), with the
    engine's rate of each backend (``rates``: median, least, most measured)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    for pool in dict.fromkeys(r["pool"] for r in rows):
        rs = [r for r in rows if r["pool"] == pool]
        m = [r["edges"] for r in rs]
        a.plot(m, [r["goodput"] for r in rs], "o-", label=pool)
        b.plot(m, [r["p95_ms"] for r in rs], "o-", label=pool)
    m_all = sorted({r["edges"] for r in rows})
    fps = rows[0]["offered"] / rows[0]["edges"]
    a.plot(m_all, [fps * x for x in m_all], "k:", lw=1, label=f"offered: {fps:.0f} frames/s "
                                                            f"per edge")
    a.set_ylim(0, 1.15 * max(max(r["goodput"] for r in rows),
                             *(v[0] for v in rates.values())))
    for (backend, (rate, lo, hi)), ls in zip(rates.items(), ("--", "-.", ":"), strict=False):
        a.axhline(rate, color="gray", ls=ls, lw=1,
                  label=f"{backend} engine alone, batch 16: {rate:.0f}/s "
                        f"(measured {lo:.0f}-{hi:.0f})")
    b.axhline(deadline_ms, color="tab:red", ls="--", lw=1, label="edge deadline")
    for ax, title, ylabel in ((a, "frames answered in time", "frames/s"),
                              (b, "p95 reply latency", "ms")):
        ax.set_xscale("log", base=2)
        ax.set_xlabel("edges (10 frames/s each)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
