"""Which heavy third-party packages each linveh module loads at import (one fresh process per module).

Usage: ``python3 tools/import_footprint.py [--json OUT] [modules...]`` (default: every module of
linveh, found by walking the package). Prints, per module, the heavy packages that ``import <module>``
loads (control, scipy.signal, scipy.stats, scipy.optimize, scipy.linalg, matplotlib, sympy, pandas,
dask, distributed, pyarrow, numba, asammdf, h5py, pint) and the number of linveh modules it loads.
Used to check that moving imports to the top of modules keeps ``import linveh``, ``linveh.terrain``
and the CLI's start-up no heavier (ARCHITECTURE.md, "Layers").
"""
from __future__ import annotations

import argparse
import json
import pkgutil
import subprocess
import sys

HEAVY = ("control", "scipy", "scipy.signal", "scipy.stats", "scipy.optimize", "scipy.linalg", "scipy.special",
         "scipy.integrate", "scipy.interpolate", "matplotlib", "sympy", "pandas", "dask", "distributed",
         "pyarrow", "numba", "asammdf", "h5py", "pint", "symbolic")

_PROBE = ("import importlib, json, sys; importlib.import_module(sys.argv[1]); "
          "print(json.dumps([sorted(m for m in {heavy!r} if m in sys.modules), "
          "len([m for m in sys.modules if m == 'linveh' or m.startswith('linveh.')])]))")


def modules():
    import linveh
    out = ["linveh"]
    for info in pkgutil.walk_packages(linveh.__path__, "linveh."):
        if "._digitize" in info.name or info.name.endswith("__main__"):
            continue
        out.append(info.name)
    return sorted(out)


def footprint(module):
    r = subprocess.run([sys.executable, "-c", _PROBE.format(heavy=HEAVY), module], capture_output=True, text=True)
    if r.returncode:
        return {"error": r.stderr.strip().splitlines()[-1]}
    heavy, n = json.loads(r.stdout)
    return {"heavy": heavy, "linveh_modules": n}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("modules", nargs="*")
    ap.add_argument("--json", help="write the table as JSON to this file")
    args = ap.parse_args(argv)
    table = {m: footprint(m) for m in (args.modules or modules())}
    for m, f in table.items():
        print(f"{m:45s} {f.get('linveh_modules', '-'):>4}  {' '.join(f.get('heavy', [])) or f.get('error', '')}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(table, fh, indent=1, sort_keys=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
