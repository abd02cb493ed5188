"""Integer-only inference: ops, the normative reference backend, fast backends, model files.

Imports NumPy only; torch is an optional backend.
"""

from branchguard.engine.fileformat import load_model, parse_model, save_model
from branchguard.engine.model import BACKENDS, Engine, IntegerModel, fastest_cpu_backend

__all__ = ["BACKENDS", "Engine", "IntegerModel", "fastest_cpu_backend", "load_model",
           "parse_model", "save_model"]
