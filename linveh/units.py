"""Unit constants shared by every linveh module.

Conventions (see the seed, NASA CR-1399, and ``shared/REFERENCE.md``):

* profiles and the roughness coefficient ``C`` are in **feet**;
* vehicle data are in **inches, pounds and seconds** (masses in lb·s²/in);
* speeds are given by users in **mph**;
* linear accelerations are reported in **g**, angular ones in **rad/s²**.
"""

import re
import sys

#: Standard gravity, in/s².
G_IN_S2 = 386.09
#: Inches per foot.
IN_PER_FT = 12.0
#: ft/s per mph (exactly 5280/3600).
FT_S_PER_MPH = 5280.0 / 3600.0


def mph_to_ft_s(speed_mph):
    """Speed in mph -> ft/s."""
    return speed_mph * FT_S_PER_MPH


def mph_to_in_s(speed_mph):
    """Speed in mph -> in/s."""
    return speed_mph * FT_S_PER_MPH * IN_PER_FT


# --------------------------------------------------------------------------- unit expressions (pint, lazily)
# What a user writes as a unit ("kg", "N*s/m", "lb*s^2/in", "m/s^2") is read with pint, imported and its
# registry built only the first time a unit outside linveh's own spellings (_INTERNAL) is met: pint costs
# ~0.3 s to import and ~0.3 s to build a registry, and neither `import linveh` nor the shipped vehicles
# (written in linveh's units) need it.

#: Metres per inch (exact: the international inch).
M_PER_IN = 0.0254
#: linveh's g in m/s² (386.09 in/s² × 0.0254 m/in = 9.806686 m/s²; the standard g is 9.80665 m/s²).
G_M_S2 = G_IN_S2 * M_PER_IN

#: Dimensions are exponents of (mass, length, time). linveh's internal units are in, lbf, s and rad, so a
#: quantity of dimensions (a, b, c) is held in lbf^a·in^(b-a)·s^(c+2a) (a mass in lbf·s²/in). Angles are
#: dimensionless (rad = m/m, as in SI): an angle in deg is converted to rad, a plain number stays as is.
MASS = (1, 0, 0)
INERTIA = (1, 2, 0)
STIFFNESS = (1, 0, -2)
DAMPING = (1, 0, -1)
LENGTH = (0, 1, 0)
FORCE = (1, 1, -2)
ACCELERATION = (0, 1, -2)
ANGULAR_ACCELERATION = (0, 0, -2)
DIMENSIONLESS = (0, 0, 0)

# dims -> (what it is, linveh's spelling of its internal unit, units a user may write)
_KINDS = {
    MASS: ("a mass", "lb*s^2/in", "kg, slug, lbm or lb*s^2/in"),
    INERTIA: ("an inertia (mass*length^2)", "lb*s^2*in", "kg*m^2, slug*ft^2 or lb*s^2*in"),
    STIFFNESS: ("a stiffness (force/length)", "lb/in", "N/m, kN/m, N/mm or lb/in"),
    DAMPING: ("a damping (force*time/length)", "lb*s/in", "N*s/m, kN*s/m or lb*s/in"),
    LENGTH: ("a length", "in", "m, mm, ft or in"),
    FORCE: ("a force", "lb", "N, kN or lb"),
    ACCELERATION: ("a linear acceleration", "in/s^2", "m/s^2, g or in/s^2"),
    ANGULAR_ACCELERATION: ("an angular acceleration", "rad/s^2", "rad/s^2 or deg/s^2"),
    DIMENSIONLESS: ("an angle or a plain number", "", "rad, deg, or no unit"),
    (0, 0, 1): ("a time", "s", "s or ms"),
    (0, 0, -1): ("a frequency (1/time)", "1/s", "Hz or 1/s"),
    (0, -1, 0): ("1/length", "1/in", "1/m or 1/in"),
    (0, 1, -1): ("a speed", "in/s", "m/s, mph or in/s"),
}
# linveh's own spellings: read without pint (tests/test_units.py checks each against pint)
_INTERNAL = {"": (1.0, DIMENSIONLESS), "1": (1.0, DIMENSIONLESS), "rad": (1.0, DIMENSIONLESS),
             "in": (1.0, LENGTH), "s": (1.0, (0, 0, 1)), "lb": (1.0, FORCE), "lbf": (1.0, FORCE),
             "lb/in": (1.0, STIFFNESS), "lbf/in": (1.0, STIFFNESS), "lb*s/in": (1.0, DAMPING),
             "lbf*s/in": (1.0, DAMPING), "lb*s^2/in": (1.0, MASS), "lbf*s^2/in": (1.0, MASS),
             "lb*s^2*in": (1.0, INERTIA), "lbf*s^2*in": (1.0, INERTIA), "in/s^2": (1.0, ACCELERATION),
             "rad/s^2": (1.0, ANGULAR_ACCELERATION), "g": (G_IN_S2, ACCELERATION)}
