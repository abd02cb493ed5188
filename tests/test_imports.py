"""The house's import rules: the verified path, the planner and the fleet pool's module
import without torch or Ray (or any optional package), and the packages of src/ import each
other in one direction only."""

import ast
import pathlib
import subprocess
import sys

SRC = pathlib.Path(__file__).parent.parent / "src" / "branchguard"
OPTIONAL = ("torch", "numba", "pybullet", "scipy", "pandas", "ray")
WITHOUT_OPTIONAL = ["branchguard.engine", "branchguard.protocol", "branchguard.protocol.vectors",
                    "branchguard.runtime.edge", "branchguard.runtime.fog",
                    "branchguard.runtime.report", "branchguard.runtime.trust",
                    "branchguard.runtime.metrics", "branchguard.fleet.ray_pool",
                    "branchguard.planner.costmodel", "branchguard.planner.profiles",
                    "branchguard.planner.calibrate", "branchguard.sim.launch",
                    "branchguard.sim.figures", "branchguard.sim.demo", "branchguard.sim.sources",
                    "branchguard.detection", "branchguard.kinds", "branchguard.cli.main",
                    "branchguard.firmware.export"]

# package -> the packages it may import (README "Layout"); cli may import everything
ALLOWED = {
    "errors": set(), "kinds": set(), "detection": {"errors"},
    "protocol": {"errors"},
    "engine": {"errors", "kinds"},
    "runtime": {"engine", "protocol", "errors"},
    "models": {"kinds", "errors"},
    "data": {"errors"},
    "train": {"models", "data", "engine", "errors"},
    "quant": {"models", "engine", "data", "errors"},
    "planner": {"models", "engine", "kinds", "detection", "errors"},
    "sim": {"runtime", "engine", "protocol", "data", "planner", "detection", "errors"},
    # the flight simulator: processes and sources from sim, never the other way
    "flightsim": {"sim", "runtime", "engine", "protocol", "data", "planner", "detection",
                  "errors"},
    "fleet": {"runtime", "engine", "errors"},
    "firmware": {"engine", "errors"},
    "attacks": {"runtime", "engine", "protocol", "detection", "errors"},
    # the top floor under cli: experiments orchestrate everything below
    "experiments": {"attacks", "sim", "flightsim", "runtime", "engine", "protocol", "models",
                    "quant", "detection", "data", "planner", "errors"},
    "fuzzing": {"protocol", "engine", "errors"},  # the fuzz targets (benchmarks/fuzz.py)
}


def test_verified_path_and_planner_import_without_optional_packages():
    """As in a venv without torch, numba, pybullet, scipy or pandas: importing any of them
    fails, and none of these modules tries."""
    code = ("import sys\n"
            + "".join(f"sys.modules[{m!r}] = None\n" for m in OPTIONAL)
            + "".join(f"import {m}\n" for m in WITHOUT_OPTIONAL))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


def package_of(path: pathlib.Path) -> str:
    rel = path.relative_to(SRC).parts
    name = rel[0].removesuffix(".py")
    return "cli" if name == "__main__" else name


def imports() -> dict[str, set[str]]:
    """Package -> branchguard packages its modules import (at the top or inside functions)."""
    graph: dict[str, set[str]] = {}
    for path in SRC.rglob("*.py"):
        src = package_of(path)
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            for name in names:
                parts = name.split(".")
                if parts[0] == "branchguard" and len(parts) > 1 and parts[1] != "__version__":
                    graph.setdefault(src, set()).add(parts[1])
    return graph


def test_imports_point_one_way():
    graph = imports()
    for src, targets in graph.items():
        if src in ("cli", "__init__"):
            continue
        bad = targets - ALLOWED[src] - {src}
        assert not bad, f"{src} imports {sorted(bad)}"
    # no cycle between packages
    def reach(start, seen):
        for t in graph.get(start, set()) - {start}:
            if t not in seen:
                seen.add(t)
                reach(t, seen)
        return seen
    for pkg in graph:
        if pkg not in ("cli", "__init__"):
            assert pkg not in reach(pkg, set()), f"{pkg} imports itself through others"


