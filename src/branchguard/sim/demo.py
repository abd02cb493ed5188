"""`branchguard demo`: a fog process and an edge process on loopback, tampering mid-run.

The demo starts ``branchguard fog serve`` with fault injection on for a stretch of frames,
then ``branchguard edge run`` on a rendered follow-me sequence, shows a live view of the
edge's state, and writes report.json and timeline.png.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass

import numpy as np

from branchguard.detection import attack_outcome
from branchguard.runtime.options import EdgeOptions
from branchguard.sim.figures import timeline_figure

_EDGE = EdgeOptions()


@dataclass
class DemoConfig:
    model: str = "models/mbv2-8.bgm"
    frames: int = 300
    attack_from: int = 100          # first tampered frame (seq)
    attack_to: int = 200            # first frame after the attack
    verify: int = _EDGE.verify            # runtime/options.py: the edge's defaults
    deadline_ms: float = _EDGE.deadline_ms
    recovery_frames: int = _EDGE.recovery_frames
    seed: int = 0
    out: str = ""
    source: str = "synth"           # edge run --source: synth or lab


def summarize(records: list[dict], cfg: DemoConfig, wall_s: float) -> dict:
    """The report: rates, latency percentiles, attack detection and pose errors."""
    n = len(records)
    in_attack = [cfg.attack_from <= r["seq"] < cfg.attack_to for r in records]
    e2e = np.array([r["ms"]["e2e"] for r in records]) if records else np.zeros(1)
    mismatch = [r["match"] is False for r in records]
    detected, restored = attack_outcome(records, cfg.attack_from, cfg.attack_to,
                                        at=lambda r: r["seq"],
                                        alarm=lambda r: r["match"] is False,
                                        trusted=lambda r: r["state"] == "TRUSTED", within=True)
    start = next((r for r, a in zip(records, in_attack, strict=True) if a), None)

    def mae(source: str) -> float | None:
        err = [np.abs(np.subtract(r["pose"], r["truth"])) for r in records
               if r["source"] in ((source, "watch") if source == "fallback" else (source,))
               and r["pose"] is not None and r["truth"] is not None]
        return float(np.mean(err)) if err else None

    return {
        "frames": n, "fps": n / wall_s if wall_s > 0 else 0.0,
        "latency_ms": {"p50": float(np.percentile(e2e, 50)), "p95": float(np.percentile(e2e, 95))},
        "verified_frames": sum(r["match"] is not None for r in records),
        "mismatches": sum(mismatch),
        "false_alarms": sum(m and not a for m, a in zip(mismatch, in_attack, strict=True)),
        "attack": {"start_frame": cfg.attack_from, "end_frame": cfg.attack_to - 1,
                   "detected_frame": detected["seq"] if detected else None,
                   "detection_delay_s": (detected["t"] - start["t"]) if detected else None,
                   "trust_restored_frame": restored["seq"] if restored else None},
        "fog_frames": sum(r["source"] == "fog" for r in records),
        "fallback_frames": sum(r["source"] in ("fallback", "watch") for r in records),
        "hover_frames": sum(r["source"] == "hover" for r in records),
        "link_lost_frames": sum(not r["link"] for r in records),
        "pose_mae": {"fog": mae("fog"), "fallback": mae("fallback")},
        "config": {k: v for k, v in vars(cfg).items() if k != "out"},
    }


def _live_table(records: list[dict], cfg: DemoConfig, t0: float):
    from rich.table import Table

    last = records[-1] if records else None
    table = Table(title="branchguard demo: edge verifying fog", show_header=False)
    table.add_column(style="bold")
    table.add_column()
    attack = "ON" if last and cfg.attack_from <= last["seq"] < cfg.attack_to else "off"
    fps = len(records) / max(1e-6, time.perf_counter() - t0)
    rows = [("frame", f"{last['seq'] if last else 0} / {cfg.frames}"),
            ("state", last["state"] if last else "connecting"),
            ("output", last["source"] if last else "-"),
            ("fps", f"{fps:.1f}"),
            ("fog tampering", attack),
            ("mismatches", str(sum(r["match"] is False for r in records))),
            ("verified frames", str(sum(r["match"] is not None for r in records)))]
    if last and last["pose"]:
        rows.append(("pose x y z phi", " ".join(f"{v:+.2f}" for v in last["pose"])))
        rows.append(("truth", " ".join(f"{v:+.2f}" for v in last["truth"])))
    for k, v in rows:
        table.add_row(k, v)
    return table


def _run_processes(cfg: DemoConfig, console) -> tuple[list[dict], float]:
    """Start the fog, run the edge with a live view, stop the fog; (records, wall seconds)."""
    from rich.live import Live

    from branchguard.errors import BranchguardError
    from branchguard.sim.launch import fog_process

    # the fog alters one branch drawn per reply, flipping every value's lowest bit
    fog = fog_process(cfg.model, cfg.out, "--malicious", "tamper-one", "--set", "magnitude=flip",
                      "--from-frame", str(cfg.attack_from), "--to-frame", str(cfg.attack_to))
    try:
        edge = subprocess.Popen(
            [sys.executable, "-m", "branchguard", "edge", "run", "--model", cfg.model, "--fog",
             f"127.0.0.1:{fog.port}", "--source", cfg.source, "--frames", str(cfg.frames),
             "--verify", str(cfg.verify), "--deadline-ms", str(cfg.deadline_ms),
             "--recovery-frames", str(cfg.recovery_frames), "--seed", str(cfg.seed), "--jsonl"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        records: list[dict] = []
        t0 = time.perf_counter()
        with Live(_live_table(records, cfg, t0), console=console, refresh_per_second=8) as view:
            for line in edge.stdout:
                if line.startswith("{"):
                    records.append(json.loads(line))
                    view.update(_live_table(records, cfg, t0))
        wall = time.perf_counter() - t0
        if edge.wait() != 0:
            raise BranchguardError(f"the edge process failed: {edge.stderr.read().strip()}")
    finally:
        fog.stop()
        os.replace(fog.log_path, os.path.join(cfg.out, "fog.log"))
    return records, wall


def _print_summary(report: dict, console) -> None:
    a, lat = report["attack"], report["latency_ms"]
    console.print(f"[bold]{report['frames']} frames[/] at {report['fps']:.1f} fps, "
                  f"e2e p50 {lat['p50']:.1f} ms / p95 {lat['p95']:.1f} ms")
    console.print(f"verified {report['verified_frames']}, mismatches {report['mismatches']}, false "
                  f"alarms {report['false_alarms']}; fog output {report['fog_frames']}, "
                  f"fallback {report['fallback_frames']}, hover {report['hover_frames']}")
    if a["detected_frame"]:
        back = a["trust_restored_frame"]
        console.print(f"tampering from frame {a['start_frame']} detected at frame "
                      f"{a['detected_frame']} ({a['detection_delay_s']:.2f} s); "
                      + (f"trust restored at frame {back}" if back is not None else
                         "trust not restored by the last frame"))
    else:
        console.print("[red]tampering was not detected[/]")
    mae = {k: "-" if v is None else f"{v:.3f}" for k, v in report["pose_mae"].items()}
    console.print(f"pose MAE: fog {mae['fog']}, fallback {mae['fallback']}")


def run_demo(cfg: DemoConfig) -> dict:
    from rich.console import Console

    from branchguard.errors import BranchguardError

    console = Console()
    if not os.path.exists(cfg.model):
        raise BranchguardError(f"{cfg.model}: model file not found (the shipped models live in "
                               f"models/; see docs/models.md)")
    os.makedirs(cfg.out, exist_ok=True)
    records, wall = _run_processes(cfg, console)
    report = summarize(records, cfg, wall)
    with open(os.path.join(cfg.out, "report.json"), "w") as f:
        json.dump(report, f, indent=2)
    with open(os.path.join(cfg.out, "frames.json"), "w") as f:
        json.dump(records, f)
    timeline_figure(records, os.path.join(cfg.out, "timeline.png"),
                    [(cfg.attack_from, cfg.attack_to, "tab:red", "fog tampering")])
    _print_summary(report, console)
    console.print(f"wrote {cfg.out}/report.json and {cfg.out}/timeline.png")
    return report
