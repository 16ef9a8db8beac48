"""The verdict's residual test (linveh/workbench/verdict.py): the measurement floor's uncertainty.

A ride/psd channel's white floor F is estimated above the analysis bands from one part of width
B_p; its sampling error (σ_F = L/√(B_p·T)) is common to every band of the channel. The test profiles
F within that uncertainty. These tests check, on comparisons built from known statistics, that the
profiled statistic is χ² with n degrees of freedom under the null (its rejection rate is the nominal
one, where the fixed-floor statistic rejects far too often), and that a model error the floor cannot
make is still found.
"""

import math
import types

import numpy as np
import pytest
from scipy.stats import binom, chi2

from linveh.stats import third_octave_bands
from linveh.workbench.comparison import SEED_BAND_HZ, Comparison
from linveh.workbench.verdict import ALPHA, cell_sigma, decide, describe_failures, floor_uncertainty, residual_tests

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


def _rejection_rate(tests_of_draws, alpha_group):
    """Rate at which the code's own decision (``fails``) fires, with its binomial 99.9 % band at ``alpha_group``."""
    fails = np.array([t["fails"] for t in tests_of_draws])
    lo, hi = binom.interval(0.999, fails.size, alpha_group)
    return float(fails.mean()), lo / fails.size, hi / fails.size


def test_profiled_statistic_is_chi2_under_the_null_and_the_fixed_floor_is_not():
    rng = np.random.default_rng(7)
    n_rep = 400
    prof, fixed, prof10 = [], [], []
    for _ in range(n_rep):
        comp = _comparison(*_draw(rng))
        t, = residual_tests(comp, SCATTER)
        prof.append(t)
        prof10.append(residual_tests(comp, SCATTER, alpha=0.1)[0])

        class CellsOnly:                                       # the same cells, the floor taken as fitted
            cells = comp.cells
        fixed.append(residual_tests(CellsOnly, SCATTER)[0])
    q_prof = np.array([t["chi2"] for t in prof])
    # mean of chi2_n is n (its standard error over 400 draws is sqrt(2n/400) ~ 0.3)
    assert abs(q_prof.mean() - B.size) < 1.5, q_prof.mean()
    # the rejection rate of the code's decision, one group (Bonferroni G = 1): nominal 1 % and 10 %
    rej, _, hi = _rejection_rate(prof, ALPHA)
    assert rej <= max(hi, 0.03), rej
    rej10, lo10, hi10 = _rejection_rate(prof10, 0.1)
    assert lo10 <= rej10 <= hi10, (rej10, lo10, hi10)
    rej_fixed, _, _ = _rejection_rate(fixed, ALPHA)
    assert rej_fixed > 5 * max(rej, 0.01), rej_fixed     # the floor's error, ignored, fails nulls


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


# ----------------------------------------------------------------------------- the χ² test itself
def _cell(run, kind, channel, e_db, band=None, level=None, inp=None):
    lo, c, hi = band if band is not None else (None, None, None)
    return dict(run=run, kind=kind, channel=channel, level=level, input=inp, band_lo_hz=lo, band_hz=c,
                band_hi_hz=hi, measured=1.0, predicted=1.0, error_db=float(e_db), n_rows=1, surface="hard",
                speed_mph=3.0)


class _Cells:
    """A comparison reduced to its cells (what ``residual_tests`` reads without floor information)."""

    def __init__(self, cells):
        self.cells = cells


