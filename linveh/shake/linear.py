"""Linear shake gains straight from the frequency response, and the argument checks of every shake test.

Below :mod:`linveh.shake.result` (the gains are built as the class it is given), so that a
result's :meth:`~linveh.shake.result.ShakeResult.plot` and :mod:`linveh.shake.diagnostics` use
the linear model without an import circle; :mod:`linveh.shake.simulate` re-exports
:func:`linear_gains` with :class:`~linveh.shake.result.ShakeResult`.

The complex gain is ``-H·g/ω²`` with ``H`` the road-elevation response (output per inch of
elevation, :func:`linveh.transfer.elevation_response`): the input acceleration is ``-ω² z / g``.
"""

from __future__ import annotations

import sys

import numpy as np

from linveh import _validate as check
from linveh import models
from linveh.shake.sequence import TIRE_TO_CSV, csv_input_name, parse_level, tire_name
from linveh.transfer import acceleration_output_names, elevation_response
from linveh.units import G_IN_S2
from linveh.vehicles import get_vehicle

__all__ = ["linear_gains", "is_shake_result"]


def is_shake_result(x) -> bool:
    """Whether ``x`` is a shake result (duck typing: gains and ``select``; modules below
    :mod:`linveh.shake.result` do not import its class)."""
    return hasattr(x, "gain") and hasattr(x, "select") and hasattr(x, "levels")


def _check_freqs(freqs_hz):
    f = np.atleast_1d(check.positive_array(freqs_hz, "freqs_hz", "Hz", check.FREQ_HZ_LIMITS, what="frequencies"))
    if f.ndim != 1:
        raise check.ArgumentError(f"freqs_hz: expected a 1-D array of frequencies in Hz, got shape {f.shape}")
    return f


def _check_levels(levels, ceiling_g_peak=1.0):
    if isinstance(levels, (str, dict)) or not hasattr(levels, "__iter__"):
        levels = [levels]
    parsed = []
    for i, lev in enumerate(levels):
        try:
            parsed.append(parse_level(lev, ceiling_g_peak))
        except check.ArgumentError as e:
            raise type(e)(f"levels[{i}]: {e}") from None
    levels = parsed
    if not levels:
        raise check.ArgumentError("levels: expected at least one level, e.g. ['0.1in', '0.5in'] or ['0.3g'], "
                                  "got none")
    labels = [l.label for l in levels]
    if len(set(labels)) != len(labels):
        raise check.ArgumentError(f"levels: labels must be distinct, got {labels}")
    return levels


def _names(value, name, what):
    """A str or a non-empty sequence of str -> list of str (named error otherwise)."""
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, (list, tuple, np.ndarray)) or not all(isinstance(i, str) for i in items):
        raise check.ArgumentTypeError(f"{name}: expected {what} or a list of them, got {check.fmt(value)}")
    if len(items) == 0:
        raise check.ArgumentError(f"{name}: expected {what} or a list of them, got an empty list")
    return list(items)


def _input_tires(input, available, owner, vehicle=None):
    """linveh tire names of the driven inputs, each a tire in ``available`` of ``owner``.

    ``vehicle`` (a name, path, Vehicle or structure) gives the shake-input names
    (``Vehicle.shake_inputs``); None: the seed's legacy names.
    """
    inputs = _names(input, "input", "a tire name")
    names = _vehicle_or_none(vehicle)
    tires = []
    for i in inputs:
        t = None
        for who in ((names, None) if names is not None else (None,)):
            try:
                t = tire_name(i, who)
            except check.ArgumentError:
                continue
            if t in available:
                break
        tires.append(t)
    for i, t in zip(inputs, tires):
        if t is None or t not in available:
            shown = f"shake inputs {list(names.shake_inputs)} map to {list(names.shake_input_tire.values())}" \
                if names is not None else "shake-CSV names rf, lf, rr, lr map to fr, fl, rr, rl"
            raise check.ArgumentError(f"input: {i!r} is not a tire of {owner} (tires {list(available)}; "
                                      f"{shown})")
    return tires


def _vehicle_or_none(vehicle):
    """The :class:`linveh.vehicles.Vehicle` of ``vehicle`` (None when it is unknown to the registry)."""
    if vehicle is None:
        return None
    try:
        return get_vehicle(vehicle)
    except check.ArgumentError:
        return None


