"""Tests of linveh.terrain on synthetic data: invariants, the filter, random profiles, ISO 8608, bad input."""

import math

import numpy as np
import pytest

from linveh import terrain as T
from linveh.terrain import Profile


def prof(z, h=1.25, **kw):
    return Profile(z_ft=np.asarray(z, float), spacing_ft=h, **kw)


# ----------------------------------------------------------------- Profile
def test_profile_geometry_trim_decimate_counts():
    p = prof(np.zeros(321), 1.25)
    assert p.length_ft == 400.0 and p.x_ft[-1] == 400.0
    assert p.trim(50).n == 240 and p.trim(50).x_ft[0] == 50.0      # Table A-4 "center 300'"
    c = prof(np.zeros(961), 5 / 12)
    assert c.trim(50).n == 720
    d = c.decimate(3, offset=2)                                      # Table A-4 "every 3rd point"
    assert d.n == 320 and d.spacing_ft == pytest.approx(1.25)
    assert prof(np.zeros(721), 5 / 12).decimate(3, offset=2).n == 240
    assert c.decimate(3).n == 321
    s = p.segment(100, 200)
    assert s.n == 80 and s.x_ft[0] == 100.0
    assert len(s.flags) == s.n


@pytest.mark.parametrize("kw, match", [
    (dict(z_ft=[0, 1, np.nan, 2, 3], spacing_ft=1), "z_ft: expected finite.*index 2"),
    (dict(z_ft=[0, 1, np.inf, 2, 3], spacing_ft=1), "z_ft: expected finite"),
    (dict(z_ft=[0, 1, 2], spacing_ft=1), "z_ft: expected at least"),
    (dict(z_ft=np.zeros((3, 3)), spacing_ft=1), "z_ft: expected a 1-D"),
    (dict(z_ft=np.zeros(10), spacing_ft=0), "spacing_ft: expected a positive"),
    (dict(z_ft=np.zeros(10), spacing_ft=-1.0), "spacing_ft"),
    (dict(z_ft=np.zeros(10), spacing_ft=math.nan), "spacing_ft"),
    (dict(z_ft=np.zeros(10), spacing_ft=1, flags=("",) * 9), "flags: expected one flag per point"),
    (dict(z_ft=np.zeros(4), spacing_ft=1, flags=("", "x", "", "")), "flags: expected one of"),
])
def test_profile_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        Profile(**kw)


def test_trim_longer_than_trace_and_bad_arguments():
    p = prof(np.arange(100.0), 1.0)
    with pytest.raises(ValueError, match="trim_ft"):
        p.trim(60)
    with pytest.raises(ValueError, match="trim_ft"):
        T.roughness(p, trim_ft=49.0)
    with pytest.raises(ValueError, match="trim_ft"):
        T.roughness(p, trim_ft=-1)
    with pytest.raises(ValueError, match="lam_ft"):
        T.roughness(p, lam_ft=0)
    with pytest.raises(ValueError, match="lam_ft"):
        T.detrend(p, lam_ft=-3)
    with pytest.raises(ValueError, match="method"):
        T.detrend(p, method="boxcar")
    with pytest.raises(ValueError, match="k: expected"):
        p.decimate(0)
    with pytest.raises(ValueError, match="profile"):
        T.roughness(np.zeros(10))


def test_seed_profile_unknown_surface_or_lane():
    with pytest.raises(ValueError, match="surface: expected one of"):
        T.seed_profile("gravel", "left")
    with pytest.raises(ValueError, match="lane: expected one of .* soft trailer lane is 'center'"):
        T.seed_profile("soft", "trailer")
    with pytest.raises(ValueError, match="lane"):
        T.seed_profile("hard", "middle")
    assert len(T.seed_profiles()) == 7


def test_parse_profile_csv_errors_name_row_and_column():
    from linveh.terrain.profile import parse_profile_csv
    good = "index,x_ft,z_ft,flag\n" + "".join(f"{i},{1.25 * i},{0.1 * i},\n" for i in range(6))
    x, z, f = parse_profile_csv(good, "f.csv")
    assert x.size == 6 and f == ("",) * 6
    bad = good.replace("3,3.75,0.30000000000000004,", "3,3.75,abc,")
    with pytest.raises(ValueError, match=r"f.csv: row 5, column z_ft"):
        parse_profile_csv(bad, "f.csv")
    with pytest.raises(ValueError, match=r"row 5, column flag"):
        parse_profile_csv(good.replace("3,3.75,0.30000000000000004,", "3,3.75,0.3,fixed"), "f.csv")
    with pytest.raises(ValueError, match="header"):
        parse_profile_csv(good.replace("z_ft", "z"), "f.csv")


