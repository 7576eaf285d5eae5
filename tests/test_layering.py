"""The layering of tamp/, primitives/ and robots/, from their import statements (ast, nothing imported).

- no cycle between packages: a package is a top-level subpackage of tamp (``tamp.symbolic``,
  ``tamp.request_mdp``, ``tamp.sdk``, ...), the modules directly in ``tamp/`` (package ``tamp``),
  ``primitives`` and ``robots``;
- ``robots`` and ``primitives`` import nothing of ``tamp``; ``safeio`` (the safe file readers) nothing of ours;
- ``primitives`` imports neither ``robots`` nor pybullet / scikit-learn.

Every import counts: module level, inside functions, under ``if TYPE_CHECKING:``.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TOP = ("tamp", "primitives", "robots", "safeio")


def _modules() -> dict[str, Path]:
    out = {}
    for top in TOP:
        for f in sorted((ROOT / top).rglob("*.py")):
            parts = list(f.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = f
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> list[tuple[str, int]]:
    """(imported module, line) for every import in the file, relative imports resolved."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for a in node.names:  # `from pkg import module` imports the module
                sub = f"{target}.{a.name}"
                out.append((sub if sub in MODULES else target, node.lineno))
    return list(dict.fromkeys(out))  # `from .sdk import A, B` is one import of tamp.sdk


# modules directly in tamp/ that everything may use and that import nothing else of tamp
BASE = {"tamp.errors", "tamp.yamlsource"}


def _package(module: str) -> str | None:
    """The layering unit of a module of ours (None for third-party modules)."""
    parts = module.split(".")
    if parts[0] not in TOP:
        return None
    if parts[0] != "tamp":
        return parts[0]
    if len(parts) >= 2 and (ROOT / "tamp" / parts[1]).is_dir():
        return f"tamp.{parts[1]}"
    if ".".join(parts[:2]) in BASE:
        return "tamp.base"
    return "tamp"


def _edges() -> dict[tuple[str, str], list[str]]:
    """(from package, to package) -> examples "module:line -> module"."""
    edges: dict[tuple[str, str], list[str]] = {}
    for name, path in MODULES.items():
        src = _package(name)
        for target, line in _imports(name, path):
            dst = _package(target)
            if dst is not None and dst != src:
                edges.setdefault((src, dst), []).append(f"{name}:{line} -> {target}")
    return edges


def _cycles(edges) -> list[list[str]]:
    """One cycle per strongly connected component with more than one package (Tarjan)."""
    graph: dict[str, set[str]] = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index, low, stack, on, comps = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return [_cycle_in(graph, set(c)) for c in comps]


def _cycle_in(graph, comp: set[str]) -> list[str]:
    """A shortest cycle through the first package of the component (breadth-first)."""
    start = min(comp)
    paths = {start: [start]}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & comp):
                if w == start:
                    return paths[v] + [start]
                if w not in paths:
                    paths[w] = paths[v] + [w]
                    nxt.append(w)
        frontier = nxt
    return sorted(comp)


def _explain(cycle: list[str], edges) -> str:
    lines = [" -> ".join(cycle)]
    for a, b in zip(cycle, cycle[1:]):
        ex = edges[(a, b)]
        lines.append(f"  {a} -> {b}: {'; '.join(ex[:3])}{f' (+{len(ex) - 3} more)' if len(ex) > 3 else ''}")
    return "\n".join(lines)


def test_the_import_graph_covers_the_three_trees():
    assert {"tamp.sdk", "tamp.symbolic", "tamp.request_mdp", "tamp.goal_selection", "primitives", "robots"} <= {
        _package(m) for m in MODULES}
    # relative imports resolve: `from . import artifacts` in tamp/learning.py is tamp.artifacts
    assert "tamp.artifacts" in {t for t, _ in _imports("tamp.learning", MODULES["tamp.learning"])}


def test_no_import_cycle_between_packages():
    edges = _edges()
    cycles = _cycles(edges)
    assert not cycles, "import cycles between packages:\n" + "\n".join(_explain(c, edges) for c in cycles)


def test_robots_and_primitives_import_nothing_of_tamp():
    bad = [ex for (a, b), exs in _edges().items() if a in ("robots", "primitives") and b.split(".")[0] == "tamp"
           for ex in exs]
    assert not bad, "robots/ and primitives/ must not import tamp:\n" + "\n".join(bad)


def test_safeio_imports_nothing_of_ours():
    bad = [ex for (a, b), exs in _edges().items() if a == "safeio" for ex in exs]
    assert not bad, "safeio/ is the bottom layer (the safe readers every package uses):\n" + "\n".join(bad)


def test_primitives_import_neither_robots_nor_pybullet_nor_sklearn():
    bad = []
    for name, path in MODULES.items():
        if _package(name) == "primitives":
            bad += [f"{name}:{line} -> {t}" for t, line in _imports(name, path)
                    if t.split(".")[0] in ("robots", "pybullet", "pybullet_data", "sklearn")]
    assert not bad, "primitives/ is learning only (numpy/scipy/matplotlib):\n" + "\n".join(bad)
