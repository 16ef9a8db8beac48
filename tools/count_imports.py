"""Count linveh's import statements at module top and inside functions (an AST walk, no import).

Usage: ``python3 tools/count_imports.py [--list] [paths...]`` (default: ``linveh`` and
``symbolic``). An import is *top* when it is not inside a ``def`` (module body, ``if``/``try``
blocks at module level and class bodies count as top); *local* when some enclosing node is a
function. ``if TYPE_CHECKING:`` blocks are counted apart (they never run). ``--list`` prints each
local import as ``path:line: function: statement -- reason`` with the reason it stays local
(:data:`REASONS`, ARCHITECTURE.md "Function-local imports", else the import line's own comment); the
exit status is 1 when one has no reason (``tests/test_layers.py`` checks that).
"""
from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


#: Why a function-local import stays local: (kind, value, reason), the first match wins. ``file``: the
#: importing file; ``target``: the imported module (``from a import b`` -> ``a.b``), matched by prefix.
REASONS = (
    ("file", "linveh/cli.py", "start-up: each sub-command imports its modules when it runs (`linveh predict` "
                              "<= 0.5 s, issue 21)"),
    ("file", "linveh/__init__.py", "the lazy attribute loader of `import linveh` (module __getattr__)"),
    ("target", "control", "python-control loads scipy.signal and matplotlib (the heaviest import); only a "
                          "StateSpace needs it"),
    ("target", "matplotlib", "matplotlib: imported when a figure is drawn"),
    ("target", "scipy", "scipy submodule: imported by the function that uses it (its module starts without it)"),
    ("target", "pandas", "optional pandas (to_frame, tables of studies)"),
    ("target", "pyarrow", "optional pyarrow (Parquet results)"),
    ("target", "dask", "optional dist extra (Dask)"),
    ("target", "distributed", "optional dist extra (Dask clusters)"),
    ("target", "threadpoolctl", "optional dist extra (BLAS threads of study workers)"),
    ("target", "sympy", "sympy (~0.8 s to import): only a run-time derivation needs it"),
    # optional or heavy packages of modules added beside this one (issues of the same session)
    ("target", "asammdf", "optional asammdf (DAQ recordings, linveh/io/recording.py)"),
    ("target", "h5py", "optional h5py (DAQ recordings, linveh/io/recording.py)"),
    ("target", "numba", "numba: start-up (the JIT compiler is imported on the first kernel call)"),
    ("target", "pint", "pint: start-up (imported where units are parsed)"),
    ("target", "symbolic.coupled", "builds the seed's truck and trailer systems at import; only module_source "
                                   "needs them"),
    ("target", "symbolic", "sympy (~0.8 s to import): only a run-time derivation needs it"),
    ("target", "tomllib", "Python >= 3.11 only (requires-python 3.10: JSON descriptions need no tomllib)"),
    ("target", "importlib.metadata", "~40 ms to import; only the derivation key needs it"),
    ("target", "linveh.terrain", "start-up: importing linveh.terrain loads scipy (terrain/iri.py, spikes.py); "
                                 "the importing module does not"),
    ("target", "linveh.nonlinear", "start-up: importing linveh.nonlinear loads scipy; the importing module does not"),
    ("target", "linveh.workbench", "start-up: importing the workbench loads scipy and matplotlib; the importing "
                                   "module does not"),
    ("target", "linveh.effects", "start-up: importing the workbench loads scipy and matplotlib; the importing "
                                 "module does not"),
    ("target", "linveh.diagnose", "start-up: importing the workbench loads scipy and matplotlib; the importing "
                                  "module does not"),
)


def _package(path: Path) -> list:
    """The dotted package of a module file, as a list (folders with an ``__init__.py`` up from it)."""
    parts, d = [], path.resolve().parent
    while (d / "__init__.py").is_file():
        parts.insert(0, d.name)
        d = d.parent
    return parts


def targets(path: Path, node) -> list:
    """Absolute names an import statement imports (``from a import b`` -> ``a.b``)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    base = node.module or ""
    if node.level:
        pkg = _package(path)
        pkg = pkg[:len(pkg) - (node.level - 1)]
        base = ".".join(pkg + ([base] if base else []))
    return [f"{base}.{a.name}" for a in node.names]


def reason(path: Path, node):
    """Why this function-local import stays local (:data:`REASONS`), or None."""
    names = targets(path, node)
    for kind, value, why in REASONS:
        if kind == "file" and path.as_posix().endswith(value):
            return why
        if kind == "target" and any(n == value or n.startswith(value + ".") for n in names):
            return why
    return None


def imports(path: Path):
    """Yield ``(kind, lineno, function, source, reason)`` for each import statement of one file.

    ``kind`` is ``"top"``, ``"local"`` or ``"type_checking"``; ``reason`` (local imports only) why it
    stays local, None when no rule of :data:`REASONS` explains it.
    """
    text = path.read_text(encoding="utf-8")
    tree = ast.parse(text, filename=str(path))
    lines = text.splitlines()

    def walk(node, func, tc):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                kind = "type_checking" if tc else ("local" if func else "top")
                text = " ".join(x.strip() for x in lines[child.lineno - 1:child.end_lineno])
                why = None
                if kind == "local":
                    why = reason(path, child)
                    if why is None and "#" in text:            # the standard's "one comment saying why"
                        why = text.split("#", 1)[1].strip() or None
                yield kind, child.lineno, func, text, why
            elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                name = getattr(child, "name", "<lambda>")
                yield from walk(child, f"{func}.{name}" if func else name, tc)
            elif isinstance(child, ast.If) and _is_type_checking(child):
                yield from walk(child, func, True)
            else:
                yield from walk(child, func, tc)

    yield from walk(tree, None, False)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["linveh", "symbolic"])
    ap.add_argument("--list", action="store_true", help="print every function-local import")
    args = ap.parse_args(argv)
    counts = {"top": 0, "local": 0, "type_checking": 0}
    unexplained = []
    for path in python_files(args.paths):
        for kind, line, func, src, why in imports(path):
            counts[kind] += 1
            if kind == "local" and why is None:
                unexplained.append(f"{path}:{line}: {func}: {src}")
            if args.list and kind == "local":
                print(f"{path}:{line}: {func}: {src} -- {why or 'NO REASON'}")
    print(f"files {len(python_files(args.paths))}  top-level imports {counts['top']}  function-local imports "
          f"{counts['local']}  TYPE_CHECKING-only {counts['type_checking']}  without a reason {len(unexplained)}")
    return 1 if unexplained else 0


def python_files(paths) -> list:
    """The .py files under ``paths`` (folders walked), sorted."""
    return sorted(p for root in paths for p in (Path(root).rglob("*.py") if Path(root).is_dir() else [Path(root)]))


if __name__ == "__main__":
    sys.exit(main())
