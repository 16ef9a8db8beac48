"""Argument checks shared by every linveh module.

Each check returns the cleaned value or raises ``ValueError`` whose message starts
with the argument's name and says what was expected, e.g.
``"spacing_ft: expected a positive finite number (ft), got -1.0"``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["positive", "finite_1d"]


def positive(value, name, unit=""):
    """``float(value)`` if it is a finite number > 0; else ``ValueError`` naming ``name``.

    Parameters
    ----------
    value : number
        The argument.
    name : str
        Argument name used in the message.
    unit : str
        Unit shown in the message (e.g. ``"ft"``, ``"mph"``).
    """
    u = f" ({unit})" if unit else ""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: expected a positive number{u}, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a positive number{u}, got {value!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name}: expected a positive finite number{u}, got {value!r}")
    return v


def finite_1d(x, name="x", min_len=2, what="values", copy=False):
    """``x`` as a 1-D float array of finite values with at least ``min_len`` samples.

    Parameters
    ----------
    x : array_like
        Samples (any unit).
    name : str
        Argument name used in the message.
    min_len : int
        Minimum number of samples.
    what : str
        What the samples are, for the message (``"heights in ft"``).
    copy : bool
        Always return a new array.
    """
    try:
        a = np.array(x, dtype=float) if copy else np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: expected a 1-D array of {what} ({exc})") from None
    if a.ndim != 1:
        raise ValueError(f"{name}: expected a 1-D array of {what}, got shape {a.shape}")
    if a.size < min_len:
        raise ValueError(f"{name}: expected at least {min_len} samples, got {a.size}")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}: expected finite {what}, got {a[i]!r} at index {i} "
                         f"({int(bad.sum())} non-finite in total)")
    return a
