"""Expressions of vehicle descriptions: names, numbers and ``+ - * / ( )``, parsed without ``eval``.

A recursive-descent parser turns the text into a small tree (``("num", "0.35")``,
``("name", "a")``, ``("neg", e)``, ``(op, e1, e2)``); nothing else is accepted (no calls,
attributes, indexing, powers, strings), so no text of a description ever reaches Python's or
sympy's parser. :class:`Expr` evaluates the tree with floats; :mod:`symbolic.description`
turns it into sympy.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from .._validate import ArgumentError, fmt

__all__ = ["Expr", "fold", "parse_expression", "ExpressionError", "MAX_EXPR_CHARS", "coordinate_degree", "is_finite"]

#: Longest expression (characters) and most tokens (names, numbers, operators) in one.
MAX_EXPR_CHARS = 2000
MAX_TOKENS = 400


class ExpressionError(ArgumentError):
    """A bad expression; the message starts with the place given to :func:`parse_expression`."""


_TOKEN_RE = re.compile(r"\s*(?:(?P<num>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
                       r"|(?P<op>[-+*/()]))")


class _ParseError(Exception):
    pass


def _tokens(text):
    pos, out = 0, []
    n = len(text)
    while pos < n:
        if text[pos:].strip() == "":
            break
        m = _TOKEN_RE.match(text, pos)
        if m is None or m.end() == pos:
            j = pos
            while j < n and text[j].isspace():
                j += 1
            raise _ParseError(f"character {text[j]!r} at position {j + 1} is not allowed (only names, numbers, "
                              f"+ - * / and parentheses)")
        kind = m.lastgroup
        out.append((kind, m.group(kind), m.start(kind)))
        if len(out) > MAX_TOKENS:
            raise _ParseError(f"more than {MAX_TOKENS} names, numbers and operators")
        pos = m.end()
    for (k1, v1, p1), (k2, v2, p2) in zip(out, out[1:]):
        if k1 == "op" and k2 == "op" and v1 == "*" and v2 == "*" and p2 == p1 + 1:
            raise _ParseError(f"'**' at position {p1 + 1} is not allowed (write products: a*a)")
    return out


def _parse(text):
    """Recursive-descent parse of ``text`` into a tuple tree: ("num", str) | ("name", str) |
    ("neg", e) | (op, e1, e2) with op in + - * /."""
    toks = _tokens(text)
    if not toks:
        raise _ParseError("empty expression")
    i = 0
    depth = 0

    def peek():
        return toks[i] if i < len(toks) else (None, None, len(text))

    def take():
        nonlocal i
        t = peek()
        i += 1
        return t

    def expr():
        nonlocal depth
        depth += 1
        if depth > 100:
            raise _ParseError("expression nested too deeply")
        left = term()
        while peek()[0] == "op" and peek()[1] in "+-":
            op = take()[1]
            left = (op, left, term())
        depth -= 1
        return left

    def term():
        left = unary()
        while peek()[0] == "op" and peek()[1] in "*/":
            op = take()[1]
            left = (op, left, unary())
        return left

    def unary():
        nonlocal depth
        k, v, p = peek()
        if k == "op" and v in "+-":
            take()
            depth += 1
            if depth > 100:
                raise _ParseError("expression nested too deeply")
            e = unary()
            depth -= 1
            return ("neg", e) if v == "-" else e
        return atom()

    def atom():
        k, v, p = take()
        if k == "num":
            return ("num", v)
        if k == "name":
            return ("name", v)
        if k == "op" and v == "(":
            e = expr()
            k2, v2, p2 = take()
            if not (k2 == "op" and v2 == ")"):
                raise _ParseError(f"missing ')' for the '(' at position {p + 1}")
            return e
        if k is None:
            raise _ParseError("unexpected end of the expression")
        raise _ParseError(f"unexpected {v!r} at position {p + 1}")

    tree = expr()
    if i != len(toks):
        k, v, p = toks[i]
        raise _ParseError(f"unexpected {v!r} at position {p + 1}")
    return tree


def _names(tree, acc=None):
    acc = set() if acc is None else acc
    if tree[0] == "name":
        acc.add(tree[1])
    elif tree[0] != "num":
        for t in tree[1:]:
            _names(t, acc)
    return acc


def fold(tree, number, name):
    """Value of a parsed expression tree: leaves ``number(text)`` and ``name(identifier)``, the operators
    ``+ - * /`` and unary minus applied as Python's (floats here, sympy objects in
    :func:`symbolic.description.to_sympy`)."""
    k = tree[0]
    if k == "num":
        return number(tree[1])
    if k == "name":
        return name(tree[1])
    if k == "neg":
        return -fold(tree[1], number, name)
    a, b = fold(tree[1], number, name), fold(tree[2], number, name)
    if k == "+":
        return a + b
    if k == "-":
        return a - b
    if k == "*":
        return a * b
    return a / b


def _evaluate(tree, values):
    return fold(tree, float, lambda n: float(values[n]))


def coordinate_degree(tree, coords):
    """Degree of ``tree`` in the coordinates; raises _ParseError when not linear (or divided by one)."""
    k = tree[0]
    if k == "num":
        return 0
    if k == "name":
        return 1 if tree[1] in coords else 0
    if k == "neg":
        return coordinate_degree(tree[1], coords)
    a, b = coordinate_degree(tree[1], coords), coordinate_degree(tree[2], coords)
    if k in "+-":
        return max(a, b)
    if k == "*":
        if a + b > 1:
            raise _ParseError("not linear in the coordinates (a product of coordinates)")
        return a + b
    if b:
        raise _ParseError("a coordinate in a denominator (expressions must be linear in the coordinates)")
    return a


@dataclass(frozen=True)
class Expr:
    """A parsed expression: ``source`` (the string or number as written) and its tree.

    ``names`` are the parameter and coordinate names it uses; :meth:`evaluate` computes it
    with Python floats (no sympy).
    """

    source: object
    tree: tuple = field(compare=False, repr=False)
    names: frozenset = field(compare=False, repr=False)

    def evaluate(self, values) -> float:
        """Value for ``values`` (name -> float); raises KeyError for a missing name."""
        return _evaluate(self.tree, values)

    @property
    def is_zero(self) -> bool:
        return self.tree[0] == "num" and float(self.tree[1]) == 0.0

    def __str__(self):
        return str(self.source)


def is_finite(value) -> bool:
    """Whether a number converts to a finite float (huge integers do not)."""
    try:
        return math.isfinite(float(value))
    except (OverflowError, ValueError, TypeError):
        return False


def parse_expression(value, where="expression") -> Expr:
    """Parse an expression (a str or a finite number) into an :class:`Expr`.

    Raises
    ------
    ExpressionError
        ``where`` followed by what is wrong.
    """
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise ExpressionError(f"{where}: expected an expression (a string such as \"a + b\") or a number, "
                                      f"got {fmt(value)}")
    if isinstance(value, (int, float)):
        if not is_finite(value):
            raise ExpressionError(f"{where}: expected a finite number, got {fmt(value)}")
        text = repr(value) if isinstance(value, float) else str(value)
        if value < 0:
            tree = ("neg", ("num", text[1:]))
        else:
            tree = ("num", text)
        if "inf" in text or "nan" in text:   # pragma: no cover - excluded above
            raise ExpressionError(f"{where}: expected a finite number, got {fmt(value)}")
        return Expr(value, tree, frozenset())
    if len(value) > MAX_EXPR_CHARS:
        raise ExpressionError(f"{where}: expression longer than {MAX_EXPR_CHARS} characters")
    try:
        tree = _parse(value)
    except _ParseError as e:
        raise ExpressionError(f"{where}: bad expression {fmt(value)}: {e}") from None
    return Expr(value, tree, frozenset(_names(tree)))
