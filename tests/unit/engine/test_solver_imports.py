"""The solver modules import one another without a circle (issue 19: esdirk <-> solvers, periodic <-> ripple were).

Every import, at module level or inside a function, of one fvthermal engine module by another is an edge; the graph
of the solver modules has no cycle, and the stepper takes its coefficients from a source object, not private hooks.
"""

import ast
import inspect
import pathlib

import fvthermal
from fvthermal.solvers import solve_implicit

PKG = pathlib.Path(fvthermal.__file__).parent
SOLVER_MODULES = {"solvers", "esdirk", "periodic", "ripple", "windowed", "linalg", "explicit", "explicit_kernel", "stepping",
                  "averaged", "coefficients", "solution", "stability", "coefficient_sources", "compiled"}


def _edges():
    edges = {}
    for name in SOLVER_MODULES:
        tree = ast.parse((PKG / f"{name}.py").read_text(encoding="utf-8"))
        out = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module:
                out.add(node.module.split(".")[0])
            elif isinstance(node, ast.ImportFrom) and node.level == 1 and node.module is None:
                out.update(a.name for a in node.names)
        edges[name] = out & SOLVER_MODULES
    return edges


def test_no_import_circle_among_the_solver_modules():
    edges = _edges()
    state = {}

    def visit(n, path):
        state[n] = 1
        for m in sorted(edges.get(n, ())):
            assert state.get(m) != 1, "import circle: " + " -> ".join(path + [m])
            if m not in state:
                visit(m, path + [m])
        state[n] = 2

    for n in sorted(edges):
        if n not in state:
            visit(n, [n])


def test_the_stepper_has_no_private_hooks():
    params = inspect.signature(solve_implicit).parameters
    assert "source" in params
    assert not {"_coef_fn", "_masses", "_coef_interval", "_transfer", "_M_start"} & set(params)
