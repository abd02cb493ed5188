"""`branchguard export c`: the model as C99 for the drone's MCU (docs/firmware.md)."""

from __future__ import annotations

import typer

from branchguard.errors import BranchguardError

app = typer.Typer(no_args_is_help=True)


@app.command("c")
def export_c_command(
    model: str = typer.Argument(..., help="Integer model file (.bgm)."),
    out: str = typer.Option(..., help="Folder for the C sources (created if missing)."),
    kernels: str = typer.Option("c", help="c (portable scalar C99) or pulp (PULP-NN-style "
                                          "kernels for GAP8's 8-core cluster: packed SIMD, "
                                          "each op divided over the cores; docs/firmware.md)."),
) -> None:
    """Weights, stage tables, a static arena and the edge API as C99, with a memory report."""
    import os

    from rich.console import Console
    from rich.table import Table

    from branchguard.engine import load_model
    from branchguard.firmware.export import export_c

    if os.path.exists(out) and not os.path.isdir(out):
        raise BranchguardError(f"--out {out}: exists and is not a folder")
    if kernels not in ("c", "pulp"):
        raise BranchguardError(f"--kernels must be c or pulp, got {kernels!r}")
    qm = load_model(model)
    tiling = None
    if kernels == "pulp":             # every layer must tile into L1, checked before writing
        from branchguard.firmware.tiling import L1_BYTES, plan_model

        tiling = plan_model(qm)
    report = export_c(qm, out, kernels=kernels)
    table = Table(title=f"memory plan (arena {report['arena_bytes']:,} B, shared by the "
                        f"stages; GAP8: L1 64 kB, L2 512 kB, HyperRAM 8 MB)")
    for col in ("stage", "weights B", "weights in", "peak activations B", "activations in"):
        table.add_column(col, justify="right" if "B" in col else "left")
    for r in report["stages"]:
        table.add_row(r["stage"], f"{r['weight_bytes']:,}", r["weights_in"],
                      f"{r['peak_activation_bytes']:,}", r["activations_in"])
    Console().print(table)
    if tiling is not None:
        t2 = Table(title=f"L1 tiling planned as DORY does (GAP8 L1 {L1_BYTES:,} B; tiles of "
                         "output rows x channels, double-buffered; docs/firmware.md)")
        for col in ("stage", "layers", "tiles", "largest L1 B", "DMA in B", "DMA out B"):
            t2.add_column(col, justify="left" if col == "stage" else "right")
        for name, tiles in tiling.items():
            t2.add_row(name, str(len(tiles)), str(sum(t.tiles for t in tiles)),
                       f"{max(t.l1_bytes for t in tiles):,}",
                       f"{sum(t.dma_in for t in tiles):,}", f"{sum(t.dma_out for t in tiles):,}")
        Console().print(t2)
    typer.echo(f"wrote {out}/bg_model_data.[ch], bg_model.[ch], bg_kernels.[ch], "
               + ("bg_pulp.[ch], bg_cluster.c, bg_tiled.c, bg_simd.h, " if kernels == "pulp"
                  else "")
               + f"bg_run_frames.c (model {report['fingerprint'][:16]}...)")
