"""The backend registry: one list of names for every caller, and configs that do no work."""

import ast
import pathlib

import numpy as np
import pytest

from branchguard.engine import BACKENDS, backends, choose
from branchguard.errors import BranchguardError

SRC = pathlib.Path(__file__).parent.parent.parent / "src" / "branchguard"


def test_the_registry_is_the_one_list_of_names():
    assert set(BACKENDS) == set(backends.REGISTRY)
    assert backends.PORTABLE in BACKENDS and backends.gpu_backend() in BACKENDS
    with pytest.raises(BranchguardError, match="unknown backend 'gpu9': choose one of "
                                               "reference, fast, torch, int8, native"):
        backends.get("gpu9")
    assert set(backends.installed()) <= set(BACKENDS) - {"reference"}
    assert backends.PORTABLE in backends.installed()
    text = backends.help_text()
    assert all(name in text for name in BACKENDS)
    assert backends.runs_on(backends.gpu_backend(), "cuda:1")
    assert not backends.runs_on(backends.PORTABLE, "cuda")


def test_no_source_file_but_the_registry_names_a_backend_by_string():
    """A literal backend name in an expression (a comparison, a default, a tuple) outside
    engine/backends.py would be a second place deciding which backend runs."""
    allowed = {SRC / "engine" / "backends.py"}
    found = []
    for path in SRC.rglob("*.py"):
        if path in allowed:
            continue
        tree = ast.parse(path.read_text())
        docstrings = {id(n.body[0].value) for n in ast.walk(tree)
                      if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef,
                                        ast.AsyncFunctionDef))
                      and n.body and isinstance(n.body[0], ast.Expr)}
        # keys of a report (out["native"]: the native library's facts) choose nothing
        docstrings |= {id(n.slice) for n in ast.walk(tree) if isinstance(n, ast.Subscript)}
        docstrings |= {id(k) for n in ast.walk(tree) if isinstance(n, ast.Dict)
                       for k in n.keys if k is not None}
        for node in ast.walk(tree):
            if isinstance(node, (ast.Compare, ast.arguments, ast.Tuple, ast.keyword,
                                 ast.Return, ast.Call)):
                for sub in ast.walk(node):
                    if isinstance(sub, ast.Constant) and sub.value in BACKENDS \
                            and id(sub) not in docstrings:
                        found.append(f"{path.relative_to(SRC)}:{sub.lineno} {sub.value!r}")
    # dtype names that happen to equal a backend's ("int8") are not backend choices
    found = [f for f in found if not f.endswith("'int8'")]
    assert not found, found


def test_building_an_edge_config_does_no_work(monkeypatch):
    """EdgeConfig() neither measures nor compiles: the backend is asked for when the
    runtime starts."""
    from branchguard.engine import native
    from branchguard.runtime.edge import EdgeConfig

    def refuse(*a, **k):
        raise AssertionError("EdgeConfig() did work")

    monkeypatch.setattr(native, "available", refuse)
    monkeypatch.setattr(choose, "choose", refuse)
    monkeypatch.setattr(choose, "installed", refuse)
    monkeypatch.setattr(backends, "installed", refuse)
    cfg = EdgeConfig()
    assert cfg.backend is None


def test_each_registered_cpu_backend_builds_a_runner_that_agrees(int_model):
    plan = int_model.plans["branch0"]
    x = np.random.default_rng(0).integers(-128, 128, (2, *plan.in_shape), dtype=np.int8)
    outs = {name: backends.stage_runner(plan, name)(x) for name in backends.installed()}
    outs["reference"] = backends.stage_runner(plan, "reference")(x)
    first = outs.pop("reference")
    for name, out in outs.items():
        assert np.array_equal(out, first), name
