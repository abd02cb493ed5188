"""What an attacker does to one BRANCHES reply: shared by the MITM proxy and a malicious fog.

Each mode is a ``ReplyAttack`` taking (seq, branch tensors as bytes) and returning the bytes
to send instead. Modes that act on message boundaries (reorder, delay, drop, garbage) are
handled by the proxy/fog loop, which asks ``timing`` and ``framing`` what to do.
"""

from __future__ import annotations

import random
import secrets
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from branchguard.errors import BranchguardError

MODES = ("tamper-one", "tamper-all", "targeted", "replay", "reorder", "stale", "delay", "drop",
         "garbage")
BYTE_MODES = ("tamper-one", "tamper-all", "targeted", "replay", "stale", "garbage")


@dataclass
class AttackConfig:
    mode: str
    from_frame: int = 1
    to_frame: int = 0              # first frame no longer attacked; 0 = never stops
    branch: int = -1               # tamper-one: fixed branch, -1 = random per frame
    magnitude: str = "large"       # tamper-*: lsb (one value +-1) or large (random values)
    target_x: float = 1.0          # targeted: pose x the head should output (metres)
    replay_lag: int = 10           # replay: answer with the reply of this many frames ago
    delay_ms: float = 0.0          # delay: fixed latency added to each reply
    jitter_ms: float = 0.0         # delay: uniform extra latency 0..jitter
    drop_fraction: float = 1.0     # drop: share of replies dropped
    garbage: str = "corrupt"       # garbage: corrupt (header bytes) or truncate (and close)
    seed: int = 0
    history: deque = field(default_factory=lambda: deque(maxlen=256))

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise BranchguardError(f"unknown attack mode {self.mode!r}: choose one of "
                                   f"{', '.join(MODES)}")
        if self.magnitude not in ("lsb", "large"):
            raise BranchguardError("--magnitude must be lsb or large")
        if not 0 <= self.drop_fraction <= 1:
            raise BranchguardError("--drop-fraction must be in [0, 1]")
        if self.garbage not in ("corrupt", "truncate"):
            raise BranchguardError("--garbage must be corrupt or truncate")
        if self.delay_ms < 0 or self.jitter_ms < 0 or self.replay_lag < 1:
            raise BranchguardError("delays must be >= 0 and --replay-lag >= 1")
        self.rng = random.Random(self.seed)

    def active(self, seq: int) -> bool:
        return seq >= self.from_frame and (self.to_frame == 0 or seq < self.to_frame)


_SETTABLE = {"branch": int, "magnitude": str, "target_x": float, "replay_lag": int,
             "delay_ms": float, "jitter_ms": float, "drop_fraction": float, "garbage": str,
             "seed": int}


def attack_config(mode: str, from_frame: int, to_frame: int, settings: list[str]) -> AttackConfig:
    """AttackConfig from CLI options; ``settings`` are KEY=VALUE strings (docs/security.md)."""
    kwargs = {}
    for item in settings:
        key, sep, value = item.partition("=")
        key = key.strip().replace("-", "_")
        if not sep or key not in _SETTABLE:
            raise BranchguardError(f"--set {item!r}: expected KEY=VALUE with KEY one of "
                                   f"{', '.join(_SETTABLE)}")
        try:
            kwargs[key] = _SETTABLE[key](value)
        except ValueError:
            raise BranchguardError(f"--set {item!r}: {value!r} is not a valid "
                                   f"{_SETTABLE[key].__name__}") from None
    if from_frame < 1 or to_frame < 0:
        raise BranchguardError("--from-frame must be >= 1 and --to-frame >= 0")
    return AttackConfig(mode, from_frame, to_frame, **kwargs)


def tamper(data: bytes, n: int, which: list[int], magnitude: str, rng: random.Random) -> bytes:
    """Alter branches ``which``: one value by one LSB, or every value to random bytes."""
    out = np.frombuffer(data, np.int8).reshape(n, -1).copy()
    for k in which:
        if magnitude == "lsb":
            i = rng.randrange(out.shape[1])
            out[k, i] = out[k, i] + 1 if out[k, i] < 127 else out[k, i] - 1
        else:
            fresh = np.frombuffer(rng.randbytes(out.shape[1]), np.int8)
            same = fresh == out[k]
            fresh = np.where(same, fresh ^ 1, fresh)  # make sure every value changes
            out[k] = fresh
    return out.tobytes()


