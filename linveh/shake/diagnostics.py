"""Amplitude diagnostics on multi-level shake data.

Three checks, each on a :class:`~linveh.shake.result.ShakeResult` (measured or simulated):

1. **Homogeneity** – do the gains at different levels overlay? Every level is
   compared with the largest-amplitude level (the reference): the reference's log
   gain is interpolated linearly in log frequency at the level's frequencies
   (inside the common range) and the deviation ``d = ln g − ln g_ref`` is taken.
   The level overlays if ``max |d| ≤ threshold``, with ``threshold = 3·√2·σ`` when
   the data have repeats (σ = pooled within-level standard deviation of ln gain
   over repeated (level, input, channel, frequency) rows), else
   ``threshold = ln(1 + rel_tol)`` (default rel_tol = 5 %, stated in the report).
2. **Resonance per level** – frequency (Hz) and gain of each channel's largest
   gain, refined by a parabola through the three points around it in (ln f, ln g).
3. **Per-level linear refit** – for every level separately the suspension
   stiffness and damping of the linear model are refitted (scale factors on the
   nominal ``k_susp``/``c_susp``, by :func:`scipy.optimize.least_squares` on ln-gain
   residuals). Trailer: one suspension (k, c). Truck: front and rear groups
   (fl+fr, rl+rr), each a k and a c scale. Standard errors from the Jacobian
   (``s²·(JᵀJ)⁻¹``, s² = residual variance).

Flag rule (trend from the smallest- to the largest-amplitude level of each
fitted quantity, ``r = ln(p_large / p_small)``): significant when
``|r| > 3·sqrt(se_small² + se_large²)`` **and** the relative change exceeds 10 %.
A quantity pinned at a fit bound counts with its bound value and its se is taken
from the other level only (it is not identifiable there, and that itself is
a sign of the locked or bottomed suspension).

* significant fall of any damping  -> "damping falls as amplitude grows: friction-like"
  (Coulomb friction's equivalent viscous damping is 4F/(π·ω·X), falling as the
  stroke X grows; friction also stiffens small strokes);
* significant rise of any stiffness -> "stiffness rises with amplitude: bump-stop-like";
* both -> both phrases joined by "; ";
* none, and the gains overlay -> "consistent with linear";
* other significant trends only -> "amplitude dependent: ..." naming them;
* no significant trend but the gains do not overlay ->
  "inconclusive: gains differ between levels, no significant trend in the linear refit".
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from linveh._validate import fmt
from linveh.models import VehicleStructure
from linveh.shake.linear import _linear_complex_gain, is_shake_result
from linveh.shake.sequence import tire_name
from linveh.vehicles import get_vehicle

__all__ = ["AmplitudeDiagnosis", "diagnose_amplitude", "homogeneity", "resonances", "refit_levels",
           "suspension_groups"]

FRICTION = "damping falls as amplitude grows: friction-like"
BUMP_STOP = "stiffness rises with amplitude: bump-stop-like"
LINEAR = "consistent with linear"
INCONCLUSIVE = "inconclusive: gains differ between levels, no significant trend in the linear refit"


def suspension_groups(struct):
    """Groups of suspension elements that share one k and one c scale in the refit.

    Elements are grouped by the axle position they carry: the smallest ``tire_x_in`` of the
    tires on the dofs the element's wheel side moves (``S`` row and ``T`` columns). One
    position: ``{"susp": all elements}`` (the trailer); two: ``"front"`` and ``"rear"`` (the
    truck: ``{"front": [fl, fr], "rear": [rl, rr]}``); more: ``"axle1"``, ``"axle2"``, ...
    front to rear. An element that carries no tire (e.g. a seat suspension) is a group of
    its own, named by the element.
    """
    S = np.asarray(struct.S, float)
    T = np.asarray(struct.T, float)
    x = np.asarray(struct.tire_x_in, float)
    tire_dof = np.any(T != 0, axis=0)
    pos, own = {}, {}
    for j, name in enumerate(struct.susp):
        dofs = (S[j] != 0) & tire_dof
        tires = np.flatnonzero(np.any(T[:, dofs] != 0, axis=1)) if dofs.any() else np.array([], int)
        if tires.size:
            pos.setdefault(round(float(x[tires].min()), 6), []).append(j)
        else:
            own[name] = [j]
    keys = sorted(pos)
    if len(keys) == 1:
        groups = {"susp": pos[keys[0]]}
    elif len(keys) == 2:
        groups = {"front": pos[keys[0]], "rear": pos[keys[1]]}
    else:
        groups = {f"axle{k + 1}": pos[x0] for k, x0 in enumerate(keys)}
    for name, idx in own.items():
        groups[name if name not in groups else f"susp_{name}"] = idx
    return groups


# ------------------------------------------------------------ homogeneity
def _within_sigma(res):
    """Pooled within-level sd of ln gain over repeated rows, and the number of repeat dof."""
    keys = {}
    for i in range(len(res)):
        k = (res.level[i], res.input[i], res.channel[i], round(float(res.freq_hz[i]), 9))
        keys.setdefault(k, []).append(math.log(res.gain[i]))
    ss, dof = 0.0, 0
    for v in keys.values():
        if len(v) > 1:
            v = np.array(v)
            ss += float(np.sum((v - v.mean()) ** 2))
            dof += len(v) - 1
    return (math.sqrt(ss / dof) if dof else None), dof


def _mean_curve(sub):
    """(f, mean ln g) over unique frequencies, sorted."""
    f = np.round(sub.freq_hz, 9)
    uf = np.unique(f)
    lg = np.array([np.mean(np.log(sub.gain[f == x])) for x in uf])
    return uf, lg


def homogeneity(res, rel_tol: float = 0.05):
    """Homogeneity check; returns (homogeneous, threshold_ln, sigma_within, rows).

    ``rows``: one dict per (level, input, channel) with ``max_dev_pct`` (largest
    |g/g_ref − 1|, %) and ``overlays`` (bool); the reference level has no row.
    """
    if not rel_tol > 0:
        raise ValueError(f"rel_tol: expected > 0 (relative tolerance), got {fmt(rel_tol)}")
    sigma, dof = _within_sigma(res)
    thr = 3 * math.sqrt(2) * sigma if sigma is not None and sigma > 0 else math.log1p(rel_tol)
    levels = res.levels()
    ref = levels[-1]
    rows = []
    for inp in res.inputs():
        for ch in res.channels():
            r_sub = res.select(level=ref, input=inp, channel=ch)
            if len(r_sub) < 2:
                continue
            rf, rl = _mean_curve(r_sub)
            for lev in levels[:-1]:
                sub = res.select(level=lev, input=inp, channel=ch)
                if not len(sub):
                    continue
                f, lg = _mean_curve(sub)
                m = (f >= rf[0]) & (f <= rf[-1])
                if not m.any():
                    continue
                d = lg[m] - np.interp(np.log(f[m]), np.log(rf), rl)
                j = int(np.argmax(np.abs(d)))
                rows.append(dict(level=lev, ref_level=ref, input=inp, channel=ch, n_points=int(m.sum()),
                                 max_dev_pct=float(np.expm1(d[j]) * 100),
                                 at_freq_hz=float(f[m][j]), overlays=bool(np.max(np.abs(d)) <= thr)))
    return all(r["overlays"] for r in rows), thr, sigma, rows


# -------------------------------------------------------------- resonance
def resonances(res):
    """Peak frequency (Hz) and peak gain per (level, input, channel), parabola-refined."""
    out = []
    for lev in res.levels():
        for inp in res.inputs():
            for ch in res.channels():
                sub = res.select(level=lev, input=inp, channel=ch)
                if len(sub) < 1:
                    continue
                f, lg = _mean_curve(sub)
                j = int(np.argmax(lg))
                fp, gp, edge = f[j], math.exp(lg[j]), j in (0, len(f) - 1)
                if not edge:
                    x = np.log(f[j - 1:j + 2])
                    a, b, c = np.polyfit(x, lg[j - 1:j + 2], 2)
                    if a < 0:
                        xv = -b / (2 * a)
                        if x[0] <= xv <= x[2]:
                            fp, gp = math.exp(xv), math.exp(np.polyval([a, b, c], xv))
                out.append(dict(level=lev, input=inp, channel=ch, peak_freq_hz=float(fp), peak_gain=float(gp),
                                at_edge=bool(edge)))
    return out


# ------------------------------------------------------------------ refit
def _model_gains(struct, f, tires, channels):
    """|gain| for rows (f_i, tire_i, channel_i) of the linear struct (vectorized per tire)."""
    g = np.empty(len(f))
    for t in set(tires):
        mt = np.array([x == t for x in tires])
        chs = sorted(set(np.asarray(channels, object)[mt].tolist()))
        uf, inv = np.unique(f[mt], return_inverse=True)
        T = _linear_complex_gain(struct, uf, chs, t)
        ci = np.array([chs.index(c) for c in np.asarray(channels, object)[mt]])
        g[mt] = np.abs(T[ci, inv])
    return g


def _scaled(struct, groups, x):
    ng = len(groups)
    ks, cs = np.array(struct.k_susp, float), np.array(struct.c_susp, float)
    for gi, idx in enumerate(groups.values()):
        ks[idx] *= math.exp(x[gi])
        cs[idx] *= math.exp(x[ng + gi])
    return dataclasses.replace(struct, k_susp=ks, c_susp=cs)


def _tire(name, struct):
    """Tire of ``struct`` driven by shake input ``name`` (the vehicle's names, else the seed's)."""
    try:
        t = tire_name(name, struct)
    except ValueError:
        t = None
    return t if t in struct.tires else tire_name(name)


def refit_levels(res, struct, bound_factor: float = 30.0):
    """Per-level refit of suspension stiffness and damping (see module docstring).

    Returns a list of dicts (one per level, increasing amplitude) with, per group
    ``g``: ``k_<g>_lb_in``, ``c_<g>_lb_s_in`` (per element, lb/in and lb·s/in),
    ``se_ln_k_<g>``, ``se_ln_c_<g>`` (standard errors of ln k, ln c), ``at_bound_*``,
    plus ``rms_ln_resid`` and ``disp_pp_in_median``.
    """
    from scipy.optimize import least_squares
    groups = suspension_groups(struct)
    ng = len(groups)
    lb = math.log(bound_factor)
    out = []
    for lev in res.levels():
        sub = res.select(level=lev)
        f = sub.freq_hz
        tires = [_tire(i, struct) for i in sub.input]
        chans = list(sub.channel)
        y = np.log(sub.gain)

        def resid(x):
            return np.log(_model_gains(_scaled(struct, groups, x), f, tires, chans)) - y

        sol = least_squares(resid, np.zeros(2 * ng), bounds=(-lb * np.ones(2 * ng), lb * np.ones(2 * ng)),
                            x_scale=1.0, diff_step=1e-4)
        n, p = len(y), 2 * ng
        s2 = float(np.sum(sol.fun ** 2)) / max(n - p, 1)
        J = sol.jac
        try:
            cov = s2 * np.linalg.pinv(J.T @ J)
            se = np.sqrt(np.maximum(np.diag(cov), 0.0))
        except np.linalg.LinAlgError:  # pragma: no cover
            se = np.full(p, np.inf)
        row = dict(level=lev, disp_pp_in_median=float(np.median(sub.input_disp_pp_in)),
                   rms_ln_resid=float(np.sqrt(np.mean(sol.fun ** 2))), n_points=n)
        for gi, (gname, idx) in enumerate(groups.items()):
            row[f"k_{gname}_lb_in"] = float(np.mean(np.asarray(struct.k_susp)[idx]) * math.exp(sol.x[gi]))
            row[f"c_{gname}_lb_s_in"] = float(np.mean(np.asarray(struct.c_susp)[idx]) * math.exp(sol.x[ng + gi]))
            row[f"se_ln_k_{gname}"] = float(se[gi])
            row[f"se_ln_c_{gname}"] = float(se[ng + gi])
            row[f"at_bound_k_{gname}"] = bool(abs(sol.x[gi]) > lb - 1e-3)
            row[f"at_bound_c_{gname}"] = bool(abs(sol.x[ng + gi]) > lb - 1e-3)
        out.append(row)
    return out


def _trend(rows, key, se_key, bound_key, min_rel=0.10, n_se=3.0):
    """(r = ln(p_last/p_first), significant) for one fitted quantity over the levels."""
    a, b = rows[0], rows[-1]
    r = math.log(b[key] / a[key])
    ses = [x[se_key] for x in (a, b) if not x[bound_key] and np.isfinite(x[se_key])]
    if not ses:
        return r, False
    se = math.sqrt(sum(s * s for s in ses))
    return r, bool(abs(r) > n_se * se and abs(math.expm1(r)) > min_rel)


@dataclass
class AmplitudeDiagnosis:
    """Result of :func:`diagnose_amplitude`.

    Attributes
    ----------
    flag : str
        Plain-words verdict (see the module docstring for the rule).
    homogeneous : bool
        Whether every level's gains overlay the largest level's within the threshold.
    threshold_pct : float
        Homogeneity threshold, % (from repeats or the stated tolerance).
    sigma_within : float or None
        Pooled within-level sd of ln gain (None: no repeats; the tolerance was used).
    homogeneity_rows, resonance_rows, refit_rows : list of dict
    trends : dict
        ``name -> (relative change from smallest to largest level, significant)``.
    """

    flag: str
    homogeneous: bool
    threshold_pct: float
    sigma_within: object
    homogeneity_rows: list = field(default_factory=list)
    resonance_rows: list = field(default_factory=list)
    refit_rows: list = field(default_factory=list)
    trends: dict = field(default_factory=dict)

    @property
    def levels(self):
        return [r["level"] for r in self.refit_rows]

    def report(self) -> str:
        """Plain-text summary: verdict, homogeneity, resonances (bounce), per-level refit."""
        L = [f"Amplitude diagnosis: {self.flag}",
             f"Homogeneity: {'gains overlay' if self.homogeneous else 'gains do NOT overlay'} "
             f"(threshold {self.threshold_pct:.1f} % "
             f"{'from repeats' if self.sigma_within is not None else 'stated tolerance, no repeats'})"]
        for r in self.homogeneity_rows:
            L.append(f"  {r['level']:>8s} vs {r['ref_level']}: {r['input']}/{r['channel']}: max deviation "
                     f"{r['max_dev_pct']:+.1f} % at {r['at_freq_hz']:.3g} Hz")
        L.append("Resonance per level (bounce, or the first channel of each input):")
        for r in self.resonance_rows:
            chans = [x["channel"] for x in self.resonance_rows if x["input"] == r["input"]]
            if r["channel"] != ("bounce" if "bounce" in chans else chans[0]):
                continue
            L.append(f"  {r['level']:>8s} {r['input']}/{r['channel']}: {r['peak_freq_hz']:.3g} Hz, "
                     f"gain {r['peak_gain']:.3g}{' (at the edge of the range)' if r['at_edge'] else ''}")
        L.append("Per-level linear refit (per suspension element):")
        for r in self.refit_rows:
            parts = [f"{k}={v:.4g}" for k, v in r.items() if k.startswith(("k_", "c_"))]
            L.append(f"  {r['level']:>8s} (median {r['disp_pp_in_median']:.3g} in p-p): " + ", ".join(parts)
                     + f", rms ln residual {r['rms_ln_resid']:.3f}")
        L.append("Trends smallest -> largest level: " + ", ".join(
            f"{k} {v[0] * 100:+.0f} %{' (significant)' if v[1] else ''}" for k, v in self.trends.items()))
        return "\n".join(L)


def diagnose_amplitude(res, vehicle="trailer", *, params=None, model=None, rel_tol=0.05,
                       min_rel_change=0.10, n_se=3.0) -> AmplitudeDiagnosis:
    """Amplitude diagnostics of multi-level shake data.

    Parameters
    ----------
    res : ShakeResult
        Measured (``ShakeResult.from_csv``) or simulated gains with ≥ 2 levels.
    vehicle : str, path or Vehicle
        Vehicle whose linear model is refitted: ``"trailer"``, ``"truck"``, a shipped name or a
        ``.toml``/``.json`` description file (:func:`linveh.vehicles.get_vehicle`).
    params : ParameterSet, optional
        Nominal parameters (default: the vehicle's defaults).
    model : VehicleStructure, optional
        Nominal linear structure (overrides ``vehicle``/``params``).
    rel_tol : float
        Homogeneity tolerance on the gain ratio when the data have no repeats (default 0.05 = 5 %).
    min_rel_change : float
        Smallest relative change of a refitted parameter that may be flagged (default 0.10).
    n_se : float
        Significance: the change must exceed ``n_se`` standard errors (default 3).
    """
    if not is_shake_result(res):
        raise ValueError(f"res: expected a ShakeResult, got {type(res).__name__}")
    if len(res.levels()) < 2:
        raise ValueError(f"res: amplitude diagnostics need at least 2 levels, got {res.levels()}")
    if model is None:
        struct = vehicle if isinstance(vehicle, VehicleStructure) and params is None else \
            get_vehicle(vehicle).structure(params)
    else:
        struct = model
    hom, thr, sigma, hrows = homogeneity(res, rel_tol)
    rrows = resonances(res)
    frows = refit_levels(res, struct)
    trends, falls_c, rises_k, other = {}, False, False, []
    for gname in suspension_groups(struct):
        for q, unit in (("k", "lb_in"), ("c", "lb_s_in")):
            r, sig = _trend(frows, f"{q}_{gname}_{unit}", f"se_ln_{q}_{gname}", f"at_bound_{q}_{gname}",
                            min_rel_change, n_se)
            trends[f"{q}_{gname}"] = (math.expm1(r), sig)
            if sig:
                if q == "c" and r < 0:
                    falls_c = True
                elif q == "k" and r > 0:
                    rises_k = True
                else:
                    other.append(f"{'stiffness' if q == 'k' else 'damping'} ({gname}) "
                                 f"{'rises' if r > 0 else 'falls'} with amplitude")
    if falls_c or rises_k:
        flag = "; ".join(s for s, on in ((FRICTION, falls_c), (BUMP_STOP, rises_k)) if on)
    elif other:
        flag = "amplitude dependent: " + "; ".join(other)
    elif hom:
        flag = LINEAR
    else:
        flag = INCONCLUSIVE
    return AmplitudeDiagnosis(flag=flag, homogeneous=hom, threshold_pct=float(np.expm1(thr) * 100),
                              sigma_within=sigma, homogeneity_rows=hrows, resonance_rows=rrows,
                              refit_rows=frows, trends=trends)
