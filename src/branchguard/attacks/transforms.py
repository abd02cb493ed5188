"""What an attacker does to BRANCHES replies, shared by the MITM proxy and a compromised fog.

``AttackConfig`` says which mode attacks which frames; ``alter_branches`` and
``transform_reply`` produce the branch bytes of the byte-level modes; ``MaliciousFog`` is the
fog's reply hook (runtime/fog.py), which also handles the modes that act on messages
(delay, drop, garbage). The proxy (attacks/proxy.py) handles those itself.
"""

from __future__ import annotations

import enum
import random
import secrets
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from branchguard.errors import BranchguardError


class AttackMode(str, enum.Enum):
    TAMPER_ONE = "tamper-one"     # alter one branch (fixed, or drawn per frame)
    TAMPER_ALL = "tamper-all"     # alter every branch
    TARGETED = "targeted"         # craft branches so the head outputs x <= target_x
    REPLAY = "replay"             # answer with the reply of replay_lag frames ago
    REORDER = "reorder"           # swap consecutive replies (a fog: answer with the previous)
    STALE = "stale"               # answer with the previous frame's reply
    DELAY = "delay"               # hold each reply delay_ms (+ jitter)
    DROP = "drop"                 # never answer a share of frames
    GARBAGE = "garbage"           # break the framing


class Magnitude(str, enum.Enum):
    LSB = "lsb"                   # one value of the branch moves by one
    FLIP = "flip"                 # every value's least significant bit flips
    LARGE = "large"               # every value becomes a different random byte


class Garbage(str, enum.Enum):
    CORRUPT = "corrupt"           # a bad magic in the header
    TRUNCATE = "truncate"         # half a message, then close


MODES = tuple(m.value for m in AttackMode)


@dataclass
class AttackConfig:
    mode: AttackMode
    from_frame: int = 1
    to_frame: int | None = None    # first frame no longer attacked; None: never stops
    branch: int | None = None      # tamper-one: this branch, or None for one drawn per frame
    magnitude: Magnitude = Magnitude.LARGE
    target_x: float = 1.0          # targeted: pose x the head should output (metres)
    replay_lag: int = 10           # replay: answer with the reply of this many frames ago
    delay_ms: float = 0.0          # delay: fixed latency added to each reply
    jitter_ms: float = 0.0         # delay: uniform extra latency 0..jitter
    drop_fraction: float = 1.0     # drop: share of replies dropped
    garbage: Garbage = Garbage.CORRUPT
    seed: int = 0
    switch: bool = False           # the attack is on only between SIGUSR1 and SIGUSR2
    switched_on: bool = False
    history: deque = field(default_factory=lambda: deque(maxlen=256))

    def __post_init__(self) -> None:
        try:
            self.mode = AttackMode(self.mode)
        except ValueError:
            raise BranchguardError(f"unknown attack mode {self.mode!r}: choose one of "
                                   f"{', '.join(MODES)}") from None
        for name, kind in (("magnitude", Magnitude), ("garbage", Garbage)):
            try:
                setattr(self, name, kind(getattr(self, name)))
            except ValueError:
                raise BranchguardError(f"--set {name}: choose one of "
                                       f"{', '.join(k.value for k in kind)}") from None
        if not 0 <= self.drop_fraction <= 1:
            raise BranchguardError("--set drop_fraction must be in [0, 1]")
        if self.delay_ms < 0 or self.jitter_ms < 0 or self.replay_lag < 1:
            raise BranchguardError("delays must be >= 0 and replay_lag >= 1")
        if self.from_frame < 1 or (self.to_frame is not None and self.to_frame <= self.from_frame):
            raise BranchguardError("--from-frame must be >= 1 and --to-frame after it")
        if self.branch is not None and self.branch < 0:
            raise BranchguardError("--set branch must be 0 or more (leave it out for a branch "
                                   "drawn per frame)")
        self.rng = random.Random(self.seed)

    def active(self, seq: int) -> bool:
        """Whether reply ``seq`` (the TRUNK seq of its session) is attacked: inside the frame
        window, or, with ``switch``, while switched on (the window is then ignored)."""
        if self.switch:
            return self.switched_on
        return seq >= self.from_frame and (self.to_frame is None or seq < self.to_frame)

    def remember(self, seq: int, data: bytes) -> None:
        self.history.append((seq, data))

    def earlier(self, seq: int) -> bytes | None:
        """The remembered reply that replay (replay_lag frames back) or stale, reorder (one
        frame back) sends for ``seq``, if there is one yet."""
        lag = self.replay_lag if self.mode is AttackMode.REPLAY else 1
        return next((d for s, d in self.history if s == seq - lag), None)


