"""Layer work of an integer model's prepared plans (engine/prepare.py), by kinds.layer_work:
the simulated flight's timing (flightsim/timing.py) and the host calibration (calibrate.py) count
the same work as the planner does on the float modules (costmodel.py)."""

from __future__ import annotations

import math

from branchguard.engine.prepare import ResidualPlan, visit
from branchguard.kinds import layer_work


class _Work:
    """(kind, work) per plan kind (prepare.visit); None for a flatten (no work). A residual
    plan's own work is its add (its body's layers are separate plans)."""

    @staticmethod
    def conv(p):
        out = math.prod(p.out_shape)
        return p.kind, layer_work(p.kind, out * p.terms, out)

    @staticmethod
    def linear(p):
        out = math.prod(p.out_shape)
        return "linear", layer_work("linear", out * p.terms, out)

    @staticmethod
    def residual(p):
        return "add", layer_work("add", 0, math.prod(p.out_shape))

    @staticmethod
    def maxpool(p):
        return "pool", layer_work("pool", 0, math.prod(p.out_shape))

    gap = maxpool

    @staticmethod
    def flatten(p):
        return None


def plan_work(p) -> tuple[str, int] | None:
    """(kind, work) of one plan that is a layer; None for a flatten (no work)."""
    return visit(p, _Work)


def plans_work(plans) -> list[tuple[str, int]]:
    """(kind, work) of every layer in ``plans``, a residual's body before its add."""
    out: list[tuple[str, int]] = []
    for p in plans:
        if isinstance(p, ResidualPlan):
            out += plans_work(p.body)
        w = plan_work(p)
        if w is not None:
            out.append(w)
    return out
