"""The composed vehicle model of the workbench: the seed's model plus effects, and its prediction engine.

:class:`VehicleModel` composes a seed vehicle with effects::

    m = VehicleModel("trailer").with_effect("suspension_friction", friction_lb=30.0)
    m.predict_rms(surface, 3.0)          # dict channel -> RMS (g, rad/s²)

Prediction path (fast, frequency domain). For one surface and speed:

1. the structure of :func:`linveh.models.structure`, changed by each effect's
   ``modify_structure``;
2. a yielding surface (``surface.soil``, or an effect's ``soil`` hook) is
   linearized as a soil spring ``k`` (the seed's consolidation rate P, Table 2),
   the radiation damping ``c`` (C_s) and an effective soil mass ``m_e`` in series
   with each tire: one extra vertical coordinate per tire (the seed's soil model,
   Section 4 and Appendix B, linearized about loading);
3. amplitude-dependent effects (friction, bump stops) are replaced by their
   equivalent linear elements at the predicted response level, iterated to a
   fixed point (random input: Gaussian (statistical) linearization from the
   predicted RMS suspension deflection and rate; sine rows of a shake test: the
   describing function at each row's amplitude);
4. output PSDs by :func:`linveh.frequency.predict_psd` with the effects'
   ``input_filter`` (product of the ``input_gain`` hooks) and ``coherence``;
5. additional input paths (``extra_psd``, e.g. hitch motion) and the processing
   (``process_psd`` hooks, then the ``processing`` argument).

RMS values (:meth:`VehicleModel.predict_rms`) take steps 1–3, then
:func:`linveh.frequency.predict_rms` on the linearized structure (no PSD
processing; models with an ``extra_psd`` hook integrate the PSDs of step 5).

References: seed = NASA CR-1399 (1969). Equivalent linearization: Caughey, T. K.
(1963) "Equivalent linearization techniques", J. Acoust. Soc. Am. 35, 1706;
Roberts & Spanos (1990) *Random Vibration and Statistical Linearization*.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import replace as _dc_replace

import numpy as np

from linveh import models
from linveh._validate import positive
from linveh.frequency import predict_psd, predict_rms
from linveh.io.manifest import SOIL_KEYS, set_vehicle
from linveh.params import ParameterSet
from linveh.data.seed_values import TABLE_2
from linveh.nonlinear.soil import SoilParams
from linveh.shake.sequence import tire_name
from linveh.terrain.input_spectrum import cached_profile_spectrum
from linveh.units import G_IN_S2
from linveh.workbench.hypothesis import (CHANNELS, INTERNAL_PREFIX, SEED_BAND_HZ, Effect, catalog, get,  # noqa: F401
                                         register, vehicle_of)                  # (CHANNELS: compatibility)
from linveh.workbench.model_json import load_model, save_model
from linveh.workbench.parameters import is_parameter, parameter_hypothesis
from linveh.workbench.processing import constant_q_smooth

__all__ = ["VehicleModel", "SEED_BAND_HZ", "with_series_soil", "seed_soil", "INTERNAL_PREFIX",
           "fresh_warm_starts", "Effect", "catalog", "get", "register"]

#: Frequency grid of the response-level (RMS) integrals of the equivalent linearization, Hz.
_LEVEL_GRID_HZ = np.geomspace(0.05, 80.0, 200)
_SUSP_OUT = "_susp_acc_"
#: Warm starts of the equivalent-linear fixed points (the last solution per case); results do not
#: depend on it beyond the fixed point's tolerance (:func:`fresh_warm_starts` scopes it).
_WARM: dict = {}
#: Entries of the process-wide warm-start store before it is emptied (None: no limit, inside
#: :func:`fresh_warm_starts`, whose store lives only as long as its block).
_WARM_LIMIT = 512


@contextmanager
def fresh_warm_starts():
    """Within the block (or the decorated call), equivalent-linear fixed points warm-start only from
    solutions found inside it: an empty store on entry, the previous one restored on exit.

    :func:`linveh.workbench.diagnosis.diagnose` runs in one, so a diagnosis does not depend on what
    was computed before it in the process (a report's parallel work items, a test session's order),
    and the warm starts of its hypotheses (one key per composition of effects and road condition)
    can be computed in worker processes and merged (:func:`warm_entries_since`, :func:`merge_warm`).
    """
    global _WARM, _WARM_LIMIT
    saved, saved_limit = _WARM, _WARM_LIMIT
    _WARM, _WARM_LIMIT = {}, None
    try:
        yield
    finally:
        _WARM, _WARM_LIMIT = saved, saved_limit


def warm_snapshot() -> dict:
    """A shallow copy of the current warm-start store (for :func:`warm_entries_since`)."""
    return dict(_WARM)


def warm_entries_since(snapshot) -> dict:
    """Warm-start entries added or replaced since ``snapshot`` (:func:`warm_snapshot`)."""
    return {k: v for k, v in _WARM.items() if snapshot.get(k) is not v}


def merge_warm(entries):
    """Put warm-start entries computed elsewhere (a worker process) into the current store."""
    _WARM.update(entries)


# ----------------------------------------------------------------------------- soil
def seed_soil(vehicle) -> dict:
    """The seed's linearized soil for ``vehicle`` (Table 2 / Table B-3).

    From :meth:`linveh.nonlinear.soil.SoilParams.from_seed` (Eq. B-3/B-4 with
    Table B-3's constants; P from Table B-2 and the Appendix B scaling), else
    Table 2 as printed.

    Returns
    -------
    dict
        ``k_lb_in`` = consolidation rate P (lb/in), ``c_lb_s_in`` = radiation damping
        C_s (lb·s/in), ``m_e_lb_s2_in`` = effective soil mass (lb·s²/in).
    """
    if vehicle_of(vehicle).soil_tire is not None or not (isinstance(vehicle, str) and vehicle in TABLE_2):
        sp = SoilParams.from_seed(vehicle)          # any vehicle with soil tire data (named error otherwise)
        return {"k_lb_in": float(sp.P), "c_lb_s_in": float(sp.c_s), "m_e_lb_s2_in": float(sp.m_e)}
    t = TABLE_2[vehicle]                            # a seed vehicle without tire data: Table 2 as printed
    return {"k_lb_in": float(t["consolidation_lb_in"]), "c_lb_s_in": float(t["damping_lb_s_in"]),
            "m_e_lb_s2_in": float(t["effective_mass_lb_s2_in"])}


def _surface_soil(soil, vehicle):
    """Normalize a surface's ``soil`` (None | "seed" | dict) to the linear soil dict or None."""
    if soil is None or soil is False:
        return None
    if isinstance(soil, str):
        if soil != "seed":
            raise ValueError(f"surface soil: expected 'seed' or an object of soil parameters, got {soil!r}")
        return seed_soil(vehicle)
    if isinstance(soil, dict):
        base = seed_soil(vehicle) if vehicle_of(vehicle).soil_tire is not None else {}
        known = [n for names in SOIL_KEYS.values() for n in names]
        unknown = sorted(str(k) for k in soil if k not in known)
        if unknown:
            raise ValueError(f"surface soil: unknown keys {unknown}; known: {known}")
        out = {}
        for key, names in SOIL_KEYS.items():
            for n in names:
                if n in soil:
                    out[key] = float(soil[n])
                    break
            else:
                if key not in base:
                    raise ValueError(f"surface soil: missing {key!r} (any of {names})")
                out[key] = base[key]
        return out
    raise ValueError(f"surface soil: expected None, 'seed' or a dict, got {type(soil).__name__}")


def with_series_soil(struct, k_lb_in, c_lb_s_in, m_e_lb_s2_in):
    """A structure with a linear soil element in series with every tire.

    Each tire gets a soil coordinate ``z_s_<tire>`` (in) carrying the effective
    soil mass ``m_e``; the tire spring/damper now joins the wheel to it (an
    internal element named ``tire_<tire>`` in ``susp``), and the soil spring ``k``
    and damper ``c`` join it to the undisturbed ground, the new road input. A
    rigid surface is the limit k → ∞.

    Parameters
    ----------
    struct : VehicleStructure
    k_lb_in : float
        Soil spring rate (lb/in), > 0 (the seed's consolidation rate P).
    c_lb_s_in : float
        Soil damping (lb·s/in), ≥ 0 (the seed's radiation damping C_s).
    m_e_lb_s2_in : float
        Effective soil mass per tire (lb·s²/in), > 0.

    Returns
    -------
    VehicleStructure
    """
    for name, v, lo in (("k_lb_in", k_lb_in, 0.0), ("m_e_lb_s2_in", m_e_lb_s2_in, 0.0)):
        if not (np.isfinite(v) and v > lo):
            raise ValueError(f"soil {name}: expected a finite value > 0, got {v!r}")
    if not (np.isfinite(c_lb_s_in) and c_lb_s_in >= 0):
        raise ValueError(f"soil c_lb_s_in: expected a finite value >= 0, got {c_lb_s_in!r}")
    n, nt = struct.n, len(struct.tires)
    N = n + nt
    M = np.zeros((N, N))
    M[:n, :n] = struct.M
    M[n:, n:] = np.eye(nt) * m_e_lb_s2_in
    E = np.zeros((nt, N))
    E[:, n:] = np.eye(nt)
    Tpad = np.hstack([struct.T, np.zeros((struct.T.shape[0], nt))])
    S_old = np.hstack([struct.S, np.zeros((struct.S.shape[0], nt))])
    S_tire = E - Tpad                                    # tire compression: soil side minus wheel
    outputs = {k: (np.concatenate([np.asarray(row, float), np.zeros(nt)]), u, s)
               for k, (row, u, s) in struct.outputs.items()}
    tl = np.asarray(struct.static_tire_load_lb, float)
    kw = dict(dofs=tuple(struct.dofs) + tuple(f"z_s_{t}" for t in struct.tires),
              dof_units=tuple(struct.dof_units) + ("in",) * nt, M=M,
              susp=tuple(struct.susp) + tuple(INTERNAL_PREFIX + t for t in struct.tires),
              S=np.vstack([S_old, S_tire]),
              k_susp=np.concatenate([struct.k_susp, struct.k_tire]),
              c_susp=np.concatenate([struct.c_susp, struct.c_tire]),
              T=E, k_tire=np.full(nt, float(k_lb_in)), c_tire=np.full(nt, float(c_lb_s_in)),
              static_tire_load_lb=tl + m_e_lb_s2_in * G_IN_S2,
              static_susp_load_lb=np.concatenate([struct.static_susp_load_lb, tl]),
              outputs=outputs)
    if getattr(struct, "Fg", None) is not None:
        kw["Fg"] = np.concatenate([struct.Fg, np.full(nt, -m_e_lb_s2_in * G_IN_S2)])
    if getattr(struct, "static_q", None) is not None:
        kw["static_q"] = np.concatenate([struct.static_q, np.zeros(nt)])
    return _dc_replace(struct, **kw)


def _with_susp_increments(struct, dk, dc):
    if dk is None and dc is None:
        return struct
    ks = np.asarray(struct.k_susp, float) + (0.0 if dk is None else np.asarray(dk, float))
    cs = np.asarray(struct.c_susp, float) + (0.0 if dc is None else np.asarray(dc, float))
    return _dc_replace(struct, k_susp=ks, c_susp=cs)


def _with_susp_outputs(struct):
    """Add internal outputs: the acceleration of each suspension element's compression (in/s²)."""
    outs = dict(struct.outputs)
    S = np.atleast_2d(np.asarray(struct.S, float))
    for i, name in enumerate(struct.susp):
        outs[f"{_SUSP_OUT}{name}"] = (S[i].copy(), "in/s^2", 1.0)
    return _dc_replace(struct, outputs=outs)


# ----------------------------------------------------------------------------- helpers
def _attr(obj, name, default=None):
    if isinstance(obj, dict):
        return obj.get(name, default)
    return getattr(obj, name, default)


def _surface_C(surface):
    """Roughness coefficient of a surface (ft): ``C_ft`` or, for a profile surface, its fitted C
    (the mean over its traces of Equation 2's C; the label of its measured spectrum, see
    :func:`_surface_spectrum`)."""
    C = _attr(surface, "C_ft")
    if C is None:
        C = _attr(surface, "roughness_C_ft")
    if C is not None:
        C = float(C)
        if not (math.isfinite(C) and C > 0):
            raise ValueError(f"surface {_attr(surface, 'name', '?')!r}: C_ft must be > 0, got {C!r}")
        return C
    prof = _attr(surface, "profile")
    if prof is None:
        raise ValueError(f"surface {_attr(surface, 'name', '?')!r}: needs roughness_C_ft or a profile")
    return cached_profile_spectrum(prof).C_ft


def _surface_spectrum(surface):
    """(input filter F(Ω), coherency) of a profile surface's measured spectrum, or (None, None).

    A surface with a roughness C has none (the seed's C·Ω⁻²); a surface with a profile
    (or a left/right pair) is driven by the spectrum of its linearly interpolated traces
    (:class:`linveh.terrain.input_spectrum.ProfileSpectrum`) on the C of
    :func:`_surface_C`, with the pair's measured coherency (one trace: γ = 1).
    """
    if surface is None or _attr(surface, "C_ft") is not None or _attr(surface, "roughness_C_ft") is not None:
        return None, None
    prof = _attr(surface, "profile")
    if prof is None:
        return None, None
    sp = cached_profile_spectrum(prof)
    return sp.input_filter(), (1.0 if sp.n_tracks == 1 else sp.coherency)


def _rows_table(rows):
    """Normalize shake rows to dict of arrays: level, input, freq_hz, input_disp_pp_in, channel."""
    cols = ("level", "input", "freq_hz", "input_disp_pp_in", "channel")
    if hasattr(rows, "gain") and hasattr(rows, "freq_hz") and not isinstance(rows, dict):
        d = {c: np.asarray(getattr(rows, c)) for c in cols}
    elif isinstance(rows, dict):
        missing = [c for c in cols if c not in rows]
        if missing:
            raise ValueError(f"rows: missing columns {missing}; expected {list(cols)}")
        d = {c: np.asarray(rows[c]) for c in cols}
    elif isinstance(rows, np.ndarray) and rows.dtype.names:
        d = {c: rows[c] for c in cols}
    else:
        rows = list(rows)
        if rows and isinstance(rows[0], dict):
            d = {c: np.asarray([r[c] for r in rows]) for c in cols}
        else:
            if any(len(r) < 5 for r in rows):
                raise ValueError("rows: each row needs (level, input, freq_hz, input_disp_pp_in, channel)")
            d = {c: np.asarray([r[i] for r in rows]) for i, c in enumerate(cols)}
    d["freq_hz"] = np.asarray(d["freq_hz"], float)
    d["input_disp_pp_in"] = np.asarray(d["input_disp_pp_in"], float)
    for c in ("freq_hz", "input_disp_pp_in"):
        bad = ~(np.isfinite(d[c]) & (d[c] > 0))
        if np.any(bad):
            raise ValueError(f"rows: column {c} must be finite and > 0 (row {int(np.flatnonzero(bad)[0])})")
    return d


def _band_grid(band_hz, n_per_decade=200):
    lo, hi = band_hz
    if not (0 < lo < hi):
        raise ValueError(f"band_hz: expected 0 < low < high (Hz), got {band_hz!r}")
    n = max(int(np.ceil(np.log10(hi / lo) * n_per_decade)), 16) + 1
    return np.geomspace(lo, hi, n)


# ----------------------------------------------------------------------------- VehicleModel
class VehicleModel:
    """A seed vehicle with a composition of effects (immutable; changes return new models).

    Parameters
    ----------
    vehicle : str, Path, VehicleDescription or Vehicle
        Any vehicle :func:`linveh.vehicles.get_vehicle` takes (``"trailer"``, ``"truck"``, a shipped
        name, a description file); kept as its name when shipped (:func:`linveh.io.manifest.set_vehicle`).
    params : ParameterSet or dict, optional
        Vehicle parameters (a dict gives changes to :func:`linveh.models.default_params`).
    effects : iterable
        Effects, each an :class:`Effect` (instance or class), an effect name, or a pair
        ``(effect, {param: value})``.

    Examples
    --------
    >>> m = VehicleModel("trailer").with_effect("tire_envelopment", length_in=8.0)
    >>> m.parameters["tire_envelopment.length_in"].value
    8.0
    """

    def __init__(self, vehicle, params=None, effects=()):
        self.vehicle = set_vehicle(vehicle)
        self.spec = vehicle_of(self.vehicle)
        if isinstance(params, dict):
            params = models.default_params(vehicle).replace(**params)
        self.vehicle_params = params
        effs = []
        for e in effects:
            values = {}
            if isinstance(e, tuple):
                if len(e) != 2:
                    raise ValueError(f"effects: expected (effect, values) pairs, got {e!r}")
                e, values = e
            effs.append(self._resolve(e, values))
        names = [e.name for e, _ in effs]
        if len(set(names)) != len(names):
            raise ValueError(f"effects: each effect may appear once, got {names}")
        self._effects = tuple(effs)
        self._struct = None

    def _resolve(self, e, values):
        if isinstance(e, str) and is_parameter(e):
            e = parameter_hypothesis(self.vehicle, e, self.vehicle_params)
        elif isinstance(e, str):
            e = get(e)()
        elif isinstance(e, type) and issubclass(e, Effect):
            e = e()
        if not isinstance(e, Effect):
            raise ValueError(f"effect: expected an Effect, an Effect subclass or a name, got {e!r}")
        if not e.applies_to(self.vehicle):
            raise ValueError(f"effect {e.name!r} does not apply to the {self.spec.name} (it requires "
                             f"{tuple(e.requires) + tuple(e.requires_channels) or e.vehicles})")
        return e, e.check_values(values)

    # composition --------------------------------------------------------------
    @property
    def effects(self):
        """Tuple of ``(Effect, values dict)`` in composition order."""
        return tuple((e, dict(v)) for e, v in self._effects)

    @property
    def effect_names(self):
        return tuple(e.name for e, _ in self._effects)

    def with_effect(self, effect_or_name, **param_values) -> "VehicleModel":
        """A new model with one more effect (or the same effect with new values)."""
        e, v = self._resolve(effect_or_name, param_values)
        effs = [(x, vals) for x, vals in self._effects if x.name != e.name]
        existing = {x.name: vals for x, vals in self._effects}
        if e.name in existing and not param_values:
            v = existing[e.name]
        effs.append((e, v))
        return VehicleModel(self.vehicle, self.vehicle_params, effs)

    def without(self, name) -> "VehicleModel":
        """A new model without the effect ``name``."""
        return VehicleModel(self.vehicle, self.vehicle_params,
                            [(e, v) for e, v in self._effects if e.name != name])

    def with_values(self, values) -> "VehicleModel":
        """A new model with effect parameter values given as ``{"<effect>.<param>": value}``."""
        per = {e.name: dict(v) for e, v in self._effects}
        for key, val in dict(values).items():
            eff, _, par = str(key).partition(".")
            if eff not in per or not par:
                raise ValueError(f"values: {key!r} does not name '<effect>.<param>' of {list(per)}")
            per[eff][par] = val
        return VehicleModel(self.vehicle, self.vehicle_params, [(e, per[e.name]) for e, _ in self._effects])

    @property
    def parameters(self) -> ParameterSet:
        """All effect parameters, named ``"<effect>.<param>"``, with the model's values."""
        out = []
        for e, vals in self._effects:
            for name, p in e.params().items():
                out.append(_dc_replace(p, name=f"{e.name}.{name}", value=vals[name]))
        return ParameterSet(out, name=f"{self.spec.name}+{'+'.join(self.effect_names) or 'base'}")

    def __repr__(self):
        parts = [f"{e.name}({', '.join(f'{k}={v:g}' for k, v in vals.items())})" for e, vals in self._effects]
        veh = self.vehicle if isinstance(self.vehicle, str) else self.spec.name
        return f"VehicleModel({veh!r}{', ' if parts else ''}{', '.join(parts)})"

    # save / load (linveh.workbench.model_json) ------------------------------------
    def to_json(self, path, overwrite=False):
        """Write the model (vehicle, parameters, effects with their values) as versioned JSON."""
        return save_model(self, path, overwrite=overwrite)

    @classmethod
    def from_json(cls, path) -> "VehicleModel":
        """Read a model written by :meth:`to_json` (``ModelFileError`` naming file and location)."""
        return load_model(path, cls=cls)

    # structure ------------------------------------------------------------------
    def base_params(self) -> ParameterSet:
        """The vehicle parameters after the effects' ``modify_params`` hooks (parameter hypotheses)."""
        ps = self.vehicle_params if self.vehicle_params is not None else models.default_params(self.vehicle)
        for e, v in self._effects:
            ps = e.modify_params(ps, v)
        return ps

    def base_structure(self):
        """The vehicle's structure (:func:`linveh.models.structure`) with the parameter changes, before
        the other effects' ``modify_structure``."""
        if all(type(e).modify_params is Effect.modify_params for e, _ in self._effects):
            return models.structure(self.vehicle, self.vehicle_params)
        return models.structure(self.vehicle, self.base_params())

    def structure(self):
        """Structure after the effects' linear ``modify_structure`` changes (cached)."""
        if self._struct is None:
            s = self.base_structure()
            for e, v in self._effects:
                s = e.modify_structure(s, v)
            self._struct = s
        return self._struct

    def nonlinear_options(self) -> dict:
        """Merged ``nonlinear_options`` of the effects (kwargs for core.run / shake_test)."""
        s = self.structure()
        out = {}
        for e, v in self._effects:
            out.update(e.nonlinear_options(s, v))
        return out

    def _linear_parts(self, surface):
        """(structure with soil, input_filter, coherence) for a surface."""
        s = self.structure()
        soil = _surface_soil(_attr(surface, "soil"), self.vehicle) if surface is not None else None
        for e, v in self._effects:
            soil = e.soil(soil, v, self.vehicle)
        if soil is not None:
            s = with_series_soil(s, soil["k_lb_in"], soil["c_lb_s_in"], soil["m_e_lb_s2_in"])
        gains = [(e, v) for e, v in self._effects if type(e).input_gain is not Effect.input_gain]
        surf_filter, surf_coh = _surface_spectrum(surface)
        if gains or surf_filter is not None:
            def input_filter(omega, _g=gains, _s=s, _sf=surf_filter):
                F = np.ones(np.shape(omega), dtype=complex)
                if _sf is not None:
                    F = F * _sf(omega)
                for e, v in _g:
                    g = e.input_gain(_s, v, omega)
                    if g is not None:
                        F = F * g
                return F
        else:
            input_filter = None
        coh = 0.0 if surf_coh is None else surf_coh
        for e, v in self._effects:
            c = e.coherence(s, v)
            if c is not None:
                coh = c
        return s, input_filter, coh

    def _nonlinear_effects(self):
        return [(e, v) for e, v in self._effects if type(e).equivalent_linear is not Effect.equivalent_linear]

    def _equivalent_random(self, s, C_ft, speed_mph, input_filter, coh, tol=1e-6, max_iter=60):
        """Fixed point of the random-input equivalent linearization; returns the linearized structure.

        Unknowns: the logarithms ℓ of the RMS suspension deflections and rates (2·ns);
        ℓ = G(ℓ), G = response level of the structure linearized at ℓ. Solved by a
        per-component secant-accelerated iteration (slope clipped to [−10, 0.9]),
        warm-started from the last solution of the same case.
        """
        nl = self._nonlinear_effects()
        if not nl:
            return s, {}
        f = _LEVEL_GRID_HZ
        w2 = (2 * np.pi * f) ** 2
        base = _dc_replace(_with_susp_outputs(s), outputs={k: v for k, v in _with_susp_outputs(s).outputs.items()
                                                          if k.startswith(_SUSP_OUT)})
        ns = len(s.susp)

        def increments(ell):
            level = {"kind": "random", "susp_rms_in": np.exp(ell[:ns]), "susp_rate_rms_in_s": np.exp(ell[ns:])}
            dk = np.zeros(ns)
            dc = np.zeros(ns)
            for e, v in nl:
                res = e.equivalent_linear(s, v, level)
                if res is not None:
                    dk = dk + np.broadcast_to(np.asarray(res[0], float), (ns,))
                    dc = dc + np.broadcast_to(np.asarray(res[1], float), (ns,))
            return dk, dc

        def G(dk, dc):
            cur = _with_susp_increments(base, dk, dc)
            r = predict_psd(C_ft, speed_mph, structure=cur, f_hz=f, coherence=coh, input_filter=input_filter)
            acc = np.stack([r.psd[f"{_SUSP_OUT}{n}"] for n in s.susp], axis=-1)       # (nf, ns) (in/s²)²/Hz
            v = np.sqrt(np.trapezoid(acc / w2[:, None], f, axis=0))
            x = np.sqrt(np.trapezoid(acc / (w2 ** 2)[:, None], f, axis=0))
            return np.log(np.maximum(np.concatenate([x, v]), 1e-12))

        wkey = (self.vehicle, self.effect_names, float(C_ft), float(speed_mph), tuple(s.susp), s.n)
        ell = _WARM.get(wkey)
        if ell is None:
            ell = G(np.zeros(ns), np.zeros(ns))
        info = {"iterations": 0, "converged": False}
        prev = None
        for it in range(max_iter):
            dk, dc = increments(ell)
            g = G(dk, dc)
            resid = g - ell
            info["iterations"] = it + 1
            if np.max(np.abs(resid)) < tol:
                info["converged"] = True
                ell = g
                break
            step = 0.5 * resid
            if prev is not None:
                d_ell = ell - prev[0]
                d_g = g - prev[1]
                ok = np.abs(d_ell) > 1e-12
                slope = np.where(ok, d_g / np.where(ok, d_ell, 1.0), 0.0)
                slope = np.clip(slope, -10.0, 0.9)
                step = np.where(ok, resid / (1.0 - slope), step)
            prev = (ell, g)
            ell = ell + step
        dk, dc = increments(ell)
        if _WARM_LIMIT is not None and len(_WARM) > _WARM_LIMIT:
            _WARM.clear()
        _WARM[wkey] = ell.copy()
        info.update(dk_lb_in=dk.tolist(), dc_lb_s_in=dc.tolist(), susp_rms_in=np.exp(ell[:ns]).tolist(),
                    susp_rate_rms_in_s=np.exp(ell[ns:]).tolist())
        return _with_susp_increments(s, dk, dc), info

    # predictions -------------------------------------------------------------
    def predict_psd(self, surface, speed_mph, f_hz, processing=None, return_info=False, with_processing=True,
                    run_kind=None):
        """Output PSDs on a surface at a speed, with all effects.

        Parameters
        ----------
        surface : Surface
            ``linveh.io`` surface (attributes ``C_ft`` (ft) or ``profile``, ``soil``), or
            a dict with those keys.
        speed_mph : float
            Speed (mph), > 0.
        f_hz : array_like
            Frequencies (Hz), > 0, strictly increasing.
        processing : None, callable or dict, optional
            Further processing of every PSD: a callable ``(f_hz, psd) -> psd``, or
            ``{"constant_q": Q}`` for the seed's constant-Q analyser (Appendix C).
        return_info : bool
            Also return a dict of intermediate results (equivalent linear elements).
        with_processing : bool
            Apply the processing effects and ``processing`` (default); False gives the
            PSD of the motion itself.
        run_kind : {"ride", "psd"}, optional
            Kind of run predicted, when known: processing effects apply only to the
            kinds in their ``reveals`` (constant-Q processing: psd files, not ride
            records that linveh's Welch estimate turns into PSDs). None: all apply.

        Returns
        -------
        dict
            Channel (bounce, pitch, wheel | bounce, pitch, roll) -> one-sided PSD
            (g²/Hz, (rad/s²)²/Hz) on ``f_hz``.
        """
        speed = positive(speed_mph, "speed_mph", "mph")
        f = np.asarray(f_hz, dtype=float).ravel()
        C = _surface_C(surface)
        s, filt, coh = self._linear_parts(surface)
        s, info = self._equivalent_random(s, C, speed, filt, coh)
        procs = [(e, v) for e, v in self._effects if type(e).process_psd is not Effect.process_psd
                 and (run_kind is None or run_kind in e.reveals)]
        steps = []
        if with_processing:
            steps = [(lambda fg_, p_, fo_, _e=e, _v=v: _call_process(_e, fg_, p_, _v, fo_)) for e, v in procs]
            if processing is not None:
                steps.append(lambda fg_, p_, fo_: _processing_step(fg_, p_, processing, fo_))
        if steps:
            # processing kernels (constant-Q) need the PSD beyond the requested grid: a log grid
            # of 250 points per decade reaching a factor 4 beyond it; the last step samples at f
            lo, hi = max(f.min() / 4.0, 0.005), f.max() * 4.0
            fg = np.geomspace(lo, hi, int(np.ceil(np.log10(hi / lo) * 250)) + 1)
        else:
            fg = f
        r = predict_psd(C, speed, structure=s, f_hz=fg, coherence=coh, input_filter=filt)
        psd = {ch: np.array(r.psd[ch]) for ch in self.spec.channels if ch in r.psd}
        for e, v in self._effects:
            psd = e.extra_psd(self, v, surface, speed, fg, psd)
        psd = self._channel_chain(psd, fg)
        for i, step in enumerate(steps):
            last = i == len(steps) - 1
            psd = {ch: step(fg, p, f if last else None) for ch, p in psd.items()}
        if return_info:
            return psd, info
        return psd

    def predict_rms(self, surface, speed_mph, band_hz=SEED_BAND_HZ, processing=None):
        """RMS accelerations in a band, with all effects.

        Parameters
        ----------
        surface : Surface
            As :meth:`predict_psd`.
        speed_mph : float
            Speed (mph), > 0.
        band_hz : (float, float)
            Integration band (Hz), default the seed's 0.318–31.8 Hz (2–200 rad/s).
        processing : None, callable or dict, optional
            Accepted for the workbench contract and ignored: RMS values are properties
            of the motion (the seed read them from APDs of the records), so processing
            effects (the analyser's smoothing) and ``processing`` do not apply.

        Returns
        -------
        dict
            Channel (bounce, pitch, wheel | bounce, pitch, roll) -> RMS (g, rad/s²).

        Notes
        -----
        Path. The structure with soil, the input filter and the coherence
        (:meth:`_linear_parts`) and, for amplitude-dependent effects, the structure
        linearized at its equivalent-linear fixed point (:meth:`_equivalent_random`,
        unchanged) are passed to :func:`linveh.frequency.predict_rms`, the cached
        fast path (lag-kernel mean squares on :func:`linveh.frequency.default_grid`:
        400 log points per decade plus a lag-resolving linear grid). Processing
        hooks (``process_psd``) act on PSDs only and do not enter an RMS, so they do
        not stop the fast path. Effects that add further input paths as PSDs
        (an ``extra_psd`` hook, e.g. hitch coupling) cannot be expressed there:
        such models keep the PSD path of :meth:`_predict_rms_psd_path` (log grid of
        200 points per decade, trapezoid). The two paths agree within 0.1 % on the
        seed's Table C-1 conditions for every catalog effect at default and other
        values (measured ≤ 0.044 %, tested); both are within 0.04 % of a converged
        integral there. Below about 1 mph the 200-per-decade log grid under-resolves
        the truck's wheelbase-lag ripple (period V/wheelbase in Hz; 1.4 % error at
        0.5 mph), which the fast path's grid resolves (≤ 0.02 %, tested).
        """
        if not self._rms_fast_path_ok():
            return self._predict_rms_psd_path(surface, speed_mph, band_hz)
        speed = positive(speed_mph, "speed_mph", "mph")
        _band_grid(band_hz)                                   # validate, naming the argument
        C = _surface_C(surface)
        s, filt, coh = self._linear_parts(surface)
        s, _ = self._equivalent_random(s, C, speed, filt, coh)
        r = predict_rms(C, speed, coherence=coh, band_hz=band_hz, structure=s, input_filter=filt)
        return {ch: float(r[ch]) for ch in self.spec.channels if ch in r}

    def _rms_fast_path_ok(self) -> bool:
        """Whether :meth:`predict_rms` can use :func:`linveh.frequency.predict_rms` (no ``extra_psd`` or
        ``channel_response`` hook)."""
        return all(type(e).extra_psd is Effect.extra_psd and type(e).channel_response is Effect.channel_response
                   for e, _ in self._effects)

    def _chain_effects(self):
        return [(e, v) for e, v in self._effects if type(e).channel_response is not Effect.channel_response]

    def channel_gain(self, channel, f_hz):
        """Amplitude response |H(f)| of the measurement chain of ``channel`` (product over the effects'
        ``channel_response`` hooks; ones where no effect has an opinion).

        Parameters
        ----------
        channel : str
        f_hz : array_like
            Frequencies (Hz).

        Returns
        -------
        ndarray
            Same shape as ``f_hz``; finite and ≥ 0 (``ValueError`` naming the effect otherwise).
        """
        f = np.asarray(f_hz, float)
        H = np.ones(f.shape)
        chain = self._chain_effects()
        if not chain:
            return H
        s = self.structure()
        for e, v in chain:
            h = e.channel_response(s, v, channel, f)
            if h is None:
                continue
            h = np.abs(np.broadcast_to(np.asarray(h), f.shape)).astype(float)
            if not np.all(np.isfinite(h)):
                raise ValueError(f"effect {e.name!r}: channel_response of {channel!r} is not finite")
            H = H * h
        return H

    def _channel_chain(self, psd, f):
        if not self._chain_effects():
            return psd
        return {ch: p * self.channel_gain(ch, f) ** 2 for ch, p in psd.items()}

    def _predict_rms_psd_path(self, surface, speed_mph, band_hz=SEED_BAND_HZ):
        """RMS (g, rad/s²) through :meth:`predict_psd`: √∫ PSD df, trapezoid on a log grid of 200 points/decade.

        The general path (any hook, including ``extra_psd``); processing does not apply.
        """
        f = _band_grid(band_hz)
        psd = self.predict_psd(surface, speed_mph, f, with_processing=False)
        return {ch: float(np.sqrt(np.trapezoid(p, f))) for ch, p in psd.items()}

    def shake_gains(self, rows):
        """Predicted shake gains for rows of a shake table.

        Parameters
        ----------
        rows : ShakeResult, dict of columns, structured array or list of rows
            Columns ``level``, ``input`` (trailer ``tire``; truck ``rf``, ``lf``, ``rr``,
            ``lr`` or linveh tire names), ``freq_hz`` (Hz), ``input_disp_pp_in``
            (in, peak to peak), ``channel``.

        Returns
        -------
        ndarray
            Gain per row: output acceleration amplitude (g or rad/s²) over input
            acceleration amplitude (g). Amplitude-dependent effects use their
            describing-function linearization at each row's amplitude (fixed point).
        """
        d = _rows_table(rows)
        s = self.structure()
        chans = [str(c) for c in d["channel"]]
        for i, c in enumerate(chans):
            if c not in s.outputs:
                raise ValueError(f"rows: row {i} channel {c!r} is not an output of the {self.spec.name} "
                                 f"({list(self.spec.channels)})")
        tires = []
        for i, x in enumerate(d["input"]):
            try:
                t = tire_name(str(x), self.vehicle)
            except ValueError as err:
                raise ValueError(f"rows: row {i}: {err}") from None
            if t not in s.tires:
                raise ValueError(f"rows: row {i} input {x!r} is not a tire of the {self.spec.name} {list(s.tires)}")
            tires.append(s.tires.index(t))
        tires = np.asarray(tires)
        f = d["freq_hz"]
        amp = d["input_disp_pp_in"] / 2.0
        w = 2 * np.pi * f
        H = _sine_response(s, w, tires, amp, self._nonlinear_effects())        # (nrow, n) dof per in
        out = np.empty(len(f))
        for i, c in enumerate(chans):
            row, unit, scale = s.outputs[c]
            acc = -w[i] ** 2 * scale * (np.asarray(row, float) @ H[i])
            out[i] = abs(acc) * G_IN_S2 / w[i] ** 2
        if self._chain_effects():
            for c in set(chans):
                m = np.array([x == c for x in chans])
                out[m] = out[m] * self.channel_gain(c, f[m])
        return out


def _sine_response(s, w, tires, amp, nl, tol=1e-5, max_iter=80):
    """Complex dof amplitude per inch of input, per row, with describing-function linearization."""
    M = np.asarray(s.M, float)
    S = np.atleast_2d(np.asarray(s.S, float))
    T = np.atleast_2d(np.asarray(s.T, float))
    kt, ct = np.asarray(s.k_tire, float), np.asarray(s.c_tire, float)
    ks0, cs0 = np.asarray(s.k_susp, float), np.asarray(s.c_susp, float)
    nr, ns = w.size, len(s.susp)
    Kt = T.T @ (kt[:, None] * T)
    Ct = T.T @ (ct[:, None] * T)
    # force per inch of elevation at the driven tire
    b = T[tires] * (kt[tires] + 1j * w * ct[tires])[:, None]                    # (nr, n)
    dk = np.zeros((nr, ns))
    dc = np.zeros((nr, ns))
    x_amp = None
    # loop invariants (the same elementwise operations as inline, so the same numbers to the last bit)
    w2M = (w ** 2)[:, None, None] * M[None]
    jw = 1j * w[:, None, None]
    rhs = b[:, :, None]
    Kt3, Ct3 = Kt[None], Ct[None]
    w_col = w[:, None]
    omega = np.broadcast_to(w_col, (nr, ns))
    amp_col = amp[:, None]
    ST = S.T

    def solve(dk, dc):
        ks = ks0[None] + dk
        cs = cs0[None] + dc
        K = np.einsum("si,rs,sj->rij", S, ks, S) + Kt3
        C = np.einsum("si,rs,sj->rij", S, cs, S) + Ct3
        Z = K - w2M + jw * C
        return np.linalg.solve(Z, rhs)[:, :, 0]

    def as_rows(x):
        x = np.asarray(x, float)
        return x if x.shape == (nr, ns) else np.broadcast_to(x, (nr, ns))

    q = solve(dk, dc)
    if not nl:
        return q
    for it in range(max_iter):
        xa_new = np.abs(q @ ST) * amp_col                                        # (nr, ns) in
        x_amp = xa_new if x_amp is None else np.sqrt(x_amp * np.maximum(xa_new, 1e-15))
        level = {"kind": "sine", "susp_amp_in": np.maximum(x_amp, 1e-12),
                 "susp_rate_amp_in_s": np.maximum(x_amp * w_col, 1e-12),
                 "omega_rad_s": omega}
        ndk = np.zeros((nr, ns))
        ndc = np.zeros((nr, ns))
        for e, v in nl:
            res = e.equivalent_linear(s, v, level)
            if res is not None:
                ndk = ndk + as_rows(res[0])
                ndc = ndc + as_rows(res[1])
        change = max(np.max(np.abs(ndk - dk) / (np.abs(ks0) + np.abs(ndk) + 1e-9)),
                     np.max(np.abs(ndc - dc) / (np.abs(cs0) + np.abs(ndc) + 1e-9)))
        dk, dc = ndk, ndc
        q = solve(dk, dc)
        if it > 0 and change < tol:
            break
    return q


def _loglog_interp(f_out, f, p):
    p = np.maximum(np.asarray(p, float), 1e-300)
    return np.exp(np.interp(np.log(f_out), np.log(f), np.log(p)))


def _call_process(e, fg, p, v, f_out):
    """An effect's process_psd on the grid fg, sampled at f_out (None: on fg)."""
    if f_out is None:
        return np.asarray(e.process_psd(fg, p, v), float)
    try:
        return np.asarray(e.process_psd(fg, p, v, f_out=f_out), float)
    except TypeError:
        return _loglog_interp(f_out, fg, e.process_psd(fg, p, v))


def _processing_step(fg, p, processing, f_out):
    if isinstance(processing, dict) and processing.get("constant_q", processing.get("q")) is not None:
        q = float(processing.get("constant_q", processing.get("q")))
        return constant_q_smooth(fg, p, q, f_centers=f_out)
    out = _apply_processing(fg, {"x": p}, processing)["x"]
    return out if f_out is None else _loglog_interp(f_out, fg, out)


def _apply_processing(f, psd, processing):
    if processing is None:
        return psd
    if callable(processing):
        return {ch: np.asarray(processing(f, p), float) for ch, p in psd.items()}
    if isinstance(processing, dict):
        unknown = set(processing) - {"constant_q", "q"}
        if unknown:
            raise ValueError(f"processing: unknown keys {sorted(unknown)}; expected 'constant_q'")
        q = processing.get("constant_q", processing.get("q"))
        if q is None:
            return psd
        return {ch: constant_q_smooth(f, p, float(q)) for ch, p in psd.items()}
    raise ValueError(f"processing: expected None, a callable (f_hz, psd) -> psd or {{'constant_q': Q}}, "
                     f"got {processing!r}")
