"""Channel columns of ride and psd files in any unit of their kind: ``<channel>_<unit suffix>``.

A channel's own column is ``<channel>_g``, ``<channel>_rad_s2`` or ``<channel>_in_s2`` by the
channel's unit (:meth:`linveh.vehicles.Vehicle.channel_column`). The same channel may be written
in another unit of its kind, and is then converted to the channel's unit on reading:

* a linear acceleration (a channel in g or in/s²): ``_g``, ``_m_s2``, ``_in_s2``, ``_ft_s2``,
  ``_mm_s2`` (any length over s²);
* an angular acceleration (a channel in rad/s²): ``_rad_s2``, ``_deg_s2``.

The suffix is read as a unit: its first word is the numerator, each later word ``<unit><power>``
a denominator (``m_s2`` = m/s², ``deg_s2`` = deg/s²); the unit is then read by
:func:`linveh.units.to_internal` (pint, only for a suffix that is not linveh's own). A column of
the wrong kind (``bounce_rad_s2``, ``pitch_m_s2``) or an unknown unit is a
:class:`~linveh.io.csvread.MeasurementError` naming the file, the column and what was expected;
it is never read as the channel's unit. One channel in two columns (``bounce_g`` and
``bounce_m_s2``) is refused as well.

**Which g.** A column in g is in linveh's g, 386.09 in/s² (:data:`linveh.units.G_IN_S2`, the
seed's value), the g of every linveh output: a column in m/s² is divided by
386.09 × 0.0254 = 9.806686 m/s² (not the standard 9.80665), so that a measured acceleration
and the model's (computed in in/s², reported in linveh's g) are compared in one unit; the two
g differ by 3.7 ppm. A PSD column is in unit²/Hz: it is converted by the factor squared.
"""

from __future__ import annotations

import re

from linveh.units import UnitError, kind, to_internal

from .csvread import HEADER_ROW, Limit, MeasurementError

__all__ = ["suffix_unit", "ChannelColumns", "ALTERNATIVE_SUFFIXES"]

#: Suffixes named in messages, by the channel's unit (any unit of the kind is read).
ALTERNATIVE_SUFFIXES = {"g": ("g", "m_s2", "in_s2", "ft_s2"), "in/s^2": ("in_s2", "g", "m_s2", "ft_s2"),
                        "rad/s^2": ("rad_s2", "deg_s2")}
_WORD = re.compile(r"([A-Za-z]+)([0-9]?)\Z")


def suffix_unit(suffix) -> str:
    """The unit text of a column suffix: ``"m_s2"`` -> ``"m/s^2"``, ``"g"`` -> ``"g"``.

    Raises
    ------
    UnitError
        A suffix that is not ``<unit>[_<unit><power>]...``.
    """
    words = suffix.split("_")
    out = []
    for i, w in enumerate(words):
        m = _WORD.match(w)
        if m is None:
            raise UnitError(f"{suffix!r} is not a unit suffix (words of letters, each later one a "
                            f"denominator with its power: m_s2 = m/s^2)")
        name, power = m.group(1), m.group(2)
        if i == 0:
            out.append(name if not power else f"{name}^{power}")
        else:
            out.append(f"/{name}" + (f"^{power}" if power and power != "1" else ""))
    return "".join(out)


class ChannelColumns:
    """The :func:`~linveh.io.csvread.read_table` hook (``extra_columns``) of one file's channel columns.

    Parameters
    ----------
    label : str
        The file, for messages.
    units : dict
        Channel -> its unit (``"g"``, ``"rad/s^2"``, ``"in/s^2"``).
    columns : dict
        Channel -> its own column (``"bounce_g"``).
    limits : dict
        Own column -> :class:`~linveh.io.csvread.Limit` in the channel's unit.
    power : int
        1 for accelerations, 2 for PSDs (unit²/Hz).

    Attributes
    ----------
    factors : dict
        File column in another unit -> (channel, factor to the channel's unit).
    """

    def __init__(self, label, units, columns, limits, power=1):
        self.label, self.units, self.columns, self.limits, self.power = label, units, columns, limits, power
        self.factors = {}

    def channel_of(self, column):
        """(channel, suffix) of a column that starts with a channel's name and ``_``, else None."""
        hits = [c for c in self.units if column.startswith(c + "_") and len(column) > len(c) + 1]
        if not hits:
            return None
        c = max(hits, key=len)
        return c, column[len(c) + 1:]

    def _expected(self, c):
        alts = ", ".join(f"{c}_{s}" for s in ALTERNATIVE_SUFFIXES.get(self.units[c], ()))
        return f"expected {self.columns[c]} or the channel in another unit of its kind ({alts})"

    def __call__(self, column):
        hit = self.channel_of(column)
        if hit is None:
            return None
        c, suffix = hit
        unit = self.units[c]
        try:
            text = suffix_unit(suffix)
            f_from, d_from = to_internal(text)
            f_to, d_to = to_internal(unit)
        except UnitError as e:
            raise MeasurementError(f"unit suffix {suffix!r} of channel {c!r}: {e}; {self._expected(c)}",
                                   self.label, HEADER_ROW, column) from None
        if d_from != d_to:
            raise MeasurementError(f"{text} is {kind(d_from)}, but channel {c!r} is {kind(d_to)} ({unit}); "
                                   f"{self._expected(c)}", self.label, HEADER_ROW, column)
        factor = f_from / f_to
        self.factors[column] = (c, factor)
        lim = self.limits[self.columns[c]]
        scale = factor ** self.power
        shown = text if self.power == 1 else f"({text})^2/Hz"
        return Limit(lim.lo / scale, lim.hi / scale, shown, lim.reason)

    def channels(self, header, data):
        """Channel -> values in the channel's unit, from a file's ``header`` and ``data`` (converted
        columns multiplied by their factor, to the power); one channel in two columns is refused."""
        own = {col: c for c, col in self.columns.items()}
        out, source = {}, {}
        for col in header:
            if col in own:
                c, x = own[col], data[col]
            elif col in self.factors:
                c, f = self.factors[col]
                x = data[col] * f ** self.power
            else:
                continue
            if c in out:
                raise MeasurementError(f"channel {c!r} is also column {source[c]}; expected one column per "
                                       f"channel", self.label, HEADER_ROW, col)
            out[c], source[c] = x, col
        return {c: out[c] for c in self.columns if c in out}
