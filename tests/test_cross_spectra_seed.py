"""Tests of the digitized Tables A-14/A-15 (``linveh/data/cross_spectra``) and of linveh's
cross spectra of the seed's lanes against them.

What is checked:

1. ``_digitize.py`` reproduces the CSVs and PROVENANCE.md byte for byte (script run into a
   temporary directory, and its ``check`` function on the package directory).
2. 120 rows per table on the grid f = k/300 cycles/ft, and the printed FREQ column agrees
   with that grid (not with k x .0033).
3. Invariants of the printed table itself: every value in [-1, 1] and the coherence
   co² + quad² <= 1 within the rounding of three printed digits; flags agree with the
   empty cells and the repair table.
4. linveh's ``cross_spectrum`` of the detrended traces (soft: [0, 300) ft; hard: the
   centre 300 ft after filtering) against the seed, with the tolerances stated at each
   test, and the seed's quadrature sign convention.
5. The ranking LT > RT > LR of the mean co-spectrum below 0.05 cycle/ft stated in
   ``linveh/data/seed_values.py`` (comment above TABLE_A5).
"""
from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from linveh.terrain import seed_cross_spectra
from linveh.terrain import seed_cross as SC

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "linveh" / "data" / "cross_spectra"
SEED = Path("/work/shared/seed/000_aa73cd94a4958a08.txt")
FILES = ["seed_A14_soft.csv", "seed_A15_hard.csv", "PROVENANCE.md"]
needs_seed = pytest.mark.skipif(not SEED.exists(), reason="seed text not available")


