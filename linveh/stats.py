"""Statistics of sampled series shared by terrain, simulations and measurements.

One statistics path for model output and measurement, so that they are
compared alike (see ``ARCHITECTURE.md``):

* :func:`welch_psd` -- one-sided power spectral density (Welch, Hamming window
  by default) returned as a :class:`Spectrum`;
* :func:`apd` -- amplitude probability distribution (density and cumulative
  probability) with its Gaussian reference, returned as an :class:`APD`;
* :func:`band_rms` -- RMS in a frequency band from a one-sided PSD;
* :func:`third_octave_bands` -- base-10 one-third-octave bands.

Units: the functions are unit-agnostic. For a time series sampled at ``fs`` Hz
in units ``u`` the PSD is in u²/Hz; for a spatial series (a profile) with ``fs``
in samples/ft the PSD is in ft²/(cycle/ft). Pass ``units`` and ``f_units`` so the
result carries them to its plots.

The module is meant to be extended (e.g. a constant-Q scan emulation returning
a :class:`Spectrum`): new estimators should return the same result classes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from linveh._validate import MAX_SAMPLES, finite_1d as as_finite_1d, fmt, positive

__all__ = ["Spectrum", "APD", "welch_psd", "apd", "band_rms", "third_octave_bands",
           "as_finite_1d"]


def band_rms(f, psd, band=None):
    """RMS of the part of a signal inside a frequency band, from its one-sided PSD.

    The PSD is integrated with the trapezoidal rule; band edges that fall between
    frequency points are handled by linear interpolation of the PSD.

    Parameters
    ----------
    f : array_like
        Frequencies, increasing (Hz, or cycles/ft for profiles).
    psd : array_like
        One-sided PSD at ``f`` (units²/Hz or ft²/(cycle/ft)).
    band : (float, float) or None
        ``(f_lo, f_hi)`` in the units of ``f``; None integrates over all of ``f``.

    Returns
    -------
    float
        RMS in the units of the signal (square root of the integrated PSD).
    """
    f = as_finite_1d(f, "f")
    p = as_finite_1d(psd, "psd")
    if p.shape != f.shape:
        raise ValueError(f"psd: expected the shape of f {f.shape}, got {p.shape}")
    if np.any(np.diff(f) <= 0):
        raise ValueError("f: expected strictly increasing frequencies")
    if band is None:
        lo, hi = f[0], f[-1]
    else:
        try:
            lo, hi = (float(band[0]), float(band[1]))
        except (TypeError, ValueError, IndexError):
            raise ValueError(f"band: expected (f_lo, f_hi), got {band!r}") from None
        if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
            raise ValueError(f"band: expected finite f_lo < f_hi, got {band!r}")
        lo, hi = max(lo, f[0]), min(hi, f[-1])
        if hi <= lo:
            return 0.0
    inner = (f > lo) & (f < hi)
    ff = np.concatenate([[lo], f[inner], [hi]])
    pp = np.concatenate([[np.interp(lo, f, p)], p[inner], [np.interp(hi, f, p)]])
    return float(np.sqrt(max(np.trapezoid(pp, ff), 0.0)))


@dataclass
class Spectrum:
    """A one-sided power spectral density.

    Attributes
    ----------
    f : ndarray
        Frequencies (``f_units``: Hz, or cycle/ft for profiles).
    psd : ndarray
        One-sided PSD (``units``, e.g. ``"g^2/Hz"`` or ``"ft^2/(cycle/ft)"``);
        ``∫ psd df`` over 0..Nyquist is the mean square.
    units : str
        Units of ``psd``.
    f_units : str
        Units of ``f``.
    label : str
        Legend label.
    meta : dict
        Estimator settings (window, nperseg, number of averages, ...).
    """

    f: np.ndarray
    psd: np.ndarray
    units: str = "units^2/Hz"
    f_units: str = "Hz"
    label: str = ""
    meta: dict = field(default_factory=dict)

    def rms(self, band=None):
        """RMS in ``band`` = (lo, hi) in ``f_units`` (all frequencies if None), signal units."""
        return band_rms(self.f, self.psd, band)

    def plot(self, ax=None, **kwargs):
        """Log-log plot of the PSD (positive frequencies) with labelled axes; returns ``ax``."""
        if ax is None:
            from matplotlib.figure import Figure
            ax = Figure(figsize=(6, 4)).subplots()
        m = (self.f > 0) & (self.psd > 0)
        kwargs.setdefault("label", self.label or None)
        ax.loglog(self.f[m], self.psd[m], **kwargs)
        ax.set_xlabel(f"frequency ({self.f_units})")
        ax.set_ylabel(f"PSD ({self.units})")
        ax.grid(True, which="both", alpha=0.3)
        return ax


def welch_psd(x, fs, nperseg=None, window="hamming", detrend="constant", noverlap=None,
              units="units^2/Hz", f_units="Hz", label=""):
    """One-sided power spectral density by Welch's method.

    Parameters
    ----------
    x : array_like
        Samples (any unit u), finite, at least 8 of them.
    fs : float
        Sampling rate: Hz for time series (PSD in u²/Hz), samples/ft for profiles
        (PSD in u²/(cycle/ft)).
    nperseg : int or None
        Segment length in samples; None uses the whole record (one segment: a
        windowed periodogram with the finest resolution ``fs/len(x)``).
    window : str or tuple
        Data window passed to :func:`scipy.signal.get_window`; ``"hamming"`` as in
        the seed's digital PSDs.
    detrend : {"constant", "linear", False}
        Per-segment detrending (mean removal by default).
    noverlap : int or None
        Overlap in samples; None = half a segment.
    units, f_units, label : str
        Carried into the :class:`Spectrum`.

    Returns
    -------
    Spectrum
        ``psd`` scaled as a density (the window's power is compensated), so that
        ``∫ psd df`` estimates the mean square of the (detrended) signal.
    """
    from scipy import signal

    x = as_finite_1d(x, "x", min_len=8)
    fs = positive(fs, "fs")
    if nperseg is None:
        nperseg = x.size
    try:
        nperseg = int(nperseg)
    except (TypeError, ValueError):
        raise ValueError(f"nperseg: expected an integer number of samples, got {nperseg!r}") from None
    if not 8 <= nperseg <= x.size:
        raise ValueError(f"nperseg: expected 8 <= nperseg <= len(x) = {x.size}, got {nperseg}")
    if detrend not in ("constant", "linear", False):
        raise ValueError(f"detrend: expected 'constant', 'linear' or False, got {detrend!r}")
    try:
        f, p = signal.welch(x, fs=fs, window=window, nperseg=nperseg, noverlap=noverlap,
                            detrend=detrend, return_onesided=True, scaling="density")
    except ValueError as exc:
        raise ValueError(f"window/noverlap: {exc}") from None
    nseg = 1 if nperseg == x.size else None
    meta = dict(window=window, nperseg=nperseg, fs=fs, detrend=detrend,
                noverlap=nperseg // 2 if noverlap is None else noverlap, n=x.size,
                df=fs / nperseg, segments=nseg)
    return Spectrum(f=f, psd=p, units=units, f_units=f_units, label=label, meta=meta)


@dataclass
class APD:
    """Amplitude probability distribution of a series and its Gaussian reference.

    Attributes
    ----------
    levels : ndarray
        Bin centres (signal units, ``units``).
    edges : ndarray
        Bin edges (signal units).
    density : ndarray
        Probability density per bin (1/units); ``sum(density*diff(edges)) = 1``.
    cumulative : ndarray
        Empirical probability that the signal is below each *upper bin edge*
        (``edges[1:]``).
    gaussian_density : ndarray
        Normal density with the sample mean and standard deviation at ``levels``.
    gaussian_cumulative : ndarray
        Normal cumulative probability at ``edges[1:]``.
    mean, std : float
        Sample mean and standard deviation (1/N), signal units.
    n : int
        Number of samples.
    units : str
        Signal units.
    """

    levels: np.ndarray
    edges: np.ndarray
    density: np.ndarray
    cumulative: np.ndarray
    gaussian_density: np.ndarray
    gaussian_cumulative: np.ndarray
    mean: float
    std: float
    n: int
    units: str = "units"
    label: str = ""

    def plot(self, ax=None, normal_axes=True, **kwargs):
        """Plot the APD and its Gaussian reference; returns ``ax``.

        With ``normal_axes`` (default) the cumulative probability is drawn on
        normal-probability axes: the y coordinate is ``scipy.stats.norm.ppf(P)``
        (ticks labelled with P), on which the Gaussian is a straight line.
        Otherwise the probability density is drawn on a linear scale.
        """
        from scipy.stats import norm
        if ax is None:
            from matplotlib.figure import Figure
            ax = Figure(figsize=(6, 4)).subplots()
        upper = self.edges[1:]
        kwargs.setdefault("label", self.label or "data")
        if normal_axes:
            m = (self.cumulative > 0) & (self.cumulative < 1)
            ax.plot(upper[m], norm.ppf(self.cumulative[m]), "o", ms=3, **kwargs)
            ax.plot(upper, norm.ppf(np.clip(self.gaussian_cumulative, 1e-12, 1 - 1e-12)), "-",
                    label="Gaussian (same mean, std)")
            probs = np.array([0.001, 0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99, 0.999])
            ax.set_yticks(norm.ppf(probs))
            ax.set_yticklabels([f"{p:g}" for p in probs])
            ax.set_ylim(norm.ppf(0.0005), norm.ppf(0.9995))
            ax.set_ylabel("cumulative probability P(level < x) (normal-probability scale)")
        else:
            ax.step(self.levels, self.density, where="mid", **kwargs)
            ax.plot(self.levels, self.gaussian_density, "-", label="Gaussian (same mean, std)")
            ax.set_ylabel(f"probability density (1/{self.units})")
        ax.set_xlabel(f"level ({self.units})")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        return ax


def apd(x, bins=40, units="units", label=""):
    """Amplitude probability distribution with its Gaussian reference.

    Parameters
    ----------
    x : array_like
        Samples (signal units), finite, at least 2.
    bins : int or array_like
        Number of equal bins spanning ``[min(x), max(x)]``, or explicit
        increasing bin edges (signal units) that must cover every sample
        (nothing is silently dropped).
    units, label : str
        Carried into the result.

    Returns
    -------
    APD
    """
    from scipy.stats import norm

    x = as_finite_1d(x, "x")
    if np.isscalar(bins):
        try:
            nb = int(bins)
        except (TypeError, ValueError):
            raise ValueError(f"bins: expected an integer or bin edges, got {bins!r}") from None
        if not 1 <= nb <= MAX_SAMPLES:
            raise ValueError(f"bins: expected 1 to {MAX_SAMPLES} bins, got {fmt(bins)}")
        lo, hi = x.min(), x.max()
        if hi == lo:
            lo, hi = lo - 0.5, hi + 0.5
        edges = np.linspace(lo, hi, nb + 1)
    else:
        edges = as_finite_1d(bins, "bins")
        if np.any(np.diff(edges) <= 0):
            raise ValueError("bins: expected strictly increasing bin edges")
        if x.min() < edges[0] or x.max() > edges[-1]:
            raise ValueError(f"bins: edges [{edges[0]:g}, {edges[-1]:g}] do not cover the data "
                             f"range [{x.min():g}, {x.max():g}]")
    counts, edges = np.histogram(x, bins=edges)
    n = x.size
    density = counts / (n * np.diff(edges))
    cumulative = np.cumsum(counts) / n
    mean = float(x.mean())
    std = float(x.std())
    levels = 0.5 * (edges[:-1] + edges[1:])
    s = std if std > 0 else 1.0
    return APD(levels=levels, edges=edges, density=density, cumulative=cumulative,
               gaussian_density=norm.pdf(levels, mean, s),
               gaussian_cumulative=norm.cdf(edges[1:], mean, s),
               mean=mean, std=std, n=n, units=units, label=label)


def third_octave_bands(fmin, fmax):
    """Base-10 one-third-octave bands whose centre lies in ``[fmin, fmax]``.

    Centres are ``10**(k/10)`` (IEC 61260 base-10 exact mid-band frequencies),
    edges are the centre times ``10**(∓1/20)``.

    Parameters
    ----------
    fmin, fmax : float
        Frequency range (Hz, or cycles/ft), ``0 < fmin <= fmax``.

    Returns
    -------
    ndarray, shape (n, 3)
        Rows ``(f_lower, f_centre, f_upper)`` in the units of ``fmin``.
    """
    lo = positive(fmin, "fmin")
    hi = positive(fmax, "fmax")
    if hi < lo:
        raise ValueError(f"fmax: expected fmax >= fmin = {lo:g}, got {hi:g}")
    k = np.arange(np.ceil(10 * np.log10(lo) - 1e-9), np.floor(10 * np.log10(hi) + 1e-9) + 1)
    fc = 10.0 ** (k / 10.0)
    return np.column_stack([fc * 10 ** (-0.05), fc, fc * 10 ** 0.05])


# ----------------------------------------------------------------------------------------------
# constant-Q scan emulation (appended by the nonlinear-simulation helper)
# ----------------------------------------------------------------------------------------------
def _bp_gain2(f, fc, q):
    """|H|² of the 2nd-order band-pass of centre ``fc`` and quality ``q`` (unit peak gain)."""
    r = np.asarray(f, float)[None, :] / np.asarray(fc, float)[:, None]
    return (r / q) ** 2 / ((1.0 - r ** 2) ** 2 + (r / q) ** 2)


def constant_q_smooth(f, psd, f_centers=None, q=10.0, units="units^2/Hz", label=""):
    """Apply the seed's constant-Q analog scan (Appendix C) to a one-sided PSD.

    The analyzer's output at centre ``fc`` is the mean square through a
    2nd-order band-pass ``H(s) = (w_c/Q) s / (s² + (w_c/Q) s + w_c²)`` divided by
    its noise bandwidth ``B = pi fc / (2 Q)`` (Hz), i.e. the PSD weighted by
    ``|H(f; fc)|²``: ``G_Q(fc) = ∫ |H|² G df / B``. A flat PSD is unchanged;
    sharp peaks are smoothed over ~fc/Q.

    Parameters
    ----------
    f : (n,) Hz, increasing, >= 0
    psd : (n,) one-sided PSD (units²/Hz)
    f_centers : (m,) Hz, default ``f`` (positive part)
    q : float, quality factor (seed: 10)

    Returns
    -------
    Spectrum
    """
    f = as_finite_1d(f, "f")
    p = as_finite_1d(psd, "psd")
    if p.size != f.size:
        raise ValueError(f"psd: expected {f.size} values like f, got {p.size}")
    qv = positive(q, "q")
    fc = f[f > 0] if f_centers is None else as_finite_1d(f_centers, "f_centers", min_len=1)
    if np.any(fc <= 0):
        raise ValueError("f_centers: expected frequencies > 0 Hz")
    out = np.empty(fc.size)
    for i0 in range(0, fc.size, 256):          # chunks keep memory bounded
        sl = slice(i0, i0 + 256)
        g2 = _bp_gain2(f, fc[sl], qv)
        out[sl] = np.trapezoid(g2 * p[None, :], f, axis=1) / (np.pi * fc[sl] / (2.0 * qv))
    return Spectrum(f=fc, psd=out, units=units, f_units="Hz", label=label,
                    meta=dict(estimator="constant-Q scan", q=qv))


def constant_q_psd(x, fs, f_centers, q=10.0, units="units^2/Hz", label=""):
    """Constant-Q (Q = 10) analog-scan PSD of a time series (Appendix C, Figure C-5).

    Emulates the seed's analyzer: band-pass of quality ``q`` centred at each
    ``f_centers`` value, mean-square output divided by the noise bandwidth
    ``pi fc / (2 q)``. Computed through Parseval from the full-length periodogram
    (mean removed), which equals the mean square of the filtered record apart
    from the filter's start-up transient.

    Parameters
    ----------
    x : (n,) samples (any unit)
    fs : float, sample rate (Hz)
    f_centers : (m,) Hz
    q : float

    Returns
    -------
    Spectrum
    """
    import scipy.signal
    a = as_finite_1d(x, "x", min_len=8)
    fsv = positive(fs, "fs")
    f, p = scipy.signal.periodogram(a, fs=fsv, window="boxcar", detrend="constant", scaling="density")
    s = constant_q_smooth(f, p, f_centers, q, units=units, label=label)
    s.meta.update(source="periodogram", n=a.size, fs=fsv)
    return s
__all__ += ["constant_q_smooth", "constant_q_psd"]
