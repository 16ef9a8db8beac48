"""The seed's detrending filter: profile minus its exponentially weighted average.

NASA CR-1399 (Section 2 and Appendix A) detrends each trace with "a special zero
phase shift, 6 db per octave digital filter ... essentially an exponentially
weighted filter with an exponential space constant λ", λ = 5 m = 16.4040 ft,
described in Appendix A of its Reference I (not available). Equation 2,
Var = Cπ²λ/2, holds exactly (continuous, infinite trace, P(Ω) = CΩ⁻²) when the
detrended trace is ``y = z − w * z`` with the two-sided exponential kernel
``w(s) = e^(−|s|/λ) / (2λ)``: ``W(Ω) = 1/(1 + a²)``, ``a = 2πλΩ``,
``|1 − W|² = a⁴/(1 + a²)²`` and ``∫₀^∞ CΩ⁻² |1 − W|² dΩ = Cπ²λ/2``
(see ``shared/REFERENCE.md``). Each one-sided exponential pass is a first-order
(6 dB/octave) low-pass; running it forwards and backwards makes it zero-phase.

Discrete forms (``method``), all with ``a = exp(−Δ/λ)``, Δ = spacing:

``"kernel"`` (default, linveh's reading)
    Direct convolution with the sampled kernel ``a^|i−j|``, **renormalized over
    the samples that exist**: ``smooth_i = Σ_j a^|i−j| z_j / Σ_j a^|i−j|``. In
    the interior this is the normalized discrete kernel
    ``(1−a)/(1+a)·a^|k|``, whose response is ``W(θ) = (1−a)²/(1 − 2a cos θ + a²)``
    (θ = 2πΩΔ) → ``1/(1+a²)`` as Δ/λ → 0; it passes a constant exactly and a
    linear trend exactly in the interior. At the ends the kernel becomes one-sided,
    so a trend of slope s leaves a residual ≈ −s·λ at the first point (the
    "end point contamination" the seed removes by dropping 50 ft at each end).
    Computed in O(n) by forward and backward recursions of the numerator and of
    the normalizing sum.
``"cascade"``
    First-order recursive smoother ``f_i = a f_{i−1} + (1−a) z_i`` (``f_0 = z_0``)
    run forwards, then the same run backwards over ``f`` (started at ``f_{n−1}``).
    Its interior kernel is identical to ``"kernel"``; only the ends differ.
``"average"``
    The mean of the forward and the backward first-order smoothers, each run
    over ``z`` and started at its end value: ``y = z − (f + b)/2``. Also
    zero-phase, but its discrete kernel counts the centre sample twice:
    ``h_0 = 1−a``, ``h_k = (1−a) a^|k| / 2``. Hence
    ``1 − H = c·(1 − W_kernel)`` with ``c = (1 + a)/2`` exactly: the detrended
    trace is the ``"kernel"`` one scaled by c (interior), 0.963 at 15 in and
    0.987 at 5 in spacing for λ = 5 m, and its variance is c² times Equation 2.
    linveh's investigation of the seed's Table A-4 finds that this form brings the
    soft 15 in lanes to within 1-2 % of the seed's RMS (the default form: 4 %), so
    it is linveh's most likely reading of the seed's discrete filter (see
    ``linveh.report.terrain``); it is offered for that comparison, not as the
    default, since it biases Equation 2's C low by c².
"""

from __future__ import annotations

import math

import numpy as np

from linveh._validate import positive
from linveh.stats import as_finite_1d
from .profile import Profile

__all__ = ["detrend", "detrend_heights", "highpass_gain", "METHODS", "LAMBDA_SEED_FT",
           "variance_from_C", "C_from_variance"]

#: The seed's filter constant, λ = 5 m = 16.4040 ft (Appendix A).
LAMBDA_SEED_FT = 16.4040
METHODS = ("kernel", "cascade", "average")


def _lam(lam_ft):
    return positive(lam_ft, "lam_ft", "filter constant λ, ft")


def _method(method):
    if method not in METHODS:
        raise ValueError(f"method: expected one of {METHODS}, got {method!r}")
    return method


def _smooth_first_order(z, a):
    """``f_i = a f_{i-1} + (1-a) z_i`` started at ``f_0 = z_0`` (vectorized with lfilter)."""
    from scipy.signal import lfilter
    zi = np.array([a * z[0]])  # lfilter: f_0 = (1-a) z_0 + zi = z_0
    f, _ = lfilter([1.0 - a], [1.0, -a], z, zi=zi)
    return f


