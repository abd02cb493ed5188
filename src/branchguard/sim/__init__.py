"""Orchestration around the runtime: frame sources, process launching, the demo and its
figures (the closed-loop flight will extend this package)."""
