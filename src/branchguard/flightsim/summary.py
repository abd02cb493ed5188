"""A flight's summary.json (docs/flight.md): tracking errors, sources, timing, the split
system's share and edge report, and the attack window's outcome."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from branchguard.detection import attack_outcome

if TYPE_CHECKING:
    from branchguard.flightsim.config import FlightConfig

LOG_HZ = 20                  # rows of flight.json per simulated second


def summarize(cfg: FlightConfig, rows: list[dict], frames: list[dict], wall: float,
              pred, crashed_at: float | None = None) -> dict:
    e_xy = np.array([r["e_xy"] for r in rows])
    e_th = np.array([r["e_theta"] for r in rows])
    t = np.array([r["t"] for r in rows])
    seconds = float(t[-1]) if len(t) else 0.0
    sources: dict[str, int] = {}
    for fr in frames:
        sources[fr["source"]] = sources.get(fr["source"], 0) + 1
    lat = np.array([fr["latency_ms"] for fr in frames]) if frames else np.zeros(1)
    flown = seconds if crashed_at is None else crashed_at
    timing = {"mode": cfg.timing, **pred.describe_timing(),
              "frames": len(frames), "fps": round(len(frames) / max(flown, 1e-9), 3),
              "latency_ms_p50": round(float(np.median(lat)), 3)}
    out = {"predictor": cfg.predictor, "seed": cfg.seed, "path": cfg.path,
           "duration_s": round(seconds, 3),
           "verify": cfg.split.verify if cfg.predictor == "mbv2" else None,
           "on_alarm": cfg.split.on_alarm if cfg.predictor == "mbv2" else None,
           "e_xy": round(float(e_xy.mean()), 4), "e_theta": round(float(e_th.mean()), 4),
           "attack": None, "timing": timing, "sources": sources,
           "hover_s": round(float(np.sum([r["hover"] and not r["crashed"] for r in rows]))
                            / LOG_HZ, 3),
           "search_s": round(float(np.sum([r.get("search", False) and not r["crashed"]
                                           for r in rows])) / LOG_HZ, 3),
           "wall_s": round(wall, 2), "sim_per_wall": round(seconds / max(wall, 1e-9), 3)}
    if cfg.predictor == "mbv2":
        out["edge"] = pred.report()
        out["authenticated"] = bool(cfg.split.key_file)
        # a split flight that mostly flew on the fallback is not a split flight
        out["fog_share"] = round(sources.get("fog", 0) / max(len(frames), 1), 4)
    if cfg.split.attack:
        a, b = cfg.attack_from_s, cfg.attack_to_s
        delivered = [fr for fr in frames if fr["t_deliver"] is not None]
        det, back = attack_outcome(delivered, a - 1e-9, b, at=lambda fr: fr["t_capture"],
                                   alarm=lambda fr: fr["trust"] == "ALARM",
                                   trusted=lambda fr: fr["trust"] == "TRUSTED")
        detected = det["t_deliver"] if det else None
        restored = back["t_deliver"] if back else None
        inside = (t >= a) & (t < b)
        hover_after = [r["hover"] for r in rows if r["t"] >= a and not r["crashed"]]
        before = t < a
        out["attack"] = {
            "mode": cfg.split.attack, "via": cfg.split.attack_via, "from_s": a, "to_s": b,
            "detected_s": detected,
            "detection_delay_s": None if detected is None else round(detected - a, 4),
            "hover_s": round(float(np.sum(hover_after)) / LOG_HZ, 3),
            "trust_restored_s": restored if detected is not None else None,
            "max_e_xy_before_attack": round(float(e_xy[before].max()), 4) if before.any()
            else None,
            "max_e_xy_during_attack": round(float(e_xy[inside].max()), 4) if inside.any()
            else None,
            "mean_e_xy_during_attack": round(float(e_xy[inside].mean()), 4) if inside.any()
            else None,
            "mean_e_xy_after_attack": round(float(e_xy[t >= b + 5].mean()), 4)
            if (t >= b + 5).any() else None}
    return out
