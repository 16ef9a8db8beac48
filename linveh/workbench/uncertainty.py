"""Uncertainty of fitted hypothesis parameters: identifiability and confidence intervals.

For a fit with scaled parameters u (:mod:`linveh.workbench.fitting`), residuals ρ (n cells) and
the Jacobian J = ∂ρ/∂u at the optimum:

* covariance (Gauss–Newton): cov_u = s²·(JᵀJ)⁺, s² = Σρ²/(n − k) (the residual variance: a
  model error still present widens the intervals, as it should);
* 95 % interval: u ± 1.96·√cov_uu, mapped to the parameter's unit through the scaling (so a
  log-scaled parameter gets an interval asymmetric in its unit) and clipped to the bounds;
* **profile** where the linear interval reaches a bound (the Jacobian interval is then
  meaningless on that side): the objective Σρ² is evaluated along the parameter, the others held
  at the optimum (a conditional profile: cheaper than re-optimizing them, narrower where
  parameters correlate), and the interval's end is where Σρ² has risen by 3.84·s² (χ²₁ at 95 %),
  or the bound itself if it never does (then the interval is open on that side);
* **identifiability** (as before): "at its bound" (u within 0.5 % of 0 or 1: the data push it to
  the end of its physical range); "no sensitivity" (the Jacobian column is < 1 % of the largest);
  or a standard error larger than the whole bound range. Such parameters are flagged
  ``identifiable: false`` — the data cannot determine them.
"""

from __future__ import annotations

import math

import numpy as np

from linveh.workbench.fitting import to_values

__all__ = ["parameter_uncertainty", "Z95", "CHI2_1_95"]

#: Two-sided 95 % normal quantile.
Z95 = 1.959964
#: 95 % quantile of χ² with one degree of freedom.
CHI2_1_95 = 3.841459


def _round(x, nd=6):
    if x is None or not math.isfinite(float(x)):
        return None
    return float(f"{float(x):.{nd}g}")


def parameter_uncertainty(u, jac, resid, specs, objective=None, profile_points=8):
    """Identifiability and 95 % confidence interval of each fitted parameter.

    Parameters
    ----------
    u : (k,) ndarray
        Optimum (scaled to the bounds).
    jac : (n, k) ndarray
        ∂ρ/∂u at ``u``.
    resid : (n,) ndarray
        ρ at ``u``.
    specs : list
        ``(full name, Parameter, log)`` (:func:`linveh.workbench.fitting.specs_of`).
    objective : callable, optional
        ``u -> residuals``; enables the profile where the linear interval reaches a bound.
    profile_points : int
        Evaluations per profiled side (bisection on the rise of Σρ²).

    Returns
    -------
    dict
        ``full name -> {"identifiable", "reason", "se_fraction_of_range", "sensitivity_db",
        "value", "ci95": [low, high], "ci_method": "jacobian" | "profile", "unit"}``.
    """
    k = len(specs)
    n = resid.size
    J = np.asarray(jac, float).reshape(n, k) if k else np.zeros((n, 0))
    norms = np.linalg.norm(J, axis=0) if k else np.zeros(0)
    s2 = float(np.sum(resid ** 2)) / max(n - k, 1)
    try:
        se = np.sqrt(np.maximum(np.diag(s2 * np.linalg.pinv(J.T @ J)), 0.0))
    except np.linalg.LinAlgError:
        se = np.full(k, np.inf)
    top = max(float(norms.max()) if norms.size else 0.0, 1e-300)
    cost0 = float(np.sum(resid ** 2))
    out = {}
    for i, (full, p, lg) in enumerate(specs):
        reason = ""
        if u[i] <= 0.005 or u[i] >= 0.995:
            bound = p.min if u[i] <= 0.005 else p.max
            reason = f"at its bound ({full.rpartition('.')[2]} = {bound:g} {p.unit}".rstrip() + ")"
        elif norms[i] < 0.01 * top or norms[i] == 0:
            reason = "no sensitivity (Jacobian column < 1 % of the largest)"
        elif not np.isfinite(se[i]) or se[i] > 1.0:
            reason = "standard error larger than the whole bound range"
        lo_u, hi_u = u[i] - Z95 * se[i], u[i] + Z95 * se[i]
        method = "jacobian"
        if objective is not None and (not np.isfinite(se[i]) or lo_u <= 0.0 or hi_u >= 1.0):
            method = "profile"
            lo_u = _profile_end(objective, u, i, -1, cost0 + CHI2_1_95 * s2, profile_points)
            hi_u = _profile_end(objective, u, i, +1, cost0 + CHI2_1_95 * s2, profile_points)
        lo_u = min(max(lo_u, 0.0), 1.0) if np.isfinite(lo_u) else 0.0
        hi_u = min(max(hi_u, 0.0), 1.0) if np.isfinite(hi_u) else 1.0
        uu = np.array(u, float)
        uu[i] = lo_u
        lo = to_values(uu, specs)[full]
        uu[i] = hi_u
        hi = to_values(uu, specs)[full]
        value = to_values(u, specs)[full]
        out[full] = {"identifiable": reason == "", "reason": reason or "determined by the data",
                     "se_fraction_of_range": _round(float(se[i]) if np.isfinite(se[i]) else None, 4),
                     "sensitivity_db": _round(float(norms[i]), 4), "value": _round(value),
                     "ci95": [_round(lo), _round(hi)], "ci_method": method, "unit": p.unit}
    return out


def _profile_end(objective, u, i, direction, threshold, n_eval):
    """Scaled position where Σρ² first exceeds ``threshold`` moving along parameter ``i`` (bisection),
    or the bound (0 or 1) when it never does."""
    edge = 1.0 if direction > 0 else 0.0
    if abs(edge - u[i]) < 1e-9:
        return edge
    uu = np.array(u, float)
    uu[i] = edge
    if float(np.sum(objective(uu) ** 2)) <= threshold:
        return edge
    inside, outside = float(u[i]), edge
    for _ in range(max(n_eval - 1, 1)):
        mid = 0.5 * (inside + outside)
        uu[i] = mid
        if float(np.sum(objective(uu) ** 2)) > threshold:
            outside = mid
        else:
            inside = mid
    return 0.5 * (inside + outside)
