"""Road inputs in the frequency domain: elevation PSD and the tires' cross-spectral matrix.

The seed (NASA CR-1399, Appendix D) drives its linear models with the idealized
road spectrum of Equation 1, P(Ω) = C·Ω⁻² (one-sided, Ω in cycles/ft, C in ft).
At a speed V (ft/s) the temporal one-sided PSD of the elevation under a tire is

    G(f) = C·V / f²   ft²/Hz   (= 144·C·V/f² in²/Hz),

so the road *velocity* is white with one-sided level 4π²·C·V (ft/s)²/Hz.

For several tires the input is the Hermitian cross-spectral matrix

    S_u(f)[i, j] = G(f) · F(Ω)·F(Ω)* · Γ_ij(Ω) · exp(−j·2πf·(τ_i − τ_j)),

where

* τ_i = x_i / V is the time the tire's track takes to reach tire i, x_i being its
  distance behind the front axle (``VehicleStructure.tire_x_in``): a rear tire sees
  its front tire's profile delayed by wheelbase/V (the seed's "time lag");
* Γ_ij = 1 for two tires on the same track (same ``tire_y_in``), and γ(Ω) (the
  left/right *coherency*, i.e. the normalized cross-spectrum S_LR/√(S_LL·S_RR),
  a correlation coefficient in [−1, 1] when real) for a tire on the left track
  (larger y) and one on the right track; γ* the other way round, so S_u is Hermitian;
  with more than two tracks (distinct ``tire_y_in``) the same γ joins every pair of
  tracks, from the left one of the pair to the right one;
* Ω = f / V (cycles/ft) is the wavenumber at which wavenumber-dependent
  quantities (γ, and the optional ``input_filter`` gain F, e.g. tire envelopment)
  are evaluated.

Convention for the cross-spectrum: S_ij = E[Z_i·Z_j*], with Z_i the Fourier
transform of the elevation under tire i, so that the output cross-spectral matrix
is S_y = H·S_u·Hᴴ for Y = H·Z. For a left-right symmetric vehicle only Re γ
matters (bounce and pitch see (L+R)/2, roll sees L−R).
"""

from __future__ import annotations

import numbers

import numpy as np

from ._validate import (ArgumentError, ArgumentTypeError, C_FT_LIMITS, FREQ_HZ_LIMITS, SPEED_MPH_LIMITS, fmt,
                        positive_array)
from .units import IN_PER_FT, mph_to_ft_s

__all__ = ["elevation_psd_in2", "tire_tracks", "coherence_function", "input_csd", "sorted_unique"]


def elevation_psd_in2(C_ft, speed_mph, f_hz):
    """One-sided temporal PSD of road elevation under one tire, G(f) = 144·C·V/f².

    Parameters
    ----------
    C_ft : float
        Roughness coefficient C of P(Ω) = C·Ω⁻² (ft; the seed's unit), 1e-9 to 1 ft.
    speed_mph : float
        Vehicle speed (mph), 0.1 to 200 mph.
    f_hz : array_like
        Temporal frequencies (Hz), 1e-3 to 1e4 Hz.

    Returns
    -------
    ndarray
        G(f) in in²/Hz, same shape as ``f_hz``.
    """
    C = positive_array(C_ft, "C_ft", "ft", C_FT_LIMITS)
    v = mph_to_ft_s(positive_array(speed_mph, "speed_mph", "mph", SPEED_MPH_LIMITS))
    f = positive_array(f_hz, "f_hz", "Hz", FREQ_HZ_LIMITS)
    return C * v / f ** 2 * IN_PER_FT ** 2


def sorted_unique(a):
    """The sorted distinct values of ``a`` (flattened; finite numbers), as ``np.unique(a)``.

    ``np.unique`` imports ``numpy.ma`` on its first call (~30-50 ms of a cold ``linveh predict``);
    this is its sort-and-mask without that import.
    """
    r = np.sort(np.asarray(a).ravel())
    return r[np.concatenate(([True], r[1:] != r[:-1]))] if r.size else r


def tire_tracks(tire_y_in):
    """Group tires into tracks by lateral position.

    Parameters
    ----------
    tire_y_in : array_like
        Lateral position of each tire (in, + left).

    Returns
    -------
    ndarray of int
        Track index of each tire, 0 for the left-most track (largest y).
    """
    y = np.asarray(tire_y_in, dtype=float).ravel()
    levels = sorted_unique(np.round(y, 6))[::-1]          # left (largest y) first
    return np.array([int(np.flatnonzero(levels == round(v, 6))[0]) for v in y])


def _check_gamma(g, what):
    try:
        g = np.asarray(g)
        if g.dtype.kind not in "iufc":
            raise TypeError
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"coherence: {what} must be numbers in [-1, 1], got {fmt(g)}") from None
    if not np.all(np.isfinite(g)):
        raise ArgumentError(f"coherence: {what} must be finite")
    if np.iscomplexobj(g):
        bad = np.abs(g) > 1.0 + 1e-9
        expect = "|coherence| <= 1"
    else:
        bad = (g < -1.0 - 1e-12) | (g > 1.0 + 1e-12)
        expect = "a value in [-1, 1]"
    if np.any(bad):
        raise ArgumentError(f"coherence: {what} must be {expect}; got {fmt(g[bad].ravel()[:3])}")
    return g


