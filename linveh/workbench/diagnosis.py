"""Diagnosis: which physical effect — or which wrong parameter — is the model missing?

:func:`diagnose` compares a measurement set with the base model
(:func:`linveh.workbench.comparison.compare`, overall discrepancy D in dB) and tries every
*hypothesis* that applies to the vehicle and can be seen in the set's kinds of data: the
effects of the catalog (:mod:`linveh.workbench.effects`, a user's registered ones included) and
the parameter hypotheses ``parameter:<name>`` (:mod:`linveh.workbench.parameters`: a stiffness,
damping, mass, inertia or geometry of the base model is wrong, bounded ×0.5 … ×2).

1. **fit** (:mod:`linveh.workbench.fitting`): bounded least squares of the hypothesis's
   parameters on the comparison's residuals (mean square = D²), from the best point of a start
   grid.
2. **held-out score**: each fold (a run when the set has two or more; in a single rms run the
   (surface, speed) conditions; in a single shake run the levels) is predicted by a fit that did
   not see it. D_ho = √(mean over all cells of ρ²) with the comparison's weights ρ (so D_ho is
   comparable with D). Trials are ranked by the linearized refit (one Gauss–Newton step per
   fold, no model evaluation); the winner of each selection step is confirmed by exact refits.
   One fold only (one ride or psd run): the score is in-sample and the report says so.
3. **penalty for added parameters**: score = D_ho·√(1 + 2k/n) (k fitted parameters, n cells),
   the square root of Akaike's final prediction error factor.
4. **improvement** = 1 − score/D.
5. **selection** (:mod:`linveh.workbench.selection`): forward, every remaining hypothesis refitted
   on top of the current selection at every step, accepted while the score falls by ≥ 10 %
   (``margin``) *and* the explained part √(S_cur² − S_new²) exceeds the noise floor σ_n; a
   backward check after each addition. Nothing is selected when the baseline already passes the
   residual test (verdict "nothing to explain").
6. **noise and verdict** (:mod:`linveh.workbench.verdict`): per-cell noise σ_i from the data
   (band-to-band scatter, the sampling scatter of a band power, a stated RMS uncertainty); a
   χ² test per (run, channel) group at a family-wise 1 %; the verdict "explained", "partly
   explained", "not explained" or "nothing to explain".
7. **ambiguity** (:mod:`linveh.workbench.ambiguity`): hypotheses the selection rule cannot tell
   from the selected one are reported as ``alternatives``, each with the measurement that would
   separate the two fitted models best.
8. **uncertainty** (:mod:`linveh.workbench.uncertainty`): a 95 % interval per fitted parameter
   (Jacobian, or a profile where a bound makes it one-sided); parameters the data cannot
   determine are flagged ``identifiable: false``.
9. **time-domain check** (:mod:`linveh.workbench.timecheck`): a selection with an
   amplitude-dependent effect is simulated with :mod:`linveh.nonlinear` on the set's road
   conditions; the gap between the linearized and the simulated band powers is reported.

Speed: band integration is one cached matrix product (:func:`~linveh.workbench.comparison.band_matrix`),
the measured Welch PSDs are cached per run, the model side is the frequency-domain engine of
:class:`~linveh.workbench.model.VehicleModel` (modal decomposition cached per structure,
equivalent-linear fixed points warm-started, from solutions of the same diagnosis only:
:func:`~linveh.workbench.model.fresh_warm_starts`), held-out ranking costs no evaluation, and
``n_jobs`` fits a step's hypotheses in forked worker processes with the same result
(6-run ride set, 16 hypotheses, quiet 2-core machine: 5.9 s serial, 3.5 s with ``n_jobs=2``;
``benchmarks/bench_diagnosis.py``).
"""

from __future__ import annotations

import copy
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from linveh.io import NAMED_SETS, load_measurements
from linveh.numfmt import REL_NOISE, num
from linveh.workbench.ambiguity import about_as_well, describe_measurement, separating_measurement
from linveh.workbench.comparison import compare, measured_ride_psd
from linveh.workbench.fitting import (FIT_ERRORS, Fitter, heldout_exact, heldout_linearized, run_in_workers,
                                      specs_of, to_unit, to_values)
from linveh.workbench.hypothesis import catalog
from linveh.workbench.model import VehicleModel, fresh_warm_starts, merge_warm
from linveh.workbench.parameters import ParameterHypothesis, is_parameter, parameter_names
from linveh.workbench.selection import acceptance, score_key, stepwise
from linveh.workbench.timecheck import is_amplitude_dependent, time_domain_check
from linveh.workbench.uncertainty import parameter_uncertainty
from linveh.workbench.verdict import (ALPHA, RMS_UNCERTAINTY_DB, cell_sigma, decide, describe_failures,
                                      noise_floor_db, residual_tests)

__all__ = ["diagnose", "Diagnosis", "CandidateResult", "METRIC", "MARGIN", "noise_floor", "LEGEND"]

#: Relative fall of the held-out score required to add a hypothesis.
MARGIN = 0.10
#: Description of the metric, as in the JSON.
METRIC = ("overall discrepancy D (dB) of linveh.workbench.comparison: root of the mean over runs of each run's "
          "mean-square 1/3-octave band / shake-band / RMS error in dB; ranking score = held-out D x sqrt(1 + 2k/n)")
#: Legend of the ranking table's columns.
LEGEND = ("D fit: the discrepancy D (dB) of the hypothesis fitted to all data (in-sample); "
          "D held: D of held-out predictions (each run, condition or level predicted by a fit that did not "
          "see it); score: D held x sqrt(1 + 2k/n), k fitted parameters, n cells (lower is better); "
          "improv: 1 - score / baseline D, the share of the baseline discrepancy removed; "
          "ident: whether every fitted parameter is determined by the data (NO: at a bound or no sensitivity)")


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