class Targeted:
    """Crafts branch tensors so the head outputs x <= target, changing as few branches as it
    can. The attacker knows the model: for each channel of a branch it pushes every value to
    the end that lowers the head's x output, branch after branch, until x is low enough."""

    def __init__(self, model, target_x: float):
        from branchguard.engine import Engine

        self.engine, self.model, self.target_x = Engine(model, "fast"), model, target_x
        head = model.head
        lin = next(op for op in reversed(head.ops) if hasattr(op, "requant") and
                   not op.requant)
        self.only_pool_linear = len(head.ops) == 2
        self.wx = lin.weight[0].astype(np.int64)   # the x row of the final linear layer
        self.branch_shape = tuple(model.branches[0].out_shape)

    def craft(self, data: bytes) -> tuple[bytes, int]:
        n = self.model.num_branches
        c = self.branch_shape[0]
        b = np.frombuffer(data, np.int8).reshape(n, *self.branch_shape).copy()
        changed = 0
        for k in range(n):
            w = self.wx[k * c:(k + 1) * c] if self.only_pool_linear else None
            if w is not None:
                # head = pool + linear: lower x by setting channels with w>0 low, w<0 high
                b[k] = np.where((w > 0)[:, None, None], -128, 127).astype(np.int8)
            else:  # a deeper head: saturate the whole branch low (crude but effective)
                b[k] = -128
            changed += 1
            x = self.model.pose(self.engine.head(b.reshape(1, -1, *self.branch_shape[1:])))[0, 0]
            if x <= self.target_x:
                break
        return b.tobytes(), changed


def transform_reply(cfg: AttackConfig, seq: int, data: bytes, n: int,
                    targeted: Targeted | None = None) -> bytes:
    """The branch bytes an attacker sends for reply ``seq`` (byte-level modes)."""
    cfg.history.append((seq, data))
    if not cfg.active(seq):
        return data
    if cfg.mode == "tamper-one":
        k = cfg.branch if cfg.branch >= 0 else secrets.randbelow(n)
        return tamper(data, n, [k], cfg.magnitude, cfg.rng)
    if cfg.mode == "tamper-all":
        return tamper(data, n, list(range(n)), cfg.magnitude, cfg.rng)
    if cfg.mode == "targeted":
        assert targeted is not None, "targeted mode needs the model"
        return targeted.craft(data)[0]
    if cfg.mode in ("replay", "stale", "reorder"):  # a fog "reorders" by answering stale
        lag = cfg.replay_lag if cfg.mode == "replay" else 1
        old = [d for s, d in cfg.history if s == seq - lag]
        return old[0] if old else data
    return data


class FlipBranch:
    """Fault injection as a fog reply hook: from frame ``from_frame`` to ``to_frame``
    (exclusive; 0 = forever) flip the least significant bit of every value of branch
    ``branch``, or of a branch drawn for each reply with -1."""

    def __init__(self, branch: int = -1, from_frame: int = 1, to_frame: int = 0):
        self.branch, self.from_frame, self.to_frame = branch, from_frame, to_frame

    def active(self, seq: int) -> bool:
        return seq >= self.from_frame and (self.to_frame == 0 or seq < self.to_frame)

    async def __call__(self, seq: int, data: bytes, n: int) -> bytes:
        if not self.active(seq):
            return data
        k = self.branch if self.branch >= 0 else secrets.randbelow(n)
        out = np.frombuffer(data, np.uint8).reshape(n, -1).copy()
        out[k] ^= 1
        return out.tobytes()


class MaliciousFog:
    """A compromised fog as a reply hook: it holds the key, so only verification can catch
    it (docs/security.md)."""

    def __init__(self, cfg: AttackConfig, model):
        self.cfg = cfg
        self.targeted = Targeted(model, cfg.target_x) if cfg.mode == "targeted" else None

    async def __call__(self, seq: int, data: bytes, n: int):
        import asyncio

        from branchguard.runtime.fog import DROP, Raw

        cfg = self.cfg
        if not cfg.active(seq):
            cfg.history.append((seq, data))
            return data
        if cfg.mode == "delay":
            await asyncio.sleep((cfg.delay_ms + cfg.rng.uniform(0, cfg.jitter_ms)) / 1000)
            return data
        if cfg.mode == "drop" and cfg.rng.random() < cfg.drop_fraction:
            return DROP  # never answer: the edge's deadline expires
        if cfg.mode == "garbage":
            return Raw(b"XX" + bytes(30))
        # "reorder" from a fog means answering with the previous frame's branches
        return transform_reply(cfg, seq, data, n, self.targeted)
