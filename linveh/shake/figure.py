"""The shake-test figure: measured points against model curves (the seed's Figures 10-18).

One column per channel; per driven input two rows, magnitude (gain, log-log) and
phase (deg, log frequency, ticks on multiples of 90°). Levels are distinguished by
colour and marker; the legend sits above the panels. Phases are unwrapped per curve
and shifted by whole turns to start in (-270, 90] deg.

Below :mod:`linveh.shake.result`: a result's :meth:`~linveh.shake.result.ShakeResult.plot` calls
:func:`shake_figure`, which knows results by their attributes (it does not import their class) and
builds the linear model's curves as the class of the measured result. :func:`linveh.shake.plot_shake`
(:mod:`linveh.shake.plot`) also reads a shake CSV path.
"""

from __future__ import annotations

import numpy as np

from linveh.channels import GAIN_UNITS as CHANNEL_UNITS
from linveh.plotstyle import decade_labels, phase_axis, unit_label
from linveh.shake.linear import is_shake_result, linear_gains
from linveh.vehicles import get_vehicle, shipped_vehicles

__all__ = ["shake_figure"]

_MARKERS = "osD^v<>ph*"


def _unwrap_deg(ph):
    """Unwrapped phase (deg), shifted by whole turns so that it starts in (-270, 90]
    (an acceleration ratio starts near 0 deg at low frequency and lags as f grows)."""
    u = np.degrees(np.unwrap(np.radians(ph)))
    if u.size:
        u = u - 360.0 * np.ceil((u[0] - 90.0) / 360.0)
    return u


def _vehicle_of(measured):
    """The first shipped vehicle whose shake inputs and channels hold the measured ones."""
    inputs, chans = set(measured.inputs()), set(measured.channels())
    for name in shipped_vehicles():
        v = get_vehicle(name)
        if inputs <= set(v.shake_inputs) and chans <= set(v.channels):
            return name
    raise ValueError(f"vehicle: give the vehicle of these shake results (inputs {sorted(inputs)}, channels "
                     f"{sorted(chans)} match no shipped vehicle)")


def _model_curves(model, measured, vehicle, n_dense=200):
    """Normalise ``model`` into a list of (label, ShakeResult, style)."""
    if model is None:
        return []
    if is_shake_result(model):
        return [(model.meta.get("label", "model"), model, "-")]
    if isinstance(model, dict):
        styles = ["-", "--", ":", "-."]
        out = []
        for i, (lab, r) in enumerate(model.items()):
            if not is_shake_result(r):
                raise ValueError(f"model[{lab!r}]: expected a ShakeResult, got {type(r).__name__}")
            out.append((lab, r, styles[i % 4]))
        return out
    if isinstance(model, (list, tuple)):
        out = []
        for m in model:
            out += _model_curves(m, measured, vehicle, n_dense)
        return out
    # a linear model (StateSpace, VehicleStructure, or the string "linear"): dense frequency response
    if isinstance(model, str) and model != "linear":
        raise ValueError(f"model: expected 'linear', a ShakeResult, a dict of them or a linear model, got {model!r}")
    if vehicle is None:
        vehicle = measured.meta.get("vehicle") or _vehicle_of(measured)
    f = np.geomspace(measured.freq_hz.min(), measured.freq_hz.max(), n_dense)
    lin = linear_gains(vehicle, f, ["1in"], measured.inputs(), None if isinstance(model, str) else model,
                       channels=measured.channels(), cls=type(measured))
    return [("linear model", lin, "k-")]


def _gain_unit(ch, measured, vehicle):
    """Unit of a shake gain of ``ch`` (the channel's unit per g of input acceleration): the seed's channels
    from :data:`CHANNEL_UNITS`, any other from the vehicle's own channel units."""
    if ch in CHANNEL_UNITS:
        return CHANNEL_UNITS[ch]
    u = get_vehicle(vehicle or measured.meta.get("vehicle") or _vehicle_of(measured)).channel_units[ch]
    return "g/g" if u == "g" else f"({u})/g"


