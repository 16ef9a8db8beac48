"""Random profiles with the seed's spectrum P(Ω) = CΩ⁻².

The heights are a random walk: ``z_0 = 0``, ``z_k = z_{k−1} + σ·e_k`` with
independent standard normal ``e_k`` and ``σ = π·sqrt(2·C·Δ)`` (Δ = spacing).
This is exactly the sampled Brownian motion whose one-sided PSD is CΩ⁻²
(ft²/(cycle/ft), Ω in cycles/ft) -- the spatial form of the seed's Table E-1
input, Gaussian numbers integrated (σ_v = 2π·sqrt(C·V/(2·DT))). Between the
samples the continuous process is the straight-line profile the seed's MIMIC
simulation used. Being samples, the discrete spectrum is the aliased sum
``Σ_k C/(Ω + k/Δ)²`` = ``C·(πΔ)²/sin²(πΩΔ)``: equal to CΩ⁻² at low Ω and
(π/2)² ≈ 2.47 times it at the Nyquist frequency 1/(2Δ).

Two tracks (``coherence=γ``): the right track's increments are
``γ·e_left + sqrt(1 − γ²)·e_indep``, so both tracks have the same CΩ⁻² spectrum,
their coherency (normalized co-spectrum) is γ at every frequency, the
quadrature spectrum is zero and the magnitude-squared coherence is γ².
"""

from __future__ import annotations

import math

import numpy as np

from linveh._validate import ArgumentError, fmt, number, positive, rng as as_rng, roughness_C, sample_count
from .profile import MIN_POINTS, Profile

__all__ = ["random_profile"]


def random_profile(C_ft, length_ft, spacing_ft, seed=None, coherence=None):
    """One random track, or a left/right pair with a given coherence, with P(Ω) = CΩ⁻².

    Parameters
    ----------
    C_ft : float
        Roughness coefficient C, ft, 1e-9 to 1 ft.
    length_ft : float
        Length of the trace, ft; the trace has ``floor(length_ft/spacing_ft) + 1`` points,
        at most 2,000,000 (``linveh._validate.MAX_SAMPLES``).
    spacing_ft : float
        Sample spacing, ft (> 0).
    seed : int, numpy.random.Generator or None
        Random seed or generator (None: fresh entropy).
    coherence : float or None
        None: one track. A constant γ in [−1, 1]: two tracks (left, right) whose
        coherency is γ at every spatial frequency (see the module docstring).

    Returns
    -------
    Profile or (Profile, Profile)
        Heights in ft, starting at 0; ``source`` records C, the seed and γ.
    """

    C = roughness_C(C_ft, "C_ft")
    L = positive(length_ft, "length_ft", "ft")
    h = positive(spacing_ft, "spacing_ft", "ft")
    sample_count(L / h + 1, "length_ft", f"points at spacing {fmt(h)} ft")
    n = int(math.floor(L / h + 1e-9)) + 1
    if n < MIN_POINTS:
        raise ArgumentError(f"length_ft: {fmt(L)} ft at spacing {fmt(h)} ft gives {n} points, "
                            f"expected at least {MIN_POINTS}")
    if coherence is not None:
        g = number(coherence, "coherence", "", -1.0, 1.0, what="a constant in [-1, 1] or None")
    rng = as_rng(seed, "seed")
    sigma = math.pi * math.sqrt(2.0 * C * h)
    src = f"random_profile(C_ft={C:g}, length_ft={L:g}, spacing_ft={h:g}, seed={fmt(seed)}"

    def walk(e):
        return np.concatenate([[0.0], np.cumsum(sigma * e)])

    e1 = rng.standard_normal(n - 1)
    if coherence is None:
        return Profile(z_ft=walk(e1), spacing_ft=h, surface="random", lane=None,
                       source=src + ")", name="random")
    e2 = g * e1 + math.sqrt(max(0.0, 1.0 - g * g)) * rng.standard_normal(n - 1)
    src += f", coherence={g:g})"
    return (Profile(z_ft=walk(e1), spacing_ft=h, surface="random", lane="left", source=src,
                    name="random_left"),
            Profile(z_ft=walk(e2), spacing_ft=h, surface="random", lane="right", source=src,
                    name="random_right"))
