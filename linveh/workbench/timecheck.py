"""Time-domain check of an amplitude-dependent selection (friction, bump stop, soil, lift-off).

The frequency-domain engine replaces amplitude-dependent elements by their equivalent linear
elements at the predicted response level (statistical linearization). Where the nonlinearity is
strong (bump stops engaged much of the time, lift-off), that linearization leaves a gap that
other hypotheses could absorb. The check measures it:

1. the *vehicle part* of the selected model (its structure, parameter changes, equivalent-linear
   and nonlinear effects; input filters, coherence and measurement-chain effects act the same on
   both sides and are left out) is simulated with :func:`linveh.nonlinear.simulate` (the fast
   piecewise-affine integrator, ``generator="spectral"``: C·Ω⁻² exactly) on up to
   :data:`MAX_CONDITIONS` road conditions of the set (lowest, middle and highest input level
   C·V), :data:`SIM_S` seconds each after a 5 s start;
2. its equivalent linear structure at the same condition (the fixed point of the
   linearization) is simulated on the *same* road realization (same seed), without the
   nonlinear elements;
3. the gap per channel and 1/3-octave band is g = 10·log10(P_nonlinear / P_linear) (Welch,
   Hamming, 50 % overlap, 1024-sample segments): the road's sampling scatter cancels in the
   ratio. Conditions not simulated take the gap interpolated in log(C·V) (clamped at the ends).

The gap "exceeds the noise" when the χ² of g against the cells' noise σ_i (per run and channel,
the test of :mod:`linveh.workbench.verdict`) fails for any group. Then the selection is
**re-scored in the time domain**: each ride/psd/rms cell's error becomes e − g (the prediction
corrected by the simulated gap), for the full selection and for the selection without each of
its hypotheses (refitted in the frequency domain, each with its own simulated gap); a
hypothesis whose removal does not worsen the time-domain score by the acceptance rule of
:mod:`linveh.workbench.selection` is dropped. The parameters are not refitted in the time domain
(the cost would be one simulation per objective evaluation); the report says so.

Cost: two simulations per condition and model, about 1–3 s each on this machine for
:data:`SIM_S` = 30 s of simulated time (reported as ``time_s``).
"""

from __future__ import annotations

import math
import time

import numpy as np

from linveh.nonlinear.simulate import simulate
from linveh.stats import welch_psd
from linveh.workbench.comparison import band_matrix
from linveh.workbench.hypothesis import Effect
from linveh.workbench.model import _surface_C, _surface_spectrum
from linveh.workbench.selection import acceptance
from linveh.workbench.verdict import residual_tests

__all__ = ["is_amplitude_dependent", "time_domain_check", "linearization_gap", "SIM_S", "MAX_CONDITIONS"]

#: Simulated seconds per condition (after a 5 s start).
SIM_S = 30.0
#: At most this many road conditions are simulated.
MAX_CONDITIONS = 3
_VEHICLE_HOOKS = ("modify_params", "modify_structure", "equivalent_linear", "nonlinear_options", "soil")
_OTHER_HOOKS = ("input_gain", "coherence", "extra_psd", "process_psd", "channel_response")


def _overrides(e, hook):
    return getattr(type(e), hook) is not getattr(Effect, hook)


def is_amplitude_dependent(model) -> bool:
    """Whether ``model`` has an amplitude-dependent effect (an ``equivalent_linear`` or
    ``nonlinear_options`` hook, or a soil)."""
    return any(_overrides(e, h) for e, _ in model.effects for h in ("equivalent_linear", "nonlinear_options", "soil"))


def _vehicle_part(model):
    keep = [(e, v) for e, v in model.effects if not any(_overrides(e, h) for h in _OTHER_HOOKS)]
    return type(model)(model.vehicle, model.vehicle_params, keep)


def _conditions(mset):
    """Road conditions (surface, speed) of the set's ride/psd/rms runs with a roughness C, by C·V."""
    conds = {}
    for run in mset.runs:
        pairs = []
        if run.kind in ("ride", "psd"):
            pairs = [(run.surface, float(run.speed_mph))]
        elif run.kind == "rms":
            pairs = [(s, float(v)) for s, v, _, _ in run.data.rows]
        for s, v in pairs:
            surf = mset.surfaces[s]
            if _surface_spectrum(surf)[0] is not None:
                continue                      # profile surfaces: not simulated here
            conds[(s, v)] = _surface_C(surf) * v
    return sorted(conds, key=lambda k: conds[k]), conds