def shake_figure(measured, model=None, *, vehicle=None, channels=None, inputs=None, title=None,
               phase=True, figsize_per_panel=(4.2, 3.0)):
    """The figure of :func:`linveh.shake.plot_shake`: same parameters and result, ``measured`` a
    ShakeResult (or an object with its attributes), not a path.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure      # matplotlib on first use (import cost of linveh.shake)
    if not is_shake_result(measured):
        raise ValueError(f"measured: expected a ShakeResult, got {type(measured).__name__}")
    chans = list(channels) if channels is not None else measured.channels()
    inps = list(inputs) if inputs is not None else measured.inputs()
    for c in chans:
        if c not in measured.channels():
            raise ValueError(f"channels: {c!r} not in the data (channels {measured.channels()})")
    for i in inps:
        if i not in measured.inputs():
            raise ValueError(f"inputs: {i!r} not in the data (inputs {measured.inputs()})")
    curves = _model_curves(model, measured, vehicle)
    levels = measured.levels()
    for _, r, _ in curves:
        levels += [l for l in r.levels() if l not in levels]
    colors = {lev: f"C{i % 10}" for i, lev in enumerate(levels)}
    markers = {lev: _MARKERS[i % len(_MARKERS)] for i, lev in enumerate(levels)}
    has_phase = phase and (np.isfinite(measured.phase_deg).any()
                           or any(np.isfinite(r.phase_deg).any() for _, r, _ in curves))
    rows_per = 2 if has_phase else 1
    nr, nc = rows_per * len(inps), len(chans)
    fig = Figure(figsize=(figsize_per_panel[0] * nc, figsize_per_panel[1] * nr))
    axes = np.array(fig.subplots(nr, nc, squeeze=False, sharex="col"))
    for ii, inp in enumerate(inps):
        for ci, ch in enumerate(chans):
            axm = axes[rows_per * ii, ci]
            axp = axes[rows_per * ii + 1, ci] if has_phase else None
            for lab, r, style in curves:
                for lev in r.levels():
                    s = r.select(level=lev, input=inp, channel=ch)
                    if not len(s):
                        continue
                    col = "k" if style.startswith("k") else colors[lev]
                    ls = style[1:] if style.startswith("k") else style
                    name = lab if len(r.levels()) == 1 and style.startswith("k") else f"{lab} {lev}"
                    axm.plot(s.freq_hz, s.gain, color=col, ls=ls, lw=1.2, label=name)
                    if axp is not None and np.isfinite(s.phase_deg).any():
                        axp.plot(s.freq_hz, _unwrap_deg(s.phase_deg), color=col, ls=ls, lw=1.2)
                    if style.startswith("k"):
                        break  # linear: one curve (gains are the same at every level)
            for lev in measured.levels():
                s = measured.select(level=lev, input=inp, channel=ch)
                if not len(s):
                    continue
                axm.plot(s.freq_hz, s.gain, ls="none", marker=markers[lev], mfc="none", color=colors[lev],
                         ms=5, label=f"{measured.meta.get('label', 'measured')} {lev}")
                if axp is not None and np.isfinite(s.phase_deg).any():
                    m = np.isfinite(s.phase_deg)
                    axp.plot(s.freq_hz[m], _unwrap_deg(s.phase_deg[m]), ls="none",
                             marker=markers[lev], mfc="none", color=colors[lev], ms=5)
            axm.set_xscale("log")
            axm.set_yscale("log")
            axm.grid(True, which="both", alpha=0.3)
            axm.set_title(f"input {inp} -> {ch}")
            axm.set_ylabel(f"gain {ch}, {unit_label(_gain_unit(ch, measured, vehicle))}")
            decade_labels(axm)
            if axp is not None:
                axp.set_xscale("log")
                axp.grid(True, which="both", alpha=0.3)
                phase_axis(axp, "phase, deg")
                decade_labels(axp)
                axp.set_xlabel("frequency, Hz")
            else:
                axm.set_xlabel("frequency, Hz")
    # legend above the panels (off the data); fixed margins instead of a layout engine (cheaper)
    h, lab = axes[0, 0].get_legend_handles_labels()
    height = figsize_per_panel[1] * nr
    ncol = max(1, min(4, len(lab), int(figsize_per_panel[0] * nc / 1.8)))
    top_in = (0.35 if title else 0.0) + 0.2 * (1 + (len(lab) - 1) // ncol) + 0.45
    fig.legend(h, lab, loc="upper center", bbox_to_anchor=(0.5, 1 - (0.35 if title else 0.05) / height),
               ncol=ncol, fontsize=7, frameon=False)
    fig.subplots_adjust(left=0.8 / (figsize_per_panel[0] * nc), right=1 - 0.15 / (figsize_per_panel[0] * nc),
                        bottom=0.5 / height, top=1 - top_in / height, wspace=0.3, hspace=0.25)
    if title:
        fig.suptitle(title, y=1 - 0.08 / height, va="top")
    return fig
