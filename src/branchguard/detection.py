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


def cdf(frames, p: float):
    """P(detected within ``frames`` attacked frames) for per-frame probability ``p``; frames
    may be a number or a NumPy array (it is floored)."""
    import numpy as np

    return 1.0 - (1.0 - p) ** np.floor(frames)


def p_detect(verify: int, branches: int, fps: float, dt: float) -> float:
    """P(a one-branch attack is detected within dt seconds at fps frames/s)."""
    return 1.0 - (1.0 - per_frame(verify, branches)) ** math.floor(fps * dt)
