"""Diagnosis: which physical effect is the model missing? (workbench issue, item 4)

:func:`diagnose` compares a measurement set with the seed's model
(:func:`linveh.workbench.comparison.compare`, overall discrepancy D in dB), then, for every
candidate effect of :mod:`linveh.effects` that applies to the vehicle and can be
seen in the set's kinds of data:

1. **fit**: bounded least squares (:func:`scipy.optimize.least_squares`, trust
   region reflective) of the effect's parameters on the comparison's residuals
   (``Comparison.residuals()``, whose mean square is D²). Parameters are scaled
   to their bounds, u ∈ [0, 1] (logarithmically for the effect's ``log_params``);
   the start is the best point of a coarse grid over u (16 points for one
   parameter, 5 × 5 for two), which guards against local minima (the
   envelopment's sinc has zeros: the band errors are multimodal in the footprint
   length) at the cost of 16–25 evaluations. Finite-difference
   steps are 1 % of the range (the equivalent-linear fixed points are solved to
   1e-6, so smaller steps would differentiate their tolerance).
2. **held-out score**: leave one fold out, refit on the rest (warm start), and
   predict the left-out cells. Folds are the runs when the set has two or more;
   in a single rms run the (surface, speed) conditions; in a single shake run the
   levels. With one fold (one ride or psd run) there is nothing to hold out: the
   score is the in-sample error and the report says so. The held-out error
   D_ho = sqrt(mean over all cells of ρ²), each cell predicted by the fit that did
   not see its fold, with the comparison's weights ρ (so D_ho is comparable with
   D).
3. **penalty for added parameters**: the ranking score is
   ``D_ho·sqrt(1 + 2k/n)`` (k fitted parameters, n cells): the square root of
   Akaike's final prediction error factor (1 + 2k/n for mean squares). It matters
   for small sets (9 RMS values) and is negligible for spectra (hundreds of cells).
4. **improvement** = 1 − score/D (the fraction of the baseline discrepancy the
   effect removes, on the held-out basis where the set allows, else in-sample;
   the JSON says which in ``improvement_basis``).
5. **rank** by score; then **greedy forward selection**: starting from the
   best-ranked effect, add the effect (refitting the parameters of all selected
   effects jointly) that lowers the score most, while both hold:
   * the score falls by ≥ 10 % of its current value (``margin``), and
   * the explained part sqrt(D_cur² − D_new²) exceeds the noise floor σ_n: the
     measurement scatter estimated from the data themselves as the robust spread
     of the band-to-band differences of the cell errors within each (run,
     channel) [and (run, level, input, channel) for shake data]:
     σ = 1.4826·median|Δe|/√2 (independent scatter doubles the variance of a
     difference; a smooth model error hardly changes from one 1/3-octave band to
     the next), combined with the comparison's weights. RMS cells carry no such
     estimate (σ_n = 0 for an rms-only set: then only the 10 % rule applies, and
     the report warns about fitting few numbers). Systematic model error only
     inflates this estimate, so σ_n is the smallest estimate over the baseline
     and every fitted candidate's comparison.
   At each further step only the (at most three) best-ranked remaining
   candidates that improved the score on their own are tried (time); for small
   sets (< 50 cells) the list is filled up to three with the next best-ranked.
6. **identifiability** of each fitted parameter: "at its bound" (u within 0.5 %
   of 0 or 1) — the data push it to the end of its physical range; or "no
   sensitivity": the Jacobian column ∂ρ/∂u is < 1 % of the largest column, or the
   standard error from s²·(JᵀJ)⁻¹ (s² = Σρ²/(n − k)) exceeds the whole bound range
   (u units). Then the data cannot reveal the parameter, and the effect is
   flagged ``identifiable: false``.

Speed: the measured band powers are computed by ``compare`` on each call; the
model side is the frequency-domain path of :class:`linveh.workbench.VehicleModel`
(modal decomposition cached per structure by :mod:`linveh.frequency`,
equivalent-linear fixed points warm-started).
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["diagnose", "Diagnosis", "METRIC", "MARGIN"]

#: Relative fall of the held-out score required to add an effect.
MARGIN = 0.10
#: Description of the metric, as in the JSON.
METRIC = ("overall discrepancy D (dB) of linveh.workbench.comparison: root of the mean over runs of each run's mean-square "
          "1/3-octave band / shake-band / RMS error in dB; ranking score = held-out D x sqrt(1 + 2k/n)")
_BAD_RESIDUAL_DB = 60.0


# ----------------------------------------------------------------------------- helpers
class _Progress:
    def __init__(self, on):
        self.on = bool(on) if not callable(on) else True
        self.fn = on if callable(on) else None
        self.t0 = time.perf_counter()

    def __call__(self, msg):
        if not self.on:
            return
        if self.fn is not None:
            self.fn(msg)
        else:
            print(f"[diagnose {time.perf_counter() - self.t0:6.1f} s] {msg}", file=sys.stderr, flush=True)


def _specs(model, names):
    """(full name, Parameter, log) for the parameters of the named effects in ``model``."""
    ps = model.parameters
    out = []
    logs = {e.name: set(e.log_params) for e, _ in model.effects}
    for full in ps:
        eff, _, par = full.partition(".")
        if eff in names:
            p = ps[full]
            lg = par in logs.get(eff, ()) and p.min > 0 and math.isfinite(p.max)
            out.append((full, p, lg))
    return out


def _to_x(u, specs):
    vals = {}
    for ui, (full, p, lg) in zip(np.clip(u, 0.0, 1.0), specs):
        if lg:
            vals[full] = float(p.min * (p.max / p.min) ** ui)
        else:
            vals[full] = float(p.min + ui * (p.max - p.min))
        vals[full] = min(max(vals[full], p.min), p.max)
    return vals


def _to_u(vals, specs):
    u = []
    for full, p, lg in specs:
        x = vals[full]
        if lg:
            u.append(math.log(max(x, p.min) / p.min) / math.log(p.max / p.min))
        else:
            u.append((x - p.min) / (p.max - p.min))
    return np.clip(np.array(u, float), 0.0, 1.0)


def _fold_keys(mset, cells):
    """(fold key per cell, scheme description)."""
    runs = list(dict.fromkeys(c["run"] for c in cells))
    if len(runs) >= 2:
        return [c["run"] for c in cells], "leave-one-run-out"
    kinds = {c["kind"] for c in cells}
    if kinds == {"rms"}:
        keys = [(c["surface"], c["speed_mph"]) for c in cells]
        if len(set(keys)) >= 2:
            return [f"{s} {v:g} mph" for s, v in keys], "leave-one-condition-out (surface, speed) of the rms run"
    if kinds == {"shake"}:
        keys = [c["level"] for c in cells]
        if len(set(keys)) >= 2:
            return keys, "leave-one-shake-level-out"
    return None, "in-sample (one run: nothing to hold out)"


def noise_floor(comparison):
    """Measurement scatter σ_n (dB, in the units of D) estimated from the data (see module docstring).

    Parameters
    ----------
    comparison : linveh.workbench.comparison.Comparison

    Returns
    -------
    float or None
        None when no cell group has ≥ 3 bands (e.g. an rms-only set).
    """
    groups = {}
    for i, c in enumerate(comparison.cells):
        if c["kind"] in ("ride", "psd"):
            key = (c["run"], c["channel"])
        elif c["kind"] == "shake":
            key = (c["run"], c["level"], c["input"], c["channel"])
        else:
            continue
        groups.setdefault(key, []).append(i)
    sig2, wts = [], []
    for idx in groups.values():
        if len(idx) < 3:
            continue
        idx = sorted(idx, key=lambda i: comparison.cells[i]["band_hz"])
        e = np.array([comparison.cells[i]["error_db"] for i in idx])
        s = 1.4826 * np.median(np.abs(np.diff(e))) / math.sqrt(2.0)
        for i in idx:
            sig2.append(s ** 2)
            wts.append(comparison.cells[i]["weight"] ** 2)
    if not sig2:
        return None
    n_all = len(comparison.cells)
    return float(math.sqrt(np.sum(np.array(sig2) * np.array(wts)) / n_all))


@dataclass
class CandidateResult:
    """One candidate effect (or combination) fitted to the set."""

    effect: str
    params: dict
    error: float
    heldout_error: float
    score: float
    improvement: float
    identifiable: bool
    identifiability: dict
    k: int
    nfev: int
    effects: tuple = ()
    fold_params: dict = field(default_factory=dict)
    residuals: np.ndarray = None
    heldout_residuals: np.ndarray = None
    time_s: float = 0.0
    error_msg: str = ""

    def row(self, basis):
        return {"effect": self.effect, "params": {k: _round(v) for k, v in self.params.items()},
                "error": _round(self.error), "heldout_error": _round(self.heldout_error),
                "improvement": _round(self.improvement), "identifiable": bool(self.identifiable),
                "score": _round(self.score), "n_params": self.k, "improvement_basis": basis,
                "identifiability": self.identifiability, "fold_params": self.fold_params,
                "nfev": self.nfev, "time_s": _round(self.time_s, 3)}


def _round(x, nd=6):
    if x is None:
        return None
    if isinstance(x, float):
        if not math.isfinite(x):
            return None
        return float(f"{x:.{nd}g}")
    return x


# ----------------------------------------------------------------------------- the fitter
class _Fitter:
    def __init__(self, mset, processing, n_cells):
        from linveh.workbench.comparison import compare
        self._compare = compare
        self.mset = mset
        self.processing = processing
        self.n = n_cells
        self.nfev = 0

    def residuals(self, model):
        self.nfev += 1
        try:
            r = self._compare(self.mset, model, processing=self.processing).residuals()
        except (ValueError, np.linalg.LinAlgError, FloatingPointError):
            return np.full(self.n, _BAD_RESIDUAL_DB)
        if r.size != self.n or not np.all(np.isfinite(r)):
            return np.full(self.n, _BAD_RESIDUAL_DB)
        return r

    def fit(self, model, specs, mask=None, u0=None, grid=True, max_nfev=None, grid_idx=None):
        """Least squares over u; returns (u, values, full residuals, jacobian on mask).

        ``u0``: start (scaled); ``grid``: also try a coarse grid over the parameters
        ``grid_idx`` (default all), the others held at ``u0``.
        """
        from scipy.optimize import least_squares
        k = len(specs)
        sel = slice(None) if mask is None else mask

        def fun(u):
            return self.residuals(model.with_values(_to_x(u, specs)))[sel]

        starts = []
        if u0 is not None:
            starts.append(np.asarray(u0, float))
        if grid:
            gi = list(range(k)) if grid_idx is None else list(grid_idx)
            kg = len(gi)
            pts = list(np.linspace(0.02, 0.98, 16)) if kg == 1 else [0.05, 0.28, 0.5, 0.72, 0.95]
            mesh = np.array(np.meshgrid(*[pts] * kg, indexing="ij")).reshape(kg, -1).T if kg <= 2 else \
                np.array([[0.5] * kg])
            base_u = np.asarray(u0, float) if u0 is not None else np.full(k, 0.5)
            for m in mesh:
                uu = base_u.copy()
                uu[gi] = m
                starts.append(uu)
        if not starts:
            starts.append(np.full(k, 0.5))
        best, best_c = None, np.inf
        for s in starts:
            c = float(np.sum(fun(s) ** 2))
            if c < best_c:
                best, best_c = s, c
        res = least_squares(fun, best, bounds=(np.zeros(k), np.ones(k)), diff_step=1e-2,
                            xtol=1e-4, ftol=1e-6, gtol=1e-8, max_nfev=max_nfev or 30 * k + 20)
        u = res.x
        if float(np.sum(res.fun ** 2)) > best_c:
            u = best
        vals = _to_x(u, specs)
        full = self.residuals(model.with_values(vals))
        return u, vals, full, res.jac


def _identifiability(u, jac, resid, specs):
    out = {}
    k = len(specs)
    n = resid.size
    J = np.asarray(jac, float)
    norms = np.linalg.norm(J, axis=0) if J.size else np.zeros(k)
    s2 = float(np.sum(resid ** 2)) / max(n - k, 1)
    try:
        cov = s2 * np.linalg.pinv(J.T @ J)
        se = np.sqrt(np.maximum(np.diag(cov), 0.0))
    except np.linalg.LinAlgError:
        se = np.full(k, np.inf)
    top = max(norms.max() if norms.size else 0.0, 1e-300)
    for i, (full, p, lg) in enumerate(specs):
        par = full.partition(".")[2]
        reason = ""
        if u[i] <= 0.005 or u[i] >= 0.995:
            bound = p.min if u[i] <= 0.005 else p.max
            reason = f"at its bound ({par} = {bound:g} {p.unit}".rstrip() + ")"
        elif norms[i] < 0.01 * top or norms[i] == 0:
            reason = "no sensitivity (Jacobian column < 1 % of the largest)"
        elif not np.isfinite(se[i]) or se[i] > 1.0:
            reason = "standard error larger than the whole bound range"
        out[par] = {"identifiable": reason == "", "reason": reason or "determined by the data",
                    "se_fraction_of_range": _round(float(se[i]) if np.isfinite(se[i]) else None, 4),
                    "sensitivity_db": _round(float(norms[i]), 4)}
    return out


# ----------------------------------------------------------------------------- Diagnosis
@dataclass
class Diagnosis:
    """Result of :func:`diagnose` (``to_json``, ``report``, ``plots``)."""

    vehicle: str
    baseline_error: float
    ranking: list
    selected: list
    final_error: float
    final_heldout_error: float
    heldout_scheme: str
    improvement_basis: str
    noise_floor_db: float
    n_cells: int
    steps: list
    time_s: float
    set_path: str = ""
    candidates_skipped: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    baseline_comparison: object = None
    final_comparison: object = None
    comparisons: dict = field(default_factory=dict)
    final_model: object = None
    base_model: object = None
    mset: object = None
    step_comparisons: list = field(default_factory=list)
    processing: object = None

    def to_dict(self):
        basis = self.improvement_basis
        return {"vehicle": self.vehicle, "metric": METRIC,
                "baseline_error": _round(self.baseline_error),
                "ranking": [r.row(basis) for r in self.ranking],
                "selected": list(self.selected),
                "final_error": _round(self.final_error),
                "final_heldout_error": _round(self.final_heldout_error),
                "final_params": ({k: _round(v) for k, v in self.final_model.parameters.values().items()}
                                 if self.final_model is not None else {}),
                "heldout_scheme": self.heldout_scheme, "improvement_basis": basis,
                "selection_rule": (f"add while the score falls by >= {MARGIN:.0%} and the explained part "
                                   "sqrt(D_cur^2 - D_new^2) exceeds the noise floor"),
                "noise_floor_db": _round(self.noise_floor_db), "n_cells": self.n_cells,
                "steps": self.steps, "candidates_skipped": self.candidates_skipped,
                "notes": self.notes, "time_s": _round(self.time_s, 3), "set": self.set_path}

    def to_json(self, path=None, force=False):
        """The issue's JSON (plus extras). With ``path``, also write it (refuses to overwrite unless ``force``)."""
        text = json.dumps(self.to_dict(), indent=2) + "\n"
        if path is not None:
            path = Path(path)
            if path.exists() and not force:
                raise FileExistsError(f"{path} exists; pass force=True to overwrite it")
            path.write_text(text)
        return text

    def report(self) -> str:
        """Plain-text report: baseline, ranking table, selection, identifiability, caveats."""
        L = [f"Diagnosis of {self.set_path or 'a measurement set'} ({self.vehicle}, {self.n_cells} cells)",
             f"baseline discrepancy D = {self.baseline_error:.3f} dB; held-out scheme: {self.heldout_scheme}",
             "noise floor (data scatter): " + (f"{self.noise_floor_db:.3f} dB" if self.noise_floor_db
                                                 is not None else "not estimable (no spectra)"),
             "", f"{'rank':<5}{'effect':<24}{'D fit':>8}{'D held':>8}{'score':>8}{'improv':>8}  ident  params"]
        for i, r in enumerate(self.ranking, 1):
            ps = ", ".join(f"{k}={v:.4g}" for k, v in r.params.items())
            L.append(f"{i:<5}{r.effect:<24}{r.error:8.3f}{r.heldout_error:8.3f}{r.score:8.3f}"
                     f"{r.improvement:8.1%}  {'yes' if r.identifiable else 'NO ':<5}  {ps}")
        L.append("")
        for r in self.ranking:
            for par, d in r.identifiability.items():
                if not d["identifiable"]:
                    L.append(f"  {r.effect}.{par}: this data cannot reveal it ({d['reason']})")
        if self.candidates_skipped:
            L.append("not tried: " + "; ".join(f"{k} ({v})" for k, v in self.candidates_skipped.items()))
        L.append("")
        L.append("selected: " + (", ".join(self.selected) if self.selected else "nothing (no effect lowers the "
                                 "held-out score by a significant margin)"))
        for s in self.steps:
            L.append(f"  step {s['step']}: {s['candidate']}: score {s['score_before']:.3f} -> "
                     f"{s['score_after']:.3f} dB ({'accepted' if s['accepted'] else 'rejected'}: {s['why']})")
        L.append(f"final discrepancy {self.final_error:.3f} dB in-sample, {self.final_heldout_error:.3f} dB held-out "
                 f"(baseline {self.baseline_error:.3f} dB); {self.time_s:.1f} s")
        for n in self.notes:
            L.append("note: " + n)
        return "\n".join(L)

    def plots(self, outdir=None):
        """Figures: error maps before/after each selected effect, PSD and shake-gain overlays.

        Returns
        -------
        dict
            name -> matplotlib Figure (saved as ``<outdir>/<name>.png`` when ``outdir`` is given).
        """
        figs = diagnosis_figures(self)
        if outdir is not None:
            outdir = Path(outdir)
            outdir.mkdir(parents=True, exist_ok=True)
            for name, fig in figs.items():
                fig.savefig(outdir / f"{name}.png", dpi=90, bbox_inches="tight")
        return figs


