"""Named, bounded parameters with units and sources (lmfit-like).

A :class:`Parameter` holds a value with its unit, where it came from (``source``,
e.g. ``"Table D-1"``), bounds and a ``vary`` flag for fitting. A
:class:`ParameterSet` is an ordered mapping of them that users copy with changes
(:meth:`ParameterSet.replace`) and save to / load from JSON.

Examples
--------
>>> from linveh.params import Parameter, ParameterSet
>>> ps = ParameterSet([Parameter("k_tire", 915.0, "lb/in", "Table D-3", min=0.0)])
>>> ps2 = ps.replace(k_tire=1000.0)
>>> ps2["k_tire"].value, ps["k_tire"].value
(1000.0, 915.0)
"""

from __future__ import annotations

import json
import math
import numbers
from dataclasses import dataclass, asdict, replace as _dc_replace
from pathlib import Path

import numpy as np

from ._validate import ArgumentError, ArgumentTypeError, fmt

__all__ = ["Parameter", "ParameterSet"]


@dataclass(frozen=True)
class Parameter:
    """One named physical parameter.

    Parameters
    ----------
    name : str
        Identifier, e.g. ``"k_tire"``.
    value : float
        Value in ``unit``.
    unit : str
        Unit, e.g. ``"lb/in"``, ``"lb*s^2/in"``, ``"in"``; ``""`` if dimensionless.
    source : str
        Where the value comes from (``"Table D-1"``, ``"choice: ..."``).
    min, max : float
        Bounds used when the parameter is fitted (default: unbounded).
    vary : bool
        Whether a fit may change it.
    description : str
        Plain-words meaning.
    """

    name: str
    value: float
    unit: str = ""
    source: str = ""
    min: float = -math.inf
    max: float = math.inf
    vary: bool = False
    description: str = ""

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ArgumentTypeError(f"Parameter name must be a non-empty string, got {fmt(self.name)}")
        v = self.value
        if type(v) is float or type(v) is int:       # the common case, checked cheaply
            pass
        elif isinstance(v, (bool, np.bool_, str, bytes)) or v is None or np.ndim(v) != 0 \
                or isinstance(v, (complex, np.complexfloating)):
            raise ArgumentTypeError(f"parameter {self.name!r}: value must be a real number "
                                    f"(in {self.unit or 'its unit'}), got {fmt(v)}")
        try:
            v = float(v)
        except (TypeError, ValueError, OverflowError):
            raise ArgumentTypeError(f"parameter {self.name!r}: value must be a number, got {fmt(self.value)}") \
                from None
        if not math.isfinite(v):
            raise ArgumentError(f"parameter {self.name!r}: value must be finite, got {fmt(v)}")
        object.__setattr__(self, "value", v)
        for b in ("min", "max"):
            bv = getattr(self, b)
            if type(bv) is float and bv == bv:
                continue
            if isinstance(bv, (bool, np.bool_)) or not isinstance(bv, (numbers.Real, np.floating, np.integer)) \
                    or math.isnan(bv):
                raise ArgumentTypeError(f"parameter {self.name!r}: {b} must be a number (or +-inf), got {fmt(bv)}")
            object.__setattr__(self, b, float(bv))
        if self.min > self.max:
            raise ArgumentError(f"parameter {self.name!r}: min {fmt(self.min)} > max {fmt(self.max)}")
        if not (self.min <= v <= self.max):
            raise ArgumentError(f"parameter {self.name!r}: value {fmt(v)} outside its bounds "
                                f"[{fmt(self.min)}, {fmt(self.max)}] {self.unit}".rstrip())


