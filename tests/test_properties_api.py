"""Property tests of the public API under hostile arguments (issue 11).

Every call of ``predict_rms``, ``predict_psd``, ``models.structure`` / ``model``,
``simulate`` (short durations), ``shake_test`` and ``random_profile`` with arguments
drawn from floats (nan, inf, 0, negative, tiny, huge), bools, strings (numeric
look-alikes such as "１２" and "1_000"), None, lists and arrays must either be
accepted with finite output, or raise a ``ValueError`` / ``TypeError`` of linveh's
(:class:`linveh._validate.ArgumentError`, never numpy's ``LinAlgError``) whose message
names the argument. Any other exception (ZeroDivisionError, IndexError,
MemoryError, OverflowError, RuntimeError...) fails the test; memory-sized
requests are refused before allocating, so nothing hangs.

CI runs a fixed, derandomized budget (``derandomize=True``). More cases::

    LINVEH_API_CASES=10000 python -m pytest tests/test_properties_api.py -q -s

runs about 10,000 calls in total (spread over the tests in proportion to their CI
budget) and prints the counts of accepted calls and named errors per test.
"""

from __future__ import annotations

import math
import os
import sys
from collections import Counter

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from linveh import models, predict_psd, predict_rms, shake_test, simulate
from linveh._validate import ArgumentError
from linveh.terrain import random_profile

#: CI budget per test (examples); LINVEH_API_CASES scales the total to that many.
_BUDGET = {"predict_rms": 60, "predict_psd": 50, "structure": 50, "simulate": 25, "shake_test": 40,
           "random_profile": 60}
_TOTAL = os.environ.get("LINVEH_API_CASES")
_SCALE = int(_TOTAL) / sum(_BUDGET.values()) if _TOTAL else 1.0
COUNTS: dict[str, Counter] = {k: Counter() for k in _BUDGET}


def _settings(name):
    return settings(max_examples=max(1, int(round(_BUDGET[name] * _SCALE))), derandomize=True, deadline=None,
                    database=None, suppress_health_check=list(HealthCheck))


@pytest.fixture(scope="module", autouse=True)
def _report_counts():
    yield
    if _TOTAL:
        total = sum(sum(c.values()) for c in COUNTS.values())
        print(f"\n[api fuzz] {total} calls", file=sys.stderr)
        for k, c in COUNTS.items():
            print(f"[api fuzz] {k:<15} " + ", ".join(f"{o}: {n}" for o, n in sorted(c.items())), file=sys.stderr)


# ----------------------------------------------------------------- hostile values
_SPECIAL = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 5e-324, 1e-300, 1e-9, 1e300, 1.7976931348623157e308,
            True, False, None, "", "abc", "１２", "1_000", "10", "nan", [], [1.0, 2.0], (3.0,), {"a": 1},
            np.float64(28.22), np.int64(7), np.array([]), np.array([[1.0]]), np.array([np.nan]), 1 + 1j, b"1",
            10 ** 400, -7]


def hostile(lo=-1e6, hi=1e6):
    """Mostly plausible numbers within (lo, hi), plus every kind of hostile value."""
    return st.one_of(st.floats(lo, hi), st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(_SPECIAL),
                     st.integers(-10 ** 6, 10 ** 6), st.text(max_size=4),
                     st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3))


def check(name, fn, args, *, finite):
    """Run ``fn``; accepted with finite output or a named linveh error naming one of ``args``."""
    try:
        out = fn()
    except (ValueError, TypeError) as e:
        assert isinstance(e, ArgumentError), f"not linveh's error: {type(e).__name__}: {e}"
        assert not isinstance(e, np.linalg.LinAlgError)
        msg = str(e)
        assert any(a in msg for a in args), f"{msg!r} names none of {args}"
        assert "np.float64" not in msg and "np.int64" not in msg, msg
        COUNTS[name]["named error"] += 1
        return None
    assert finite(out), f"non-finite output {out!r}"
    COUNTS[name]["accepted"] += 1
    return out


def _finite_dict(d):
    return all(np.all(np.isfinite(v)) for v in d.values())


def draw(data, valid, bad):
    """Keyword arguments: each from ``valid``, except 0 to 2 of them drawn from ``bad`` (hostile values)."""
    names = sorted(valid)
    n_bad = data.draw(st.sampled_from([0, 1, 1, 1, 2]), label="n_bad")
    chosen = data.draw(st.lists(st.sampled_from(names), min_size=n_bad, max_size=n_bad, unique=True), label="bad")
    out = {k: data.draw(bad.get(k, hostile()) if k in chosen else valid[k], label=k) for k in names}
    out["_bad"] = chosen
    return out


