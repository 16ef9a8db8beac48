"""Conformance check of a hypothesis: the contract every effect and parameter hypothesis must keep.

:func:`check_hypothesis` plays the part of scikit-learn's ``check_estimator`` for the
workbench: it takes one hypothesis (an :class:`~linveh.workbench.hypothesis.Effect`
instance or subclass, a catalog name, or a ``parameter:<name>`` hypothesis) and checks,
for every vehicle it applies to,

1. **declaration**: a non-empty string ``name``; ``reveals`` a non-empty subset of
   ``("psd", "ride", "rms", "shake")``; ``requires`` known features
   (:data:`~linveh.workbench.hypothesis.FEATURES`), ``requires_channels`` and a user's
   ``vehicles`` restriction tuples of names; ``params()`` a
   :class:`~linveh.params.ParameterSet` whose parameters vary, have finite bounds
   ``min < max`` and a default inside them; ``log_params`` among them and positive;
2. **bounds respected**: :meth:`Effect.check_values` accepts the bounds and rejects
   values just outside them (and non-numbers) with a ``ValueError``;
3. **identity at the neutral values**: where :meth:`Effect.neutral` gives values
   (``None`` means "only a limit", e.g. a filter's corner → ∞, and is reported as
   such), every prediction of the composed model equals the base model's
   (relative difference ≤ :data:`IDENTITY_RTOL`; like with like: the RMS of a model with an
   ``extra_psd`` or ``channel_response`` hook, which :class:`~linveh.workbench.model.VehicleModel`
   integrates from its PSD, is compared with the base model's RMS by that same path -- the two
   paths agree within 0.1 %, e.g. 4e-5 on a three-axle vehicle, not within the identity tolerance);
4. **finite predictions**: at the default values and at each parameter's bounds
   (the others at their defaults), every prediction is finite and ≥ 0;
5. **declared data kinds honoured**: a kind not in ``reveals`` is not changed by
   any of those values (relative change ≤ :data:`IDENTITY_RTOL`); each kind in
   ``reveals`` is changed by at least one of them (relative change ≥
   :data:`SENSITIVITY_RTOL`), so the hypothesis can be seen in the data it names.

Predictions per kind, on the hard course (C = 1.4e-5 ft, rigid) at 3 and 8 mph:
``psd``: ``predict_psd(..., run_kind="psd")`` at 24 log-spaced frequencies
0.4–30 Hz; ``ride``: the same with ``run_kind="ride"``; ``rms``: ``predict_rms``;
``shake``: ``shake_gains`` at 0.05 and 0.4 in peak-to-peak, 1–12 Hz, every channel of the
vehicle, on its first shake input (:attr:`linveh.vehicles.Vehicle.shake_inputs`: trailer
``tire``, truck ``rf``).

The vehicles checked: those given (names, description paths, :class:`~linveh.vehicles.Vehicle`
objects: any vehicle), by default the seed's two that the hypothesis applies to
(:meth:`~linveh.workbench.hypothesis.Effect.applies_to`), or, for a parameter hypothesis, its own
vehicle.

Example
-------
>>> from linveh.workbench.conformance import check_hypothesis
>>> check_hypothesis("tire_envelopment").passed
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from linveh.params import ParameterSet
from linveh.workbench.hypothesis import FEATURES, SEED_VEHICLES, _declared_vehicles, get, vehicle_of, Effect
from linveh.workbench.model import VehicleModel

__all__ = ["check_hypothesis", "ConformanceError", "ConformanceReport", "KINDS", "IDENTITY_RTOL",
           "SENSITIVITY_RTOL"]

#: Data kinds a hypothesis may declare in ``reveals``.
KINDS = ("psd", "ride", "rms", "shake")
#: Largest relative change that counts as "unchanged" (identity, undeclared kinds).
IDENTITY_RTOL = 1e-5
#: Smallest relative change that counts as "changed" (declared kinds).
SENSITIVITY_RTOL = 1e-4
_SURFACE = {"name": "hard", "C_ft": 1.4e-5, "soil": None}
_SPEEDS_MPH = (3.0, 8.0)
_F_HZ = np.geomspace(0.4, 30.0, 24)
_SHAKE_FREQS_HZ = (1.0, 2.0, 4.0, 8.0, 12.0)
_SHAKE_PP_IN = (0.05, 0.4)


class ConformanceError(AssertionError):
    """A hypothesis broke the contract; the message lists every failed check."""


@dataclass
class ConformanceReport:
    """Outcome of :func:`check_hypothesis`.

    Attributes
    ----------
    name : str
        The hypothesis checked.
    passed_checks : list of str
        Checks passed, ``"<vehicle>: <check>"``.
    failures : list of str
        Checks failed, with what was found.
    notes : list of str
        Things not checked and why (e.g. a neutral that is only a limit).
    """

    name: str
    passed_checks: list = field(default_factory=list)
    failures: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return not self.failures

    def __str__(self):
        lines = [f"conformance of {self.name!r}: {'passed' if self.passed else 'FAILED'} "
                 f"({len(self.passed_checks)} checks passed, {len(self.failures)} failed)"]
        lines += [f"  FAIL {m}" for m in self.failures]
        lines += [f"  note {m}" for m in self.notes]
        return "\n".join(lines)


def _instance(h):
    if isinstance(h, str):
        if h.startswith("parameter:"):
            raise ValueError(f"hypothesis: {h!r} is a parameter hypothesis; pass the instance "
                             "(linveh.workbench.parameters.parameter_hypothesis(vehicle, name))")
        h = get(h)
    if isinstance(h, type) and issubclass(h, Effect):
        h = h()
    if not isinstance(h, Effect):
        raise ValueError(f"hypothesis: expected an Effect instance or subclass or a catalog name, got {h!r}")
    return h


def _shake_rows(vehicle):
    v = vehicle_of(vehicle)
    rows = [(f"{pp:g}in", v.shake_inputs[0], f, pp, c) for pp in _SHAKE_PP_IN for f in _SHAKE_FREQS_HZ
            for c in v.channels]
    return {k: np.asarray([r[i] for r in rows]) for i, k in
            enumerate(("level", "input", "freq_hz", "input_disp_pp_in", "channel"))}


def _rms_by_psd(model):
    """Whether ``model``'s RMS goes through its PSD path (an ``extra_psd`` or ``channel_response`` hook)."""
    ok = getattr(model, "_rms_fast_path_ok", None)
    return ok is not None and not ok()


