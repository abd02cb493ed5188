"""Orchestration around the runtime: frame sources, process launching, the demo and its
figures, and MCAP recordings of runs and flights. The flight simulator itself is
branchguard.flightsim."""
