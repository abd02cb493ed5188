"""The paper's flight experiments: the control table and the attack in flight (docs/flight.md)."""

from __future__ import annotations

import json
import os
from dataclasses import replace

import numpy as np

from branchguard.experiments.flights import fly_all
from branchguard.flightsim import path
from branchguard.flightsim.flight import FlightConfig
from branchguard.flightsim.predictors import SplitOptions

OUTPUTS = ("x", "y", "z", "phi")
PAPER = {"mocap": (0.18, 0.21), "frontnet": (0.99, 0.75), "mbv2": (0.68, 0.49)}


def control_experiment(base: FlightConfig, predictors: list[str], seeds: list[int],
                       work: str, json_out: str, plot: str, jobs: int = 1,
                       resume: bool = False, on_done=None) -> dict:
    """Each predictor flown on each seed: ``base`` varied in its predictor, seed and output
    folder only (every other option is the same for every flight of the table). ``jobs``,
    ``resume``, ``on_done``: experiments/flights.py."""
    os.makedirs(work, exist_ok=True)
    cfgs = [replace(base, predictor=name, seed=seed, video=False,
                    out=os.path.join(work, f"{name}-seed{seed}"))
            for name in predictors for seed in seeds]
    summaries = iter(fly_all(cfgs, jobs, resume, on_done))
    results = []
    for name in predictors:
        runs = []
        for seed in seeds:
            s = next(summaries)
            runs.append({"seed": seed, "e_xy": s["e_xy"], "e_theta": s["e_theta"],
                         "crashed": s["crashed"], "fps": s["timing"]["fps"],
                         "fog_share": s.get("fog_share"),
                         "sim_per_wall": s["sim_per_wall"], "wall_s": s["wall_s"]})
        quality = prediction_quality([os.path.join(work, f"{name}-seed{seed}")
                                      for seed in seeds])
        exy = np.array([r["e_xy"] for r in runs])
        eth = np.array([r["e_theta"] for r in runs])
        results.append({"predictor": name, "flights": runs,
                        "e_xy_mean": round(float(exy.mean()), 4),
                        "e_xy_std": round(float(exy.std()), 4),
                        "e_theta_mean": round(float(eth.mean()), 4),
                        "e_theta_std": round(float(eth.std()), 4),
                        "crashes": sum(r["crashed"] is not None for r in runs),
                        "fps": runs[0]["fps"], "prediction": quality})
    segments = path.get(base.path)
    out = {"results": results,
           "path": {"name": base.path, "seconds": base.duration_s or path.duration(segments),
                    "segments": [s.name for s in segments]},
           "timing": base.timing, "verify": base.split.verify, "model": base.model,
           "feedforward": base.feedforward, "lost": base.lost, "pose_time": base.pose_time,
           "geofence_m": base.geofence_m, "world": base.world}
    with open(json_out, "w") as f:
        json.dump(out, f, indent=2)
    with open(os.path.splitext(json_out)[0] + ".md", "w") as f:
        f.write(control_table(out))
    control_figure(out, plot)
    return out


