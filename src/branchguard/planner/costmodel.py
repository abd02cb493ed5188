"""The paper's latency model over all cut points, and detection probability vs frame rate.

    A trunk, B TX of T, C the K verified branches, D RX of all branch outputs, E head,
    F = e2e = A + max(C, B + fog + D) + E  (the edge verifies while the link is busy),
    fps = 1 / F,  P(detect within dt) = 1 - (1 - K/N) ** floor(fps * dt) (detection.py).

``fog`` is the fog's compute time, 0 unless a fog device profile is given (the paper
assumes a fog orders of magnitude faster than the drone).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass

from branchguard.detection import DTS, p_detect
from branchguard.errors import BranchguardError
from branchguard.kinds import layer_work
from branchguard.planner.profiles import DeviceProfile, LinkProfile


@dataclass(frozen=True)
class StageCosts:
    """Per-layer (kind, work) of one configuration; work = MACs, or elements for pool/add."""

    branches: int
    trunk_cut: int
    head_cut: int
    trunk: tuple
    branch: tuple
    head: tuple
    trunk_bytes: int
    branch_bytes: int


@functools.cache
def stage_costs(branches: int, trunk_cut: int, head_cut: int,
                branch_width: str = "budget", visibility: bool = False) -> StageCosts:
    """Layer costs measured on the model's modules (models/accounting.py);
    ``visibility``: the head's fifth output (docs/models.md)."""
    import torch

    from branchguard.models import MultiBranchMobileNetV2, summarize

    # built and measured on the CPU: ~3x faster than on the meta device, whose
    # initialisation and forward passes go through Python decompositions; the global RNG is
    # left as it was
    with torch.random.fork_rng(devices=[]), torch.no_grad():
        model = MultiBranchMobileNetV2(branches, trunk_cut, head_cut, branch_width,
                                       visibility=visibility)
    s = summarize(model)

    def work(layers):
        return tuple((c["kind"], layer_work(c["kind"], c["macs"], math.prod(c["out_shape"])))
                     for c in layers)
    return StageCosts(branches, trunk_cut, head_cut, work(s["layers"]["trunk"]),
                      work(s["layers"]["branch"]), work(s["layers"]["head"]),
                      s["bytes"]["trunk_output"], s["bytes"]["branch_output"])


def e2e_seconds(trunk: float, verify: float, wait: float, end: float) -> float:
    """The paper's equation, the one place it is written: capture to pose is the trunk, then
    the longer of the edge's verification and the wait for the fog's reply (TX, fog, RX; or
    a deadline), then the head (or the fallback)."""
    return trunk + max(verify, wait) + end


def _seconds(layers, device: DeviceProfile) -> float:
    return sum(device.layer_seconds(kind, w) for kind, w in layers)


@dataclass(frozen=True)
class Row:
    branches: int
    verify: int
    trunk_cut: int
    head_cut: int
    trunk_ms: float
    tx_ms: float
    branch_ms: float
    rx_ms: float
    head_ms: float
    fog_ms: float
    e2e_ms: float
    fps: float

    def as_dict(self) -> dict:
        return asdict(self)


def evaluate(c: StageCosts, verify: int, device: DeviceProfile, link: LinkProfile,
             fog: DeviceProfile | None = None) -> Row:
    if not 1 <= verify <= c.branches:
        raise BranchguardError(f"verify K={verify} must be in 1..N={c.branches}")
    a = 1000 * _seconds(c.trunk, device)
    b = 1000 * link.seconds(c.trunk_bytes, up=True)
    one = 1000 * _seconds(c.branch, device)
    d = 1000 * link.seconds(c.branches * c.branch_bytes, up=False)
    e = 1000 * _seconds(c.head, device)
    f_ms = 0.0 if fog is None else 1000 * c.branches * _seconds(c.branch, fog)
    e2e = e2e_seconds(a, verify * one, b + f_ms + d, e)
    return Row(c.branches, verify, c.trunk_cut, c.head_cut, a, b, verify * one, d, e, f_ms, e2e,
               1000.0 / e2e)


def grid(branches: list[int], verify: int, device: DeviceProfile, link: LinkProfile,
         branch_width: str = "budget", fog: DeviceProfile | None = None) -> list[Row]:
    from branchguard.models import valid_cut_pairs

    rows = []
    for n in branches:
        if verify > n:
            continue
        for t, h in valid_cut_pairs():
            try:
                c = stage_costs(n, t, h, branch_width)
            except ValueError:  # e.g. split widths that N does not divide
                continue
            rows.append(evaluate(c, verify, device, link, fog))
    if not rows:
        raise BranchguardError("no valid configuration: check --branches and --verify")
    return rows


def detection_table(rows: list[Row]) -> list[dict]:
    """For each (N, K), P(detect within dt) at the frame rate of its fastest cut pair."""
    best: dict[tuple[int, int], Row] = {}
    for r in rows:
        key = (r.branches, r.verify)
        if key not in best or r.e2e_ms < best[key].e2e_ms:
            best[key] = r
    return [{"branches": n, "verify": k, "fps": r.fps, "dt_s": dt,
             "p_detect": p_detect(k, n, r.fps, dt)}
            for (n, k), r in sorted(best.items()) for dt in DTS]


def goal_search(branches: list[int], target: float, within: float, min_fps: float,
                device: DeviceProfile, link: LinkProfile, branch_width: str = "budget",
                fog: DeviceProfile | None = None) -> tuple[Row | None, Row, float]:
    """(best row meeting the goal or None, the closest row, its P(detect)).

    Meets the goal: fps >= min_fps and P(detect within ``within``) >= target; best = lowest
    e2e. Closest when none meets it: highest P(detect) among rows with fps >= min_fps, or the
    fastest row when no row reaches min_fps.
    """
    if not 0 < target < 1:
        raise BranchguardError(f"--target-detect must be in (0, 1), got {target}")
    if within <= 0 or min_fps < 0:
        raise BranchguardError("--within must be positive and --min-fps non-negative")
    rows = [r for n in branches for k in range(1, n + 1)
            for r in grid([n], k, device, link, branch_width, fog)]
    scored = [(r, p_detect(r.verify, r.branches, r.fps, within)) for r in rows]
    ok = [(r, p) for r, p in scored if r.fps >= min_fps and p >= target]
    if ok:
        r, p = min(ok, key=lambda rp: rp[0].e2e_ms)
        return r, r, p
    fast = [(r, p) for r, p in scored if r.fps >= min_fps]
    r, p = max(fast, key=lambda rp: (rp[1], -rp[0].e2e_ms)) if fast else \
        max(scored, key=lambda rp: rp[0].fps)
    return None, r, p
