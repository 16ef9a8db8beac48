"""The time-domain check's pieces (linveh/workbench/timecheck.py) that need no simulation.

* the time-domain prediction of a cell: the simulated gap g scales the vehicle's band power, not
  the channel's white measurement floor; rms values by 10^(g/20); shake cells unchanged;
* the refit's starts: the best points of the frequency-domain scan, spread (no two grid neighbours).

The refit itself is checked on the strong bump-stop set (tests/test_hidden_causes.py).
"""

import math

import numpy as np
import pytest

from linveh.workbench.comparison import Comparison
from linveh.workbench.timecheck import _spread_starts, corrected_comparison

FLOOR = 2e-5     # white floor PSD of the ride channel


def _comparison():
    cells = []
    for fc, lo, hi, model in ((0.4, 0.355, 0.447, 1e-6), (10.0, 8.91, 11.2, 1e-1)):
        pred = model + FLOOR * (hi - lo)
        meas = 1.3 * pred
        cells.append(dict(run="ride", kind="ride", channel="wheel", level=None, input=None, band_lo_hz=lo,
                          band_hz=fc, band_hi_hz=hi, measured=meas, predicted=pred,
                          error_db=10 * math.log10(meas / pred), n_rows=1, surface="hard", speed_mph=3.0,
                          scatter_db=0.5))
    cells.append(dict(run="rms", kind="rms", channel="bounce", level=None, input=None, band_lo_hz=None,
                      band_hz=None, band_hi_hz=None, measured=0.05, predicted=0.04,
                      error_db=20 * math.log10(0.05 / 0.04), n_rows=1, surface="hard", speed_mph=3.0))
    cells.append(dict(run="shake", kind="shake", channel="bounce", level="0.1in", input="tire", band_lo_hz=2.24,
                      band_hz=2.51, band_hi_hz=2.82, measured=1.5, predicted=1.2,
                      error_db=20 * math.log10(1.5 / 1.2), n_rows=2, surface=None, speed_mph=None))
    chans = [dict(run="ride", kind="ride", channel="wheel", noise_floor_psd=FLOOR)]
    return Comparison(vehicle="trailer", model="test", cells=cells, channels=chans)


def test_zero_gap_changes_nothing():
    comp = _comparison()
    out = corrected_comparison(comp, np.zeros(len(comp.cells)))
    assert [c["error_db"] for c in out.cells] == [c["error_db"] for c in comp.cells]
    assert out.overall == comp.overall


def test_the_gap_scales_the_response_not_the_floor():
    comp = _comparison()
    g = np.array([3.0, 3.0, 1.5, 2.0])
    out = corrected_comparison(comp, g)
    for c0, c1, gi in zip(comp.cells[:2], out.cells[:2], g):
        F = FLOOR * (c0["band_hi_hz"] - c0["band_lo_hz"])
        want = (c0["predicted"] - F) * 10 ** (gi / 10) + F
        assert c1["predicted"] == pytest.approx(want, rel=1e-12)
        assert c1["error_db"] == pytest.approx(10 * math.log10(c0["measured"] / want), abs=1e-12)
    # the floor-dominated band moves by much less than g, the response-dominated one by almost g
    low, high = (comp.cells[i]["error_db"] - out.cells[i]["error_db"] for i in (0, 1))
    assert low < 0.5 * g[0] and high == pytest.approx(g[1], abs=0.01)
    assert out.cells[2]["error_db"] == pytest.approx(comp.cells[2]["error_db"] - g[2], abs=1e-12)
    assert out.cells[2]["predicted"] == pytest.approx(0.04 * 10 ** (g[2] / 20), rel=1e-12)
    assert out.cells[3]["error_db"] == comp.cells[3]["error_db"]          # shake: its own sine prediction


def test_starts_are_the_best_scan_points_spread_over_the_grid():
    scores = np.full((5, 5), 10.0)
    scores[1, 1], scores[1, 2], scores[3, 3], scores[0, 4] = 1.0, 1.1, 1.5, 2.0
    picks = [np.unravel_index(i, (5, 5)) for i in _spread_starts(scores.ravel(), (5, 5), 3)]
    assert picks == [(1, 1), (3, 3), (0, 4)]             # (1, 2) is a neighbour of (1, 1): skipped


def test_batched_simulations_equal_one_by_one():
    """The time-domain check steps its conditions' runs in batches: each result equals its own simulate()."""
    from linveh.models import structure
    from linveh.nonlinear import simulate
    from linveh.workbench.timecheck import _simulate_batched
    st = structure("trailer")
    kw = dict(duration_s=3.0, discard_s=1.0, dt_out=0.01, seed=17, generator="spectral")
    runs = [dict(vehicle=st, speed=3.0, surface=0.000014, soil=None, bump_stop={"gap_in": 0.2, "k_lb_in": 2000.0}, **kw),
            dict(vehicle=st, speed=6.0, surface=0.000014, soil=None, lift_off=False, **kw),
            dict(vehicle=st, speed=6.0, surface=0.000232, soil="seed", bump_stop={"gap_in": 0.2, "k_lb_in": 2000.0},
                 **kw),
            dict(vehicle=st, speed=6.0, surface=0.00005, soil=None, bump_stop={"gap_in": 0.1, "k_lb_in": 3000.0}, **kw)]
    for r, b in zip(runs, _simulate_batched(runs)):
        np.testing.assert_array_equal(np.asarray(simulate(**r).outputs), np.asarray(b.outputs))