def prediction_quality(folders: list[str]) -> dict:
    """How good the poses were in flight (every frame that produced one, before a crash):
    the share of frames with the head in the camera's view; over those, R2 and MAE per
    output and the bias of x (predicted - true) by true distance."""
    pose, truth, seen = [], [], []
    for d in folders:
        with open(os.path.join(d, "flight.json")) as f:
            for fr in json.load(f)["frames"]:
                if fr["pose"] is not None:
                    pose.append(fr["pose"])
                    truth.append(fr["truth"])
                    seen.append(bool(fr["visible"]))   # the world's own camera and label
    if not pose:
        return {"frames": 0}
    p, t = np.array(pose), np.array(truth)
    err = p - t
    err[:, 3] = (err[:, 3] + np.pi) % (2 * np.pi) - np.pi
    in_view = np.array(seen)
    v = in_view if in_view.sum() > 1 else np.ones(len(t), bool)
    r2 = 1 - (err[v] ** 2).sum(0) / ((t[v] - t[v].mean(0)) ** 2).sum(0)
    bins = [(-np.inf, 1.0), (1.0, 1.3), (1.3, 1.7), (1.7, np.inf)]
    bias = {}
    for lo, hi in bins:
        m = in_view & (t[:, 0] >= lo) & (t[:, 0] < hi)
        key = f"{lo:g}-{hi:g} m" if np.isfinite(lo) and np.isfinite(hi) else \
            (f"< {hi:g} m" if np.isfinite(hi) else f">= {lo:g} m")
        bias[key] = {"frames": int(m.sum()),
                     "x_bias_m": round(float(err[m, 0].mean()), 3) if m.any() else None}
    return {"frames": len(p), "in_view": round(float(in_view.mean()), 3),
            "r2": dict(zip(OUTPUTS, (round(float(x), 3) for x in r2), strict=True)),
            "mae": dict(zip(OUTPUTS, (round(float(x), 3) for x in np.abs(err[v]).mean(0)),
                        strict=True)),
            "x_bias_by_distance": bias}


FOG_SHARE_MIN = 0.9  # a split flight with fewer fog poses than this is flagged


def fog_share_note(r: dict) -> str:
    """'' or, for split flights, the lowest share of poses from the fog, flagged below 90 %."""
    shares = [f["fog_share"] for f in r["flights"] if f.get("fog_share") is not None]
    if not shares:
        return "-"
    low = min(shares)
    return f"{100 * low:.0f} %" + (" (!)" if low < FOG_SHARE_MIN else "")


def control_table(result: dict) -> str:
    rows = ["| predictor | frames/s | e_xy (m) | e_theta (rad) | crashed | fog poses (min) | "
            "paper e_xy | paper e_theta | per flight e_xy |", "|---" * 9 + "|"]
    for r in result["results"]:
        p = PAPER.get(r["predictor"], ("-", "-"))
        per = ", ".join(f"{f['e_xy']:.2f}" for f in r["flights"])
        rows.append(f"| {r['predictor']} | {r['fps']:.1f} | {r['e_xy_mean']:.2f} +- "
                    f"{r['e_xy_std']:.2f} | {r['e_theta_mean']:.2f} +- {r['e_theta_std']:.2f} | "
                    f"{r['crashes']}/{len(r['flights'])} | {fog_share_note(r)} | {p[0]} | "
                    f"{p[1]} | {per} |")
    if any(fog_share_note(r).endswith("(!)") for r in result["results"]):
        rows.append(f"\n(!) a split flight with under {100 * FOG_SHARE_MIN:.0f} % of its poses "
                    "from the fog flew mostly on the fallback: it is not a split flight.")
    return "\n".join(rows) + "\n"


