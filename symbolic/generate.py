"""Write ``linveh/_generated.py`` from the sympy derivations of the shipped vehicle descriptions.

Usage (from the repository root)::

    python -m symbolic.generate          # (re)write linveh/_generated.py
    python -m symbolic.generate --check  # exit 1 if the committed file differs

The generated module holds one plain-numpy function per vehicle,
``<vehicle>(p) -> dict`` (``p`` maps parameter names to floats in linveh
units), returning ``M, K, C, S, T, Bk, Bc, Fg`` (numpy arrays), the element
constants ``k_susp, c_susp, k_tire, c_tire, tire_x_in, tire_y_in`` and the
acceleration outputs ``{name: (row, unit, scale)}``, plus the names
``dofs, dof_units, susp, tires``. :func:`function_source` turns any derived
:class:`symbolic.elements.Derived` into such a function (used by
``examples/add_degree_of_freedom.py`` and by :mod:`linveh.vehicles.derive` for a user's
description, cached at run time).

The truck and the trailer are derived from their shipped descriptions
(``linveh/vehicles/data/truck.toml``, ``trailer.toml``) through
:func:`symbolic.description.build_system`; the coupled truck + trailer
(``symbolic/coupled.py``) from the truck's.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import sympy as sp

from linveh.vehicles.shipped import shipped_description

from .description import derive

OUT = Path(__file__).resolve().parent.parent / "linveh" / "_generated.py"

HEADER = '''"""GENERATED FILE - do not edit by hand.

Written by ``python -m symbolic.generate`` from the sympy derivations in
``symbolic/`` (truck.py, trailer.py, coupled.py, elements.py). Regenerate with
``python -m symbolic.generate`` from the repository root; ``--check`` verifies
that this file is up to date (``tests/test_symbolic.py`` runs it).

Each function takes ``p``, a mapping of parameter names to floats (linveh units:
in, lb, s, rad), and returns the model matrices as numpy arrays. No sympy here.
"""

import numpy as np

'''


def _e(expr):
    return sp.sstr(sp.sympify(expr), full_prec=False)


def _mat(m):
    if m.rows == 0:
        return f"np.zeros((0, {m.cols}))"
    rows = ["[" + ", ".join(_e(m[i, j]) for j in range(m.cols)) + "]" for i in range(m.rows)]
    return "np.array([\n        " + ",\n        ".join(rows) + "], dtype=float)"


def _vec(v):
    return "np.array([" + ", ".join(_e(x) for x in v) + "], dtype=float)"


def function_source(d, func_name=None) -> str:
    """Python source of a numpy function returning the matrices of ``d`` (a ``Derived``)."""
    func_name = func_name or d.name
    if not func_name.isidentifier():
        raise ValueError(f"function_source(): func_name must be an identifier, got {func_name!r}")
    params = d.parameter_symbols()
    lines = [f"def {func_name}(p):",
             f'    """Matrices of the {d.name!r} model (generated; parameters: {", ".join(params)})."""']
    for name in params:
        lines.append(f'    {name} = float(p["{name}"])')
    lines.append("    out = {}")
    lines.append(f"    out['dofs'] = {d.dofs!r}")
    lines.append(f"    out['dof_units'] = {d.dof_units!r}")
    lines.append(f"    out['susp'] = {d.susp!r}")
    lines.append(f"    out['tires'] = {d.tires!r}")
    lines.append(f"    out['parameters'] = {params!r}")
    for key in ("M", "K", "C", "S", "T", "Bk", "Bc"):
        lines.append(f"    out['{key}'] = {_mat(getattr(d, key))}")
    lines.append(f"    out['Fg'] = {_vec(list(d.Fg))}")
    lines.append(f"    out['k_susp'] = {_vec(d.k_susp)}")
    lines.append(f"    out['c_susp'] = {_vec(d.c_susp)}")
    lines.append(f"    out['k_tire'] = {_vec(d.k_tire)}")
    lines.append(f"    out['c_tire'] = {_vec(d.c_tire)}")
    lines.append(f"    out['tire_x_in'] = {_vec(d.tire_x)}")
    lines.append(f"    out['tire_y_in'] = {_vec(d.tire_y)}")
    lines.append("    out['outputs'] = {")
    for name, (row, unit, scale) in d.outputs.items():
        lines.append(f"        {name!r}: ({_vec(list(row))}, {unit!r}, {_e(scale)}),")
    lines.append("    }")
    lines.append("    return out")
    return "\n".join(lines) + "\n"


def compile_function(d, func_name=None):
    """Compile :func:`function_source` of ``d`` and return the function (for user-built systems)."""
    src = function_source(d, func_name)
    ns = {"np": np}
    exec(compile(src, f"<generated {d.name}>", "exec"), ns)
    return ns[func_name or d.name]


#: Shipped descriptions compiled into ``linveh/_generated.py`` (the others are derived at run time).
SHIPPED = ("truck", "trailer")


def module_source() -> str:
    """Full text of ``linveh/_generated.py``."""
    from . import coupled         # builds the seed's truck (and trailer) systems at import: only needed here
    parts = [HEADER]
    for d in [derive(shipped_description(name)) for name in SHIPPED] + [coupled.derive()]:
        parts.append(function_source(d))
        parts.append("\n")
    parts.append('VEHICLES = {"truck": truck, "trailer": trailer, "truck_trailer": truck_trailer}\n')
    return "\n".join(parts).rstrip() + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m symbolic.generate", description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only compare with the existing file")
    ap.add_argument("--out", type=Path, default=OUT, help="output path (default linveh/_generated.py)")
    args = ap.parse_args(argv)
    src = module_source()
    if args.check:
        old = args.out.read_text() if args.out.exists() else ""
        if old != src:
            print(f"{args.out} is out of date: run python -m symbolic.generate", file=sys.stderr)
            return 1
        print(f"{args.out} is up to date", file=sys.stderr)
        return 0
    args.out.write_text(src)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