def _pick(order):
    if len(order) <= MAX_CONDITIONS:
        return list(order)
    idx = sorted({0, len(order) // 2, len(order) - 1})
    return [order[i] for i in idx]


def linearization_gap(model, surface, speed_mph, bands, seed=0):
    """Gap (dB) between the simulated nonlinear vehicle part of ``model`` and its equivalent linear
    structure on the same road, per channel and band (module docstring).

    Returns
    -------
    gap : dict
        channel -> (nb,) dB per band of ``bands`` (edges (nb, 2) Hz), plus ``"__rms__"`` ->
        {channel: dB of the mean square over all bands}.
    elapsed_s : float
    """
    t0 = time.perf_counter()
    vm = _vehicle_part(model)
    C = _surface_C(surface)
    s_lin, filt, coh = vm._linear_parts(surface)
    s_lin, _ = vm._equivalent_random(s_lin, C, speed_mph, filt, coh)
    kw = dict(duration_s=SIM_S + 5.0, discard_s=5.0, dt_out=0.01, seed=seed, generator="spectral")
    opts = dict(vm.nonlinear_options())
    # an effect's own soil (soil_compliance) stands for the ground under the tires; else the surface's
    opts.setdefault("soil", getattr(surface, "soil", None))
    nl = simulate(vm.structure(), speed_mph, C, **kw, **opts)
    li = simulate(s_lin, speed_mph, C, soil=None, lift_off=False, **kw)
    chans = [c for c in nl.output_labels if c in ("bounce", "pitch", "wheel", "roll")]
    yn = np.atleast_2d(nl.outputs)
    yl = np.atleast_2d(li.outputs)
    gap, ms = {}, {}
    for ch in chans:
        a = welch_psd(yn[list(nl.output_labels).index(ch)], 100.0, nperseg=1024)
        b = welch_psd(yl[list(li.output_labels).index(ch)], 100.0, nperseg=1024)
        f = a.f[1:]
        W = band_matrix(f, bands)
        Pa, Pb = a.psd[1:] @ W.T, b.psd[1:] @ W.T
        ok = (Pa > 0) & (Pb > 0)
        gap[ch] = np.where(ok, 10 * np.log10(np.where(ok, Pa, 1.0) / np.where(ok, Pb, 1.0)), 0.0)
        ms[ch] = 10 * math.log10(max(Pa.sum(), 1e-300) / max(Pb.sum(), 1e-300))
    gap["__rms__"] = ms
    return gap, time.perf_counter() - t0


def _cell_gaps(mset, comp, model, bands_c, sims):
    """Gap (dB) per cell of ``comp`` (0 where none applies), interpolated in log(C·V) between simulated
    conditions; ``sims``: {(surface, speed): gap dict}."""
    order, level = _conditions(mset)
    known = sorted(sims, key=lambda k: level[k])
    x = np.log([level[k] for k in known])
    g = np.zeros(len(comp.cells))
    centres = list(np.round(bands_c, 6))
    for i, c in enumerate(comp.cells):
        if c["kind"] not in ("ride", "psd", "rms") or (c["surface"], float(c["speed_mph"])) not in level:
            continue
        xi = math.log(level[(c["surface"], float(c["speed_mph"]))])
        if c["kind"] == "rms":
            vals = [sims[k]["__rms__"].get(c["channel"], 0.0) for k in known]
        else:
            fc = round(c["band_hz"], 6)
            if fc not in centres or c["channel"] not in sims[known[0]]:
                continue
            j = centres.index(fc)
            vals = [sims[k][c["channel"]][j] for k in known]
        g[i] = float(np.interp(xi, x, vals))
    return g


def time_domain_check(mset, model, comp, sigma, processing=None, refit=None, selected=(), margin=0.10,
                      sigma_n=None):
    """Simulate the selection in the time domain; report the linearization gap and, where it exceeds the
    noise, re-score the selection in the time domain (module docstring).

    Parameters
    ----------
    mset : MeasurementSet
    model : VehicleModel
        The selected model (fitted).
    comp : Comparison
        Its comparison with the set.
    sigma : ndarray
        Per-cell noise (:func:`linveh.workbench.verdict.cell_sigma`).
    refit : callable, optional
        ``names -> fitted VehicleModel`` for a reduced selection (enables the re-scoring).
    selected : sequence of str
    margin, sigma_n : float
        The acceptance rule's margin and noise floor.

    Returns
    -------
    dict
        ``conditions`` (simulated), ``gap_db`` (per condition and channel: the largest |gap| over
        the bands and its band), ``exceeds_noise``, ``rescored`` (list: hypothesis, score with and
        without it, kept), ``keep`` (the time-domain selection), ``time_s``, ``summary`` (words).
    """
    t0 = time.perf_counter()
    order, level = _conditions(mset)
    if not order:
        return {"conditions": [], "exceeds_noise": False, "time_s": 0.0, "keep": list(selected),
                "summary": "time-domain check: no road condition with a roughness C to simulate"}
    picks = _pick(order)
    bands = np.array(sorted({(c["band_lo_hz"], c["band_hz"], c["band_hi_hz"]) for c in comp.cells
                             if c["kind"] in ("ride", "psd")}) or [(0.355, 0.398, 0.447)])
    edges = bands[:, [0, 2]]

    def gaps_of(m):
        sims = {}
        for k in picks:
            sims[k], _ = linearization_gap(m, mset.surfaces[k[0]], k[1], edges, seed=17)
        return sims

    sims = gaps_of(model)
    g = _cell_gaps(mset, comp, model, bands[:, 1], sims)
    gap_table = []
    for k in picks:
        for ch, v in sims[k].items():
            if ch == "__rms__":
                continue
            j = int(np.argmax(np.abs(v)))
            gap_table.append({"surface": k[0], "speed_mph": k[1], "channel": ch, "max_gap_db": float(v[j]),
                              "band_hz": [float(edges[j, 0]), float(edges[j, 1])]})

    class _Shifted:
        cells = [dict(c, error_db=0.0) for c in comp.cells]

    for c, gi in zip(_Shifted.cells, g):
        c["error_db"] = gi
    gap_tests = residual_tests(_Shifted, sigma)
    exceeds = any(t["fails"] for t in gap_tests)
    out = {"conditions": [{"surface": k[0], "speed_mph": k[1]} for k in picks], "gap_db": gap_table,
           "exceeds_noise": bool(exceeds), "keep": list(selected), "rescored": []}
    worst = max(gap_table, key=lambda r: abs(r["max_gap_db"])) if gap_table else None
    words = (f"time-domain check ({len(picks)} conditions simulated): the linearized prediction differs from "
             f"the simulated one by up to {worst['max_gap_db']:+.2f} dB ({worst['channel']}, "
             f"{worst['band_hz'][0]:.3g}–{worst['band_hz'][1]:.3g} Hz)" if worst else "time-domain check: no gap")
    if exceeds and refit is not None and len(selected) >= 1:
        w = np.array([c["weight"] for c in comp.cells])

        def td_score(m, cmp_):
            sims_m = gaps_of(m)
            gm = _cell_gaps(mset, cmp_, m, bands[:, 1], sims_m)
            e = np.array([c["error_db"] for c in cmp_.cells]) - gm
            return float(np.sqrt(np.mean((e * w) ** 2)))

        full_score = float(np.sqrt(np.mean(((np.array([c["error_db"] for c in comp.cells]) - g) * w) ** 2)))
        keep = list(selected)
        for h in list(selected):
            rest = [x for x in keep if x != h]
            m_rest, cmp_rest = refit(rest)
            s_rest = td_score(m_rest, cmp_rest) if rest and is_amplitude_dependent(m_rest) else \
                float(np.sqrt(np.mean((np.array([c["error_db"] for c in cmp_rest.cells]) * w) ** 2)))
            ok, why = acceptance(s_rest, full_score, sigma_n, margin)
            out["rescored"].append({"hypothesis": h, "td_score_with": full_score, "td_score_without": s_rest,
                                    "kept": ok, "why": why})
            if not ok:
                keep = rest
        out["keep"] = keep
        dropped = [h for h in selected if h not in keep]
        words += ("; it exceeds the noise, and re-scored in the time domain "
                  + (f"{', '.join(dropped)} no longer improve(s) the score and is dropped" if dropped
                     else "every selected hypothesis still improves the score"))
    elif exceeds:
        words += "; it exceeds the noise (the frequency-domain scores are approximate for this selection)"
    else:
        words += ", within the noise: the linearized scores stand"
    out["time_s"] = time.perf_counter() - t0
    out["summary"] = words   # its cost is out["time_s"] (the JSON), not in the words: reports stay reproducible
    return out
