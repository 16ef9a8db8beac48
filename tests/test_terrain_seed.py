"""Seed-table tests: Tables A-4, A-2, 1 and A-5 of NASA CR-1399 from the digitized traces.

Tolerances (issue "Foundation", item 4): RMS and AA within 6 %, RMS/AA within 0.05,
C within 12 %, correlation coefficients within 0.07. linveh's default filter
(``method="kernel"``) is used throughout; no tolerance is loosened. Rows where linveh
disagrees with the seed are marked ``xfail(strict=True)`` with the measured reason
(see linveh.report.terrain and the final report): they fail today and the suite
will say so if a data or method change makes them pass.
"""

import pytest

from linveh import terrain as T
from linveh.data import seed_values as S
from linveh.report.terrain import table_a5_pairs, a4_profile

HARD_REASON = ("hard course: the λ = 16.4 ft filter leaves the grade break at x ≈ 150-250 ft "
               "(slope −0.056 → −0.003 ft/ft) as a ±0.1 ft low-frequency residual; "
               "linveh RMS 1.47-1.50× (400 ft) and 1.85-2.03× (centre 300 ft) the seed's "
               "(measured after the second digitizing pass)")


def _a4_id(r):
    return f"{r['surface']}-{r['lane']}-trim{r['trim_ft']:g}-dec{r['decimate']}"


SOFT_CENTER_REASON = ("soft centre 5 in trace: AA 6.9-13 % above the seed's while RMS is 3-4 % above "
                      "for λ ≥ 5 m (RMS/AA 1.36-1.41 against 1.42-1.45); the digitized trace has "
                      "single-point jumps of 0.3-0.65 ft in 5 in that add short-wavelength content; "
                      "the second-pass rule S keeps them as printed because no single-digit reading "
                      "explains them (PROVENANCE.md, see report)")
DEC3_REASON = ("every 3rd point of the soft centre lane: RMS depends on the starting index "
               "(0.144 / 0.138 / 0.149 ft for offsets 0 / 1 / 2, seed 0.1338) because of single-point "
               "jumps; linveh uses offset 2 (Fortran Y(3J)), decided before comparing: RMS +11.6 %, "
               "AA +15.3 %")


def _a4_marks(r):
    if r["surface"] == "hard":
        return [pytest.mark.xfail(strict=True, reason=HARD_REASON)]
    if r["lane"] == "center":
        return [pytest.mark.xfail(strict=True, reason=DEC3_REASON if r["decimate"] > 1 else SOFT_CENTER_REASON)]
    return []


@pytest.mark.parametrize("row", [pytest.param(r, id=_a4_id(r), marks=_a4_marks(r))
                                 for r in S.TABLE_A4])
def test_table_a4(row):
    p = a4_profile(row)
    r = T.roughness(p, trim_ft=row["trim_ft"])
    assert r.n_points == row["n_points"]
    assert r.rms_ft == pytest.approx(row["rms_ft"], rel=0.06)
    assert r.aa_ft == pytest.approx(row["aa_ft"], rel=0.06)
    assert r.ratio == pytest.approx(row["ratio"], abs=0.05)
    assert r.C_ft == pytest.approx(row["C_ft"], rel=0.12)


def _a2_marks(lam_m):
    # measured: RMS 19 % (1 m) to 3.2 % (7-8 m) above the seed, AA 6.9-13 % above at every λ
    return [pytest.mark.xfail(strict=True, reason=SOFT_CENTER_REASON + "; at small λ also RMS "
                              "(+19 % at 1 m, +13 % at 2 m, +9 % at 3 m, +6.2 % at 4 m)")]


@pytest.mark.parametrize("lam_m", [pytest.param(m, marks=_a2_marks(m)) for m in S.TABLE_A2])
def test_table_a2(lam_m):
    lam_ft, rms, aa, ratio, C = S.TABLE_A2[lam_m]
    r = T.roughness(T.seed_profile("soft", "center"), lam_ft)
    assert r.rms_ft == pytest.approx(rms, rel=0.06)
    assert r.aa_ft == pytest.approx(aa, rel=0.06)
    assert r.ratio == pytest.approx(ratio, abs=0.05)
    assert r.C_ft == pytest.approx(C, rel=0.12)


