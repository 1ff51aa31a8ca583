"""The package's layers, read from the source: imports go down, never up, and never round in a cycle.

The order (lowest first) is the one docs/architecture.md describes. A module may import its own
layer and the layers below it. Imports inside functions are kept for optional heavy
dependencies only (torch, ray, Stable-Baselines3, rendering), never for foldenv's own modules.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("foldenv", "planners", "training")

# Lowest first. The root `foldenv` package only registers the environments (no foldenv import),
# so any module may import it; the old-path re-exports (foldenv.config, ...) sit on top and are
# for users and saved files only.
LAYERS = [
    "foldenv.core",
    "foldenv.model",
    "planners",
    "foldenv.sim",
    "foldenv.validate",
    "foldenv.graph",
    "foldenv.envs",
    "foldenv.learning",
    "foldenv.planning",
    "foldenv.view",
    "foldenv.execution",
    "training",
    "foldenv.cli",
    "foldenv.config", "foldenv.set_policy", "foldenv.plan_io",
]
# Imports inside functions: optional or heavy dependencies a caller may not need
# (toppra pulls matplotlib.pyplot: ~3 s on every CLI start that never times a path).
LAZY_OK = {"torch", "ray", "sb3_contrib", "stable_baselines3", "matplotlib", "imageio", "PIL", "coal", "trimesh", "safetensors",
           "viser", "toppra"}
# Own modules that import torch at module level: loaded inside the function that needs a model.
HEAVY = {"foldenv.learning.set_policy"}


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    # foldenv/configs is package data (its make_urdfs.py is a script), not a module of the layers.
    return {_module_name(p): p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py"))
            if "configs" not in p.relative_to(ROOT).parts}


def _imports(name: str, path: Path):
    """(imported module, line, at module level?) for every import of the source."""
    tree = ast.parse(path.read_text(), str(path))
    is_pkg = path.name == "__init__.py"
    in_function = {id(n) for f in ast.walk(tree) if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
                   for n in ast.walk(f)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            # `from foldenv.x import y` imports the module foldenv.x.y where there is one (as
            # import-linter reads it), else a name of foldenv.x.
            subs = [f"{mod}.{a.name}" for a in node.names]
            targets = [s for s in subs if s in MODULES] if all(s in MODULES for s in subs) else [mod] + subs
        else:
            continue
        for t in targets:
            yield t, node.lineno, id(node) not in in_function


def _layer(module: str) -> int | None:
    best = None
    for i, prefix in enumerate(LAYERS):
        if module == prefix or module.startswith(prefix + "."):
            if best is None or len(prefix) > len(LAYERS[best]):
                best = i
    return best


MODULES = _modules()


def _graph() -> dict[str, set[str]]:
    out: dict[str, set[str]] = {}
    for name, path in MODULES.items():
        out[name] = {t for t, _, _ in _imports(name, path) if t in MODULES and t != name}
    return out


def test_every_module_has_a_layer():
    assert [m for m in MODULES if m != "foldenv" and _layer(m) is None] == []


def test_imports_go_down_the_layers():
    upward = []
    for name, path in MODULES.items():
        mine = _layer(name)
        for target, line, _ in _imports(name, path):
            if target not in MODULES or target == "foldenv" or name == "foldenv":
                continue
            theirs = _layer(target)
            if theirs is not None and mine is not None and theirs > mine:
                upward.append(f"{path.relative_to(ROOT)}:{line}: {name} ({LAYERS[mine]}) imports {target} "
                              f"({LAYERS[theirs]})")
    assert upward == []


def test_no_import_cycles():
    graph = _graph()
    # Packages import their submodules (re-exports); a submodule importing its own package's
    # __init__ would then close a cycle, which the walk finds like any other.
    state: dict[str, int] = {}
    cycles = []

    def visit(node, stack):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(" -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    assert cycles == []


def test_imports_inside_functions_are_optional_heavy_dependencies_with_a_reason():
    lazy = []
    for name, path in MODULES.items():
        lines = path.read_text().splitlines()
        for target, line, at_top in _imports(name, path):
            if at_top:
                continue
            heavy = target.split(".")[0] in LAZY_OK or any(target == h or target.startswith(h + ".") for h in HEAVY)
            if not heavy or "#" not in lines[line - 1]:
                lazy.append(f"{path.relative_to(ROOT)}:{line}: {target}")
    assert sorted(set(lazy)) == []


@pytest.mark.parametrize("module", sorted(m for m in MODULES if m.startswith("planners")))
def test_planners_never_import_the_simulator(module):
    for target, line, _ in _imports(module, MODULES[module]):
        assert target.split(".")[0] != "pybullet" and not target.startswith(("foldenv.sim", "foldenv.core.bullet")), \
            f"{module}:{line} imports {target}"