def test_p_value_is_chi2_sf_with_the_groups_own_degrees_of_freedom():
    """Every group's p-value is chi2.sf(χ², n_g) with n_g its own number of cells: a one-cell RMS group
    has one degree of freedom (not 0: a NaN p-value that can never fail)."""
    rng = np.random.default_rng(3)
    cells = [_cell("r1", "rms", "bounce", 5 * 0.5)]                                   # 1 cell, 5 σ
    cells += [_cell("r2", "rms", ch, e) for ch, e in zip(("bounce", "pitch", "wheel"), (0.3, -0.2, 0.1))]
    cells += [_cell("r3", "ride", "bounce", e, band=b) for e, b in zip(rng.normal(0, 1, 2), BANDS[:2])]
    cells += [_cell("r3", "ride", "pitch", e, band=b) for e, b in zip(rng.normal(0, 1, 7), BANDS[:7])]
    cells += [_cell("s", "shake", "bounce", e, band=b, level="0.1in", inp="hitch")
              for e, b in zip(rng.normal(0, 0.3, 4), BANDS[:4])]
    sigma = np.where([c["kind"] == "rms" for c in cells], 0.5, 1.0)
    sigma[-4:] = 0.3
    tests = residual_tests(_Cells(cells), sigma)
    by = {(t["run"], t["channel"]): t for t in tests}
    expect_n = {("r1", None): 1, ("r2", None): 3, ("r3", "bounce"): 2, ("r3", "pitch"): 7, ("s", "bounce"): 4}
    assert set(by) == set(expect_n)
    for key, n in expect_n.items():
        t = by[key]
        e = np.array([cells[i]["error_db"] for i in t["cells"]])
        assert t["n"] == len(t["cells"]) == n
        assert t["chi2"] == pytest.approx(float(np.sum((e / sigma[t["cells"]]) ** 2)), rel=1e-12)
        assert math.isfinite(t["p_value"]), t
        assert t["p_value"] == pytest.approx(float(chi2.sf(t["chi2"], n)), rel=1e-12), key
        assert t["fails"] == (t["p_value"] < ALPHA / len(tests))
    assert by[("r1", None)]["fails"]                        # χ² = 25 on 1 dof: p = 5.7e-7 < 0.01/5


@pytest.mark.parametrize("n_channels", [1, 3])
def test_rms_groups_reject_the_null_at_the_nominal_rate(n_channels):
    """Null calibration of the code's decision: RMS errors drawn from their stated noise (e ~ N(0, σ_rms))
    make ``fails`` fire at the nominal rate α (one group per call: Bonferroni G = 1). One degree of
    freedom too few would give 0 (one cell: NaN p-value) or 11 % (three cells, α = 5 %)."""
    rng = np.random.default_rng(11 + n_channels)
    alpha, n_rep, s = 0.05, 2000, 0.5
    sigma = np.full(n_channels, s)
    draws = [residual_tests(_Cells([_cell("r", "rms", f"ch{j}", e) for j, e in enumerate(rng.normal(0, s, n_channels))]),
                            sigma, alpha=alpha)[0] for _ in range(n_rep)]
    rej, lo, hi = _rejection_rate(draws, alpha)
    assert lo <= rej <= hi, (rej, lo, hi)


# ----------------------------------------------------------------------------- noise, verdict, sentences
def test_cell_sigma_follows_its_rules():
    """Band groups (≥ 3 bands): 1.4826·median|Δe|/√2 of the band-ordered errors, the smallest over the
    comparisons, at least the cell's sampling scatter and 0.1 dB; shake cells at least 0.25 dB; rms cells
    the stated RMS uncertainty; a group of < 3 bands the median of its kind's groups."""
    e1 = [0.0, 1.0, 2.0, 3.0, 4.0]                       # |Δe| = 1 in band order (cells listed out of order)
    order = [3, 0, 4, 1, 2]
    base = [_cell("a", "ride", "bounce", e1[i], band=BANDS[i]) for i in order]
    base += [_cell("b", "ride", "bounce", e, band=b) for e, b in zip([0.0, 4.0, 0.0], BANDS[:3])]   # |Δe| = 4
    base += [_cell("c", "ride", "pitch", 0.0, band=BANDS[0]), _cell("c", "ride", "pitch", 0.3, band=BANDS[1])]
    base += [_cell("s", "shake", "bounce", e, band=b, level="0.1in", inp="tire")
             for e, b in zip([0.0, 0.01, 0.0], BANDS[:3])]
    base += [_cell("r", "rms", "bounce", 9.0), _cell("r", "rms", "pitch", -9.0)]
    base[0]["scatter_db"] = 5.0                           # this cell's own sampling scatter is larger
    fitted = [dict(c) for c in base]
    for c in fitted[5:8]:
        c["error_db"] /= 2                                 # group b scatters less under the fitted model
    sigma = cell_sigma([_Cells(base), _Cells(fitted)], rms_uncertainty_db=0.7)
    k = 1.4826 / math.sqrt(2)
    assert sigma[0] == 5.0
    assert sigma[1:5] == pytest.approx([k * 1.0] * 4, rel=1e-12)
    assert sigma[5:8] == pytest.approx([k * 2.0] * 3, rel=1e-12)
    assert sigma[8:10] == pytest.approx([float(np.median([k * 1.0, k * 2.0]))] * 2, rel=1e-12)
    assert sigma[10:13] == pytest.approx([0.25] * 3)                  # shake floor (its scatter is 0.01 dB)
    assert sigma[13:15] == pytest.approx([0.7, 0.7])
    assert cell_sigma([_Cells([_cell("q", "ride", "wheel", 0.0, band=BANDS[0])])])[0] == 0.5   # nothing to take