# ----------------------------------------------------------------------------- figures
def diagnosis_figures(d: Diagnosis, max_runs=4) -> dict:
    """Figures of a diagnosis (matplotlib ``Figure`` objects, Agg-safe).

    * ``error_map_<i>``: the comparison's band error map at the baseline and after
      each selected effect (cumulative);
    * ``psd_<run>``: measured PSDs of ride/psd runs with the baseline and final
      model's predictions (same processing as the comparison);
    * ``shake_<run>``: measured and predicted shake gains per level and channel;
    * ``rms``: measured, baseline and final RMS values of rms runs.
    """
    from matplotlib.figure import Figure
    from linveh.workbench.comparison import measured_ride_psd
    figs = {}
    vmax = None
    if d.step_comparisons:
        vmax = max(max(abs(c["error_db"]) for c in comp.cells) for _, comp in d.step_comparisons)
    for i, (label, comp) in enumerate(d.step_comparisons):
        figs[f"error_map_{i}"] = comp.plot_map(vmax_db=max(vmax, 1.0),
                                               title=f"{d.vehicle}: {label}, D = {comp.overall:.2f} dB")
    if d.mset is None:
        return figs
    models = [("baseline", d.base_model)]
    if d.selected:
        models.append(("+ " + " + ".join(d.selected), d.final_model))
    nr = 0
    for run in d.mset.runs:
        if run.kind in ("ride", "psd") and nr < max_runs:
            nr += 1
            if run.kind == "ride":
                f, meas, _ = measured_ride_psd(run, d.processing)
            else:
                m = run.data.f_hz > 0
                f, meas = run.data.f_hz[m], {c: p[m] for c, p in run.data.channels.items()}
            surf = d.mset.surfaces[run.surface]
            chans = list(meas)
            fig = Figure(figsize=(6.5, 2.2 * len(chans)))
            band = (f >= 0.3) & (f <= 35.0)
            for j, ch in enumerate(chans):
                ax = fig.add_subplot(len(chans), 1, j + 1)
                ax.loglog(f[band], meas[ch][band], color="k", lw=0.8, label="measured")
                for (lab, mdl), col in zip(models, ("tab:blue", "tab:red")):
                    pr = mdl.predict_psd(surf, run.speed_mph, f[band], processing=d.processing)
                    ax.loglog(f[band], pr[ch], color=col, lw=1.2, label=lab)
                unit = "g" if ch in ("bounce", "wheel") else "rad/s^2"
                ax.set_ylabel(f"{ch} PSD ({unit})^2/Hz", fontsize=8)
                ax.grid(True, which="both", alpha=0.3)
                if j == 0:
                    ax.set_title(f"{d.vehicle} run {run.id} ({run.surface}, {run.speed_mph:g} mph)", fontsize=9)
                    ax.legend(fontsize=7)
            ax.set_xlabel("frequency (Hz)")
            fig.tight_layout()
            figs[f"psd_{run.id}"] = fig
        elif run.kind == "shake":
            res = run.data
            keys = list(dict.fromkeys(zip(res.level, res.input, res.channel)))
            fig = Figure(figsize=(6.5, 2.0 * len(keys)))
            preds = [(lab, np.asarray(mdl.shake_gains(res))) for lab, mdl in models]
            for j, (lev, inp, ch) in enumerate(keys):
                ax = fig.add_subplot(len(keys), 1, j + 1)
                idx = np.flatnonzero((res.level == lev) & (res.input == inp) & (res.channel == ch))
                idx = idx[np.argsort(res.freq_hz[idx])]
                ax.loglog(res.freq_hz[idx], res.gain[idx], "ko", ms=3, label="measured")
                for (lab, g), col in zip(preds, ("tab:blue", "tab:red")):
                    ax.loglog(res.freq_hz[idx], g[idx], "-", color=col, label=lab)
                unit = "g/g" if ch in ("bounce", "wheel") else "(rad/s^2)/g"
                ax.set_ylabel(f"{ch} gain ({unit})", fontsize=8)
                ax.set_title(f"shake {run.id}: level {lev}, input {inp}", fontsize=8)
                ax.grid(True, which="both", alpha=0.3)
                if j == 0:
                    ax.legend(fontsize=7)
            ax.set_xlabel("frequency (Hz)")
            fig.tight_layout()
            figs[f"shake_{run.id}"] = fig
    rms_cells = [(i, c) for i, c in enumerate(d.baseline_comparison.cells) if c["kind"] == "rms"]
    if rms_cells:
        fig = Figure(figsize=(max(5.0, 0.6 * len(rms_cells) + 2), 3.2))
        ax = fig.add_subplot(1, 1, 1)
        x = np.arange(len(rms_cells))
        ax.bar(x - 0.27, [c["measured"] for _, c in rms_cells], 0.27, color="k", label="measured")
        ax.bar(x, [c["predicted"] for _, c in rms_cells], 0.27, color="tab:blue", label="baseline")
        if d.selected:
            fin = [c for c in d.final_comparison.cells if c["kind"] == "rms"]
            ax.bar(x + 0.27, [c["predicted"] for c in fin], 0.27, color="tab:red",
                   label="+ " + " + ".join(d.selected))
        ax.set_xticks(x)
        ax.set_xticklabels([f"{c['surface']} {c['speed_mph']:g} {c['channel']}" for _, c in rms_cells],
                           rotation=60, fontsize=7)
        ax.set_ylabel("RMS (g or rad/s^2)")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
        ax.set_title(f"{d.vehicle}: RMS measured vs predicted", fontsize=9)
        fig.tight_layout()
        figs["rms"] = fig
    return figs


