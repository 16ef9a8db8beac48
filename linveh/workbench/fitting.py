"""Fitting hypotheses to a measurement set: bounded least squares on the comparison's residuals.

The unknowns of a composed model (effects and parameter hypotheses) are scaled to their
bounds, u ∈ [0, 1] (logarithmically for an effect's ``log_params``: every parameter
hypothesis, and the effects' wide positive ranges). The objective is the comparison's
weighted residual vector ρ (``Comparison.residuals()``, whose mean square is D²), minimised
by :func:`scipy.optimize.least_squares` (trust region reflective) from the best point of a
coarse start grid over the *new* hypothesis's parameters (the others start where they were
fitted): 16 points for one parameter of an effect, 7 for a parameter hypothesis (its response
is monotone or unimodal over ×0.5 … ×2), 5 × 5 for two parameters. The grid guards against
local minima (the envelopment's sinc has zeros). Finite-difference steps are 1 % of the range
(inward at a bound; the equivalent-linear fixed points are solved to 1e-6); in the least squares 1 % of
the scaled value as scipy's ``diff_step``, but at least 1e-3: scipy's alone steps 1e-12 at a parameter
at its bound 0 and returns round-off as the slope, a different one under each BLAS kernel.

Decisions on round-off (issue 18: the same answer on every CPU): a Jacobian column below 1e-8 of the
largest is zero (the parameter stays where it is), starts whose costs tie within 1e-9 relative give
the first, a fitted value within 1e-6 (scaled) of a bound is put on it.

Held-out errors (:func:`heldout_exact`, :func:`heldout_linearized`). Each fold (a run, a
condition of an rms run or a shake level) is predicted by a fit that did not see it. *Exact*:
refit without the fold, warm-started at the full fit (two trust-region steps: from the full optimum
a fold's optimum is one or two Gauss–Newton steps away). *Linearized* (one Gauss–Newton step,
the "approximate leave-one-out" of M-estimation, cf. Rad & Maleki 2020, JRSS-B 82, 965): with
the Jacobian J at the full optimum, the fold's refit is Δu = −(J_trᵀJ_tr + λI)⁻¹ J_trᵀ ρ_tr,
clipped to the bounds, and the fold's held-out residuals are ρ_te + J_te Δu; it costs no model
evaluation, is exact for a model linear in u and, for mildly nonlinear responses (envelopment
length on three psd runs), agrees with the exact refit to a few hundredths of a dB (tested). For a
strongly nonlinear fit it can be far off (strong bump stops: 3.4 dB linearized against 1.6 dB
exact), which is why the selection only ranks with it: the step's best and every trial whose
in-sample error could still beat it are confirmed by exact refits (:mod:`linveh.workbench.selection`).
"""

from __future__ import annotations

import math
import multiprocessing as mp
import pickle
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

import numpy as np
from scipy.optimize import least_squares

from linveh.workbench.comparison import residual_vector
from linveh.workbench.model import warm_entries_since, warm_snapshot

__all__ = ["Fitter", "specs_of", "to_values", "to_unit", "heldout_linearized", "heldout_exact",
           "BAD_RESIDUAL_DB", "FIT_ERRORS", "run_in_workers"]

#: Errors of one hypothesis's fit that skip that hypothesis (any other error propagates).
FIT_ERRORS = (ValueError, ArithmeticError, np.linalg.LinAlgError, NotImplementedError)

#: Residual (dB) given to every cell when a model cannot be evaluated at a trial point.
BAD_RESIDUAL_DB = 60.0

#: Finite-difference step of the Jacobians, in scaled units (1 % of a parameter's range).
FD_STEP = 1e-2

#: Smallest scaled value the least squares' relative steps scale with (steps >= FD_STEP × this).
FD_REL_FLOOR = 0.1

#: A Jacobian column whose norm is below this fraction of the largest is round-off (set to 0).
JAC_COLUMN_RTOL = 1e-8

#: A fitted scaled parameter this close to a bound is put on it.
BOUND_SNAP = 1e-6

#: Costs (sums of squared residuals) within this relative difference tie (the first start wins).
TIE_RTOL = 1e-9