def test_decide_gives_each_verdict_and_the_excess_removed():
    f, p = {"fails": True}, {"fails": False}
    assert decide([p, p], [f], ["x"], 3.0, 2.0, 1.0) == ("nothing to explain", pytest.approx(1 - 3 / 8))
    assert decide([f, p], [p, p], ["x"], 3.0, 1.0, 1.0) == ("explained", 1.0)
    assert decide([f], [f], ["x"], 3.0, 2.0, 1.0) == ("partly explained", pytest.approx(1 - 3 / 8))
    assert decide([f], [f], ["x"], 3.0, 2.6, 1.0) == ("not explained", pytest.approx(1 - 5.76 / 8))
    assert decide([f], [p], [], 3.0, 3.0, 1.0) == ("not explained", 0.0)              # nothing selected
    assert decide([f], [f], ["x"], 1.0, 0.5, 1.0) == ("not explained", None)          # no excess above σ_n
    assert decide([f], [f], ["x"], 0.9, 0.5, 1.0) == ("not explained", None)


def _failing_comparison():
    cells = [_cell("r1", "ride", "bounce", e, band=b) for e, b in zip([3.0, 3.5, 2.5, 3.2, 2.8], BANDS[5:10])]
    cells += [_cell("r2", "rms", ch, e) for ch, e in (("bounce", 2.0), ("pitch", -2.0))]
    cells += [_cell("s", "shake", "pitch", e, band=b, level="0.3in", inp="tire")
              for e, b in zip([-1.5, -1.6, -1.4], BANDS[3:6])]
    for c in cells:
        c["speed_mph"] = 3.0 if c["run"] == "r1" else 6.0
    return _Cells(cells), np.full(len(cells), 0.5)


def test_describe_failures_says_where_which_way_and_how_much():
    comp, sigma = _failing_comparison()
    tests = residual_tests(comp, sigma)
    assert [t["kind"] for t in tests] == ["ride", "rms", "shake"] and all(t["fails"] for t in tests)
    assert tests[0]["rms_db"] == pytest.approx(math.sqrt(np.mean(np.square([3.0, 3.5, 2.5, 3.2, 2.8]))), rel=1e-12)
    assert (tests[2]["input"], tests[2]["level"], tests[2]["channel"]) == ("tire", "0.3in", "pitch")
    tests[2]["failed_on"] = "held-out"
    lines = describe_failures(comp, tests, sigma)
    assert lines == [
        "bounce of run r1 (ride, hard, 3 mph): model 3.00 dB too low on average, worst +3.5 dB at 1.41–1.78 Hz "
        "(rms 3.02 dB against a noise of 0.50 dB)",
        "RMS values of run r2: model 0.00 dB too high on average, worst +2.0 dB (bounce, hard 6 mph) "
        "(rms 2.00 dB against a noise of 0.50 dB)",                       # worst first by χ²/n; mean 0: "too high"
        "pitch shake gain of run s (level 0.3in, input tire): model 1.50 dB too high on average, worst -1.6 dB "
        "at 0.891–1.12 Hz (rms 1.50 dB against a noise of 0.50 dB; within it in-sample, but not on the held-out "
        "predictions)"]
    assert describe_failures(comp, tests, sigma, max_items=1)[1:] == ["... and 2 more groups above the noise"]
    assert describe_failures(comp, [dict(t, fails=False) for t in tests], sigma) == []
    # two shake groups that differ only in their input are two groups
    two = _Cells(comp.cells[7:] + [dict(c, input="hitch") for c in comp.cells[7:]])
    assert len(residual_tests(two, np.full(6, 0.5))) == 2


