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


def flight_video(video: list, rows: list[dict], base: str, fps: int = 5) -> dict:
    """Onboard camera (predicted pose: red cross, true pose: green circle, projected with a
    level camera) beside the top view: an animated GIF (Pillow) of ``video``, 5 frames per
    simulated second, played in real time."""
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
    out = {"gif": base + ".gif", "mp4": None}
    anim.save(out["gif"], writer=PillowWriter(fps=fps), dpi=80)
    plt.close(fig)
    return out


MP4_MAX_FPS = 30  # a faster camera (mocap's 100 Hz) is subsampled to this


def _project(pose, scale: float):
    from branchguard.data.world import INTRINSICS

    if pose is None or pose[0] <= 0.05:
        return None
    fx, cx, cy = INTRINSICS["fx"], INTRINSICS["cx"], INTRINSICS["cy"]
    return (scale * (cx - fx * pose[1] / pose[0]), scale * (cy - fx * pose[2] / pose[0]))


def flight_mp4(clip: list, rows: list[dict], path: str, fps: float) -> dict | None:
    """Every captured frame (subsampled to at most MP4_MAX_FPS) as H.264: the onboard camera
    with the predicted (red cross) and true (green circle) subject, the top view with the
    drone's trail, and the source and trust state; drawn with Pillow, encoded by the ffmpeg
    that imageio-ffmpeg ships (the record extra). None without imageio-ffmpeg. Returns the
    path, frame count and rate."""
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    from PIL import Image, ImageDraw

    step = max(1, int(np.ceil(fps / MP4_MAX_FPS)))
    clip = clip[::step]
    rate = round(fps / step, 3)
    k, cam_w, cam_h, top = 3, 480, 288, 288
    subj = np.array([r["subject"] for r in rows])
    drone = np.array([r["drone"] for r in rows])
    pts = np.concatenate([subj[:, :2], drone[:, :2]])
    lo, hi = pts.min(0) - 1.0, pts.max(0) + 1.0
    span = float(max(hi - lo))

    def to_top(x, y):
        return (cam_w + 8 + (x - lo[0]) / span * (top - 16),
                top - 8 - (y - lo[1]) / span * (top - 16))

    path_xy = [to_top(x, y) for x, y in subj[:, :2]]
    times = np.array([r["t"] for r in rows])
    writer = imageio_ffmpeg.write_frames(path, (cam_w + top, cam_h), fps=rate, codec="libx264",
                                         macro_block_size=16, ffmpeg_log_level="error")
    writer.send(None)
    try:
        for t, image, row, frame in clip:
            canvas = Image.new("RGB", (cam_w + top, cam_h), "white")
            if image is not None:
                canvas.paste(Image.fromarray(image).resize((cam_w, cam_h), Image.NEAREST)
                             .convert("RGB"))
            d = ImageDraw.Draw(canvas)
            p = _project(frame["truth"], k)
            if p:
                d.ellipse((p[0] - 10, p[1] - 10, p[0] + 10, p[1] + 10), outline=(0, 255, 0),
                          width=3)
            p = _project(frame["pose"], k)
            if p:
                d.line((p[0] - 9, p[1] - 9, p[0] + 9, p[1] + 9), fill=(255, 0, 0), width=3)
                d.line((p[0] - 9, p[1] + 9, p[0] + 9, p[1] - 9), fill=(255, 0, 0), width=3)
            d.line(path_xy, fill=(150, 180, 230), width=1)
            i = min(len(rows) - 1, int(np.searchsorted(times, t)))
            trail = [to_top(x, y) for x, y in drone[max(0, i - 60):i + 1, :2]]
            if len(trail) > 1:
                d.line(trail, fill=(0, 0, 0), width=2)
            sx, sy = to_top(*subj[i, :2])
            d.ellipse((sx - 5, sy - 5, sx + 5, sy + 5), fill=(31, 119, 180))
            qx, qy = to_top(*drone[i, :2])
            d.rectangle((qx - 4, qy - 4, qx + 4, qy + 4), fill=(0, 0, 0))
            state = f"{row['source']} {row['trust']}".strip()
            alarm = row["trust"] in ("ALARM", "LINK_LOST") or row["hover"] or row["attack"]
            d.rectangle((0, 0, cam_w, 16), fill=(200, 30, 30) if alarm else (40, 40, 40))
            d.text((4, 2), f"t {t:5.1f} s  {state}{'  HOVER' if row['hover'] else ''}"
                           f"{'  ATTACK' if row['attack'] else ''}  e_xy {row['e_xy']:.2f} m",
                   fill="white")
            writer.send(np.asarray(canvas))
    finally:
        writer.close()
    return {"path": path, "frames": len(clip), "fps": rate}