def coherence_function(coherence):
    """Normalize the ``coherence`` argument into a callable γ(Ω).

    Parameters
    ----------
    coherence : float, complex, callable or cross-spectrum result
        * a number: a constant left/right correlation coefficient in [−1, 1]
          (complex: |γ| ≤ 1);
        * a callable of wavenumber Ω (cycles/ft, array) returning γ(Ω);
        * a :class:`linveh.terrain.CrossSpectrum` of the left (``a``) and right
          (``b``) lanes, from :func:`linveh.terrain.cross_spectrum`: γ(Ω) =
          co − j·quad (its G_ab = conj(A)·B convention turned into E[L·R*]),
          interpolated linearly in Ω; below the lowest measured wavenumber the
          first value is held, above the highest (the traces' Nyquist wavenumber,
          0.4 cycles/ft for 15 in spacing) γ = 0, the seed's assumption -- short
          waves are not measured, and are taken as uncorrelated rather than guessed.

    Returns
    -------
    callable or None
        γ(Ω) (dimensionless), or ``None`` for a coherence of exactly 0 (the seed's
        assumption; lets the caller skip cross terms).
    """
    if isinstance(coherence, (bool, np.bool_)):
        raise ArgumentTypeError("coherence: expected a number in [-1, 1], a callable of wavenumber "
                                f"(cycles/ft) or a cross-spectrum result, got {fmt(coherence)}")
    if isinstance(coherence, numbers.Number):
        g = _check_gamma(complex(coherence) if isinstance(coherence, complex) else float(coherence),
                         "the constant")
        if g == 0:
            return None
        return lambda omega, _g=g[()]: np.full(np.shape(omega), _g)
    if callable(coherence):
        def fn(omega, _c=coherence):
            g = np.asarray(_c(omega))
            if g.shape != np.shape(omega):
                g = np.broadcast_to(g, np.shape(omega))
            return _check_gamma(g, "the callable's value")
        return fn
    if not all(hasattr(coherence, a) for a in ("f", "co", "quad")):
        raise ArgumentTypeError("coherence: expected a number in [-1, 1], a callable of wavenumber "
                                "(cycles/ft) or a linveh.terrain.CrossSpectrum (attributes f, co, quad); "
                                f"got {fmt(coherence)}")
    om = np.asarray(coherence.f, dtype=float)
    # CrossSpectrum(a, b) uses G_ab = conj(A)·B; with a = left and b = right lane,
    # E[L·R*] = conj(G_ab), hence γ = co − j·quad.
    gam = _check_gamma(np.asarray(coherence.co) - 1j * np.asarray(coherence.quad),
                       "the measured coherency")
    keep = om > 0
    om, gam = om[keep], gam[keep]
    order = np.argsort(om)
    om, gam = om[order], gam[order]
    if om.size < 2:
        raise ArgumentError("coherence: the cross spectrum needs at least two wavenumbers > 0")

    def measured(omega, _om=om, _g=gam):
        w = np.asarray(omega, dtype=float)
        g = np.interp(w, _om, _g.real) + 1j * np.interp(w, _om, _g.imag)
        return np.where(w > _om[-1], 0.0, g)
    measured.__name__ = "measured cross spectrum"
    return measured


def input_csd(f_hz, speed_mph, tire_x_in, tire_y_in, coherence=0.0, input_filter=None):
    """Normalized cross-spectral matrix of the tire elevation inputs, S_u(f)/G(f).

    Parameters
    ----------
    f_hz : array_like, shape (nf,)
        Frequencies (Hz), > 0.
    speed_mph : float
        Speed (mph), > 0.
    tire_x_in : array_like, shape (nt,)
        Distance of each tire behind the front axle (in).
    tire_y_in : array_like, shape (nt,)
        Lateral position of each tire (in, + left); equal y = same track.
    coherence : float, callable or cross-spectrum result
        Left/right coherency γ (see :func:`coherence_function`); 0 = independent tracks.
    input_filter : callable, optional
        Gain F(Ω) (Ω in cycles/ft; real or complex, dimensionless) applied to every
        tire's elevation input; the matrix is multiplied by |F(Ω)|².

    Returns
    -------
    ndarray, complex, shape (nf, nt, nt)
        Hermitian at every frequency (dimensionless; multiply by G(f), in²/Hz).
    """
    f = positive_array(f_hz, "f_hz", "Hz", FREQ_HZ_LIMITS).ravel()
    v_ft_s = float(mph_to_ft_s(positive_array(speed_mph, "speed_mph", "mph", SPEED_MPH_LIMITS)))
    x = np.asarray(tire_x_in, dtype=float).ravel()
    y = np.asarray(tire_y_in, dtype=float).ravel()
    if x.shape != y.shape:
        raise ArgumentError(f"tire_x_in and tire_y_in: expected equal lengths, got {x.size} and {y.size}")
    omega = f / v_ft_s                                                     # cycles/ft
    phase = np.exp(-2j * np.pi * omega[:, None] * x[None, :] / IN_PER_FT)  # e^(−j2πf·x_i/V), (nf, nt)
    tr = tire_tracks(y)
    gam = np.broadcast_to((tr[:, None] == tr[None, :]).astype(complex), (f.size, x.size, x.size)).copy()
    gfun = coherence_function(coherence)
    if gfun is not None:
        g = np.asarray(gfun(omega), dtype=complex).reshape(f.size)
        left_of = tr[:, None] < tr[None, :]
        gam[:, left_of] = g[:, None]
        gam[:, left_of.T] = np.conj(g)[:, None]
    S = gam * phase[:, :, None] * np.conj(phase)[:, None, :]
    if input_filter is not None:
        if not callable(input_filter):
            raise ArgumentTypeError(f"input_filter: expected a callable of wavenumber (cycles/ft), "
                                    f"got {fmt(input_filter)}")
        F = np.broadcast_to(np.asarray(input_filter(omega)), omega.shape)
        if not np.all(np.isfinite(F)):
            raise ArgumentError("input_filter: returned non-finite gains")
        S *= (np.abs(F) ** 2)[:, None, None]
    return S