@pytest.mark.parametrize("lane", ["left", "center", "right"])
def test_table_1_soft(lane):
    assert T.roughness(T.seed_profile("soft", lane)).C_ft == pytest.approx(S.TABLE_1["soft"][lane], rel=0.12)


def _a5_params():
    out = []
    for surface in ("hard", "soft"):
        for i, (pair, seed) in enumerate(zip(table_a5_pairs(surface), S.TABLE_A5[surface])):
            marks = []
            if surface == "hard" and pair == ("left", "right"):
                marks = [pytest.mark.xfail(strict=True, reason=HARD_REASON + " (common to all lanes: "
                                           "raises the left-right correlation, ρ = 0.78 vs 0.574)")]
            if surface == "soft" and pair == ("right", "center"):
                marks = [pytest.mark.xfail(strict=True, reason="soft right-centre ρ = 0.42 vs 0.350 "
                                           "(row labels lost in the OCR; see report)")]
            out.append(pytest.param(surface, i, id=f"{surface}-{pair[0]}-{pair[1]}", marks=marks))
    return out


@pytest.mark.parametrize("surface, i", _a5_params())
def test_table_a5(surface, i):
    from linveh.report.terrain import correlation
    pair = table_a5_pairs(surface)[i]
    assert correlation(surface, *pair) == pytest.approx(S.TABLE_A5[surface][i], abs=0.07)


def test_table_a1_counts():
    for (surface, lane), (length_ft, spacing_in, n) in S.TABLE_A1.items():
        p = T.seed_profile(surface, lane)
        assert p.n == n
        assert p.spacing_ft == pytest.approx(spacing_in / 12)
        assert p.length_ft == pytest.approx(length_ft)


@pytest.mark.xfail(strict=True, reason=(
    "hard centre 5 in trace: the cleanly printed single-point dip `11.4000` (A-10 row 46 column 7, "
    "x = 130.8 ft, 0.31 ft below both neighbours), kept as printed by the second-pass rule S "
    "(PROVENANCE.md; the first pass had interpolated it), adds broadband content: peak/ring-median "
    "= 182 / 15.7 / 2.5 at 0.25 / 0.5 / 0.75 cycles/ft (needs > 5); with the point interpolated "
    "it is 185 / 38.5 / 11.0"))
def test_hard_course_periodicity_and_harmonics():
    """The hard centre lane (centre 300 ft) has PSD peaks near 0.25, 0.5 and 0.75 cycles/ft."""
    import numpy as np
    p = T.detrend(T.seed_profile("hard", "center")).trim(50)
    sp = T.psd(p)
    for f0 in (0.25, 0.5, 0.75):
        near = (sp.f > f0 - 0.03) & (sp.f < f0 + 0.03)
        ring = ((sp.f > f0 - 0.10) & (sp.f < f0 - 0.05)) | ((sp.f > f0 + 0.05) & (sp.f < f0 + 0.10))
        assert sp.psd[near].max() > 5 * np.median(sp.psd[ring]), f0


# --------------------------------------------------------------------------- issue 12: what the rows can test
_HARD = [r for r in S.TABLE_A4 if r["surface"] == "hard"]


def test_table_a4_400ft_rows_are_decided_by_end_handling():
    """400 ft rows: the renormalized kernel gives 1.47-1.51 x the seed's RMS, the forward-backward recursion
    started at the first value 0.83-0.92 x (measured); the seed's values lie between, so the rows cannot
    test the filter. Over the centre 300 ft the two end handlings agree within 3 %."""
    from linveh.report.terrain import end_handling_tests_filter
    for row in _HARD:
        p = a4_profile(row)
        k = T.roughness(p, trim_ft=row["trim_ft"]).rms_ft / row["rms_ft"]
        c = T.roughness(p, trim_ft=row["trim_ft"], method="cascade").rms_ft / row["rms_ft"]
        if row["trim_ft"]:
            assert c / k == pytest.approx(1.0, abs=0.03), row
            assert end_handling_tests_filter(c / k)
        else:
            assert 1.45 <= k <= 1.53 and 0.82 <= c <= 0.93, (row, k, c)
            assert c < 1.0 < k and not end_handling_tests_filter(c / k)


