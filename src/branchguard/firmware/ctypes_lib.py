"""The exported C as a shared library, called from Python through ctypes (tests and the
benchmark compare it with the engine, docs/firmware.md)."""

from __future__ import annotations

import ctypes
import os
import subprocess

import numpy as np

from branchguard.firmware.export import export_c

FLAGS = ("-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror")


class CModel:
    """``trunk(image)``, ``branch(k, t)``, ``head(b_all)``, ``fallback(image)`` in C."""

    def __init__(self, model, workdir: str, cc: str = "cc", opt: str = "-O3",
                 kernels: str = "c", cores: int = 8):
        """``kernels="pulp"``: the PULP kernels, each step divided over ``cores`` cores (run
        one slice after another: the cluster's bytes)."""
        self.model = model
        export_c(model, workdir, kernels=kernels)
        lib = os.path.join(workdir, "libbgmodel.so")
        names = ["bg_kernels.c", "bg_model.c", "bg_model_data.c"]
        flags = list(FLAGS)
        if kernels == "pulp":
            names += ["bg_pulp.c", "bg_cluster.c", "bg_tiled.c"]
            flags = ["-std=gnu11", "-fno-strict-aliasing", "-Wall", "-Wextra", "-Werror",
                     f"-DBG_PULP_CORES={cores}"]
        srcs = [os.path.join(workdir, f) for f in names]
        subprocess.run([cc, *flags, opt, "-shared", "-fPIC", "-o", lib, *srcs], check=True)
        self.lib = ctypes.CDLL(lib)
        for name in ("bg_trunk_run", "bg_branch_run", "bg_head_run", "bg_fallback_run"):
            getattr(self.lib, name).restype = None
        self.t_shape = tuple(model.trunk.out_shape)
        self.b_shape = tuple(model.branches[0].out_shape)
        self.n_out = model.head.out_shape[0]

    @staticmethod
    def _p(a: np.ndarray):
        return a.ctypes.data_as(ctypes.c_void_p)

    def trunk(self, image: np.ndarray) -> np.ndarray:
        image = np.ascontiguousarray(image, np.uint8)
        t = np.empty(self.t_shape, np.int8)
        self.lib.bg_trunk_run(self._p(image), self._p(t))
        return t

    def branch(self, k: int, t: np.ndarray) -> np.ndarray:
        t = np.ascontiguousarray(t, np.int8)
        b = np.empty(self.b_shape, np.int8)
        self.lib.bg_branch_run(ctypes.c_int(k), self._p(t), self._p(b))
        return b

    def head(self, b_all: np.ndarray) -> np.ndarray:
        b_all = np.ascontiguousarray(b_all, np.int8)
        acc = np.empty(self.n_out, np.int32)
        self.lib.bg_head_run(self._p(b_all), self._p(acc))
        return acc

    def fallback(self, image: np.ndarray) -> np.ndarray:
        image = np.ascontiguousarray(image, np.uint8)
        acc = np.empty(self.n_out, np.int32)
        self.lib.bg_fallback_run(self._p(image), self._p(acc))
        return acc


def count_mismatches(c: CModel, engine, images: np.ndarray) -> int:
    """Frames of ``images`` (N, H, W) on which any stage of the C library (trunk, the N
    branches one by one, head, fallback) differs from ``engine``'s bytes."""
    bad = 0
    n = c.model.num_branches
    for im in images:
        t = engine.trunk(im[None])[0]
        ct = c.trunk(im)
        b = engine.branches(t[None])[0]
        cb = np.concatenate([c.branch(k, ct) for k in range(n)])
        bad += not (np.array_equal(ct, t) and np.array_equal(cb, b)
                    and np.array_equal(c.head(cb), engine.head(b[None])[0])
                    and np.array_equal(c.fallback(im), engine.fallback(im[None])[0]))
    return bad