def _round(x, nd=6):
    if x is None:
        return None
    if isinstance(x, (float, np.floating)):
        x = float(x)
        if not math.isfinite(x):
            return None
        return float(f"{x:.{nd}g}")
    return x


def _clean(x):
    """JSON-safe copy: numpy scalars to Python numbers, non-finite floats to None (no silent NaN in a file)."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(float(x)) else None
    if isinstance(x, np.ndarray):
        return _clean(x.tolist())
    return x


def _display_name(full, single):
    """``parameter:k_tire.value`` -> ``parameter:k_tire``; ``eff.par`` -> ``par`` (single) or ``eff.par``."""
    eff, _, par = full.rpartition(".")
    if is_parameter(eff):
        return eff
    return par if single else full


def noise_floor(comparison, rms_uncertainty_db=RMS_UNCERTAINTY_DB):
    """Noise floor σ_n (dB, in the units of D) of one comparison (:mod:`linveh.workbench.verdict`)."""
    return noise_floor_db(comparison, cell_sigma([comparison], rms_uncertainty_db))


@dataclass
class CandidateResult:
    """One hypothesis (or a set of them) fitted to the measurement set."""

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
    new: str = None
    heldout_method: str = "linearized"
    model: object = None
    u: np.ndarray = None
    jac: np.ndarray = None

    @property
    def _model(self):
        return self.model

    def __repr__(self):
        ps = ", ".join(f"{k}={_fmt(v)}" for k, v in self.params.items())
        return (f"<CandidateResult {self.effect}({ps}): D fit {self.error:.3f} dB, held-out "
                f"{self.heldout_error:.3f} dB, score {self.score:.3f} dB>")

    def row(self, basis):
        return {"effect": self.effect, "params": {k: _round(v) for k, v in self.params.items()},
                "error": _round(self.error), "heldout_error": _round(self.heldout_error),
                "improvement": _round(self.improvement), "identifiable": bool(self.identifiable),
                "score": _round(self.score), "n_params": self.k, "improvement_basis": basis,
                "heldout_method": self.heldout_method,
                "identifiability": {k: {kk: _round(vv) if not isinstance(vv, list) else [_round(x) for x in vv]
                                        for kk, vv in v.items()} for k, v in self.identifiability.items()},
                "fold_params": self.fold_params, "nfev": self.nfev, "time_s": _round(self.time_s, 3)}


def _value_words(model, full, value, info=None):
    """A fitted value in words, with its interval: "tire stiffness 1,190 lb/in instead of 915 (+30 %)"."""
    eff, _, par = full.rpartition(".")
    e = next((x for x, _ in model.effects if x.name == eff), None)
    p = model.parameters[full] if full in model.parameters else None
    span = p.max - p.min if p is not None else 0.0
    res = REL_NOISE * span if math.isfinite(span) else 0.0    # a value at a bound of 0 is 0, not 1e-14
    if isinstance(e, ParameterHypothesis):
        text = e.describe(value)
    else:
        unit = info.get("unit", "") if info else ""
        text = f"{eff}.{par} = {num(value, res):.4g} {unit}".rstrip()
    if info and info.get("ci95") and None not in info["ci95"]:
        lo, hi = info["ci95"]
        text += (f", 95 % interval {num(lo, res):.4g} to {num(hi, res):.4g}"
                 + (" (profile)" if info.get("ci_method") == "profile" else ""))
    if info and not info.get("identifiable", True):
        text += f" — NOT determined by the data ({info['reason']})"
    return text


# ----------------------------------------------------------------------------- Diagnosis
@dataclass
class Diagnosis:
    """Result of :func:`diagnose` (``to_json``, ``report``, ``plots``).

    ``print(d)`` shows :meth:`summary` (verdict, D before and after, what was selected, the final
    model); ``repr`` is one line; :meth:`report` is the whole text.

    Attributes
    ----------
    verdict : str
        ``"explained"``, ``"partly explained"``, ``"not explained"`` or ``"nothing to explain"``.
    baseline_error, final_error, final_heldout_error : float
        Overall discrepancy D (dB) of the base model, of the final model (in-sample) and of its
        held-out predictions.
    selected : list of str
        The hypotheses selected, in order.
    final_model : VehicleModel
        The base model with the selected hypotheses at their fitted values (the base model when
        nothing is selected): ``d.final_model.to_json("m.json")`` saves it,
        ``VehicleModel.from_json`` reads it back, ``linveh compare SET --model m.json`` compares it.
    final_comparison : Comparison
        :func:`~linveh.workbench.comparison.compare` of the set with :attr:`final_model` (for an
        amplitude-dependent selection refitted in the time domain, the time-domain corrected one).
    baseline_comparison : Comparison
        The same for the base model.
    ranking : list of CandidateResult
        Every single hypothesis fitted (step 1), best score first.
    """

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
    verdict: str = "not explained"
    excess_removed: float = None
    baseline_tests: list = field(default_factory=list)
    final_tests: list = field(default_factory=list)
    sigma: np.ndarray = None
    alternatives: list = field(default_factory=list)
    uncertainty: dict = field(default_factory=dict)
    time_check: dict = None
    closest: list = field(default_factory=list)
    rms_uncertainty_db: float = RMS_UNCERTAINTY_DB
    n_evaluations: int = 0

    # ------------------------------------------------------------------ summary
    def _headline(self):
        sel = ", ".join(self.selected) if self.selected else "nothing"
        return (f"Diagnosis of {self.set_path or 'a measurement set'} ({self.vehicle}): {self.verdict}; "
                f"D {self.baseline_error:.2f} dB -> {self.final_error:.2f} dB (held-out "
                f"{self.final_heldout_error:.2f} dB), selected: {sel}")

    def summary(self) -> str:
        """A few lines: the verdict with D before and after, what was selected with its fitted values,
        and the final model (:meth:`report` has the whole text). This is ``str(d)``."""
        lines = [self._headline()]
        if self.selected and self.final_model is not None:
            vals = self.final_model.parameters.values()
            lines.append("  fitted: " + "; ".join(_value_words(self.final_model, k, v, self.uncertainty.get(k))
                                                  for k, v in vals.items()))
        lines.append(f"  final model: {self.final_model!r}")
        return "\n".join(lines)

    def __str__(self):
        return self.summary()

    def __repr__(self):
        return f"<{self._headline()}>"

    # ------------------------------------------------------------------ numbers
    def final_params(self) -> dict:
        """Fitted values of the selection: ``"<effect>.<param>"`` and ``"parameter:<name>"`` keys."""
        if self.final_model is None:
            return {}
        return {_display_name(k, False): _round(v) for k, v in self.final_model.parameters.values().items()}

    def _tests_json(self, tests):
        return [{"run": t["run"], "kind": t["kind"], "channel": t["channel"], "input": t["input"],
                 "level": t["level"], "n": t["n"], "chi2": _round(t["chi2"], 5), "p_value": _round(t["p_value"], 4),
                 "fails": t["fails"], "mean_db": _round(t["mean_db"], 4), "rms_db": _round(t["rms_db"], 4),
                 "sigma_db": _round(t["sigma_db"], 4)} for t in tests]

    def to_dict(self):
        basis = self.improvement_basis
        steps = []
        for s in self.steps:
            s2 = {k: (_round(v) if isinstance(v, float) else v) for k, v in s.items() if k != "trials"}
            s2["trials"] = [{k: (_round(v) if isinstance(v, float) else v) for k, v in t.items()}
                            for t in s.get("trials", [])]
            steps.append(s2)
        return {"vehicle": self.vehicle, "metric": METRIC,
                "verdict": self.verdict,
                "baseline_error": _round(self.baseline_error),
                "ranking": [r.row(basis) for r in self.ranking],
                "selected": list(self.selected),
                "final_error": _round(self.final_error),
                "final_heldout_error": _round(self.final_heldout_error),
                "final_params": self.final_params(),
                "uncertainty": {_display_name(k, False): {kk: (_round(vv) if not isinstance(vv, list)
                                                               else [_round(x) for x in vv])
                                                          for kk, vv in v.items()}
                                for k, v in self.uncertainty.items()},
                "alternatives": [{k: (_round(v) if isinstance(v, float) else v) for k, v in a.items()}
                                 for a in self.alternatives],
                "excess_removed": _round(self.excess_removed),
                "residual_test": {"rule": (f"chi-square of each (run, channel) group's band errors against the "
                                           f"per-cell noise, family-wise alpha = {ALPHA:g} (Bonferroni); the "
                                           "selection's groups also on its held-out predictions"),
                                  "baseline": self._tests_json(self.baseline_tests),
                                  "final": self._tests_json(self.final_tests)},
                "time_check": self.time_check,
                "closest": self.closest,
                "heldout_scheme": self.heldout_scheme, "improvement_basis": basis,
                "selection_rule": (f"forward, every remaining hypothesis refitted on top of the selection; add while "
                                   f"the score falls by >= {MARGIN:.0%} and the explained part sqrt(S_cur^2 - S_new^2) "
                                   "exceeds the noise floor; backward check after each addition"),
                "noise_floor_db": _round(self.noise_floor_db), "n_cells": self.n_cells,
                "rms_uncertainty_db": self.rms_uncertainty_db,
                "steps": steps, "candidates_skipped": self.candidates_skipped,
                "notes": self.notes, "time_s": _round(self.time_s, 3), "n_evaluations": self.n_evaluations,
                "set": self.set_path}

    def to_json(self, path=None, force=False):
        """The issue's JSON (plus extras). With ``path``, also write it (refuses to overwrite unless ``force``)."""
        text = json.dumps(_clean(self.to_dict()), indent=2, allow_nan=False) + "\n"
        if path is not None:
            path = Path(path)
            if path.exists() and not force:
                raise FileExistsError(f"{path} exists; pass force=True to overwrite it")
            path.write_text(text)
        return text

    # ------------------------------------------------------------------ words
    def summary_sentences(self) -> list:
        """The words-first part of :meth:`report`: verdict, where the base model fails, what explains it,
        what remains, how sure, what to measure next (list of paragraphs)."""
        P = []
        nf = self.noise_floor_db
        head = {"nothing to explain": "NOTHING TO EXPLAIN: the base model agrees with these data within their noise.",
                "explained": "EXPLAINED: the selected hypotheses leave only noise.",
                "partly explained": "PARTLY EXPLAINED: the selected hypotheses remove much of the discrepancy, "
                                    "but what remains is still above the noise.",
                "not explained": "NOT EXPLAINED: no hypothesis tried accounts for the discrepancy; what "
                                 "remains is above the noise (the cause may be outside the catalog)."}[self.verdict]
        P.append(f"Verdict — {head} Baseline D = {self.baseline_error:.2f} dB, final D = {self.final_error:.2f} dB "
                 f"in-sample / {self.final_heldout_error:.2f} dB held-out, noise floor {nf:.2f} dB.")
        base_fail = describe_failures(self.baseline_comparison, self.baseline_tests, self.sigma, self.mset)
        if base_fail:
            P.append("Where the base model fails: " + "; ".join(base_fail) + ".")
        else:
            P.append(f"Where the base model fails: nowhere beyond the noise (every run and channel passes the "
                     f"χ² test at {ALPHA:.0%}).")
        if self.selected:
            vals = self.final_model.parameters.values()
            words = [_value_words(self.final_model, k, v, self.uncertainty.get(k)) for k, v in vals.items()]
            frac = "" if self.excess_removed is None else \
                f"; they remove {self.excess_removed:.0%} of the excess over the noise"
            P.append(f"What explains it: {', '.join(self.selected)} ({'; '.join(words)}){frac}.")
        elif self.verdict != "nothing to explain":
            P.append("What explains it: nothing that passes the selection rule (score falls >= "
                     f"{MARGIN:.0%} and explains more than the noise floor).")
        if self.verdict in ("partly explained", "not explained"):
            rem = describe_failures(self.final_comparison, self.final_tests, self.sigma, self.mset)
            P.append("What remains: " + ("; ".join(rem) if rem else "no single group fails, but the excess remains")
                     + ".")
            if self.closest:
                P.append("Closest hypotheses (not accepted): " + "; ".join(
                    f"{c['hypothesis']} (score {c['score']:.2f} dB)" for c in self.closest[:3]) + ".")
        sure = []
        if self.improvement_basis == "in-sample":
            sure.append("the set has one run, so the scores are in-sample (nothing could be held out)")
        bad = [(k, v) for k, v in self.uncertainty.items() if not v["identifiable"]]
        if bad:
            sure.append("not determined by the data: " + ", ".join(f"{_display_name(k, False)} ({v['reason']})"
                                                                    for k, v in bad))
        if self.time_check:
            sure.append(self.time_check.get("summary", ""))
        if self.alternatives:
            sure.append("AMBIGUOUS: " + "; ".join(
                f"{a['hypothesis']} explains the data about as well (held-out {a['heldout_error']:.2f} dB against "
                f"{a['selected_heldout_error']:.2f} dB for {a['instead_of']})" for a in self.alternatives))
        if sure:
            P.append("How sure: " + "; ".join(s for s in sure if s) + ".")
        elif self.selected:
            P.append("How sure: the held-out score separates the selection from every other hypothesis.")
        if self.alternatives:
            P.append("What to measure next: " + "; ".join(
                f"to tell {a['instead_of']} from {a['hypothesis']}: {describe_measurement(a['separating_measurement'])}"
                for a in self.alternatives) + ".")
        return P

    def report(self) -> str:
        """Plain-text report, words first: verdict, where the model fails, what explains it, what remains,
        how sure, what to measure next; then the ranking table (with its legend), the steps and notes.
        Never raises on a finished diagnosis (a failing part is replaced by a note)."""
        try:
            words = self.summary_sentences()
        except Exception as err:           # the report must never crash: say what failed instead
            words = [f"(the summary could not be written: {type(err).__name__}: {err})"]
        L = [f"Diagnosis of {self.set_path or 'a measurement set'} ({self.vehicle}, {self.n_cells} cells, "
             f"{len(self.mset.runs) if self.mset is not None else '?'} runs; held-out scheme: {self.heldout_scheme})",
             ""]
        L += words
        L += ["", "Ranking of single hypotheses (step 1)",
              f"{'rank':<5}{'hypothesis':<26}{'D fit':>8}{'D held':>8}{'score':>8}{'improv':>8}  ident  params"]
        for i, r in enumerate(self.ranking, 1):
            ps = ", ".join(f"{k}={_fmt(v)}" for k, v in r.params.items())
            L.append(f"{i:<5}{r.effect:<26}{_fmt(r.error, 8, 3)}{_fmt(r.heldout_error, 8, 3)}{_fmt(r.score, 8, 3)}"
                     f"{_pct(r.improvement):>8}  {'yes' if r.identifiable else 'NO ':<5}  {ps}")
        L.append("Legend: " + LEGEND + ".")
        L.append("")
        for r in self.ranking:
            for par, d in r.identifiability.items():
                if not d["identifiable"]:
                    L.append(f"  {r.effect} ({_display_name(par, True)}): this data cannot reveal it ({d['reason']})")
        if self.candidates_skipped:
            L.append("not tried: " + "; ".join(f"{k} ({v})" for k, v in self.candidates_skipped.items()))
        L.append("")
        L.append("Selection steps (each: the best trial; accepted or not, why):")
        for s in self.steps:
            tried = ", ".join(f"{t['hypothesis']} {_fmt(t['score'], 0, 3)}" for t in s.get("trials", [])[:6])
            more = len(s.get("trials", [])) - 6
            L.append(f"  step {s['step']} {s['action']} {s['candidate']}: score {_fmt(s['score_before'], 0, 3)} -> "
                     f"{_fmt(s['score_after'], 0, 3)} dB ({'accepted' if s['accepted'] else 'rejected'}: {s['why']})")
            if tried:
                L.append(f"      tried (score dB): {tried}" + (f", ... {more} more" if more > 0 else ""))
        L.append("selected: " + (", ".join(self.selected) if self.selected else "nothing")
                 + f" — verdict: {self.verdict}")
        L.append(f"final discrepancy {self.final_error:.3f} dB in-sample, {self.final_heldout_error:.3f} dB held-out "
                 f"(baseline {self.baseline_error:.3f} dB)")     # its run time is in the JSON (time_s), not the words
        for n in self.notes:
            L.append("note: " + n)
        return "\n".join(L)

    def plots(self, outdir=None):
        """Figures: error maps before/after each selected hypothesis, PSD and shake-gain overlays.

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


def _fmt(x, width=0, nd=4):
    if x is None or not isinstance(x, (int, float, np.floating)) or not math.isfinite(float(x)):
        return f"{'n/a':>{width}}"
    return f"{float(x):{width}.{nd}f}" if width else f"{float(x):.{nd}g}"


def _pct(x):
    if x is None or not math.isfinite(float(x)):
        return "n/a"
    return f"{float(x):.1%}"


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
    figs = {}
    vmax = None
    if d.step_comparisons:
        vmax = max(max(abs(c["error_db"]) for c in comp.cells) for _, comp in d.step_comparisons)
    for i, (label, comp) in enumerate(d.step_comparisons):
        figs[f"error_map_{i}"] = comp.plot_map(vmax_db=max(vmax, 1.0),
                                               title=f"{d.vehicle}: {label}, D = {comp.overall:.2f} dB",
                                               caption=(f"Band errors of the {label} model: rows are runs / "
                                                        "channels, columns 1/3-octave bands (Hz) and RMS "
                                                        "conditions; colour = 10·log10(measured/predicted) dB, "
                                                        "red = model too low; grey = no cell (not measured)."))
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


class _HeldOut:
    """The final comparison's cells with their held-out errors (ρ_ho / w): the residual test of predictions."""

    def __init__(self, comp, rho_ho):
        self.cells = [dict(c, error_db=float(r / c["weight"])) for c, r in zip(comp.cells, rho_ho)]
        self.channels = comp.channels          # the noise floors, for the verdict's floor term


