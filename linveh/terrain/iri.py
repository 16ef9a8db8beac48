"""International Roughness Index (ASTM E1926, Sayers 1995) of a longitudinal profile.

The IRI is the average rectified suspension velocity of the standard quarter car
("Golden Car") driven at 80 km/h along the profile, divided by the speed: a slope,
reported in m/km (= mm/m) or in/mi (1 m/km = 63.36 in/mi).

Quarter car per unit sprung mass (ASTM E1926 Section 8, Sayers' "Golden Car"):

    z̈_s = −k2 (z_s − z_u) − c (ż_s − ż_u)
    μ z̈_u = k2 (z_s − z_u) + c (ż_s − ż_u) − k1 (z_u − y)

with k1 = 653 s⁻², k2 = 63.3 s⁻², c = 6.0 s⁻¹, μ = 0.15, V = 80 km/h.

Computation (the standard's):

1. Profile heights y_i (m) at interval dx (m). The 250 mm moving average is
   applied as the slope over the base length: s_i = (y_(i+k) − y_i)/(k·dx),
   k = max(1, round(0.25 m / dx)). For dx > 0.25 m no averaging is possible
   (k = 1); the standard asks for dx ≤ 0.3 m (``Iri.interval_ok``).
2. The states of the quarter car in slope units, Z = (ż_s, z̈_s, ż_u, z̈_u)/V,
   driven by the slope held over each interval, are advanced by the exact
   transition matrix over dt = dx/V: Z_(i+1) = S·Z_i + P·s_i (S = e^(A·dt),
   P = A⁻¹(S − I)B).
3. Initialization: Z1 = Z3 = the mean slope of the first 11 m, Z2 = Z4 = 0
   (the car arrives at speed on the profile's initial grade).
4. IRI = mean over the slopes of |Z1 − Z3| (m/m) × 1000 → m/km.

linveh profiles are in feet: heights and spacing are converted to metres; the
profile is used at its own interval (no interpolation, which would add no
information and change the result slightly), as the standard's reference
program does. The seed's traces: 5 in (0.127 m, k = 2, base 0.254 m) and 15 in
(0.381 m, k = 1: longer than the standard's 0.3 m maximum; flagged).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.signal

from linveh._validate import positive

__all__ = ["iri", "Iri", "golden_car", "GOLDEN_CAR", "IRI_SPEED_M_S", "BASE_LENGTH_M", "IN_MI_PER_M_KM",
           "SETTLE_M"]

#: The standard quarter car per unit sprung mass: k1 (tire), k2 (suspension) s⁻², c s⁻¹, mu.
GOLDEN_CAR = {"k1": 653.0, "k2": 63.3, "c": 6.0, "mu": 0.15}
#: Simulated speed, m/s (80 km/h).
IRI_SPEED_M_S = 80.0 / 3.6
#: Base length of the moving average, m.
BASE_LENGTH_M = 0.25
#: Length over which the initial slope is taken, m.
INIT_LENGTH_M = 11.0
#: Largest sample interval the standard accepts, m.
MAX_INTERVAL_M = 0.3
#: in/mi per m/km (1 m/km = 1e-3 m/m = 63360e-3 in/mi).
IN_MI_PER_M_KM = 63.36
_M_PER_FT = 0.3048


def golden_car(k1=653.0, k2=63.3, c=6.0, mu=0.15):
    """State matrices (A, B) of the quarter car, states (z_s, ż_s, z_u, ż_u), input y.

    The same (A, B) drive the slope-unit states (ż_s, z̈_s, ż_u, z̈_u)/V with the
    profile slope as input (the system is linear and time invariant).
    """
    A = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-k2, -c, k2, c],
                  [0.0, 0.0, 0.0, 1.0],
                  [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])
    B = np.array([0.0, 0.0, 0.0, k1 / mu])
    return A, B


@dataclass
class Iri:
    """IRI of a profile.

    Attributes
    ----------
    m_km : float
        IRI of the whole profile, m/km.
    in_mi : float
        The same in in/mi.
    segments : list of dict
        With ``segment_ft``: one dict per segment, ``start_ft``, ``end_ft``, ``m_km``,
        ``in_mi`` (the quarter car runs continuously across segments).
    dx_m : float
        Sample interval, m.
    k : int
        Samples per moving-average base (base length k·dx).
    interval_ok : bool
        dx ≤ 0.3 m, as the standard requires.
    notes : list of str
    """

    m_km: float
    in_mi: float
    dx_m: float
    k: int
    interval_ok: bool
    segments: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    name: str = ""

    def to_frame(self):
        """The segments (or the whole profile) as a table (pandas DataFrame if installed)."""
        from linveh._frame import to_frame
        rows = self.segments or [dict(start_ft=None, end_ft=None, m_km=self.m_km, in_mi=self.in_mi)]
        return to_frame(rows)

    def __str__(self):
        return f"IRI {self.name} {self.m_km:.3f} m/km ({self.in_mi:.1f} in/mi)".replace("  ", " ")


def _heights_m(profile):
    if not hasattr(profile, "z_ft") or not hasattr(profile, "spacing_ft"):
        raise ValueError(f"profile: expected a linveh.terrain.Profile (heights in ft), got {type(profile).__name__}")
    return np.asarray(profile.z_ft, float) * _M_PER_FT, float(profile.spacing_ft) * _M_PER_FT


def _rectified_slope(y_m, dx_m, speed_m_s=IRI_SPEED_M_S):
    """|Z1 − Z3| after each slope step (m/m) and k: the standard's recursion."""
    k = max(1, int(round(BASE_LENGTH_M / dx_m)))
    A, B = golden_car(**GOLDEN_CAR)
    S = scipy.linalg.expm(A * (dx_m / speed_m_s))
    P = np.linalg.solve(A, (S - np.eye(4)) @ B)
    slopes = (y_m[k:] - y_m[:-k]) / (k * dx_m)
    i11 = int(round(INIT_LENGTH_M / dx_m))
    z0 = (y_m[i11] - y_m[0]) / (i11 * dx_m)
    # Z_(i+1) = S·Z_i + P·s_i, in the modal coordinates of S (four first-order recursions)
    lam, V = np.linalg.eig(S)
    W = np.linalg.inv(V)
    q0 = W @ np.array([z0, 0.0, z0, 0.0])
    b = W @ P
    Q = np.array([scipy.signal.lfilter([b[m]], [1.0, -lam[m]], slopes, zi=[lam[m] * q0[m]])[0]
                  for m in range(4)])
    rs = np.abs(((V[0] - V[2]) @ Q).real)                 # |Z1 − Z3| after each step
    return rs, k


