"""ISO 2631-1 frequency weightings, the weighted RMS of a PSD and the comfort reactions.

The weightings as analog transfer functions (the realization of ISO 2631-1 Annex A and
ISO 8041), below the analyses that use them (:mod:`linveh.frequency`, :mod:`linveh.comfort`,
which re-exports every name of this module).

Weighting H(s) = H_h·H_l·H_t·H_s·K, ω_i = 2π f_i:

* band limiting, 2nd-order Butterworth high-pass at f1 and low-pass at f2:
  ``H_h = s² / (s² + ω1 s/Q1 + ω1²)``, ``H_l = ω2² / (s² + ω2 s/Q2 + ω2²)``, Q1 = Q2 = 1/√2;
* acceleration-velocity transition: ``H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)``;
* upward step: ``H_s = (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²) · (ω5/ω6)²``.

Parameters (Hz; ISO 8041 Table, as ISO 2631-1 Table A.1/A.2):

====  ====  ===  ====  ====  ====  ====  ====  ====  =====  ==================================
name  f1    f2   f3    f4    Q4    f5    Q5    f6    Q6     use
====  ====  ===  ====  ====  ====  ====  ====  ====  =====  ==================================
Wk    0.4   100  12.5  12.5  0.63  2.37  0.91  3.35  0.91   vertical (z), seat / feet (K = 1)
Wd    0.4   100  2     2     0.63  ∞     -     ∞     -      horizontal (x, y)
Wc    0.4   100  8     8     0.63  ∞     -     ∞     -      seat back (x)
Wb    0.4   100  16    16    0.55  2.5   0.9   4     0.95   vertical, rail (ISO 2631-4; K 1.024)
Wj    0.4   100  ∞     ∞     1     3.75  0.91  5.32  0.91   head, recumbent
====  ====  ===  ====  ====  ====  ====  ====  ====  =====  ==================================

Comfort reactions (ISO 2631-1 Annex C.2.3, overall weighted RMS in m/s², the
ranges overlap as printed): < 0.315 not uncomfortable; 0.315–0.63 a little
uncomfortable; 0.5–1 fairly uncomfortable; 0.8–1.6 uncomfortable; 1.25–2.5 very
uncomfortable; > 2 extremely uncomfortable.
"""

from __future__ import annotations

import math

import numpy as np

from ._validate import finite_1d
from .units import G_IN_S2

__all__ = ["WEIGHTINGS", "weighting", "weighted_rms", "comfort_reaction", "G_M_S2"]

#: Standard gravity, m/s² (1 g).
G_M_S2 = G_IN_S2 * 0.0254

_INF = math.inf
#: name -> (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K)
WEIGHTINGS = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0),
    "Wc": (0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0, 1.0),
    "Wb": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
    "Wj": (0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0),
}

#: ISO 2631-1 C.2.3: (lower, upper) m/s² and the reaction; the printed ranges overlap.
_REACTIONS = ((0.0, 0.315, "not uncomfortable"), (0.315, 0.63, "a little uncomfortable"),
              (0.5, 1.0, "fairly uncomfortable"), (0.8, 1.6, "uncomfortable"),
              (1.25, 2.5, "very uncomfortable"), (2.0, math.inf, "extremely uncomfortable"))


def weighting(f_hz, name="Wk"):
    """Complex frequency response of an ISO 2631-1 weighting (dimensionless).

    Parameters
    ----------
    f_hz : array_like
        Frequencies (Hz), ≥ 0.
    name : {"Wk", "Wd", "Wc", "Wb", "Wj"}
        Weighting (see the module docstring).

    Returns
    -------
    ndarray, complex
        H(j2πf); ``abs`` of it is the weighting factor of ISO 2631-1 Table 3.
    """
    if name not in WEIGHTINGS:
        raise ValueError(f"name: expected one of {sorted(WEIGHTINGS)}, got {name!r}")
    f = np.asarray(f_hz, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("f_hz: expected finite frequencies >= 0 Hz")
    f1, f2, f3, f4, q4, f5, q5, f6, q6, K = WEIGHTINGS[name]
    s = 2j * np.pi * f
    w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
    q = 1.0 / math.sqrt(2.0)
    H = s ** 2 / (s ** 2 + w1 * s / q + w1 ** 2) * w2 ** 2 / (s ** 2 + w2 * s / q + w2 ** 2)
    if math.isfinite(f4):
        w3, w4 = 2 * np.pi * f3, 2 * np.pi * f4
        H = H * (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    if math.isfinite(f6):
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        H = H * (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2) * (w5 / w6) ** 2
    return K * H


def weighted_rms(f_hz, psd_g2_hz, name="Wk", band_hz=None):
    """Frequency-weighted RMS acceleration (m/s²) of a one-sided acceleration PSD in g²/Hz.

    Parameters
    ----------
    f_hz : array_like
        Increasing frequencies (Hz), > 0.
    psd_g2_hz : array_like
        One-sided PSD on ``f_hz`` (g²/Hz), ≥ 0, e.g. ``predict_psd(...).psd["bounce"]``.
    name : str
        Weighting (default ``"Wk"``, vertical).
    band_hz : (float, float), optional
        Integration band (Hz); default the whole grid. ISO 2631-1 covers 0.5–80 Hz.

    Returns
    -------
    float
        a_w (m/s²) = sqrt(∫ |W(f)|² PSD(f) df) × 9.80665.
    """
    f = finite_1d(f_hz, "f_hz", what="frequencies in Hz")
    p = finite_1d(psd_g2_hz, "psd_g2_hz", what="PSD values in g²/Hz")
    if f.shape != p.shape:
        raise ValueError(f"psd_g2_hz: expected one value per frequency (got {p.size} for {f.size})")
    if np.any(f <= 0) or np.any(np.diff(f) <= 0):
        raise ValueError("f_hz: expected strictly increasing frequencies > 0 Hz")
    if np.any(p < 0):
        raise ValueError("psd_g2_hz: expected finite values >= 0 (g²/Hz)")
    m = np.ones(f.size, bool)
    if band_hz is not None:
        lo, hi = (float(x) for x in band_hz)
        if not 0 < lo < hi:
            raise ValueError(f"band_hz: expected (lo, hi) with 0 < lo < hi Hz, got {band_hz!r}")
        m = (f >= lo) & (f <= hi)
        if m.sum() < 2:
            raise ValueError(f"band_hz: fewer than 2 grid points inside {band_hz!r}")
    w2 = np.abs(weighting(f[m], name)) ** 2
    return float(np.sqrt(np.trapezoid(w2 * p[m], f[m])) * G_M_S2)


def comfort_reaction(a_w_m_s2):
    """ISO 2631-1 C.2.3 comfort reaction(s) for an overall weighted RMS (m/s²).

    Returns the reaction whose printed range holds the value; where two ranges
    overlap (e.g. 0.8-1 m/s²) both, joined by " / ".
    """
    a = float(a_w_m_s2)
    if not (math.isfinite(a) and a >= 0):
        raise ValueError(f"a_w_m_s2: expected a weighted RMS >= 0 m/s², got {a_w_m_s2!r}")
    return " / ".join(name for lo, hi, name in _REACTIONS if lo <= a < hi)