# ----------------------------------------------------------------- detrend
def _direct_kernel(z, h, lam):
    x = np.arange(z.size) * h
    K = np.exp(-np.abs(x[:, None] - x[None, :]) / lam)
    return z - K @ z / K.sum(1)


def test_kernel_recursion_equals_direct_renormalized_convolution():
    rng = np.random.default_rng(3)
    z = np.cumsum(rng.standard_normal(300))
    y = T.detrend_heights(z, 1.25, 16.404, "kernel")
    assert np.allclose(y, _direct_kernel(z, 1.25, 16.404), atol=1e-10)


def test_detrend_removes_constant_and_interior_linear_trend():
    from linveh.terrain.detrend import METHODS
    x = np.arange(1000) * 1.25
    for m in METHODS:
        assert np.allclose(T.detrend_heights(np.full(400, 7.0), 1.25, 16.4, m), 0, atol=1e-12)
    y = T.detrend_heights(3.0 - 0.05 * x, 1.25, 16.4, "kernel")
    # interior: exact; the end effect decays like (1 + d/λ) exp(-d/λ)
    assert np.allclose(y[400:-400], 0, atol=1e-9)
    assert abs(y[100]) < 0.05 * 16.4 * (1 + 125 / 16.4) * math.exp(-125 / 16.4)
    # at the first point the one-sided kernel leaves ≈ slope·λ (end contamination)
    assert y[0] == pytest.approx(0.05 * 16.4, rel=0.05)


def test_discrete_forms_interior_relations():
    """cascade = kernel in the interior; average = c·kernel with c = (1+a)/2 (exact)."""
    rng = np.random.default_rng(4)
    z = np.cumsum(rng.standard_normal(3000))
    h, lam = 1.25, 16.404
    yk = T.detrend_heights(z, h, lam, "kernel")
    yc = T.detrend_heights(z, h, lam, "cascade")
    ya = T.detrend_heights(z, h, lam, "average")
    a = math.exp(-h / lam)
    s = slice(1000, 2000)
    assert np.allclose(yc[s], yk[s], atol=1e-8)
    assert np.allclose(ya[s], 0.5 * (1 + a) * yk[s], atol=1e-8)


@pytest.mark.parametrize("method", ["kernel", "average"])
def test_sine_response_matches_highpass_gain(method):
    h, lam, f = 0.5, 16.404, 0.013
    x = np.arange(20000) * h
    y = T.detrend_heights(np.cos(2 * np.pi * f * x), h, lam, method)
    g = T.highpass_gain(f, lam, spacing_ft=h, method=method)
    mid = slice(5000, 15000)
    assert np.max(np.abs(y[mid] - g * np.cos(2 * np.pi * f * x[mid]))) < 1e-9
    # the discrete kernel response tends to the continuous one
    assert T.highpass_gain(f, lam, spacing_ft=h, method="kernel") == pytest.approx(
        T.highpass_gain(f, lam), rel=1e-3)


def test_equation_2_from_the_continuous_response():
    from scipy.integrate import quad
    C, lam = 2.38e-4, 16.404
    var = quad(lambda w: C / w ** 2 * T.highpass_gain(w, lam) ** 2, 0, np.inf, limit=200)[0]
    assert var == pytest.approx(T.variance_from_C(C, lam), rel=1e-6)
    assert T.C_from_variance(0.1389 ** 2, lam) == pytest.approx(0.000238, rel=0.005)  # REFERENCE.md check


# ----------------------------------------------------------------- random profiles
def test_random_profile_reestimates_C_over_20_seeds():
    C = 2.32e-4
    est = [T.roughness(T.random_profile(C, 2000.0, 0.5, seed=s)).C_ft for s in range(20)]
    assert np.mean(est) == pytest.approx(C, rel=0.05)
    p = T.random_profile(C, 2000.0, 0.5, seed=0)
    assert p.n == 4001 and p.length_ft == 2000.0


def test_random_profile_psd_level():
    """Welch PSD of the raw walk: P(Ω)·Ω² ≈ C at low-to-mid frequency (before aliasing)."""
    C, h = 1.0e-4, 0.25
    vals = []
    for s in range(8):
        p = T.random_profile(C, 4000.0, h, seed=100 + s)
        sp = T.psd(p, nperseg=4096)
        m = (sp.f > 0.05) & (sp.f < 0.3)
        vals.append(np.median(sp.psd[m] * sp.f[m] ** 2))
    assert np.mean(vals) == pytest.approx(C, rel=0.1)


