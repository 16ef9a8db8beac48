"""Ambiguity: hypotheses that explain the data about as well, and the measurement that separates them.

"About as well" (:func:`about_as_well`). At a selection step, a trial that was *not* chosen is an
alternative to the chosen one when (a) it would itself have been accepted at that step (its
score falls by the margin and it explains more than the noise floor, the selection rule), and
(b) the selection rule could not prefer the chosen one to it: going from the alternative's
held-out score S_alt to the chosen S_sel would fall by less than the margin (S_alt − S_sel <
margin · S_alt), or the held-out power it adds is below the noise floor,
√(S_alt² − S_sel²) ≤ σ_n. The data then do not decide between them.

The separating measurement (:func:`separating_measurement`) is computed from the two fitted
models: over candidate measurements — a road run (ride) on each surface of the set at speeds
1 … 20 mph and the set's own, each channel and 1/3-octave band; an RMS value per channel; a
shake dwell at the set's (or the default) levels, each input, channel and frequency 0.5 … 20 Hz —
the predicted difference between the two models in dB divided by the noise of such a
measurement (ride band: max(4.34/√(B·T), the set's median ride σ, 0.1 dB) with T the set's
median record length or 100 s; RMS: σ_rms; shake: the set's median shake σ or 0.25 dB). The
largest ratio names the measurement: kind, channel, surface (roughness C), speed, band — or
shake level, input and frequency.
"""

from __future__ import annotations

import math

import numpy as np

from linveh.stats import third_octave_bands
from linveh.shake.sequence import tire_name
from linveh.workbench.comparison import SEED_BAND_HZ, band_matrix
from linveh.workbench.fitting import TIE_RTOL
from linveh.workbench.verdict import MODEL_ACCURACY_DB, RMS_UNCERTAINTY_DB, SHAKE_ACCURACY_DB

__all__ = ["about_as_well", "separating_measurement", "describe_measurement", "measurement_run", "SPEEDS_MPH",
           "SHAKE_FREQS_HZ"]

#: Candidate speeds of a separating road run (mph), besides the set's own.
SPEEDS_MPH = (1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 20.0)
#: Candidate shake frequencies (Hz).
SHAKE_FREQS_HZ = tuple(np.round(np.geomspace(0.5, 20.0, 33), 4))
#: Default noise of a shake gain when the set has no shake run (dB): the gain reading's calibration.
SHAKE_NOISE_DB = SHAKE_ACCURACY_DB
#: Default shake levels (peak-to-peak input, in) when the set has no shake run.
SHAKE_LEVELS_PP_IN = (0.1, 0.5, 1.0)


def about_as_well(score_alt, score_sel, sigma_n, margin):
    """Whether a hypothesis with held-out score ``score_alt`` explains the data about as well as the
    selected one (``score_sel``): condition (b) of the module docstring."""
    if score_alt <= score_sel:
        return True
    if score_alt - score_sel < margin * score_alt:
        return True
    return sigma_n is not None and math.sqrt(score_alt ** 2 - score_sel ** 2) <= sigma_n


def _median_sigma(comp, sigma, kind):
    s = [sigma[i] for i, c in enumerate(comp.cells) if c["kind"] == kind]
    return float(np.median(s)) if s else None


def _first_max(x):
    """Index of the first element within a relative :data:`TIE_RTOL` of the largest (symmetric inputs, the
    left and right shaker, tie up to round-off, which differs between BLAS kernels)."""
    x = np.asarray(x, float)
    return int(np.flatnonzero(x >= np.max(x) * (1.0 - TIE_RTOL))[0])


