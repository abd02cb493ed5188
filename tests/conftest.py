"""Shared fixtures: a quantized random-weight split model with a fallback, as object and file;
a tiny random training file. Every test runs with one BLAS/OpenMP thread unless it asks for
more: pytest-xdist runs two workers, and pools of spinning threads on a busy machine slowed
one fixture's calibration from 3 s to 200 s (CI, 2026-12-17)."""

import os

os.environ.setdefault("SCIPY_ARRAY_API", "1")  # before SciPy: drone-controllers needs it

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import torch  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from branchguard.engine import save_model  # noqa: E402

torch.set_num_threads(1)


@pytest.fixture(scope="session", autouse=True)
def _one_thread_per_worker():
    with threadpool_limits(1):
        yield


@pytest.fixture(scope="session")
def int_model():
    from branchguard.models import Frontnet, MultiBranchMobileNetV2
    from branchguard.quant import quantize_models

    torch.manual_seed(0)
    split, fallback = MultiBranchMobileNetV2(8, 3, 8).eval(), Frontnet("160x32").eval()
    calib = np.random.default_rng(0).integers(0, 256, (16, 96, 160), dtype=np.uint8)
    return quantize_models(split, fallback, calib,
                           {"split": split.config, "fallback": fallback.config})


@pytest.fixture(scope="session")
def model_file(int_model, tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "random.bgm"
    save_model(int_model, str(path))
    return path


@pytest.fixture
def noise_dataset(tmp_path):
    """``make(n)`` -> path of an .npz training file of n random frames and poses."""
    from branchguard.data.loaders import save_dataset

    def make(n: int = 40):
        rng = np.random.default_rng(0)
        path = tmp_path / f"noise-{n}.npz"
        save_dataset(str(path), rng.integers(0, 256, (n, 96, 160), dtype=np.uint8),
                     rng.normal(size=(n, 4)).astype(np.float32), {})
        return path
    return make


def make_tiny_model(branches: int = 2, seed: int = 0):
    """A split model of a few hundred weights (branchguard.engine.golden.tiny_split_model)."""
    from branchguard.engine.golden import tiny_split_model

    return tiny_split_model(branches, seed)


@pytest.fixture(scope="session")
def tiny_model_file(tmp_path_factory):
    """``make(branches=2, seed=0)`` -> path of a tiny split model file (see make_tiny_model)."""
    folder = tmp_path_factory.mktemp("tiny")

    def make(branches: int = 2, seed: int = 0):
        path = folder / f"tiny-{branches}-{seed}.bgm"
        if not path.exists():
            save_model(make_tiny_model(branches, seed), str(path))
        return path
    return make


@pytest.fixture
def start_fog(tmp_path):
    """``start(model, *args, port=0, timeout=120)``: a fog server process
    (sim.launch.ServerProcess), stopped after the test. It runs the native backend unless
    ``args`` name one: the fog's measured default times every installed backend on each new
    model (int8's JIT compile alone is ~20 s), which tests of the protocol and the runtime
    need not pay; tests/engine/test_isa.py tests the choice itself."""
    from branchguard.sim.launch import fog_process

    fogs = []

    def start(model, *args, port=0, timeout=120.0):
        if "--backend" not in args:
            args = ("--backend", "native", *args)
        fogs.append(fog_process(model, tmp_path, *args, port=port, timeout=timeout))
        return fogs[-1]
    yield start
    for f in fogs:
        f.stop()


# make test hands whole files to two xdist workers (--dist loadfile). xdist's default order is
# by test count, largest first, which handed the Ray fleet module (5 tests, the longest file:
# 80 s on a quiet machine, 5 min beside two busy processes) out last, to run alone at the end.
# The Makefile turns that order off (--no-loadscope-reorder) and this hook restores it with the
# files named here first, so they overlap everything else.
SLOW_FIRST = ("tests/fleet/test_ray_pool.py",)


def pytest_collection_modifyitems(config, items):
    files: dict[str, list] = {}
    for item in items:
        files.setdefault(item.nodeid.split("::")[0], []).append(item)
    order = sorted(files, key=lambda f: (f not in SLOW_FIRST, -len(files[f])))
    items[:] = [item for f in order for item in files[f]]