def specs_of(model, names):
    """``(full name, Parameter, log)`` for the parameters of the named hypotheses of ``model``."""
    ps = model.parameters
    logs = {e.name: set(e.log_params) for e, _ in model.effects}
    out = []
    for full in ps:
        eff, _, par = full.rpartition(".")
        if eff in names:
            p = ps[full]
            lg = par in logs.get(eff, ()) and p.min > 0 and math.isfinite(p.max)
            out.append((full, p, lg))
    return out


def to_values(u, specs):
    """Scaled u ∈ [0, 1] -> ``{full name: value}`` (clipped to the bounds)."""
    vals = {}
    for ui, (full, p, lg) in zip(np.clip(u, 0.0, 1.0), specs):
        x = float(p.min * (p.max / p.min) ** ui) if lg else float(p.min + ui * (p.max - p.min))
        vals[full] = min(max(x, p.min), p.max)
    return vals


def to_unit(vals, specs):
    """``{full name: value}`` -> scaled u ∈ [0, 1]."""
    u = []
    for full, p, lg in specs:
        x = vals[full]
        if lg:
            u.append(math.log(max(x, p.min) / p.min) / math.log(p.max / p.min))
        else:
            u.append((x - p.min) / (p.max - p.min))
    return np.clip(np.array(u, float), 0.0, 1.0)


class Fitter:
    """Least squares of hypothesis parameters on one measurement set (counts model evaluations).

    Parameters
    ----------
    mset : MeasurementSet
    processing : None, dict or callable
        Passed to :func:`~linveh.workbench.comparison.compare`.
    n_cells : int
        Number of cells of the set's comparison.
    """

    def __init__(self, mset, processing, n_cells):
        self.mset = mset
        self.processing = processing
        self.n = n_cells
        self.nfev = 0

    def residuals(self, model):
        """Weighted residuals ρ (dB) of ``model``; :data:`BAD_RESIDUAL_DB` everywhere if it cannot be
        evaluated (the optimizer then steps away)."""
        self.nfev += 1
        try:
            r = residual_vector(self.mset, model, processing=self.processing)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return np.full(self.n, BAD_RESIDUAL_DB)
        if r.size != self.n or not np.all(np.isfinite(r)):
            return np.full(self.n, BAD_RESIDUAL_DB)
        return r

    def fit(self, model, specs, mask=None, u0=None, grid_idx=None, grid_points=16, max_nfev=None, want_jac=True,
            starts=None):
        """Least squares over u.

        Parameters
        ----------
        model : VehicleModel
            Holds the hypotheses (their values are replaced).
        specs : list
            From :func:`specs_of`.
        mask : bool ndarray, optional
            Cells fitted (default all).
        u0 : ndarray, optional
            Start (scaled); default 0.5.
        grid_idx : list of int, optional
            Parameters covered by the start grid (default all; ``[]``: no grid).
        grid_points : int
            Grid points for one parameter (two parameters: 5 × 5; more: no grid).
        want_jac : bool
            Return the Jacobian on all cells (False: ``None``, no extra evaluations).
        starts : list of ndarray, optional
            Explicit start points (scaled) instead of the grid; the best one starts the least squares.

        Returns
        -------
        u, values, residuals (all cells), jacobian (all cells, at u)

        Notes
        -----
        ``max_nfev`` is scipy's: it counts the trust-region steps' evaluations, not the k
        finite-difference evaluations of each Jacobian (an iteration costs about k + 1).
        """
        k = len(specs)
        base_u = np.asarray(u0, float) if u0 is not None else np.full(k, 0.5)
        gi = list(range(k)) if grid_idx is None else list(grid_idx)
        starts = [base_u] + ([] if starts is None else [np.asarray(x, float) for x in starts])
        if gi and len(gi) <= 2 and len(starts) == 1:
            pts = list(np.linspace(0.02, 0.98, grid_points)) if len(gi) == 1 else [0.05, 0.28, 0.5, 0.72, 0.95]
            mesh = np.array(np.meshgrid(*[pts] * len(gi), indexing="ij")).reshape(len(gi), -1).T
            for m in mesh:
                uu = base_u.copy()
                uu[gi] = m
                starts.append(uu)
        sel = slice(None) if mask is None else mask

        memo = {}                           # full residuals of the points evaluated (least_squares re-evaluates
                                            # its start; the result's residuals are then not recomputed)

        def full_at(u):
            key = np.clip(np.asarray(u, float), 0.0, 1.0).tobytes()
            if key not in memo:
                memo[key] = self.residuals(model.with_values(to_values(u, specs)))
            return memo[key]

        def fun(u):
            return full_at(u)[sel]

        costs = [float(np.sum(fun(s) ** 2)) for s in starts]
        best_c = min(costs)
        # the first start within a relative TIE_RTOL of the best: starts whose costs tie on a flat
        # objective are not chosen by round-off (which differs between BLAS kernels)
        best = starts[_first_min(costs)]

        res = least_squares(fun, best, jac=lambda uu: _forward_jacobian(fun, uu, fun(uu), relative=True),
                            bounds=(np.zeros(k), np.ones(k)), xtol=1e-3, ftol=1e-5, gtol=1e-8,
                            max_nfev=max_nfev or 30 * k + 20)
        u, at_res = res.x, True
        if float(np.sum(res.fun ** 2)) > best_c * (1.0 + TIE_RTOL):
            u, at_res = best, False
        # scipy's trust region keeps its iterates strictly inside the bounds (1e-10 to 1e-7 from a bound,
        # the last digits set by round-off): a parameter that close is at its bound, to far below xtol.
        # res.jac stays that point's (absolute steps of FD_STEP, inward at a bound: a change ~1e-8 relative)
        u = np.where(u < BOUND_SNAP, 0.0, np.where(u > 1.0 - BOUND_SNAP, 1.0, u))
        vals = to_values(u, specs)
        full = full_at(u)
        if not want_jac:
            jac = None
        elif mask is None and at_res:
            jac = np.asarray(res.jac, float)
        else:
            jac = self.jacobian(model, specs, u, full)
        return u, vals, full, jac

    def jacobian(self, model, specs, u, r0):
        """Forward-difference Jacobian ∂ρ/∂u on all cells (steps 1 % of the range, inward at a bound)."""
        return _forward_jacobian(lambda uu: self.residuals(model.with_values(to_values(uu, specs))), u, r0)


