"""Security experiments on real processes: detection vs theory, the paper's in-field
timeline, and the attack matrix of docs/security.md."""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass

import numpy as np

from branchguard.detection import DTS, attack_outcome, cdf
from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
from branchguard.runtime.trust import TrustMonitor
from branchguard.sim.figures import timeline_figure
from branchguard.sim.launch import ServerProcess, fog_process


def fog(model: str, workdir: str, *extra: str) -> ServerProcess:
    return fog_process(model, workdir, *extra)


def random_model_file(branches: int, workdir: str) -> str:
    """A quantized random-weight MobileNetV2 with N branches (detection needs no accuracy)."""
    import torch

    from branchguard.engine import save_model
    from branchguard.models import Frontnet, MultiBranchMobileNetV2
    from branchguard.quant import quantize_models

    path = os.path.join(workdir, f"random-mbv2-{branches}.bgm")
    if not os.path.exists(path):
        torch.manual_seed(branches)
        split, fb = MultiBranchMobileNetV2(branches, 3, 8).eval(), Frontnet().eval()
        calib = np.random.default_rng(0).integers(0, 256, (16, 96, 160), dtype=np.uint8)
        save_model(quantize_models(split, fb, calib, {"split": split.config,
                                                      "fallback": fb.config}), path)
    return path


def _images(n: int = 16) -> np.ndarray:
    return np.random.default_rng(7).integers(0, 256, (n, 96, 160), dtype=np.uint8)


def detection_trials(model_path: str, verify: int, trials: int, workdir: str,
                     progress=None) -> dict:
    """``trials`` independent attacks (fresh session each; one random branch tampered in
    every reply from the first frame); frames and seconds until the edge's alarm."""
    from scipy import stats

    from branchguard.engine import load_model

    qm = load_model(model_path)
    n = qm.num_branches
    images = _images()
    frames, seconds, frame_s = [], [], []
    with fog(model_path, workdir, "--malicious", "tamper-one", "--set", "magnitude=flip") as f:
        edge = EdgeRuntime(qm, EdgeConfig("127.0.0.1", f.port, verify=verify, deadline_ms=2000,
                                          backoff_s=(0.001, 0.01)))
        for trial in range(trials):
            edge.connect()
            edge.monitor = TrustMonitor(edge.cfg.recovery_frames)
            t0 = time.perf_counter()
            k = 0  # verified frames: a frame without a usable reply is no trial
            for step in range(1, 200 * n + 1):  # bounded; P(no detection) = (1-K/N)^(100N)
                rec = edge.step(images[(trial + step) % len(images)])
                k += rec.match is not None
                if rec.match is False or k >= 100 * n:
                    break
            dt = time.perf_counter() - t0
            frames.append(k)
            seconds.append(dt)
            frame_s.append(dt / step)  # the frame rate counts every frame
            if progress:
                progress()
        edge.close()
    p = verify / n
    fps = 1.0 / float(np.mean(frame_s))
    f_arr, s_arr = np.array(frames), np.array(seconds)
    ks = None
    if p < 1:
        # Frames to detect are discrete (geometric), so a plain KS test against the step CDF
        # is wrong at the ties. The randomised probability integral transform
        # u = F(n - 1) + V (F(n) - F(n - 1)), V ~ U(0, 1), is exactly uniform under the
        # theory, and is tested against U(0, 1) (seeded, so the result is reproducible).
        v = np.random.default_rng(0).random(len(f_arr))
        lo, hi = cdf(f_arr - 1, p), cdf(f_arr, p)
        ks = stats.kstest(lo + v * (hi - lo), "uniform")
    return {"branches": n, "verify": verify, "trials": trials, "fps": fps,
            "frames_to_detect": frames, "seconds_to_detect": seconds,
            "p_within": {f"{dt}": float(np.mean(s_arr <= dt)) for dt in DTS},
            "theory_within": {f"{dt}": float(cdf(np.array(math.floor(fps * dt)), p))
                              for dt in DTS},
            "mean_frames": float(f_arr.mean()), "theory_mean_frames": 1.0 / p,
            "ks_statistic": None if ks is None else float(ks.statistic),
            "ks_pvalue": 1.0 if ks is None else float(ks.pvalue)}


