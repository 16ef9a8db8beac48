"""Argument checks shared by every linveh module (one place; no copies elsewhere).

Each check returns the cleaned value or raises :class:`ArgumentError` (a
``ValueError``) whose message starts with the argument's name and says what was
expected, e.g. ``"spacing_ft: expected a positive finite number (ft), got -1.0"``.
A value of the wrong type (a string, ``None``, a bool where a number belongs)
raises :class:`ArgumentTypeError`, which is both an ``ArgumentError`` and a
``TypeError``. Numbers in messages print as plain decimals (:func:`fmt`:
``28.22``, never ``np.float64(28.22)``).

Stated limits of the public API (checked where the arguments enter)
-------------------------------------------------------------------
``SPEED_MPH_LIMITS``
    Vehicle speeds, 0.1 to 200 mph.
``C_FT_LIMITS``
    Roughness coefficient C of P(Ω) = C·Ω⁻², 1e-9 to 1 ft (the seed's roads are
    1.4e-5 and 2.32e-4 ft; the top of ISO 8608 class H is about 0.017 ft).
``FREQ_HZ_LIMITS``
    Frequencies of predictions and shake tests, 1e-3 to 1e4 Hz.
``MAX_SAMPLES``
    Samples of one time-domain request (simulation steps, profile points, grid
    points), 2,000,000: larger requests are refused before any allocation.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["ArgumentError", "ArgumentTypeError", "fmt", "number", "positive", "in_range", "integer",
           "finite_1d", "positive_array", "speed_mph", "roughness_C", "choice", "options", "rng",
           "sample_count", "SPEED_MPH_LIMITS", "C_FT_LIMITS", "FREQ_HZ_LIMITS", "MAX_SAMPLES"]

#: Speeds accepted by the public API (mph).
SPEED_MPH_LIMITS = (0.1, 200.0)
#: Roughness coefficients C accepted by the public API (ft).
C_FT_LIMITS = (1e-9, 1.0)
#: Frequencies accepted by predictions and shake tests (Hz).
FREQ_HZ_LIMITS = (1e-3, 1e4)
#: Largest number of samples of one request (time steps, profile points, grid points).
MAX_SAMPLES = 2_000_000


class ArgumentError(ValueError):
    """A bad argument of a linveh function; the message starts with the argument's name."""


class ArgumentTypeError(ArgumentError, TypeError):
    """An argument of the wrong type (also a ``TypeError``)."""


def fmt(x, limit=60) -> str:
    """Plain text of a value for an error message: numbers as plain decimals.

    ``np.float64(28.22)`` -> ``"28.22"``, ``np.int64(3)`` -> ``"3"``, arrays and
    lists -> ``"[1.0, 2.0, ...]"`` (first six values), strings quoted, other
    objects by their type name; at most ``limit`` characters.
    """
    if isinstance(x, (bool, np.bool_)):
        s = str(bool(x))
    elif isinstance(x, (numbers.Integral, np.integer)):
        s = str(int(x))
    elif isinstance(x, (numbers.Real, np.floating)):
        s = repr(float(x))
    elif isinstance(x, (numbers.Complex, np.complexfloating)):
        s = str(complex(x))
    elif isinstance(x, (str, bytes)):
        s = repr(x)
    elif isinstance(x, np.ndarray) and x.ndim == 0:
        return fmt(x[()], limit)
    elif isinstance(x, (list, tuple, np.ndarray)):
        items = list(np.ravel(x)) if isinstance(x, np.ndarray) else list(x)
        inner = ", ".join(fmt(v, 20) for v in items[:6]) + (", ..." if len(items) > 6 else "")
        s = f"[{inner}]"
    elif x is None:
        s = "None"
    elif isinstance(x, dict):
        s = "a dict with keys " + fmt([str(k) for k in x], limit)
    else:
        s = f"a {type(x).__name__}"
    return s if len(s) <= limit else s[:limit - 3] + "..."


def _unit(unit):
    return f" ({unit})" if unit else ""


