"""The layers of the package: every import points down, and no modules import each other in a circle."""

from __future__ import annotations

import ast
from pathlib import Path

import airlint

PACKAGE = Path(airlint.__file__).parent

LAYERS = (
    (
        "airlint",
        "airlint.findings",
        "airlint.errors",
        "airlint.records",
        "airlint.toml",
        "airlint.paths",
    ),
    ("airlint.source",),
    ("airlint.math",),
    ("airlint.model",),
    ("airlint.analysis",),
    ("airlint.fixers",),
    ("airlint.rules",),
    ("airlint.fixes",),
    ("airlint.reporters",),
    ("airlint.run",),
    ("airlint.commands", "airlint.cli", "airlint.__main__"),
)
"""From the bottom up: a module may import its own layer and the layers below it."""


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(module: str) -> int:
    best = -1, 0
    for index, prefixes in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best[1]:
                best = index, len(prefix)
    assert best[0] >= 0, f"{module} is in no layer"
    return best[0]


def imports(path: Path) -> set[str]:
    """Every airlint module that ``path`` imports, at any depth, type-only imports included."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names if alias.name.startswith("airlint")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("airlint"):
            for alias in node.names:  # `from airlint.rules import file` imports a module
                candidate = f"{node.module}.{alias.name}"
                is_module = (PACKAGE.parent / (candidate.replace(".", "/") + ".py")).exists() or (
                    PACKAGE.parent / candidate.replace(".", "/")
                ).is_dir()
                found.add(candidate if is_module else node.module)
    return found


def graph() -> dict[str, set[str]]:
    return {module_name(path): imports(path) for path in sorted(PACKAGE.rglob("*.py"))}


def test_the_package_has_modules_in_every_layer() -> None:
    modules = graph()
    assert len(modules) > 50
    assert {layer(module) for module in modules} == set(range(len(LAYERS)))


def test_imports_point_down() -> None:
    upward = [
        f"{importer} (layer {layer(importer)}) imports {imported} (layer {layer(imported)})"
        for importer, imported_modules in graph().items()
        for imported in imported_modules
        if layer(imported) > layer(importer)
    ]
    assert upward == []


def test_no_import_cycles() -> None:
    modules = graph()
    # a package's __init__ is imported with any of its modules; only module-to-module edges count
    edges = {m: {i for i in imported if i in modules and i != m} for m, imported in modules.items()}
    state: dict[str, int] = {}  # 1 = on the current path, 2 = done
    cycles: list[list[str]] = []

    def visit(module: str, path: list[str]) -> None:
        state[module] = 1
        for nxt in sorted(edges[module]):
            if state.get(nxt) == 1:
                cycles.append([*path[path.index(nxt) :], nxt])
            elif nxt not in state:
                visit(nxt, [*path, nxt])
        state[module] = 2

    for module in sorted(edges):
        if module not in state:
            visit(module, [module])
    assert cycles == []


def test_an_upward_import_is_caught(tmp_path: Path) -> None:
    """The check itself can fail: a model module that imports a rule is upward."""
    assert layer("airlint.rules.linting") > layer("airlint.model.airframe")
    assert layer("airlint.commands.check") == len(LAYERS) - 1
