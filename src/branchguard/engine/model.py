"""The integer model (trunk, branches, head, fallback) and the backends that run it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from branchguard.engine import backends, reference
from branchguard.engine.ops import Stage, merge_branches
from branchguard.engine.prepare import StagePlan, prepare
from branchguard.errors import BranchguardError


@dataclass(eq=False)
class IntegerModel:
    """Everything the edge and the fog need; ``fingerprint`` names it exactly (fileformat)."""

    config: dict                  # architecture of the split model and of the fallback
    trunk: Stage
    branches: list[Stage]
    head: Stage
    head_scale: np.ndarray        # float64 (4,) or (5,): value = head int32 output * scale
    fallback: Stage | None = None
    fallback_scale: np.ndarray | None = None
    fingerprint: str = ""
    extra: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        # every stage is checked and planned once (engine/prepare.py); backends reuse the plans
        self.plans: dict[str, StagePlan] = {"trunk": prepare(self.trunk, "trunk"),
                                            "head": prepare(self.head, "head")}
        for i, b in enumerate(self.branches):
            self.plans[f"branch{i}"] = prepare(b, f"branch {i}")
        if self.fallback is not None:
            self.plans["fallback"] = prepare(self.fallback, "fallback")

    def check_split(self) -> None:
        """The shapes that make trunk, branches, head and fallback one split model
        (docs/integer-spec.md section 10); edge and fog refuse a file that breaks them."""
        t_in, t_out = tuple(self.trunk.in_shape), tuple(self.trunk.out_shape)
        b0 = self.branches[0]
        problems = []
        if len(t_in) != 3 or t_in[0] != 1:
            problems.append(f"the trunk reads an image (1, H, W), not {t_in}")
        if any((tuple(b.in_shape), tuple(b.out_shape)) != (tuple(b0.in_shape),
                                                           tuple(b0.out_shape))
               for b in self.branches):
            problems.append("the branches differ in shape")
        if tuple(b0.in_shape) != t_out:
            problems.append(f"the branches read {tuple(b0.in_shape)}, the trunk makes {t_out}")
        c, *hw = b0.out_shape
        if tuple(self.head.in_shape) != (self.num_branches * c, *hw):
            problems.append(f"the head reads {tuple(self.head.in_shape)}, the {self.num_branches}"
                            f" branches make {(self.num_branches * c, *hw)}")
        for name, stage, scale in (("head", self.head, self.head_scale),
                                   ("fallback", self.fallback, self.fallback_scale)):
            if stage is None:
                continue
            if stage.out_dtype != "int32" or len(stage.out_shape) != 1:
                problems.append(f"the {name} must end in a final linear layer (int32 vector)")
            elif scale is None or tuple(scale.shape) != tuple(stage.out_shape):
                problems.append(f"{name}_scale must have one value per {name} output")
            elif tuple(stage.out_shape) not in ((4,), (5,)):
                problems.append(f"the {name} outputs (x, y, z, phi) or (x, y, z, phi, subject "
                                f"in view), not {stage.out_shape[0]} values")
        if self.fallback is not None and tuple(self.fallback.out_shape) != tuple(
                self.head.out_shape):
            problems.append(f"the head has {self.head.out_shape[0]} outputs and the fallback "
                            f"{self.fallback.out_shape[0]}: both say the same things")
        if self.fallback is not None and tuple(self.fallback.in_shape) != t_in:
            problems.append(f"the fallback reads {tuple(self.fallback.in_shape)}, the trunk "
                            f"{t_in}: both read the same image")
        if any(tuple(b.out_shape) != tuple(b0.out_shape) or b.out_dtype != "int8"
               for b in self.branches) or self.trunk.out_dtype != "int8":
            problems.append("the trunk and branches output int8 tensors")
        if problems:
            raise BranchguardError("not a split model: " + "; ".join(problems))

    @property
    def num_branches(self) -> int:
        return len(self.branches)

    @property
    def visibility(self) -> bool:
        """The head's fifth output says whether the subject is in view (.bgm version 2)."""
        return tuple(self.head.out_shape) == (5,)

    def pose(self, head_out: np.ndarray) -> np.ndarray:
        """Dequantise the head's int32 output to (x, y, z, phi[, visibility logit]): the only
        float step."""
        return head_out.astype(np.float64) * self.head_scale

    def fallback_pose(self, out: np.ndarray) -> np.ndarray:
        return out.astype(np.float64) * self.fallback_scale

    def read(self, out: np.ndarray, fallback: bool = False) -> tuple[np.ndarray | None, bool]:
        """One frame's int32 output (head or fallback) -> (pose (x, y, z, phi) or None,
        subject in view). The decision is on the integer, acc[4] > 0 (its scale is
        positive), so every backend and the C edge decide alike; a 4-output model always
        sees the subject."""
        out = np.asarray(out).reshape(-1)
        values = self.fallback_pose(out) if fallback else self.pose(out)
        if len(out) == 5 and not int(out[4]) > 0:
            return None, False
        return values[:4], True


