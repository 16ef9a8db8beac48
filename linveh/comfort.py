"""Whole-body vibration: ISO 2631-1 frequency weightings and weighted RMS of predicted accelerations.

The seed reports unweighted RMS accelerations (g, 0.318–31.8 Hz). Ride engineers
judge them through ISO 2631-1 (1997): the acceleration is frequency weighted and
its RMS compared with the standard's comfort reactions. This module gives the
weightings as analog transfer functions (the realization of ISO 2631-1 Annex A
and ISO 8041) and the weighted RMS of a one-sided PSD.

The weightings, the weighted RMS and the comfort reactions are defined in
:mod:`linveh.weighting` (ISO 2631-1 Annex A, ISO 8041, Annex C.2.3) and re-exported here.

Caveat: ISO 2631-1 evaluates the acceleration where the body meets the seat;
linveh's ``bounce`` is the vertical acceleration of the sprung mass's c.g.
(the seed's channel), without seat dynamics.

Beyond the c.g. (a rigid body, small angles; conventions of ARCHITECTURE.md:
x forward, y left from the c.g., pitch nose up, roll left side up), the vertical
acceleration at a point of the body is

    a_z(x, y) = z̈_b + x·θ̈ + y·φ̈    (in/s²; in g: bounce + (x·pitch + y·roll)/386.09)

The trailer's pitch is the rotation about the hitch, 180 in ahead of the c.g.,
given as pitch = bounce/180 in (positive with the c.g. going up, i.e. nose down),
so there a_z(x) = bounce·(1 − x/180 in) = bounce − x·pitch/386.09 (0 at the hitch).
linveh recognizes such a hinged body by its pitch output row being a positive
multiple of the bounce row.

* frequency domain: :func:`point_psd` adds a ``point`` output row to the
  structure (so its PSD carries the bounce/pitch/roll cross-spectra exactly);
* time domain: :func:`point_acceleration` of a :func:`linveh.simulate` result;
* :func:`evaluate` (ISO 2631-1 §6): weighted RMS a_w, crest factor, the running
  RMS maximum MTVV (1 s) and the vibration dose value VDV = (∫ a_w⁴ dt)^¼
  (m/s^1.75), with the standard's guidance: the basic (RMS) method may
  underestimate when the crest factor exceeds 9 (§6.2.1), or when MTVV/a_w > 1.5
  or VDV/(a_w·T^¼) > 1.75 (§6.3.3); then report MTVV or VDV. The time weighting
  is applied in the frequency domain (FFT of the record times W(f)), so it equals
  :func:`weighting` exactly at the record's frequencies (circular: the record's
  ends are joined; use records many times longer than 1/0.4 Hz).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ._validate import finite_1d
from .units import G_IN_S2
from .weighting import WEIGHTINGS, G_M_S2, comfort_reaction, weighted_rms, weighting
from .frequency import predict_psd
from .models import structure as models_structure, VehicleStructure
from .vehicles import get_vehicle

__all__ = ["WEIGHTINGS", "weighting", "weighted_rms", "comfort_reaction", "G_M_S2", "point_psd",
           "point_acceleration", "point_structure", "weight_time_history", "evaluate", "evaluate_point", "Evaluation",
           "CREST_FACTOR_LIMIT"]

# ----------------------------------------------------------------------------- points of the body
#: ISO 2631-1 §6.2.1: above this crest factor the basic (RMS) evaluation may underestimate.
CREST_FACTOR_LIMIT = 9.0
#: ISO 2631-1 §6.3.3 ratios above which the additional methods are to be reported.
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75


def _check_point(x_in, y_in, has_roll, vehicle):
    x, y = (float(v) for v in (x_in, y_in))
    for name, v in (("x_in", x), ("y_in", y)):
        if not math.isfinite(v):
            raise ValueError(f"{name}: expected a finite distance from the c.g. (in), got {v!r}")
    if y != 0.0 and not has_roll:
        raise ValueError(f"y_in: the {vehicle} model has no roll; give y_in = 0 (got {y:g} in)")
    return x, y


def _pitch_sign(outputs):
    """+1 for pitch nose up (truck); −1 for a body hinged ahead (trailer: pitch = bounce/L)."""
    rb = np.asarray(outputs["bounce"][0], float) * float(outputs["bounce"][2])
    rp = np.asarray(outputs["pitch"][0], float) * float(outputs["pitch"][2])
    c = float(rp @ rb) / float(rb @ rb)
    return -1.0 if c > 0 and np.allclose(rp, c * rb, rtol=1e-12, atol=1e-15) else 1.0


def point_structure(structure, x_in=0.0, y_in=0.0, name="point"):
    """The structure with one more output: vertical acceleration (g) at (x, y) in from the c.g.

    Parameters
    ----------
    structure : linveh.models.VehicleStructure
    x_in, y_in : float
        Position on the body: x forward, y left of the c.g. (in).
    name : str
        Name of the new output.

    Returns
    -------
    VehicleStructure
        A copy whose ``outputs`` has ``name`` = bounce + (x·pitch + y·roll)/386.09 (g)
        (trailer: bounce − x·pitch/386.09, see the module docstring).
    """
    outs = structure.outputs
    if "bounce" not in outs or "pitch" not in outs:
        raise ValueError("structure: needs bounce and pitch outputs to place a point on the body")
    x, y = _check_point(x_in, y_in, "roll" in outs, structure.vehicle)

    def row(ch):
        r, _, scale = outs[ch]
        return np.asarray(r, float) * float(scale)

    r = row("bounce") + _pitch_sign(outs) * x * row("pitch") / G_IN_S2
    if y != 0.0:
        r = r + y * row("roll") / G_IN_S2
    new = dict(outs)
    new[name] = (r, "g", 1.0)
    return dataclasses.replace(structure, outputs=new)


def point_psd(C, speed, vehicle="trailer", x_in=0.0, y_in=0.0, params=None, structure=None, **kw):
    """Predicted PSD of the vertical acceleration at a point of the body (frequency domain).

    Parameters
    ----------
    C, speed, vehicle, params, structure, **kw
        As :func:`linveh.predict_psd` (C in ft, speed in mph); ``vehicle`` : str, path or Vehicle
        (``"trailer"``, ``"truck"``, a shipped name or a ``.toml``/``.json`` description file).
    x_in, y_in : float
        Point: x forward, y left of the body c.g. (in). The trailer (no roll) takes y_in = 0;
        it pitches about the hitch, 180 in ahead of the c.g. (x_in = 180 gives 0).

    Returns
    -------
    linveh.frequency.PredictedPSD
        The vehicle's channels plus ``point`` (g²/Hz), e.g. ``.weighted_rms("point", "Wk")``.
    """
    if structure is None and isinstance(vehicle, VehicleStructure):
        structure = vehicle
    st = structure if structure is not None else models_structure(vehicle, params)
    out = predict_psd(C, speed, structure=point_structure(st, x_in, y_in), **kw)
    out.vehicle = st.vehicle
    out.notes["point_in"] = (float(x_in), float(y_in))
    return out


def point_acceleration(result, x_in=0.0, y_in=0.0):
    """Vertical acceleration (g) at a point of the body from a :func:`linveh.simulate` result.

    Parameters
    ----------
    result : control.TimeResponseData
        With outputs ``bounce`` (g), ``pitch`` (rad/s²) and, for y ≠ 0, ``roll`` (rad/s²).
    x_in, y_in : float
        x forward, y left of the c.g. (in).

    Returns
    -------
    ndarray
        bounce + (x·pitch + y·roll)/386.09 (trailer: bounce − x·pitch/386.09), g, on ``result.time``.
    """
    labels = list(getattr(result, "output_labels", None) or [])
    if "bounce" not in labels or "pitch" not in labels:
        raise ValueError(f"result: expected a simulate result with bounce and pitch outputs, got {labels}")
    vehicle = getattr(result, "vehicle", "vehicle")
    x, y = _check_point(x_in, y_in, "roll" in labels, vehicle)
    sign = 1.0
    st = getattr(result, "structure", None)
    if st is None:
        try:
            st = get_vehicle(vehicle).structure()
        except ValueError:
            st = None              # a vehicle unknown to the registry: pitch taken nose up
    if st is not None and "bounce" in st.outputs and "pitch" in st.outputs:
        sign = _pitch_sign(st.outputs)
    Y = np.atleast_2d(np.asarray(result.outputs, float))
    a = Y[labels.index("bounce")] + sign * x * Y[labels.index("pitch")] / G_IN_S2
    if y != 0.0:
        a = a + y * Y[labels.index("roll")] / G_IN_S2
    return a


def weight_time_history(a, dt_s, name="Wk"):
    """Frequency-weighted time history: FFT of ``a`` times W(f), back (same unit as ``a``)."""
    a = finite_1d(a, "a", 8, "acceleration samples")
    dt = float(dt_s)
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt_s: expected a sampling interval > 0 s, got {dt_s!r}")
    f = np.fft.rfftfreq(a.size, dt)
    return np.fft.irfft(np.fft.rfft(a) * weighting(f, name), a.size)


@dataclasses.dataclass
class Evaluation:
    """ISO 2631-1 evaluation of one acceleration time history.

    Attributes
    ----------
    a_w_m_s2 : float
        Weighted RMS (m/s²), §6.1.
    crest_factor : float
        max |a_w| / a_w, §6.2.1.
    mtvv_m_s2 : float
        Maximum transient vibration value: maximum of the 1 s running RMS (m/s²), §6.3.1.
    vdv_m_s175 : float
        Vibration dose value (∫ a_w⁴ dt)^¼ (m/s^1.75), §6.3.2.
    duration_s : float
    weighting : str
    mtvv_ratio, vdv_ratio : float
        MTVV/a_w and VDV/(a_w·T^¼) (§6.3.3).
    basic_method_sufficient : bool
        Crest factor ≤ 9 and both ratios under their limits (1.5, 1.75).
    guidance : str
    reaction : str
        :func:`comfort_reaction` of a_w.
    """

    a_w_m_s2: float
    crest_factor: float
    mtvv_m_s2: float
    vdv_m_s175: float
    duration_s: float
    weighting: str
    mtvv_ratio: float
    vdv_ratio: float
    basic_method_sufficient: bool
    guidance: str
    reaction: str


def evaluate(a_g, dt_s, weighting_name="Wk", running_s=1.0):
    """ISO 2631-1 evaluation of an acceleration time history in g (weighted RMS, crest factor, MTVV, VDV).

    Parameters
    ----------
    a_g : array_like
        Acceleration samples (g), e.g. :func:`point_acceleration` or a ``bounce`` output.
    dt_s : float
        Sampling interval (s).
    weighting_name : str
        ISO 2631-1 weighting (default Wk, vertical).
    running_s : float
        Integration time of the running RMS for MTVV (s; the standard's 1 s).

    Returns
    -------
    Evaluation
    """
    aw = weight_time_history(a_g, dt_s, weighting_name) * G_M_S2             # m/s²
    dt = float(dt_s)
    T = aw.size * dt
    rms = float(np.sqrt(np.mean(aw ** 2)))
    if rms == 0.0:
        raise ValueError("a_g: the weighted acceleration is zero everywhere; nothing to evaluate")
    crest = float(np.max(np.abs(aw)) / rms)
    n = max(1, int(round(float(running_s) / dt)))
    if n > aw.size:
        raise ValueError(f"a_g: {T:.2f} s record is shorter than the {running_s:g} s running RMS")
    c = np.concatenate([[0.0], np.cumsum(aw ** 2)])
    mtvv = float(np.sqrt(np.max(c[n:] - c[:-n]) / n))
    vdv = float((np.sum(aw ** 4) * dt) ** 0.25)
    r_m, r_v = mtvv / rms, vdv / (rms * T ** 0.25)
    reasons = []
    if crest > CREST_FACTOR_LIMIT:
        reasons.append(f"crest factor {crest:.2f} > {CREST_FACTOR_LIMIT:g}")
    if r_m > MTVV_RATIO_LIMIT:
        reasons.append(f"MTVV/a_w {r_m:.2f} > {MTVV_RATIO_LIMIT:g}")
    if r_v > VDV_RATIO_LIMIT:
        reasons.append(f"VDV/(a_w T^1/4) {r_v:.2f} > {VDV_RATIO_LIMIT:g}")
    ok = not reasons
    guidance = ("basic method (weighted RMS) sufficient: crest factor <= 9, MTVV and VDV ratios under "
                "1.5 and 1.75 (ISO 2631-1 6.2.1, 6.3.3)") if ok else \
        ("the weighted RMS may underestimate the effect of the shocks (" + "; ".join(reasons) +
         "): report MTVV and VDV as well (ISO 2631-1 6.3)")
    return Evaluation(a_w_m_s2=rms, crest_factor=crest, mtvv_m_s2=mtvv, vdv_m_s175=vdv, duration_s=T,
                      weighting=weighting_name, mtvv_ratio=r_m, vdv_ratio=r_v, basic_method_sufficient=ok,
                      guidance=guidance, reaction=comfort_reaction(rms))


def evaluate_point(result, x_in=0.0, y_in=0.0, weighting_name="Wk"):
    """:func:`evaluate` of the vertical acceleration at (x, y) in from the c.g. of a :func:`linveh.simulate` run.

    Returns
    -------
    Evaluation
        a_w, crest factor, MTVV, VDV and the ISO 2631-1 guidance for that point.
    """
    t = np.asarray(result.time, float)
    return evaluate(point_acceleration(result, x_in, y_in), float(t[1] - t[0]), weighting_name)
