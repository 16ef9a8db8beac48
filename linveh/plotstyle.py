"""Plot conventions shared by linveh's figures: one unit notation, phase axes in steps of 90°.

* :func:`unit_label` turns the ASCII unit strings that linveh's data objects carry
  (``"g^2/Hz"``, ``"(rad/s^2)^2/Hz"``, ``"ft^2/(cycle/ft)"``) into the one notation the
  figures use (``"g²/Hz"``, ``"(rad/s²)²/Hz"``, ``"ft²/(cycle/ft)"``); the data keep
  their ASCII strings (CSV headers, JSON).
* :func:`psd_unit` is the PSD unit of a channel unit (``"g"`` -> ``"g²/Hz"``).
* :func:`phase_axis` puts a phase axis's ticks on multiples of 90°.
* :func:`decade_labels` labels the decades of log axes as plain text (``10⁻²``): the
  same look as matplotlib's default, without its mathtext layout, which dominates the
  drawing time of linveh's log-log figures.

Examples
--------
>>> unit_label("(rad/s^2)^2/Hz")
'(rad/s²)²/Hz'
>>> psd_unit("rad/s^2")
'(rad/s²)²/Hz'
>>> psd_unit("g")
'g²/Hz'
"""

from __future__ import annotations

import math
import re

__all__ = ["unit_label", "psd_unit", "phase_axis", "phase_step_deg", "decade_labels"]

_SUP = {"2": "²", "3": "³", "4": "⁴", "-1": "⁻¹", "-2": "⁻²"}


def unit_label(unit: str) -> str:
    """The figure notation of a unit string: ``^2`` -> ``²`` (also ``**2``, ``^3``, ``^-1``, ``^-2``).

    Parameters
    ----------
    unit : str
        Unit as carried by linveh's data (``"g^2/Hz"``, ``"rad/s^2"``, ...); already
        formatted strings pass unchanged.

    Returns
    -------
    str
    """
    if not isinstance(unit, str):
        raise ValueError(f"unit: expected a str, got {type(unit).__name__}")
    return re.sub(r"(?:\^|\*\*)(-?\d)", lambda m: _SUP.get(m.group(1), "^" + m.group(1)), unit)


def psd_unit(channel_unit: str) -> str:
    """One-sided PSD unit (per Hz) of a channel in ``channel_unit``, figure notation.

    A single-symbol unit is squared without parentheses (``g`` -> ``g²/Hz``),
    a compound one with them (``rad/s^2`` -> ``(rad/s²)²/Hz``).
    """
    u = unit_label(channel_unit)
    return (f"({u})²/Hz" if any(c in u for c in "/*· ") else f"{u}²/Hz")


def phase_step_deg(span_deg: float, max_ticks: int = 7) -> float:
    """Tick spacing (deg, a multiple of 90) giving at most ``max_ticks`` ticks over ``span_deg``."""
    span = abs(float(span_deg))
    if not math.isfinite(span) or span <= 0:
        return 90.0
    return 90.0 * max(1, math.ceil(span / (90.0 * max(1, max_ticks - 1))))


def phase_axis(ax, label="phase (deg)", max_ticks=7, fontsize=None):
    """Ticks of a phase axis (deg) on multiples of 90°, limits widened to the enclosing multiples.

    Call after the phase curves are drawn. Returns the tick spacing (deg).
    """
    from matplotlib.ticker import MultipleLocator
    lo, hi = ax.get_ylim()
    step = phase_step_deg(hi - lo, max_ticks)
    lo_t, hi_t = step * math.floor(lo / step + 1e-9), step * math.ceil(hi / step - 1e-9)
    if hi_t <= lo_t:
        lo_t, hi_t = lo_t - step, hi_t + step
    ax.set_ylim(lo_t, hi_t)
    ax.yaxis.set_major_locator(MultipleLocator(step))
    ax.set_ylabel(label, fontsize=fontsize)
    return step


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _decade_text(value, _pos=None):
    if not (value > 0 and math.isfinite(value)):
        return ""
    e = math.log10(value)
    if abs(e - round(e)) > 1e-9:
        return ""
    return "10" + str(int(round(e))).translate(_SUPERSCRIPT)


def decade_labels(ax, axis="both"):
    """Label the log-scaled axes of ``ax`` at the decades only, as plain text (``10⁻²``, ``10¹``).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    axis : {"x", "y", "both"}
        Only axes with a log scale are changed.
    """
    from matplotlib.ticker import FuncFormatter, NullFormatter
    if axis not in ("x", "y", "both"):
        raise ValueError(f"axis: expected 'x', 'y' or 'both', got {axis!r}")
    for name in ("x", "y") if axis == "both" else (axis,):
        a = getattr(ax, f"{name}axis")
        if a.get_scale() == "log":
            a.set_major_formatter(FuncFormatter(_decade_text))
            a.set_minor_formatter(NullFormatter())
