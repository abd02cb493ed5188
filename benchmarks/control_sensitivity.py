"""What pose quality and rate does follow-me need? The synthetic predictor as a probe.

    python benchmarks/control_sensitivity.py --from runs/control-search \
        --from runs/control-search-37 --jobs 2 --out runs/sensitivity

1. **Calibrate**: from control runs' flights (``--from``, repeatable: the folder of
   `branchguard experiment control --json DIR/control.json`; the runs' seeds together, their
   options the same), each learned predictor's errors in flight
   (pose - truth over the frames with the head in view, phi wrapped): the spread of each
   axis, the correlation time of the x error (the lag where its autocorrelation first falls
   below 1/e) and the latency (median). Two spreads: the standard deviation, and a robust
   one (1.4826 x the median absolute deviation: a Gaussian's sd without the heavy tails).
2. **Mimic**: fly the synthetic predictor with each learned predictor's latency, spreads (each
   kind) and correlation time (view=camera), on the same seeds and controller options, and
   compare its e_xy / e_theta with the learned predictor's own: where they agree, rate,
   latency, Gaussian noise of that size and the camera's view explain the learned
   predictor's flights.
3. **Grid**: fly it at each learned predictor's latency over the x spreads of ``--sd-x``
   (y, z and phi scaled as Frontnet's robust spreads are, its correlation time), and report,
   for Frontnet's latency and measured spread (each kind), how small the split system's
   spread would have to be for its e_xy to be 30 % lower (the paper's margin), where the
   grid reaches it. ``--feedforward`` flies the synthetic flights with another feed-forward
   than the control run's (the errors measured there are the networks', not the
   controller's).

Writes DIR/sensitivity.json, DIR/sensitivity.md and DIR/sensitivity.png; flights in
DIR/flights. Every flight is seeded: the same command gives the same numbers.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np

MARGIN = 0.30          # the paper's: MobileNetV2-8 on the fog ~30 % below Frontnet onboard


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def error_stats(folders: list[str]) -> dict:
    """Spreads (x, y, z, phi), x-error correlation time and latency of a predictor's flights."""
    errs, lat, corr, n_vis, n_got, n_ghost, n_all = [], [], [], 0, 0, 0, 0
    for d in folders:
        with open(os.path.join(d, "flight.json")) as f:
            frames = json.load(f)["frames"]
        e, tc = [], []
        for fr in frames:
            n_all += 1
            lat.append(fr["latency_ms"])
            if fr["visible"]:
                n_vis += 1
            if fr["pose"] is None:
                continue
            if not fr["visible"]:
                n_ghost += 1
                continue
            n_got += 1
            v = np.array(fr["pose"]) - np.array(fr["truth"])
            v[3] = wrap(v[3])
            e.append(v)
            tc.append(fr["t_capture"])
        if len(e) < 20:
            continue
        e = np.array(e)
        errs.append(e)
        x = e[:, 0] - e[:, 0].mean()
        dt = float(np.median(np.diff(tc)))
        var = float(x @ x) / len(x)
        tau = None
        for lag in range(1, len(x) // 4):
            if float(x[:-lag] @ x[lag:]) / (len(x) - lag) / var < 1 / math.e:
                tau = lag * dt
                break
        corr.append(tau if tau is not None else len(x) // 4 * dt)
    e = np.concatenate(errs)
    robust = 1.4826 * np.median(np.abs(e - np.median(e, axis=0)), axis=0)
    return {"sd": [round(float(v), 4) for v in e.std(axis=0)],
            "robust_sd": [round(float(v), 4) for v in robust],
            "mae": [round(float(v), 4) for v in np.abs(e).mean(axis=0)],
            "bias": [round(float(v), 4) for v in e.mean(axis=0)],
            "corr_s": round(float(np.median(corr)), 3),
            "latency_ms": round(float(np.median(lat)), 3),
            "frames_in_view_with_pose": n_got, "missed_share": round(1 - n_got / max(n_vis, 1), 4),
            "ghost_share": round(n_ghost / max(n_all, 1), 4)}


def first_seconds(folder: str, seconds: float = 60.0) -> float:
    """Mean e_xy of a flight's first 60 s (before the path's last segment, where a subject
    that turns and zig-zags is lost by every learned predictor now and then)."""
    with open(os.path.join(folder, "flight.json")) as f:
        rows = json.load(f)["rows"]
    return float(np.mean([r["e_xy"] for r in rows if r["t"] < seconds]))


def fly(job: dict) -> dict:
    """One synthetic flight (a worker process)."""
    from threadpoolctl import threadpool_limits

    from branchguard.flightsim.flight import FlightConfig, run_flight
    from branchguard.flightsim.predictors import SyntheticSpec

    with threadpool_limits(1):
        spec = SyntheticSpec(job["latency_ms"], tuple(job["sd"]), job["corr_s"], "camera")
        cfg = FlightConfig("synthetic", seed=job["seed"], out=job["out"], video=False,
                           progress=False, path=job["path"], feedforward=job["feedforward"],
                           lost=job["lost"], pose_time=job["pose_time"],
                           geofence_m=job["geofence_m"], synthetic=spec)
        s = run_flight(cfg)
    return {**job, "e_xy": s["e_xy"], "e_theta": s["e_theta"],
            "e_xy_60": round(first_seconds(job["out"]), 4),
            "crashed": s["crashed"] is not None, "fps": s["timing"]["fps"]}


def mean_of(rows: list[dict], key: str) -> float:
    return float(np.mean([r[key] for r in rows]))


class _Bad(Exception):
    """A bad argument or input: one line, exit status 2."""


OPTION_KEYS = ("path", "feedforward", "lost", "pose_time", "geofence_m", "model", "timing",
               "world")
OPTION_DEFAULTS = {"feedforward": "subject", "lost": "hover", "pose_time": "arrival",
                   "geofence_m": 0.0, "world": "plain"}


def _options(c: dict) -> dict:
    """A control run's flight options (the ones every --from run must share)."""
    return {k: (c["path"]["name"] if k == "path" else c.get(k, OPTION_DEFAULTS.get(k)))
            for k in OPTION_KEYS}


def _parse() -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--report", default=None, metavar="JSON",
                    help="only rewrite the table and figure of an earlier sensitivity.json")
    ap.add_argument("--from", dest="src", action="append",
                    help="a control run's folder (control.json and its flights); repeatable")
    ap.add_argument("--sd-x", default="0,0.025,0.05,0.075,0.1,0.15,0.2,0.3",
                    help="x spreads (m) of the grid, comma-separated")
    ap.add_argument("--jobs", type=int, default=2, help="flights at once (<= free cores)")
    ap.add_argument("--out", default="runs/sensitivity")
    ap.add_argument("--lost", default=None, help="default: the control run's")
    ap.add_argument("--feedforward", default=None, help="default: the control run's")
    return ap.parse_args()


def _grid_spreads(text: str, jobs: int) -> list[float]:
    try:
        sd_grid = [float(v) for v in text.split(",")]
    except ValueError:
        raise _Bad(f"--sd-x must be numbers, got {text!r}") from None
    if not sd_grid or any(not (0 <= v <= 5) for v in sd_grid) or not 1 <= jobs <= 64:
        raise _Bad("--sd-x values must be in [0, 5] m and --jobs in [1, 64]")
    return sd_grid


def _controls(sources: list[str]) -> list[tuple[str, dict]]:
    """Each --from run's control.json, all with the same options."""
    controls = []
    for src in sources:
        cj = os.path.join(src, "control.json")
        if not os.path.exists(cj):
            raise _Bad(f"{cj}: not found (run branchguard experiment control --json {cj} "
                       "first)")
        with open(cj) as f:
            controls.append((src, json.load(f)))
    if any(_options(c) != _options(controls[0][1]) for _, c in controls):
        raise _Bad("the --from runs differ in their options: "
                   + "; ".join(f"{src}: {_options(c)}" for src, c in controls))
    return controls


def _learned(controls: list[tuple[str, dict]]) -> dict:
    """Per learned predictor: its flights (seeds, folders, e_xy, e_theta, crashes) over the
    --from runs and its errors in them (error_stats)."""
    learned = {}
    for src, control in controls:
        flights = os.path.join(src, "control-flights")
        for r in control["results"]:
            if r["predictor"] not in ("frontnet", "mbv2"):
                continue
            L = learned.setdefault(r["predictor"], {"seeds": [], "folders": [],
                                                     "per_flight": [], "per_flight_theta": [],
                                                     "crashes": 0})
            for f in r["flights"]:
                L["seeds"].append(f["seed"])
                L["folders"].append(os.path.join(flights, f"{r['predictor']}-seed{f['seed']}"))
                L["per_flight"].append(f["e_xy"])
                L["per_flight_theta"].append(f["e_theta"])
                L["crashes"] += f["crashed"] is not None
    if "frontnet" not in learned or "mbv2" not in learned or \
            sorted(learned["frontnet"]["seeds"]) != sorted(learned["mbv2"]["seeds"]):
        raise _Bad("the --from runs need frontnet and mbv2 flights on the same seeds")
    for L in learned.values():
        L["stats"] = error_stats(L["folders"])
        L["e_xy"] = round(float(np.mean(L["per_flight"])), 4)
        L["e_theta"] = round(float(np.mean(L["per_flight_theta"])), 4)
        L["e_xy_60"] = round(float(np.mean([first_seconds(d) for d in L["folders"]])), 4)
    return learned


def _jobs(learned: dict, sd_grid: list[float], opts: dict, work: str) -> list[dict]:
    """The synthetic flights: each learned predictor mimicked (plain and robust spreads),
    then the grid at each one's latency (y, z, phi scaled as Frontnet's robust spreads)."""
    fn = learned["frontnet"]["stats"]
    shape = [v / fn["robust_sd"][0] for v in fn["robust_sd"]]  # y, z, phi per m of x
    seeds = learned["frontnet"]["seeds"]
    jobs = []
    for name, L in learned.items():
        st = L["stats"]
        for spread in ("sd", "robust_sd"):
            for s in seeds:
                jobs.append({"kind": "mimic", "of": name, "spread": spread,
                             "latency_ms": st["latency_ms"], "sd": st[spread],
                             "corr_s": st["corr_s"], "seed": s,
                             "out": os.path.join(work, f"mimic-{spread}-{name}-seed{s}"),
                             **opts})
    for name, L in learned.items():
        for sx in sd_grid:
            for s in seeds:
                jobs.append({"kind": "grid", "of": name,
                             "latency_ms": L["stats"]["latency_ms"],
                             "sd": [round(sx * k, 5) for k in shape], "corr_s": fn["corr_s"],
                             "sd_x": sx, "seed": s,
                             "out": os.path.join(work, f"grid-{name}-sd{sx:g}-seed{s}"),
                             **opts})
    return jobs


def _summary(done: list[dict], learned: dict, sd_grid: list[float]) -> tuple[dict, dict]:
    """(mimic, grid): the flown synthetic flights by kind, with their means."""
    mimic = {f"{name} {spread}": [d for d in done if d["kind"] == "mimic" and
                                  d["of"] == name and d["spread"] == spread]
             for name in learned for spread in ("sd", "robust_sd")}
    grid = {name: [{"sd_x": sx, "flights": [d for d in done if d["kind"] == "grid" and
                                            d["of"] == name and d["sd_x"] == sx]}
                   for sx in sd_grid] for name in learned}
    for name in grid:
        for g in grid[name]:
            g["e_xy"] = round(mean_of(g["flights"], "e_xy"), 4)
            g["e_theta"] = round(mean_of(g["flights"], "e_theta"), 4)
            g["e_xy_60"] = round(mean_of(g["flights"], "e_xy_60"), 4)
            g["e_xy_sd"] = round(float(np.std([d["e_xy"] for d in g["flights"]])), 4)
            g["crashes"] = sum(d["crashed"] for d in g["flights"])
    mimic = {n: {"e_xy": round(mean_of(m, "e_xy"), 4), "e_theta": round(mean_of(m, "e_theta"), 4),
                 "e_xy_60": round(mean_of(m, "e_xy_60"), 4),
                 "per_flight": [d["e_xy"] for d in m], "crashes": sum(d["crashed"] for d in m)}
             for n, m in mimic.items()}
    return mimic, grid


def main() -> int:
    args = _parse()
    try:
        if args.report:
            if not os.path.exists(args.report):
                raise _Bad(f"{args.report}: not found")
            with open(args.report) as f:
                return write(json.load(f), os.path.dirname(args.report) or ".")
        if not args.src:
            raise _Bad("--from (a control run's folder) is needed")
        sd_grid = _grid_spreads(args.sd_x, args.jobs)
        controls = _controls(args.src)
        learned = _learned(controls)
    except _Bad as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    control = controls[0][1]
    opts = {"path": control["path"]["name"],
            "feedforward": args.feedforward or control.get("feedforward", "subject"),
            "lost": args.lost or control.get("lost", "hover"),
            "pose_time": control.get("pose_time", "arrival"),
            "geofence_m": control.get("geofence_m", 0.0)}
    work = os.path.join(args.out, "flights")
    os.makedirs(work, exist_ok=True)
    jobs = _jobs(learned, sd_grid, opts, work)
    from tqdm import tqdm

    with ProcessPoolExecutor(args.jobs) as pool:
        done = list(tqdm(pool.map(fly, jobs), total=len(jobs), desc="synthetic flights",
                         unit="flight"))
    mimic, grid = _summary(done, learned, sd_grid)
    fn = learned["frontnet"]["stats"]
    result = {"from": args.src, "seeds": sorted(learned["frontnet"]["seeds"]),
              "options": opts, "calibrated_with": _options(control),
              "shape": [v / fn["robust_sd"][0] for v in fn["robust_sd"]],
              "corr_s": fn["corr_s"], "learned": learned, "mimic": mimic, "grid": grid}
    return write(result, args.out)


def derive(result: dict) -> None:
    """What the grid says: the split spread that the paper's margin needs at Frontnet's
    latency and spread (each kind), and the margin at the learned pair's ratio of spreads
    (the split system's robust x spread over Frontnet's) over the whole grid."""
    grid, fn = result["grid"], result["learned"]["frontnet"]["stats"]
    result["requirement"] = {spread: requirement(grid, fn[spread][0])
                             for spread in ("sd", "robust_sd")}
    rho = result["learned"]["mbv2"]["stats"]["robust_sd"][0] / fn["robust_sd"][0]
    sx = [g["sd_x"] for g in grid["mbv2"]]
    scan = []
    for g in grid["frontnet"]:
        split = float(np.interp(rho * g["sd_x"], sx, [h["e_xy"] for h in grid["mbv2"]]))
        need = requirement(grid, g["sd_x"])["split_sd_x_needed"]
        scan.append({"frontnet_sd_x": g["sd_x"], "frontnet_e_xy": g["e_xy"],
                     "split_sd_x": round(rho * g["sd_x"], 4), "split_e_xy": round(split, 4),
                     "ratio": round(split / g["e_xy"], 4),
                     # the split spread the margin needs there, as a share of Frontnet's
                     "spread_ratio_needed": None if need is None or g["sd_x"] == 0
                     else round(need / g["sd_x"], 4)})
    result["ratio_scan"] = {"rho": round(rho, 4), "rows": scan}


def write(result: dict, out: str) -> int:
    derive(result)
    with open(os.path.join(out, "sensitivity.json"), "w") as f:
        json.dump(result, f, indent=2)
    md = table(result)
    with open(os.path.join(out, "sensitivity.md"), "w") as f:
        f.write(md)
    figure(result, os.path.join(out, "sensitivity.png"))
    print(md)
    print(f"wrote {out}/sensitivity.json, sensitivity.md, sensitivity.png")
    return 0


def requirement(grid: dict, frontnet_sd_x: float) -> dict:
    """Frontnet's latency at its spread -> its e_xy; the largest spread at which the split
    latency's curve is (1 - MARGIN) x that (None where even 0 is not)."""
    fx = [g["sd_x"] for g in grid["frontnet"]]
    f_at = float(np.interp(frontnet_sd_x, fx, [g["e_xy"] for g in grid["frontnet"]]))
    goal = (1 - MARGIN) * f_at
    split = grid["mbv2"]
    need = None
    if split[0]["e_xy"] <= goal:
        need = split[-1]["sd_x"]
        for a, b in zip(split, split[1:], strict=False):
            if a["e_xy"] <= goal < b["e_xy"]:
                need = a["sd_x"] + (goal - a["e_xy"]) / (b["e_xy"] - a["e_xy"]) * (
                    b["sd_x"] - a["sd_x"])
                break
    return {"frontnet_sd_x": frontnet_sd_x, "frontnet_e_xy": round(f_at, 4),
            "goal_e_xy": round(goal, 4),
            "split_sd_x_needed": None if need is None else round(need, 4)}


def table(r: dict) -> str:
    L, M = r["learned"], r["mimic"]

    def cell(d: dict) -> str:
        return f"{d['e_xy']:.2f} / {d['e_theta']:.2f} ({d['e_xy_60']:.2f})"
    cal = r.get("calibrated_with", r["options"])
    out = [f"Seeds {', '.join(map(str, r['seeds']))}; synthetic flights with feed-forward "
           f"{r['options']['feedforward']}, lost {r['options']['lost']}; the learned "
           f"predictors' flights (and their errors) with feed-forward {cal['feedforward']}. "
           "e_xy (m) / e_theta (rad), in brackets e_xy over the first 60 s.", "",
           "| predictor | latency (ms) | sd x / y / z / phi in flight | robust sd | corr (s) "
           "| learned | synthetic mimic, sd | synthetic mimic, robust sd |",
           "|---|---|---|---|---|---|---|---|"]
    for n in L:
        st = L[n]["stats"]
        out.append(f"| {n} | {st['latency_ms']:g} | {' / '.join(f'{v:.3f}' for v in st['sd'])}"
                   f" | {' / '.join(f'{v:.3f}' for v in st['robust_sd'])} | {st['corr_s']:g} "
                   f"| {cell(L[n])} | {cell(M[n + ' sd'])} | {cell(M[n + ' robust_sd'])} |")
    out += ["", "| sd x (m) | " + " | ".join(f"at {L[n]['stats']['latency_ms']:g} ms ({n}'s "
                                             "latency)" for n in r["grid"]) + " |",
            "|---|" + "---|" * len(r["grid"])]
    for i, g in enumerate(r["grid"]["frontnet"]):
        cells = []
        for n in r["grid"]:
            h = r["grid"][n][i]
            cells.append(cell(h) + (f", {h['crashes']} crashed" if h["crashes"] else ""))
        out.append(f"| {g['sd_x']:g} | " + " | ".join(cells) + " |")
    out.append("")
    for kind, q in r["requirement"].items():
        need = q["split_sd_x_needed"]
        out.append(f"- At Frontnet's latency and its {kind.replace('_', ' ')} (x "
                   f"{q['frontnet_sd_x']:.3f} m) the grid gives e_xy {q['frontnet_e_xy']:.2f} "
                   f"m; 30 % below it is {q['goal_e_xy']:.2f} m, which the split system's "
                   "latency reaches "
                   + ("at no spread of the grid, not even 0." if need is None else
                      f"up to an x spread of {need:.3f} m (its own: "
                      f"{L['mbv2']['stats'][kind][0]:.3f})."))
    sc = r["ratio_scan"]
    best = min(sc["rows"], key=lambda q: q["ratio"])
    out.append(f"- At the learned pair's ratio of spreads (the split system's robust x spread "
               f"{sc['rho']:.2f} x Frontnet's), over the grid: split / Frontnet e_xy "
               + ", ".join(f"{q['ratio']:.2f} at {q['frontnet_sd_x']:g}" for q in sc["rows"])
               + f" m; best {best['ratio']:.2f} (the paper's: 0.69).")
    out.append("- The split system's x spread that the paper's margin needs, as a share of "
               "Frontnet's, by Frontnet's spread: "
               + ", ".join(f"{_share(q['spread_ratio_needed'])} at {q['frontnet_sd_x']:g}"
                           for q in sc["rows"] if q["frontnet_sd_x"])
               + " m (none: not even noise-free poses at its latency).")
    out.append("")
    return "\n".join(out)


def _share(v: float | None) -> str:
    return "none" if v is None else f"{v:.2f}"


def figure(r: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    colors = {"frontnet": "tab:blue", "mbv2": "tab:orange"}
    ff = r.get("calibrated_with", r["options"])["feedforward"]
    for n, g in r["grid"].items():
        lat = r["learned"][n]["stats"]["latency_ms"]
        sx = [h["sd_x"] for h in g]
        for k, key in enumerate(("e_xy", "e_theta")):
            ax[k].plot(sx, [h[key] for h in g], "o-", color=colors[n],
                       label=f"synthetic, {lat:g} ms ({n}'s latency)")
            if key == "e_xy":
                lo = [h["e_xy"] - h["e_xy_sd"] for h in g]
                hi = [h["e_xy"] + h["e_xy_sd"] for h in g]
                ax[k].fill_between(sx, lo, hi, color=colors[n], alpha=0.12, lw=0)
            L = r["learned"][n]
            ax[k].plot([L["stats"]["robust_sd"][0]], [L[key]], "*", ms=14, color=colors[n],
                       label=f"{n} itself (at its robust sd; feed-forward {ff})")
    ax[0].axhline(r["requirement"]["robust_sd"]["goal_e_xy"], color="gray", ls=":",
                  label="30 % below Frontnet's latency at its robust sd")
    for k, lab in enumerate(("e_xy (m)", "e_theta (rad)")):
        ax[k].set_xlabel("pose noise: sd of x (m), y, z, phi in proportion")
        ax[k].set_ylabel(lab)
        ax[k].grid(alpha=0.3)
    ax[0].legend(fontsize=7)
    fig.suptitle(f"follow-me vs pose noise and latency (synthetic: seeds {r['seeds']}, "
                 f"lost {r['options']['lost']}, feed-forward {r['options']['feedforward']})",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
