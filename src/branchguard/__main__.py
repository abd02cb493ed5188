"""`python -m branchguard` runs the CLI."""

from branchguard.cli.main import main

main()