#: Distance the quarter car runs on a periodic extension before the period averaged (m): its slowest
#: mode decays with e^(−ζω·t), ζω ≈ 3 s⁻¹, i.e. by e^(−15) over 110 m at 80 km/h.
SETTLE_M = 110.0


def iri(profile, segment_ft=None, speed_m_s=IRI_SPEED_M_S, periodic=False):
    """International Roughness Index (ASTM E1926) of a profile.

    Parameters
    ----------
    profile : linveh.terrain.Profile
        Longitudinal profile (heights in ft at a uniform spacing in ft), e.g.
        ``seed_profile("soft", "center")``; longer than 11 m (the initialization
        length) plus the 250 mm base.
    segment_ft : float, optional
        Also report the IRI of consecutive segments of this length (ft); the last,
        shorter segment is reported if at least half as long.
    speed_m_s : float
        Quarter-car speed (m/s); the standard's 80 km/h by default (other speeds
        give no IRI, only the same statistic at that speed).
    periodic : bool
        For records too short for the standard (an OpenCRG patch of a few metres): the
        quarter car runs on the record's periodic extension
        (:func:`linveh.terrain.periodic_extension`, end-to-end line removed) for 11 m plus
        :data:`SETTLE_M` and the IRI is the mean rectified slope over the last period (the
        periodic steady state; the period before it is reported in the notes). Not the
        standard's IRI of the record (which needs more than 11 m): an IRI of the road that
        repeats the record.

    Returns
    -------
    Iri
        ``m_km``, ``in_mi``, ``segments``, the interval, the averaging length and notes.
    """
    y, dx = _heights_m(profile)
    v = positive(speed_m_s, "speed_m_s", "m/s")
    length = dx * (y.size - 1)
    if periodic:
        return _periodic_iri(profile, y, dx, v, length)
    if length <= INIT_LENGTH_M + BASE_LENGTH_M:
        raise ValueError(f"profile: {length / _M_PER_FT:.2f} ft long; the IRI needs more than "
                         f"{(INIT_LENGTH_M + BASE_LENGTH_M) / _M_PER_FT:.2f} ft (11 m + the 250 mm base); for a "
                         f"shorter record (an OpenCRG patch) pass periodic=True (its periodic extension)")
    rs, k = _rectified_slope(y, dx, v)
    value = float(rs.mean()) * 1000.0
    notes = [f"sample interval {dx * 1000:.1f} mm, moving average over {k} interval(s) = {k * dx * 1000:.1f} mm"]
    ok = dx <= MAX_INTERVAL_M + 1e-12
    if not ok:
        notes.append(f"sample interval {dx * 1000:.1f} mm exceeds the standard's {MAX_INTERVAL_M * 1000:.0f} mm; "
                     "no 250 mm moving average possible, short waves are missed (the IRI is indicative)")
    if abs(v - IRI_SPEED_M_S) > 1e-9:
        notes.append(f"speed {v:.3f} m/s, not the standard's 80 km/h: not an IRI")
    segs = []
    if segment_ft is not None:
        seg = positive(segment_ft, "segment_ft", "ft")
        # slope i spans samples i..i+k; assign it to the segment of its start position
        x_ft = float(getattr(profile, "x0_ft", 0.0)) + np.arange(rs.size) * float(profile.spacing_ft)
        per = max(1, int(round(seg / float(profile.spacing_ft))))
        for i0 in range(0, rs.size, per):
            part = rs[i0:i0 + per]
            if part.size < per / 2 and i0 > 0:
                break
            m_km = float(part.mean()) * 1000.0
            segs.append(dict(start_ft=float(x_ft[i0]), end_ft=float(x_ft[i0] + part.size * profile.spacing_ft),
                             m_km=m_km, in_mi=m_km * IN_MI_PER_M_KM))
    return Iri(m_km=value, in_mi=value * IN_MI_PER_M_KM, dx_m=dx, k=k, interval_ok=ok, segments=segs,
               notes=notes, name=getattr(profile, "name", ""))


