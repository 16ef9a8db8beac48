"""What a study computes per case: statistics only, never time histories.

Every output returns rows ``{"output", "quantity", "channel", "value", "unit"}``
(one number each) through linveh's public functions:

=============  =====================================================================================
kind           rows (quantity / channel / unit)
=============  =====================================================================================
predict_rms    ``rms`` / each channel / g or rad/s^2 — :func:`linveh.predict_rms` (with soil or
               effects: ``linveh.effects.VehicleModel(...).predict_rms``), option ``band_hz``
predict_psd    ``band_rms_<lo>-<hi>Hz`` / each channel / g or rad/s^2 for every band of
               ``bands_hz`` (default the seed's 0.318–31.8 Hz), and ``weighted_rms_<W>`` / bounce (else the first channel in g) /
               m/s^2 over 0.5–80 Hz (ISO 2631-1, :mod:`linveh.comfort`; option ``weighting``,
               default Wk, null: none)
simulate       :func:`linveh.simulate` with the case's seed (options ``duration_s`` default 25,
               ``discard_s`` 5, ``dt_out`` 0.01): ``rms`` and ``peak`` (max abs) / each channel;
               ``separation_fraction`` / each tire / fraction of the retained time with the tire
               off the ground; ``weighted_rms_<W>`` / bounce (else the first channel in g) / m/s^2 from the Welch PSD
               (Hamming, 10 s segments) of the bounce record over 0.5 Hz to min(80 Hz, Nyquist)
               (option ``statistics`` selects)
shake_test     ``gain@<level>,<f>Hz,<input>`` / each channel / g/g or (rad/s^2)/g —
               :func:`linveh.shake_test` (options ``freqs_hz``, ``levels``, ``input``, ``method``)
diagnose       :func:`linveh.diagnose` of the case's ``set_dir``: ``baseline_error_db``,
               ``final_error_db``, ``final_heldout_error_db``, ``noise_floor_db`` (channel ``""``),
               ``selected`` / effect name / rank (1 = first selected), ``final_param`` /
               ``<effect>.<param>`` / value in the effect parameter's unit
=============  =====================================================================================

A case's vehicle parameters (``param.<name>``) replace those of
:func:`linveh.models.default_params`; its effects (``effect.<effect>.<param>``) are
composed with :class:`linveh.effects.VehicleModel`; an effect's nonlinear options
(friction, bump stop, soil) enter the time-domain runs.
"""

from __future__ import annotations

import math
import time

import numpy as np

from linveh.vehicles import get_vehicle
from linveh.frequency import default_grid, predict_psd, predict_rms
from linveh.comfort import weighted_rms
from linveh.stats import band_rms
from linveh.shake import shake_test

__all__ = ["OUTPUT_FUNCTIONS", "compute_case"]



def _units(spec):
    """Channel -> unit of the study's vehicle (``Vehicle.channel_units``)."""
    return get_vehicle(spec.vehicle).channel_units


def _comfort_channel(spec, channels):
    """The channel an ISO 2631 weighted RMS is taken of: ``bounce`` if the vehicle has it, else its
    first channel in g (None: no linear acceleration channel)."""
    units = _units(spec)
    if "bounce" in channels:
        return "bounce"
    return next((c for c in channels if units.get(c) == "g"), None)
_SEED_BAND_HZ = (0.318, 31.8)
#: ISO 2631-1's band of the weighted RMS (Hz).
_ISO_BAND_HZ = (0.5, 80.0)


# ----------------------------------------------------------------------------- case parts
def _vehicle_params(values):
    return {k[len("param."):]: v for k, v in values.items() if k.startswith("param.")}


def _effects(values):
    out = {}
    for k, v in values.items():
        if k.startswith("effect."):
            _, eff, par = k.split(".")
            out.setdefault(eff, {})[par] = v
    return out


def _param_set(vehicle, values):
    pv = _vehicle_params(values)
    return get_vehicle(vehicle).default_params().replace(**pv) if pv else None


def _workbench_model(vehicle, values):
    """A ``VehicleModel`` with the case's parameters and effects."""
    from linveh.effects import VehicleModel
    pv = _vehicle_params(values)
    return VehicleModel(vehicle, params=pv or None, effects=list(_effects(values).items()))


def _profile(text):
    from linveh.terrain import seed_profile
    profs = [seed_profile(*(s.strip() for s in item.split(":"))) for item in text.split(",")]
    return profs[0] if len(profs) == 1 else tuple(profs)


