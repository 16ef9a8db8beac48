"""The seed's truck and trailer as vehicle descriptions reproduce the numbers of linveh before them.

``tests/data/seed_vehicles_c7c6d1b.json`` holds numbers computed by linveh at commit c7c6d1b, the
last version whose truck and trailer were hand-written Python (``linveh.models._truck_params``,
``symbolic/truck.py``), before they became ``linveh/vehicles/data/truck.toml`` and ``trailer.toml``
(issue 14). The same function (:func:`numbers`) computes them now: modal tables, static tire loads,
``predict_rms`` over roughness, speed and coherence (the Table D-5 method), nonlinear simulations on
rigid ground and on the seed soil, shake tests (frequency response and simulation with friction), and
the seed's Table C-1 diagnosis. No comparison is bit for bit (another CPU or BLAS kernel moves the last
digits: measured on one machine with OpenBLAS's SkylakeX, Haswell and Sandybridge kernels, at most 3e-14
relative for the direct linear algebra and 2e-10 for the event-driven simulations); each group has the
tolerance of the method that computes it (:data:`RTOL`):

* direct linear algebra (modal tables, static loads, ``predict_rms``, the frequency-response shake test):
  1e-12 relative;
* the piecewise-affine simulations (``simulate`` on rigid ground and soil, the simulated shake test with
  friction): 1e-6 relative, the simulator's stated accuracy (``linveh.nonlinear.core``: event times rounded
  to dt/256, RMS and peaks within 1e-4 % of a tight reference);
* the diagnosis (an iterative fit): 1e-9 relative, as before (its warm starts are per diagnosis since c7c6d1b,
  which moves the last digits of a parameter pinned at a bound). What is not a float (mode names, the
  selected effects, the verdict) must be equal.

Regenerate only from a version whose numbers are trusted:
``python tests/test_seed_vehicles_regression.py > tests/data/seed_vehicles_<commit>.json``.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

GOLDEN = Path(__file__).with_name("data") / "seed_vehicles_c7c6d1b.json"


def numbers(diagnosis=False):
    """The numbers compared (the same code produced the golden file)."""
    import linveh
    from linveh.models import modal_table, structure
    from linveh.shake.simulate import shake_test
    out = {}
    for veh in ("trailer", "truck"):
        out[f"modes_{veh}"] = [[r.mode, r.undamped_hz, r.damped_hz, r.damping_ratio, r.uncoupled_hz]
                               for r in modal_table(veh).rows]
        out[f"static_{veh}"] = [float(x) for x in structure(veh).static_tire_load_lb]
        rows = []
        for C in (1.4e-5, 2.32e-4):
            for v in (3.0, 6.0, 10.0):
                for coh in ((0.0, 0.5) if veh == "truck" else (0.0,)):
                    r = linveh.predict_rms(C, v, vehicle=veh, coherence=coh)
                    rows.append([C, v, coh, {k: float(x) for k, x in r.items()}])
        out[f"predict_{veh}"] = rows
        for soil in (None, "seed"):
            sim = linveh.simulate(veh, 3.0, 2.32e-4, soil=soil, duration_s=8.0, discard_s=1.0, seed=3)
            y = np.atleast_2d(sim.outputs)
            out[f"sim_{veh}_{soil}"] = {lab: [float(np.sqrt(np.mean(y[i] ** 2))), float(np.max(np.abs(y[i])))]
                                        for i, lab in enumerate(sim.output_labels)}
        inp = "tire" if veh == "trailer" else "rf"
        for meth in ("frequency", "simulate"):
            res = shake_test(veh, [1.0, 2.0, 5.0, 10.0], ["0.1in"] if veh == "trailer" else ["0.1g"], input=inp,
                             method=meth, **({"susp_friction_lb": 20.0} if meth == "simulate" else {}))
            out[f"shake_{veh}_{meth}"] = [float(x) for x in np.ravel(res.gain)]
    if diagnosis:
        from linveh.io import seed_measurements
        from linveh.workbench.diagnosis import diagnose
        for veh in ("trailer", "truck"):
            d = diagnose(seed_measurements(veh), progress=False)
            out[f"tableC1_{veh}"] = {"selected": list(d.selected), "verdict": d.verdict,
                                     "final_params": {k: float(v) for k, v in d.final_params().items()},
                                     "baseline_error": float(d.baseline_error), "final_error": float(d.final_error)}
    return out


@pytest.fixture(scope="module")
def golden():
    return json.loads(GOLDEN.read_text())


#: Relative tolerance of each group of numbers (key prefix), by the method that computes it (module docstring).
RTOL = {"modes_": 1e-12, "static_": 1e-12, "predict_": 1e-12, "shake_truck_frequency": 1e-12,
        "shake_trailer_frequency": 1e-12, "sim_": 1e-6, "shake_truck_simulate": 1e-6,
        "shake_trailer_simulate": 1e-6, "tableC1_": 1e-9}


def _rtol(key):
    return next(v for k, v in RTOL.items() if key.startswith(k))


def _close(a, b, rel):
    """``a`` and ``b`` (nested lists/dicts of numbers and strings) equal, floats within ``rel`` (relative)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_close(a[k], b[k], rel) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(_close(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, float) and not isinstance(b, bool) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=rel, abs_tol=1e-12)
    return a == b


def test_seed_vehicles_numbers_unchanged_within_method_tolerance(golden):
    now = json.loads(json.dumps(numbers()))            # tuples as lists, like the file
    keys = sorted(k for k in golden if not k.startswith("tableC1_"))
    assert set(keys) == set(now), "the compared numbers changed: regenerate the golden file"
    for key in keys:
        assert _close(now[key], golden[key], _rtol(key)), \
            f"{key} (rtol {_rtol(key)}): {now[key]} != {golden[key]} (c7c6d1b)"


def test_tolerance_comparison_catches_a_real_change(golden):
    """The comparison is not vacuous: a change of 10 rtol in one number, or a renamed mode, fails it."""
    key = "modes_trailer"
    moved = json.loads(json.dumps(golden[key]))
    moved[0][2] *= 1 + 10 * _rtol(key)
    assert _close(golden[key], golden[key], _rtol(key)) and not _close(moved, golden[key], _rtol(key))
    renamed = json.loads(json.dumps(golden[key]))
    renamed[0][0] = "bounce"
    assert not _close(renamed, golden[key], _rtol(key))


@pytest.mark.slow
def test_seed_table_c1_diagnosis_unchanged(golden):
    now = numbers(diagnosis=True)
    for veh in ("trailer", "truck"):
        key = f"tableC1_{veh}"
        assert _close(now[key], golden[key], _rtol(key)), f"{key}: now {now[key]}\nc7c6d1b {golden[key]}"


if __name__ == "__main__":
    json.dump(numbers(diagnosis=True), sys.stdout, indent=1, sort_keys=True)
