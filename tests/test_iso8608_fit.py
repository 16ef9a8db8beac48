"""ISO 8608 from a measurement (linveh.terrain.iso8608_fit) and the IRI of short records (periodic)."""

import matplotlib
import numpy as np
import pytest

from linveh.terrain import (C_to_Gd, Gd_to_C, belgian_block, iri, iso8608_fit, periodic_extension, random_profile,
                            seed_profile)
from linveh.terrain.iso8608 import CLASSES, class_of

matplotlib.use("Agg")


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_fit_recovers_a_known_road(seed):
    """A C·Ω⁻² road of C = 1e-4 ft is Gd(n0) = 30.48e-4 m³, w = 2 (ISO class E): the 95 % intervals
    hold the truth and the estimates are within 15 % / 0.15 of it (3,000 ft at 3 in)."""
    p = random_profile(1e-4, 3000.0, 0.25, seed=seed)
    f = iso8608_fit(p)
    truth = C_to_Gd(1e-4)
    assert f.Gd_n0_interval_m3[0] <= truth <= f.Gd_n0_interval_m3[1]
    assert f.Gd_n0_m3 == pytest.approx(truth, rel=0.15)
    assert f.w_interval[0] <= 2.0 <= f.w_interval[1] and abs(f.w - 2) < 0.15
    assert f.iso_class == "E" and f.C_ft == pytest.approx(Gd_to_C(f.Gd_n0_m3))
    assert not f.extrapolated
    assert f.band_cyc_m[1] == 2.83 and f.band_cyc_m[0] == pytest.approx(2 / (50.0 // 0.0762 * 0.0762), rel=1e-3)


def test_fit_scales_with_the_road_and_follows_the_class_limits():
    p = random_profile(1e-4, 3000.0, 0.25, seed=5)
    f1 = iso8608_fit(p)
    f4 = iso8608_fit(p.with_heights(4 * p.z_ft))
    assert f4.Gd_n0_m3 == pytest.approx(16 * f1.Gd_n0_m3, rel=1e-9) and f4.w == pytest.approx(f1.w)
    assert class_of(CLASSES["C"][1]) == "C" and class_of(CLASSES["C"][0]) == "C" and class_of(1.0) == "H"


def test_fit_band_and_errors():
    p = seed_profile("soft", "left")              # 15 in spacing: half the Nyquist wavenumber is 0.656 cycle/m
    f = iso8608_fit(p)
    assert f.band_cyc_m[1] == pytest.approx(0.25 / 0.381, rel=1e-6)
    with pytest.raises(ValueError, match=r"band_cyc_m: .* resolves"):
        iso8608_fit(p, band_cyc_m=(0.05, 2.0))
    with pytest.raises(ValueError, match="expected at least 3"):
        iso8608_fit(p, band_cyc_m=(0.3, 0.4))
    with pytest.raises(ValueError, match="profile: expected a linveh.terrain.Profile"):
        iso8608_fit(np.zeros(100))
    with pytest.raises(ValueError, match="confidence"):
        iso8608_fit(p, confidence=1.5)
    g = iso8608_fit(p, band_cyc_m=(0.1, 0.6))
    assert g.band_cyc_m == (0.1, 0.6) and g.band_centres_cyc_m[0] >= 0.1


def test_belgian_block_tracks_and_plot(tmp_path):
    b = belgian_block()
    for v in (-0.79, 0.0, 0.79):
        f = iso8608_fit(b.profile(v))
        # a 10 m record resolves from 2/10 m: Gd(n0) extrapolates, and says so
        assert f.extrapolated and f.n_segments == 1 and any("extrapolates" in n for n in f.notes)
        assert f.Gd_n0_interval_m3[0] < f.Gd_n0_m3 < f.Gd_n0_interval_m3[1]
        assert f.iso_class in "EF"             # very rough (about 23 mm detrended RMS)
        assert set(f.to_dict()) >= {"Gd_n0_m3", "w", "iso_class", "band_cyc_m"}
    ax = f.plot()
    ax.figure.savefig(tmp_path / "iso.png")
    assert (tmp_path / "iso.png").stat().st_size > 1000


def test_periodic_iri_equals_the_standard_on_a_periodic_road():
    """On a road that is periodic already, the periodic IRI of one period equals the standard IRI over
    the same period once the quarter car has settled (the standard's run over many periods)."""
    base = random_profile(2e-5, 40.0, 0.1, seed=7)
    one = periodic_extension(base, 1)            # end-to-end line removed: a closed period
    long = periodic_extension(base, 40)
    r_std = iri(long, segment_ft=one.length_ft)
    r_per = iri(one, periodic=True)
    assert r_per.m_km == pytest.approx(r_std.segments[-2]["m_km"], rel=1e-6)
    assert "periodic" in r_per.notes[1]


def test_periodic_iri_of_short_pieces_estimates_the_road_iri():
    """Mean periodic IRI of 10 m pieces of a 1 km C·Ω⁻² road vs the standard IRI of the whole road:
    within 15 % (measured: +7 % for 10 pieces of one road)."""
    p = random_profile(Gd_to_C(7.8e-3), 3280.0, 0.1, seed=1)
    pieces = [p.segment(a, a + 32.8084) for a in np.arange(0.0, 3200.0, 328.1)]
    mean = np.mean([iri(q, periodic=True).m_km for q in pieces])
    assert mean == pytest.approx(iri(p).m_km, rel=0.15)


def test_short_record_needs_periodic():
    b = belgian_block()
    with pytest.raises(ValueError, match=r"the IRI needs more than"):
        iri(b.profile(0.0))
    r = iri(b.profile(0.0), periodic=True)
    assert 20 < r.m_km < 200 and r.interval_ok
