"""The paper's flight experiments: the control table and the attack in flight (docs/flight.md)."""

from __future__ import annotations

import json
import os

import numpy as np

from branchguard.flightsim import path
from branchguard.flightsim.flight import FlightConfig, run_flight
from branchguard.flightsim.predictors import SplitOptions

OUTPUTS = ("x", "y", "z", "phi")
PAPER = {"mocap": (0.18, 0.21), "frontnet": (0.99, 0.75), "mbv2": (0.68, 0.49)}


def control_experiment(predictors: list[str], flights: int, duration: float | None, model: str,
                       verify: int, timing: str, work: str, json_out: str, plot: str,
                       feedforward: str = "subject", route: str = "follow",
                       seeds: list[int] | None = None) -> dict:
    os.makedirs(work, exist_ok=True)
    seeds = list(range(flights)) if seeds is None else seeds
    results = []
    for name in predictors:
        runs = []
        for seed in seeds:
            cfg = FlightConfig(name, model, seed, duration, timing, SplitOptions(verify=verify),
                               out=os.path.join(work, f"{name}-seed{seed}"), video=False,
                               feedforward=feedforward, path=route)
            s = run_flight(cfg)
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
    segments = path.get(route)
    out = {"results": results,
           "path": {"name": route, "seconds": duration or path.duration(segments),
                    "segments": [s.name for s in segments]},
           "timing": timing, "verify": verify, "model": model, "feedforward": feedforward}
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
    from branchguard.data.world import INTRINSICS

    pose, truth = [], []
    for d in folders:
        with open(os.path.join(d, "flight.json")) as f:
            for fr in json.load(f)["frames"]:
                if fr["pose"] is not None:
                    pose.append(fr["pose"])
                    truth.append(fr["truth"])
    if not pose:
        return {"frames": 0}
    p, t = np.array(pose), np.array(truth)
    err = p - t
    err[:, 3] = (err[:, 3] + np.pi) % (2 * np.pi) - np.pi
    half = np.arctan(INTRINSICS["width"] / 2 / INTRINSICS["fx"])
    in_view = (t[:, 0] > 0.2) & (np.abs(np.arctan2(t[:, 1], np.maximum(t[:, 0], 1e-6))) < half)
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


def flight_attack_experiment(model: str, seed: int, duration: float, attack_from: float,
                             attack_to: float, target_x: float, attack_via: str, timing: str,
                             out: str, route: str = "stand") -> dict:
    """The targeted attack from ``attack_from`` to ``attack_to``, flown with K = 0 (trusting
    the fog) and K = 1 (hover on alarm)."""
    os.makedirs(out, exist_ok=True)
    flights, rows = [], []
    for k in (0, 1):
        opts = SplitOptions(verify=k, on_alarm="hover", attack="targeted",
                            attack_via=attack_via, attack_settings=(f"target_x={target_x}",))
        cfg = FlightConfig("mbv2", model, seed, duration, timing, opts, attack_from, attack_to,
                           os.path.join(out, f"k{k}"), video=(k == 1), path=route)
        s = run_flight(cfg)
        flights.append(s)
        with open(os.path.join(cfg.out, "flight.json")) as f:
            rows.append(json.load(f)["rows"])
    result = {"flights": flights, "attack": {"mode": "targeted", "target_x": target_x,
                                             "from_s": attack_from, "to_s": attack_to,
                                             "via": attack_via}, "path": route}
    with open(os.path.join(out, "flight-attack.json"), "w") as f:
        json.dump(result, f, indent=2)
    flight_attack_figure(rows, flights, os.path.join(out, "flight-attack.png"))
    return result


def flight_attack_figure(rows: list[list[dict]], flights: list[dict], out: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 3.8))
    colors = ("tab:orange", "tab:blue")
    for r, s, c in zip(rows, flights, colors, strict=True):
        t = [x["t"] for x in r]
        label = "K = 0 (verification off)" if s["verify"] == 0 else \
            "K = 1 (hover on alarm)"
        ax.plot(t, [x["e_xy"] for x in r], color=c, lw=1.2, label=label)
        hover = np.array([x["hover"] for x in r])
        if s["verify"] and hover.any():
            ax.fill_between(t, 0, 1, where=hover, color=c, alpha=0.12,
                            transform=ax.get_xaxis_transform(), label="K = 1 hovering")
    a = flights[0]["attack"]
    ax.axvspan(a["from_s"], a["to_s"], color="tab:red", alpha=0.08, label="targeted attack")
    det = flights[1]["attack"]["detected_s"]
    if det is not None:
        ax.axvline(det, color="tab:red", lw=1.2, label=f"detected ({det - a['from_s']:.2f} s)")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("distance from the target e_xy (m)")
    ax.set_title("targeted attack in flight: the fog's tensors say the subject is closer",
                 fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