def number(value, name, unit="", lo=-math.inf, hi=math.inf, lo_open=False, hi_open=False,
           what="a number"):
    """``float(value)`` of a finite real number within [lo, hi] (ends open on request).

    Parameters
    ----------
    value : number
        The argument: a Python or numpy real number (not a bool, string or array).
    name : str
        Argument name used in the message.
    unit : str
        Unit shown in the message (e.g. ``"ft"``, ``"mph"``).
    lo, hi : float
        Limits (inclusive unless ``lo_open`` / ``hi_open``).
    what : str
        What is expected, for the message (``"a speed"``).

    Raises
    ------
    ArgumentTypeError
        Not a real number (bool, str, None, complex, array, other object).
    ArgumentError
        Not finite or outside the limits.
    """
    u = _unit(unit)
    if isinstance(value, (bool, np.bool_, str, bytes)) or value is None or np.ndim(value) != 0 \
            or isinstance(value, (complex, np.complexfloating)):
        raise ArgumentTypeError(f"{name}: expected {what}{u}, got {fmt(value)}")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentTypeError(f"{name}: expected {what}{u}, got {fmt(value)}") from None
    if not math.isfinite(v):
        raise ArgumentError(f"{name}: expected a finite number{u}, got {fmt(v)}")
    if v < lo or v > hi or (lo_open and v == lo) or (hi_open and v == hi):
        lo_s = "" if lo == -math.inf else f"{fmt(lo)} {'<' if lo_open else '<='} "
        hi_s = "" if hi == math.inf else f" {'<' if hi_open else '<='} {fmt(hi)}"
        raise ArgumentError(f"{name}: expected {lo_s}{name}{hi_s}{u}, got {fmt(v)}")
    return v


def positive(value, name, unit="", hi=math.inf):
    """``float(value)`` if it is a finite number > 0 (and <= ``hi``); else a named error.

    Parameters
    ----------
    value : number
        The argument.
    name : str
        Argument name used in the message.
    unit : str
        Unit shown in the message (e.g. ``"ft"``, ``"mph"``).
    hi : float
        Upper limit (inclusive).
    """
    u = _unit(unit)
    v = number(value, name, unit, what="a positive number")
    if not 0 < v <= hi:
        lim = "" if hi == math.inf else f" <= {fmt(hi)}"
        raise ArgumentError(f"{name}: expected a positive finite number{lim}{u}, got {fmt(v)}")
    return v


def in_range(value, name, limits, unit=""):
    """``float(value)`` within the inclusive ``limits = (lo, hi)``; else a named error."""
    return number(value, name, unit, lo=limits[0], hi=limits[1])