def _digitizer():
    spec = importlib.util.spec_from_file_location("_xdigitize", DATA / "_digitize.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def comparisons():
    return {s: SC.compare(s) for s in ("soft", "hard")}


# ---------------------------------------------------------------- 1. reproduction
@needs_seed
def test_script_reproduces_files_byte_for_byte(tmp_path):
    res = subprocess.run([sys.executable, str(DATA / "_digitize.py"), str(SEED), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    for f in FILES:
        assert (tmp_path / f).read_bytes() == (DATA / f).read_bytes(), f


@needs_seed
def test_check_mode_reports_unchanged_and_detects_edits(tmp_path):
    D = _digitizer()
    assert D.check(SEED) is True
    for f in FILES:
        (tmp_path / f).write_bytes((DATA / f).read_bytes())
    assert D.check(SEED, tmp_path) is True
    text = (tmp_path / "seed_A14_soft.csv").read_text(encoding="utf-8")
    (tmp_path / "seed_A14_soft.csv").write_text(text.replace("9.64e-01", "9.65e-01", 1), encoding="utf-8")
    assert D.check(SEED, tmp_path) is False


@needs_seed
def test_repair_entry_must_match_the_printed_text(monkeypatch):
    D = _digitizer()
    key = ("A-14", 1110, 4)
    printed, v, why = D.REPAIRS[key]
    monkeypatch.setitem(D.REPAIRS, key, ("Z.33E-01", v, why))
    with pytest.raises(ValueError, match="1110"):
        D.digitize(SEED)


def test_generic_rules_change_no_digit():
    D = _digitizer()
    cases = {"9.926-01": 0.992, "9-08E-01": 0.908, "9,76E-02": 0.0976, "4.24F-01": 0.424,
             "5 005-01": 0.5, "- 4 105-01": -0.41, "2.66 2-01": 0.266, "3.88E=02": 0.0388,
             "5.95E+02": 0.0595, "1.00F-00": 1.0}
    for text, want in cases.items():
        v, _, _ = D.read_cell(text)
        assert v == pytest.approx(want, abs=1e-12), text
    for bad in ("0.74E-02", "-2.0000-01", "8.?6E-02", "6.14E-92", "7.0UE-03", "~2.98E-01", "", "1 105 53"):
        assert D.read_cell(bad)[0] is None, bad


# ---------------------------------------------------------------- 2. rows and grid
@pytest.mark.parametrize("surface", ["soft", "hard"])
def test_rows_and_frequency_grid(surface):
    t = seed_cross_spectra(surface)
    assert t.n == 120 and t.table == SC.SEED_TABLES[surface][0]
    k = np.arange(1, 121)
    assert np.max(np.abs(t.f_cycles_per_ft - k / 300.0)) < 6e-7  # CSV written to 6 decimals


@needs_seed
@pytest.mark.parametrize("table", ["A-14", "A-15"])
def test_printed_freq_is_k_over_300(table):
    """The printed FREQ column (four digits) agrees with round(k/300, 4) on at least 80 % of
    the rows (soft 112/120, hard 99/120: the rest are OCR damage, listed in PROVENANCE.md),
    including .2000, .3000 and .4000 where printed legibly; a step of .0033 would not."""
    D = _digitizer()
    recs = D.digitize(SEED)[table][2]
    ok, bad = D.freq_check(recs)
    assert ok >= 0.8 * len(recs)
    rounded_step = sum(1 for r in recs if __import__("re").sub(r"[^0-9]", "", r["printed_freq"]) ==
                       f"{r['k'] * 0.0033:.4f}"[2:])
    assert rounded_step < 0.5 * ok


# ---------------------------------------------------------------- 3. table invariants
@pytest.mark.parametrize("surface", ["soft", "hard"])
def test_values_within_unit_and_coherence_at_most_one(surface):
    """|co|, |quad| <= 1 and co² + quad² <= (1 + 0.005·√2)²: a normalized cross spectrum
    estimated with non-negative smoothing weights has coherence <= 1 (Cauchy-Schwarz),
    and each printed value is rounded to 3 significant digits (|error| <= 0.005)."""
    t = seed_cross_spectra(surface)
    bound = (1 + 0.005 * math.sqrt(2)) ** 2
    for p in SC.PAIRS:
        co, q = t.co[p], t.quad[p]
        assert np.all(np.abs(co[np.isfinite(co)]) <= 1.0)
        assert np.all(np.abs(q[np.isfinite(q)]) <= 1.0)
        m = np.isfinite(co) & np.isfinite(q)
        assert m.sum() >= 100
        assert np.all(co[m] ** 2 + q[m] ** 2 <= bound), p


@pytest.mark.parametrize("surface", ["soft", "hard"])
def test_flags_match_empty_cells_and_repairs(surface):
    D = _digitizer()
    t = seed_cross_spectra(surface)
    table = t.table
    n_rep = 0
    for i, flag in enumerate(t.flags):
        names = dict(f.split(":") for f in flag.split(";") if f)
        for p in SC.PAIRS:
            for kind, arr in (("co", t.co[p]), ("quad", t.quad[p])):
                col = f"{kind}_{p}"
                assert (names.get(col) == "unreadable") == (not np.isfinite(arr[i])), (i, col)
        n_rep += sum(v == "repaired" for v in names.values())
    assert n_rep == sum(1 for k in D.REPAIRS if k[0] == table)


def test_bad_surface_raises():
    with pytest.raises(ValueError, match="surface"):
        seed_cross_spectra("gravel")
    with pytest.raises(ValueError, match="surface"):
        SC.compare("Soft")


# ---------------------------------------------------------------- 4. linveh vs the seed
def test_traces_are_the_seed_records():
    for s in ("soft", "hard"):
        tr = SC.pair_traces(s)
        a, b = SC.RECORD_FT[s]
        for p in tr.values():
            assert p.n == 240 and p.spacing_ft == pytest.approx(1.25)
            assert p.x_ft[0] == pytest.approx(a) and p.x_ft[-1] == pytest.approx(b - 1.25)


def test_soft_left_right_agrees_over_the_whole_band(comparisons):
    """Soft LR (the best-determined pair): measured median |Δco| 0.089, fraction within 0.1
    0.59, correlation 0.96, median |Δquad| 0.11; tolerances 0.12, 0.5, 0.9, 0.14."""
    c = comparisons["soft"]["LR"]
    assert c.n_co >= 110
    assert c.median_abs_dco <= 0.12
    assert c.frac_co_within_0p1 >= 0.5
    assert c.corr_co >= 0.9
    assert c.median_abs_dquad <= 0.14


def test_all_pairs_agree_below_0p05_cycles_per_ft(comparisons):
    """Below 0.05 cycle/ft (14 frequencies, where the coherence is high and most of the
    detrended variance lies) every pair's co-spectrum agrees: measured median |Δco|
    0.025-0.075; tolerance 0.10."""
    for s, cmp in comparisons.items():
        for p, c in cmp.items():
            lo = (c.f_cycles_per_ft < 0.05) & np.isfinite(c.co_seed)
            assert lo.sum() == 14
            d = np.abs(c.co_linveh - c.co_seed)[lo]
            assert np.median(d) <= 0.10, (s, p, np.median(d))


def test_other_pairs_agree_only_partly_over_the_whole_band(comparisons):
    """Documented partial agreement (see the report notes): the pairs with the trailer lane
    and the hard left-right pair, over all 120 frequencies, measured median |Δco|
    0.19-0.35 and correlation 0.24-0.76. Bounds 0.40 and 0.2 (a wrong lane, a shifted
    record or a sign error would break them: an unrelated pair gives about 0.45 and 0)."""
    for s, cmp in comparisons.items():
        for p, c in cmp.items():
            if (s, p) == ("soft", "LR"):
                continue
            assert c.median_abs_dco <= 0.40, (s, p)
            assert c.corr_co >= 0.2, (s, p)


def test_quadrature_sign_convention(comparisons):
    """The seed's QUD is -1 x linveh's quad for the same lane order (G = A·conj(B), or the
    lanes swapped): pooled over the three pairs, median |Δquad| with the seed's sign is
    measured 0.23 (soft) and 0.31 (hard) against 0.68 and 0.44 with linveh's sign, i.e.
    0.33 x and 0.72 x; required at most 0.5 x (soft) and 0.85 x (hard, weaker evidence:
    its trailer-lane pairs agree poorly either way)."""
    for s, factor in (("soft", 0.5), ("hard", 0.85)):
        cmp = comparisons[s]
        same = np.concatenate([np.abs(c.quad_linveh - c.quad_seed)[np.isfinite(c.quad_seed)] for c in cmp.values()])
        flip = np.concatenate([np.abs(-c.quad_linveh - c.quad_seed)[np.isfinite(c.quad_seed)] for c in cmp.values()])
        assert np.median(same) <= factor * np.median(flip), (s, np.median(same), np.median(flip))
    assert SC.SEED_QUAD_SIGN == -1.0


# ---------------------------------------------------------------- 5. seed_values ranking
@pytest.mark.parametrize("surface", ["soft", "hard"])
def test_low_frequency_ranking_LT_RT_LR(surface):
    """seed_values.py (comment above TABLE_A5): averaged below 0.05 cycle/ft the seed's
    co-spectra rank LT > RT > LR. From this digitization: soft .877 > .701 > .532,
    hard .876 > .728 > .726 (the hard RT/LR margin is 0.002: including f = .0500 reverses it)."""
    t = seed_cross_spectra(surface)
    lo = t.f_cycles_per_ft < 0.05
    mean = {p: float(np.mean(t.co[p][lo])) for p in SC.PAIRS}
    assert all(np.isfinite(v) for v in mean.values())
    assert mean["LT"] > mean["RT"] > mean["LR"], mean