VEHICLE_BAD = st.sampled_from(["bus", "", None, 3, ["truck"], "Truck"])
BAND_BAD = st.one_of(st.tuples(hostile(0, 5), hostile(5, 50)), hostile(), st.just((3.0, 1.0)))


# ----------------------------------------------------------------- frequency domain
@_settings("predict_rms")
@given(data=st.data())
def test_predict_rms_hostile(data):
    a = draw(data, dict(C=st.floats(1e-6, 1e-2), speed=st.floats(1.0, 60.0), vehicle=st.sampled_from(["trailer", "truck"]),
                        coherence=st.floats(-1, 1), band_hz=st.just((0.318, 31.8))),
             dict(C=hostile(0, 1e-2), speed=hostile(0, 60), vehicle=VEHICLE_BAD, coherence=hostile(-2, 2),
                  band_hz=BAND_BAD))
    a.pop("_bad")
    check("predict_rms", lambda: predict_rms(**a), tuple(a), finite=_finite_dict)


@_settings("predict_psd")
@given(data=st.data())
def test_predict_psd_hostile(data):
    a = draw(data, dict(C=st.floats(1e-6, 1e-2), speed=st.floats(1.0, 60.0), vehicle=st.sampled_from(["trailer", "truck"]),
                        f_hz=st.one_of(st.none(), st.lists(st.floats(0.01, 100), min_size=1, max_size=30,
                                                            unique=True).map(sorted))),
             dict(C=hostile(0, 1e-2), speed=hostile(0, 60), vehicle=VEHICLE_BAD,
                  f_hz=st.one_of(st.lists(hostile(0, 100), min_size=1, max_size=4), hostile())))
    a.pop("_bad")
    check("predict_psd", lambda: predict_psd(**a), tuple(a) + ("band_hz",),
          finite=lambda r: _finite_dict(r.psd) and np.all(np.asarray(r.f_hz) > 0))


_NAMES = sorted(set(models.default_params("truck")) | set(models.default_params("trailer")))


@_settings("structure")
@given(vehicle=st.sampled_from(["trailer", "truck"]),
       changes=st.one_of(st.dictionaries(st.one_of(st.sampled_from(_NAMES), st.text(max_size=6)),
                                         st.one_of(hostile(0, 1e4), st.floats(1e-12, 1e12)), max_size=3),
                         st.dictionaries(st.sampled_from(["m_body", "k_tire", "c_tire", "k_susp", "c_susp"]),
                                         st.floats(0.05, 5000.0), max_size=3)),
       predict=st.booleans())
def test_structure_and_model_params_hostile(vehicle, changes, predict):
    def run():
        sys = models.model(vehicle, changes)
        if predict:
            return predict_rms(2.32e-4, 10.0, vehicle=vehicle, params=changes)
        return {"A": np.asarray(sys.A)}
    check("structure", run, ("params", "structure"), finite=_finite_dict)


