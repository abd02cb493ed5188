"""The paper's figures: latency heatmaps A-F over the cut points, detection bars vs fps."""

from __future__ import annotations

import numpy as np

from branchguard.detection import DTS
from branchguard.planner.costmodel import Row

PANELS = (("trunk_ms", "A: trunk"), ("tx_ms", "B: TX of T"), ("branch_ms", "C: verified branch"),
          ("rx_ms", "D: RX of all branches"), ("head_ms", "E: head"), ("e2e_ms", "F: end to end"))


def latency_heatmaps(rows: list[Row], branches: int, path: str, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sel = [r for r in rows if r.branches == branches]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5))
    for ax, (key, label) in zip(axes.flat, PANELS, strict=True):
        m = np.full((8, 8), np.nan)  # trunk cut 0..7 (rows) x head cut 1..8 (columns)
        for r in sel:
            m[r.trunk_cut, r.head_cut - 1] = getattr(r, key)
        im = ax.imshow(m, origin="lower", cmap="viridis")
        for (i, j), v in np.ndenumerate(m):
            if not np.isnan(v):
                ax.text(j, i, f"{v:.0f}" if v >= 10 else f"{v:.1f}", ha="center", va="center",
                        fontsize=7, color="white" if v < np.nanmean(m) else "black")
        ax.set_xticks(range(8), range(1, 9))
        ax.set_yticks(range(8), range(8))
        ax.set_xlabel("head cut ID")
        ax.set_ylabel("trunk cut ID")
        ax.set_title(f"{label} [ms]")
        fig.colorbar(im, ax=ax, shrink=0.8)
    best = min(sel, key=lambda r: r.e2e_ms)
    axes.flat[5].scatter([best.head_cut - 1], [best.trunk_cut], marker="*", s=250, c="red")
    fig.suptitle(f"{title} N={branches}, K={best.verify}: best trunk {best.trunk_cut}, head "
                 f"{best.head_cut}, {best.e2e_ms:.0f} ms ({best.fps:.1f} fps)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def detection_figure(detection: list[dict], path: str, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    configs = sorted({(d["branches"], d["verify"]) for d in detection})
    fig, ax = plt.subplots(figsize=(9, 4.5))
    width = 0.8 / len(DTS)
    for i, dt in enumerate(DTS):
        ps = [next(d["p_detect"] for d in detection if (d["branches"], d["verify"]) == c and
                   d["dt_s"] == dt) for c in configs]
        ax.bar(np.arange(len(configs)) + (i - (len(DTS) - 1) / 2) * width, ps, width,
               label=f"within {dt:g} s")
    ax.axhline(0.95, color="gray", ls="--", lw=1)
    ax.set_ylabel("P(detect one-branch attack)")
    ax.set_ylim(0, 1.05)
    ax.set_xticks(range(len(configs)), [f"N={n}, K={k}" for n, k in configs])
    ax.legend(loc="lower left", fontsize=8)
    ax2 = ax.twinx()
    fps = [next(d["fps"] for d in detection if (d["branches"], d["verify"]) == c)
           for c in configs]
    ax2.plot(range(len(configs)), fps, "ko-", label="frame rate")
    ax2.set_ylabel("frame rate [frame/s]")
    ax2.set_ylim(0, max(fps) * 1.2)
    ax.set_title(title or "detection probability and frame rate")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
