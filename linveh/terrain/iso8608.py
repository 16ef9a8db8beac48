"""ISO 8608 road classes and the conversion between C and Gd(n₀).

ISO 8608 writes the one-sided displacement PSD of a road as
``Gd(n) = Gd(n₀)·(n/n₀)^(−w)`` with n in cycles/m, n₀ = 0.1 cycles/m, Gd in
m³ (= m²/(cycle/m)), and w = 2 for the classes. The seed writes
``P(Ω) = C·Ω^(−2)`` with Ω in cycles/ft, P in ft²/(cycle/ft) and C in ft. With
w = 2 both are the same spectrum when

    C_m = Gd(n₀)·n₀²,   C_m = 0.3048·C_ft,

so ``Gd(n₀) = 0.3048·C_ft / n₀² = 30.48·C_ft`` m³ (C_ft in ft). Example: the
seed's soft surface, C = 0.000232 ft, is Gd(n₀) = 7.07×10⁻³ m³ (class E); the
centre 300 ft of the hard surface, C = 0.000014 ft, is 4.3×10⁻⁴ m³ (class C).

Classes (ISO 8608 Table, Gd(n₀) in 10⁻⁶ m³, geometric mean and limits):
A 16 (< 32), B 64 (32-128), C 256 (128-512), D 1024 (512-2048),
E 4096 (2048-8192), F 16384 (8192-32768), G 65536 (32768-131072), H 262144 (> 131072).

ISO 8608 from a measurement (:func:`iso8608_fit`)
-------------------------------------------------
For a profile (or a track of an OpenCRG surface, :meth:`linveh.terrain.RoadSurface.profile`):

1. Welch's one-sided displacement PSD of the heights (m), Hann window, half overlap, a
   straight line removed from each segment, in m³ against n in cycles/m; segments of
   ``segment_m`` (default the whole record up to 50 m);
2. averaged in 1/3-octave bands (centres n₀·2^(k/3)), as ISO 8608 presents spectra;
3. the band fitted: ISO 8608's 0.011-2.83 cycle/m, narrowed to what the record resolves
   (from 2/segment, the second Welch bin, to half the Nyquist wavenumber);
4. least squares on log10 Gd against log10(n/n₀) over the bands: the free fit gives
   Gd(n₀) and the waviness w; the class fit holds w = 2 (the classes' waviness) and its
   Gd(n₀) gives the class letter;
5. the interval (95 % by default) is the t interval of the least-squares estimate from the
   bands' scatter about the fitted line (t with k − 2 degrees of freedom for the free fit,
   k − 1 for w = 2, k bands): it covers both the Welch estimate's own scatter and how far the
   spectrum is from one straight line in the band. With few segments (a 10 m record has one)
   a bootstrap over segments is not possible; the bands' scatter is.

Gd(n₀) is an extrapolation when n₀ lies outside the band (a record shorter than 20 m
resolves nothing below 0.1 cycle/m): :attr:`Iso8608Fit.extrapolated` says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.signal
import scipy.stats

from linveh._validate import ArgumentError, positive

__all__ = ["N0_CYC_M", "CLASSES", "C_to_Gd", "Gd_to_C", "iso8608_class", "iso8608_fit", "Iso8608Fit",
           "ISO_BAND_CYC_M", "class_of"]

#: The spatial-frequency range of ISO 8608's classification, cycles/m.
ISO_BAND_CYC_M = (0.011, 2.83)
#: Default longest Welch segment of :func:`iso8608_fit`, m.
MAX_SEGMENT_M = 50.0

#: Reference spatial frequency n₀, cycles/m.
N0_CYC_M = 0.1
FT_M = 0.3048
#: class -> (lower, geometric mean, upper) of Gd(n₀) in m³.
CLASSES = {c: (lo * 1e-6 if lo else 0.0, gm * 1e-6, hi * 1e-6 if hi else math.inf)
           for c, lo, gm, hi in [("A", 0, 16, 32), ("B", 32, 64, 128), ("C", 128, 256, 512),
                                 ("D", 512, 1024, 2048), ("E", 2048, 4096, 8192),
                                 ("F", 8192, 16384, 32768), ("G", 32768, 65536, 131072),
                                 ("H", 131072, 262144, None)]}


def C_to_Gd(C_ft):
    """ISO 8608 ``Gd(n₀)`` in m³ (n₀ = 0.1 cycle/m, w = 2) of a CΩ⁻² road: ``0.3048·C_ft/n₀²``.

    Parameters
    ----------
    C_ft : float
        Roughness coefficient, ft.
    """
    return FT_M * positive(C_ft, "C_ft", "ft") / N0_CYC_M ** 2


def Gd_to_C(Gd_n0_m3):
    """Roughness coefficient C in ft of an ISO 8608 road with ``Gd(n₀)`` in m³: ``Gd·n₀²/0.3048``."""
    return positive(Gd_n0_m3, "Gd_n0_m3", "m^3") * N0_CYC_M ** 2 / FT_M


def iso8608_class(x, lam_ft=None, trim_ft=0.0):
    """ISO 8608 road class (``"A"``..``"H"``) of a C value or of a profile.

    Parameters
    ----------
    x : float or Profile
        C in ft, or a raw profile whose C is estimated with
        :func:`linveh.terrain.roughness` (detrended with ``lam_ft``, ``trim_ft``
        dropped from each end).
    lam_ft : float or None
        Filter constant for a profile, ft (None: the seed's 16.4040 ft).
    trim_ft : float
        Length dropped from each end of a profile, ft.

    Returns
    -------
    str
        The class whose Gd(n₀) range contains ``C_to_Gd(C)`` (lower limit inclusive).
    """
    from .profile import Profile
    if isinstance(x, Profile):
        from .detrend import LAMBDA_SEED_FT
        from .roughness import roughness
        C = roughness(x, LAMBDA_SEED_FT if lam_ft is None else lam_ft, trim_ft).C_ft
    else:
        C = x
    return class_of(C_to_Gd(C))


def class_of(Gd_n0_m3):
    """The ISO 8608 class letter whose Gd(n₀) range (m³, lower limit inclusive) holds ``Gd_n0_m3``."""
    g = positive(Gd_n0_m3, "Gd_n0_m3", "m^3")
    for c, (lo, _, hi) in CLASSES.items():
        if lo <= g < hi:
            return c
    raise AssertionError("unreachable")


@dataclass
class Iso8608Fit:
    """ISO 8608 description of a measured profile (see the module docstring for the method).

    Attributes
    ----------
    name : str
        The profile's name.
    Gd_n0_m3 : float
        Gd(n₀) of the class fit (w = 2), m³.
    Gd_n0_interval_m3 : (float, float)
        Its interval, m³.
    iso_class : str
        The class letter of ``Gd_n0_m3``; ``class_range`` the letters of the interval's ends.
    Gd_n0_free_m3 : float
        Gd(n₀) of the free fit, m³, with ``w`` its waviness and ``w_interval``,
        ``Gd_n0_free_interval_m3`` their intervals.
    band_cyc_m : (float, float)
        The band fitted, cycles/m.
    n_cyc_m, psd_m3 : ndarray
        Welch estimate (cycles/m, m³).
    band_centres_cyc_m, band_psd_m3, band_bins : ndarray
        The 1/3-octave band means in the band fitted and how many Welch bins each holds.
    confidence : float
    segment_m : float
        Welch segment length, m; ``n_segments`` the number of (half-overlapping) segments.
    extrapolated : bool
        n₀ outside the band fitted: Gd(n₀) extrapolates the fitted line.
    notes : list of str
    """

    name: str
    Gd_n0_m3: float
    Gd_n0_interval_m3: tuple
    iso_class: str
    class_range: tuple
    Gd_n0_free_m3: float
    Gd_n0_free_interval_m3: tuple
    w: float
    w_interval: tuple
    band_cyc_m: tuple
    n_cyc_m: np.ndarray
    psd_m3: np.ndarray
    band_centres_cyc_m: np.ndarray
    band_psd_m3: np.ndarray
    band_bins: np.ndarray
    confidence: float
    segment_m: float
    n_segments: int
    extrapolated: bool
    notes: list = field(default_factory=list)

    @property
    def C_ft(self) -> float:
        """The seed's roughness C (ft) of the class fit: ``Gd_to_C(Gd_n0_m3)``."""
        return Gd_to_C(self.Gd_n0_m3)

    def to_dict(self):
        """Plain numbers (JSON)."""
        return dict(name=self.name, Gd_n0_m3=self.Gd_n0_m3, Gd_n0_interval_m3=list(self.Gd_n0_interval_m3),
                    iso_class=self.iso_class, class_range=list(self.class_range), w=self.w,
                    w_interval=list(self.w_interval), Gd_n0_free_m3=self.Gd_n0_free_m3,
                    Gd_n0_free_interval_m3=list(self.Gd_n0_free_interval_m3), band_cyc_m=list(self.band_cyc_m),
                    n_bands=int(self.band_centres_cyc_m.size), confidence=self.confidence,
                    segment_m=self.segment_m, n_segments=self.n_segments, extrapolated=self.extrapolated,
                    notes=list(self.notes))

    def __str__(self):
        lo, hi = self.Gd_n0_interval_m3
        rng = self.class_range[0] if self.class_range[0] == self.class_range[1] else "-".join(self.class_range)
        return (f"ISO 8608 {self.name}: class {self.iso_class} (interval {rng}), Gd(n0) = {self.Gd_n0_m3 * 1e6:.4g} "
                f"[{lo * 1e6:.4g}, {hi * 1e6:.4g}] 1e-6 m^3 at w = 2; free fit w = {self.w:.3g} "
                f"[{self.w_interval[0]:.3g}, {self.w_interval[1]:.3g}], Gd(n0) = {self.Gd_n0_free_m3 * 1e6:.4g} "
                f"1e-6 m^3; band {self.band_cyc_m[0]:.3g}-{self.band_cyc_m[1]:.3g} cycle/m")

    def plot(self, ax=None, classes=True):
        """Welch PSD, band means, both fitted lines and the class limits (log-log); returns the axes."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4.2))
        ax.loglog(self.n_cyc_m, self.psd_m3, color="0.6", lw=0.8, label="Welch estimate")
        ax.loglog(self.band_centres_cyc_m, self.band_psd_m3, "o", ms=4, color="C0", label="1/3-octave band means")
        n = np.geomspace(*self.band_cyc_m, 50)
        ax.loglog(n, self.Gd_n0_free_m3 * (n / N0_CYC_M) ** -self.w, color="C1",
                  label=f"fit: w = {self.w:.2f}, Gd(n0) = {self.Gd_n0_free_m3 * 1e6:.3g}e-6 m³")
        ax.loglog(n, self.Gd_n0_m3 * (n / N0_CYC_M) ** -2.0, color="C3", ls="--",
                  label=f"w = 2: class {self.iso_class}, Gd(n0) = {self.Gd_n0_m3 * 1e6:.3g}e-6 m³")
        lo, hi = self.Gd_n0_interval_m3
        ax.errorbar([N0_CYC_M], [self.Gd_n0_m3], yerr=[[self.Gd_n0_m3 - lo], [hi - self.Gd_n0_m3]], fmt="none",
                    ecolor="C3", capsize=3)
        if classes:
            nn = np.array([self.n_cyc_m[0], self.n_cyc_m[-1]])
            for c, (_, _, up) in CLASSES.items():
                if math.isfinite(up):
                    ax.loglog(nn, up * (nn / N0_CYC_M) ** -2.0, color="0.85", lw=0.6, zorder=0)
        ax.axvspan(*self.band_cyc_m, color="C0", alpha=0.06)
        ax.set_xlabel("spatial frequency n (cycle/m)")
        ax.set_ylabel("Gd(n) (m³)")
        ax.set_title(f"ISO 8608: {self.name}", fontsize=9)
        ax.legend(fontsize=7)
        return ax


def _bands(n_lo, n_hi):
    """1/3-octave bands (centre, lower, upper) centred on n₀·2^(k/3) that lie within [n_lo, n_hi]."""
    k0 = math.ceil(3 * math.log2(n_lo / N0_CYC_M) + 0.5)
    k1 = math.floor(3 * math.log2(n_hi / N0_CYC_M) - 0.5)
    k = np.arange(k0, k1 + 1)
    c = N0_CYC_M * 2.0 ** (k / 3)
    return c, c * 2 ** (-1 / 6), c * 2 ** (1 / 6)


def iso8608_fit(profile, band_cyc_m=None, segment_m=None, confidence=0.95):
    """Gd(n₀), waviness w, ISO 8608 class and their intervals of a measured profile.

    Parameters
    ----------
    profile : linveh.terrain.Profile
        Heights in ft at a uniform spacing in ft (a seed trace, a CRG track, ...).
    band_cyc_m : (float, float), optional
        Band fitted, cycles/m; default ISO 8608's 0.011-2.83 cycle/m narrowed to what the
        record resolves (2/segment to half the Nyquist wavenumber).
    segment_m : float, optional
        Welch segment length, m (default: the record, at most 50 m).
    confidence : float
        Of the intervals, in (0, 1).

    Returns
    -------
    Iso8608Fit
        With ``.plot()``.

    Raises
    ------
    linveh.ArgumentError
        Not a profile, a band outside what the record resolves or holding fewer than three
        1/3-octave bands, a bad segment or confidence.
    """
    from .profile import Profile
    if not isinstance(profile, Profile):
        raise ArgumentError(f"profile: expected a linveh.terrain.Profile, got {type(profile).__name__}")
    z = np.asarray(profile.z_ft, float) * FT_M
    dx = float(profile.spacing_ft) * FT_M
    L = dx * profile.n
    seg = min(L, MAX_SEGMENT_M) if segment_m is None else positive(segment_m, "segment_m", "m")
    nseg = int(min(profile.n, max(8, round(seg / dx))))
    seg = nseg * dx
    conf = float(confidence)
    if not 0 < conf < 1:
        raise ArgumentError(f"confidence: expected a number in (0, 1), got {confidence!r}")
    n, pxx = scipy.signal.welch(z, fs=1.0 / dx, window="hann", nperseg=nseg, noverlap=nseg // 2,
                                detrend="linear", scaling="density")
    keep = n > 0
    n, pxx = n[keep], pxx[keep]
    resolved = (2.0 / seg, 0.25 / dx)
    if band_cyc_m is None:
        band = (max(ISO_BAND_CYC_M[0], resolved[0]), min(ISO_BAND_CYC_M[1], resolved[1]))
    else:
        try:
            band = tuple(float(b) for b in band_cyc_m)
        except (TypeError, ValueError):
            raise ArgumentError(f"band_cyc_m: expected (low, high) in cycles/m, got {band_cyc_m!r}") from None
        if len(band) != 2 or not (0 < band[0] < band[1]) or not all(map(math.isfinite, band)):
            raise ArgumentError(f"band_cyc_m: expected 0 < low < high (cycles/m), got {band_cyc_m!r}")
        if band[0] < resolved[0] * (1 - 1e-9) or band[1] > resolved[1] * (1 + 1e-9):
            raise ArgumentError(f"band_cyc_m: {band[0]:.4g}-{band[1]:.4g} cycle/m; the record of {profile.name} "
                                f"({L:.4g} m, spacing {dx * 1000:.4g} mm, segments of {seg:.4g} m) resolves "
                                f"{resolved[0]:.4g} to {resolved[1]:.4g} cycle/m")
    c, lo, hi = _bands(*band)
    means, bins = [], []
    for a, b in zip(lo, hi):
        m = (n >= a) & (n < b)
        bins.append(int(m.sum()))
        means.append(float(pxx[m].mean()) if m.any() else math.nan)
    means, bins = np.array(means), np.array(bins)
    ok = bins > 0
    c, means, bins = c[ok], means[ok], bins[ok]
    k = c.size
    if k < 3 or not np.all(means > 0):
        raise ArgumentError(f"band_cyc_m: {band[0]:.4g}-{band[1]:.4g} cycle/m holds {k} 1/3-octave band(s) with "
                            f"Welch bins of {profile.name}; expected at least 3 (a longer record or a wider band)")
    x = np.log10(c / N0_CYC_M)
    y = np.log10(means)
    # free fit: y = a - w x
    A = np.column_stack([np.ones(k), -x])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    res = y - A @ coef
    s2 = float(res @ res) / (k - 2) if k > 2 else math.nan
    cov = s2 * np.linalg.inv(A.T @ A)
    t2 = scipy.stats.t.ppf(0.5 + conf / 2, k - 2)
    a, w = float(coef[0]), float(coef[1])
    ea, ew = t2 * math.sqrt(cov[0, 0]), t2 * math.sqrt(cov[1, 1])
    # class fit: w = 2
    y2 = y + 2.0 * x
    a2 = float(y2.mean())
    e2 = scipy.stats.t.ppf(0.5 + conf / 2, k - 1) * float(np.std(y2, ddof=1)) / math.sqrt(k)
    g2 = 10 ** a2
    iv = (10 ** (a2 - e2), 10 ** (a2 + e2))
    extrap = not band[0] <= N0_CYC_M <= band[1]
    notes = [f"Welch: {nseg} samples ({seg:.4g} m) per segment, Hann, half overlap, linear detrend; "
             f"{k} 1/3-octave bands in {band[0]:.4g}-{band[1]:.4g} cycle/m",
             f"interval: {conf:.0%} t interval from the bands' scatter about the fitted line"]
    if extrap:
        notes.append(f"n0 = {N0_CYC_M} cycle/m lies outside the band fitted: Gd(n0) extrapolates the fitted line")
    nsegs = 1 + max(0, (profile.n - nseg) // (nseg - nseg // 2))
    return Iso8608Fit(name=profile.name, Gd_n0_m3=g2, Gd_n0_interval_m3=iv, iso_class=class_of(g2),
                      class_range=(class_of(iv[0]), class_of(iv[1])), Gd_n0_free_m3=10 ** a,
                      Gd_n0_free_interval_m3=(10 ** (a - ea), 10 ** (a + ea)), w=w, w_interval=(w - ew, w + ew),
                      band_cyc_m=band, n_cyc_m=n, psd_m3=pxx, band_centres_cyc_m=c, band_psd_m3=means,
                      band_bins=bins, confidence=conf, segment_m=seg, n_segments=nsegs, extrapolated=extrap,
                      notes=notes)
