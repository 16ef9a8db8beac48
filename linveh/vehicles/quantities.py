"""Units in vehicle descriptions: the dimension of an expression, and geometry keys in SI or inches.

Every parameter carries a unit (:func:`linveh.units.to_internal`), so every name of an expression
has dimensions (mass, length, time exponents; angles are dimensionless): parameters by their unit,
coordinates by theirs (``in`` a length, ``rad`` an angle) and ``g`` an acceleration. An expression
then has a dimension, checked against the key it is written under (a mass, a stiffness, a length,
...). Numbers in an expression are plain factors (``2*k``, ``1 / hitch_arm``); an expression that
is only a number is in the key's unit (``x_in = 12`` is 12 in, ``x_m = 0.3`` is 0.3 m). A plain
number added to a dimensioned term (``a + 10``) is refused: its unit would be a guess.
"""

from __future__ import annotations

from ..units import DIMENSIONLESS, kind

__all__ = ["DimensionError", "dimensions", "LENGTH_SUFFIXES", "length_keys"]

#: Unit suffixes of geometry keys (``x_in``, ``x_mm``, ``x_m``, ...).
LENGTH_SUFFIXES = ("in", "ft", "mm", "cm", "m")


class DimensionError(ValueError):
    """An expression whose terms do not share a dimension; the message continues the expression."""


def length_keys(base) -> tuple:
    """The keys a length ``base`` may be written under: ``x_in, x_ft, x_mm, x_cm, x_m``."""
    return tuple(f"{base}_{u}" for u in LENGTH_SUFFIXES)


def dimensions(tree, name_dims):
    """Dimensions of an expression tree, or None if it is a plain number (no names).

    Parameters
    ----------
    tree : tuple
        :attr:`linveh.vehicles.expressions.Expr.tree`.
    name_dims : dict
        Name -> dimensions (mass, length, time exponents).

    Raises
    ------
    DimensionError
        A sum of terms of different dimensions, or a plain number added to a dimensioned term.
    """
    op = tree[0]
    if op == "num":
        return None
    if op == "name":
        return tuple(name_dims[tree[1]])
    if op == "neg":
        return dimensions(tree[1], name_dims)
    a, b = dimensions(tree[1], name_dims), dimensions(tree[2], name_dims)
    if op in "*/":
        if a is None and b is None:
            return None
        a, b = a or DIMENSIONLESS, b or DIMENSIONLESS
        return tuple(x + y if op == "*" else x - y for x, y in zip(a, b))
    if a is None and b is None:
        return None
    if a is None or b is None:
        d = a if b is None else b
        if d == DIMENSIONLESS:
            return d
        raise DimensionError(f"adds a plain number to {kind(d)} (the number's unit would be a guess: make it a "
                             f"parameter with its unit)")
    if a != b:
        raise DimensionError(f"{'adds' if op == '+' else 'subtracts'} {kind(a)} and {kind(b)}")
    return a