def _road(values):
    """Roughness C (ft) or a seed Profile / (left, right) pair."""
    if "C_ft" in values:
        return values["C_ft"]
    if "profile" in values:
        return _profile(values["profile"])
    raise ValueError("case: needs a road, 'C_ft' (ft) or 'profile' ('SURFACE:LANE')")


def _row(output, quantity, channel, value, unit):
    return {"output": output, "quantity": quantity, "channel": channel, "value": float(value), "unit": unit}


def _linear_path(spec, values):
    """True if the plain linear functions apply (no soil, no effects)."""
    return values.get("soil") is None and not _effects(values)


def _surface(values, road):
    s = {"soil": values.get("soil")}
    if isinstance(road, (int, float)):
        s["C_ft"] = float(road)
    else:
        s["profile"] = road
    return s


def _check_coherence(values):
    if "coherence" in values and not _linear_path(None, values):
        raise ValueError("coherence: applies to the plain linear model only; with soil or effects use the "
                         "lane_coherence effect (variable 'effect.lane_coherence.gamma')")


# ----------------------------------------------------------------------------- outputs
def predict_rms_rows(spec, values, options, seed):
    band = tuple(options.get("band_hz", _SEED_BAND_HZ))
    road = _road(values)
    _check_coherence(values)
    if _linear_path(spec, values):
        rms = predict_rms(road, values["speed_mph"], vehicle=spec.vehicle, coherence=values.get("coherence", 0.0),
                          band_hz=band, params=_vehicle_params(values) or None)
    else:
        rms = _workbench_model(spec.vehicle, values).predict_rms(_surface(values, road), values["speed_mph"],
                                                                 band_hz=band)
    units = _units(spec)
    return [_row("predict_rms", "rms", ch, v, units.get(ch, "")) for ch, v in rms.items()]


def _band_label(lo, hi):
    return f"band_rms_{lo:g}-{hi:g}Hz"


def predict_psd_rows(spec, values, options, seed):
    bands = [tuple(b) for b in options.get("bands_hz", [_SEED_BAND_HZ])]
    weighting = options.get("weighting", "Wk")
    road = _road(values)
    _check_coherence(values)
    V = values["speed_mph"]
    lo = min(b[0] for b in bands + ([_ISO_BAND_HZ] if weighting else []))
    hi = max(b[1] for b in bands + ([_ISO_BAND_HZ] if weighting else []))
    st = get_vehicle(spec.vehicle).structure(_param_set(spec.vehicle, values))
    f = default_grid(V, (lo, hi), float(np.ptp(st.tire_x_in)))
    if _linear_path(spec, values):
        psd = predict_psd(road, V, vehicle=spec.vehicle, f_hz=f, coherence=values.get("coherence", 0.0),
                          params=_vehicle_params(values) or None).psd
    else:
        psd = _workbench_model(spec.vehicle, values).predict_psd(_surface(values, road), V, f)
    units = _units(spec)
    rows = [_row("predict_psd", _band_label(*b), ch, band_rms(f, p, b), units.get(ch, ""))
            for b in bands for ch, p in psd.items()]
    seat = _comfort_channel(spec, list(psd))
    if weighting and seat is not None:
        rows.append(_row("predict_psd", f"weighted_rms_{weighting}", seat,
                         weighted_rms(f, psd[seat], weighting, band_hz=_ISO_BAND_HZ), "m/s^2"))
    return rows


def simulate_rows(spec, values, options, seed):
    from linveh.nonlinear import simulate
    stats = options.get("statistics", ["rms", "peak", "separation", "iso2631"])
    weighting = options.get("weighting", "Wk")
    road = _road(values)
    if isinstance(road, tuple):
        road = {"left": road[0], "right": road[1]}
    kw = dict(duration_s=options.get("duration_s", 25.0), discard_s=options.get("discard_s", 5.0),
              dt_out=options.get("dt_out", 0.01), seed=seed)
    soil = values.get("soil")
    if _effects(values):
        model = _workbench_model(spec.vehicle, values)
        opts = dict(model.nonlinear_options())
        effect_soil = opts.pop("soil", None)
        if effect_soil is not None and soil is not None:
            raise ValueError("soil: the case sets soil and one of its effects brings its own soil; give one")
        resp = simulate(model.structure(), values["speed_mph"], road, soil=effect_soil if soil is None else soil,
                        **kw, **opts)
    else:
        resp = simulate(spec.vehicle, values["speed_mph"], road, soil=soil,
                        params=_param_set(spec.vehicle, values), **kw)
    rows = []
    labels = list(resp.output_labels)
    Y = np.atleast_2d(resp.outputs)
    if "rms" in stats:
        rows += [_row("simulate", "rms", ch, v, _units(spec).get(ch, "")) for ch, v in resp.rms().items()]
    if "peak" in stats:
        rows += [_row("simulate", "peak", ch, np.max(np.abs(Y[i])), _units(spec).get(ch, ""))
                 for i, ch in enumerate(labels)]
    if "separation" in stats:
        rows += [_row("simulate", "separation_fraction", t, v, "fraction") for t, v in resp.separation_fraction.items()]
    seat = _comfort_channel(spec, labels)
    if "iso2631" in stats and seat is not None:
        n = Y.shape[1]
        seg = int(min(n, round(10.0 / kw["dt_out"])))
        sp = resp.psd(seat, nperseg=seg)
        keep = sp.f > 0
        band = (_ISO_BAND_HZ[0], min(_ISO_BAND_HZ[1], 0.5 / kw["dt_out"]))
        rows.append(_row("simulate", f"weighted_rms_{weighting}", seat,
                         weighted_rms(sp.f[keep], sp.psd[keep], weighting, band_hz=band), "m/s^2"))
    return rows