def _final_tests(final_comp, current, sigma, selected, base_tests):
    """Residual tests of the selection: in-sample, and — where the set has folds — of the held-out predictions
    too (a group fails when either fails: a model explains the data only if it also predicts the runs it did
    not see within their noise; an in-sample fit alone can absorb structure it does not explain)."""
    if not selected:
        return base_tests
    tests = residual_tests(final_comp, sigma)
    if current is not None and current.heldout_method == "exact" and current.heldout_residuals is not None:
        ho = residual_tests(_HeldOut(final_comp, current.heldout_residuals), sigma)
        for t, h in zip(tests, ho):
            if h["fails"] and not t["fails"]:
                t.update(fails=True, heldout_chi2=h["chi2"], heldout_p_value=h["p_value"], failed_on="held-out")
    return tests


def _candidate_names(mset, base, candidates, parameters, skipped):
    vehicle = mset.vehicle
    kinds = {r.kind for r in mset.runs}
    cat = catalog(vehicle)
    if candidates is None:
        names = []
        for n, cls in cat.items():
            e = cls()
            if n in base.effect_names:
                continue
            if not e.applies_to(vehicle):
                skipped[n] = f"does not apply to the {mset.vehicle_name}"
            elif not set(e.reveals) & kinds:
                skipped[n] = f"cannot be seen in {sorted(kinds)} data (reveals {list(e.reveals)})"
            else:
                names.append(n)
        if parameters:
            names += [f"parameter:{p}" for p in parameter_names(vehicle, base.base_params())
                      if f"parameter:{p}" not in base.effect_names]
        return names
    names = []
    for n in candidates:
        if is_parameter(n):
            known = parameter_names(vehicle, base.base_params())
            if n.partition(":")[2] not in known:
                raise ValueError(f"candidates: unknown parameter hypothesis {n!r}; known: "
                                 + ", ".join(f"parameter:{k}" for k in known))
            names.append(n)
            continue
        if n not in cat:
            raise ValueError(f"candidates: unknown effect {n!r}; known: {', '.join(sorted(cat))} "
                             "and parameter:<name>")
        if not cat[n]().applies_to(vehicle):
            raise ValueError(f"candidates: effect {n!r} does not apply to the {mset.vehicle_name}")
        names.append(n)
    return names