def _periodic_iri(profile, y, dx, v, length):
    from .profile import periodic_extension
    n = y.size - 1                                   # samples per period
    reps = int(np.ceil((INIT_LENGTH_M + BASE_LENGTH_M + SETTLE_M) / length)) + 2
    ext = periodic_extension(profile, reps)
    ye = np.asarray(ext.z_ft, float) * _M_PER_FT
    rs, k = _rectified_slope(ye, dx, v)
    last, before = float(rs[-n:].mean()) * 1000.0, float(rs[-2 * n:-n].mean()) * 1000.0
    notes = [f"sample interval {dx * 1000:.1f} mm, moving average over {k} interval(s) = {k * dx * 1000:.1f} mm",
             f"periodic: the {length:.4g} m record repeated {reps} times (end-to-end line removed); IRI over the "
             f"last period, {last:.6g} m/km (the period before: {before:.6g} m/km)"]
    ok = dx <= MAX_INTERVAL_M + 1e-12
    if not ok:
        notes.append(f"sample interval {dx * 1000:.1f} mm exceeds the standard's {MAX_INTERVAL_M * 1000:.0f} mm")
    if abs(v - IRI_SPEED_M_S) > 1e-9:
        notes.append(f"speed {v:.3f} m/s, not the standard's 80 km/h: not an IRI")
    return Iri(m_km=last, in_mi=last * IN_MI_PER_M_KM, dx_m=dx, k=k, interval_ok=ok, notes=notes,
               name=getattr(profile, "name", ""))
