"""Isolated single-point spikes of a height trace: an objective definition, for diagnosis.

A digitized trace can hold single readings that leave the terrain for one point and
return (a misread digit the repair rules did not catch, or a literal reading of a
stone). linveh keeps the seed's traces as printed; this module finds such points so
that a *diagnostic variant* with them interpolated can be compared with the seed
(:mod:`linveh.report.terrain`, Table A-2).

Definition
----------
Let ``Δ`` be the first differences of the heights and ``s`` their robust scale,
``s = 1.4826 · median|Δ − median Δ|`` (the standard deviation for Gaussian
differences, insensitive to the spikes themselves). Point ``i`` (not an end point)
is a **spike candidate** when the jumps into and out of it,
``a = z_i − z_(i−1)`` and ``b = z_i − z_(i+1)``, have the same sign (the trace goes
out and comes back) and both exceed ``k·s`` in magnitude. A candidate is an
**isolated spike** when neither neighbour is a candidate (two or more adjacent
outlying points are a feature or a step, not a single misreading, and are left
alone).

The threshold ``k`` is not chosen by eye: under the seed's road model,
P(Ω) = CΩ⁻², the heights are a random walk whose differences are independent
Gaussian with scale ``s``, so a point is a candidate with probability ``2·Q(k)²``
(Q the Gaussian upper tail). ``k`` is set so that such a trace of ``n`` points
would hold ``false_alarm`` candidates on average: ``2 (n − 2) Q(k)² = false_alarm``
(default 0.05: one false spike in twenty traces). For the seed's 721-point soft
centre trace k = 2.52.

Examples
--------
>>> import numpy as np
>>> from linveh.terrain import Profile
>>> z = np.cumsum(np.random.default_rng(0).normal(0.0, 0.01, 400))
>>> z[200] += 0.2                                     # one misread point
>>> sp = isolated_spikes(Profile(z, 5 / 12))
>>> sp.index.tolist()
[200]
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.stats import norm

from linveh._validate import positive
from .profile import Profile

__all__ = ["Spikes", "isolated_spikes", "interpolate_spikes", "spike_threshold"]

#: Scale factor of the median absolute deviation to a Gaussian standard deviation.
_MAD_TO_SIGMA = 1.4826


def spike_threshold(n_points, false_alarm=0.05) -> float:
    """Threshold ``k`` (in robust difference scales): ``2 (n − 2) Q(k)² = false_alarm``.

    Parameters
    ----------
    n_points : int
        Points of the trace (>= 3).
    false_alarm : float
        Expected number of candidates on a Gaussian random walk of ``n_points``, > 0
        and < (n − 2)/2.

    Returns
    -------
    float
    """
    n = int(n_points)
    if n < 3:
        raise ValueError(f"n_points: expected at least 3 points, got {n}")
    fa = positive(false_alarm, "false_alarm", "expected false spikes per trace")
    q = np.sqrt(fa / (2.0 * (n - 2)))
    if not q < 0.5:
        raise ValueError(f"false_alarm: expected less than {(n - 2) / 2:g} for {n} points, got {fa:g}")
    return float(norm.isf(q))


@dataclass(frozen=True)
class Spikes:
    """Isolated single-point spikes of a trace (see the module docstring).

    Attributes
    ----------
    index : ndarray of int
        Point indices of the isolated spikes.
    x_ft : ndarray
        Their positions, ft.
    excess_ft : ndarray
        Height minus the mean of the two neighbours, ft (signed).
    n_candidates : int
        Candidates before the isolation rule (adjacent candidates are not spikes).
    scale_ft : float
        Robust scale ``s`` of the first differences, ft.
    k : float
        Threshold in units of ``s``.
    false_alarm : float
        Expected false candidates on a random walk of the same length and scale.
    """

    index: np.ndarray
    x_ft: np.ndarray
    excess_ft: np.ndarray
    n_candidates: int
    scale_ft: float
    k: float
    false_alarm: float

    def __len__(self):
        return int(self.index.size)


def _check_profile(profile):
    if not isinstance(profile, Profile):
        raise ValueError(f"profile: expected a linveh.terrain.Profile, got {type(profile).__name__}")
    return profile


def isolated_spikes(profile, false_alarm=0.05) -> Spikes:
    """The isolated single-point spikes of a raw (not detrended) trace.

    Parameters
    ----------
    profile : Profile
        Heights in ft.
    false_alarm : float
        Expected false candidates on a random walk of the same length (sets ``k``,
        see :func:`spike_threshold`).

    Returns
    -------
    Spikes
    """
    p = _check_profile(profile)
    z = p.z_ft
    k = spike_threshold(z.size, false_alarm)
    d = np.diff(z)
    s = float(_MAD_TO_SIGMA * np.median(np.abs(d - np.median(d))))
    a, b = z[1:-1] - z[:-2], z[1:-1] - z[2:]
    cand = np.zeros(z.size, dtype=bool)
    if s > 0:
        cand[1:-1] = (np.sign(a) == np.sign(b)) & (np.minimum(np.abs(a), np.abs(b)) > k * s)
    iso = cand.copy()
    iso[1:] &= ~cand[:-1]
    iso[:-1] &= ~cand[1:]
    idx = np.flatnonzero(iso)
    return Spikes(index=idx, x_ft=p.x_ft[idx], excess_ft=z[idx] - 0.5 * (z[idx - 1] + z[idx + 1]),
                  n_candidates=int(cand.sum()), scale_ft=s, k=k, false_alarm=float(false_alarm))


def interpolate_spikes(profile, spikes=None, false_alarm=0.05):
    """A copy of ``profile`` with its isolated spikes replaced by the mean of their neighbours.

    Parameters
    ----------
    profile : Profile
    spikes : Spikes, optional
        From :func:`isolated_spikes` (computed with ``false_alarm`` if omitted).
    false_alarm : float

    Returns
    -------
    Profile
        Same positions; the replaced points' flags become ``"interpolated"``.
    """
    p = _check_profile(profile)
    sp = isolated_spikes(p, false_alarm) if spikes is None else spikes
    z = p.z_ft.copy()
    i = sp.index
    if i.size and (i.min() < 1 or i.max() > z.size - 2):
        raise ValueError("spikes: indices must be interior points of the profile")
    z[i] = 0.5 * (p.z_ft[i - 1] + p.z_ft[i + 1])
    q = p.with_heights(z, source=p.source + f"; {i.size} isolated spikes interpolated "
                                            f"(k = {sp.k:.2f}, false_alarm = {sp.false_alarm:g})")
    flags = list(q.flags)
    for j in i:
        flags[j] = "interpolated"
    return replace(q, flags=tuple(flags))