def _predictions(model, kinds, rows, rms_by_psd=False):
    """Predictions of ``model`` per data kind: dict kind -> flat float array (``rms_by_psd``: the RMS
    through the model's PSD path, as a model with an ``extra_psd``/``channel_response`` hook computes it)."""
    out = {}
    for kind in kinds:
        if kind in ("psd", "ride"):
            parts = []
            for v in _SPEEDS_MPH:
                psd = model.predict_psd(_SURFACE, v, _F_HZ, run_kind=kind)
                parts += [np.asarray(psd[c], float) for c in sorted(psd)]
            out[kind] = np.concatenate(parts)
        elif kind == "rms":
            fn = model._predict_rms_psd_path if rms_by_psd else model.predict_rms
            out[kind] = np.asarray([x for v in _SPEEDS_MPH for _, x in sorted(fn(_SURFACE, v).items())], float)
        else:
            out[kind] = np.asarray(model.shake_gains(rows), float)
    return out


def _rel_change(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        return math.inf
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def _check_declaration(h, rep):
    bad = []
    if not (isinstance(h.name, str) and h.name):
        bad.append(f"name: expected a non-empty string, got {h.name!r}")
    rv = tuple(h.reveals) if isinstance(h.reveals, (tuple, list)) else ()
    if not rv or set(rv) - set(KINDS):
        bad.append(f"reveals: expected a non-empty subset of {KINDS}, got {h.reveals!r}")
    req = getattr(h, "requires", ())
    if not isinstance(req, (tuple, list)) or set(req) - set(FEATURES):
        bad.append(f"requires: expected a tuple of vehicle features among {tuple(FEATURES)}, got {req!r}")
    rch = getattr(h, "requires_channels", ())
    if not isinstance(rch, (tuple, list)) or not all(isinstance(c, str) and c for c in rch):
        bad.append(f"requires_channels: expected a tuple of channel names, got {rch!r}")
    try:
        names = _declared_vehicles(h)
    except TypeError:
        names = ()
    if names is not None and (not names or not all(isinstance(n, str) and n for n in names)):
        bad.append(f"vehicles: a restriction to vehicle names must be a non-empty tuple of names, "
                   f"got {h.__dict__.get('vehicles', type(h).vehicles)!r}")
    try:
        ps = h.params()
    except Exception as err:          # a user's hook may raise anything: report it as the finding
        rep.failures.append(f"params(): raised {type(err).__name__}: {err}")
        return None
    if not isinstance(ps, ParameterSet) or len(list(ps)) == 0:
        bad.append(f"params(): expected a non-empty ParameterSet, got {type(ps).__name__}")
        ps = None
    else:
        for n in ps:
            p = ps[n]
            if not p.vary:
                bad.append(f"params(): {n} must vary (vary=True)")
            if not (math.isfinite(p.min) and math.isfinite(p.max) and p.min < p.max):
                bad.append(f"params(): {n} needs finite bounds min < max, got [{p.min}, {p.max}]")
            elif not (p.min <= p.value <= p.max):
                bad.append(f"params(): {n} default {p.value:g} outside its bounds [{p.min:g}, {p.max:g}]")
        for n in h.log_params:
            if n not in ps:
                bad.append(f"log_params: {n!r} is not a parameter ({', '.join(ps)})")
            elif not ps[n].min > 0:
                bad.append(f"log_params: {n} is fitted on a log scale but its lower bound is {ps[n].min:g}")
    if bad:
        rep.failures += bad
    else:
        rep.passed_checks.append("declaration")
    return ps


def _check_bounds(h, ps, rep):
    bad = []
    for n in ps:
        p = ps[n]
        for x in (p.min, p.max):
            try:
                h.check_values({n: x})
            except ValueError as err:
                bad.append(f"check_values: rejected the bound {n} = {x:g}: {err}")
        span = p.max - p.min
        for x in (p.min - 0.01 * span - 1e-12, p.max + 0.01 * span + 1e-12, "abc", math.nan):
            try:
                h.check_values({n: x})
            except ValueError:
                continue
            shown = x if isinstance(x, str) else f"{x:g}"
            bad.append(f"check_values: accepted {n} = {shown} (bounds [{p.min:g}, {p.max:g}])")
    try:
        h.check_values({"no_such_parameter_": 1.0})
        bad.append("check_values: accepted an unknown parameter name")
    except ValueError:
        pass
    if bad:
        rep.failures += bad
    else:
        rep.passed_checks.append("bounds respected")


def _value_sets(ps):
    """(label, values) at the defaults and at each parameter's bounds, the others at their defaults."""
    d = ps.values()
    out = [("defaults", dict(d))]
    for n in ps:
        for x, side in ((ps[n].min, "min"), (ps[n].max, "max")):
            out.append((f"{n} = {x:g} ({side})", dict(d, **{n: float(x)})))
    return out


def check_hypothesis(h, vehicles=None, raise_on_fail=True) -> ConformanceReport:
    """Check that a hypothesis keeps the workbench's contract (see the module docstring).

    Parameters
    ----------
    h : Effect, Effect subclass or str
        The hypothesis: an instance (e.g. a ``parameter:<name>`` hypothesis from
        :func:`linveh.workbench.parameters.parameter_hypothesis`), a subclass (a user's
        own effect) or a catalog name.
    vehicles : iterable, optional
        Vehicles to check on: names, description paths or :class:`~linveh.vehicles.Vehicle`
        objects (default: the seed's vehicles the hypothesis applies to; a parameter
        hypothesis's own vehicle).
    raise_on_fail : bool
        Raise :class:`ConformanceError` listing every failure (default); False returns
        the report.

    Returns
    -------
    ConformanceReport
    """
    h = _instance(h)
    rep = ConformanceReport(name=str(getattr(h, "name", type(h).__name__)))
    ps = _check_declaration(h, rep)
    if ps is not None:
        _check_bounds(h, ps, rep)
        for vehicle in _vehicles_to_check(h, vehicles, rep):
            _check_vehicle(h, ps, vehicle, rep)
    if raise_on_fail and rep.failures:
        raise ConformanceError(str(rep))
    return rep


def _vehicles_to_check(h, vehicles, rep):
    """The vehicles of the checks (resolved), recording a failure for one the hypothesis does not apply to."""
    if vehicles is None:
        own = getattr(h, "vehicle", None)
        if own is not None and not isinstance(own, str):
            return [own]
        out = []
        for n in SEED_VEHICLES:
            try:
                if h.applies_to(n):
                    out.append(n)
            except Exception as err:          # a user's hook may raise anything: report it
                rep.failures.append(f"applies_to({n!r}): raised {type(err).__name__}: {err}")
        return out
    out = []
    for v in (vehicles if isinstance(vehicles, (list, tuple)) else [vehicles]):
        name = v if isinstance(v, str) else getattr(v, "name", repr(v))
        if not h.applies_to(v):
            rep.failures.append(f"vehicles: {name!r} was asked for but {rep.name} does not apply to it "
                                f"(requires {tuple(getattr(h, 'requires', ()))}, channels "
                                f"{tuple(getattr(h, 'requires_channels', ()))})")
        else:
            out.append(v)
    return out


def _check_vehicle(h, ps, vehicle, rep):
    vname = vehicle_of(vehicle).name
    base = VehicleModel(vehicle)
    rows = _shake_rows(vehicle)
    ref_fast = _predictions(base, KINDS, rows)
    refs = {}

    def reference(model):
        # like with like: a model whose RMS takes the PSD path (200 points per decade) is compared with
        # the base model's RMS by the same path (the two paths agree within 0.1 %, not within IDENTITY_RTOL)
        if not _rms_by_psd(model):
            return ref_fast
        if "psd" not in refs:
            refs["psd"] = dict(ref_fast, rms=_predictions(base, ("rms",), rows, rms_by_psd=True)["rms"])
        return refs["psd"]

    reveals = set(h.reveals)
    # identity at the neutral values
    try:
        neutral = h.neutral()
    except Exception as err:
        rep.failures.append(f"{vname}: neutral(): raised {type(err).__name__}: {err}")
        neutral = None
    if neutral is None:
        rep.notes.append(f"{vname}: neutral() is None (identity only as a limit): identity not checked")
    else:
        try:
            model = VehicleModel(vehicle, effects=[(h, neutral)])
            pred = _predictions(model, KINDS, rows)
            ref = reference(model)
        except Exception as err:
            rep.failures.append(f"{vname}: prediction at the neutral values {neutral} raised "
                                f"{type(err).__name__}: {err}")
        else:
            worst = {k: _rel_change(pred[k], ref[k]) for k in KINDS}
            off = {k: w for k, w in worst.items() if not w <= IDENTITY_RTOL}
            if off:
                rep.failures.append(f"{vname}: not the identity at the neutral values {neutral}: relative change "
                                    + ", ".join(f"{k} {w:.3g}" for k, w in off.items())
                                    + f" (allowed {IDENTITY_RTOL:g})")
            else:
                rep.passed_checks.append(f"{vname}: identity at the neutral values")
    # finite predictions and declared kinds
    changed = {k: 0.0 for k in KINDS}
    finite_ok, undeclared = True, []
    for label, vals in _value_sets(ps):
        try:
            model = VehicleModel(vehicle, effects=[(h, vals)])
            pred = _predictions(model, KINDS, rows)
            ref = reference(model)
        except Exception as err:
            rep.failures.append(f"{vname}: prediction at {label} raised {type(err).__name__}: {err}")
            finite_ok = False
            continue
        for k in KINDS:
            y = pred[k]
            if y.shape != ref[k].shape or not (np.all(np.isfinite(y)) and np.all(y >= 0)):
                rep.failures.append(f"{vname}: {k} prediction at {label} is not finite and >= 0 "
                                    f"(shape {y.shape}, {int(np.sum(~np.isfinite(y)))} non-finite)")
                finite_ok = False
                continue
            rc = _rel_change(y, ref[k])
            changed[k] = max(changed[k], rc)
            if k not in reveals and rc > IDENTITY_RTOL:
                undeclared.append(f"{k} by {rc:.3g} at {label}")
    if finite_ok:
        rep.passed_checks.append(f"{vname}: finite predictions at the defaults and the bounds")
    blind = [k for k in KINDS if k in reveals and changed[k] < SENSITIVITY_RTOL]
    if undeclared:
        rep.failures.append(f"{vname}: changes data it does not declare in reveals {tuple(h.reveals)}: "
                            + "; ".join(undeclared))
    if blind:
        rep.failures.append(f"{vname}: declares {blind} in reveals but no value in its bounds changes them "
                            f"(largest relative change " + ", ".join(f"{k} {changed[k]:.3g}" for k in blind) + ")")
    if not undeclared and not blind:
        rep.passed_checks.append(f"{vname}: declared data kinds honoured")
