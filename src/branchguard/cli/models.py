"""`branchguard models ...`: cost summaries of the float models; `models inspect`, the
layers of an integer model file."""

from __future__ import annotations

import json
import os

import typer
from rich.console import Console
from rich.table import Table

from branchguard.cli import options

app = typer.Typer(no_args_is_help=True)
console = Console()


def build_float_model(arch: str, branches: int, trunk_cut: int, head_cut: int,
                      branch_width: str, config: str):
    """Construct a float model from CLI options (torch is imported only here)."""
    from branchguard.models import ModelConfig, build_model

    return build_model(ModelConfig(arch, branches, trunk_cut, head_cut, branch_width, config))


def _mmac(n: int) -> str:
    return f"{n / 1e6:.3f}"


@app.command()
def summary(
    arch: str = options.ARCH,
    branches: int = options.BRANCHES,
    trunk_cut: int = options.TRUNK_CUT,
    head_cut: int = options.HEAD_CUT,
    branch_width: str = options.BRANCH_WIDTH,
    config: str = options.FRONTNET_CONFIG,
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead of a table."),
    layers: bool = typer.Option(False, "--layers", help="Include per-layer costs (JSON) / rows."),
) -> None:
    """MACs, parameters and int8 tensor sizes per stage, measured on the modules."""
    from branchguard.models import summarize

    s = summarize(build_float_model(arch, branches, trunk_cut, head_cut, branch_width, config))
    if not layers:
        s.pop("layers")
    if as_json:
        typer.echo(json.dumps(s, indent=2))
        return
    if arch == "frontnet":
        title = f"PULP-Frontnet {config}"
        stages = [("total", s["macs"]["total"], s["params"]["total"], "")]
    else:
        title = (f"MobileNetV2, {branches} branch(es) ({branch_width}), "
                 f"trunk cut {trunk_cut}, head cut {head_cut}")
        sh = s["shapes"]
        stages = [
            ("trunk (edge)", s["macs"]["trunk"], s["params"]["trunk"],
             f"T {'x'.join(map(str, sh['trunk_output']))} = {s['bytes']['trunk_output']:,} B"),
            ("one branch", s["macs"]["branch"], s["params"]["branch"],
             f"{'x'.join(map(str, sh['branch_output']))} = {s['bytes']['branch_output']:,} B"),
            (f"backbone ({branches} branches, fog)", s["macs"]["backbone"],
             s["params"]["backbone"], f"concat = {s['bytes']['branches_output']:,} B"),
            ("head (edge)", s["macs"]["head"], s["params"]["head"], ""),
            ("total", s["macs"]["total"], s["params"]["total"], ""),
        ]
    table = Table(title=title)
    for col, justify in (("stage", "left"), ("MMAC", "right"), ("params", "right"),
                         ("int8 output", "left")):
        table.add_column(col, justify=justify)
    for name, macs, params, out in stages:
        table.add_row(name, _mmac(macs), f"{params:,}", out)
    console.print(table)
    console.print(f"input: {s['bytes']['input']:,} B (1x96x160 uint8)" if arch == "mbv2"
                  else f"input: {s['bytes']['input']:,} B")


@app.command("inspect")
def inspect_command(path: str = typer.Argument(..., help="A .bgm model file.")) -> None:
    """Layers, dtypes, sizes and fingerprint of an integer model file."""
    from branchguard.engine import load_model
    from branchguard.engine.ops import Conv, Linear, Residual, walk

    qm = load_model(path)
    console.print(f"[bold]{path}[/]  fingerprint {qm.fingerprint}")
    console.print(f"config: {qm.config}")
    table = Table()
    for col in ("stage", "layers", "weights (int8)", "input", "output"):
        table.add_column(col)
    stages = [("trunk", qm.trunk)] + [(f"branch {i}", b) for i, b in enumerate(qm.branches)] + \
        [("head", qm.head)] + ([("fallback", qm.fallback)] if qm.fallback else [])
    for name, st in stages:
        ops = walk(st.ops)
        weights = sum(op.weight.size for op in ops if isinstance(op, (Conv, Linear)))
        kinds = sum(1 for op in ops if not isinstance(op, Residual))
        table.add_row(name, str(kinds), f"{weights:,}", "x".join(map(str, st.in_shape)),
                      "x".join(map(str, st.out_shape)) + f" {st.out_dtype}")
    console.print(table)
    console.print(f"file size {os.path.getsize(path):,} bytes")
