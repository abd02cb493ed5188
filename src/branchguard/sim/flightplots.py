"""Figures of a flight: top view, errors over time, the onboard video (docs/flight.md)."""

from __future__ import annotations

import numpy as np

_TRUST_COLORS = {"ALARM": "tab:red", "RECOVERING": "tab:orange", "LINK_LOST": "tab:gray"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _title(summary: dict) -> str:
    s = f"{summary['predictor']} (seed {summary['seed']}): e_xy {summary['e_xy']:.2f} m, " \
        f"e_theta {summary['e_theta']:.2f} rad"
    if summary.get("verify") is not None:
        s += f", K={summary['verify']}"
    return s


def topview_plot(rows: list[dict], out: str, summary: dict) -> None:
    plt = _plt()
    subj = np.array([r["subject"] for r in rows])
    drone = np.array([r["drone"] for r in rows])
    target = np.array([r["target"] for r in rows])
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    ax.plot(subj[:, 0], subj[:, 1], color="tab:blue", lw=1.5, label="subject")
    ax.plot(target[:, 0], target[:, 1], color="tab:green", lw=1, ls="--",
            label="target (1.5 m in front)")
    ax.plot(drone[:, 0], drone[:, 1], color="black", lw=1, label="drone")
    attacked = np.array([r["attack"] for r in rows])
    if attacked.any():
        ax.plot(np.where(attacked, drone[:, 0], np.nan), np.where(attacked, drone[:, 1], np.nan),
                color="tab:red", lw=2, label="drone under attack")
    for i in range(0, len(rows), max(1, len(rows) // 15)):     # heading arrows
        ax.arrow(drone[i, 0], drone[i, 1], 0.3 * np.cos(drone[i, 3]), 0.3 * np.sin(drone[i, 3]),
                 head_width=0.08, color="black", alpha=0.6)
        ax.arrow(subj[i, 0], subj[i, 1], 0.3 * np.cos(subj[i, 2]), 0.3 * np.sin(subj[i, 2]),
                 head_width=0.08, color="tab:blue", alpha=0.6)
    ax.plot(*subj[0, :2], "o", color="tab:blue")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(_title(summary), fontsize=9)
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _shade(ax, t, mask, color, label):
    if not mask.any():
        return
    edges = np.flatnonzero(np.diff(np.r_[0, mask.astype(int), 0]))
    for j, (a, b) in enumerate(zip(edges[::2], edges[1::2], strict=True)):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], color=color, alpha=0.18,
                   label=label if j == 0 else None, lw=0)


def error_plot(rows: list[dict], out: str, summary: dict, ax=None, label=None) -> None:
    plt = _plt()
    t = np.array([r["t"] for r in rows])
    own = ax is None
    if own:
        fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    else:
        axes = [ax]
    axes[0].plot(t, [r["e_xy"] for r in rows], color="black", lw=1, label=label or "e_xy")
    a = summary.get("attack")
    if own:
        axes[1].plot(t, [r["e_theta"] for r in rows], color="black", lw=1)
        for axis in axes:
            for state, color in _TRUST_COLORS.items():
                _shade(axis, t, np.array([r["trust"] == state for r in rows]), color,
                       state.lower().replace("_", " "))
            _shade(axis, t, np.array([r["hover"] for r in rows]), "tab:purple", "hovering")
            if a:
                axis.axvline(a["from_s"], color="tab:red", ls="--", lw=1)
                axis.axvline(a["to_s"], color="tab:red", ls=":", lw=1)
                if a["detected_s"] is not None:
                    axis.axvline(a["detected_s"], color="tab:red", lw=1.5)
        axes[0].set_ylabel("e_xy (m)")
        axes[1].set_ylabel("e_theta (rad)")
        axes[1].set_xlabel("simulated time (s)")
        axes[0].set_title(_title(summary) + ("" if not a else
                          f"; attack {a['mode']} {a['from_s']:.0f}-{a['to_s']:.0f} s "
                          f"(dashed, dotted), detected at solid line"), fontsize=9)
        handles, labels = axes[0].get_legend_handles_labels()
        if labels:
            axes[0].legend(loc="upper left", fontsize=7, ncol=4)
        for axis in axes:
            axis.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out, dpi=110)
        plt.close(fig)


