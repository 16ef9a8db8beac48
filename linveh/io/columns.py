"""Columns of measurement-set CSVs in any unit of their kind: ``<channel>_<unit suffix>``, ``x_m``.

A channel's own column is ``<channel>_g``, ``<channel>_rad_s2`` or ``<channel>_in_s2`` by the
channel's unit (:meth:`linveh.vehicles.Vehicle.channel_column`). The same channel may be written
in another unit of its kind, and is then converted to the channel's unit on reading:

* a linear acceleration (a channel in g or in/s²): ``_g``, ``_m_s2``, ``_in_s2``, ``_ft_s2``,
  ``_mm_s2`` (any length over s²);
* an angular acceleration (a channel in rad/s²): ``_rad_s2``, ``_deg_s2``;
* a profile's distance and heights (``x_ft``, ``z_ft``, ``left_ft``, ...): ``_m``, ``_mm``,
  ``_in``, ``_ft`` (``x_m,z_mm``), converted to ft.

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

from linveh.units import UnitError, kind, suffix_unit, to_internal

from linveh.csvread import HEADER_ROW, Limit, MeasurementError

__all__ = ["suffix_unit", "UnitColumns", "ALTERNATIVE_SUFFIXES"]

#: Suffixes named in messages, by the channel's unit (any unit of the kind is read).
ALTERNATIVE_SUFFIXES = {"g": ("g", "m_s2", "in_s2", "ft_s2"), "in/s^2": ("in_s2", "g", "m_s2", "ft_s2"),
                        "rad/s^2": ("rad_s2", "deg_s2"), "ft": ("ft", "m", "mm", "in")}


class UnitColumns:
    """The :func:`~linveh.io.csvread.read_table` hook (``extra_columns``) of one file's columns in
    other units: a column ``<base>_<suffix>`` standing for an own column ``<base>_<own suffix>``.

    Parameters
    ----------
    label : str
        The file, for messages.
    columns : dict
        Own column -> (base, unit): ``{"bounce_g": ("bounce", "g"), "x_ft": ("x", "ft")}``.
    limits : dict
        Own column -> :class:`~linveh.io.csvread.Limit` in its unit.
    power : int
        1 for accelerations and lengths, 2 for PSDs (unit²/Hz).
    what : str
        What a base is, in messages (``"channel"``, ``"profile column"``).

    Attributes
    ----------
    factors : dict
        File column in another unit -> (own column, factor to the own column's unit).
    """

    def __init__(self, label, columns, limits, power=1, what="channel"):
        self.label, self.columns, self.limits, self.power, self.what = label, columns, limits, power, what
        self.own = {base: col for col, (base, _) in columns.items()}
        self.factors = {}

    def base_of(self, column):
        """(own column, suffix) of a column that starts with a base and ``_``, else None."""
        hits = [b for b in self.own if column.startswith(b + "_") and len(column) > len(b) + 1]
        if not hits:
            return None
        b = max(hits, key=len)
        return self.own[b], column[len(b) + 1:]

    def _expected(self, col):
        base, unit = self.columns[col]
        alts = ", ".join(f"{base}_{s}" for s in ALTERNATIVE_SUFFIXES.get(unit, ()))
        return f"expected {col} or the {self.what} in another unit of its kind ({alts})"

    def __call__(self, column):
        hit = self.base_of(column)
        if hit is None:
            return None
        col, suffix = hit
        base, unit = self.columns[col]
        try:
            text = suffix_unit(suffix)
            f_from, d_from = to_internal(text)
            f_to, d_to = to_internal(unit)
        except UnitError as e:
            raise MeasurementError(f"unit suffix {suffix!r} of {self.what} {base!r}: {e}; {self._expected(col)}",
                                   self.label, HEADER_ROW, column) from None
        if d_from != d_to:
            raise MeasurementError(f"{text} is {kind(d_from)}, but {self.what} {base!r} is {kind(d_to)} ({unit}); "
                                   f"{self._expected(col)}", self.label, HEADER_ROW, column)
        factor = f_from / f_to
        self.factors[column] = (col, factor)
        lim = self.limits[col]
        scale = factor ** self.power
        shown = text if self.power == 1 else f"({text})^2/Hz"
        return Limit(lim.lo / scale, lim.hi / scale, shown, lim.reason), col

    def values(self, header, data):
        """Own column -> values in its unit, from a file's ``header`` and ``data`` (a column in another
        unit multiplied by its factor, to the power); one quantity in two columns is refused."""
        out, source = {}, {}
        for col in header:
            if col in self.columns:
                own, x = col, data[col]
            elif col in self.factors:
                own, f = self.factors[col]
                x = data[col] * f ** self.power
            else:
                continue
            if own in out:
                raise MeasurementError(f"{self.what} {self.columns[own][0]!r} is also column {source[own]}; "
                                       f"expected one column per {self.what}", self.label, HEADER_ROW, col)
            out[own], source[own] = x, col
        return out
