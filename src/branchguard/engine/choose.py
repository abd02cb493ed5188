"""The default backend, measured rather than assumed (as FFTW's planner measures its plans).

Every exact CPU backend that is installed (native, int8, torch, fast) computes the trunk and
all branches of the model itself at batch 1, each for a fraction of a second, and the fastest
wins. The choice is kept in the cache directory (``$BRANCHGUARD_CACHE``, else
``~/.cache/branchguard``), keyed by the CPU model, the native path in use, a hash of the
engine's sources, the thread count and the model's fingerprint, so it is measured once per
machine, build and model. A user's ``--backend`` always wins; the choice says why it was
made (``Choice.why``).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import platform
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from branchguard.engine import backends
from branchguard.engine.model import Engine

log = logging.getLogger("branchguard.engine")
ENGINE_DIR = Path(__file__).parent
CACHE_FILE = "backend-choice.json"
MEASURE_S = 0.25          # timing per candidate after its warm-up
SKIP_FACTOR = 3.0         # a candidate whose first call is this much slower than the best stops


@dataclass
class Choice:
    backend: str
    times_ms: dict = field(default_factory=dict)   # backend -> median ms (trunk + branches)
    cached: bool = False
    key: str = ""
    cpu: str = ""
    isa: str | None = None

    @property
    def why(self) -> str:
        ranked = ", ".join(f"{b} {t:.1f} ms" for b, t in sorted(self.times_ms.items(),
                                                                 key=lambda kv: kv[1]))
        where = "cached" if self.cached else "measured now"
        path = f", native path {self.isa}" if self.isa else ""
        return (f"backend {self.backend}: the fastest exact backend on this CPU ({self.cpu}"
                f"{path}) for trunk + all branches at batch 1, {where}: {ranked}")


def cpu_name() -> str:
    """The CPU's model name (Linux: /proc/cpuinfo), else what the platform says."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith(("model name", "hardware", "cpu model")):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def installed() -> list[str]:
    """The exact CPU backends this environment can run, in the order assumed when nothing
    can be measured (no model at hand)."""
    return backends.installed()


def fastest_cpu_backend(model=None, threads: int = 1) -> str:
    """The backend every runtime (fog, edge, flight, evaluate) runs when none is named:
    the exact CPU backend that computes ``model`` fastest here, measured once per CPU,
    build, thread count and model and then cached; without a model, the first installed
    of the registry's order. The same bits either way."""
    if model is None:
        return installed()[0]
    return choose(model, threads).backend


def _source_hash() -> str:
    h = hashlib.sha256()
    for p in sorted(ENGINE_DIR.rglob("*")):
        if p.suffix in (".py", ".c", ".inc", ".h") and p.is_file():
            h.update(p.name.encode() + p.read_bytes())
    return h.hexdigest()[:16]


def _cache_path() -> Path:
    from branchguard.engine.native import _cache_dir

    return _cache_dir() / CACHE_FILE


def _read_cache() -> dict:
    try:
        return json.loads(_cache_path().read_text())
    except (OSError, ValueError):
        return {}


def _write_cache(key: str, entry: dict) -> None:
    path = _cache_path()
    data = _read_cache()
    data[key] = entry
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(json.dumps(data, indent=1, sort_keys=True))
        os.replace(tmp, path)  # atomic: concurrent writers leave one whole file
    except OSError as exc:
        log.info("could not keep the backend choice in %s (%s)", path, exc)


def _time(engine, images: np.ndarray, best: float | None) -> float:
    """Median seconds of trunk + all branches (one call where the first already loses)."""
    def once() -> float:
        t0 = time.perf_counter()
        engine.branches(engine.trunk(images))
        return time.perf_counter() - t0

    first = once()
    if best is not None and first > SKIP_FACTOR * best:
        return first  # lost already: its one (warm) call stands for it
    runs, end = [first], time.perf_counter() + MEASURE_S
    while time.perf_counter() < end or len(runs) < 3:
        runs.append(once())
        if len(runs) >= 200:
            break
    return statistics.median(runs[1:])


def choose(model, threads: int = 1, candidates: list[str] | None = None,
           use_cache: bool = True) -> Choice:
    """The fastest installed exact CPU backend for ``model`` with ``threads`` threads."""
    cands = candidates or installed()
    isa = next((p for p in map(backends.code_path, cands) if p), None)
    cpu = cpu_name()
    key = "|".join([cpu, isa or "-", _source_hash(), f"T{threads}", model.fingerprint[:16],
                    ",".join(cands)])
    if use_cache:
        hit = _read_cache().get(key)
        if hit and hit.get("backend") in cands:
            return Choice(hit["backend"], hit.get("times_ms", {}), True, key, cpu, isa)
    images = np.random.default_rng(0).integers(0, 256, (1, *model.trunk.in_shape[-2:]),
                                               dtype=np.uint8)
    times: dict[str, float] = {}
    for b in cands:
        try:
            e = Engine(model, b, threads=threads)
            e.warm_up()
        except Exception as exc:  # noqa: BLE001 - a backend that cannot run is not chosen
            log.info("backend %s not measured: %s", b, exc)
            continue
        times[b] = round(1000 * _time(e, images, min(times.values()) / 1000 if times
                                      else None), 3)
    if not times:
        return Choice(backends.PORTABLE, {}, False, key, cpu, isa)
    best = min(times, key=times.get)
    choice = Choice(best, times, False, key, cpu, isa)
    if use_cache:
        _write_cache(key, {"backend": best, "times_ms": times, "when": time.time()})
    return choice
