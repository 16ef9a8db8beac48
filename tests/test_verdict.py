"""The verdict's residual test (linveh/workbench/verdict.py): the measurement floor's uncertainty.

A ride/psd channel's white floor F is estimated above the analysis bands from one part of width
B_p; its sampling error (σ_F = L/√(B_p·T)) is common to every band of the channel. The test profiles
F within that uncertainty. These tests check, on comparisons built from known statistics, that the
profiled statistic is χ² with n degrees of freedom under the null (its rejection rate is the nominal
one, where the fixed-floor statistic rejects far too often), and that a model error the floor cannot
make is still found.
"""

import math

import numpy as np
import pytest
from scipy.stats import chi2

from linveh.stats import third_octave_bands
from linveh.workbench.comparison import SEED_BAND_HZ, Comparison
from linveh.workbench.verdict import ALPHA, floor_uncertainty, residual_tests

T_S = 100.0          # record length (s)
PART_HZ = 0.5        # width of the floor part (Hz)
BANDS = third_octave_bands(*SEED_BAND_HZ)
B = BANDS[:, 2] - BANDS[:, 0]
SCATTER = 10 / math.log(10) / np.sqrt(B * T_S)          # the comparison's 4.34/sqrt(B·T)
# a wheel-like response: tiny in the lowest bands, where the white floor dominates
MODEL_PSD = 2e-5 * (BANDS[:, 1] / 0.4) ** 1.5
FLOOR_LEVEL = 4e-4   # measured PSD in the floor part (response + noise)
SIGMA_F = FLOOR_LEVEL / math.sqrt(PART_HZ * T_S)
F_TRUE = 2.0 * SIGMA_F


def _comparison(measured, F_est, model_psd=MODEL_PSD):
    pred = model_psd * B + F_est * B
    cells = [dict(run="r", kind="ride", channel="wheel", level=None, input=None, band_lo_hz=b[0], band_hz=b[1],
                  band_hi_hz=b[2], measured=float(m), predicted=float(p), error_db=float(10 * np.log10(m / p)),
                  n_rows=1, surface="hard", speed_mph=3.0, scatter_db=float(s))
             for b, m, p, s in zip(BANDS, measured, pred, SCATTER)]
    chans = [dict(run="r", kind="ride", channel="wheel", noise_floor_psd=F_est, noise_floor_level_psd=FLOOR_LEVEL,
                  noise_floor_part_hz=PART_HZ)]
    return Comparison(vehicle="trailer", model="test", cells=cells, channels=chans)


def _draw(rng, model_psd=MODEL_PSD):
    noise = rng.standard_normal(B.size) * SCATTER * math.log(10) / 10
    measured = (model_psd + F_TRUE) * B * np.exp(noise)
    F_est = max(0.0, F_TRUE + SIGMA_F * rng.standard_normal())
    return measured, F_est


def test_floor_uncertainty_from_the_part_and_the_record_length():
    comp = _comparison((MODEL_PSD + F_TRUE) * B, F_TRUE)
    (F, sF), = floor_uncertainty(comp).values()
    assert F == F_TRUE
    assert sF == pytest.approx(SIGMA_F, rel=1e-9)


def test_profiled_statistic_is_chi2_under_the_null_and_the_fixed_floor_is_not():
    rng = np.random.default_rng(7)
    n_rep = 400
    crit = chi2.isf(ALPHA, B.size)
    q_prof, q_fixed = [], []
    for _ in range(n_rep):
        t, = residual_tests(_comparison(*_draw(rng)), SCATTER)
        q_prof.append(t["chi2"])
        q_fixed.append(t.get("chi2_fixed_floor", t["chi2"]))
    q_prof, q_fixed = np.array(q_prof), np.array(q_fixed)
    # mean of chi2_n is n (its standard error over 400 draws is sqrt(2n/400) ~ 0.3)
    assert abs(q_prof.mean() - B.size) < 1.5, q_prof.mean()
    rej = float(np.mean(q_prof > crit))
    assert rej <= 0.03, rej                               # nominal 1 %
    assert float(np.mean(q_fixed > crit)) > 5 * max(rej, 0.01)   # the floor's error, ignored, fails nulls


def test_a_model_error_the_floor_cannot_make_is_still_found():
    rng = np.random.default_rng(8)
    measured, F_est = _draw(rng)
    mid = (BANDS[:, 1] > 2.0) & (BANDS[:, 1] < 8.0)          # the floor is < 1 % of these bands
    measured = measured * np.where(mid, 10 ** 0.3, 1.0)       # the data 3 dB above the model there
    t, = residual_tests(_comparison(measured, F_est), SCATTER)
    assert t["fails"], t


def test_without_floor_information_the_statistic_is_the_plain_chi2():
    rng = np.random.default_rng(9)
    comp = _comparison(*_draw(rng))

    class CellsOnly:                                           # e.g. held-out errors: cells only
        cells = comp.cells

    t, = residual_tests(CellsOnly, SCATTER)
    e = np.array([c["error_db"] for c in comp.cells])
    assert t["chi2"] == pytest.approx(float(np.sum((e / SCATTER) ** 2)), rel=1e-12)
    assert "chi2_fixed_floor" not in t
