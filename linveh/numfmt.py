"""Numbers as linveh writes them into files people read and commit: a stated precision, no noise.

Every number of ``linveh report`` (table CSVs and their Markdown, the section text, the key findings,
the diagnosis words the report quotes) is written by :func:`format_number`, so that the committed
report does not depend on the last bits of a float: another CPU or BLAS kernel changes results by a
few ulps (relative 1e-16 to 1e-13 for direct linear algebra, up to ~1e-10 for event-driven
simulations), which a stated number of significant digits absorbs. Two rules on top of the rounding:

* round-off noise, ``|x| < resolution`` (a quantity that is zero in exact arithmetic, such as the change
  of an RMS that does not change, or a fitted parameter sitting at its bound 0), is written as ``0``;
* negative zero, and a value that rounds to zero (``-1e-17`` with ``.3f``), is written like ``0.0``
  (no minus sign), so ``+0.000`` never turns into ``-0.000`` on another machine.

:func:`num` wraps a value for f-strings: ``f"{num(x):+.3f}"`` formats through :func:`format_number`.
"""

from __future__ import annotations

import math
import numbers

__all__ = ["format_number", "num", "Num", "column_resolution", "REL_NOISE"]

#: Default noise floor of a table column, relative to the column's largest magnitude: cells smaller than
#: ``REL_NOISE * max|column|`` are round-off (double precision leaves ~1e-16 relative; the report's
#: quantities lose at most a few decades to cancellation and sqrt, e.g. ``-2.2e-14`` % for an unchanged
#: RMS), so nothing physical in a column lives 9 decades below its largest entry.
REL_NOISE = 1e-9


def format_number(x, spec=".4g", resolution=0.0) -> str:
    """``x`` formatted with the format spec ``spec``, with round-off noise and negative zero written as 0.

    Parameters
    ----------
    x : real number (int, float, numpy scalar)
        The value. NaN is ``"nan"``, infinities ``"inf"`` / ``"-inf"``.
    spec : str
        A Python format spec for floats (``".4g"``: 4 significant digits; ``".2f"``: 2 decimals;
        ``"+.3f"``, ``".1%"``, ``".3e"``). The precision it states is the number's precision.
    resolution : float
        Absolute noise floor (same unit as ``x``): ``|x| < resolution`` is written as zero.

    Returns
    -------
    str
        The text; a value that is, or rounds to, zero is ``format(0.0, spec)`` (``"0"``, ``"0.00"``,
        ``"+0.000"``, ``"0%"``), never with a minus sign.
    """
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"format_number: expected a real number, got {type(x).__name__} {x!r}")
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if abs(x) < resolution:
        x = 0.0
    s = format(x, spec)
    return format(0.0, spec) if x == 0.0 or _is_zero_text(s) else s      # -0.0 and "-0.000" -> zero


def _is_zero_text(s: str) -> bool:
    """Whether the formatted number ``s`` shows zero (every digit of its mantissa is 0)."""
    mant = s.lower().split("e")[0]
    return not any(c in "123456789" for c in mant)


def column_resolution(values, rel=REL_NOISE) -> float:
    """The noise floor of a column of cells: ``rel`` times its largest finite magnitude (0 if none).

    Parameters
    ----------
    values : iterable
        The cells; non-numbers (str, None, bool) are ignored.
    rel : float
        Relative floor (default :data:`REL_NOISE`).
    """
    mags = [abs(float(v)) for v in values
            if isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(float(v))]
    return rel * max(mags) if mags else 0.0


class Num:
    """A number that formats through :func:`format_number` in f-strings: ``f"{Num(x, 1e-9):.2f}"``.

    Parameters
    ----------
    x : real number
    resolution : float
        Absolute noise floor (see :func:`format_number`).
    """

    __slots__ = ("x", "resolution")

    def __init__(self, x, resolution=0.0):
        self.x = x
        self.resolution = resolution

    def __format__(self, spec):
        return format_number(self.x, spec or ".4g", self.resolution)

    def __str__(self):
        return format_number(self.x, ".4g", self.resolution)


def num(x, resolution=0.0) -> Num:
    """``x`` wrapped for f-strings (:class:`Num`): ``f"{num(x):+.3f}"`` writes no ``-0.000``."""
    return Num(x, resolution)