def detrend_heights(z_ft, spacing_ft, lam_ft=LAMBDA_SEED_FT, method="kernel"):
    """Detrend an array of heights: ``z − smooth(z)`` (see the module docstring).

    Parameters
    ----------
    z_ft : array_like
        Heights, ft, finite, at least 3 of them.
    spacing_ft : float
        Sample spacing, ft, > 0.
    lam_ft : float
        Filter constant λ, ft, > 0 (the seed: 16.4040 ft).
    method : {"kernel", "cascade", "average"}
        Discrete form and end handling.

    Returns
    -------
    ndarray
        Detrended heights, ft, same length.
    """
    from scipy.signal import lfilter

    z = as_finite_1d(z_ft, "z_ft", min_len=3)
    h = positive(spacing_ft, "spacing_ft", "ft")
    lam = _lam(lam_ft)
    _method(method)
    a = math.exp(-h / lam)
    if method == "kernel":
        def two_sided(v):
            fwd = lfilter([1.0], [1.0, -a], v)
            bwd = lfilter([1.0], [1.0, -a], v[::-1])[::-1]
            return fwd + bwd - v
        num = two_sided(z)
        den = two_sided(np.ones_like(z))
        return z - num / den
    f = _smooth_first_order(z, a)
    if method == "cascade":
        b = _smooth_first_order(f[::-1], a)[::-1]
        return z - b
    b = _smooth_first_order(z[::-1], a)[::-1]
    return z - 0.5 * (f + b)


def detrend(profile, lam_ft=LAMBDA_SEED_FT, method="kernel"):
    """Detrend a :class:`~linveh.terrain.Profile` with the seed's exponential filter.

    Parameters
    ----------
    profile : Profile
        The trace (heights in ft).
    lam_ft : float
        Filter constant λ, ft, > 0; the seed uses 5 m = 16.4040 ft.
    method : {"kernel", "cascade", "average"}
        Discrete form and end handling (module docstring). ``"kernel"``: direct
        convolution with the kernel renormalized over the available samples.

    Returns
    -------
    Profile
        Same positions and flags, heights ``z − smooth(z)`` in ft. The first and
        last ~2λ are contaminated by the ends (trim them with ``Profile.trim`` or
        ``roughness(..., trim_ft=...)``).
    """
    if not isinstance(profile, Profile):
        raise ValueError(f"profile: expected a linveh.terrain.Profile, got {type(profile).__name__}")
    lam = _lam(lam_ft)
    y = detrend_heights(profile.z_ft, profile.spacing_ft, lam, method)
    return profile.with_heights(y, name=profile.name,
                                source=profile.source + f"; detrended (λ = {lam:g} ft, {method})")


def highpass_gain(f_cyc_ft, lam_ft=LAMBDA_SEED_FT, spacing_ft=None, method="kernel"):
    """Amplitude response ``1 − W`` of the detrending filter (real: zero phase).

    Parameters
    ----------
    f_cyc_ft : array_like
        Spatial frequency Ω, cycles/ft (>= 0).
    lam_ft : float
        Filter constant λ, ft.
    spacing_ft : float or None
        None: the continuous filter, ``1 − W = a²/(1 + a²)``, a = 2πλΩ. A spacing
        Δ (ft): the interior response of the discrete ``method`` (valid up to
        the Nyquist frequency 1/(2Δ)).
    method : {"kernel", "cascade", "average"}

    Returns
    -------
    ndarray
        Dimensionless gain; ``|gain|²`` multiplies the PSD.
    """
    lam = _lam(lam_ft)
    _method(method)
    f = np.asarray(f_cyc_ft, dtype=float)
    if spacing_ft is None:
        x = (2 * np.pi * lam * f) ** 2
        return x / (1.0 + x)
    h = positive(spacing_ft, "spacing_ft", "ft")
    a = math.exp(-h / lam)
    th = 2 * np.pi * f * h
    W = (1 - a) ** 2 / (1 - 2 * a * np.cos(th) + a * a)
    g = 1.0 - W
    if method == "average":
        g = 0.5 * (1 + a) * g
    return g


def variance_from_C(C_ft, lam_ft=LAMBDA_SEED_FT):
    """Equation 2: variance (ft²) of a CΩ⁻² profile after detrending, ``Cπ²λ/2``."""
    return float(C_ft) * np.pi ** 2 * _lam(lam_ft) / 2.0


def C_from_variance(var_ft2, lam_ft=LAMBDA_SEED_FT):
    """Equation 2 inverted: roughness coefficient ``C = 2·Var/(π²λ)`` in ft (Var in ft²)."""
    return 2.0 * float(var_ft2) / (np.pi ** 2 * _lam(lam_ft))