def shake_test_rows(spec, values, options, seed):
    freqs = options.get("freqs_hz", [1.0, 2.0, 3.0, 5.0, 8.0, 12.0])
    levels = options.get("levels", ["0.1in"])
    inp = options.get("input", list(get_vehicle(spec.vehicle).shake_inputs))
    method = options.get("method", "auto")
    if _effects(values):
        res = shake_test(spec.vehicle, freqs, levels, inp, model=_workbench_model(spec.vehicle, values),
                         method=method)
    else:
        res = shake_test(spec.vehicle, freqs, levels, inp, params=_param_set(spec.vehicle, values), method=method)
    rows = []
    units = _units(spec)
    for lev, i_, f, ch, g in zip(res.level, res.input, res.freq_hz, res.channel, res.gain):
        unit = "g/g" if units.get(ch) == "g" else f"({units.get(ch, '')})/g"
        rows.append(_row("shake_test", f"gain@{lev},{f:g}Hz,{i_}", ch, g, unit))
    return rows


def diagnose_rows(spec, values, options, seed):
    from linveh import diagnose
    d = diagnose(values["set_dir"], candidates=options.get("candidates"), progress=False).to_dict()
    return _diagnosis_rows(d)


def _diagnosis_rows(d):
    rows = [_row("diagnose", q, "", d[k], "dB") for q, k in
            (("baseline_error_db", "baseline_error"), ("final_error_db", "final_error"),
             ("final_heldout_error_db", "final_heldout_error"), ("noise_floor_db", "noise_floor_db"))
            if d.get(k) is not None]
    rows += [_row("diagnose", "selected", name, i + 1, "rank") for i, name in enumerate(d.get("selected", []))]
    rows += [_row("diagnose", "final_param", name, v, "") for name, v in d.get("final_params", {}).items()]
    return rows


#: Output kind -> function ``(spec, values, options, seed) -> rows``.
OUTPUT_FUNCTIONS = {"predict_rms": predict_rms_rows, "predict_psd": predict_psd_rows, "simulate": simulate_rows,
                    "shake_test": shake_test_rows, "diagnose": diagnose_rows}


def _error_text(err):
    msg = " ".join(str(err).split())
    return f"{type(err).__name__}: {msg}"[:500]


def compute_case(spec, case):
    """Every output of one case, as rows (a raising output becomes one row with its error).

    Parameters
    ----------
    spec : StudySpec
    case : linveh.study.sampling.Case

    Returns
    -------
    list of dict
        Rows ``output, quantity, channel, value, unit, error, time_s`` (``error`` is
        ``""`` or ``"<ExceptionType>: <message>"`` with value NaN; ``time_s`` is the
        wall time of the output, s).
    """
    rows = []
    for out in spec.outputs:
        t0 = time.perf_counter()
        try:
            got = OUTPUT_FUNCTIONS[out.kind](spec, case.values, out.options, case.seed)
            if not got:
                raise RuntimeError(f"{out.kind}: produced no values")
            err = ""
        except Exception as e:                      # recorded in the case's row, the study goes on
            got = [{"output": out.kind, "quantity": "", "channel": "", "value": math.nan, "unit": ""}]
            err = _error_text(e)
        dt = time.perf_counter() - t0
        for r in got:
            r["error"] = err
            r["time_s"] = round(dt, 6)
            if err == "" and not math.isfinite(r["value"]):
                r["error"] = f"NonFiniteValue: {out.kind} gave {r['value']} for {r['quantity']} {r['channel']}"
        rows += got
    return rows
