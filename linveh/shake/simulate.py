"""Simulated sine (shake) tests: linear from the frequency response, nonlinear by
steady-state sine simulation with :func:`linveh.nonlinear.core.run`.

Gain and phase definitions (the shake CSV's): ``gain`` = amplitude of the output
acceleration's fundamental (g for bounce and wheel, rad/s² for pitch and roll)
over the amplitude of the input (shaker) acceleration in g; ``phase_deg`` = phase
of the output acceleration relative to the input acceleration, in (-180, 180].

Linear path: with ``H`` the road-elevation response (output per inch of
elevation, :func:`linveh.transfer.elevation_response`), the input acceleration
is ``-ω² z / g`` (g), so the complex gain is ``-H·g/ω²``.

Simulation path (any model, with suspension friction, bump stops, tire lift-off; no
soil: the tire stands on the shaker table): the
driven tire gets ``zr = A·e(t)·sin(ωt)`` and its exact rate; the other tires are
held still (the other shakers hold still). ``e(t)`` is a raised-cosine ramp over
the first half of the settling time (``start="ramp"``), or 1 with the run
started from the linear model's steady state (``start="steady"``, used for
linear runs: no transient at all). The settling time is ``n_tau`` times the
slowest decay time of the linear model (capped at ``settle_max_s``); the
fundamental is then fitted by least squares on (sin, cos, 1) over the last
``n_fit_periods`` whole periods, sampled ``steps_per_period`` times per period
or every ``dt_max_s`` (2 ms), whichever is finer. ``core.run`` holds the inputs
linear between samples, an error of order (ω·dt)²: against the frequency
response the linear sine simulation agrees to < 0.1 % in gain on the seed's
sequences (tests require 0.5 %).
"""

from __future__ import annotations

import inspect
import math
import sys
import time

import numpy as np

from linveh import _validate as check
from linveh.units import G_IN_S2
from linveh.shake import linear as _linear
from linveh.shake.linear import (_as_struct, _channels, _check_freqs, _check_inputs, _check_levels, _csv_name,
                                 _is_statespace, _names, _new_cols, _rows_from_complex,
                                 _vehicle_or_none)
from linveh.shake.result import ShakeResult
from linveh.shake.sequence import ShakeSequence, tire_name
import inspect

__all__ = ["shake_test", "linear_gains", "run_sequence", "steady_sine", "fit_fundamental"]


def linear_gains(vehicle, freqs_hz, levels, input="tire", model=None, *, channels=None, params=None):
    """Shake-test gains of a linear model straight from its frequency response.

    Same arguments and result as :func:`shake_test`; the gains do not depend on
    the level (linearity), only ``input_disp_pp_in`` does.
    """
    return _linear.linear_gains(vehicle, freqs_hz, levels, input, model, channels=channels, params=params,
                                cls=ShakeResult)


def fit_fundamental(t_s, y, f_hz):
    """Least-squares fit ``y ≈ a·sin(ωt) + b·cos(ωt) + c``; returns the complex
    amplitude ``b - j·a`` (so that ``y ≈ Re(Y·e^{jωt}) + c``), vectorized over
    the leading axes of ``y`` (time on the last axis)."""
    w = 2 * np.pi * f_hz
    X = np.column_stack([np.sin(w * t_s), np.cos(w * t_s), np.ones_like(t_s)])
    coef, *_ = np.linalg.lstsq(X, np.asarray(y).reshape(-1, len(t_s)).T, rcond=None)
    Y = coef[1] - 1j * coef[0]
    return Y.reshape(np.shape(y)[:-1])


#: Options of :func:`steady_sine` that ``shake_test(**sim_kw)`` passes on, with their checks.
_SIM_KW = {
    "n_tau": lambda v, k: check.number(v, k, "", 0.0, 1e3, lo_open=True),
    "settle_max_s": lambda v, k: check.number(v, k, "s", 0.0, 1e4, lo_open=True),
    "n_fit_periods": lambda v, k: None if v is None else check.integer(v, k, 1, 1e6),
    "fit_min_s": lambda v, k: check.number(v, k, "s", 0.0, 1e4, lo_open=True),
    "steps_per_period": lambda v, k: check.integer(v, k, 8, 100_000),
    "dt_max_s": lambda v, k: check.number(v, k, "s", 0.0, 1.0, lo_open=True),
    "soil": lambda v, k: _check_soil(v),
}


