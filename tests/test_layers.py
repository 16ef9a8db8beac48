"""The import layers of ARCHITECTURE.md ("Layers") hold: every import points down, no package has an
import cycle, every module sits in one layer.

The contracts are pyproject.toml's ``[tool.importlinter]`` (import-linter, on grimp's import graph,
which counts function-local imports too); this test runs them, as ``lint-imports`` does.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

grimp = pytest.importorskip("grimp")
pytest.importorskip("importlinter")

if sys.version_info >= (3, 11):
    import tomllib
else:                                   # pragma: no cover - Python 3.10
    tomllib = pytest.importorskip("tomli")

#: Package ``__init__`` modules that re-export from several layers; they stay outside the layers but
#: are checked through every chain that passes them (a lower module importing ``linveh.vehicles``
#: reaches the registry's layer and breaks the contract).
FACADES = {"linveh", "linveh.vehicles"}


def _config():
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["importlinter"]


def _layer_modules(cfg):
    """layer index -> module names of the ``layers`` contract (top first)."""
    (layers,) = [c["layers"] for c in cfg["contracts"] if c["type"] == "layers"]
    out = []
    for layer in layers:
        sep = "|" if "|" in layer else ":"
        out.append([m.strip() for m in layer.split(sep)])
    return out


@pytest.fixture(scope="module")
def graph():
    return grimp.build_graph(*_config()["root_packages"], cache_dir=None)


def _lint(root):
    """Run import-linter on the tree ``root`` (its pyproject.toml) in a fresh process: (exit code, output)."""
    code = ("import sys; from importlinter.cli import lint_imports; "
            "sys.exit(lint_imports(config_filename='pyproject.toml', no_cache=True, no_logo=True))")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(root)] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    r = subprocess.run([sys.executable, "-c", code], cwd=root, env=env, capture_output=True, text=True, timeout=300)
    return r.returncode, r.stdout + r.stderr


def test_contracts_kept():
    """import-linter's contracts (``layers``: every import points down; ``acyclic_siblings``: no cycle
    between the modules and subpackages of any package) are kept."""
    rc, out = _lint(ROOT)
    assert rc == 0 and "BROKEN" not in out, out


def test_every_module_in_one_layer(graph):
    """Each module of linveh and symbolic is in exactly one layer (or is a listed facade)."""
    layers = _layer_modules(_config())
    homes = {}
    for module in graph.modules:
        if module in FACADES:
            continue
        hits = [i for i, names in enumerate(layers) for n in names
                if module == n or module.startswith(n + ".")]
        homes[module] = hits
    missing = sorted(m for m, h in homes.items() if not h)
    twice = sorted(m for m, h in homes.items() if len(h) > 1)
    assert not missing, f"modules in no layer of pyproject.toml [tool.importlinter]: {missing}"
    assert not twice, f"modules in two layers: {twice}"


def test_no_module_cycle(graph):
    """No cycle between any two modules (finer than the package-level acyclic_siblings contract)."""
    index, low, stack, on, cycles = {}, {}, [], set(), []
    counter = [0]
    sys.setrecursionlimit(max(10000, sys.getrecursionlimit()))

    def visit(v):                       # Tarjan's strongly connected components
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.find_modules_directly_imported_by(v):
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
                cycles.append(sorted(comp))

    for m in sorted(graph.modules):
        if m not in index:
            visit(m)
    assert not cycles, f"import cycles: {cycles}"


def test_function_local_imports_are_seen(graph):
    """grimp counts an import inside a function (the contract holds for lazy imports too)."""
    # linveh.cli imports each sub-command's module inside its _cmd_<name> function
    cli_imports = graph.find_modules_directly_imported_by("linveh.cli")
    details = [d for m in cli_imports for d in graph.get_import_details(importer="linveh.cli", imported=m)]
    src = (ROOT / "linveh" / "cli.py").read_text(encoding="utf-8").splitlines()
    indented = [d for d in details if src[d["line_number"] - 1].startswith((" ", "\t"))]
    assert indented, "no function-local import of linveh.cli found in grimp's graph"


def test_every_function_local_import_has_a_reason():
    """Imports are at the top of modules unless tools/count_imports.py's REASONS (ARCHITECTURE.md,
    "Function-local imports") or a comment on the import line says why one stays in its function:
    start-up cost, an optional or heavy package."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("count_imports", ROOT / "tools" / "count_imports.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    missing = [f"{path.relative_to(ROOT)}:{line}: {func}: {src}"
               for path in tool.python_files([ROOT / "linveh", ROOT / "symbolic"])
               for kind, line, func, src, why in tool.imports(path) if kind == "local" and why is None]
    assert not missing, ("function-local imports without a reason (move them to the top of the module, or add "
                         "the reason to REASONS in tools/count_imports.py or as a comment on the import line):\n" + "\n".join(missing))