class ParameterSet:
    """An ordered, immutable-by-convention mapping ``name -> Parameter``.

    ``ps["name"]`` gives the :class:`Parameter`; ``ps.v.name`` or
    ``ps.value("name")`` its value. :meth:`replace` returns a changed copy.
    """

    def __init__(self, params=(), name: str = ""):
        self.name = name
        self._p: dict[str, Parameter] = {}
        for p in params:
            if not isinstance(p, Parameter):
                raise ArgumentTypeError(f"ParameterSet: expected Parameter items, got {fmt(p)}")
            if p.name in self._p:
                raise ValueError(f"duplicate parameter name {p.name!r}")
            self._p[p.name] = p

    # mapping protocol -------------------------------------------------------
    def __getitem__(self, key) -> Parameter:
        try:
            return self._p[key]
        except KeyError:
            raise KeyError(f"unknown parameter {key!r}; known: {', '.join(self._p)}") from None

    def __contains__(self, key):
        return key in self._p

    def __iter__(self):
        return iter(self._p)

    def __len__(self):
        return len(self._p)

    def keys(self):
        return self._p.keys()

    def items(self):
        return self._p.items()

    def value(self, key) -> float:
        """Value of parameter ``key`` (in its unit)."""
        return self[key].value

    def values(self) -> dict:
        """Plain ``{name: value}`` dictionary."""
        return {k: p.value for k, p in self._p.items()}

    @property
    def v(self):
        """Attribute access to values: ``ps.v.k_tire``."""
        return _ValueView(self)

    # changes ----------------------------------------------------------------
    def replace(self, **changes) -> "ParameterSet":
        """Copy with new values: ``ps.replace(k_tire=1000.0)``.

        A value may also be a :class:`Parameter` (replaces the whole entry) or a
        dict of Parameter fields (``{"value": 1.0, "vary": True}``).
        Unknown names raise ``ValueError``.
        """
        new = dict(self._p)
        for k, ch in changes.items():
            if k not in new:
                raise ArgumentError(f"replace(): unknown parameter {k!r}; known: {', '.join(new)}")
            if isinstance(ch, Parameter):
                new[k] = ch
            elif isinstance(ch, dict):
                fields = [f for f in asdict(new[k]) if f != "name"]
                bad = [str(f) for f in ch if f not in fields]
                if bad:
                    raise ArgumentError(f"replace(): parameter {k!r}: unknown field(s) {', '.join(bad)}; "
                                        f"known: {', '.join(fields)}")
                new[k] = _dc_replace(new[k], **ch)
            else:
                new[k] = _dc_replace(new[k], value=ch, source="user")
        return ParameterSet(new.values(), name=self.name)

    def add(self, *params: Parameter) -> "ParameterSet":
        """Copy with extra parameters appended."""
        return ParameterSet(list(self._p.values()) + list(params), name=self.name)

    # JSON -------------------------------------------------------------------
    def to_dict(self) -> dict:
        def enc(x):
            return None if isinstance(x, float) and math.isinf(x) else x
        return {"name": self.name,
                "parameters": [{k: enc(v) for k, v in asdict(p).items()} for p in self._p.values()]}

    @classmethod
    def from_dict(cls, d, origin="<dict>") -> "ParameterSet":
        if not isinstance(d, dict) or not isinstance(d.get("parameters"), list):
            raise ValueError(f"{origin}: expected an object with a 'parameters' list")
        ps = []
        for i, item in enumerate(d["parameters"]):
            if not isinstance(item, dict) or "name" not in item or "value" not in item:
                raise ValueError(f"{origin}: parameters[{i}] needs at least 'name' and 'value'")
            item = dict(item)
            if item.get("min") is None:
                item["min"] = -math.inf
            if item.get("max") is None:
                item["max"] = math.inf
            try:
                ps.append(Parameter(**item))
            except TypeError as e:
                raise ValueError(f"{origin}: parameters[{i}]: {e}") from None
            except ValueError as e:
                raise ValueError(f"{origin}: parameters[{i}]: {e}") from None
        return cls(ps, name=d.get("name", ""))

    def to_json(self, path, overwrite=False):
        """Write to ``path`` as JSON; refuses to overwrite unless ``overwrite=True``."""
        path = Path(path)
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
        path.write_text(json.dumps(self.to_dict(), indent=2) + "\n")
        return path

    @classmethod
    def from_json(cls, path) -> "ParameterSet":
        path = Path(path)
        try:
            d = json.loads(path.read_text())
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON: {e}") from None
        return cls.from_dict(d, origin=str(path))

    # display ----------------------------------------------------------------
    def table(self) -> str:
        """Plain-text table: name, value, unit, source."""
        rows = [f"{'name':<18} {'value':>12}  {'unit':<12} source"]
        for p in self._p.values():
            rows.append(f"{p.name:<18} {p.value:>12.6g}  {p.unit:<12} {p.source}")
        return "\n".join(rows)

    def __repr__(self):
        inner = ", ".join(f"{k}={p.value:g}" for k, p in self._p.items())
        return f"ParameterSet({self.name!r}: {inner})"

    def __eq__(self, other):
        return isinstance(other, ParameterSet) and self._p == other._p


class _ValueView:
    __slots__ = ("_ps",)

    def __init__(self, ps):
        self._ps = ps

    def __getattr__(self, name):
        try:
            return self._ps._p[name].value
        except KeyError:
            raise AttributeError(f"unknown parameter {name!r}") from None
