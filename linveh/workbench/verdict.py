"""The verdict of a diagnosis: is what remains consistent with the measurement noise?

Noise per cell (σ_i, dB)
------------------------
* ride / psd cells of a (run, channel) and shake cells of a (run, level, input, channel) with
  ≥ 3 bands: the group's robust band-to-band scatter σ_g = 1.4826·median|Δe|/√2 (independent
  scatter doubles the variance of a difference; a smooth model error hardly changes from one
  1/3-octave band to the next), the smallest over the baseline and every fitted model
  (systematic error only inflates it); then σ_i = max(σ_g, s_i, 0.1 dB) with s_i the cell's
  expected sampling scatter of a band power from a T-second record, 4.34/√(B·T) (ride cells;
  ``scatter_db`` of the comparison), and 0.1 dB the prediction engine's own accuracy against
  the time-domain truth (decimation ripple, discretization); shake cells: max(σ_g, 0.25 dB), the
  calibration of a sine-dwell gain reading (±3 % in amplitude), below which a smooth gain error
  is not material;
* rms cells: σ_rms (argument ``rms_uncertainty_db``, default 0.5 dB ≈ ±6 % in amplitude: the
  sampling scatter of an RMS value from a ~100 s record of a response with a ~1 Hz wide
  resonance, plus calibration). Nine RMS numbers cannot estimate their own scatter;
* a group with fewer than 3 cells takes the median σ_g of the groups of its kind.

The noise floor of the set, σ_n = √(Σ w_i² σ_i² / n) (w the comparison's weights), is in the units
of D: it is the D of a perfect model.

The test
--------
Per group g (a ride/psd (run, channel), a shake (run, level, input, channel), an rms run):
χ²_g = Σ_i (e_i/σ_i)², compared with the χ² distribution with n_g degrees of freedom; the group
*fails* when its p-value is below α/G (α = 0.01 for the whole set, Bonferroni over the G groups).

**The measurement floor's uncertainty** (ride/psd groups with a fitted white floor). The comparison
adds each channel's white floor F (PSD) to the prediction, estimated as the mean of measured −
predicted PSD over a part of width B_p above the analysis bands (:mod:`linveh.workbench.comparison`).
That estimate scatters as the measured PSD there does: σ_F = L/√(B_p·T) (L the part's measured mean
PSD, T the record length, from the cells' 4.34/√(B·T) — the band-power scatter rule above applied
to the floor's part). Its error is common to every band of the channel, with the largest effect
where the floor dominates (a wheel channel's lowest bands at 5 % noise: the floor is 77 % of the
prediction there, and a floor 1 σ_F too high makes the band −5 dB). So the floor is a nuisance
parameter with the prior N(F, σ_F²), independent of the bands (it comes from frequencies above
them), and the group's statistic is the profile

    χ²_g = min over F' ≥ 0 of  Σ_i (e_i(F')/σ_i)² + ((F' − F)/σ_F)²,
    e_i(F') = 10·log10(P_meas,i / (P_model,i + F'·B_i)),

which is χ² with n_g degrees of freedom under the null (one prior observation, one fitted
nuisance; exactly so where e is linear in F', the Gaussian covariance diag(σ_i²) + a·aᵀ,
a_i = 4.34·B_i·σ_F/P_i, of the rank-one floor error). A model error that no floor shift within its
uncertainty can produce — anything in bands where the floor is small — keeps its full χ². The
tests report both (``chi2`` profiled, ``chi2_fixed_floor``) and the profiled floor.

Verdict
-------
* ``"nothing to explain"``: every group of the *baseline* passes;
* ``"explained"``: something was selected and every group of the final model passes, in-sample and
  (where the set has folds) on its held-out predictions — a model explains the data only if it also
  predicts the runs it did not see;
* ``"partly explained"``: something was selected, some group still fails, and the selection
  removed at least half of the excess error, 1 − (D_f² − σ_n²)/(D_0² − σ_n²) ≥ 0.5 (D_f the
  final model's, D_0 the baseline's in-sample D);
* ``"not explained"``: otherwise (nothing selected, or little of the excess removed).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize_scalar
from scipy.stats import chi2

__all__ = ["cell_sigma", "noise_floor_db", "residual_tests", "floor_uncertainty", "decide", "describe_failures",
           "ALPHA", "RMS_UNCERTAINTY_DB", "MODEL_ACCURACY_DB", "SHAKE_ACCURACY_DB", "VERDICTS"]

#: Family-wise significance of the residual test.
ALPHA = 0.01
#: Default measurement uncertainty of an RMS value (dB of power).
RMS_UNCERTAINTY_DB = 0.5
#: The prediction engine's accuracy against the time-domain truth (dB): a floor of every σ_i.
MODEL_ACCURACY_DB = 0.1
#: Calibration of a shake (sine-dwell) gain reading, ±3 % in amplitude (dB of power): a floor of shake σ_i.
SHAKE_ACCURACY_DB = 0.25
#: The verdicts, from best to worst.
VERDICTS = ("nothing to explain", "explained", "partly explained", "not explained")


def _group_key(c):
    if c["kind"] in ("ride", "psd"):
        return (c["run"], c["kind"], c["channel"])
    if c["kind"] == "shake":
        return (c["run"], "shake", c["channel"], c["input"], c["level"])
    return (c["run"], "rms")


def _groups(comp):
    g = {}
    for i, c in enumerate(comp.cells):
        g.setdefault(_group_key(c), []).append(i)
    return g


def _band_sigma(comp, idx):
    idx = sorted(idx, key=lambda i: comp.cells[i]["band_hz"])
    e = np.array([comp.cells[i]["error_db"] for i in idx])
    return 1.4826 * float(np.median(np.abs(np.diff(e)))) / math.sqrt(2.0)


def cell_sigma(comparisons, rms_uncertainty_db=RMS_UNCERTAINTY_DB):
    """Noise σ_i (dB) of every cell (module docstring).

    Parameters
    ----------
    comparisons : list of Comparison
        The baseline first, then the fitted models' comparisons (same cells, same order).
    rms_uncertainty_db : float

    Returns
    -------
    (n,) ndarray
    """
    ref = comparisons[0]
    groups = _groups(ref)
    sig_g = {}
    for key, idx in groups.items():
        if key[1] == "rms" or len(idx) < 3:
            continue
        sig_g[key] = min(_band_sigma(c, idx) for c in comparisons)
    by_kind = {}
    for key, s in sig_g.items():
        by_kind.setdefault(key[1], []).append(s)
    sigma = np.empty(len(ref.cells))
    for key, idx in groups.items():
        for i in idx:
            c = ref.cells[i]
            if c["kind"] == "rms":
                s = float(rms_uncertainty_db)
            else:
                s = sig_g.get(key)
                if s is None:
                    s = float(np.median(by_kind[key[1]])) if by_kind.get(key[1]) else float(rms_uncertainty_db)
                s = max(s, float(c.get("scatter_db") or 0.0))
            sigma[i] = max(s, SHAKE_ACCURACY_DB if c["kind"] == "shake" else MODEL_ACCURACY_DB)
    return sigma


def noise_floor_db(comp, sigma):
    """σ_n = √(Σ w_i² σ_i² / n) (dB, the units of D)."""
    w = np.array([c["weight"] for c in comp.cells], float)
    return float(math.sqrt(np.sum((w * sigma) ** 2) / len(sigma)))


def floor_uncertainty(comp):
    """The white measurement floor of each ride/psd (run, channel) of ``comp`` and its standard error.

    Returns
    -------
    dict
        ``(run, channel) -> (F, σ_F)`` (unit²/Hz) where the comparison fitted a floor and states the
        part that set it and the record length (cells' ``scatter_db``); σ_F = L/√(B_p·T) (module
        docstring).
    """
    out = {}
    cells_of = {}
    for c in getattr(comp, "cells", ()):
        if c["kind"] in ("ride", "psd") and c.get("scatter_db"):
            cells_of.setdefault((c["run"], c["channel"]), c)
    for ch in getattr(comp, "channels", None) or ():
        key = (ch.get("run"), ch.get("channel"))
        F, L, Bp = ch.get("noise_floor_psd"), ch.get("noise_floor_level_psd"), ch.get("noise_floor_part_hz")
        c = cells_of.get(key)
        if F is None or L is None or not Bp or c is None or L <= 0:
            continue
        BT = (10.0 / math.log(10.0) / float(c["scatter_db"])) ** 2          # B·T of that cell
        T = BT / (c["band_hi_hz"] - c["band_lo_hz"])
        out[key] = (float(F), float(L) / math.sqrt(float(Bp) * T))
    return out


def _floor_profile(cells, s, F, sF):
    """Profile χ² over the floor F' ≥ 0 with the prior N(F, σ_F²) (module docstring): (χ², F')."""
    B = np.array([c["band_hi_hz"] - c["band_lo_hz"] for c in cells], float)
    Pm = np.array([c["measured"] for c in cells], float)
    M = np.maximum(np.array([c["predicted"] for c in cells], float) - F * B, 0.0)
    if np.any(Pm <= 0) or sF <= 0:
        return None

    def q(Fp):
        pred = M + Fp * B
        if np.any(pred <= 0):
            return math.inf
        return float(np.sum((10.0 * np.log10(Pm / pred) / s) ** 2) + ((Fp - F) / sF) ** 2)

    hi = F + 6.0 * sF
    r = minimize_scalar(q, bounds=(0.0, hi), method="bounded", options={"xatol": 1e-3 * sF})
    best = min((q(F), F), (float(r.fun), float(r.x)))
    return best


def residual_tests(comp, sigma, alpha=ALPHA):
    """The χ² test of every cell group of a comparison against its noise (module docstring).

    Ride/psd groups whose comparison states its white measurement floor and that floor's part
    (``comp.channels``) are tested with the floor profiled within its uncertainty; other groups (and
    objects with ``cells`` only) with the floor as fitted.

    Returns
    -------
    list of dict
        One per group: ``run, kind, channel, input, level, n, chi2, p_value, fails, mean_db,
        rms_db, sigma_db`` (the group's rms σ), ``cells`` (indices), ``worst`` (index of the cell
        with the largest |e|/σ); floor-profiled groups also ``chi2_fixed_floor``, ``floor_psd``,
        ``floor_sd_psd`` and ``floor_profiled_psd``.
    """
    groups = _groups(comp)
    G = len(groups)
    floors = floor_uncertainty(comp)
    out = []
    for key, idx in groups.items():
        e = np.array([comp.cells[i]["error_db"] for i in idx])
        s = sigma[idx]
        q = float(np.sum((e / s) ** 2))
        c0 = comp.cells[idx[0]]
        extra = {}
        fk = (c0["run"], c0["channel"])
        if c0["kind"] in ("ride", "psd") and fk in floors:
            F, sF = floors[fk]
            prof = _floor_profile([comp.cells[i] for i in idx], s, F, sF)
            if prof is not None and prof[0] < q:
                extra = {"chi2_fixed_floor": q, "floor_psd": F, "floor_sd_psd": sF, "floor_profiled_psd": prof[1]}
                q = prof[0]
        p = float(chi2.sf(q, len(idx)))
        worst = idx[int(np.argmax(np.abs(e) / s))]
        out.append({"run": c0["run"], "kind": c0["kind"], "channel": c0["channel"] if c0["kind"] != "rms" else None,
                    "input": c0.get("input"), "level": c0.get("level"), "n": len(idx), "chi2": q, "p_value": p,
                    "fails": bool(p < alpha / G), "mean_db": float(e.mean()),
                    "rms_db": float(np.sqrt(np.mean(e ** 2))), "sigma_db": float(np.sqrt(np.mean(s ** 2))),
                    "cells": list(idx), "worst": worst, **extra})
    return out


def decide(base_tests, final_tests, selected, D0, Df, sigma_n):
    """The verdict string and the fraction of the excess error removed (module docstring).

    Returns
    -------
    verdict : str
    excess_removed : float or None
        1 − (D_f² − σ_n²)/(D_0² − σ_n²), None when the baseline has no excess.
    """
    ex0 = D0 ** 2 - sigma_n ** 2
    frac = None if ex0 <= 0 else 1.0 - max(Df ** 2 - sigma_n ** 2, 0.0) / ex0
    if not any(t["fails"] for t in base_tests):
        return "nothing to explain", frac
    if selected and not any(t["fails"] for t in final_tests):
        return "explained", frac
    if selected and frac is not None and frac >= 0.5:
        return "partly explained", frac
    return "not explained", frac


def describe_failures(comp, tests, sigma, mset=None, max_items=3):
    """Plain sentences on what the failing groups of ``comp`` show.

    Which channels and runs (condition), the bands with the largest normalized errors, the
    direction (model too high / too low) and whether the error grows with the input level
    (roughness × speed for road runs, shake level amplitude for shake runs).

    Returns
    -------
    list of str
    """
    fails = sorted([t for t in tests if t["fails"]], key=lambda t: -t["chi2"] / t["n"])
    if not fails:
        return []
    lines = []
    for t in fails[:max_items]:
        c = comp.cells[t["worst"]]
        direction = "too low" if t["mean_db"] > 0 else "too high"
        band = (f" at {c['band_lo_hz']:.3g}–{c['band_hi_hz']:.3g} Hz" if c["kind"] != "rms"
                else f" ({c['channel']}, {c['surface']} {c['speed_mph']:g} mph)")
        lines.append(f"{_where(c)}: model {abs(t['mean_db']):.2f} dB {direction} on average, worst "
                     f"{c['error_db']:+.1f} dB{band} (rms {t['rms_db']:.2f} dB against a noise of "
                     f"{t['sigma_db']:.2f} dB" + ("; within it in-sample, but not on the held-out predictions)"
                                                  if t.get("failed_on") == "held-out" else ")"))
    if len(fails) > max_items:
        lines.append(f"... and {len(fails) - max_items} more groups above the noise")
    for trend in (_level_trend(comp, mset), _shake_trend(comp, mset)):
        if trend:
            lines.append(trend)
    return lines


def _shake_trend(comp, mset):
    """Whether the shake cells' mean error changes with the shake level's amplitude."""
    if mset is None:
        return ""
    amp = {}
    for run in mset.runs:
        if run.kind == "shake":
            for lev in dict.fromkeys(run.data.level):
                amp[(run.id, lev)] = float(np.mean(run.data.input_disp_pp_in[run.data.level == lev]))
    pts = {}
    for c in comp.cells:
        if c["kind"] == "shake" and (c["run"], c["level"]) in amp:
            pts.setdefault(amp[(c["run"], c["level"])], []).append(c["error_db"])
    if len(pts) < 2:
        return ""
    x = sorted(pts)
    m = [float(np.mean(pts[k])) for k in x]
    if abs(m[-1] - m[0]) < 0.3:
        return (f"the shake error hardly changes with the level ({m[0]:+.2f} dB at {x[0]:.3g} in, "
                f"{m[-1]:+.2f} dB at {x[-1]:.3g} in)")
    return (f"the shake error {'rises' if m[-1] > m[0] else 'falls'} with the level ({m[0]:+.2f} dB at {x[0]:.3g} in "
            f"to {m[-1]:+.2f} dB at {x[-1]:.3g} in peak to peak): an amplitude-dependent cause is likely")


def _where(c):
    if c["kind"] in ("ride", "psd"):
        return f"{c['channel']} of run {c['run']} ({c['kind']}, {c['surface']}, {c['speed_mph']:g} mph)"
    if c["kind"] == "shake":
        return f"{c['channel']} shake gain of run {c['run']} (level {c['level']}, input {c['input']})"
    return f"RMS values of run {c['run']}"


def _level_trend(comp, mset):
    """Whether the mean error changes with the input level across road conditions.

    The input level is C·V (the road rate's spectral level is 4π²·C·V). When every condition has
    the same C, the level and the speed cannot be told apart (a speed trend may be a wavelength
    effect, e.g. envelopment), and the sentence says "speed"; only a set with different roughness
    at a speed can attribute the trend to amplitude.
    """
    pts = {}
    Cs = set()
    for c in comp.cells:
        if c["kind"] in ("ride", "psd", "rms") and mset is not None and c.get("surface") in mset.surfaces:
            surf = mset.surfaces[c["surface"]]
            C = getattr(surf, "C_ft", None) or getattr(surf, "roughness_C_ft", None)
            if C is None or c.get("speed_mph") is None:
                continue
            Cs.add(float(C))
            pts.setdefault(float(C) * float(c["speed_mph"]), []).append(c["error_db"])
    x = sorted(pts)
    if len(x) < 3:
        return ""
    lv = np.array(x)
    m = np.array([np.mean(pts[k]) for k in x])
    r = np.corrcoef(np.log(lv), m)[0, 1] if np.ptp(lv) > 0 and np.ptp(m) > 0 else 0.0
    what = "speed" if len(Cs) == 1 else "input level (roughness × speed)"
    if not np.isfinite(r) or abs(r) < 0.8:
        return f"the mean error shows no clear trend with the {what}"
    way = "rises" if r > 0 else "falls"
    tail = ("" if len(Cs) == 1 else ": an amplitude-dependent cause is likely")
    return (f"the mean error {way} with the {what} (correlation {r:+.2f} over {len(x)} conditions, "
            f"{m[0]:+.2f} dB at the lowest to {m[-1]:+.2f} dB at the highest){tail}")