def _dwell_options(sim_kw):
    """(the dwell options of :func:`steady_sine`, its defaults filled in; the run options) of ``shake_test``'s
    ``**sim_kw``."""
    sig = inspect.signature(steady_sine).parameters
    names = ("n_tau", "settle_max_s", "n_fit_periods", "fit_min_s", "steps_per_period", "dt_max_s")
    return {k: sim_kw.get(k, sig[k].default) for k in names}, {k: v for k, v in sim_kw.items() if k not in names}


def _check_soil(soil):
    """A soil under the shaken tires (passed to ``core.run``): None or a SoilParams-like object."""
    from linveh.nonlinear.soil import SoilParams
    if soil is not None and not isinstance(soil, SoilParams) and not hasattr(soil, "per_tire"):
        raise check.ArgumentTypeError(f"soil: expected None or a linveh.nonlinear.soil.SoilParams, "
                                      f"got {check.fmt(soil)}")
    return soil


def _check_sim_kw(sim_kw):
    """Check ``shake_test``'s extra keywords (the dwell options of :func:`steady_sine`)."""
    unknown = sorted(set(sim_kw) - set(_SIM_KW))
    if unknown:
        raise check.ArgumentTypeError(f"shake_test(): unknown keyword argument(s) {', '.join(unknown)}; "
                                      f"known dwell options: {', '.join(_SIM_KW)}")
    for k, v in sim_kw.items():
        _SIM_KW[k](v, k)


