"""The input spectrum of a measured profile, as a vehicle driving over it sees it.

The seed's frequency-domain method (Appendix D) drives the linear models with the
idealized P(Ω) = C·Ω⁻². A measured trace is not that: the soft course's centre
lane, for one, carries several times more short-wave content than C·Ω⁻² (report,
time-domain section). :class:`ProfileSpectrum` turns one trace, or a left/right
pair, into the elevation spectrum of the *linearly interpolated* profile, the
input that :func:`linveh.simulate` feeds the tires of the time-domain models, so
that the frequency-domain prediction on an actual profile is the linear part of
the actual-profile simulation (tested against it).

Estimate (heights in ft, Ω in cycles/ft):

* P_d(Ω), 0 < Ω ≤ Ω_N = 1/(2Δ): Welch's one-sided density of the sampled heights
  (Hann window, segments of ``segment_ft``, half overlap, a straight line removed
  from each segment), ft²/(cycle/ft); for a pair, the mean of the two tracks'
  densities and the real part of their cross density (``scipy.signal.csd``).
* Linear interpolation between samples spaced Δ is a convolution with a triangle
  of half-width Δ: the interpolated profile has the density
  ``P(Ω) = sinc⁴(ΩΔ)·P_d(fold(Ω))``, with ``fold`` mapping Ω onto [0, Ω_N] by the
  periodicity of the sampled sequence's spectrum (its images above Ω_N).
* Below the lowest resolved wavenumber 1/segment the density is continued as
  P_d(Ω₁)·(Ω₁/Ω)² (the C·Ω⁻² shape).

As an input of :func:`linveh.frequency.predict_psd` the spectrum is written as
``P(Ω) = C·Ω⁻²·|F(Ω)|²`` with C the trace's roughness coefficient (Equation 2,
:func:`~linveh.terrain.roughness`; a label: F carries the shape) and, for a pair,
the left/right coherency ``γ(Ω) = Re S_LR / ((S_LL + S_RR)/2)``. For a left-right
symmetric vehicle (the seed's truck) the mean density and this γ give the exact
bounce, pitch and roll spectra ((L+R)/2 and L−R); for an asymmetric one they are
an approximation. A single trace under a two-track vehicle means the same profile
on both tracks (γ = 1), as in :func:`linveh.simulate`.
"""

from __future__ import annotations

import numpy as np

from .._validate import positive
from .profile import Profile
from .roughness import roughness
from ..units import mph_to_ft_s
import hashlib

__all__ = ["ProfileSpectrum", "profile_spectrum", "cached_profile_spectrum", "is_profile_input",
           "DEFAULT_SEGMENT_FT"]

#: Default Welch segment (ft): resolves wavenumbers down to 1/64 cycle/ft, below the
#: seed's band (0.318 Hz at 3 mph is 0.072 cycle/ft), with 8 or more segments on 300 ft.
DEFAULT_SEGMENT_FT = 64.0


def _as_pair(profiles):
    if isinstance(profiles, Profile):
        return (profiles,)
    if isinstance(profiles, dict):
        try:
            profiles = (profiles["left"], profiles["right"])
        except KeyError:
            raise ValueError("profiles: a dict needs the keys 'left' and 'right'") from None
    if isinstance(profiles, (tuple, list)) and len(profiles) in (1, 2) and all(
            isinstance(p, Profile) for p in profiles):
        return tuple(profiles)
    raise ValueError("profiles: expected a Profile, a (left, right) pair of Profiles or "
                     f"{{'left': ..., 'right': ...}}, got {type(profiles).__name__}")


