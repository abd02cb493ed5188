"""Integer-only inference: ops, the normative reference backend, fast backends, model files.

Imports NumPy only; torch is an optional backend.
"""

from branchguard.engine.backends import NAMES as BACKENDS
from branchguard.engine.choose import fastest_cpu_backend
from branchguard.engine.fileformat import load_model, parse_model, save_model
from branchguard.engine.model import Engine, IntegerModel

__all__ = ["BACKENDS", "Engine", "IntegerModel", "fastest_cpu_backend", "load_model",
           "parse_model", "save_model"]
