"""Spectra and amplitude distributions of profiles.

* :func:`psd` -- one-sided spatial PSD in ft²/(cycle/ft) (Ω in cycles/ft), with a
  Hamming data window (the seed's digital PSDs, Figures A-2, A-5) or the
  exponential spectral window (Figure A-3);
* :func:`apd` -- amplitude probability distribution and its Gaussian reference
  (Figures A-4, A-6);
* :func:`cross_spectrum` -- normalized co- and quadrature spectra of two traces
  and their correlation coefficient (Tables A-5, A-14, A-15).

These operate on the heights as given: detrend first
(:func:`linveh.terrain.detrend`) and trim the contaminated ends, as the seed did.
They share :mod:`linveh.stats` with the model outputs and measurements.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from linveh import stats
from linveh._validate import integer, positive
from .profile import Profile

__all__ = ["psd", "apd", "cross_spectrum", "CrossSpectrum", "PSD_UNITS", "F_UNITS"]

PSD_UNITS = "ft^2/(cycle/ft)"
F_UNITS = "cycle/ft"


def _profile(p, name="profile"):
    if not isinstance(p, Profile):
        raise ValueError(f"{name}: expected a linveh.terrain.Profile, got {type(p).__name__}")
    return p


def _exp_smooth(p, bins_e):
    """Smooth a one-sided spectrum with the normalized kernel e^(−|k|/bins_e), |k| <= 5·bins_e,
    renormalized over the bins that exist at the ends."""
    half = max(1, int(np.ceil(5 * bins_e)))
    k = np.arange(-half, half + 1)
    w = np.exp(-np.abs(k) / bins_e)
    num = np.convolve(p, w, mode="same")
    den = np.convolve(np.ones_like(p), w, mode="same")
    return num / den


def psd(profile, window="hamming", nperseg=None, exp_bins=2.0):
    """One-sided spatial PSD of a profile, ft²/(cycle/ft).

    Parameters
    ----------
    profile : Profile
        Trace (normally detrended and trimmed), heights in ft.
    window : {"hamming", "exponential"}
        ``"hamming"``: Welch estimate with a Hamming data window
        (:func:`linveh.stats.welch_psd`), mean removed per segment.
        ``"exponential"``: the raw periodogram of the whole trace (mean removed,
        no data window) smoothed over frequency with the normalized two-sided
        exponential spectral window ``e^(−|k|/exp_bins)`` (k in frequency bins
        of 1/(N·Δ) cycles/ft). The seed applies "the exponential window
        introduced in Reference I" to "the same Fourier series data" (Figure
        A-3); Reference I is not available, so this is linveh's reading.
    nperseg : int or None
        Welch segment length in points (``"hamming"`` only); None = the whole
        trace (resolution 1/(N·Δ) cycles/ft, as the seed's Fourier analysis).
    exp_bins : float
        Decay length of the exponential spectral window, in bins (> 0).

    Returns
    -------
    linveh.stats.Spectrum
        ``f`` in cycles/ft (0 .. 1/(2Δ)), ``psd`` in ft²/(cycle/ft);
        ``∫ psd df`` ≈ mean square of the trace about its mean.
    """
    p = _profile(profile)
    fs = p.fs_per_ft
    if window == "hamming":
        return stats.welch_psd(p.z_ft, fs, nperseg=nperseg, window="hamming", detrend="constant",
                               units=PSD_UNITS, f_units=F_UNITS, label=p.name)
    if window == "exponential":
        if nperseg is not None:
            raise ValueError("nperseg: expected None with window='exponential' (whole-trace periodogram)")
        b = positive(exp_bins, "exp_bins", "bins", hi=p.n)
        raw = stats.welch_psd(p.z_ft, fs, nperseg=None, window="boxcar", detrend="constant",
                              units=PSD_UNITS, f_units=F_UNITS, label=p.name)
        sm = raw.psd.copy()
        sm[1:] = _exp_smooth(raw.psd[1:], b)  # keep the (zero) mean bin out of the smoothing
        raw.meta.update(window="exponential spectral window", exp_bins=b)
        return stats.Spectrum(f=raw.f, psd=sm, units=PSD_UNITS, f_units=F_UNITS, label=p.name,
                              meta=raw.meta)
    raise ValueError(f"window: expected 'hamming' or 'exponential', got {window!r}")


def apd(profile, bins=40):
    """Amplitude probability distribution of a profile's heights (ft) with the Gaussian reference.

    Parameters
    ----------
    profile : Profile
        Trace (normally detrended and trimmed), heights in ft.
    bins : int or array_like
        Number of bins, or bin edges in ft (see :func:`linveh.stats.apd`).

    Returns
    -------
    linveh.stats.APD
        Levels in ft; ``.plot()`` draws it on normal-probability axes.
    """
    p = _profile(profile)
    return stats.apd(p.z_ft, bins=bins, units="ft", label=p.name)


@dataclass
class CrossSpectrum:
    """Normalized cross spectrum of two traces a and b.

    Attributes
    ----------
    f : ndarray
        Spatial frequency, cycles/ft (the zero-frequency bin is left out).
    co, quad : ndarray
        Normalized co- and quadrature spectra, ``Re G_ab / sqrt(G_aa G_bb)`` and
        ``Im G_ab / sqrt(G_aa G_bb)`` with ``G_ab = conj(A)·B`` (dimensionless,
        |co + j quad| <= 1).
    coherence : ndarray
        Magnitude-squared coherence ``co² + quad²``.
    rho : float
        Correlation coefficient of the two traces (Pearson: zero lag, means removed).
    names : tuple of str
    meta : dict
        Estimator settings.
    """

    f: np.ndarray
    co: np.ndarray
    quad: np.ndarray
    coherence: np.ndarray
    rho: float
    names: tuple = ("a", "b")
    meta: dict = field(default_factory=dict)

    def plot(self, ax=None):
        """Co- and quadrature spectra against frequency (cycles/ft); returns ``ax``."""
        if ax is None:
            from matplotlib.figure import Figure
            ax = Figure(figsize=(6, 4)).subplots()
        ax.plot(self.f, self.co, label="co-spectrum (normalized)")
        ax.plot(self.f, self.quad, label="quadrature spectrum (normalized)")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel(f"spatial frequency ({F_UNITS})")
        ax.set_ylabel("normalized cross spectral density (dimensionless)")
        ax.set_title(f"{self.names[0]} × {self.names[1]}: ρ = {self.rho:.3f}", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        return ax


_HAMMING_SPECTRAL = np.array([0.23, 0.54, 0.23])


def cross_spectrum(a, b, nperseg=None):
    """Normalized co- and quadrature spectra and the correlation coefficient of two traces.

    Parameters
    ----------
    a, b : Profile
        Two traces with the same spacing and number of points (normally
        detrended and trimmed), heights in ft.
    nperseg : int or None
        None (default): one segment, the whole trace (frequency step 1/(N·Δ)
        cycles/ft, as the seed's Tables A-14/A-15), mean removed, raw
        (cross-)periodograms smoothed over frequency by the Hamming spectral
        window (0.23, 0.54, 0.23) -- the frequency-domain form of the seed's
        "hamming window (or frequency domain filter)". Without smoothing the
        normalized one-segment cross spectrum would have magnitude 1 at every
        frequency. An integer: Welch averaging (Hamming data window, half overlap).

    Returns
    -------
    CrossSpectrum
    """
    from scipy import signal

    a = _profile(a, "a")
    b = _profile(b, "b")
    if a.n != b.n:
        raise ValueError(f"b: expected {a.n} points like a ({a.name}), got {b.n} ({b.name})")
    if abs(a.spacing_ft - b.spacing_ft) > 1e-9 * a.spacing_ft:
        raise ValueError(f"b: expected spacing {a.spacing_ft:g} ft like a, got {b.spacing_ft:g} ft")
    x, y = a.z_ft - a.z_ft.mean(), b.z_ft - b.z_ft.mean()
    rho = float(np.sum(x * y) / np.sqrt(np.sum(x * x) * np.sum(y * y)))
    fs = a.fs_per_ft
    if nperseg is None:
        X, Y = np.fft.rfft(x), np.fft.rfft(y)
        gab, gaa, gbb = np.conj(X) * Y, np.abs(X) ** 2, np.abs(Y) ** 2

        def sm(g):
            # reflect at the ends (spectrum symmetric about 0 and Nyquist)
            gp = np.concatenate([np.conj(g[1:2]), g, np.conj(g[-2:-1])])
            return np.convolve(gp, _HAMMING_SPECTRAL, mode="valid")

        gab, gaa, gbb = sm(gab), sm(gaa).real, sm(gbb).real
        f = np.fft.rfftfreq(a.n, a.spacing_ft)
        meta = dict(method="one-segment periodogram, Hamming spectral window", df=fs / a.n)
    else:
        kw = dict(fs=fs, window="hamming", nperseg=integer(nperseg, "nperseg", 8, a.n), detrend="constant")
        f, gab = signal.csd(x, y, **kw)
        _, gaa = signal.welch(x, **kw)
        _, gbb = signal.welch(y, **kw)
        meta = dict(method="Welch", nperseg=int(nperseg), df=fs / int(nperseg))
    f, gab, gaa, gbb = f[1:], gab[1:], gaa[1:], gbb[1:]
    norm = np.sqrt(gaa * gbb)
    norm = np.where(norm > 0, norm, np.inf)
    co, quad = gab.real / norm, gab.imag / norm
    return CrossSpectrum(f=f, co=co, quad=quad, coherence=co ** 2 + quad ** 2, rho=rho,
                         names=(a.name, b.name), meta=meta)