_SETTABLE = {"branch": int, "magnitude": str, "target_x": float, "replay_lag": int,
             "delay_ms": float, "jitter_ms": float, "drop_fraction": float, "garbage": str,
             "seed": int}


def attack_config(mode: str, from_frame: int, to_frame: int | None,
                  settings: list[str], switch: bool = False) -> AttackConfig:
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
    return AttackConfig(mode, from_frame, to_frame, switch=switch, **kwargs)



def alter_branches(data: bytes, n: int, which: list[int], magnitude: Magnitude,
                   rng: random.Random) -> bytes:
    """The branch bytes with branches ``which`` altered by ``magnitude``."""
    out = np.frombuffer(data, np.int8).reshape(n, -1).copy()
    for k in which:
        if magnitude is Magnitude.LSB:
            i = rng.randrange(out.shape[1])
            out[k, i] = out[k, i] + 1 if out[k, i] < 127 else out[k, i] - 1
        elif magnitude is Magnitude.FLIP:
            out[k] ^= 1
        else:
            fresh = np.frombuffer(rng.randbytes(out.shape[1]), np.int8)
            out[k] = np.where(fresh == out[k], fresh ^ 1, fresh)  # every value changes
    return out.tobytes()


class Targeted:
    """Crafts branch tensors so the head outputs x <= target, changing as few branches as it
    can. The attacker knows the model: for each channel of a branch it pushes every value to
    the end that lowers the head's x output, branch after branch, until x is low enough."""

    def __init__(self, model, target_x: float):
        from branchguard.engine import Engine

        self.engine, self.model, self.target_x = Engine(model), model, target_x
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
    cfg.remember(seq, data)
    if not cfg.active(seq):
        return data
    if cfg.mode is AttackMode.TAMPER_ONE:
        k = cfg.branch if cfg.branch is not None else secrets.randbelow(n)
        if k >= n:
            raise BranchguardError(f"--set branch={k}: the model has branches 0..{n - 1}")
        return alter_branches(data, n, [k], cfg.magnitude, cfg.rng)
    if cfg.mode is AttackMode.TAMPER_ALL:
        return alter_branches(data, n, list(range(n)), cfg.magnitude, cfg.rng)
    if cfg.mode is AttackMode.TARGETED:
        if targeted is None:
            raise BranchguardError("the targeted attack needs the model")
        return targeted.craft(data)[0]
    if cfg.mode in (AttackMode.REPLAY, AttackMode.STALE, AttackMode.REORDER):
        old = cfg.earlier(seq)  # a fog "reorders" by answering with the previous reply
        return data if old is None else old
    return data


class MaliciousFog:
    """A compromised fog as the fog server's reply hook: it holds the key, so only the
    edge's verification can catch it (docs/security.md)."""

    def __init__(self, cfg: AttackConfig, model):
        self.cfg = cfg
        self.targeted = Targeted(model, cfg.target_x) if cfg.mode is AttackMode.TARGETED \
            else None
        if cfg.branch is not None and cfg.branch >= model.num_branches:
            raise BranchguardError(f"--set branch={cfg.branch}: the model has branches "
                                   f"0..{model.num_branches - 1}")

    def start(self, loop, emit) -> None:
        """Called by the fog when it starts serving (runtime/fog.py ReplyHook): with
        ``--attack-switch`` the attack follows SIGUSR1/SIGUSR2 (attacks/switch.py)."""
        if self.cfg.switch:
            from branchguard.attacks.switch import install_switch

            install_switch(loop, self.cfg, emit)

    async def __call__(self, seq: int, data: bytes, n: int):
        import asyncio

        from branchguard.runtime.session import DROP, Raw

        cfg = self.cfg
        if not cfg.active(seq):
            cfg.remember(seq, data)
            return data
        if cfg.mode is AttackMode.DELAY:
            await asyncio.sleep((cfg.delay_ms + cfg.rng.uniform(0, cfg.jitter_ms)) / 1000)
            return data
        if cfg.mode is AttackMode.DROP and cfg.rng.random() < cfg.drop_fraction:
            return DROP  # never answer: the edge's deadline expires
        if cfg.mode is AttackMode.GARBAGE:
            return Raw(b"XX" + bytes(30))
        return transform_reply(cfg, seq, data, n, self.targeted)