def test_table_1_swaps_left_and_right_of_the_centre_portion():
    """Table 1's centre-portion left/right are Table A-4's right/left; A-4's C follows from its own RMS
    (Equation 2), and linveh's traces make the right lane the rougher one, as A-4 does."""
    from linveh.report.terrain import table_1_lane_check
    chk, swapped = table_1_lane_check()
    assert swapped
    a4 = {r["lane"]: r for r in _HARD if r["trim_ft"] and r["decimate"] == 1}
    assert S.TABLE_1["hard_center300"]["left"] == a4["right"]["C_ft"] != a4["left"]["C_ft"]
    assert S.TABLE_1["hard_center300"]["right"] == a4["left"]["C_ft"]
    for lane, (_t1, c_a4, c_from_rms) in chk.items():
        assert c_from_rms == pytest.approx(c_a4, rel=0.05), lane      # A-4 is self-consistent
    C = {ln: T.roughness(T.seed_profile("hard", ln), trim_ft=50.0).C_ft for ln in ("left", "right")}
    assert C["right"] > 1.2 * C["left"]


def test_isolated_spike_rule_on_synthetic_traces():
    """A single misread point is found; a step, a two-point excursion and a plain random walk are not."""
    import numpy as np
    from linveh.terrain.spikes import isolated_spikes, interpolate_spikes, spike_threshold
    rng = np.random.default_rng(3)
    z = np.cumsum(rng.normal(0.0, 0.01, 600))
    base = T.Profile(z, 5 / 12)
    assert len(isolated_spikes(base)) == 0
    z1 = z.copy()
    z1[100] += 0.15                                   # spike
    z1[300:] += 0.2                                   # step
    z1[450:452] -= 0.15                               # two-point excursion
    sp = isolated_spikes(T.Profile(z1, 5 / 12))
    assert sp.index.tolist() == [100] and sp.excess_ft[0] == pytest.approx(0.15, abs=0.03)
    q = interpolate_spikes(T.Profile(z1, 5 / 12), sp)
    assert q.z_ft[100] == pytest.approx(0.5 * (z1[99] + z1[101])) and q.flags[100] == "interpolated"
    np.testing.assert_array_equal(np.delete(q.z_ft, 100), np.delete(z1, 100))
    # threshold: 2 (n - 2) Q(k)^2 = false_alarm
    from scipy.stats import norm
    k = spike_threshold(721, 0.05)
    assert 2 * 719 * norm.sf(k) ** 2 == pytest.approx(0.05) and k == pytest.approx(2.52, abs=0.01)
    with pytest.raises(ValueError, match="false_alarm"):
        spike_threshold(721, 0.0)
    with pytest.raises(ValueError, match="profile"):
        isolated_spikes(z1)


def test_table_a2_with_isolated_spikes_interpolated():
    """Soft centre lane (Table A-12): 10 isolated spikes (measured); interpolating them lowers the RMS ratio
    to Table A-2 from 1.03-1.19 to 1.015-1.13 over λ = 1-10 m (measured 1.015-1.129), and removes 30-55 %
    of the excess at every λ; the shipped trace is unchanged."""
    import numpy as np
    from linveh.terrain.spikes import isolated_spikes, interpolate_spikes
    p = T.seed_profile("soft", "center")
    z0 = p.z_ft.copy()
    sp = isolated_spikes(p)
    assert len(sp) == 10 and sp.n_candidates == 14
    q = interpolate_spikes(p, sp)
    np.testing.assert_array_equal(T.seed_profile("soft", "center").z_ft, z0)
    for lam_m, (lam_ft, rms, *_rest) in S.TABLE_A2.items():
        r0 = T.roughness(p, lam_ft).rms_ft
        r1 = T.roughness(q, lam_ft).rms_ft
        assert rms < r1 < r0, lam_m
        assert 1.01 <= r1 / rms <= 1.135, (lam_m, r1 / rms)
        assert 0.28 <= (r0 - r1) / (r0 - rms) <= 0.56, lam_m