def _slowest_decay_s(struct):
    """Slowest decay time (s) of the linear model's modes: 1 / min |Re(λ)|."""
    import scipy.linalg
    n = struct.M.shape[0]
    K, C = struct.K, struct.C
    Minv = np.linalg.inv(struct.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    sig = np.abs(np.real(scipy.linalg.eigvals(A)))
    sig = sig[sig > 1e-9]
    return 1.0 / sig.min() if sig.size else math.inf


def _linear_steady_x0(struct, tire_idx, A_in, w):
    """State (q, q̇) at t = 0 of the linear steady-state response to zr = A sin(ωt)."""
    K, C = struct.K, struct.C
    F = struct.Bk[:, tire_idx] + 1j * w * struct.Bc[:, tire_idx]
    Z = -1j * A_in                     # A sin(ωt) = Re(-jA e^{jωt})
    Q = np.linalg.solve(K - w * w * struct.M + 1j * w * C, F * Z)
    return np.concatenate([np.real(Q), np.real(1j * w * Q)])


def steady_sine(struct, tire, f_hz, amp_in, channels, *, start="ramp", n_tau=5.0, settle_max_s=20.0,
                n_fit_periods=None, fit_min_s=2.0, steps_per_period=64, dt_max_s=0.002, decay_s=None,
                return_info=False, **run_kw):
    """One steady-state sine dwell with :func:`linveh.nonlinear.core.run`.

    Parameters
    ----------
    struct : VehicleStructure
    tire : str
        linveh tire name driven; the other tires are held still.
    f_hz : float
        Drive frequency, Hz.
    amp_in : float
        Displacement amplitude (peak), in.
    channels : list of str
        Output channels to fit.
    start : {"ramp", "steady"}
        Raised-cosine ramp from rest, or start at the linear steady state.
    n_tau, settle_max_s : float
        Settling time = min(n_tau × slowest linear decay time, settle_max_s), s (≥ 3 periods).
    n_fit_periods : int or None
        Whole periods fitted (default: enough for ``fit_min_s`` seconds, ≥ 4).
    steps_per_period : int
        Output samples per period (also the input sampling).
    dt_max_s : float
        Largest output/integration step, s.
    decay_s : float or None
        Slowest decay time (s) if already known.
    return_info : bool
        Also return a dict with ``separation_fraction`` (fraction of the fitted
        samples with the tire off the shaker), ``n_events`` and ``duration_s`` (s).
    **run_kw
        Forwarded to ``core.run`` (``susp_friction_lb``, ``susp_k_stick``, ``bump_stop``, ``lift_off``).

    Returns
    -------
    Y : numpy.ndarray, complex, (n_channel,)
        Output acceleration fundamental (channel units), phasor convention of :func:`fit_fundamental`.
    info : dict
        Only with ``return_info``.
    """
    from linveh.nonlinear import core
    d = _dwell(struct, tire, f_hz, amp_in, start=start, n_tau=n_tau, settle_max_s=settle_max_s,
               n_fit_periods=n_fit_periods, fit_min_s=fit_min_s, steps_per_period=steps_per_period,
               dt_max_s=dt_max_s, decay_s=decay_s, run_kw=run_kw)
    a = dict(d["member"])
    sim = core.run(a.pop("struct"), a.pop("t_s"), a.pop("zr_in"), a.pop("vr_in"), **a)
    return _dwell_result(d, sim, channels, f_hz, return_info)


def _dwell(struct, tire, f_hz, amp_in, *, start, n_tau, settle_max_s, n_fit_periods, fit_min_s, steps_per_period,
           dt_max_s, decay_s, run_kw):
    """The :func:`linveh.nonlinear.core.run_batch` member of one dwell of :func:`steady_sine` and its fit window."""
    w = 2 * np.pi * f_hz
    period = 1.0 / f_hz
    n_per = max(int(steps_per_period), int(math.ceil(period / dt_max_s - 1e-9)))
    dt = period / n_per
    if decay_s is None:
        decay_s = _slowest_decay_s(struct)
    if start == "steady":
        settle = 0.0
        linear_run = all(run_kw.get(k) is None for k in ("susp_friction_lb", "bump_stop", "soil"))
        n_settle = 1 if linear_run else int(math.ceil(min(max(n_tau * decay_s, 3 * period), settle_max_s) / period))
    elif start == "ramp":
        settle = min(max(n_tau * decay_s, 3 * period), settle_max_s)
        n_settle = int(math.ceil(settle / period))
    else:
        raise check.ArgumentError(f"start: expected 'ramp' or 'steady', got {start!r}")
    n_fit = n_fit_periods or max(4, int(math.ceil(fit_min_s / period)))
    n_t = check.sample_count((n_settle + n_fit) * n_per + 1, "freqs_hz",
                             f"samples for the dwell at {check.fmt(float(f_hz))} Hz")
    t = np.arange(n_t) * dt
    if start == "ramp":
        t_r = 0.5 * n_settle * period
        e = np.where(t < t_r, 0.5 * (1 - np.cos(np.pi * np.minimum(t, t_r) / t_r)), 1.0)
        de = np.where(t < t_r, 0.5 * np.pi / t_r * np.sin(np.pi * np.minimum(t, t_r) / t_r), 0.0)
        x0 = None
    else:
        if run_kw.get("soil") is not None:
            raise check.ArgumentError("start: 'steady' is not available with soil (its states have no linear "
                                      "steady state); "
                                      "use start='ramp'")
        e, de = np.ones_like(t), np.zeros_like(t)
        x0 = _linear_steady_x0(struct, list(struct.tires).index(tire), amp_in, w)
        if run_kw.get("susp_friction_lb") is not None:
            x0 = np.concatenate([x0, np.zeros(len(struct.susp))])   # friction stick-spring states at 0
    nt = len(struct.tires)
    zr = np.zeros((nt, n_t))
    vr = np.zeros((nt, n_t))
    k = list(struct.tires).index(tire)
    zr[k] = amp_in * e * np.sin(w * t)
    vr[k] = amp_in * (de * np.sin(w * t) + e * w * np.cos(w * t))
    return dict(member=dict(struct=struct, t_s=t, zr_in=zr, vr_in=vr, x0=x0, dt_int=dt, **run_kw),
                fit=slice(n_t - 1 - n_fit * n_per, n_t - 1), t=t)


def _dwell_result(d, sim, channels, f_hz, return_info):
    """The fundamental (and the info) of :func:`steady_sine` from a dwell's :class:`SimData`."""
    t, sl = d["t"], d["fit"]
    Y = np.array([fit_fundamental(t[sl], np.asarray(sim.outputs[c])[sl], f_hz) for c in channels])
    if return_info:
        sep = np.asarray(sim.separated)[:, sl]
        return Y, dict(separation_fraction=float(sep.mean()), n_events=int(sim.n_events), duration_s=float(t[-1]))
    return Y


def shake_test(vehicle, freqs_hz, levels, input="tire", model=None, *, channels=None, method="auto",
               params=None, susp_friction_lb=None, susp_k_stick=None, bump_stop=None,
               lift_off=True, start=None, progress=False, **sim_kw) -> ShakeResult:
    """Simulate the seed's laboratory sine test on any model.

    Parameters
    ----------
    vehicle : str, path, Vehicle or VehicleStructure
        ``"trailer"``, ``"truck"``, a shipped name or a ``.toml``/``.json`` description file
        (:func:`linveh.vehicles.get_vehicle`; used when ``model`` is None, and for the names of
        the inputs of a StateSpace model).
    freqs_hz : array_like
        Drive frequencies, Hz, 1e-3 to 1e4 Hz (a simulated dwell must also fit in
        2,000,000 samples: refused before allocating otherwise).
    levels : sequence of (ShakeLevel or str)
        ``"0.1in"``: constant peak-to-peak displacement (in) with the 1 g **peak**
        ceiling; ``"0.3g"``: constant peak-to-peak acceleration (g); sizes 1e-6 to 100.
    input : str or sequence of str
        Driven tire(s), one at a time: the vehicle's shake inputs (``Vehicle.shake_inputs``:
        ``"tire"`` for the trailer, ``rf, lf, rr, lr`` for the truck; by default the tire
        names) or its tire names (truck ``fr, fl, rr, rl``).
    model : None, control.StateSpace, VehicleStructure or object with ``shake_gains``
        None: the default linear model of ``vehicle``. A StateSpace is linear
        (frequency response only). An object with a method ``shake_gains`` is
        the workbench's hook: ``shake_gains(rows)`` returning one gain per row of
        a template :class:`ShakeResult` (as :class:`linveh.workbench.VehicleModel`
        does, by describing functions; phase then unknown) or
        ``shake_gains(freqs_hz, levels, input)`` returning a ShakeResult. A model
        with ``structure()`` and ``nonlinear_options()`` (a workbench
        ``VehicleModel``) is simulated for real with ``method="simulate"`` (or
        when friction/bump-stop options are also passed).
    channels : sequence of str, optional
        Output channels (default: every acceleration channel of the model).
    method : {"auto", "frequency", "simulate"}
        "auto": frequency response when the model is linear (no friction or bump
        stop given), simulation otherwise.
    params : ParameterSet, optional
        Parameters for the default structure.
    susp_friction_lb : float or (n_susp,) array, optional
        Coulomb friction force of each suspension element, lb (elasto-plastic
        element of :func:`linveh.nonlinear.core.run`).
    susp_k_stick : float or (n_susp,) array, optional
        Its stick stiffness, lb/in (default 100 × k_susp); only with ``susp_friction_lb``.
    bump_stop : dict, optional
        ``dict(gap_in=..., k_lb_in=...)``: bump stop on every suspension element (in, lb/in).
    lift_off : bool
        Tire force limited to compression (the tire may leave the shaker); default True.
    start : {"ramp", "steady"} or None
        Start of each dwell (default: "steady" for a linear model, "ramp" otherwise);
        any other value is refused.
    progress : bool
        Print one line per level on stderr.
    **sim_kw
        Passed to :func:`steady_sine`: ``soil`` (a SoilParams under the shaken tire), ``n_tau`` (0-1000),
        ``settle_max_s`` (0-1e4 s),
        ``n_fit_periods`` (integer >= 1 or None), ``fit_min_s`` (0-1e4 s),
        ``steps_per_period`` (integer 8-100000), ``dt_max_s`` (0-1 s); other keywords
        are refused.

    Raises
    ------
    linveh._validate.ArgumentError
        (a ValueError) naming the argument; ``ArgumentTypeError`` (also a TypeError)
        for a wrong type. Every argument is checked before the first dwell.

    Returns
    -------
    ShakeResult
        Per level, input, frequency and channel: gain (output acceleration
        amplitude / input acceleration amplitude, g/g or (rad/s²)/g) and phase (deg).
        Simulated results carry ``meta["lift_off_dwells"]``: (input, level, f_hz,
        fraction of the fitted samples with the tire off the shaker) for every
        dwell where the tire left the shaker (with ``lift_off=True``).
    """
    f = _check_freqs(freqs_hz)
    levels = _check_levels(levels)
    check.choice(method, "method", ("auto", "frequency", "simulate"))
    if start is not None:
        check.choice(start, "start", ("ramp", "steady"))
    for name, flag in (("lift_off", lift_off), ("progress", progress)):
        if not isinstance(flag, (bool, np.bool_)):
            raise check.ArgumentTypeError(f"{name}: expected True or False, got {check.fmt(flag)}")
    _check_sim_kw(sim_kw)
    if susp_k_stick is not None and susp_friction_lb is None:
        raise check.ArgumentError("susp_k_stick: only meaningful with susp_friction_lb (the friction element's "
                                  "stick spring)")
    nl = dict(susp_friction_lb=susp_friction_lb, susp_k_stick=susp_k_stick, bump_stop=bump_stop)
    nonlinear = any(v is not None for v in nl.values())
    if model is not None and _is_workbench(model) and (method == "simulate" or nonlinear):
        # true nonlinear simulation of a workbench model: its structure and its effects' options
        opts = dict(model.nonlinear_options())
        opts.update({k: v for k, v in nl.items() if v is not None})
        return shake_test(vehicle, f, levels, input, model.structure(), channels=channels, method="simulate",
                          lift_off=lift_off, start=start, progress=progress, **opts, **sim_kw)
    if model is not None and callable(getattr(model, "shake_gains", None)):
        if method == "simulate":
            raise check.ArgumentError("method: 'simulate' needs a VehicleStructure or a model with structure() and "
                                      "nonlinear_options(); this model only offers shake_gains")
        return _call_hook(model, f, levels, input, channels)
    if _is_statespace(model):
        if nonlinear or method == "simulate":
            raise check.ArgumentError("model: a control.StateSpace is linear and is evaluated by its frequency "
                                      "response; pass a VehicleStructure (linveh.models.structure) to simulate it "
                                      "or add friction")
        return linear_gains(vehicle, f, levels, input, model, channels=channels)
    if method == "frequency" or (method == "auto" and not nonlinear):
        if nonlinear:
            raise check.ArgumentError("method: 'frequency' is only for linear models; drop the friction/bump-stop "
                                      "options or use method='simulate'")
        return linear_gains(vehicle, f, levels, input, model, channels=channels, params=params)
    struct = _as_struct(vehicle, model, params)
    chans = _channels(struct, channels)
    tires = _check_inputs(input, struct)
    from linveh.nonlinear.core import check_run_options
    check_run_options(struct, **nl)
    if start is None:
        start = "ramp" if nonlinear or sim_kw.get("soil") is not None else "steady"
    run_kw = {k: v for k, v in nl.items() if v is not None}
    run_kw["lift_off"] = lift_off
    decay = _slowest_decay_s(struct)
    t0 = time.perf_counter()
    cols = _new_cols()
    lifted = []
    csv = {tire: _csv_name(tire, struct) for tire in tires}        # shake-CSV input names, looked up once
    from linveh.nonlinear.core import run_batch
    dw = _dwell_options(sim_kw)
    T = {(tire, lev.label): np.empty((len(chans), len(f)), complex) for tire in tires for lev in levels}
    lifts = {}
    for j, fi in enumerate(f):
        # the dwells at one frequency (every tire and level) share the time grid: one batch
        cases = [(tire, lev, float(lev.amplitude_in(f)[j])) for tire in tires for lev in levels]
        ds = [_dwell(struct, tire, fi, a, start=start, decay_s=decay, run_kw={**run_kw, **dw[1]}, **dw[0])
              for tire, lev, a in cases]
        for (tire, lev, a), d, sim in zip(cases, ds, run_batch([d["member"] for d in ds])):
            Y, info = _dwell_result(d, sim, chans, fi, True)
            if info["separation_fraction"] > 0:
                lifts[(tire, lev.label, j)] = (csv[tire], lev.label, float(fi), info["separation_fraction"])
            T[tire, lev.label][:, j] = Y / (1j * a * (2 * np.pi * fi) ** 2 / G_IN_S2)   # over the input acceleration phasor, g
    for tire in tires:
        for lev in levels:
            lifted += [lifts[tire, lev.label, j] for j in range(len(f)) if (tire, lev.label, j) in lifts]
            _rows_from_complex(T[tire, lev.label], [lev], f, chans, csv[tire], cols)
            if progress:
                print(f"[shake] {struct.vehicle} {csv[tire]} {lev.label}: {len(f)} dwells, "
                      f"{time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    res = ShakeResult(**cols, level_order=tuple(l.label for l in levels))
    res.meta.update(vehicle=struct.vehicle, method="sine simulation", start=start, lift_off_dwells=lifted,
                    elapsed_s=time.perf_counter() - t0, **{k: v for k, v in run_kw.items()})
    return res


def _is_workbench(model):
    return callable(getattr(model, "structure", None)) and callable(getattr(model, "nonlinear_options", None))


def _call_hook(model, f, levels, input, channels):
    """Gains from ``model.shake_gains``: either ``shake_gains(rows)`` -> gain per row
    (the workbench's :class:`linveh.workbench.VehicleModel`, describing-function
    linearization; no phase) or ``shake_gains(freqs_hz, levels, input)`` -> ShakeResult."""
    try:
        n_args = len([p for p in inspect.signature(model.shake_gains).parameters.values()
                      if p.default is inspect.Parameter.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)])
    except (TypeError, ValueError):  # pragma: no cover
        n_args = 3
    if n_args >= 3:
        res = model.shake_gains(f, levels, input)
        if not isinstance(res, ShakeResult):
            raise check.ArgumentError(f"model.shake_gains: expected it to return a ShakeResult, "
                                      f"got {type(res).__name__}")
        return res
    struct = model.structure() if callable(getattr(model, "structure", None)) else None
    if struct is None and channels is None:
        raise check.ArgumentError("channels: required when the model has no structure() to name its outputs")
    chans = _channels(struct, channels) if struct is not None else _names(channels, "channels", "a channel name")
    vehicle = struct if struct is not None else getattr(model, "vehicle", None)
    tires = _check_inputs(input, struct) if struct is not None else \
        [tire_name(i, _vehicle_or_none(vehicle)) for i in _names(input, "input", "a tire name")]
    parts = []
    for t in tires:
        # template rows (gain placeholder 1, phase unknown), ordered level, channel, frequency
        cols = _rows_from_complex(np.ones((len(chans), len(f)), complex), levels, f, chans, _csv_name(t, vehicle))
        tmpl = ShakeResult(**cols, level_order=tuple(l.label for l in levels))
        g = np.asarray(model.shake_gains(tmpl), float)
        if g.shape != (len(tmpl),):
            raise check.ArgumentError(f"model.shake_gains: expected {len(tmpl)} gains (one per row), "
                                      f"got shape {g.shape}")
        tmpl.gain = g
        tmpl.phase_deg = np.full(len(tmpl), np.nan)
        parts.append(tmpl)
    res = ShakeResult.concat(parts)
    res.meta.update(vehicle=getattr(model, "vehicle", None), method="model.shake_gains")
    return res


def run_sequence(seq: ShakeSequence, model=None, **kw) -> ShakeResult:
    """:func:`shake_test` over a :class:`ShakeSequence` (e.g. :func:`seed_test_sequence`)."""
    return shake_test(seq.vehicle, seq.freqs_hz, list(seq.levels), list(seq.inputs), model, **kw)