# words read differently from pint: lb (and pound) is pound-force, as in the seed; lbm is pound-mass;
# g is linveh's standard gravity (386.09 in/s^2), not the gram (write gram)
_WORDS = {"lb": "lbf", "lbs": "lbf", "pound": "lbf", "pounds": "lbf", "lbm": "avoirdupois_pound",
          "g": "linveh_g"}
_WORD_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_UNIT_CHARS = re.compile(r"[A-Za-z0-9_*/^().\s-]*\Z")
#: Longest unit text read (characters).
MAX_UNIT_CHARS = 60
_PINT_DIMS = {"[mass]": 0, "[length]": 1, "[time]": 2}
_PRINTED = str.maketrans({"²": "^2", "³": "^3", "·": "*", "⋅": "*", "µ": "u", "μ": "u"})
_SUFFIX_WORD = re.compile(r"([A-Za-z]+)([0-9]?)\Z")


class UnitError(ValueError):
    """A unit that cannot be read, or of the wrong kind; the message says what was expected."""


def kind(dims) -> str:
    """What a quantity of ``dims`` (mass, length, time exponents) is, in words: ``"a mass"``."""
    k = _KINDS.get(tuple(dims))
    if k is not None:
        return k[0]
    parts = [f"[{n}]^{e}" if e != 1 else f"[{n}]" for n, e in zip(("mass", "length", "time"), dims) if e]
    return "a quantity of dimension " + "*".join(parts)


def unit_examples(dims) -> str:
    """Units a user may write for ``dims``: ``"kg, slug, lbm or lb*s^2/in"``."""
    k = _KINDS.get(tuple(dims))
    return k[2] if k is not None else internal_unit(dims)


def internal_unit(dims) -> str:
    """linveh's unit of a quantity of ``dims``: ``"lb*s^2/in"`` for a mass (lb = pound-force)."""
    k = _KINDS.get(tuple(dims))
    if k is not None:
        return k[1]
    a, b, c = dims
    parts = [(u, e) for u, e in (("lb", a), ("in", b - a), ("s", c + 2 * a)) if e]
    num = "*".join(u if e == 1 else f"{u}^{e}" for u, e in parts if e > 0) or "1"
    den = "*".join(u if e == -1 else f"{u}^{-e}" for u, e in parts if e < 0)
    return num + (f"/({den})" if "*" in den else f"/{den}" if den else "")


def _import_pint():
    """pint, imported without its dask support.

    pint imports dask whenever dask is installed (``find_spec("dask")``); linveh hands pint no dask
    arrays, and dask more than doubles pint's import (measured 0.9-1.7 s with it, 0.4-0.5 s without,
    2 cores at load 8). While pint is imported, ``sys.modules["dask"]`` is None (find_spec then
    answers "not installed"); the entry is removed right after, so a later ``import dask`` works.
    A process that has imported dask already is left as it is.
    """
    blocked = "dask" not in sys.modules
    if blocked:
        sys.modules["dask"] = None
    try:
        import pint
    finally:
        if blocked and "dask" in sys.modules and sys.modules["dask"] is None:
            del sys.modules["dask"]
    return pint


def pint_registry():
    """The one pint registry of this process, with linveh's g (built on first use: ~0.6 s)."""
    global _REGISTRY
    if _REGISTRY is None:
        pint = _import_pint()    # heavy (see _import_pint; the registry ~0.6 s more): only when a unit needs it
        reg = pint.UnitRegistry()
        reg.define(f"linveh_g = {G_IN_S2!r} * inch / second ** 2")
        _REGISTRY = reg
    return _REGISTRY


_REGISTRY = None