def _first_min(costs):
    """Index of the first of ``costs`` (>= 0) within a relative :data:`TIE_RTOL` of the smallest."""
    c = np.asarray(costs, float)
    return int(np.flatnonzero(c <= np.min(c) * (1.0 + TIE_RTOL))[0])


def _forward_jacobian(fun, u, r0, relative=False):
    """Forward-difference Jacobian of ``fun`` at scaled ``u``, inward at a bound; a column below
    :data:`JAC_COLUMN_RTOL` of the largest is set to 0.

    Steps: :data:`FD_STEP` (absolute), or with ``relative`` (the least squares' own Jacobian) FD_STEP × |u|
    as scipy's ``diff_step`` but at least FD_STEP × :data:`FD_REL_FLOOR`: scipy's relative step alone, at a
    parameter pinned at its bound 0 (u ~ 1e-10), is 1e-12 and returns the model's round-off (the 1e-6
    solver tolerance included) as its slope, a different one under each BLAS kernel. A column below
    JAC_COLUMN_RTOL is round-off too (a parameter the cells fitted do not see): zero, the trust-region step
    then leaves that parameter where it is instead of moving it in a direction set by round-off.
    """
    u = np.asarray(u, float)
    r0 = np.asarray(r0, float)
    J = np.empty((r0.size, u.size))
    for i in range(u.size):
        step = FD_STEP * max(abs(u[i]), FD_REL_FLOOR) if relative else FD_STEP
        h = step if u[i] + step <= 1.0 else -step
        uu = u.copy()
        uu[i] += h
        J[:, i] = (np.asarray(fun(uu), float) - r0) / h
    norms = np.sqrt(np.sum(J ** 2, axis=0))
    if norms.size and norms.max() > 0:
        J[:, norms <= JAC_COLUMN_RTOL * norms.max()] = 0.0
    return J