@pytest.mark.parametrize("gamma", [0.6, -0.4, 0.0])
def test_random_profile_two_track_coherence(gamma):
    rhos, cos = [], []
    for s in range(20):
        left, right = T.random_profile(2.32e-4, 2000.0, 0.5, seed=s, coherence=gamma)
        cs = T.cross_spectrum(T.detrend(left), T.detrend(right), nperseg=400)
        m = (cs.f > 0.02) & (cs.f < 0.5)
        rhos.append(cs.rho)
        cos.append(np.mean(cs.co[m]))
    assert np.mean(rhos) == pytest.approx(gamma, abs=0.05)
    assert np.mean(cos) == pytest.approx(gamma, abs=0.05)


@pytest.mark.parametrize("kw, match", [
    (dict(C_ft=0, length_ft=100, spacing_ft=1), "C_ft"),
    (dict(C_ft=1e-4, length_ft=100, spacing_ft=0), "spacing_ft"),
    (dict(C_ft=1e-4, length_ft=2, spacing_ft=1), "length_ft"),
    (dict(C_ft=1e-4, length_ft=100, spacing_ft=1, coherence=1.5), "coherence"),
])
def test_random_profile_bad_input(kw, match):
    with pytest.raises(ValueError, match=match):
        T.random_profile(**kw)


# ----------------------------------------------------------------- spectra
def test_psd_parseval_and_periodic_peak():
    h = 5 / 12
    x = np.arange(720) * h
    rng = np.random.default_rng(5)
    z = 0.02 * np.sin(2 * np.pi * 0.25 * x) + 0.005 * rng.standard_normal(x.size)
    p = prof(z, h)
    sp = T.psd(p)
    assert sp.f[np.argmax(sp.psd)] == pytest.approx(0.25, abs=1 / 300)
    # Parseval for the windowed record: ∫ PSD = Σ (w (z - mean))² / Σ w²
    from scipy.signal import get_window
    w = get_window("hamming", z.size)
    wms = np.sum((w * (z - z.mean())) ** 2) / np.sum(w ** 2)
    assert sp.rms() ** 2 == pytest.approx(wms, rel=1e-3)
    ex = T.psd(p, window="exponential")   # boxcar periodogram, smoothed: area ≈ variance
    assert ex.rms() ** 2 == pytest.approx(np.var(z), rel=0.02)
    assert ex.f[np.argmax(ex.psd)] == pytest.approx(0.25, abs=2 / 300)
    assert sp.units == "ft^2/(cycle/ft)" and sp.f_units == "cycle/ft"
    with pytest.raises(ValueError, match="window"):
        T.psd(p, window="hann")


def test_cross_spectrum_identical_and_shifted():
    rng = np.random.default_rng(6)
    z = np.cumsum(rng.standard_normal(600))
    a = T.detrend(prof(z))
    cs = T.cross_spectrum(a, a)
    assert cs.rho == pytest.approx(1.0) and np.allclose(cs.co, 1) and np.allclose(cs.quad, 0)
    b = prof(-a.z_ft)
    assert T.cross_spectrum(a, b).rho == pytest.approx(-1.0)
    with pytest.raises(ValueError, match="b: expected"):
        T.cross_spectrum(a, prof(z[:500]))


def test_apd_of_profile():
    rng = np.random.default_rng(7)
    p = prof(0.03 * rng.standard_normal(5000))
    a = T.apd(p)
    assert a.units == "ft" and a.std == pytest.approx(0.03, rel=0.03)


# ----------------------------------------------------------------- ISO 8608
def test_iso8608_conversion_and_classes():
    assert T.C_to_Gd(2.32e-4) == pytest.approx(0.3048 * 2.32e-4 / 0.01)
    assert T.Gd_to_C(T.C_to_Gd(1.23e-5)) == pytest.approx(1.23e-5)
    assert T.iso8608_class(2.32e-4) == "E"          # seed soft surface
    assert T.iso8608_class(1.4e-5) == "C"           # seed hard centre 300 ft
    # the geometric mean of each class is in that class; the limits are ×2 either side
    for c, (lo, gm, hi) in T.ISO8608_CLASSES.items():
        assert T.iso8608_class(T.Gd_to_C(gm)) == c
    assert T.iso8608_class(T.Gd_to_C(32e-6)) == "B" and T.iso8608_class(T.Gd_to_C(31.9e-6)) == "A"
    p = T.random_profile(T.Gd_to_C(256e-6), 3000.0, 0.5, seed=1)
    assert T.iso8608_class(p) == "C"
    with pytest.raises(ValueError, match="C_ft"):
        T.C_to_Gd(-1)


def test_cross_spectrum_plot_axes_have_units():
    rng = np.random.default_rng(8)
    a = prof(np.cumsum(rng.standard_normal(300)))
    b = prof(a.z_ft + rng.standard_normal(300))
    ax = T.cross_spectrum(T.detrend(a), T.detrend(b)).plot()
    assert "cycle/ft" in ax.get_xlabel() and "dimensionless" in ax.get_ylabel()