def flight_video(video: list, rows: list[dict], base: str, fps: int = 5) -> str:
    """Onboard camera (predicted pose: red cross, true pose: green circle, projected with a
    level camera) beside the top view; an animated GIF (Pillow), 5 frames per simulated
    second, played in real time."""
    plt = _plt()
    from matplotlib.animation import FuncAnimation, PillowWriter

    from branchguard.data.world import INTRINSICS

    fx, cx, cy = INTRINSICS["fx"], INTRINSICS["cx"], INTRINSICS["cy"]
    subj = np.array([r["subject"] for r in rows])
    drone = np.array([r["drone"] for r in rows])
    fig, (a_cam, a_top) = plt.subplots(1, 2, figsize=(9, 3.6),
                                       gridspec_kw={"width_ratios": [1.6, 1]})
    im = a_cam.imshow(video[0][1], cmap="gray", vmin=0, vmax=255)
    true_dot, = a_cam.plot([], [], "o", mfc="none", mec="lime", ms=12, mew=2, label="true")
    pred_dot, = a_cam.plot([], [], "x", color="red", ms=12, mew=2, label="predicted")
    a_cam.set_xlim(0, 160)
    a_cam.set_ylim(96, 0)
    a_cam.set_xticks([])
    a_cam.set_yticks([])
    a_cam.legend(loc="lower right", fontsize=7)
    text = a_cam.set_title("", fontsize=8)
    a_top.plot(subj[:, 0], subj[:, 1], color="tab:blue", lw=0.6, alpha=0.4)
    s_dot, = a_top.plot([], [], "o", color="tab:blue")
    d_dot, = a_top.plot([], [], "s", color="black")
    trail, = a_top.plot([], [], color="black", lw=1)
    a_top.set_aspect("equal")
    pad = 1.0
    a_top.set_xlim(min(subj[:, 0].min(), drone[:, 0].min()) - pad,
                   max(subj[:, 0].max(), drone[:, 0].max()) + pad)
    a_top.set_ylim(min(subj[:, 1].min(), drone[:, 1].min()) - pad,
                   max(subj[:, 1].max(), drone[:, 1].max()) + pad)
    a_top.grid(alpha=0.3)
    fig.tight_layout()

    def project(pose):
        if pose is None or pose[0] <= 0.05:
            return [], []
        return [cx - fx * pose[1] / pose[0]], [cy - fx * pose[2] / pose[0]]

    def draw(i):
        t, image, row, frame = video[i]
        im.set_data(image)
        true_dot.set_data(*project(frame["truth"]))
        pred_dot.set_data(*project(frame["pose"]))
        text.set_text(f"t = {t:5.1f} s  {row['source']} {row['trust']}"
                      f"{'  HOVER' if row['hover'] else ''}{'  ATTACK' if row['attack'] else ''}"
                      f"  e_xy {row['e_xy']:.2f} m")
        k = min(len(rows) - 1, int(np.searchsorted([r["t"] for r in rows], t)))
        s_dot.set_data([subj[k, 0]], [subj[k, 1]])
        d_dot.set_data([drone[k, 0]], [drone[k, 1]])
        lo = max(0, k - 60)
        trail.set_data(drone[lo:k + 1, 0], drone[lo:k + 1, 1])
        return im, true_dot, pred_dot, text, s_dot, d_dot, trail

    anim = FuncAnimation(fig, draw, frames=len(video), blit=False)
    out = base + ".gif"
    anim.save(out, writer=PillowWriter(fps=fps), dpi=80)
    plt.close(fig)
    return out