def integer(value, name, lo=-math.inf, hi=math.inf):
    """``int(value)`` of an integer (Python or numpy; not a bool or a float) within [lo, hi]."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise ArgumentTypeError(f"{name}: expected an integer, got {fmt(value)}")
    v = int(value)
    if v < lo or v > hi:
        raise ArgumentError(f"{name}: expected an integer in [{fmt(lo)}, {fmt(hi)}], got {v}")
    return v


def speed_mph(value, name="speed"):
    """A vehicle speed (mph) within :data:`SPEED_MPH_LIMITS`."""
    return number(value, name, "mph", *SPEED_MPH_LIMITS, what="a speed")


def roughness_C(value, name="C"):
    """A roughness coefficient C (ft) within :data:`C_FT_LIMITS`."""
    return number(value, name, "ft", *C_FT_LIMITS, what="a roughness coefficient")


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
    if isinstance(x, (str, bytes)) or x is None:
        raise ArgumentTypeError(f"{name}: expected a 1-D array of {what}, got {fmt(x)}")
    try:
        a = np.array(x, dtype=float) if copy else np.asarray(x, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ArgumentTypeError(f"{name}: expected a 1-D array of {what} ({exc})") from None
    if a.ndim != 1:
        raise ArgumentError(f"{name}: expected a 1-D array of {what}, got shape {a.shape}")
    if a.size < min_len:
        raise ArgumentError(f"{name}: expected at least {min_len} samples, got {a.size}")
    bad = ~np.isfinite(a)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ArgumentError(f"{name}: expected finite {what}, got {fmt(a[i])} at index {i} "
                            f"({int(bad.sum())} non-finite in total)")
    return a


def positive_array(x, name, unit="", limits=(0.0, math.inf), max_size=MAX_SAMPLES, what="numbers",
                   lo_open=None):
    """``x`` (a number or an array of numbers) as a float array, every value in ``limits``.

    The lower limit is exclusive when it is 0 (values must be > 0) unless ``lo_open=False``,
    else inclusive (``lo_open=True`` makes it exclusive); the upper limit is inclusive. Bools, strings, None, complex and object arrays are
    refused (:class:`ArgumentTypeError`); so are empty arrays and more than
    ``max_size`` values.

    Returns
    -------
    ndarray
        ``np.asarray(x, float)`` (any shape; 0-d for a number).
    """
    lo, hi = limits
    lo_open = (lo == 0) if lo_open is None else lo_open
    if type(x) is float and (lo < x if lo_open else lo <= x) and x <= hi and x != math.inf:    # fast path
        return np.asarray(x)
    u = _unit(unit)
    expect = f"a number or array of {what} {'>' if lo_open else '>='} {fmt(lo)}" + \
             ("" if hi == math.inf else f" and <= {fmt(hi)}") + u
    if isinstance(x, (bool, np.bool_, str, bytes)) or x is None:
        raise ArgumentTypeError(f"{name}: expected {expect}, got {fmt(x)}")
    try:
        raw = np.asarray(x)
        if raw.dtype.kind not in "iuf":
            raise TypeError
        a = raw.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentTypeError(f"{name}: expected {expect}, got {fmt(x)}") from None
    if a.size == 0:
        raise ArgumentError(f"{name}: expected {expect}, got an empty array")
    if a.size > max_size:
        raise ArgumentError(f"{name}: expected at most {max_size} values, got {a.size}")
    ok = np.isfinite(a) & (a > lo if lo_open else a >= lo) & (a <= hi)
    if not ok.all():
        i = int(np.flatnonzero(~ok.ravel())[0])
        where = "" if a.ndim == 0 else f" at index {i}"
        raise ArgumentError(f"{name}: expected {expect}, got {fmt(a.ravel()[i])}{where}")
    return a


def choice(value, name, choices):
    """``value`` if it is one of ``choices`` (compared as strings); else a named error."""
    if not isinstance(value, str) or value not in choices:
        raise ArgumentError(f"{name}: expected one of {', '.join(map(repr, choices))}, got {fmt(value)}")
    return value


def options(d, name, known, required=()):
    """A dict option (``bump_stop``, a soil dict...) with only ``known`` keys and every ``required`` one.

    Returns
    -------
    dict
        A shallow copy of ``d``.
    """
    if not isinstance(d, dict):
        raise ArgumentTypeError(f"{name}: expected a dict with keys {', '.join(known)}, got {fmt(d)}")
    unknown = [k for k in d if k not in known]
    if unknown:
        raise ArgumentError(f"{name}: unknown key(s) {', '.join(map(repr, map(str, unknown)))}; "
                            f"known: {', '.join(known)}")
    missing = [k for k in required if k not in d]
    if missing:
        raise ArgumentError(f"{name}: missing key(s) {', '.join(missing)} (needs {', '.join(required)})")
    return dict(d)


def rng(seed, name="seed"):
    """A ``numpy.random.Generator`` from a seed as numpy accepts it.

    ``None`` (fresh entropy), a non-negative integer, a sequence of them, a
    ``SeedSequence``, a ``BitGenerator`` or a ``Generator`` (returned as is).
    Bools, floats and strings are refused with a named error.
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (bool, np.bool_, float, np.floating, str, bytes)):
        raise ArgumentTypeError(f"{name}: expected None, a non-negative integer, a sequence of them, a "
                                f"SeedSequence or a numpy Generator, got {fmt(seed)}")
    try:
        return np.random.default_rng(seed)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ArgumentTypeError(f"{name}: expected None, a non-negative integer, a sequence of them, a "
                                f"SeedSequence or a numpy Generator, got {fmt(seed)} ({exc})") from None


def sample_count(n, name, what="samples", limit=MAX_SAMPLES):
    """``int(n)`` if ``n`` samples are at most ``limit``; else a named error (before allocating)."""
    if not (n <= limit):
        count = f"{float(n):,.0f}" if n < 1e18 else f"{float(n):.3g}"
        raise ArgumentError(f"{name}: the request needs {count} {what}, "
                            f"more than the limit of {limit:,}")
    return int(n)
