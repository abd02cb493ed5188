"""Flying an experiment's flights: one after another or on several cores, and picking up a
table where an interrupted run left it (docs/flight.md, "Long tables").

A finished flight's folder holds ``done.json``: the flight's configuration (as flight.json
records it) and the SHA-256 of its model file, written after everything else. With
``resume`` a flight whose folder has a ``done.json`` equal to what would be flown now is
not flown again; its summary.json is read instead. Anything else (no marker, another
option, another model file) is flown. A predictor that reads no model file (mocap,
synthetic) flies the same with any, so for it the model file is not compared.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace

from branchguard.flightsim.flight import FlightConfig, config_dict, run_flight

DONE = "done.json"


READS_MODEL = ("frontnet", "mbv2")  # the predictors whose flights depend on --model


def model_sha256(path: str) -> str | None:
    """The model file's SHA-256 (None where there is no such file)."""
    if not os.path.isfile(path):
        return None
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def marker(cfg: FlightConfig) -> dict:
    """What done.json says for this flight (JSON-normalised, so equal configs compare equal)."""
    return json.loads(json.dumps({"config": config_dict(cfg),
                                  "model_sha256": model_sha256(cfg.model)}))


def mark_done(cfg: FlightConfig) -> None:
    with open(os.path.join(cfg.out, DONE), "w") as f:
        json.dump(marker(cfg), f, indent=2)


def finished(cfg: FlightConfig) -> dict | None:
    """The summary of this exact flight if a run has already finished it, else None."""
    try:
        with open(os.path.join(cfg.out, DONE)) as f:
            done = json.load(f)
        with open(os.path.join(cfg.out, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        return None
    return summary if _compared(done, cfg) == _compared(marker(cfg), cfg) else None


def _compared(mark: dict, cfg: FlightConfig) -> dict:
    """What of a marker must match: all of it, less the model where the predictor reads none."""
    if cfg.predictor in READS_MODEL or not isinstance(mark.get("config"), dict):
        return mark
    return {"config": {k: v for k, v in mark["config"].items() if k != "model"}}


def _fly(cfg: FlightConfig) -> dict:
    summary = run_flight(cfg)
    mark_done(cfg)
    return summary


def fly_all(cfgs: list[FlightConfig], jobs: int = 1, resume: bool = False,
            on_done: Callable[[FlightConfig, dict, bool], None] | None = None) -> list[dict]:
    """Every flight's summary, in the order of ``cfgs``. ``jobs`` > 1: that many processes,
    each flight in one (their own progress bars off, one bar over the flights instead).
    ``on_done(cfg, summary, reused)`` as each finishes."""
    out: list[dict | None] = [None] * len(cfgs)
    todo = []
    for i, cfg in enumerate(cfgs):
        s = finished(cfg) if resume else None
        if s is not None:
            out[i] = s
            if on_done:
                on_done(cfg, s, True)
        else:
            todo.append(i)
    # pybullet keeps a mesh person's shapes after its client closes: mesh-world flights each
    # fly in a process of their own, which then retires
    from branchguard.flightsim.labworld import LAB_WORLDS

    mesh = any(cfgs[i].world in LAB_WORLDS and LAB_WORLDS[cfgs[i].world][2] == "mesh"
               for i in todo)
    if (jobs <= 1 or len(todo) <= 1) and not (mesh and len(todo) > 1):
        for i in todo:
            out[i] = _fly(cfgs[i])
            if on_done:
                on_done(cfgs[i], out[i], False)
        return out
    import multiprocessing

    from tqdm import tqdm

    quiet = [replace(cfgs[i], progress=False) for i in todo]
    bar = tqdm(total=len(todo), unit="flight", desc=f"flights on {jobs} cores")
    with ProcessPoolExecutor(max_workers=max(1, jobs), max_tasks_per_child=1 if mesh else None,
                             mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {pool.submit(_fly, c): i for c, i in zip(quiet, todo, strict=True)}
        for fut in as_completed(futures):
            i = futures[fut]
            out[i] = fut.result()
            bar.update(1)
            if on_done:
                on_done(cfgs[i], out[i], False)
    bar.close()
    return out