def heldout_linearized(u, full, jac, folds, fold_ids, ridge=1e-6):
    """Held-out residuals by one bounded Gauss–Newton step per fold (module docstring).

    Parameters
    ----------
    u : (k,) ndarray
        Full-data optimum (scaled).
    full : (n,) ndarray
        Residuals at ``u``.
    jac : (n, k) ndarray
        Jacobian at ``u``.
    folds : (n,) object ndarray
        Fold key per cell.
    fold_ids : list

    Returns
    -------
    ho : (n,) ndarray
        Each cell's residual predicted by the linearized refit without its fold.
    fold_u : dict
        fold id -> scaled parameters of that refit.
    """
    J = np.asarray(jac, float)
    k = J.shape[1]
    ho = np.array(full, float)
    fold_u = {}
    for fid in fold_ids:
        test = folds == fid
        Jt, rt = J[~test], full[~test]
        A = Jt.T @ Jt
        A = A + ridge * max(np.trace(A) / max(k, 1), 1e-12) * np.eye(k)
        du = -np.linalg.solve(A, Jt.T @ rt)
        uf = np.clip(u + du, 0.0, 1.0)
        ho[test] = full[test] + J[test] @ (uf - u)
        fold_u[fid] = uf
    return ho, fold_u


def heldout_exact(fitter, model, specs, u, folds, fold_ids):
    """Held-out residuals by refitting without each fold (warm start at ``u``, no grid).

    Returns
    -------
    ho : (n,) ndarray
    fold_u : dict
        fold id -> scaled parameters of that refit.
    """
    ho = np.empty(fitter.n)
    fold_u = {}
    for fid in fold_ids:
        test = folds == fid
        uf, _, full_f, _ = fitter.fit(model, specs, mask=~test, u0=u, grid_idx=[], max_nfev=2,
                                       want_jac=False)
        ho[test] = full_f[test]
        fold_u[fid] = uf
    return ho, fold_u


# ----------------------------------------------------------------------------- worker processes
_TASKS = None          # the callables of run_in_workers, inherited by its forked workers


def _run_task(i):
    """Worker side of :func:`run_in_workers`: ``(("ok", value) | ("error", exception), warm entries)``."""
    snap = warm_snapshot()
    try:
        out = ("ok", _TASKS[i]())
    except FIT_ERRORS as err:
        out = ("error", err)
    return out, warm_entries_since(snap)


def run_in_workers(tasks, n_jobs):
    """Call each of ``tasks`` (callables without arguments) in ``n_jobs`` forked worker processes.

    Each worker starts as a copy of this process (fork: the caller's caches, selection and warm
    starts), calls its tasks and sends back the value (or the :data:`FIT_ERRORS` exception it raised)
    with the equivalent-linear warm starts it added (:func:`linveh.workbench.model.warm_entries_since`),
    which the caller merges. For tasks that touch disjoint warm-start keys (the fits of different
    hypotheses: one key per composition of effects and road condition) the values are then the ones a
    serial loop gives, to the last bit.

    Parameters
    ----------
    tasks : list of callable
    n_jobs : int
        Worker processes (>= 2; at most one per task).

    Returns
    -------
    list of ((status, value), dict) or None
        Per task; None when worker processes are not available here (no ``fork`` start method) or a
        value could not be sent back (an effect class defined inside a function cannot be pickled):
        the caller then runs the tasks itself.
    """
    global _TASKS
    if "fork" not in mp.get_all_start_methods() or len(tasks) < 2 or n_jobs < 2:
        return None
    _TASKS = list(tasks)
    try:
        with ProcessPoolExecutor(max_workers=min(int(n_jobs), len(tasks)),
                                 mp_context=mp.get_context("fork")) as pool:
            return list(pool.map(_run_task, range(len(tasks))))
    except (pickle.PicklingError, AttributeError, TypeError, BrokenProcessPool):
        return None
    finally:
        _TASKS = None