def _mset(surfaces, runs=()):
    return types.SimpleNamespace(surfaces=surfaces, runs=list(runs))


def test_the_level_trend_names_speed_or_input_level():
    comp, sigma = _failing_comparison()
    tests = residual_tests(comp, sigma)
    ride = comp.cells[:5]
    cells = [dict(c, error_db=e, speed_mph=v) for c, e, v in zip(ride[:3], (0.5, 1.5, 3.0), (2.0, 4.0, 8.0))]
    cells += [dict(comp.cells[5], error_db=3.2, speed_mph=16.0)]        # an rms cell counts too
    one_c = _mset({"hard": types.SimpleNamespace(C_ft=1e-5)})
    line = describe_failures(_Cells(cells), residual_tests(_Cells(cells), np.full(4, 0.5)), None, mset=one_c)[-1]
    assert line.startswith("the mean error rises with the speed (correlation +0.9") and line.endswith(
        "over 4 conditions, +0.50 dB at the lowest to +3.20 dB at the highest)")
    falling = [dict(c, error_db=-c["error_db"]) for c in cells]
    assert "falls with the speed" in describe_failures(_Cells(falling), residual_tests(_Cells(falling), np.full(4, 0.5)),
                                                       None, mset=one_c)[-1]
    two_c = _mset({"hard": types.SimpleNamespace(roughness_C_ft=1e-5), "soft": types.SimpleNamespace(C_ft=2e-4)})
    cells2 = [dict(c, surface="soft", speed_mph=1.0) if i == 3 else c for i, c in enumerate(cells)]   # C·V = 2e-4
    line = describe_failures(_Cells(cells2), residual_tests(_Cells(cells2), np.full(4, 0.5)), None, mset=two_c)[-1]
    assert "with the input level (roughness × speed)" in line and line.endswith(": an amplitude-dependent cause is likely")
    flat = [dict(c, error_db=e) for c, e in zip(cells, (2.0, -2.0, 2.1, -2.05))]
    assert describe_failures(_Cells(flat), residual_tests(_Cells(flat), np.full(4, 0.5)), None, mset=one_c)[-1] == \
        "the mean error shows no clear trend with the speed"
    assert len(describe_failures(comp, tests, sigma, mset=_mset({}))) == 3     # no surface known: no trend line


def test_the_shake_trend_compares_the_lowest_and_highest_level():
    levels = {"0.1in": 0.1, "0.3in": 0.3, "0.5in": 0.5}
    data = types.SimpleNamespace(level=np.repeat(list(levels), 2), input_disp_pp_in=np.repeat(list(levels.values()), 2))
    mset = _mset({}, [types.SimpleNamespace(kind="shake", id="s", data=data)])

    def cells(errors):
        return _Cells([_cell("s", "shake", "bounce", e, band=BANDS[j], level=lev, inp="tire")
                       for lev, e in zip(levels, errors) for j in range(3)])
    c = cells([-1.0, -1.1, -0.2])
    line = describe_failures(c, residual_tests(c, np.full(9, 0.25)), None, mset=mset)[-1]
    assert line == ("the shake error rises with the level (-1.00 dB at 0.1 in to -0.20 dB at 0.5 in peak to peak): "
                    "an amplitude-dependent cause is likely")
    c = cells([-1.0, -0.3, -1.1])
    line = describe_failures(c, residual_tests(c, np.full(9, 0.25)), None, mset=mset)[-1]
    assert line == "the shake error hardly changes with the level (-1.00 dB at 0.1 in, -1.10 dB at 0.5 in)"