def _csv_name(tire, vehicle):
    """The shake-CSV input name of a tire of ``vehicle`` (its own name when the vehicle has none)."""
    v = _vehicle_or_none(vehicle)
    if v is None:
        return csv_input_name(tire) if tire in TIRE_TO_CSV else tire
    return {t: i for i, t in v.shake_input_tire.items()}.get(tire, tire)


def _check_inputs(input, struct):
    return _input_tires(input, struct.tires, repr(struct.vehicle), struct)


def _select_channels(channels, avail, owner):
    if channels is None:
        return list(avail)
    chans = _names(channels, "channels", "a channel name")
    for c in chans:
        if c not in avail:
            raise check.ArgumentError(f"channels: {c!r} is not an output of {owner} (available {avail})")
    return chans


def _channels(struct, channels):
    return _select_channels(channels, list(struct.outputs), repr(struct.vehicle))


def _as_struct(vehicle, model, params):
    """The VehicleStructure for ``model`` (None -> default structure of ``vehicle``, any vehicle of
    :func:`linveh.vehicles.get_vehicle`)."""
    if model is None:
        return models.structure(vehicle, params)
    if hasattr(model, "M") and hasattr(model, "tires") and hasattr(model, "outputs"):
        return model
    raise check.ArgumentError(f"model: expected None, a control.StateSpace, a VehicleStructure or an object with "
                              f"shake_gains(freqs_hz, levels, input), got {type(model).__name__}")


def _is_statespace(model):
    control = sys.modules.get("control")      # a StateSpace exists only if control was imported
    return control is not None and isinstance(model, control.StateSpace)


def _linear_complex_gain(sys_or_struct, f_hz, channels, tire):
    """Complex gain (output acceleration / input acceleration in g), shape (n_channel, n_f)."""
    H = elevation_response(sys_or_struct, f_hz, outputs=list(channels), tires=[tire])   # (n_ch, 1, n_f)
    w2 = (2 * np.pi * np.asarray(f_hz, float)) ** 2
    return -H[:, 0, :] * G_IN_S2 / w2


def _new_cols():
    return {k: [] for k in ("level", "input", "freq_hz", "input_disp_pp_in", "channel", "gain", "phase_deg")}


def _rows_from_complex(T, levels, f_hz, channels, inp, cols=None):
    """ShakeResult columns from complex gains T (n_channel, n_f) for each of ``levels``
    (rows ordered level, channel, frequency)."""
    cols = _new_cols() if cols is None else cols
    for lev in levels:
        disp_pp = 2 * lev.amplitude_in(f_hz)
        for ci, c in enumerate(channels):
            cols["level"] += [lev.label] * len(f_hz)
            cols["input"] += [inp] * len(f_hz)
            cols["freq_hz"] += list(f_hz)
            cols["input_disp_pp_in"] += list(disp_pp)
            cols["channel"] += [c] * len(f_hz)
            cols["gain"] += list(np.abs(T[ci]))
            cols["phase_deg"] += list(np.degrees(np.angle(T[ci])))
    return cols


def linear_gains(vehicle, freqs_hz, levels, input="tire", model=None, *, channels=None, params=None, cls):
    """Shake-test gains of a linear model straight from its frequency response.

    Same arguments as :func:`linveh.shake.simulate.linear_gains`, which passes ``cls``: the result
    class (:class:`~linveh.shake.result.ShakeResult`; this module lies below it and does not import
    it). The gains do not depend on the level (linearity), only ``input_disp_pp_in`` does.
    """
    f = _check_freqs(freqs_hz)
    levels = _check_levels(levels)
    if _is_statespace(model):
        sys_or_struct = model
        names = vehicle if _vehicle_or_none(vehicle) is not None else model.name
        chans = _select_channels(channels, acceleration_output_names(model), "the model")
        tires = _input_tires(input, [n[3:] for n in model.input_labels if n.startswith("zr_")], "the model",
                             names)
        vname = getattr(_vehicle_or_none(names), "name", None) or vehicle
    else:
        sys_or_struct = _as_struct(vehicle, model, params)
        names = sys_or_struct
        chans = _channels(sys_or_struct, channels)
        tires = _check_inputs(input, sys_or_struct)
        vname = sys_or_struct.vehicle if model is None else vehicle
    parts = []
    for t in tires:
        T = _linear_complex_gain(sys_or_struct, f, chans, t)
        parts.append(cls(**_rows_from_complex(T, levels, f, chans, _csv_name(t, names)),
                                 level_order=tuple(l.label for l in levels)))
    res = cls.concat(parts)
    res.meta.update(vehicle=vname, method="frequency response")
    return res
