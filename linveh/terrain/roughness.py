"""Roughness statistics of a detrended profile: RMS, AA, their ratio and C.

The seed (NASA CR-1399, Appendix A, Equations A-1, A-2 and 2) detrends a trace
(:func:`linveh.terrain.detrend`), then computes, "for filtered profile data with
a zero mean",

* ``rms = sqrt(1/N Σ y²)`` (Equation A-1: about zero, divisor N),
* ``aa = 1/N Σ |y|`` (Equation A-2),
* their ratio (1.25 for a Gaussian; Table A-3 prints 1.24),
* ``C = 2·rms²/(π²λ)`` (Equation 2 inverted).

linveh follows those definitions literally: the mean of the detrended trace is
*not* subtracted (it is small; :class:`Roughness` reports it) and the divisor is N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .detrend import LAMBDA_SEED_FT, C_from_variance, detrend
from .profile import Profile

__all__ = ["Roughness", "roughness"]


@dataclass(frozen=True)
class Roughness:
    """Roughness statistics of one detrended (and trimmed) trace.

    Attributes
    ----------
    C_ft : float
        Roughness coefficient C (ft) of P(Ω) = CΩ⁻², from Equation 2.
    rms_ft : float
        RMS of the detrended trace about zero (ft), Equation A-1.
    aa_ft : float
        Mean absolute value (ft), Equation A-2.
    ratio : float
        ``rms_ft / aa_ft`` (dimensionless).
    mean_ft : float
        Mean of the detrended, trimmed trace (ft), for information.
    n_points : int
        Number of points in the statistics (after trimming).
    lam_ft, trim_ft : float
        Filter constant and the length dropped from each end (ft).
    method : str
        Discrete filter form (see :mod:`linveh.terrain.detrend`).
    name : str
        Profile name.
    """

    C_ft: float
    rms_ft: float
    aa_ft: float
    ratio: float
    mean_ft: float
    n_points: int
    lam_ft: float
    trim_ft: float
    method: str
    name: str = ""


def roughness(profile, lam_ft=LAMBDA_SEED_FT, trim_ft=0.0, method="kernel") -> Roughness:
    """Roughness coefficient C and the RMS, AA and RMS/AA of the detrended trace.

    Parameters
    ----------
    profile : Profile
        Raw (not yet detrended) trace, heights in ft.
    lam_ft : float
        Filter constant λ (ft), > 0; default the seed's 5 m = 16.4040 ft.
    trim_ft : float
        Length (ft) removed from each end **after** filtering (the seed: 50 ft
        for the "center 300'" of the 400 ft hard traces); must leave at least
        :data:`~linveh.terrain.profile.MIN_POINTS` points.
    method : {"kernel", "cascade", "average"}
        Discrete filter form (see :mod:`linveh.terrain.detrend`).

    Returns
    -------
    Roughness
    """
    if not isinstance(profile, Profile):
        raise ValueError(f"profile: expected a linveh.terrain.Profile, got {type(profile).__name__}")
    profile.trim(trim_ft)  # validate trim_ft before filtering (raises ValueError naming trim_ft)
    y = detrend(profile, lam_ft, method).trim(trim_ft)
    z = y.z_ft
    rms = float(np.sqrt(np.mean(z ** 2)))
    aa = float(np.mean(np.abs(z)))
    return Roughness(C_ft=C_from_variance(rms ** 2, lam_ft), rms_ft=rms, aa_ft=aa,
                     ratio=rms / aa if aa > 0 else float("nan"), mean_ft=float(z.mean()),
                     n_points=int(z.size), lam_ft=float(lam_ft), trim_ft=float(trim_ft),
                     method=method, name=profile.name)