def control_figure(result: dict, out: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [r["predictor"] for r in result["results"]]
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.4))
    for ax, key, unit in ((axes[0], "e_xy", "m"), (axes[1], "e_theta", "rad")):
        x = np.arange(len(names))
        ours = [r[f"{key}_mean"] for r in result["results"]]
        err = [r[f"{key}_std"] for r in result["results"]]
        paper = [PAPER.get(n, (np.nan, np.nan))[0 if key == "e_xy" else 1] for n in names]
        ax.bar(x - 0.2, ours, 0.4, yerr=err, label="branchguard (sim)", color="tab:blue")
        ax.bar(x + 0.2, paper, 0.4, label="paper (real flights)", color="tab:gray")
        for xi, r in zip(x, result["results"], strict=True):
            for f in r["flights"]:
                ax.plot(xi - 0.2, f[key], "k.", ms=4)
        ax.set_xticks(x, names)
        ax.set_ylabel(f"{key} ({unit})")
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"control error, {len(result['results'][0]['flights'])} flights per "
                 f"predictor, {result['timing']} timing", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def planner_k(model: str, target: float = 0.95, within_s: float = 1.0,
              device: str = "gap8", link: str = "aideck-wifi") -> tuple[int, dict]:
    """The smallest-latency K for P(detect a one-branch attacker within ``within_s``) >=
    ``target`` with this model's cuts, at the frame rate the flight has with that K (the
    planner's latency model on the .bgm's own layers, on the 2 ms physics grid:
    flightsim/timing.py), as ``plan --target-detect --within`` decides for a fixed split."""
    import math

    from branchguard.detection import p_detect
    from branchguard.engine import load_model
    from branchguard.flightsim.crazyflie import PHYSICS_HZ
    from branchguard.flightsim.timing import split_timing

    m = load_model(model)
    n, step = m.num_branches, 1.0 / PHYSICS_HZ
    rows = []
    for k in range(1, n + 1):
        e2e = split_timing(m, k, device, link).latency("fog", True, True, 0.25)
        fps = 1.0 / (math.ceil(e2e / step - 1e-6) * step)
        rows.append({"verify": k, "branches": n, "fps": round(fps, 3),
                     "e2e_ms": round(1000 * e2e, 3), "p_detect": round(p_detect(k, n, fps,
                                                                                within_s), 4)})
    ok = [r for r in rows if r["p_detect"] >= target]
    best = min(ok, key=lambda r: (r["e2e_ms"], r["verify"])) if ok else \
        max(rows, key=lambda r: (r["p_detect"], -r["e2e_ms"]))
    return best["verify"], {**best, "met": bool(ok), "target": target, "within_s": within_s,
                            "device": device, "link": link, "table": rows}


def _follow_again_s(rows: list[dict], attack_to: float, limit_m: float = 1.0) -> float | None:
    """Seconds after the attack until the drone is back within ``limit_m`` of its target,
    following (neither hovering nor searching) (None: never in this flight)."""
    back = next((r for r in rows if r["t"] >= attack_to and not r["hover"]
                 and not r.get("search") and r["e_xy"] < limit_m), None)
    return None if back is None else round(back["t"] - attack_to, 3)


def _arm(k: int, flights: list[dict], rows: list[list[dict]], attack_to: float,
         n_branches: int) -> dict:
    """One verification setting's flights, summarised: detections against the theory."""
    from branchguard.detection import p_detect

    att = [f["attack"] for f in flights]
    delays = [a["detection_delay_s"] for a in att if a["detection_delay_s"] is not None]
    fps = float(np.median([f["timing"]["fps"] for f in flights]))

    def stat(key):
        v = [a[key] for a in att if a[key] is not None]
        return {"median": round(float(np.median(v)), 4), "max": round(float(np.max(v)), 4)} \
            if v else None
    again = [_follow_again_s(r, attack_to) for r in rows]
    return {"verify": k, "flights": len(flights), "seeds": [f["seed"] for f in flights],
            "crashes": sum(f["crashed"] is not None for f in flights),
            "detected": len(delays), "fps": round(fps, 3),
            "detection_delay_s": {"median": round(float(np.median(delays)), 4),
                                  "max": round(float(np.max(delays)), 4)} if delays else None,
            "theory_p_detect_within_1s": round(p_detect(k, n_branches, fps, 1.0), 4)
            if k else 0.0,
            "measured_detected_within_1s": sum(d <= 1.0 for d in delays) / len(flights),
            "hover_s": stat("hover_s"),
            "follow_again_s": {"median": float(np.median([a for a in again if a is not None]))
                               if any(a is not None for a in again) else None,
                               "max": None if None in again else max(again),
                               "per_flight": again},
            "max_e_xy_before": stat("max_e_xy_before_attack"),
            "max_e_xy_during": stat("max_e_xy_during_attack"),
            "mean_e_xy_during": stat("mean_e_xy_during_attack"),
            "mean_e_xy_after": stat("mean_e_xy_after_attack")}


