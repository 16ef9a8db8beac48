"""Start-up: a C-based frequency-domain prediction imports only what it uses (python -X importtime)."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Modules a prediction from a roughness C does not use (each costs 0.1-1.2 s to import).
NOT_FOR_A_PREDICTION = ("scipy.signal", "scipy.stats", "numba", "pint", "sympy", "matplotlib", "dask", "pandas")


def _imported(args):
    """Names of the modules ``python -X importtime <args>`` imports (a fresh interpreter)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True, text=True, env=env,
                       cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    names = set(re.findall(r"^import time:\s+\d+ \|\s+\d+ \|\s*(\S+)\s*$", r.stderr, flags=re.M))
    assert "linveh" in names           # the parse found the import list
    return names, r.stdout


def test_import_linveh_imports_no_heavy_module():
    names, _ = _imported(["-c", "import linveh"])
    assert not names & {*NOT_FOR_A_PREDICTION, "scipy", "control", "linveh.nonlinear"}


@pytest.mark.parametrize("vehicle", ["trailer", "truck"])
def test_prediction_from_C_imports_only_what_it_uses(vehicle):
    names, out = _imported(["-c", f"import linveh; print(linveh.predict_rms(0.000014, 6, vehicle={vehicle!r}))"])
    assert "bounce" in out
    assert not names & set(NOT_FOR_A_PREDICTION), sorted(names & set(NOT_FOR_A_PREDICTION))
    assert "linveh.nonlinear" not in names and "linveh.terrain.iri" not in names


def test_cli_predict_imports_only_what_it_uses():
    names, out = _imported(["-m", "linveh", "predict", "--vehicle", "truck", "--C", "0.000014", "--speed", "6"])
    assert "RMS" in out
    unused = set(NOT_FOR_A_PREDICTION) | {"linveh.report", "linveh.nonlinear", "linveh.terrain.iri", "linveh.io.runs"}
    assert not names & unused, sorted(names & unused)
