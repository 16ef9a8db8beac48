"""Tests of linveh.stats: Welch PSD (Parseval, white-noise level), APD, band RMS, 1/3 octaves."""

import numpy as np
import pytest

from linveh import stats


def test_welch_white_noise_level_and_parseval():
    rng = np.random.default_rng(0)
    fs, sigma = 100.0, 2.0
    x = sigma * rng.standard_normal(2 ** 16)
    s = stats.welch_psd(x, fs, nperseg=1024, units="m^2/Hz")
    # one-sided white-noise level 2σ²/fs
    assert np.median(s.psd[5:-5]) == pytest.approx(2 * sigma ** 2 / fs, rel=0.05)
    # Parseval: area under the PSD = mean square
    assert s.rms() ** 2 == pytest.approx(np.mean(x ** 2), rel=0.02)
    assert s.units == "m^2/Hz" and s.meta["window"] == "hamming"


def test_welch_sine_power_in_band():
    fs = 50.0
    t = np.arange(20000) / fs
    x = 3.0 * np.sin(2 * np.pi * 4.0 * t)
    s = stats.welch_psd(x, fs, nperseg=2000)
    assert s.rms((3.5, 4.5)) == pytest.approx(3.0 / np.sqrt(2), rel=0.02)
    assert s.rms((10, 20)) < 0.01


def test_band_rms_exact_on_flat_psd_with_interpolated_edges():
    f = np.linspace(0, 10, 11)
    p = np.full_like(f, 4.0)
    assert stats.band_rms(f, p, (2.5, 6.5)) == pytest.approx(np.sqrt(16.0))
    assert stats.band_rms(f, p) == pytest.approx(np.sqrt(40.0))
    assert stats.band_rms(f, p, (20, 30)) == 0.0


def test_apd_gaussian_reference():
    rng = np.random.default_rng(1)
    x = 0.5 + 0.1 * rng.standard_normal(200000)
    a = stats.apd(x, bins=60, units="ft")
    assert np.sum(a.density * np.diff(a.edges)) == pytest.approx(1.0)
    assert a.cumulative[-1] == pytest.approx(1.0)
    assert np.max(np.abs(a.cumulative - a.gaussian_cumulative)) < 0.01
    assert a.std == pytest.approx(0.1, rel=0.01) and a.mean == pytest.approx(0.5, abs=1e-3)


def test_apd_edges_must_cover_data():
    with pytest.raises(ValueError, match="bins"):
        stats.apd([0.0, 1.0, 2.0], bins=[0.0, 1.0])


def test_third_octave_bands():
    b = stats.third_octave_bands(0.9, 110)
    assert b[0, 1] == pytest.approx(1.0) and b[-1, 1] == pytest.approx(100.0)
    assert b.shape == (21, 3)
    assert np.allclose(b[:-1, 2], b[1:, 0])
    assert np.allclose(b[:, 2] / b[:, 0], 10 ** 0.1)


@pytest.mark.parametrize("bad, match", [
    (dict(x=[1.0, np.nan] * 10, fs=1.0), "x: expected finite"),
    (dict(x=np.ones(20), fs=0.0), "fs"),
    (dict(x=np.ones(4), fs=1.0), "x: expected at least"),
    (dict(x=np.ones(20), fs=1.0, nperseg=40), "nperseg"),
])
def test_welch_bad_input(bad, match):
    with pytest.raises(ValueError, match=match):
        stats.welch_psd(**bad)


def test_plots_have_units():
    rng = np.random.default_rng(2)
    s = stats.welch_psd(rng.standard_normal(512), 10.0, units="g^2/Hz")
    ax = s.plot()
    assert "Hz" in ax.get_xlabel() and "g^2/Hz" in ax.get_ylabel()
    ax = stats.apd(rng.standard_normal(512), units="ft").plot()
    assert "ft" in ax.get_xlabel()