class ProfileSpectrum:
    """Elevation spectrum of a linearly interpolated trace (or a left/right pair).

    Parameters
    ----------
    profiles : Profile, (Profile, Profile) or {"left": Profile, "right": Profile}
        Raw heights (ft); a pair must share spacing and length.
    segment_ft : float
        Welch segment length (ft), default :data:`DEFAULT_SEGMENT_FT`; the whole
        trace when it is shorter.

    Attributes
    ----------
    spacing_ft : float
        Sample spacing Δ (ft).
    omega_cyc_ft : ndarray
        Welch wavenumbers (cycles/ft), 0 < Ω ≤ Ω_N.
    psd_ft3 : ndarray
        P_d(Ω), mean over the tracks, ft²/(cycle/ft).
    re_csd_ft3 : ndarray or None
        Re S_LR(Ω) of a pair, ft²/(cycle/ft).
    C_ft : float
        Roughness coefficient of the trace(s) (ft, mean of the tracks), the C label.
    n_tracks : int
        1 or 2.
    """

    def __init__(self, profiles, segment_ft=DEFAULT_SEGMENT_FT):
        from scipy import signal

        pr = _as_pair(profiles)
        seg = positive(segment_ft, "segment_ft", "ft")
        d = pr[0].spacing_ft
        if len(pr) == 2:
            a, b = pr
            if abs(a.spacing_ft - b.spacing_ft) > 1e-9 * d or a.n != b.n:
                raise ValueError(f"profiles: the right trace ({b.n} points at {b.spacing_ft:g} ft) must match "
                                 f"the left ({a.n} points at {a.spacing_ft:g} ft)")
            if abs(a.x0_ft - b.x0_ft) > 1e-6 * d:
                raise ValueError(f"profiles: the right trace starts at x = {b.x0_ft:g} ft, the left at "
                                 f"{a.x0_ft:g} ft: a pair must be surveyed at the same stations")
        n = pr[0].n
        nseg = int(min(n, max(8, round(seg / d))))
        kw = dict(fs=1.0 / d, window="hann", nperseg=nseg, noverlap=nseg // 2, detrend="linear",
                  scaling="density")
        dens = []
        for p in pr:
            f, pxx = signal.welch(np.asarray(p.z_ft, float), **kw)
            dens.append(pxx)
        keep = f > 0
        self.spacing_ft = float(d)
        self.omega_cyc_ft = f[keep]
        self.psd_ft3 = np.mean(dens, axis=0)[keep]
        self.re_csd_ft3 = None
        if len(pr) == 2:
            _, sab = signal.csd(np.asarray(pr[0].z_ft, float), np.asarray(pr[1].z_ft, float), **kw)
            self.re_csd_ft3 = np.real(sab)[keep]
        self.n_tracks = len(pr)
        self.segment_ft = nseg * d
        self.C_ft = float(np.mean([roughness(p).C_ft for p in pr]))
        self.names = tuple(p.name for p in pr)
        if not np.all(self.psd_ft3 > 0):
            raise ValueError(f"profiles: {self.names}: the trace has no height variation to analyse")

    # ------------------------------------------------------------------ spectrum
    def _fold(self, omega):
        w = np.abs(np.asarray(omega, dtype=float))
        ws = 1.0 / self.spacing_ft
        return np.abs(np.mod(w + ws / 2.0, ws) - ws / 2.0)

    def _sampled(self, values, omega_folded):
        """Log-log interpolation of a positive Welch density at folded wavenumbers, Ω⁻² below Ω₁."""
        w0 = self.omega_cyc_ft
        wf = np.atleast_1d(np.maximum(omega_folded, 1e-12))
        out = np.exp(np.interp(np.log(wf), np.log(w0), np.log(values)))
        low = wf < w0[0]
        out[low] = values[0] * (w0[0] / wf[low]) ** 2
        return out

    def psd(self, omega_cyc_ft):
        """Elevation PSD of the linearly interpolated trace (mean over tracks).

        Parameters
        ----------
        omega_cyc_ft : array_like
            Wavenumbers Ω (cycles/ft), > 0.

        Returns
        -------
        ndarray
            One-sided PSD, ft²/(cycle/ft).
        """
        w = np.asarray(omega_cyc_ft, dtype=float)
        out = np.sinc(w * self.spacing_ft) ** 4 * self._sampled(self.psd_ft3, self._fold(w)).reshape(w.shape)
        return out if out.ndim else float(out)

    def coherency(self, omega_cyc_ft):
        """Left/right coherency γ(Ω) = Re S_LR / ((S_LL + S_RR)/2), in [−1, 1]; 1 for a single trace."""
        w = np.asarray(omega_cyc_ft, dtype=float)
        if self.re_csd_ft3 is None:
            return np.ones(w.shape)
        wf = self._fold(w)
        g = np.interp(wf, self.omega_cyc_ft, self.re_csd_ft3 / self.psd_ft3)
        return np.clip(g, -1.0, 1.0)

    def input_filter(self, speed_mph=None, lag_rad_s=None):
        """The gain F(Ω) with C·Ω⁻²·|F|² = P(Ω), for :func:`linveh.frequency.predict_psd`.

        Parameters
        ----------
        speed_mph : float, optional
            Needed with ``lag_rad_s`` (the lag acts on temporal frequency 2πΩV).
        lag_rad_s : float, optional
            Corner (rad/s) of a first-order lag on the elevation (the 200 rad/s
            input filter of the seed's simulation, :mod:`linveh.nonlinear.inputs`).

        Returns
        -------
        callable
            Ω (cycles/ft) -> real gain (dimensionless).
        """
        # lag corner as a wavenumber (cycles/ft): 1/(1 + (2πΩV/ω_c)²) = 1/(1 + (Ω/Ω_c)²)
        omega_c = None
        if lag_rad_s is not None:
            v = mph_to_ft_s(positive(speed_mph, "speed_mph", "mph"))
            omega_c = positive(lag_rad_s, "lag_rad_s", "rad/s") / (2 * np.pi * v)
        C = self.C_ft

        def F(omega):
            w = np.asarray(omega, dtype=float)
            g2 = self.psd(w) * w ** 2 / C
            if omega_c is not None:
                g2 = g2 / (1.0 + (w / omega_c) ** 2)
            return np.sqrt(g2)

        F.__name__ = f"profile_spectrum({'+'.join(self.names)})"
        return F

    def __repr__(self):
        return (f"ProfileSpectrum({'+'.join(self.names)}, spacing {self.spacing_ft:g} ft, segment "
                f"{self.segment_ft:g} ft, C {self.C_ft:.3g} ft)")