def flight_attack_experiment(base: FlightConfig, seeds: list[int], verifies: list[int],
                             out: str, planner: dict | None = None, progress=None,
                             recovery: int | str = 30, confidence: float = 0.95,
                             jobs: int = 1, resume: bool = False) -> dict:
    """``base`` (the split predictor with its attack, window and reaction) flown for each K
    in ``verifies`` (0: trusting the fog) on each seed. ``recovery``: the verified frames
    before trust returns, or "plan" (detection.recovery_frames of each K at
    ``confidence``). ``jobs``, ``resume``: experiments/flights.py."""
    from branchguard.detection import recovery_frames
    from branchguard.engine import load_model

    os.makedirs(out, exist_ok=True)
    n = load_model(base.model).num_branches
    recs = {k: recovery if recovery != "plan" else
            (recovery_frames(k, n, confidence) if k else SplitOptions().recovery_frames)
            for k in verifies}
    cfgs = [replace(base, predictor="mbv2", seed=seed, video=(seed == seeds[0]),
                    split=replace(base.split, verify=k, recovery_frames=recs[k]),
                    out=os.path.join(out, f"k{k}-seed{seed}"))
            for k in verifies for seed in seeds]
    done = None if progress is None else \
        (lambda cfg, s, reused: progress(cfg.split.verify, cfg.seed, s))
    summaries = iter(fly_all(cfgs, jobs, resume, done))
    arms, flights, rows_of = [], [], {}
    for k in verifies:
        fl, rw = [], []
        rec = recs[k]
        for seed in seeds:
            fl.append(next(summaries))
            with open(os.path.join(out, f"k{k}-seed{seed}", "flight.json")) as f:
                rw.append(json.load(f)["rows"])
        flights += fl
        rows_of[k] = rw[0]
        arms.append({**_arm(k, fl, rw, base.attack_to_s, n), "recovery_frames": rec})
    sp = base.split
    result = {"arms": arms, "flights": flights, "planner": planner,
              "attack": {"mode": sp.attack, "settings": list(sp.attack_settings),
                         "from_s": base.attack_from_s, "to_s": base.attack_to_s,
                         "via": sp.attack_via},
              "path": base.path, "lost": base.lost, "pose_time": base.pose_time,
              "geofence_m": base.geofence_m, "world": base.world, "recovery": recovery,
              "on_alarm": sp.on_alarm, "seeds": seeds}
    with open(os.path.join(out, "flight-attack.json"), "w") as f:
        json.dump(result, f, indent=2)
    firsts = [next(f for f in flights if f["verify"] == k and f["seed"] == seeds[0])
              for k in verifies]
    flight_attack_figure([rows_of[k] for k in verifies], firsts,
                         os.path.join(out, "flight-attack.png"))
    return result


def flight_attack_figure(rows: list[list[dict]], flights: list[dict], out: str) -> None:
    """e_xy over time of one flight per K (the first seed), the attack window, each verifying
    flight's hovering and its detection."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 3.8))
    colors = ("tab:orange", "tab:blue", "tab:green", "tab:purple")
    a = flights[0]["attack"]
    for r, s, c in zip(rows, flights, colors, strict=False):
        t = [x["t"] for x in r]
        k = s["verify"]
        label = "K = 0 (verification off)" if k == 0 else f"K = {k} ({s['on_alarm']} on alarm)"
        ax.plot(t, [x["e_xy"] for x in r], color=c, lw=1.2, label=label)
        hover = np.array([x["hover"] for x in r])
        if k and hover.any():
            ax.fill_between(t, 0, 1, where=hover, color=c, alpha=0.12,
                            transform=ax.get_xaxis_transform(), label=f"K = {k} hovering")
        det = s["attack"]["detected_s"]
        if k and det is not None:
            ax.axvline(det, color=c, lw=1.0, ls="--",
                       label=f"K = {k} detected ({det - a['from_s']:.2f} s)")
    ax.axvspan(a["from_s"], a["to_s"], color="tab:red", alpha=0.08, label="targeted attack")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("distance from the target e_xy (m)")
    ax.set_title("targeted attack in flight: the fog's tensors say the subject is closer",
                 fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
