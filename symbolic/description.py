"""A vehicle description (:mod:`linveh.vehicles.description`) as a :class:`symbolic.elements.System`.

:func:`build_system` makes the same :class:`~symbolic.elements.System` calls, in the same
order, as a hand-written builder such as ``symbolic/truck.py`` would: one ``coord`` per
coordinate, one ``body`` per body, one ``spring_damper`` per suspension, one ``tire`` per
tire and one ``output`` per output. Expressions arrive as the description's parsed trees
(names, numbers, + - * /), never as text for sympy to parse.

Symbols: a parameter whose description bound is ``min >= 0`` (or ``positive = true``) is a
positive sympy symbol, as in ``symbolic/truck.py``; other parameters are real. Numbers are
exact: integers stay integers, decimals become the rational of their decimal text (``0.35``
is 7/20), so the generated code evaluates them to the nearest double.

Outputs: a coordinate output is ``scale * d2(coordinate)/dt2``; a point output is the
acceleration of the body point ``body.point(x_in, y_in)``; unit ``"g"`` multiplies the scale
by ``1/g``.
"""

from __future__ import annotations

import sympy as sp

from linveh.vehicles.expressions import fold

from .elements import G_SYMBOL, System

__all__ = ["build_system", "derive", "parameter_symbols", "to_sympy"]


def parameter_symbols(desc) -> dict:
    """``name -> sympy.Symbol`` of the description's parameters, plus ``g``."""
    syms = {}
    for p in desc.parameters:
        if p.positive or p.min >= 0:
            syms[p.name] = sp.Symbol(p.name, positive=True)
        else:
            syms[p.name] = sp.Symbol(p.name, real=True)
    syms["g"] = G_SYMBOL
    return syms


def _number(text):
    """Exact sympy number of a decimal literal (the parser admits ``[0-9]``, ``.`` and an exponent only)."""
    if text.isascii() and text.isdigit():
        return sp.Integer(int(text))
    return sp.Rational(text)


def to_sympy(expr, names):
    """The sympy expression of a parsed :class:`~linveh.vehicles.description.Expr` (``names``: symbols)."""
    return fold(expr.tree, _number, names.__getitem__)


def build_system(desc):
    """The :class:`System` of a description (not derived) and its bodies ``{name: Body}``."""
    names = parameter_symbols(desc)
    s = System(desc.name)
    for c in desc.coordinates:
        names[c.name] = s.coord(c.name, c.unit)
    ex = lambda e: to_sympy(e, names)   # noqa: E731
    bodies = {}
    for b in desc.bodies:
        kw = {}
        for k in ("z", "pitch", "roll", "I_pitch", "I_roll"):
            e = getattr(b, k)
            if not e.is_zero:
                kw[k] = ex(e)
        bodies[b.name] = s.body(b.name, ex(b.mass), **kw)

    def point(a):
        return bodies[a.body].point(ex(a.x_in), ex(a.y_in))

    for e in desc.suspensions:
        s.spring_damper(e.name, ex(e.k), ex(e.c), wheel_side=point(e.wheel_side), body_side=point(e.body_side))
    track_y = {t.name: t.y_in for t in desc.tracks}
    for t in desc.tires:
        y = ex(track_y[t.track])
        y_att = y if t.y_in is None else ex(t.y_in)
        s.tire(t.name, ex(t.k), ex(t.c), bodies[t.body].point(ex(t.x_in), y_att), x=ex(t.x_behind_front_in), y=y)
    for o in desc.outputs:
        expr = names[o.coordinate] if o.coordinate is not None else point(o.point)
        scale = sp.Integer(1) if o.scale is None else ex(o.scale)
        if o.unit == "g":
            scale = scale / G_SYMBOL
        s.output(o.name, expr, o.unit, scale)
    return s, bodies


def derive(desc):
    """Derived matrices (:class:`symbolic.elements.Derived`) of a description."""
    return build_system(desc)[0].derive()