def separating_measurement(model_a, model_b, mset, comp=None, sigma=None, rms_uncertainty_db=RMS_UNCERTAINTY_DB):
    """The measurement where two fitted models differ most relative to its noise (module docstring).

    Parameters
    ----------
    model_a, model_b : VehicleModel
    mset : MeasurementSet
        Its surfaces, speeds, record lengths and shake levels define the candidates.
    comp : Comparison, optional
        The set's comparison (with ``sigma``: the set's own noise per kind).
    sigma : ndarray, optional
        Per-cell noise of ``comp`` (:func:`linveh.workbench.verdict.cell_sigma`).

    Returns
    -------
    dict
        ``kind`` (``"ride"``, ``"rms"`` or ``"shake"``), ``channel``, and for road runs ``surface``,
        ``roughness_C_ft``, ``speed_mph``, ``band_hz`` ([low, high], ride); for shake
        ``level_pp_in``, ``input``, ``freq_hz``; always ``difference_db`` (model a − model b, dB of
        power), ``noise_db`` and ``ratio`` (|difference| / noise).
    """
    ride_sig = _median_sigma(comp, sigma, "ride") if comp is not None else None
    psd_sig = _median_sigma(comp, sigma, "psd") if comp is not None else None
    base_sig = max(x for x in (ride_sig, psd_sig, MODEL_ACCURACY_DB) if x is not None)
    shake_sig = (_median_sigma(comp, sigma, "shake") if comp is not None else None) or SHAKE_NOISE_DB
    durations = [r.data.duration_s for r in mset.runs if r.kind == "ride"]
    T = float(np.median(durations)) if durations else 100.0
    speeds = sorted(set(SPEEDS_MPH) | {float(r.speed_mph) for r in mset.runs
                                       if getattr(r, "speed_mph", None) is not None})
    bands = third_octave_bands(*SEED_BAND_HZ)
    f = np.geomspace(bands[0, 0], bands[-1, 2], 400)
    Wb = band_matrix(f, bands[:, [0, 2]])
    best = None

    def consider(cand):
        nonlocal best
        if best is None or cand["ratio"] > best["ratio"] * (1.0 + TIE_RTOL):
            best = cand

    for sname, surf in mset.surfaces.items():
        C = getattr(surf, "C_ft", None)
        for v in speeds:
            try:
                pa = model_a.predict_psd(surf, v, f, run_kind="ride")
                pb = model_b.predict_psd(surf, v, f, run_kind="ride")
                ra = model_a.predict_rms(surf, v)
                rb = model_b.predict_rms(surf, v)
            except (ValueError, ArithmeticError, np.linalg.LinAlgError):
                continue
            for ch in pa:
                Ba, Bb = pa[ch] @ Wb.T, pb[ch] @ Wb.T
                if np.any(Ba <= 0) or np.any(Bb <= 0):
                    continue
                d = 10.0 * np.log10(Ba / Bb)
                noise = np.maximum(10 / math.log(10) / np.sqrt((bands[:, 2] - bands[:, 0]) * T), base_sig)
                j = _first_max(np.abs(d) / noise)
                consider({"kind": "ride", "channel": ch, "surface": sname,
                          "roughness_C_ft": None if C is None else float(C), "speed_mph": float(v),
                          "band_hz": [float(bands[j, 0]), float(bands[j, 2])], "difference_db": float(d[j]),
                          "noise_db": float(noise[j]), "ratio": float(abs(d[j]) / noise[j])})
                if ra.get(ch, 0) > 0 and rb.get(ch, 0) > 0:
                    dr = 20.0 * math.log10(ra[ch] / rb[ch])
                    consider({"kind": "rms", "channel": ch, "surface": sname,
                              "roughness_C_ft": None if C is None else float(C), "speed_mph": float(v),
                              "difference_db": dr, "noise_db": float(rms_uncertainty_db),
                              "ratio": abs(dr) / float(rms_uncertainty_db)})
    shake_levels = set()
    for r in mset.runs:
        if r.kind == "shake":
            shake_levels |= {float(x) for x in np.unique(r.data.input_disp_pp_in)}
    levels = sorted(shake_levels) or list(SHAKE_LEVELS_PP_IN)
    s = model_a.structure()
    chans = list(s.outputs)                  # the vehicle's acceleration channels
    rows = {"level": [], "input": [], "freq_hz": [], "input_disp_pp_in": [], "channel": []}
    for lev in levels:
        for t in s.tires:
            for fr in SHAKE_FREQS_HZ:
                # the shaker's 0.5 g ceiling, as the seed's sequences: no dwell above it
                if (2 * math.pi * fr) ** 2 * lev / 2.0 / 386.09 > 0.5:
                    continue
                for ch in chans:
                    rows["level"].append(f"{lev:g}in")
                    rows["input"].append(tire_name(t, s))
                    rows["freq_hz"].append(float(fr))
                    rows["input_disp_pp_in"].append(float(lev))
                    rows["channel"].append(ch)
    if rows["freq_hz"]:
        try:
            ga = np.asarray(model_a.shake_gains(rows), float)
            gb = np.asarray(model_b.shake_gains(rows), float)
            ok = (ga > 0) & (gb > 0)
            d = np.where(ok, 20.0 * np.log10(np.where(ok, ga, 1.0) / np.where(ok, gb, 1.0)), 0.0)
            j = _first_max(np.abs(d))
            consider({"kind": "shake", "channel": rows["channel"][j], "input": rows["input"][j],
                      "level_pp_in": rows["input_disp_pp_in"][j], "freq_hz": rows["freq_hz"][j],
                      "difference_db": float(d[j]), "noise_db": float(shake_sig),
                      "ratio": float(abs(d[j]) / shake_sig)})
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            pass
    return best


def describe_measurement(m) -> str:
    """A separating measurement in words."""
    if m is None:
        return "no measurement tried separates them"
    d = f"the two models differ by {abs(m['difference_db']):.1f} dB there, {m['ratio']:.1f} × its noise"
    if m["kind"] == "shake":
        return (f"a shake dwell at {m['level_pp_in']:g} in peak to peak on input {m['input']}, "
                f"{m['freq_hz']:.3g} Hz, reading {m['channel']} ({d})")
    C = f", C = {m['roughness_C_ft']:.3g} ft" if m.get("roughness_C_ft") else ""
    if m["kind"] == "rms":
        return f"the RMS {m['channel']} on surface {m['surface']}{C} at {m['speed_mph']:g} mph ({d})"
    lo, hi = m["band_hz"]
    return (f"a ride record on surface {m['surface']}{C} at {m['speed_mph']:g} mph, {m['channel']} in the "
            f"{lo:.3g}–{hi:.3g} Hz band ({d})")


def measurement_run(m) -> dict:
    """The separating measurement as a run of :func:`linveh.workbench.synthetic.make_set` (``runs=`` item),
    so that a set can be grown with it: a ride run, an rms condition or a shake dwell set around the
    separating frequency (five frequencies, ±20 %)."""
    if m is None:
        raise ValueError("measurement_run: no separating measurement (None)")
    if m["kind"] == "ride":
        return {"kind": "ride", "surface": m["surface"], "speed_mph": float(m["speed_mph"])}
    if m["kind"] == "rms":
        return {"kind": "rms", "conditions": [[m["surface"], float(m["speed_mph"])]]}
    if m["kind"] == "shake":
        f0 = float(m["freq_hz"])
        return {"kind": "shake", "levels": [f"{m['level_pp_in']:g}in"], "inputs": [m["input"]],
                "freqs_hz": [round(f0 * x, 4) for x in (0.8, 0.9, 1.0, 1.1, 1.2)]}
    raise ValueError(f"measurement_run: unknown kind {m['kind']!r}")