def to_internal(unit, use_pint=False):
    """``(factor, dims)`` of a unit text: a value in ``unit`` times ``factor`` is in linveh's unit of
    ``dims`` (:func:`internal_unit`).

    Units are pint expressions (``kg``, ``N*s/m``, ``kg*m^2``, ``mm``, ``deg``, ``slug``, ``lbf/in``),
    with three linveh readings: ``lb`` (and ``pound``) is **pound-force**, as in the seed (a mass is
    ``lb*s^2/in``; pound-mass is ``lbm``, 1 lbm = 1/386.0886 lb*s^2/in, by the standard g of its
    definition); ``g`` is linveh's standard gravity 386.09 in/s^2 (the gram is ``gram``); angles are
    dimensionless, deg converted to rad; ``²``, ``³`` and ``·`` as data loggers print them
    (``m/s²``) are read as ``^2``, ``^3`` and ``*``. linveh's own spellings (``lb*s^2/in``, ``lb/in``, ``in``, ...)
    are read without importing pint (``use_pint=True`` reads them with pint too).

    Raises
    ------
    UnitError
        An unknown unit, a bad expression, a scale factor (``2*kg``) or a unit that is not made of
        mass, length, time and angle (temperature, current, ...).
    """
    if not isinstance(unit, str):
        raise UnitError(f"expected a unit (text such as \"kg\" or \"N/m\"), got {unit!r}")
    text = unit.strip()
    if not use_pint:
        hit = _INTERNAL.get(text.replace(" ", ""))
        if hit is not None:
            return hit
    if len(text) > MAX_UNIT_CHARS:
        raise UnitError(f"a unit of more than {MAX_UNIT_CHARS} characters")
    text = text.translate(_PRINTED)          # m/s², N·s/m, as data loggers print them
    if not _UNIT_CHARS.match(text):
        bad = next(ch for ch in text if not _UNIT_CHARS.match(ch))
        raise UnitError(f"{unit!r} is not a unit expression (character {bad!r}; units are names, numbers "
                        f"as powers, * / ^ and parentheses, e.g. \"N*s/m\")")
    if "**" in text:
        text = text.replace("**", "^")
    reg = pint_registry()
    src = _WORD_RE.sub(lambda m: _WORDS.get(m.group(0), m.group(0)), text)
    try:
        u = reg.parse_units(src)
    except Exception as e:         # pint's parser raises its own errors, ValueError, TypeError, ...
        name = getattr(e, "unit_names", None) or getattr(e, "args", [None])[:1]
        if type(e).__name__ == "UndefinedUnitError":
            what = ", ".join(map(repr, name)) if isinstance(name, (list, tuple)) else repr(name)
            what = what.replace("'linveh_g'", "'g'").replace("'avoirdupois_pound'", "'lbm'")
            raise UnitError(f"unknown unit {what} in {unit!r}") from None
        if "scaling factor" in str(e):
            raise UnitError(f"{unit!r} has a number in it (write the number in the value)") from None
        raise UnitError(f"{unit!r} is not a unit expression") from None
    dims = [0, 0, 0]
    for d, e in u.dimensionality.items():
        if d not in _PINT_DIMS:
            raise UnitError(f"{unit!r} is not a mechanical unit (it has {d.strip('[]')}); expected units of "
                            f"mass, length, time and angle")
        dims[_PINT_DIMS[d]] = int(e) if float(e).is_integer() else e
    dims = tuple(dims)
    if not all(isinstance(x, int) for x in dims):
        raise UnitError(f"{unit!r} has fractional powers")
    target = _WORD_RE.sub(lambda m: _WORDS.get(m.group(0), m.group(0)), internal_unit(dims))
    try:
        factor = float(reg.Quantity(1.0, u).to(reg.parse_units(target)).magnitude)
    except Exception:              # logarithmic units (dB, ...), offsets
        raise UnitError(f"{unit!r} cannot be converted by a factor") from None
    if not (factor > 0 and factor < float("inf")):
        raise UnitError(f"{unit!r} cannot be converted by a positive factor")
    return factor, dims


def is_angle(unit) -> bool:
    """True if ``unit`` (a readable unit text) is made of angles alone (``rad``, ``deg``, ``deg^2``...)."""
    text = unit.strip()
    if text in ("rad", "deg"):
        return True
    if not text or text == "1" or text.replace(" ", "") in _INTERNAL:
        return False
    reg = pint_registry()
    src = _WORD_RE.sub(lambda m: _WORDS.get(m.group(0), m.group(0)), text.replace("**", "^"))
    root = reg.get_root_units(reg.parse_units(src))[1]
    names = {n for n, _ in reg.Quantity(1.0, root).unit_items()}
    return names == {"radian"}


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
        m = _SUFFIX_WORD.match(w)
        if m is None:
            raise UnitError(f"{suffix!r} is not a unit suffix (words of letters, each later one a "
                            f"denominator with its power: m_s2 = m/s^2)")
        name, power = m.group(1), m.group(2)
        if i == 0:
            out.append(name if not power else f"{name}^{power}")
        else:
            out.append(f"/{name}" + (f"^{power}" if power and power != "1" else ""))
    return "".join(out)


def conversion_factor(unit, to):
    """Factor from ``unit`` to ``to`` (both unit texts of :func:`to_internal`): ``value_to = value * factor``.

    Raises
    ------
    UnitError
        Either unit unreadable, or ``unit`` not of the kind of ``to`` (the message says both).
    """
    f1, d1 = to_internal(unit)
    f2, d2 = to_internal(to)
    if d1 != d2:
        raise UnitError(f"{unit!r} is {kind(d1)}; expected {kind(d2)} ({unit_examples(d2)})")
    return f1 / f2