def profile_spectrum(profiles, segment_ft=DEFAULT_SEGMENT_FT) -> ProfileSpectrum:
    """:class:`ProfileSpectrum` of a trace or a left/right pair (see the module docstring)."""
    return ProfileSpectrum(profiles, segment_ft)


_CACHE: dict = {}


def cached_profile_spectrum(profiles, segment_ft=DEFAULT_SEGMENT_FT) -> ProfileSpectrum:
    """:func:`profile_spectrum`, memoized on the traces' contents (heights, spacing) and ``segment_ft``.

    The workbench predicts the same profile surfaces many times; the key is built from
    the height bytes (not object identity), so a changed or new trace is never served
    a stale spectrum.
    """
    pr = _as_pair(profiles)
    h = hashlib.blake2b(digest_size=16)
    for p in pr:
        h.update(np.float64(p.spacing_ft).tobytes())
        h.update(np.ascontiguousarray(p.z_ft, dtype=float).tobytes())
    key = (h.hexdigest(), len(pr), float(segment_ft), tuple(p.name for p in pr))
    sp = _CACHE.get(key)
    if sp is None:
        sp = ProfileSpectrum(pr, segment_ft)
        if len(_CACHE) >= 64:
            _CACHE.clear()
        _CACHE[key] = sp
    return sp


def is_profile_input(x) -> bool:
    """Whether ``x`` is a Profile, a (left, right) pair of Profiles or a {'left', 'right'} dict of them."""
    try:
        _as_pair(x)
    except ValueError:
        return False
    return True
