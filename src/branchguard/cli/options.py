"""Options several commands share: one definition and one help text each."""

import typer

ARCH = typer.Option("mbv2", help="mbv2 (multi-branch MobileNetV2) or frontnet.")
BRANCHES = typer.Option(8, help="mbv2: number of branches N.")
TRUNK_CUT = typer.Option(3, help="mbv2: trunk cut ID 0..7 (docs/models.md).")
HEAD_CUT = typer.Option(8, help="mbv2: head cut ID 1..8, after the trunk cut.")
BRANCH_WIDTH = typer.Option("budget", help="mbv2: budget (~1/N of the MACs each) or split "
                                           "(C/N).")
FRONTNET_CONFIG = typer.Option("160x32", help="frontnet: 160x32, 160x16 or 80x32.")
