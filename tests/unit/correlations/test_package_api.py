"""The package as a library: explicit exports, __all__ everywhere, imports only numpy.

The public API is checked in a subprocess started from the repository root, so
that ``import correlations`` runs ``correlations/__init__.py`` even if the
editable install in the virtualenv is stale (see the report in the package
notes: an editable install made before the __init__.py files existed maps
``correlations`` to a namespace package).
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[3] / "correlations"
ROOT = PACKAGE.parent
MODULES = sorted(PACKAGE.rglob("*.py"))  # the subpackages (properties/, internal/) too
IDS = [p.relative_to(PACKAGE).as_posix() for p in MODULES]
ALLOWED_IMPORTS = {
    "__future__", "collections", "dataclasses", "math", "typing", "warnings", "numpy",
}


def test_package_directory_found():
    assert (PACKAGE / "__init__.py").is_file()
    assert len(MODULES) >= 10


@pytest.mark.parametrize("path", MODULES, ids=IDS)
def test_module_imports_only_numpy_and_the_standard_library(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                assert alias.name.split(".")[0] in ALLOWED_IMPORTS, (path.name, alias.name)
        elif isinstance(node, ast.ImportFrom):
            assert not any(a.name == "*" for a in node.names), f"star import in {path.name}"
            if node.level == 0:
                assert node.module.split(".")[0] in ALLOWED_IMPORTS, (path.name, node.module)


@pytest.mark.parametrize("path", MODULES, ids=IDS)
def test_module_has_all_listing_defined_names(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    all_nodes = [
        n for n in tree.body
        if isinstance(n, (ast.Assign, ast.AnnAssign))
        and any(getattr(t, "id", None) == "__all__" for t in (n.targets if isinstance(n, ast.Assign) else [n.target]))
    ]
    assert all_nodes, f"{path.name} has no __all__"
    exported = ast.literal_eval(all_nodes[0].value)
    defined = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            defined.add(node.name)
        elif isinstance(node, ast.Assign):
            defined.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            defined.add(node.target.id)
        elif isinstance(node, ast.ImportFrom):
            defined.update(a.asname or a.name for a in node.names)
    missing = set(exported) - defined
    assert not missing, (path.name, missing)
    assert len(exported) == len(set(exported))


def test_package_source_reads_no_shared_files():
    for path in MODULES:
        text = path.read_text(encoding="utf-8")
        assert "/work/shared" not in text and "open(" not in text, path.name


_PROBE = r"""
import json, sys
import numpy as np
import correlations as c
from correlations import registry, disc, enclosure, external, free, generic, internal, properties, radiation
out = {
    "file": c.__file__,
    "all": list(c.__all__),
    "missing": [n for n in c.__all__ if not hasattr(c, n)],
    "registry_not_exported": [n for n in c.REGISTRY if n not in c.__all__],
    "registry_same_objects": all(getattr(c, n) is e.func for n, e in c.REGISTRY.items()),
    "validity_union": c.VALIDITY == {**generic.VALIDITY, **internal.VALIDITY, **disc.VALIDITY,
                                     **external.VALIDITY, **free.VALIDITY, **enclosure.VALIDITY,
                                     **radiation.VALIDITY, **properties.VALIDITY},
    "foreign": sorted(m for m in ("fvthermal", "geometry", "clamping", "ht", "fluids", "scipy")
                      if m in sys.modules),
}
print(json.dumps(out))
"""


def test_public_api_in_a_fresh_interpreter():
    proc = subprocess.run(
        [sys.executable, "-c", _PROBE], cwd=ROOT, capture_output=True, text=True, timeout=60, check=True
    )
    out = json.loads(proc.stdout)
    assert out["file"] == str(PACKAGE / "__init__.py")
    assert out["missing"] == []
    assert out["registry_not_exported"] == []
    assert out["registry_same_objects"] is True
    assert out["validity_union"] is True
    # a plain library: numpy only, never the other packages of the project nor ht
    assert out["foreign"] == []
    assert "CorrelationRangeWarning" in out["all"] and "REFERENCE_OIL" in out["all"]