# ----------------------------------------------------------------- time domain
@_settings("simulate")
@given(data=st.data())
def test_simulate_hostile(data):
    a = draw(data, dict(vehicle=st.sampled_from(["trailer", "truck"]), speed=st.floats(0.1, 200.0),
                        surface=st.one_of(st.floats(1e-9, 1.0), st.builds(random_profile, st.just(1e-4),
                                                                           st.just(200.0), st.just(0.5),
                                                                           st.integers(0, 9))), duration_s=st.sampled_from([0.25, 0.4]), discard_s=st.just(0.1),
                        dt_out=st.sampled_from([0.01, 0.005, 0.02]), dt_int=st.sampled_from([None, 1e-3, 5e-4]),
                        seed=st.one_of(st.none(), st.integers(0, 2 ** 40)),
                        susp_friction_lb=st.one_of(st.none(), st.floats(0, 500)),
                        bump_stop=st.one_of(st.none(), st.fixed_dictionaries(
                            {"gap_in": st.floats(0.0, 5.0), "k_lb_in": st.floats(0.0, 1e5)})),
                        soil=st.sampled_from([None, "seed", {"P": 800.0}])),
             dict(vehicle=VEHICLE_BAD, speed=hostile(0, 60), surface=hostile(0, 1e-2),
                  duration_s=st.sampled_from([1e9, 1e300, -1.0, 0.0, 0.05, math.nan, True, "1"]),
                  discard_s=st.sampled_from([-1.0, 1.0, math.nan, "0", None]),
                  dt_out=st.sampled_from([0.2, 0.0, -0.01, math.nan, "0.01", 1e-300]), dt_int=hostile(-1e-2, 1e-2),
                  susp_friction_lb=hostile(0, 100),
                  bump_stop=st.one_of(st.dictionaries(st.sampled_from(["gap_in", "k_lb_in", "gap", "k"]),
                                                      hostile(0, 1e4), max_size=3), hostile()),
                  soil=st.sampled_from(["bogus", {"k_lb_inch": 5}, {"P": -1.0}, {"P": math.nan}, 3.0, [], True])))
    if a["vehicle"] == "truck":         # the truck's nonlinear runs take seconds: keep its valid ones linear
        for k in ("susp_friction_lb", "bump_stop"):
            if k not in a["_bad"]:
                a[k] = None
    a.pop("_bad")
    vehicle, speed, surface = a.pop("vehicle"), a.pop("speed"), a.pop("surface")
    check("simulate", lambda: simulate(vehicle, speed, surface, **a),
          ("vehicle", "speed", "surface") + tuple(a),
          finite=lambda r: _finite_dict(r.rms()) and np.all(np.isfinite(r.outputs)))


@_settings("shake_test")
@given(data=st.data())
def test_shake_test_hostile(data):
    a = draw(data, dict(vehicle=st.sampled_from(["trailer", "truck"]),
                        freqs_hz=st.lists(st.floats(1.0, 12.0), min_size=1, max_size=2),
                        levels=st.sampled_from([["0.1in"], ["0.3g"], ["0.1in", "0.25in"]]),
                        channels=st.sampled_from([None, "bounce", ["bounce", "pitch"]]),
                        start=st.sampled_from([None, "ramp", "steady"]),
                        method=st.sampled_from(["auto", "frequency", "frequency", "frequency", "simulate"]),
                        susp_friction_lb=st.sampled_from([None, None, None, 10.0])),
             dict(vehicle=VEHICLE_BAD, freqs_hz=st.one_of(hostile(0, 20), st.lists(hostile(0, 20), max_size=2)),
                  levels=st.lists(st.one_of(st.text(max_size=6), hostile(), st.sampled_from(["1e300in", "１in", "0in"])),
                                  max_size=2),
                  channels=st.sampled_from([[], ["roll", "x"], ["bogus"], [None], 3]),
                  start=st.sampled_from(["bogus", 1, "", True]), method=st.sampled_from(["bogus", None, 1]),
                  susp_friction_lb=hostile(0, 50)))
    a.pop("_bad")
    inp = "rf" if a["vehicle"] == "truck" else "tire"
    if a["method"] == "simulate" or a["susp_friction_lb"] is not None:
        a.update(n_fit_periods=1, settle_max_s=0.3, fit_min_s=0.1)      # short dwells
    vehicle, freqs, levels = a.pop("vehicle"), a.pop("freqs_hz"), a.pop("levels")
    check("shake_test", lambda: shake_test(vehicle, freqs, levels, inp, **a),
          ("vehicle", "freqs_hz", "levels", "input") + tuple(a),
          finite=lambda r: np.all(np.isfinite(r.gain)) and len(r) > 0)


@_settings("random_profile")
@given(data=st.data())
def test_random_profile_hostile(data):
    a = draw(data, dict(C_ft=st.floats(1e-9, 1.0), length_ft=st.floats(10.0, 2000.0), spacing_ft=st.floats(0.1, 5.0),
                        seed=st.one_of(st.none(), st.integers(0, 2 ** 64)),
                        coherence=st.one_of(st.none(), st.floats(-1, 1))),
             dict(C_ft=hostile(0, 1e-2), length_ft=hostile(0, 1e4), spacing_ft=hostile(0, 5), seed=hostile(),
                  coherence=hostile(-2, 2)))
    a.pop("_bad")

    def run():
        p = random_profile(**a)
        ps = p if isinstance(p, tuple) else (p,)
        return {f"z{i}": q.z_ft for i, q in enumerate(ps)}
    check("random_profile", run, tuple(a), finite=_finite_dict)
