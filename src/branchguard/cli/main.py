"""Entry point of the `branchguard` command; sub-commands are grouped by concern."""

from __future__ import annotations

import sys

import typer
from rich.console import Console
from rich.markup import escape

from branchguard import __version__
from branchguard.cli import attack as attack_cli
from branchguard.cli import camera as camera_cli
from branchguard.cli import dataset as dataset_cli
from branchguard.cli import demo as demo_cli
from branchguard.cli import engine as engine_cli
from branchguard.cli import experiment as experiment_cli
from branchguard.cli import export as export_cli
from branchguard.cli import fly as fly_cli
from branchguard.cli import models as models_cli
from branchguard.cli import plan as plan_cli
from branchguard.cli import quantize as quantize_cli
from branchguard.cli import runtime as runtime_cli
from branchguard.cli import top as top_cli
from branchguard.cli import train as train_cli
from branchguard.errors import BranchguardError

app = typer.Typer(
    name="branchguard",
    help="Secure split (edge-fog) inference for nano-drones with random-branch verification.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)
app.add_typer(models_cli.app, name="models", help="Build models and account for their costs.")
app.add_typer(dataset_cli.app, name="dataset", help="Render synthetic data; inspect datasets.")
app.add_typer(camera_cli.app, name="camera",
             help="The AI-deck camera model: its profile, its calibration on real frames.")
app.command("train")(train_cli.train_command)
app.command("evaluate")(train_cli.evaluate_command)
app.command("demo")(demo_cli.demo_command)
app.command("fly")(fly_cli.fly_command)
app.add_typer(attack_cli.attack_app, name="attack", help="Attack tools: a MITM proxy.")
app.add_typer(experiment_cli.experiment_app, name="experiment",
             help="Security and flight experiments.")
app.add_typer(plan_cli.app, name="plan", help="Plan the split: latency model, cut points, N, K.")
app.add_typer(runtime_cli.fog_app, name="fog", help="Run the fog server; watch one (top).")
runtime_cli.fog_app.command("top")(top_cli.top_command)
app.add_typer(runtime_cli.edge_app, name="edge", help="Run the edge (drone) runtime.")
app.command("quantize")(quantize_cli.quantize_command)
app.add_typer(export_cli.app, name="export", help="Export a model for the drone (C99).")
app.add_typer(engine_cli.app, name="engine",
              help="The CPU paths and backends this machine runs, and the default's choice.")

# soft_wrap: an error is one line whatever the terminal (or pipe) width
err_console = Console(stderr=True, soft_wrap=True)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"branchguard {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    """Secure split (edge-fog) inference for nano-drones with random-branch verification."""


def fail(message: str, status: int = 2) -> None:
    """Print ``error: message`` as one line on stderr and exit with ``status``."""
    one_line = " ".join(str(message).split())
    err_console.print(f"[bold red]error:[/] {escape(one_line)}", highlight=False)
    sys.exit(status)


def main() -> None:
    """Run the CLI; a user error (bad option, file or value) is printed as one line and exits
    with status 2, never as a traceback."""
    try:
        status = app(standalone_mode=False)
    except BranchguardError as exc:
        fail(str(exc))
    except typer.TyperException as exc:  # usage errors: unknown option, bad value, ...
        if type(exc).__name__ == "NoArgsIsHelpError":
            exc.show()
            sys.exit(exc.exit_code)
        ctx = getattr(exc, "ctx", None)
        hint = f" (see {ctx.command_path} --help)" if ctx is not None else ""
        fail(exc.format_message() + hint, getattr(exc, "exit_code", 2))
    except typer.Abort:
        fail("aborted", 130)
    sys.exit(status if isinstance(status, int) else 0)


if __name__ == "__main__":
    main()
