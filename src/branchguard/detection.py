"""Detection odds of random-branch verification, for the planner and the experiments.

An attacker alters one of the N branch tensors of every reply; the edge recomputes K of the
N branches, drawn at random per frame, so each frame detects the attack with probability
p = K/N, independently. After n attacked frames:

    P(detected) = 1 - (1 - K/N)^n,   and within dt seconds at fps frames/s, n = floor(fps dt).
"""

from __future__ import annotations

import math

from branchguard.errors import BranchguardError

DTS = (0.5, 1.0, 1.5, 2.0)   # seconds after the attack starts: the paper's horizons


def per_frame(verify: int, branches: int) -> float:
    """p = K/N, with K verified of N branches."""
    if not 1 <= verify <= branches:
        raise BranchguardError(f"verify K={verify} must be in 1..N={branches}")
    return verify / branches


def recovery_frames(verify: int, branches: int, confidence: float = 0.95) -> int:
    """The fewest verified frames in a row after which a one-branch attacker still at work
    would have been caught with probability ``confidence``: the smallest n with
    (1 - K/N)^n <= 1 - confidence. Trust that returns after n clean frames has then seen,
    with that confidence, that the attack stopped (the edge's --recovery-frames)."""
    if not 0 < confidence < 1:
        raise BranchguardError(f"confidence must be in (0, 1), got {confidence}")
    miss = 1.0 - per_frame(verify, branches)
    if miss == 0.0:
        return 1
    return max(1, math.ceil(math.log(1.0 - confidence) / math.log(miss) - 1e-9))


def cdf(frames, p: float):
    """P(detected within ``frames`` attacked frames) for per-frame probability ``p``; frames
    may be a number or a NumPy array (it is floored)."""
    import numpy as np

    return 1.0 - (1.0 - p) ** np.floor(frames)


def p_detect(verify: int, branches: int, fps: float, dt: float) -> float:
    """P(a one-branch attack is detected within dt seconds at fps frames/s)."""
    return 1.0 - (1.0 - per_frame(verify, branches)) ** math.floor(fps * dt)


def attack_outcome(records, start, end, at, alarm, trusted, within: bool = False):
    """What a run's records say about an attack from ``start`` to ``end`` (exclusive), on
    the scale ``at(record)`` gives (frame seq or seconds): (the first record at or after
    ``start`` that raised the alarm, or None; the first at or after ``end`` that is trusted
    again, or None). ``within``: only an alarm before ``end`` counts as the detection. The
    demo, the security timeline and the flight all read their runs this way."""
    detected = next((r for r in records if at(r) >= start and (not within or at(r) < end)
                     and alarm(r)), None)
    restored = next((r for r in records if at(r) >= end and trusted(r)), None)
    return detected, restored
