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
the test of :mod:`linveh.workbench.verdict`) fails for any group. Then:

* **time-domain prediction of a cell**: a ride/psd band power P = P_model + F (the model's band
  power plus the channel's white measurement floor F = floor PSD × band width, fitted by the
  comparison) becomes P_model·10^(g/10) + F — the gap scales the vehicle's response, not the
  sensor's noise; an rms value is scaled by 10^(g/20) (g of its mean square); shake cells keep
  their sine-dwell prediction (describing function, 0.5 dB from the time-domain truth);
* **re-scoring**: the selection's time-domain score (√ of the weighted mean square of the corrected
  errors, the units of D) is compared with that of the selection without each of its hypotheses
  (refitted in the frequency domain, each with its own simulated gap); a hypothesis whose removal
  does not worsen the time-domain score by the acceptance rule of :mod:`linveh.workbench.selection`
  is dropped;
* **time-domain refit** (:func:`time_domain_refit`): the parameters of the kept selection's
  amplitude-dependent hypotheses (the others held at their values) are refitted on the corrected
  errors ρ(θ) = w·(e(θ) − g(θ)) with g simulated at θ on the same road seeds (a deterministic
  objective). Where the stops are engaged much of the time, the Gaussian linearization's
  frequency-domain optimum lies far along a valley of equal equivalent stiffness (several
  (gap, stiffness) pairs give the same k_eq at the ride levels) that only the simulated spectra
  resolve. So: a cheap frequency-domain scan of those parameters (:data:`REFIT_SCAN_POINTS` per
  parameter) proposes :data:`REFIT_STARTS` starts spread along the valley (best first, grid
  neighbours of a chosen point skipped); the time-domain objective is evaluated at them and at
  the frequency-domain optimum; bounded least squares (trust region reflective, finite
  differences of 1 % of the scaled range, log scale for the effects' ``log_params``) runs from
  the best for at most :data:`REFIT_STEPS` steps. The refitted values go into the final model;
  its comparison is the time-domain one, its 95 % intervals come from the time-domain Jacobian
  (:mod:`linveh.workbench.uncertainty`), its held-out score from one bounded Gauss–Newton step
  per fold on the time-domain Jacobian, the fold's cells then *simulated* at the fold's
  parameters (halved up to twice while the step does not lower the fold's training objective).

Cost: two simulations per condition and model, about 0.3–0.6 s each on this machine for
:data:`SIM_S` = 30 s of simulated time (an objective evaluation simulates every picked condition:
2–3 conditions, about 1 s). The refit: the scan (frequency domain, ~0.02 s a point), the starts
(1 + :data:`REFIT_STARTS` evaluations), the least squares (each step k + 1) and one evaluation per
fold — measured 21 evaluations, 24 s, for the strong bump stops' two parameters and 14, 14 s, for
friction's one, with the 2-core machine loaded (load average ~3; the whole diagnosis 52 s and 44 s).
Costs are reported in the JSON (``time_s``, ``refit.time_s``, ``refit.n_evaluations``), never in
the words (reports stay reproducible).
"""

from __future__ import annotations

import math
import time

import numpy as np

from scipy.optimize import least_squares

from linveh.nonlinear.simulate import simulate, simulate_many
from linveh.stats import welch_psd
from linveh.workbench.comparison import Comparison, band_matrix, compare, residual_vector
from linveh.workbench.fitting import specs_of, to_unit, to_values
from linveh.workbench.hypothesis import Effect
from linveh.workbench.model import _surface_C, _surface_spectrum
from linveh.workbench.selection import acceptance
from linveh.workbench.uncertainty import parameter_uncertainty
from linveh.workbench.verdict import residual_tests

__all__ = ["time_domain_realizable", "is_amplitude_dependent", "time_domain_check", "time_domain_refit", "linearization_gap",
           "corrected_comparison", "SIM_S", "MAX_CONDITIONS", "REFIT_SCAN_POINTS", "REFIT_STARTS", "REFIT_STEPS"]

#: Simulated seconds per condition (after a 5 s start).
SIM_S = 30.0
#: At most this many road conditions are simulated.
MAX_CONDITIONS = 3
#: Points per parameter of the frequency-domain scan proposing the refit's starts (one or two refitted
#: parameters; three: 5 per parameter; more: no scan, the frequency-domain optimum is the only start).
REFIT_SCAN_POINTS = 9
#: Starts from the scan whose time-domain objective is evaluated (besides the frequency-domain optimum).
REFIT_STARTS = 4
#: Trust-region steps of the time-domain least squares (scipy's ``max_nfev``; each step also costs k
#: finite-difference evaluations of its Jacobian).
REFIT_STEPS = 8
#: Seed of the simulated roads (the same for every model: the objective is deterministic).
ROAD_SEED = 17
_VEHICLE_HOOKS = ("modify_params", "modify_structure", "equivalent_linear", "nonlinear_options", "soil")
_OTHER_HOOKS = ("input_gain", "coherence", "extra_psd", "process_psd", "channel_response")


def _overrides(e, hook):
    return getattr(type(e), hook) is not getattr(Effect, hook)


def time_domain_realizable(effect) -> bool:
    """Whether :func:`linveh.nonlinear.simulate` realizes ``effect`` on the vehicle itself: it changes only the
    vehicle's parameters or structure, nonlinear elements (with their ``nonlinear_options``) or soil, not the
    road input, the tracks' coherence or the measurement chain (``linveh simulate --with``)."""
    if any(_overrides(effect, h) for h in _OTHER_HOOKS):
        return False
    return not _overrides(effect, "equivalent_linear") or _overrides(effect, "nonlinear_options")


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
    vm, runs = _gap_runs(model, surface, speed_mph, seed)
    nl, li = (simulate(**r) for r in runs)
    return _gap(vm, nl, li, bands), time.perf_counter() - t0


def _gap_runs(model, surface, speed_mph, seed):
    """(vehicle part, the :func:`simulate` arguments of its nonlinear and its equivalent linear run)."""
    vm = _vehicle_part(model)
    C = _surface_C(surface)
    s_lin, filt, coh = vm._linear_parts(surface)
    s_lin, _ = vm._equivalent_random(s_lin, C, speed_mph, filt, coh)
    kw = dict(duration_s=SIM_S + 5.0, discard_s=5.0, dt_out=0.01, seed=seed, generator="spectral")
    opts = dict(vm.nonlinear_options())
    # an effect's own soil (soil_compliance) stands for the ground under the tires; else the surface's
    opts.setdefault("soil", getattr(surface, "soil", None))
    return vm, (dict(vehicle=vm.structure(), speed=speed_mph, surface=C, **kw, **opts),
                dict(vehicle=s_lin, speed=speed_mph, surface=C, soil=None, lift_off=False, **kw))


def _gap(vm, nl, li, bands):
    """The gap dict of :func:`linearization_gap` from the nonlinear and the linear run."""
    chans = [c for c in nl.output_labels if c in vm.structure().outputs]      # the acceleration channels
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
    return gap


def _simulate_batched(runs):
    """:func:`simulate` of each argument dict, those of one batch shape (soil or not, options) in one
    :func:`simulate_many` (the same results, one kernel call)."""
    groups = {}
    for i, r in enumerate(runs):
        v = r["vehicle"]
        shape = (getattr(v, "vehicle", v), tuple(getattr(v, "dofs", ())), r.get("soil") is None,
                 r.get("lift_off", True), tuple(sorted(r)))
        groups.setdefault(shape, []).append(i)
    out = [None] * len(runs)
    for idx in groups.values():
        for i, res in zip(idx, simulate_many([runs[i] for i in idx])):
            out[i] = res
    return out


def _cell_gaps(level, comp, model, bands_c, sims):
    """Gap (dB) per cell of ``comp`` (0 where none applies), interpolated in log(C·V) between simulated
    conditions; ``level``: {(surface, speed): C·V} of the set (:func:`_conditions`); ``sims``:
    {(surface, speed): gap dict}."""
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


def _amplitude_names(model, names):
    """The hypotheses of ``names`` in ``model`` that are amplitude dependent (their own hooks)."""
    return [e.name for e, _ in model.effects if e.name in names
            and any(_overrides(e, h) for h in ("equivalent_linear", "nonlinear_options", "soil"))]


def corrected_comparison(comp, g):
    """The comparison of the time-domain prediction: ``comp`` with each cell corrected by its gap ``g`` (dB).

    A ride/psd band power P = P_model + F (F: the channel's white measurement floor × band width,
    fitted by the comparison) becomes P_model·10^(g/10) + F; an rms value is scaled by 10^(g/20);
    other cells (shake) are unchanged (module docstring).

    Parameters
    ----------
    comp : Comparison
    g : (n,) ndarray
        Gap per cell (dB of power), e.g. from :func:`_cell_gaps`.

    Returns
    -------
    Comparison
    """
    floors = {(c["run"], c["channel"]): float(c.get("noise_floor_psd") or 0.0) for c in comp.channels}
    cells = []
    for c, gi in zip(comp.cells, np.asarray(g, float)):
        c2 = {k: v for k, v in c.items() if k != "weight"}
        if gi != 0.0 and c["kind"] in ("ride", "psd"):
            F = floors.get((c["run"], c["channel"]), 0.0) * (c["band_hi_hz"] - c["band_lo_hz"])
            pred = max(c["predicted"] - F, 0.0) * 10.0 ** (gi / 10.0) + F
            if c["measured"] > 0 and pred > 0:
                c2["predicted"] = pred
                c2["error_db"] = 10.0 * math.log10(c["measured"] / pred)
            else:
                c2["error_db"] = c["error_db"] - gi
        elif gi != 0.0 and c["kind"] == "rms":
            c2["predicted"] = c["predicted"] * 10.0 ** (gi / 20.0)
            c2["error_db"] = c["error_db"] - gi
        cells.append(c2)
    return Comparison(vehicle=comp.vehicle, model=comp.model + " (time-domain corrected)", cells=cells,
                      channels=comp.channels, skipped=comp.skipped, band_hz=comp.band_hz)


class _Setup:
    """What every time-domain evaluation of one set shares: conditions, bands, cell weights."""

    def __init__(self, mset, comp, processing):
        self.mset, self.processing = mset, processing
        order, self.level = _conditions(mset)
        self.picks = _pick(order)
        self.bands = np.array(sorted({(c["band_lo_hz"], c["band_hz"], c["band_hi_hz"]) for c in comp.cells
                                      if c["kind"] in ("ride", "psd")}) or [(0.355, 0.398, 0.447)])
        self.edges = self.bands[:, [0, 2]]
        self.w = np.array([c["weight"] for c in comp.cells])
        self.n_sim = 0

    def gaps(self, m):
        """The simulated gap of every picked condition (their runs stepped in batches)."""
        parts = [_gap_runs(m, self.mset.surfaces[k[0]], k[1], ROAD_SEED) for k in self.picks]
        res = _simulate_batched([r for _, runs in parts for r in runs])
        self.n_sim += len(res)
        return {k: _gap(vm, res[2 * i], res[2 * i + 1], self.edges) for i, (k, (vm, _)) in enumerate(zip(self.picks, parts))}

    def corrected(self, m, cmp_=None):
        """(time-domain corrected Comparison of ``m``, its gap per cell, the simulated gaps)."""
        cmp_ = compare(self.mset, m, processing=self.processing) if cmp_ is None else cmp_
        sims = self.gaps(m)
        g = _cell_gaps(self.level, cmp_, m, self.bands[:, 1], sims)
        return corrected_comparison(cmp_, g), g, sims

    def score(self, m, cmp_=None):
        """Time-domain score (dB, the units of D) of ``m``; its frequency-domain score if it is not amplitude
        dependent."""
        if not is_amplitude_dependent(m):
            cmp_ = compare(self.mset, m, processing=self.processing) if cmp_ is None else cmp_
            return float(cmp_.overall)
        return float(self.corrected(m, cmp_)[0].overall)


def _spread_starts(scores, shape, n):
    """Indices (flat) of the ``n`` best grid points by ``scores``, skipping grid neighbours of a chosen one."""
    order = np.argsort(scores, kind="stable")
    chosen = []
    for flat in order:
        if not np.isfinite(scores[flat]):
            continue
        ij = np.array(np.unravel_index(flat, shape))
        if any(np.max(np.abs(ij - np.array(np.unravel_index(c, shape)))) <= 1 for c in chosen):
            continue
        chosen.append(int(flat))
        if len(chosen) >= n:
            break
    return chosen


def time_domain_refit(mset, model, names, comp=None, processing=None, folds=None, setup=None):
    """Refit the amplitude-dependent hypotheses of ``model`` on the time-domain objective (module docstring).

    Parameters
    ----------
    mset : MeasurementSet
    model : VehicleModel
        The kept selection, fitted in the frequency domain (the start).
    names : sequence of str
        The selected hypotheses; those that are amplitude dependent are refitted, the others held.
    comp : Comparison, optional
        ``model``'s comparison with ``mset`` (computed if not given).
    processing : None, dict or callable
        As for :func:`linveh.workbench.comparison.compare`.
    folds : (n,) array, optional
        Fold key per cell (held-out score); None: in-sample only.
    setup : _Setup, optional
        The simulated conditions and bands of :func:`time_domain_check` (default: from ``comp``).

    Returns
    -------
    dict
        ``hypotheses``, ``params_start`` and ``params`` (``"<effect>.<param>"`` -> value),
        ``td_score_start_db``, ``td_score_db``, ``heldout_score_db``, ``heldout_method``,
        ``fd_score_db`` (the refitted values' frequency-domain score), ``starts`` (each scaled start and
        its time-domain score; the first is the frequency-domain optimum), ``n_evaluations`` (time-domain
        objective evaluations), ``n_simulations``, ``time_s``, ``optimizer``; and, not for the JSON,
        ``model`` (refitted), ``comparison`` (its time-domain corrected comparison), ``heldout_residuals``
        (weighted, per cell, or None) and ``uncertainty`` (:func:`linveh.workbench.uncertainty.parameter_uncertainty` of the
        refitted parameters).
    """
    t0 = time.perf_counter()
    comp = compare(mset, model, processing=processing) if comp is None else comp
    st = setup if setup is not None else _Setup(mset, comp, processing)
    amp = _amplitude_names(model, names)
    specs = specs_of(model, amp)
    k = len(specs)
    if k == 0:
        raise ValueError(f"time_domain_refit: none of {list(names)} is amplitude dependent")
    memo, n_eval, n_sim0 = {}, [0], st.n_sim

    def resid(u):
        key = np.clip(np.asarray(u, float), 0.0, 1.0).tobytes()
        if key not in memo:
            n_eval[0] += 1
            m = model.with_values(to_values(u, specs))
            try:
                cc = st.corrected(m)[0]
                r = cc.residuals()
                if r.size != st.w.size or not np.all(np.isfinite(r)):
                    raise ValueError("non-finite time-domain residuals")
            except (ValueError, ArithmeticError, np.linalg.LinAlgError):
                cc, r = None, np.full(st.w.size, 60.0)
            memo[key] = (r, cc)
        return memo[key][0]

    def fd_score(u):
        try:
            r = residual_vector(mset, model.with_values(to_values(u, specs)), processing=processing)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return math.inf
        return float(np.sqrt(np.mean(r ** 2))) if np.all(np.isfinite(r)) else math.inf

    u0 = to_unit(model.parameters.values(), specs)
    starts = [u0]
    if k <= 3:
        npts = REFIT_SCAN_POINTS if k <= 2 else 5
        axis = np.linspace(0.02, 0.98, npts)
        grid = np.array(np.meshgrid(*[axis] * k, indexing="ij")).reshape(k, -1).T
        fd = np.array([fd_score(u) for u in grid])
        starts += [grid[i] for i in _spread_starts(fd, (npts,) * k, REFIT_STARTS)]
    tried = []
    for u in starts:
        tried.append({"u": [float(x) for x in u], "td_score_db": float(np.sqrt(np.mean(resid(u) ** 2)))})
    best = int(np.argmin([t["td_score_db"] for t in tried]))
    ub = starts[best]
    res = least_squares(resid, ub, bounds=(np.zeros(k), np.ones(k)), diff_step=1e-2, xtol=1e-3, ftol=1e-4,
                        max_nfev=REFIT_STEPS)
    u = np.clip(res.x, 0.0, 1.0)
    if float(np.sum(resid(u) ** 2)) > float(np.sum(resid(ub) ** 2)):
        u = ub
    r = resid(u)
    J = np.asarray(res.jac, float) if np.array_equal(u, res.x) else None      # scipy's: at res.x
    if J is None or J.shape != (r.size, k):
        J = np.empty((r.size, k))
        for i in range(k):
            h = 1e-2 if u[i] + 1e-2 <= 1.0 else -1e-2
            uu = u.copy()
            uu[i] += h
            J[:, i] = (resid(uu) - r) / h
    vals = to_values(u, specs)
    refitted = model.with_values(vals)
    cc = memo[np.clip(u, 0.0, 1.0).tobytes()][1]
    if cc is None:
        raise ValueError("time_domain_refit: the refitted model cannot be simulated on the set's conditions")
    ho, ho_method = None, "in-sample (no folds)"
    if folds is not None:
        ho, n_ok = _heldout_td(resid, u, r, J, np.asarray(folds, dtype=object))
        ho_method = (f"one bounded Gauss-Newton step per fold on the time-domain Jacobian, the fold simulated "
                     f"at the fold's parameters ({n_ok} of {len(set(folds))} folds' steps lowered their training "
                     "objective; the others keep the full fit)")
    unc = parameter_uncertainty(u, J, r, specs, objective=resid, profile_points=4)
    return {"hypotheses": amp, "params_start": {s[0]: float(model.parameters[s[0]].value) for s in specs},
            "params": vals, "td_score_start_db": tried[0]["td_score_db"],
            "td_score_db": float(np.sqrt(np.mean(r ** 2))),
            "heldout_score_db": float(np.sqrt(np.mean(ho ** 2))) if ho is not None else float(np.sqrt(np.mean(r ** 2))),
            "heldout_method": ho_method, "fd_score_db": fd_score(u), "starts": tried,
            "optimizer": (f"least_squares (trf, 2-point differences of 1 % of the scaled range) from the best of "
                          f"{len(starts)} starts, at most {REFIT_STEPS} steps: {res.message}"),
            "n_evaluations": n_eval[0], "n_simulations": st.n_sim - n_sim0,
            "time_s": time.perf_counter() - t0,
            "model": refitted, "comparison": cc, "heldout_residuals": ho, "uncertainty": unc}


def _heldout_td(resid, u, r, J, folds, ridge=1e-6, halvings=2):
    """Held-out residuals: per fold one bounded Gauss–Newton step on the training rows of ``J``, halved while
    it does not lower the training objective; the fold's cells are then the residuals simulated there."""
    ho = np.array(r, float)
    k = J.shape[1]
    n_ok = 0
    for fid in dict.fromkeys(folds):
        test = folds == fid
        Jt, rt = J[~test], r[~test]
        A = Jt.T @ Jt
        A = A + ridge * max(np.trace(A) / max(k, 1), 1e-12) * np.eye(k)
        du = -np.linalg.solve(A, Jt.T @ rt)
        c0 = float(np.sum(rt ** 2))
        for _ in range(halvings + 1):
            uf = np.clip(u + du, 0.0, 1.0)
            rf = resid(uf)
            if float(np.sum(rf[~test] ** 2)) < c0:
                ho[test] = rf[test]
                n_ok += 1
                break
            du = 0.5 * du
    return ho, n_ok


def _merged_tests(comp, sigma, ho_resid):
    """Residual tests of ``comp`` and, with held-out residuals, of its held-out predictions too (a group fails
    when either fails), as the diagnosis's final tests."""
    tests = residual_tests(comp, sigma)
    if ho_resid is None:
        return tests

    class _HeldOut:
        cells = [dict(c, error_db=float(x / c["weight"])) for c, x in zip(comp.cells, ho_resid)]

    for t, h in zip(tests, residual_tests(_HeldOut, sigma)):
        if h["fails"] and not t["fails"]:
            t.update(fails=True, heldout_chi2=h["chi2"], heldout_p_value=h["p_value"], failed_on="held-out")
    return tests


def time_domain_check(mset, model, comp, sigma, processing=None, refit=None, selected=(), margin=0.10,
                      sigma_n=None, folds=None, td_refit=True):
    """Simulate the selection in the time domain; report the linearization gap and, where it exceeds the
    noise, re-score the selection and refit its amplitude-dependent hypotheses in the time domain (module
    docstring).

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
        ``names -> (fitted VehicleModel, its Comparison)`` for a reduced selection (enables the
        re-scoring).
    selected : sequence of str
    margin, sigma_n : float
        The acceptance rule's margin and noise floor.
    folds : (n,) array, optional
        Fold key per cell of ``comp`` (the refit's held-out score).
    td_refit : bool
        Refit the kept selection's amplitude-dependent parameters in the time domain.

    Returns
    -------
    dict
        ``conditions`` (simulated), ``gap_db`` (per condition and channel: the largest |gap| over
        the bands and its band), ``exceeds_noise``, ``rescored`` (list: hypothesis, score with and
        without it, kept), ``keep`` (the time-domain selection), ``refit`` (the time-domain refit's
        record, :func:`time_domain_refit`, without its objects), ``time_s``, ``summary`` (words);
        after a refit also, for the caller to take out before writing JSON: ``model`` (the refitted
        kept selection), ``comparison`` (its time-domain corrected comparison), ``tests`` (its residual
        tests, in-sample and held-out) and ``uncertainty`` (intervals of the refitted parameters).
    """
    t0 = time.perf_counter()
    st = _Setup(mset, comp, processing)
    if not st.picks:
        return {"conditions": [], "exceeds_noise": False, "time_s": 0.0, "keep": list(selected),
                "summary": "time-domain check: no road condition with a roughness C to simulate"}
    picks, edges = st.picks, st.edges
    corr, g, sims = st.corrected(model, comp)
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
           "exceeds_noise": bool(exceeds), "keep": list(selected), "rescored": [], "refit": None}
    worst = max(gap_table, key=lambda r: abs(r["max_gap_db"])) if gap_table else None
    words = (f"time-domain check ({len(picks)} conditions simulated): the linearized prediction differs from "
             f"the simulated one by up to {worst['max_gap_db']:+.2f} dB ({worst['channel']}, "
             f"{worst['band_hz'][0]:.3g}–{worst['band_hz'][1]:.3g} Hz)" if worst else "time-domain check: no gap")
    keep = list(selected)
    kept_model, kept_comp, rf = model, comp, None
    if exceeds and refit is not None and len(selected) >= 1:
        full_score = float(corr.overall)
        for h in list(selected):
            rest = [x for x in keep if x != h]
            m_rest, cmp_rest = refit(rest)
            s_rest = st.score(m_rest, cmp_rest) if rest else float(cmp_rest.overall)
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
        if dropped and keep:
            kept_model, kept_comp = refit(keep)
    elif exceeds:
        words += "; it exceeds the noise (the frequency-domain scores are approximate for this selection)"
    else:
        words += ", within the noise: the linearized scores stand"
    if exceeds and td_refit and keep and _amplitude_names(kept_model, keep):
        try:
            rf = time_domain_refit(mset, kept_model, keep, comp=kept_comp, processing=processing, folds=folds,
                                   setup=st)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
            rf = None
            words += f"; the time-domain refit failed ({type(err).__name__}: {err}), the frequency-domain values stand"
    if exceeds and td_refit and keep and rf is not None:
        out["model"], out["comparison"], out["uncertainty"] = rf.pop("model"), rf.pop("comparison"), \
            rf.pop("uncertainty")
        out["tests"] = _merged_tests(out["comparison"], sigma, rf.pop("heldout_residuals"))
        out["refit"] = rf
        vals = ", ".join(f"{n} {rf['params_start'][n]:.4g} -> {v:.4g}" for n, v in rf["params"].items())
        words += (f"; {', '.join(rf['hypotheses'])} refitted in the time domain ({vals}; time-domain score "
                  f"{rf['td_score_start_db']:.2f} -> {rf['td_score_db']:.2f} dB)")
    out["time_s"] = time.perf_counter() - t0
    out["summary"] = words   # its cost is out["time_s"] (the JSON), not in the words: reports stay reproducible
    return out