# ----------------------------------------------------------------------------- main entry
def diagnose(mset_or_path, candidates=None, progress=True, base_model=None, processing=None,
             max_selected=3, margin=MARGIN) -> Diagnosis:
    """Rank candidate effects by how much of the discrepancy each removes, and select.

    Parameters
    ----------
    mset_or_path : MeasurementSet or path
        A measurement set or its folder (``manifest.json``).
    candidates : iterable of str, optional
        Effect names (default: every catalog effect applying to the vehicle and
        the set's data kinds).
    progress : bool or callable
        Progress messages on stderr (or to the callable).
    base_model : VehicleModel, optional
        The model to diagnose (default: the seed's vehicle, no effects).
    processing : None or dict or callable
        Passed to :func:`linveh.workbench.comparison.compare`.
    max_selected : int
        At most this many effects are selected.
    margin : float
        Required relative fall of the score (default 0.10).

    Returns
    -------
    Diagnosis
    """
    from linveh.workbench.comparison import compare
    from linveh.workbench import VehicleModel, catalog
    t0 = time.perf_counter()
    say = _Progress(progress)
    if isinstance(mset_or_path, (str, Path)):
        from linveh.io import load_measurements
        mset = load_measurements(mset_or_path)
    else:
        mset = mset_or_path
    vehicle = mset.vehicle
    base = base_model if base_model is not None else VehicleModel(vehicle)
    kinds = {r.kind for r in mset.runs}
    cat = catalog()
    skipped = {}
    if candidates is None:
        names = []
        for n, cls in cat.items():
            e = cls()
            if n in base.effect_names:
                continue
            if vehicle not in e.vehicles:
                skipped[n] = f"does not apply to the {vehicle}"
            elif not set(e.reveals) & kinds:
                skipped[n] = f"cannot be seen in {sorted(kinds)} data (reveals {list(e.reveals)})"
            else:
                names.append(n)
    else:
        names = []
        for n in candidates:
            if n not in cat:
                raise ValueError(f"candidates: unknown effect {n!r}; known: {', '.join(sorted(cat))}")
            if vehicle not in cat[n]().vehicles:
                raise ValueError(f"candidates: effect {n!r} does not apply to the {vehicle}")
            names.append(n)
    say(f"{vehicle}: {len(mset.runs)} runs ({', '.join(sorted(kinds))}); candidates: {', '.join(names)}")
    comp0 = compare(mset, base, processing=processing)
    D0 = comp0.overall
    n = len(comp0.cells)
    folds, scheme = _fold_keys(mset, comp0.cells)
    fold_ids = list(dict.fromkeys(folds)) if folds is not None else []
    basis = "held-out" if folds is not None else "in-sample"
    nf = noise_floor(comp0)
    say(f"baseline D = {D0:.3f} dB over {n} cells; {scheme}; noise floor "
        + (f"{nf:.3f} dB" if nf is not None else "n/a"))
    fitter = _Fitter(mset, processing, n)
    folds_arr = np.array(folds, dtype=object) if folds is not None else None

    def evaluate(model, fit_names, label, start_values=None):
        """Fit ``fit_names``' parameters of ``model``; held-out; identifiability.

        ``start_values``: ``{"<effect>.<param>": value}`` of already fitted effects (the
        grid then covers only the new effect's parameters)."""
        te = time.perf_counter()
        nfev0 = fitter.nfev
        specs = _specs(model, fit_names)
        k = len(specs)
        u0, gidx = None, None
        if start_values:
            cur = model.parameters.values()
            cur.update(start_values)
            u0 = _to_u(cur, specs)
            gidx = [i for i, (full, _, _) in enumerate(specs) if full not in start_values]
        u, vals, full, jac = fitter.fit(model, specs, u0=u0, grid=True, grid_idx=gidx)
        D_fit = float(np.sqrt(np.mean(full ** 2)))
        fold_params = {}
        if folds_arr is not None:
            ho = np.empty(n)
            for fid in fold_ids:
                test = folds_arr == fid
                _, v_f, full_f, _ = fitter.fit(model, specs, mask=~test, u0=u, grid=False,
                                               max_nfev=15 * k + 10)
                ho[test] = full_f[test]
                fold_params[str(fid)] = {kk.partition(".")[2] if len(fit_names) == 1 else kk: _round(x)
                                         for kk, x in v_f.items()}
            D_ho = float(np.sqrt(np.mean(ho ** 2)))
        else:
            ho = full
            D_ho = D_fit
        score = D_ho * math.sqrt(1.0 + 2.0 * k / n)
        ident = _identifiability(u, jac, full, specs)
        ok = all(d["identifiable"] for d in ident.values())
        params = {(kk.partition(".")[2] if len(fit_names) == 1 else kk): x for kk, x in vals.items()}
        res = CandidateResult(effect=label, params=params, error=D_fit, heldout_error=D_ho, score=score,
                              improvement=1.0 - score / D0 if D0 > 0 else 0.0, identifiable=ok,
                              identifiability=ident, k=k, nfev=fitter.nfev - nfev0,
                              effects=tuple(fit_names), fold_params=fold_params, residuals=full,
                              heldout_residuals=ho, time_s=time.perf_counter() - te)
        res._values = vals
        res._model = model.with_values(vals)
        return res

    ranking = []
    for name in names:
        say(f"fitting {name} ...")
        try:
            r = evaluate(base.with_effect(name), [name], name)
        except Exception as err:                 # a failing candidate must not hide the others
            skipped[name] = f"fit failed: {type(err).__name__}: {err}"
            say(f"  {name}: failed ({err})")
            continue
        ranking.append(r)
        say(f"  {name}: D fit {r.error:.3f}, held-out {r.heldout_error:.3f}, score {r.score:.3f} dB "
            f"({r.improvement:+.0%}), {r.nfev} evaluations, {r.time_s:.1f} s")
    ranking.sort(key=lambda r: r.score)
    comps = {"baseline": comp0}
    for r in ranking:
        try:
            comps[r.effect] = compare(mset, r._model, processing=processing)
        except ValueError:
            pass
    # systematic model error only inflates the band-to-band scatter: the smallest estimate over
    # the baseline and every fitted candidate is the data's own scatter (an upper bound)
    floors = [x for x in (noise_floor(c) for c in comps.values()) if x is not None]
    nf = min(floors) if floors else None
    say("noise floor (min over baseline and fitted candidates): " + (f"{nf:.3f} dB" if nf is not None else "n/a"))

    # greedy forward selection
    selected, steps = [], []
    step_models = [("baseline", base)]
    cur_model, cur_score, cur_D = base, D0, D0
    pool = list(ranking)
    step = 0
    while pool and len(selected) < max_selected:
        step += 1
        if step == 1:
            trials = [pool[0]]
        else:
            trials = []
            tryset = [r for r in pool if r.improvement > 0][:3]
            if n < 50:                   # small sets are cheap: fill up to three candidates
                tryset += [r for r in pool if r not in tryset][:3 - len(tryset)]
            for r in tryset:
                say(f"step {step}: fitting {'+'.join(selected + [r.effect])} ...")
                m = cur_model.with_effect(r.effect)
                try:
                    t = evaluate(m, selected + [r.effect], "+".join(selected + [r.effect]),
                                 start_values=cur_model.parameters.values())
                except Exception as err:
                    say(f"  failed: {err}")
                    continue
                t._new = r.effect
                trials.append(t)
            if not trials:
                break
        best = min(trials, key=lambda t: t.score)
        new_name = getattr(best, "_new", best.effect)
        drop = cur_score - best.score
        explained = math.sqrt(max(cur_score ** 2 - best.score ** 2, 0.0))
        nf_ok = nf is None or explained > nf
        rel_ok = drop >= margin * cur_score
        accepted = rel_ok and nf_ok
        why = []
        why.append(f"score falls {drop / cur_score:.1%} ({'>=' if rel_ok else '<'} {margin:.0%})" if cur_score > 0
                   else "zero baseline")
        if nf is not None:
            why.append(f"explained {explained:.3f} dB {'>' if nf_ok else '<='} noise floor {nf:.3f} dB")
        steps.append({"step": step, "candidate": new_name, "score_before": _round(cur_score),
                      "score_after": _round(best.score), "accepted": bool(accepted), "why": "; ".join(why)})
        if not accepted:
            break
        selected.append(new_name)
        cur_model = best._model
        step_models.append((f"+ {new_name}", cur_model))
        cur_score, cur_D = best.score, best.heldout_error
        pool = [r for r in pool if r.effect != new_name]
        say(f"selected {new_name}: score {cur_score:.3f} dB")
    final_comp = (comps.get(selected[0]) if len(selected) == 1 else compare(mset, cur_model, processing=processing)) \
        if selected else comp0
    step_comps = [("baseline", comp0)]
    for i, (lab, m) in enumerate(step_models[1:], 1):
        step_comps.append((" ".join(l for l, _ in step_models[1:i + 1]),
                           final_comp if i == len(step_models) - 1 else compare(mset, m, processing=processing)))
    notes = []
    if basis == "in-sample":
        notes.append("the set has one run: improvements are in-sample (nothing could be held out)")
    if n < 30:
        notes.append(f"only {n} numbers are fitted: a 1-2 parameter effect can absorb a large share of so few "
                     "errors; treat the ranking as suggestive, not as identification")
    if kinds == {"rms"}:
        notes.append("RMS values carry no spectral shape: effects that change the spectrum's shape "
                     "(envelopment, processing) are confounded with level changes")
    el = time.perf_counter() - t0
    say(f"done in {el:.1f} s ({fitter.nfev} model comparisons); selected: {selected or 'nothing'}")
    return Diagnosis(vehicle=vehicle, baseline_error=D0, ranking=ranking, selected=selected,
                     final_error=float(final_comp.overall), final_heldout_error=float(cur_D),
                     heldout_scheme=scheme, improvement_basis=basis, noise_floor_db=nf, n_cells=n,
                     steps=steps, time_s=el, set_path=str(getattr(mset, "path", "") or ""),
                     candidates_skipped=skipped, notes=notes, baseline_comparison=comp0,
                     final_comparison=final_comp, comparisons=comps, final_model=cur_model,
                     base_model=base, mset=mset, step_comparisons=step_comps, processing=processing)
