"""`branchguard engine info`: which CPU paths and backends this machine runs, and which the
default picks (docs/benchmarks.md, "The engine"; docs/results/engine.md)."""

from __future__ import annotations

import json
import os

import typer

from branchguard.errors import BranchguardError

app = typer.Typer(no_args_is_help=True)


@app.command("info")
def info_command(
    model: str | None = typer.Option(None, help="Also measure (or read from the cache) the "
                                                "fastest exact backend for this .bgm."),
    threads: int = typer.Option(1, help="--model: the thread count the choice is for."),
    remeasure: bool = typer.Option(False, help="--model: measure again, ignoring the cache."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
) -> None:
    """The CPU, the native backend's instruction-set paths (the one in use first), the
    installed exact backends and, with --model, the measured default."""
    from branchguard.engine import choose, load_model, native

    if threads < 1:
        raise BranchguardError(f"--threads must be at least 1, got {threads}")
    qm = load_model(model) if model else None
    out = {"cpu": choose.cpu_name(), "backends": choose.installed(),
           "native": None, "native_paths": [], "forced": os.environ.get(
               "BRANCHGUARD_NATIVE_ISA") or None}
    if native.available():
        libs = native.cached_libraries()
        out["native_library"] = str(native.library_path())
        out["cache"] = {"dir": str(native.library_path().parent), "libraries": len(libs),
                        "bytes": sum(p.stat().st_size for p in libs if p.exists())}
        out["native"] = native.isa()
        out["native_paths"] = native.supported_isas()
        out["native_lacks"] = {n: native.ISA_NEEDS[n] for n in native.ISA_IDS
                               if n not in out["native_paths"]}
    else:
        try:
            native.library()
        except BranchguardError as exc:
            out["native_error"] = str(exc)
    if qm is not None:
        c = choose.choose(qm, threads, use_cache=not remeasure)
        out["choice"] = {"backend": c.backend, "times_ms": c.times_ms, "cached": c.cached,
                         "threads": threads, "why": c.why}
    if as_json:
        typer.echo(json.dumps(out, indent=1))
        return
    typer.echo(f"cpu: {out['cpu']}")
    if out["native"]:
        typer.echo(f"native path in use: {out['native']}"
                   + (" (forced by BRANCHGUARD_NATIVE_ISA)" if out["forced"] else ""))
        typer.echo(f"native paths this CPU runs: {', '.join(out['native_paths'])}")
        for n, need in out["native_lacks"].items():
            typer.echo(f"  {n}: not here (needs {need})")
        c = out["cache"]
        typer.echo(f"native library: {out['native_library']} (cache {c['dir']}, set by "
                   f"BRANCHGUARD_CACHE: {c['libraries']} libraries, {c['bytes'] // 1024} KiB; "
                   "those unused for a week are removed)")
    else:
        typer.echo(f"native: unavailable ({out.get('native_error', '?')})")
    typer.echo(f"exact CPU backends installed: {', '.join(out['backends'])}")
    if qm is not None:
        typer.echo(out["choice"]["why"])