@fresh_warm_starts()
def diagnose(mset_or_path, candidates=None, progress=True, base_model=None, processing=None,
             max_selected=3, margin=MARGIN, parameters=True, rms_uncertainty_db=RMS_UNCERTAINTY_DB,
             time_check=True, n_jobs=1) -> Diagnosis:
    """Rank hypotheses (effects and wrong parameters) by how much of the discrepancy each removes; select;
    test what remains against the noise.

    Parameters
    ----------
    mset_or_path : MeasurementSet or path
        A measurement set, its folder (``manifest.json``) or a shipped set's name (``"seed:trailer"``,
        ``"seed:truck"``: the seed's Table C-1, :func:`linveh.io.load_measurements`).
    candidates : iterable of str, optional
        Hypothesis names: effects of the catalog and ``parameter:<name>`` (default: every applicable
        effect and, with ``parameters``, every parameter hypothesis of the vehicle).
    progress : bool or callable
        Progress messages on stderr (or to the callable).
    base_model : VehicleModel, optional
        The model to diagnose (default: the seed's vehicle, no effects).
    processing : None or dict or callable
        Passed to :func:`linveh.workbench.comparison.compare`.
    max_selected : int
        At most this many hypotheses are selected.
    margin : float
        Required relative fall of the score (default 0.10).
    parameters : bool
        Include the parameter hypotheses in the default candidates.
    rms_uncertainty_db : float
        Measurement uncertainty of an RMS value (dB of power) for the residual test.
    time_check : bool
        Check a selection with an amplitude-dependent effect in the time domain.
    n_jobs : int
        Worker processes fitting the hypotheses of a step (step 1's single fits, later steps' fits on
        top of the selection) in parallel (forked; 1: all in this process). The result does not
        depend on it (:func:`linveh.workbench.fitting.run_in_workers`); timings aside, the Diagnosis
        is the same.

    Returns
    -------
    Diagnosis
    """
    if isinstance(n_jobs, bool) or not isinstance(n_jobs, (int, np.integer)) or n_jobs < 1:
        raise ValueError(f"n_jobs: expected a whole number >= 1 (worker processes), got {n_jobs!r}")
    t0 = time.perf_counter()
    say = _Progress(progress)
    mset = load_measurements(mset_or_path) if isinstance(mset_or_path, (str, Path)) else mset_or_path
    vehicle = mset.vehicle
    base = base_model if base_model is not None else VehicleModel(vehicle)
    kinds = {r.kind for r in mset.runs}
    skipped = {}
    names = _candidate_names(mset, base, candidates, parameters, skipped)
    say(f"{mset.vehicle_name}: {len(mset.runs)} runs ({', '.join(sorted(kinds))}); {len(names)} hypotheses")
    comp0 = compare(mset, base, processing=processing)
    D0 = comp0.overall
    if not math.isfinite(D0):
        raise ValueError("diagnose: the baseline discrepancy is not finite (a measured value the model cannot "
                         "be compared with)")
    n = len(comp0.cells)
    folds, scheme = _fold_keys(mset, comp0.cells)
    fold_ids = list(dict.fromkeys(folds)) if folds is not None else []
    folds_arr = np.array(folds, dtype=object) if folds is not None else None
    basis = "held-out" if folds is not None else "in-sample"
    fitter = Fitter(mset, processing, n)
    cache = {}

    def result(model, names_, specs, u, full, jac, new, exact, te, nfev0):
        k = len(specs)
        D_fit = float(np.sqrt(np.mean(full ** 2)))
        fold_params = {}
        if folds_arr is not None:
            if exact:
                ho, fold_u = heldout_exact(fitter, model, specs, u, folds_arr, fold_ids)
            else:
                ho, fold_u = heldout_linearized(u, full, jac, folds_arr, fold_ids)
            for fid, uf in fold_u.items():
                fold_params[str(fid)] = {_display_name(kk, len(names_) == 1): _round(x)
                                         for kk, x in to_values(uf, specs).items()}
            D_ho = float(np.sqrt(np.mean(ho ** 2)))
        else:
            ho, D_ho = full, D_fit
        score = D_ho * math.sqrt(1.0 + 2.0 * k / n)
        objective = (lambda uu: fitter.residuals(model.with_values(to_values(uu, specs)))) if exact else None
        ident = parameter_uncertainty(u, jac, full, specs, objective=objective)
        vals = to_values(u, specs)
        params = {_display_name(kk, len(names_) == 1): x for kk, x in vals.items()}
        return CandidateResult(
            effect="+".join(names_), params=params, error=D_fit, heldout_error=D_ho, score=score,
            improvement=1.0 - score / D0 if D0 > 0 else 0.0,
            identifiable=all(d["identifiable"] for d in ident.values()),
            identifiability={(_display_name(kk, len(names_) == 1) if len(names_) > 1 else kk.rpartition(".")[2]): v
                             for kk, v in ident.items()},
            k=k, nfev=fitter.nfev - nfev0, effects=tuple(names_), fold_params=fold_params, residuals=full,
            heldout_residuals=ho, time_s=time.perf_counter() - te, new=new,
            heldout_method=("exact" if exact else "linearized") if folds_arr is not None else "in-sample",
            model=model.with_values(vals), u=u, jac=jac), ident

    def fit_set(names_, current=None, new=None):
        key = tuple(sorted(names_))
        if key in cache:                   # a copy: the cached result keeps its own ``new``
            r = copy.copy(cache[key])
            r.new = new
            return r
        te, nfev0 = time.perf_counter(), fitter.nfev
        model = base
        for nm in names_:
            model = model.with_effect(nm)
        specs = specs_of(model, names_)
        start = model.parameters.values()
        if current is not None:
            start.update({k: v for k, v in current.model.parameters.values().items() if k in start})
        u0 = to_unit(start, specs)
        newest = new if new is not None else (names_[-1] if names_ else None)
        starts, max_nfev, gidx = None, None, None
        if current is not None:
            # on top of a selection: the selected start where they were fitted; the new hypothesis from
            # its own single fit, its default and two points across its range (no full grid)
            gidx = []
            if new is not None:
                idx = [i for i, (full, _, _) in enumerate(specs) if full.rpartition(".")[0] == new]
                single = cache.get((new,))
                starts = []
                for cand in ([to_unit(single.model.parameters.values(), [specs[i] for i in idx])]
                             if single is not None else []) + [np.full(len(idx), x) for x in (0.15, 0.85)]:
                    uu = u0.copy()
                    uu[idx] = cand
                    starts.append(uu)
            # two trust-region iterations (scipy's max_nfev counts the steps, not the k finite-difference
            # evaluations of each Jacobian): enough to rank the trials; the winner is refined by confirm()
            max_nfev = 2
        gp = next((int(getattr(e, "fit_grid", 16)) for e, _ in model.effects if e.name == newest), 16)
        u, vals, full, jac = fitter.fit(model, specs, u0=u0, grid_idx=gidx, grid_points=gp, starts=starts,
                                        max_nfev=max_nfev)
        r, ident = result(model, list(names_), specs, u, full, jac, new, False, te, nfev0)
        r._specs, r._base_model, r._ident_full = specs, model, ident
        cache[key] = r
        return r

    confirmed = {}

    def confirm(r):
        key = tuple(sorted(r.effects))
        if key in confirmed:
            c = copy.copy(confirmed[key])
            c.new = r.new
            return c
        te, nfev0 = time.perf_counter(), fitter.nfev
        u, jac, full = r.u, r.jac, r.residuals
        if len(r.effects) > 1:        # a trial on top of a selection was ranked after ~2 iterations: converge it
            u, _, full, jac = fitter.fit(r._base_model, r._specs, u0=r.u, grid_idx=[])
        c, ident = result(r._base_model, list(r.effects), r._specs, u, full, jac, r.new,
                          folds_arr is not None, te, nfev0)
        c._specs, c._base_model, c._ident_full = r._specs, r._base_model, ident
        c.nfev += r.nfev
        confirmed[key] = c
        return c

    def fit_many(calls):
        """``fit_set(*call)`` for each call, in ``n_jobs`` workers when more than one is new; a fit's
        :data:`FIT_ERRORS` exception stands in its place."""
        todo, keys = [], set()
        for i, c in enumerate(calls):
            key = tuple(sorted(c[0]))
            if key not in cache and key not in keys:
                todo.append(i)
                keys.add(key)

        def task(c):
            n0 = fitter.nfev
            r = copy.copy(fit_set(*c))
            # the models go back as names and values (an effect class made at run time, e.g. a
            # channel's calibration gain, cannot be pickled): rebuilt below exactly as fit_set builds them
            r.model, r._base_model = None, None
            return r, fitter.nfev - n0

        done = run_in_workers([lambda c=calls[i]: task(c) for i in todo], n_jobs) if n_jobs > 1 else None
        out = {}
        if done is not None:
            for i, ((status, value), warm) in zip(todo, done):
                merge_warm(warm)
                if status == "ok":
                    r, nfev = value
                    fitter.nfev += nfev
                    model = base
                    for nm in calls[i][0]:
                        model = model.with_effect(nm)
                    r._base_model, r.model = model, model.with_values(to_values(r.u, r._specs))
                    cache[tuple(sorted(calls[i][0]))] = r
                    out[i] = r
                else:
                    out[i] = value
        results = []
        for i, c in enumerate(calls):
            if i in out:
                results.append(out[i])
                continue
            try:
                results.append(fit_set(*c))
            except FIT_ERRORS as err:
                results.append(err)
        return results

    ranking = []
    if n_jobs > 1:
        say(f"fitting {len(names)} hypotheses in {n_jobs} worker processes ...")
    singles = fit_many([([name], None, name) for name in names]) if n_jobs > 1 else None
    for j, name in enumerate(names):
        if singles is None:
            say(f"fitting {name} ...")
        try:
            r = singles[j] if singles is not None else fit_set([name], None, name)
            if isinstance(r, Exception):
                raise r
        except FIT_ERRORS as err:
            skipped[name] = f"fit failed: {type(err).__name__}: {err}"
            say(f"  {name}: failed ({err})")
            continue
        ranking.append(r)
        say(f"  {name}: D fit {r.error:.3f}, held-out {r.heldout_error:.3f}, score {r.score:.3f} dB "
            f"({r.improvement:+.0%}), {r.nfev} evaluations, {r.time_s:.1f} s")
    ranking.sort(key=lambda r: score_key(r.score, r.effect))
    comps = {"baseline": comp0}
    for r in ranking:
        try:
            comps[r.effect] = compare(mset, r.model, processing=processing)
        except ValueError:
            pass
    # systematic model error only inflates the band-to-band scatter: the smallest estimate per group over
    # the baseline and every fitted candidate is the data's own scatter (an upper bound)
    sigma = cell_sigma(list(comps.values()), rms_uncertainty_db)
    nf = noise_floor_db(comp0, sigma)
    base_tests = residual_tests(comp0, sigma)
    say(f"baseline D = {D0:.3f} dB over {n} cells; {scheme}; noise floor {nf:.3f} dB; "
        f"{sum(t['fails'] for t in base_tests)} of {len(base_tests)} groups above the noise")

    if any(t["fails"] for t in base_tests):
        selected, current, steps, history = stepwise(
            ranking, lambda nm, cur: fit_set(nm, cur, nm[-1] if cur is not None and nm and nm[-1] not in
                                             cur.effects else None),
            confirm, D0, nf, margin, max_selected, say,
            fit_many=(lambda sets, cur: fit_many([(nm, cur, nm[-1] if cur is not None and nm and nm[-1] not in
                                                   cur.effects else None) for nm in sets]))
            if n_jobs > 1 else None)
        # step 1 ranked every single hypothesis by a quick (linearized) held-out estimate and confirmed the
        # leaders exactly: the ranking shows the exact scores where they exist
        exact1 = {t["hypothesis"] for t in steps[0]["trials"] if t.get("heldout") == "exact"} if steps else set()
        ranking = sorted((confirm(r) if r.new in exact1 else r for r in ranking), key=lambda r: score_key(r.score, r.effect))
    else:
        selected, current, history = [], None, []
        steps = [{"step": 1, "action": "add", "candidate": ranking[0].new if ranking else None,
                  "score_before": D0, "score_after": ranking[0].score if ranking else None, "accepted": False,
                  "why": "the baseline already passes the residual test against the noise: nothing to explain",
                  "trials": [{"hypothesis": r.new, "set": list(r.effects), "heldout_error": r.heldout_error,
                              "score": r.score, "error": r.error} for r in ranking]}]
    def settle(current, selected):
        """The selection's model, comparison, residual tests, D in-sample and held-out, and verdict."""
        cur_model = current.model if current is not None else base
        final_comp = compare(mset, cur_model, processing=processing) if selected else comp0
        final_tests = _final_tests(final_comp, current, sigma, selected, base_tests)
        D_ho = current.heldout_error if current is not None else D0
        verdict, frac = decide(base_tests, final_tests, selected, D0, final_comp.overall, nf)
        return cur_model, final_comp, final_tests, final_comp.overall, D_ho, verdict, frac

    cur_model, final_comp, final_tests, Df, D_ho_final, verdict, frac = settle(current, selected)

    # time-domain check of amplitude-dependent selections
    tcheck = None
    if selected and time_check and is_amplitude_dependent(cur_model):
        say("time-domain check of the selection ...")

        def refit(names_):
            if not names_:
                return base, comp0
            m = confirm(fit_set(list(names_))).model
            return m, compare(mset, m, processing=processing)

        try:
            tcheck = time_domain_check(mset, cur_model, final_comp, sigma, processing=processing, refit=refit,
                                       selected=selected, margin=margin, sigma_n=nf, folds=folds_arr)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
            tcheck = {"summary": f"the time-domain check failed ({type(err).__name__}: {err})", "keep": selected}
        say(tcheck.get("summary", ""))
        if tcheck.get("keep") is not None and list(tcheck["keep"]) != list(selected):
            selected = list(tcheck["keep"])
            current = confirm(fit_set(selected)) if selected else None
            cur_model, final_comp, final_tests, Df, D_ho_final, verdict, frac = settle(current, selected)
        if tcheck.get("model") is not None:    # refitted in the time domain: its values, comparison and tests
            cur_model, final_comp, final_tests = tcheck.pop("model"), tcheck.pop("comparison"), tcheck.pop("tests")
            Df, D_ho_final = final_comp.overall, tcheck["refit"]["heldout_score_db"]
            verdict, frac = decide(base_tests, final_tests, selected, D0, Df, nf)

    # ambiguity: trials of an accepted step that the rule cannot tell from the winner
    alternatives = []
    for step_no, winner, others in history:
        before = next(s["score_before"] for s in steps if s["step"] == step_no and s["action"] == "add")
        for t in others[:4]:
            ok, _ = acceptance(before, t.score, nf, margin)
            if not ok or not about_as_well(t.score, winner.score, nf, margin):
                continue
            if winner.new not in selected:
                continue
            alt = confirm(t)
            ok, _ = acceptance(before, alt.score, nf, margin)
            if not ok or not about_as_well(alt.score, winner.score, nf, margin):
                continue
            sep = separating_measurement(winner.model, alt.model, mset, comp0, sigma, rms_uncertainty_db)
            alternatives.append({"hypothesis": alt.new, "instead_of": winner.new, "step": step_no,
                                 "heldout_error": alt.heldout_error, "score": alt.score,
                                 "selected_heldout_error": winner.heldout_error, "selected_score": winner.score,
                                 "params": {k: _round(v) for k, v in alt.params.items()},
                                 "separating_measurement": sep})
            if len(alternatives) >= 3:
                break
    last_add = [s for s in steps if s["action"] == "add"]
    closest = []
    if last_add and verdict in ("partly explained", "not explained"):
        closest = [{"hypothesis": t["hypothesis"], "score": t["score"], "heldout_error": t["heldout_error"]}
                   for t in last_add[-1]["trials"][:3]]
    uncertainty = {}
    if current is not None:
        uncertainty = dict(current._ident_full)
        uncertainty.update((tcheck or {}).pop("uncertainty", {}))

    step_models = [("baseline", base)]
    acc = [s for s in steps if s["action"] == "add" and s["accepted"] and s["candidate"] in selected]
    for i, s in enumerate(acc):
        step_models.append((" ".join(f"+ {x['candidate']}" for x in acc[:i + 1]),
                            cur_model if i == len(acc) - 1 else
                            confirmed.get(tuple(sorted(x["candidate"] for x in acc[:i + 1])),
                                          current).model))
    step_comps = [("baseline", comp0)]
    for i, (lab, m) in enumerate(step_models[1:], 1):
        step_comps.append((lab, final_comp if i == len(step_models) - 1 else compare(mset, m, processing=processing)))
    notes = []
    if basis == "in-sample":
        notes.append("the set has one run: improvements are in-sample (nothing could be held out)")
    if n < 30:
        notes.append(f"only {n} numbers are fitted: a 1-2 parameter hypothesis can absorb a large share of so few "
                     "errors; treat the ranking as suggestive, not as identification")
    if kinds == {"rms"}:
        notes.append("RMS values carry no spectral shape: hypotheses that change the spectrum's shape "
                     "(envelopment, processing) are confounded with level changes; the residual test uses the "
                     f"stated RMS uncertainty {rms_uncertainty_db:g} dB")
    el = time.perf_counter() - t0
    named = isinstance(mset_or_path, str) and mset_or_path in NAMED_SETS
    set_path = mset_or_path if named else str(getattr(mset, "path", "") or "")
    say(f"done in {el:.1f} s ({fitter.nfev} model comparisons); selected: {selected or 'nothing'}; verdict {verdict}")
    return Diagnosis(vehicle=mset.vehicle_name, baseline_error=D0, ranking=ranking, selected=selected,
                     final_error=float(Df), final_heldout_error=float(D_ho_final),
                     heldout_scheme=scheme, improvement_basis=basis, noise_floor_db=nf, n_cells=n,
                     steps=steps, time_s=el, set_path=set_path,
                     candidates_skipped=skipped, notes=notes, baseline_comparison=comp0,
                     final_comparison=final_comp, comparisons=comps, final_model=cur_model,
                     base_model=base, mset=mset, step_comparisons=step_comps, processing=processing,
                     verdict=verdict, excess_removed=frac, baseline_tests=base_tests, final_tests=final_tests,
                     sigma=sigma, alternatives=alternatives, uncertainty=uncertainty, time_check=tcheck,
                     closest=closest, rms_uncertainty_db=rms_uncertainty_db, n_evaluations=fitter.nfev)
