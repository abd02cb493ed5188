"""The engine's backends in one registry: each name, what it needs, where it runs and how it
builds a stage runner. Every caller, help text and test takes the names from here; which one
runs by default is asked of one function, ``engine.choose.fastest_cpu_backend``."""

from __future__ import annotations

import functools
import importlib.util
from collections.abc import Callable
from dataclasses import dataclass

from branchguard.engine import reference
from branchguard.engine.prepare import StagePlan
from branchguard.errors import BranchguardError


def _cpu_only(name: str, device: str) -> None:
    if device != "cpu":
        raise BranchguardError(f"the {name} backend runs on the CPU only; use torch for "
                               f"device {device!r}")


def _reference(plan: StagePlan, device: str, threads: int):
    return functools.partial(reference.run_stage, plan.stage)


def _fast(plan: StagePlan, device: str, threads: int):
    from branchguard.engine.fast import FastStage

    return FastStage(plan)


def _int8(plan: StagePlan, device: str, threads: int):
    _cpu_only("int8", device)
    try:
        from branchguard.engine.int8 import Int8Stage
    except ImportError as exc:
        raise BranchguardError(f"the int8 backend needs torch and numba ({exc}); install "
                               "them or use the fast backend") from None
    return Int8Stage(plan, threads)


def _torch(plan: StagePlan, device: str, threads: int):
    from branchguard.engine.torch_backend import TorchStage, check_device

    check_device(device)
    return TorchStage(plan, device, threads)


def _native(plan: StagePlan, device: str, threads: int):
    from branchguard.engine.native import NativeStage

    _cpu_only("native", device)
    return NativeStage(plan, threads)


def _native_builds() -> bool:
    from branchguard.engine import native

    return native.available()


def _native_path() -> str:
    from branchguard.engine import native

    return native.isa()


@dataclass(frozen=True)
class Backend:
    """One backend: ``needs`` the packages it imports, ``candidate`` whether the measured
    default may pick it (every exact CPU backend but the reference), ``probe`` an extra
    availability check (the native one compiles its C on first use)."""

    name: str
    build: Callable
    needs: tuple[str, ...] = ()
    candidate: bool = True
    devices: tuple[str, ...] = ("cpu",)
    probe: Callable[[], bool] | None = None
    about: str = ""
    path: Callable[[], str] | None = None   # the code path it runs here (native: the ISA)

    def available(self) -> bool:
        """Whether this environment can run it (may compile the native library once)."""
        if not all(importlib.util.find_spec(n) for n in self.needs):
            return False
        return self.probe() if self.probe is not None else True


# In the order assumed when nothing can be measured: the first available candidate.
REGISTRY: dict[str, Backend] = {b.name: b for b in (
    Backend("native", _native, probe=_native_builds, path=_native_path,
            about="one C call per stage, a path per ISA chosen at run time"),
    Backend("int8", _int8, needs=("torch", "numba"), about="torch._int_mm GEMMs and Numba"),
    Backend("torch", _torch, needs=("torch",), devices=("cpu", "cuda"),
            about="int32-exact torch convolutions; CPU or CUDA"),
    Backend("fast", _fast, about="vectorised NumPy"),
    Backend("reference", _reference, candidate=False,
            about="the normative nested loops (engine/reference.py): slow, obvious"),
)}
NAMES = ("reference", "fast", "torch", "int8", "native")   # for help texts, slowest first
# The backend every install has, for an Engine built without naming one (tests, tools);
# the runtimes ask fastest_cpu_backend instead.
PORTABLE = "fast"


def get(name: str) -> Backend:
    """The backend called ``name``; BranchguardError naming the choices otherwise."""
    if name not in REGISTRY:
        raise BranchguardError(f"unknown backend {name!r}: choose one of {', '.join(NAMES)}")
    return REGISTRY[name]


def installed() -> list[str]:
    """The exact CPU backends this environment can run, in the registry's order."""
    return [b.name for b in REGISTRY.values() if b.candidate and b.available()]


def stage_runner(plan: StagePlan, backend: str, device: str = "cpu", threads: int = 1):
    """A callable computing one prepared stage on ``backend`` (batched NCHW in and out)."""
    return get(backend).build(plan, device, threads)


def code_path(name: str) -> str | None:
    """The code path backend ``name`` runs on this CPU (the native ISA), or None."""
    path = get(name).path
    return path() if path is not None else None


def runs_on(name: str, device: str) -> bool:
    """Whether backend ``name`` computes on ``device`` ("cpu", "cuda" or "cuda:N")."""
    return device.split(":")[0] in get(name).devices


def gpu_backend() -> str:
    """The backend that computes on a GPU."""
    return next(b.name for b in REGISTRY.values() if "cuda" in b.devices)


def help_text() -> str:
    """The backend option's help, from the registry."""
    return ("Engine backend: " + "; ".join(f"{b.name} ({b.about})" for b in
                                            (REGISTRY[n] for n in NAMES))
            + ". Default: the fastest exact one, measured on this machine.")
