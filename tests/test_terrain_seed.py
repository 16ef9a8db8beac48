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
