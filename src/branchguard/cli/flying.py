"""What `fly`, `experiment control` and `experiment flight-attack` share: the flight's
option declarations and the one builder that turns them into a FlightConfig."""

from __future__ import annotations

import typer

from branchguard.cli.options import (
    FEEDFORWARD_HELP,
    GEOFENCE_HELP,
    LOST_HELP,
    PATH_HELP,
    POSE_TIME_HELP,
    WORLD_HELP,
)

MODEL = typer.Option("models/mbv2-8.bgm", help="Integer model file (.bgm): the split model "
                                               "and its Frontnet fallback.")
PATH = typer.Option("follow", help=PATH_HELP)
TIMING = typer.Option("model", help="model (the planner's target hardware) or host (this "
                                    "machine's wall clock).")
FEEDFORWARD = typer.Option("subject", help=FEEDFORWARD_HELP)
LOST = typer.Option("hover", help=LOST_HELP)
POSE_TIME = typer.Option("arrival", help=POSE_TIME_HELP)
GEOFENCE = typer.Option(0.0, help=GEOFENCE_HELP)
WORLD = typer.Option("plain", help=WORLD_HELP)
JOBS = typer.Option(1, help="Flights flown at once, one process each (no more than the free "
                            "cores; 1: one after another with each flight's progress bar).")
RESUME = typer.Option(False, "--resume", help="Reuse every flight of --out that a previous run "
                                              "finished with the same options and model file "
                                              "(its done.json); fly the rest.")


def check_jobs(jobs: int) -> None:
    """--jobs: one line naming a bad value, before any flight."""
    import os

    from branchguard.errors import BranchguardError

    cores = os.cpu_count() or 1
    if not 1 <= jobs <= cores:
        raise BranchguardError(f"--jobs must be between 1 and this machine's {cores} cores, "
                               f"got {jobs}")


def flight_config(*, model: str, duration: float | None, timing: str, path: str,
                  feedforward: str, lost: str, pose_time: str, geofence: float, world: str,
                  split=None, **fields):
    """The FlightConfig of these options (the command-line names mapped to the config's
    fields, once); ``fields`` are FlightConfig's own (predictor, seed, attack window, out,
    video, record, synthetic). An experiment varies the result with dataclasses.replace."""
    from branchguard.flightsim.flight import FlightConfig
    from branchguard.flightsim.predictors import SplitOptions

    return FlightConfig(model=model, duration_s=duration, timing=timing, path=path,
                        feedforward=feedforward, lost=lost, pose_time=pose_time,
                        geofence_m=geofence, world=world,
                        split=split if split is not None else SplitOptions(), **fields)
