"""The package's shape: every module imports, no import cycle, engines import no orchestration."""

import ast
import graphlib
import importlib
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src"
PACKAGE = "tetrisdrag"


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted((SRC / PACKAGE).rglob("*.py")):
        parts = path.relative_to(SRC).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """The package's modules that ``name`` imports anywhere in its text (lazy imports too)."""
    is_package = path.name == "__init__.py"
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".")[: len(name.split(".")) - node.level + is_package]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module
            # ``from pkg import mod`` imports a module; ``from mod import f`` only mod.
            targets = [f"{stem}.{alias.name}" if f"{stem}.{alias.name}" in MODULES else stem
                       for alias in node.names]
        else:
            continue
        found |= {t for t in targets if t in MODULES and t != name}
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def test_the_graph_sees_the_imports():
    """The graph is read right: known edges are in it, lazy ones included."""
    assert "tetrisdrag.model" in GRAPH["tetrisdrag.engines.fast.sites"]
    assert "tetrisdrag.checkpoint" in GRAPH["tetrisdrag.simulation"]  # inside from_checkpoint
    assert "tetrisdrag.cli.errors" in GRAPH["tetrisdrag.cli.run"]


def test_no_import_cycle():
    try:
        tuple(graphlib.TopologicalSorter(GRAPH).static_order())
    except graphlib.CycleError as e:
        pytest.fail(f"import cycle: {' -> '.join(e.args[1])}")


def test_engines_import_no_orchestration():
    """Kernels <- wrappers <- orchestration: the engines see only the model, the RNG and
    the trace format (MODEL.md section 10), which imports no engine."""
    assert not GRAPH["tetrisdrag.trace"]
    allowed = {"tetrisdrag.model", "tetrisdrag.rng", "tetrisdrag.trace"}
    for name, deps in GRAPH.items():
        if name.startswith("tetrisdrag.engines"):
            upward = {d for d in deps if not d.startswith("tetrisdrag.engines")} - allowed
            assert not upward, f"{name} imports {sorted(upward)}"


@pytest.mark.parametrize("name", sorted(n for n in MODULES if not n.endswith("__main__")))
def test_every_module_imports(name):
    importlib.import_module(name)
