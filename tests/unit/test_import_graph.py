"""The package's import graph, read statically (ast): no circle, and the engine imports no leaf library.

Every ``import`` counts, at module level or inside a function (a function-level import that closes a circle
is still a circle: the two modules cannot be understood, or tested, one without the other). The engine is
the top level of ``fvthermal/`` (``fvthermal/*.py``, not ``damper``, ``road``, ``studies``, ``calibration``,
``commands`` or ``cli``); the leaves ``geometry``, ``correlations`` and ``clamping`` are tied to it only by
the composition layer (README, "Layout"). The walker is checked on a small tree with a known circle.
"""

from __future__ import annotations

import ast
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("fvthermal", "geometry", "correlations", "clamping")
LEAVES = ("geometry", "correlations", "clamping")
COMPOSITION = ("damper", "road", "studies", "calibration", "commands", "cli")
#: Circles inside the solver modules, owned by the perf work of issue 19 (remove once they are gone).


def modules(root: Path, packages=PACKAGES) -> dict:
    """Dotted module name -> file, for every ``.py`` of the packages (a package is its ``__init__``)."""
    out = {}
    for pkg in packages:
        for f in sorted((root / pkg).rglob("*.py")):
            parts = list(f.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = f
    return out


def import_graph(root: Path, packages=PACKAGES) -> dict:
    """Module -> the package modules it imports (the most specific existing module of each import)."""
    mods = modules(root, packages)

    def known(name):
        while name and name not in mods:
            name = name.rpartition(".")[0]
        return name or None

    edges = {m: set() for m in mods}
    for m, f in mods.items():
        here = m.split(".") if f.name == "__init__.py" else m.split(".")[:-1]
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = ".".join(here[: len(here) - node.level + 1] + [node.module] if node.level else [node.module]) \
                    if node.module else ".".join(here[: len(here) - node.level + 1])
                # `from pkg import sub` imports the module pkg.sub where there is one, else names of pkg
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names]
            for t in targets:
                k = known(t)
                if k and k != m:
                    edges[m].add(k)
    return edges


def circles(edges: dict) -> list:
    """The strongly connected components of more than one module (Tarjan, iterative), each a sorted list."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]
    for start in sorted(edges):
        if start in index:
            continue
        work = [(start, iter(sorted(edges[start])))]
        index[start] = low[start] = counter[0]
        counter[0] += 1
        stack.append(start)
        on.add(start)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(edges[w]))))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def engine_modules(edges: dict) -> list:
    return [m for m in edges if m.startswith("fvthermal.") and m.count(".") == 1 and m.split(".")[1] not in COMPOSITION]


def test_the_walker_finds_a_known_circle_and_a_leaf_import(tmp_path):
    pkg = tmp_path / "fvthermal"
    (pkg / "damper").mkdir(parents=True)
    (tmp_path / "geometry").mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from .b import g\n")  # a function-level import counts
    (pkg / "b.py").write_text("from . import a\nimport geometry.mesh\n")
    (pkg / "damper" / "__init__.py").write_text("from ..a import f\nimport geometry\n")  # composition: allowed
    (tmp_path / "geometry" / "__init__.py").write_text("")
    (tmp_path / "geometry" / "mesh.py").write_text("from . import *\n")
    edges = import_graph(tmp_path, ("fvthermal", "geometry"))
    assert circles(edges) == [["fvthermal.a", "fvthermal.b"]]
    assert edges["fvthermal.b"] >= {"geometry.mesh", "fvthermal.a"}
    leaf = {m: sorted(t for t in edges[m] if t.split(".")[0] in LEAVES) for m in engine_modules(edges)}
    assert {m: v for m, v in leaf.items() if v} == {"fvthermal.b": ["geometry.mesh"]}


def test_the_engine_imports_no_leaf_library():
    edges = import_graph(ROOT)
    bad = {m: sorted(t for t in edges[m] if t.split(".")[0] in LEAVES) for m in engine_modules(edges)}
    assert {m: v for m, v in bad.items() if v} == {}


def test_no_circle_at_all():
    assert circles(import_graph(ROOT)) == []


def test_the_leaf_libraries_never_import_the_engine():
    edges = import_graph(ROOT)
    bad = {m: sorted(t for t in v if t.startswith("fvthermal")) for m, v in edges.items() if m.split(".")[0] in LEAVES}
    assert {m: v for m, v in bad.items() if v} == {}