class Engine:
    """Same calls on every backend: trunk, branch i, all branches, head, fallback (batched).

    Images are uint8 (B, 96, 160); T and branch tensors int8 NCHW; head/fallback int32 (B, 4).
    ``threads`` is exactly how many threads the backend computes with: BLAS and OpenMP pools
    (threadpoolctl), torch and Numba alike; the default of 1 keeps a small shared machine
    from spin-waiting threads (measured here to slow GEMMs 100-fold).
    """

    def __init__(self, model: IntegerModel, backend: str = backends.PORTABLE,
                 device: str = "cpu", threads: int = 1):
        backends.get(backend)
        if threads < 1:
            raise BranchguardError(f"threads must be at least 1, got {threads}")
        from threadpoolctl import threadpool_limits

        threadpool_limits(threads)  # process-wide, for the BLAS and OpenMP pools loaded now
        self.model, self.backend, self.threads = model, backend, threads
        plans = dict(model.plans)
        plans["branches"] = prepare(merge_branches(model.branches), "branches")
        self._run = {k: backends.stage_runner(p, backend, device, threads)
                     for k, p in plans.items()}
        self._in = {k: p.in_shape for k, p in plans.items()}

    def _call(self, stage: str, x: np.ndarray) -> np.ndarray:
        if tuple(x.shape[1:]) != self._in[stage]:
            raise BranchguardError(f"the {stage} stage takes per-sample shape {self._in[stage]}, "
                                   f"got {tuple(x.shape[1:])}")
        return self._run[stage](x)

    def _images(self, stage: str, images: np.ndarray) -> np.ndarray:
        images = _batch(images, 3)
        run = self._run[stage]
        if hasattr(run, "run_images"):  # the native backend reads camera bytes as they are
            if images.dtype != np.uint8:
                raise BranchguardError(f"images must be uint8, got {images.dtype}")
            if (1, *images.shape[1:]) != self._in[stage]:
                raise BranchguardError(f"the {stage} stage takes per-sample shape "
                                       f"{self._in[stage]}, got {(1, *images.shape[1:])}")
            return run.run_images(images)
        return self._call(stage, reference.image_to_int8(images))

    def trunk(self, images: np.ndarray) -> np.ndarray:
        return self._images("trunk", images)

    def branch(self, t: np.ndarray, i: int) -> np.ndarray:
        if not 0 <= i < self.model.num_branches:
            raise BranchguardError(f"branch {i} out of range 0..{self.model.num_branches - 1}")
        return self._call(f"branch{i}", _batch(t, 4))

    def branches(self, t: np.ndarray) -> np.ndarray:
        """All N branches as one grouped computation: (B, N*C_B, H_B, W_B)."""
        return self._call("branches", _batch(t, 4))

    def head(self, b: np.ndarray) -> np.ndarray:
        return self._call("head", _batch(b, 4))

    def fallback(self, images: np.ndarray) -> np.ndarray:
        if "fallback" not in self._run:
            raise BranchguardError("this model file has no fallback network")
        return self._images("fallback", images)

    def warm_up(self) -> None:
        """Run every stage once on a blank frame, so that one-time costs (Numba compiling,
        oneDNN choosing kernels) are paid before a deadline is running, not on frame 1."""
        images = np.zeros((1, *self.model.trunk.in_shape[-2:]), np.uint8)
        t = self.trunk(images)
        b = self.branches(t)
        self.branch(t, 0)
        self.head(b)
        if "fallback" in self._run:
            self.fallback(images)

    def infer(self, images: np.ndarray) -> np.ndarray:
        """Whole split model in one place (no verification): pose (B, 4) float64."""
        return self.model.pose(self.head(self.branches(self.trunk(images))))


def _batch(x: np.ndarray, ndim: int) -> np.ndarray:
    x = np.asarray(x)
    if x.ndim != ndim:
        raise BranchguardError(f"expected a batched array with {ndim} dimensions, got shape "
                               f"{x.shape}")
    return x