def detection_figure(results: list[dict], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    for r in results:
        p = r["verify"] / r["branches"]
        f = np.sort(np.array(r["frames_to_detect"]))
        xs = np.arange(1, max(f.max(), 1) + 1)
        label = f"N={r['branches']} K={r['verify']}"
        line = axes[0].step(xs, [np.mean(f <= x) for x in xs], where="post",
                            label=f"{label} measured")[0]
        axes[0].plot(xs, cdf(xs, p), "--", color=line.get_color(),
                     label=f"{label} theory (KS p = {r['ks_pvalue']:.2f})")
    axes[0].set_xlabel("attacked frames until detection")
    axes[0].set_ylabel("P(detected)")
    axes[0].set_xscale("log")
    axes[0].legend(fontsize=7)
    axes[0].set_title("empirical CDF vs 1 - (1 - K/N)^n")
    labels = [f"N={r['branches']}\nK={r['verify']}\n{r['fps']:.0f} fps" for r in results]
    x = np.arange(len(results))
    axes[1].bar(x - 0.2, [r["p_within"]["2.0"] for r in results], 0.4, label="measured")
    axes[1].bar(x + 0.2, [r["theory_within"]["2.0"] for r in results], 0.4, label="theory")
    axes[1].axhline(0.95, color="gray", ls="--", lw=1, label="paper: 95 % within 2 s (N=8)")
    axes[1].set_xticks(x, labels)
    axes[1].set_ylabel("P(detected within 2 s)")
    axes[1].set_ylim(0, 1.05)
    axes[1].legend(fontsize=8)
    axes[1].set_title("detection within 2 s at the measured frame rate")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


@dataclass
class TimelinePhases:
    normal: int = 60          # frames of normal operation
    unverified: int = 60      # targeted attack, verification off
    verified: int = 80        # the same attack, verification on
    after: int = 100          # attack over: trust comes back


def security_timeline(model_path: str, workdir: str, phases: TimelinePhases,
                      target_x: float = 1.0, seed: int = 0) -> dict:
    """The paper's in-field demo on the runtime, with an oracle of the honest pose."""
    from branchguard.engine import Engine, load_model
    from branchguard.sim.sources import synth_sequence

    qm = load_model(model_path)
    oracle = Engine(qm)
    start = phases.normal + 1
    verify_from = start + phases.unverified
    end = verify_from + phases.verified
    total = end - 1 + phases.after
    rows = []
    with fog(model_path, workdir, "--malicious", "targeted", "--from-frame", str(start),
             "--to-frame", str(end), "--set", f"target_x={target_x}") as f:
        edge = EdgeRuntime(qm, EdgeConfig("127.0.0.1", f.port, verify=1, deadline_ms=2000))
        edge.connect()
        for k, (image, truth) in enumerate(synth_sequence(total, seed), start=1):
            edge.cfg.verify = 0 if start <= k < verify_from else 1
            rec = edge.step(image, truth)
            honest = oracle.infer(image[None])[0]
            rows.append({"seq": k, "t": rec.t, "state": rec.state, "source": rec.source,
                         "match": rec.match, "link": rec.link, "verify": edge.cfg.verify,
                         "pose": rec.pose, "honest": [float(v) for v in honest],
                         "truth": [float(v) for v in truth]})
        edge.close()

    def mean_shift(lo, hi):
        v = [r["pose"][0] - r["honest"][0] for r in rows if lo <= r["seq"] < hi and
             r["pose"] is not None and r["source"] == "fog"]
        return float(np.mean(v)) if v else None
    det, restored = attack_outcome(rows, verify_from, end, at=lambda r: r["seq"],
                                   alarm=lambda r: r["match"] is False,
                                   trusted=lambda r: r["state"] == "TRUSTED")
    t_verify = next(r["t"] for r in rows if r["seq"] == verify_from)
    t_end = next((r["t"] for r in rows if r["seq"] == end), None)
    fog_during_verified = sum(r["source"] == "fog" and verify_from <= r["seq"] < end
                              for r in rows)
    return {"phases": {"attack_start": start, "verification_on": verify_from, "attack_end": end,
                       "frames": total},
            "x_shift_unverified_m": mean_shift(start, verify_from),
            "x_shift_normal_m": mean_shift(1, start),
            "detected_frame": det["seq"] if det else None,
            "detection_delay_s": (det["t"] - t_verify) if det else None,
            "fog_frames_while_verified_attack": fog_during_verified,
            "trust_restored_frame": restored["seq"] if restored else None,
            "recovery_s": (restored["t"] - t_end) if restored and t_end is not None else None,
            "frames": rows}


def security_timeline_figure(result: dict, path: str) -> None:
    ph = result["phases"]
    timeline_figure(result["frames"], path,
                    [(ph["attack_start"], ph["verification_on"], "tab:orange",
                      "targeted attack, unverified"),
                     (ph["verification_on"], ph["attack_end"], "tab:red",
                      "the same attack, verified")], pose="x",
                    title="targeted attack: unverified (orange) then verified (red)")


def attack_matrix(model_path: str, workdir: str, frames: int, key_file: str | None,
                  modes: list[str], where: str, progress=None, verify: int = 1,
                  fog_args: tuple = ()) -> list[dict]:
    """Each attack mode for ``frames`` frames, through a MITM proxy or from a malicious fog;
    per mode, what the edge saw: verification alarms, protocol/auth rejections, link loss.
    ``fog_args`` go to every fog (e.g. ``("--backend", "fast")``: it starts faster)."""
    from branchguard.engine import load_model
    from branchguard.protocol.crypto import load_key

    qm = load_model(model_path)
    key = load_key(key_file) if key_file else None
    auth = ["--key-file", key_file, *fog_args] if key_file else [*fog_args]
    images = _images()
    out = []
    # through a proxy, one honest fog serves every mode's session (one process start, not
    # one per mode); a malicious fog is its own process per mode
    real = fog(model_path, workdir, *auth) if where != "fog" else None
    try:
        for mode in modes:
            out.append(_attack_one(model_path, workdir, qm, key, auth, images, mode, where,
                                   real, frames, verify, progress))
    finally:
        if real is not None:
            real.stop()
    return out


def _attack_one(model_path, workdir, qm, key, auth, images, mode, where, real, frames,
                verify, progress) -> dict:
    extra = ["--set", "delay_ms=400"] if mode == "delay" else []
    if mode == "replay" and frames <= 10:  # the default lag (10) would replay nothing
        # authenticated: a late frame ends the session and the proxy's history with it, so
        # replay the previous reply, which needs the least history to exist
        extra = ["--set", f"replay_lag={1 if key else max(1, frames // 2)}"]
    if where == "fog":
        servers = [fog(model_path, workdir, *auth, "--malicious", mode, "--from-frame", "1",
                       *extra)]
        port = servers[0].port
    else:
        proxy = ServerProcess(["attack", "proxy", "--listen", "127.0.0.1:0", "--upstream",
                               f"127.0.0.1:{real.port}", "--mode", mode, "--model",
                               model_path, *extra], workdir,
                              f"proxy-{mode}-{'auth' if key else 'plain'}")
        servers, port = [real, proxy], proxy.port
    try:
        edge = EdgeRuntime(qm, EdgeConfig("127.0.0.1", port, verify=verify, deadline_ms=250,
                                          key=key, backoff_s=(0.001, 0.01)))
        recs = []
        for k in range(frames):
            recs.append(edge.step(images[k % len(images)]))
            if progress:
                progress()
        edge.close()
    finally:
        for s in servers[-1:]:  # the proxy, or the malicious fog; the honest one serves on
            s.stop()
    # a malicious fog attacks every frame from the first; the proxy reports each it touches
    touched = frames if where == "fog" else len(servers[1].events("touched"))
    first = next((r for r in recs if r.match is False or not r.link), None)
    return {
        "mode": mode, "where": where, "auth": key is not None, "frames": frames,
        "touched": touched,
        "detected": sum(r.match is False for r in recs),
        "rejected": sum(not r.link and r.error.startswith(("protocol", "fog error"))
                        for r in recs),
        "late": sum(r.error.startswith("late") for r in recs),
        "link_lost": sum(not r.link for r in recs),
        "fog_output": sum(r.source == "fog" for r in recs),
        "first_reaction_frame": first.seq if first else None,
        "first_reaction_s": first.t - recs[0].t + recs[0].ms["e2e"] / 1000 if first else None,
        "errors": sorted({r.error.split(":")[0] + ": " + r.error.split(":", 1)[-1][:60]
                          for r in recs if r.error})[:3],
    }