def module_graph(root: pathlib.Path) -> dict[str, set[str]]:
    """Module -> the modules of the same tree it imports, anywhere: at the top, inside
    functions, under TYPE_CHECKING, as ``import a.b``, ``from a.b import c`` (module c where
    a/b/c.py exists, else a.b) or a relative import."""
    def name(p: pathlib.Path) -> str:
        parts = list(p.relative_to(root.parent).with_suffix("").parts)
        return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)

    mods = {name(p): p for p in root.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for mod, path in mods.items():
        pkg = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
            graph.setdefault(mod, set()).update(t for t in targets if t in mods and t != mod)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The groups of modules that import each other round a loop (Tarjan's SCCs)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in list(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle_between_modules():
    """Not even through a function-local or a type-only import (issue 42)."""
    assert cycles(module_graph(SRC)) == []


def test_the_cycle_check_sees_function_local_and_package_imports(tmp_path):
    """The old engine choose <-> model pair: each imported the other inside a function,
    one of them as ``from package import module``."""
    pkg = tmp_path / "pkg" / "engine"
    pkg.mkdir(parents=True)
    (tmp_path / "pkg" / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "choose.py").write_text("def f():\n    from pkg.engine.model import Engine\n")
    (pkg / "model.py").write_text("def g():\n    from pkg.engine import choose\n")
    (pkg / "other.py").write_text("from typing import TYPE_CHECKING\n"
                                  "if TYPE_CHECKING:\n    from . import model\n")
    assert cycles(module_graph(tmp_path / "pkg")) == [["pkg.engine.choose",
                                                       "pkg.engine.model"]]


def test_no_private_names_across_packages():
    """``from branchguard.X import _name`` only within package X."""
    for path in SRC.rglob("*.py"):
        src = package_of(path)
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and \
                    node.module.startswith("branchguard."):
                target = node.module.split(".")[1]
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert target == src or not private, f"{path}: {private} from {node.module}"


def _identifiers(path: pathlib.Path) -> set[str]:
    """Every name the code of a module uses or defines (not its comments or docstrings)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Name):
            out.add(node.id)
        elif isinstance(node, ast.Attribute):
            out.add(node.attr)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(node.name)
        elif isinstance(node, ast.arg):
            out.add(node.arg)
        elif isinstance(node, ast.alias):
            out.add(node.asname or node.name)
    return out


def test_the_runtime_knows_nothing_of_attacks():
    """docs/runtime.md: fault injection plugs in through the reply hook, whose own wiring
    (an attack's signal switch) is the hook's ``start``; no runtime code names an attack."""
    words = ("attack", "switch", "malicious", "tamper", "mitm")
    for path in (SRC / "runtime").rglob("*.py"):
        bad = sorted(n for n in _identifiers(path) if any(w in n.lower() for w in words))
        assert not bad, f"{path.name} names {bad}"


def test_attacks_import_nothing_from_the_simulator():
    """attacks/ keeps transforms, the proxy and the switch; the experiments that orchestrate
    processes and flights live in experiments/ (the ALLOWED table says so too)."""
    for path in (SRC / "attacks").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert not node.module.startswith(("branchguard.sim", "branchguard.flightsim")), \
                    f"{path.name} imports {node.module}"


def test_cli_modules_share_only_public_helpers():
    """One module per command group; what several use is public in cli/common.py or
    cli/options.py, so no cli module imports another's private name."""
    for path in (SRC / "cli").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(
                    "branchguard.cli."):
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, f"{path.name} imports {private} from {node.module}"


def test_no_cycle_between_the_modules_of_a_package():
    """Inside a package too, imports (at the top or in functions) point one way: e.g. the
    models' config knows no model class (models.build_model builds from it)."""
    for pkg in ("models", "runtime", "engine", "protocol", "sim", "flightsim", "planner",
                "attacks"):
        graph: dict[str, set[str]] = {}
        for path in (SRC / pkg).rglob("*.py"):
            mod = ".".join(path.relative_to(SRC).with_suffix("").parts).removesuffix(".__init__")
            tree = ast.parse(path.read_text())
            typing_only = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
                           and getattr(node.test, "id", "") == "TYPE_CHECKING"
                           for n in ast.walk(node)}   # annotations only: not an import
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and node.module and node.level == 0 \
                        and id(node) not in typing_only:
                    name = node.module.removeprefix("branchguard.")
                    if name.startswith(pkg + ".") and name != mod:
                        graph.setdefault(mod, set()).add(name)

        for mod in graph:
            assert mod not in _reach(graph, mod, set()), \
                f"{mod} imports itself through {pkg}'s modules"


def _reach(graph: dict[str, set[str]], start: str, seen: set[str]) -> set[str]:
    for t in graph.get(start, set()):
        if t not in seen:
            seen.add(t)
            _reach(graph, t, seen)
    return seen
