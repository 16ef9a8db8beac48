"""Vehicle descriptions: a vehicle written once as a TOML or JSON file (or a :class:`VehicleBuilder`).

A description lists the vehicle's parameters (value, unit, bounds, source), its generalized
coordinates, its rigid bodies (mass, inertias and the coordinates that move them), its
suspension spring-dampers and tires with their attachment points, the road tracks the tires
run on, and the acceleration outputs (measurement channels). linveh derives the equations of
motion from it (:mod:`linveh.vehicles.derive`). The format (ARCHITECTURE.md, "Vehicles")::

    name = "quarter_car"
    title = "quarter car"
    [[parameters]]
    name = "m_body"
    value = 1.0
    unit = "lb*s^2/in"       # or "kg", "slug", "lbm": any unit of its kind (see "Units")
    min = 0
    positive = true          # must be > 0 (a mass, inertia, spring rate or length)
    identify = true          # a diagnosis may vary it (parameter:m_body)
    source = "my measurement"
    [[coordinates]]
    name = "z_b"
    unit = "in"              # "in" or "rad"
    mode = "sprung"          # optional mode name of the modal table
    [[bodies]]
    name = "body"
    mass = "m_body"
    z = "z_b"                # z / pitch / roll: expressions of coordinates (default 0)
    [[suspensions]]
    name = "susp"
    k = "k_susp"
    c = "c_susp"
    wheel_side = { body = "wheel", x_in = 0, y_in = 0 }
    body_side = { body = "body", x_in = 0, y_in = 0 }
    [[tracks]]
    name = "center"
    y_in = 0                 # or y_m, y_mm, y_cm, y_ft (every position: "Units")
    [[tires]]
    name = "tire"
    body = "wheel"
    track = "center"
    x_behind_front_in = 0
    k = "k_tire"
    c = "c_tire"
    [[outputs]]
    name = "bounce"
    unit = "g"               # "g", "rad/s^2" or "in/s^2"
    coordinate = "z_b"       # or point = { body = "body", x_in = 60, y_in = 0 }

Keys (defaults in brackets; anything else is refused, listed):

* top level: ``name``, ``title`` [""], ``notes`` [""], ``shake_inputs`` [the tires' shake
  inputs in tire order], ``[features] hitch`` [false], ``[soil]`` (all of ``diameter_in,
  deflection_in, width_in, contact_area_ft2, recovery_lb_in``, each possibly in another unit
  of its kind: ``diameter_mm``, ``contact_area_m2``, ``recovery_N_m``) [none];
* ``parameters``: ``name, value`` and ``unit`` [no unit: a plain number], ``min`` [-inf], ``max`` [inf],
  ``source``, ``description`` [""], ``positive`` [false], ``identify`` [false]; ``value``, ``min``
  and ``max`` are in ``unit``;
* ``coordinates``: ``name, unit`` and ``mode``, ``seed_hz`` [none];
* ``bodies``: ``name, mass`` and ``z, pitch, roll, I_pitch, I_roll`` [0];
* ``suspensions`` (at least one): ``name, k, wheel_side, body_side`` and ``c`` [0]; a side is
  ``{ body, x_in [0], y_in [0] }``;
* ``tracks``: ``name`` and ``y_in`` [0];
* ``tires``: ``name, body, track, k`` and ``c`` [0], ``x_behind_front_in`` [0], ``x_in`` [0]
  (attachment on the body), ``y_in`` [the track's], ``shake_input`` [the name];
* every position (``x_in``, ``y_in``, ``x_behind_front_in``) may be written in another length
  unit instead: ``_m``, ``_cm``, ``_mm`` or ``_ft`` for ``_in`` (``x_m = 1.2``), once;
* ``outputs``: ``name, unit`` and one of ``coordinate`` or ``point`` (a side), ``scale`` [1].

Expressions are strings of parameter names, coordinate names, numbers and ``+ - * / ( )``
only (or plain numbers); they are parsed here, never evaluated by Python or sympy's parser.

Units. A parameter's ``unit`` is any unit of its kind, US customary or SI, read with pint
(:func:`linveh.units.to_internal`): ``kg``, ``slug``, ``lbm``, ``lb*s^2/in`` (masses); ``N/m``,
``kN/m``, ``lb/in`` (stiffnesses); ``N*s/m``, ``lb*s/in`` (dampings); ``kg*m^2``, ``lb*s^2*in``
(inertias); ``m``, ``mm``, ``ft``, ``in`` (lengths); ``rad``, ``deg`` (angles); no unit for a
plain number. The value and bounds are converted to linveh's units (in, lb force, s, rad; masses
lb*s^2/in, inertias lb*s^2*in), which are what :meth:`VehicleDescription.parameter_values` and
every analysis see; :meth:`VehicleDescription.to_dict` and :meth:`~VehicleDescription.save`
write them back as written. Three words are read the linveh way: ``lb`` (and ``pound``) is
**pound-force**, as in the seed and every shipped file (``lb/in``, ``lb*s^2/in``): a weight
``"lb"`` is refused where a mass belongs, and pound-mass is ``lbm`` (1 lbm = 1/386.0886
lb*s^2/in, by the standard g of its definition); ``g`` is linveh's gravity 386.09 in/s^2, not
the gram (``gram``). The kind a parameter must have comes from where it is used
(:mod:`linveh.vehicles.quantities`): each expression's dimension is worked out from its names'
units and must be the key's -- a body's ``mass`` a mass, ``I_pitch``/``I_roll`` an inertia, a
suspension's or tire's ``k`` a stiffness and ``c`` a damping, a position a length, ``z`` a length
and ``pitch``/``roll`` an angle (``-z_b / hitch_arm``: length over length), an output's ``scale``
the output's unit over the acceleration's (``1 / hitch_arm`` turns in/s^2 into rad/s^2); a
parameter used nowhere needs only a readable unit. Numbers
in an expression are plain factors; an expression that is only a number is in the key's unit
(``x_in = 12``, ``x_m = 0.3``); a number added to a dimensioned term (``a + 10``) is refused. An
unknown unit, a bad unit expression, a non-mechanical unit (``degC``), a unit with a number in it
(``1000*kg``) and a unit of the wrong kind are each one error naming the file, the entry, the key
and the line: ``car.toml: parameters[2] ('k_susp').unit: 'kg' is a mass, but k_susp is
suspensions[0] ('susp').k: a suspension's spring rate, a stiffness (force/length) (N/m, kN/m,
N/mm or lb/in) (line 30)``. Coordinates stay in ``in`` or ``rad`` and outputs in ``g``,
``rad/s^2`` or ``in/s^2`` (the model's own units).
Every mistake is a :class:`VehicleDescriptionError` whose message starts with the file and
the place: ``"car.toml: tires[2] ('rl').track: unknown track 'middle' ... (line 57)"``.

Conventions: x forward from the body's c.g., y left, z up; in, lb, s, rad. A suspension's
deflection is wheel side minus body side (compression positive); a tire's
``x_behind_front_in`` is its distance behind the first axle. Standard gravity ``g``
(386.09 in/s^2) is provided by linveh: it is a parameter of every vehicle and a reserved name.
"""

from __future__ import annotations

import functools
import hashlib
import json
import keyword
import math
import os
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from .._validate import ArgumentError, fmt
from ..units import (ACCELERATION, ANGULAR_ACCELERATION, DAMPING, DIMENSIONLESS, FORCE, INERTIA, LENGTH, MASS,
                     STIFFNESS, UnitError, conversion_factor, internal_unit, is_angle, kind, suffix_unit, to_internal,
                     unit_examples)
from .expressions import Expr, ExpressionError, _ParseError, coordinate_degree, is_finite
from .expressions import parse_expression as _parse_expression
from .quantities import DimensionError, dimensions, length_keys
from ..units import G_IN_S2

__all__ = ["VehicleDescription", "VehicleDescriptionError", "Expr", "ParameterSpec", "CoordinateSpec",
           "BodySpec", "Attachment", "SuspensionSpec", "TrackSpec", "TireSpec", "OutputSpec", "SoilSpec",
           "load_description", "parse_expression", "MAX_FILE_BYTES", "COORDINATE_UNITS", "OUTPUT_UNITS",
           "to_toml"]

#: Largest description file read (bytes).
MAX_FILE_BYTES = 1_000_000
#: Most entries in one list of a description (parameters, bodies, tires, ...).
MAX_ENTRIES = 1000
COORDINATE_UNITS = ("in", "rad")
OUTPUT_UNITS = ("g", "rad/s^2", "in/s^2")
SOIL_FIELDS = ("diameter_in", "deflection_in", "width_in", "contact_area_ft2", "recovery_lb_in")
_SOIL_BASE = {"diameter_in": "diameter", "deflection_in": "deflection", "width_in": "width",
              "contact_area_ft2": "contact_area", "recovery_lb_in": "recovery"}
#: Names a parameter or coordinate may not take: gravity and the names of the generated code.
RESERVED = frozenset({"g", "p", "out", "np", "float"})
_NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_MAX_NAME = 64


class VehicleDescriptionError(ArgumentError):
    """A mistake in a vehicle description; the message starts with ``<file>: <place>: ``."""


# --------------------------------------------------------------------------- expressions
def parse_expression(value, where="expression") -> Expr:
    """Parse a description expression (:func:`linveh.vehicles.expressions.parse_expression`).

    Raises
    ------
    VehicleDescriptionError
        ``where`` followed by what is wrong.
    """
    try:
        return _parse_expression(value, where)
    except ExpressionError as e:
        raise VehicleDescriptionError(str(e)) from None


# --------------------------------------------------------------------------- the description's parts
@dataclass(frozen=True)
class ParameterSpec:
    """A parameter: value in ``unit``, bounds, source; ``positive`` (> 0), ``identify`` (diagnosable)."""

    name: str
    value: float
    unit: str = ""
    min: float = -math.inf
    max: float = math.inf
    source: str = ""
    description: str = ""
    identify: bool = False
    positive: bool = False
    #: ``(value, unit, min, max)`` as written when the unit is not linveh's own (``"kg"``): the fields
    #: above are then converted to linveh's units (``unit`` is linveh's spelling, ``"lb*s^2/in"``).
    written: tuple | None = None


@dataclass(frozen=True)
class CoordinateSpec:
    """A generalized coordinate (``unit`` "in" or "rad"), with its optional mode name and seed frequency."""

    name: str
    unit: str
    mode: str | None = None
    seed_hz: float | None = None


@dataclass(frozen=True)
class BodySpec:
    """A rigid body: mass, inertias (parameter expressions) and its motion (coordinate expressions)."""

    name: str
    mass: Expr
    z: Expr
    pitch: Expr
    roll: Expr
    I_pitch: Expr
    I_roll: Expr


@dataclass(frozen=True)
class Attachment:
    """A point of a body at body coordinates ``x_in`` (forward) and ``y_in`` (left)."""

    body: str
    x_in: Expr
    y_in: Expr
    #: ``((key, source), ...)`` of lengths written in another unit than in (``("x_m", 1.2)``).
    written: tuple = ()


@dataclass(frozen=True)
class SuspensionSpec:
    """A spring (``k`` lb/in) and damper (``c`` lb*s/in) between two body points."""

    name: str
    k: Expr
    c: Expr
    wheel_side: Attachment
    body_side: Attachment


@dataclass(frozen=True)
class TrackSpec:
    """A road track (wheel path) at lateral position ``y_in`` (in, + left)."""

    name: str
    y_in: Expr
    written: tuple = ()


@dataclass(frozen=True)
class TireSpec:
    """A point-contact tire under a body point, on a track, ``x_behind_front_in`` behind the first axle."""

    name: str
    body: str
    track: str
    x_behind_front_in: Expr
    k: Expr
    c: Expr
    x_in: Expr
    y_in: Expr | None
    shake_input: str
    written: tuple = ()


@dataclass(frozen=True)
class OutputSpec:
    """An acceleration output: of a ``coordinate`` or at a body ``point``, in ``unit``, times ``scale``."""

    name: str
    unit: str
    coordinate: str | None
    point: Attachment | None
    scale: Expr | None


@dataclass(frozen=True)
class SoilSpec:
    """Tire data of the seed-soil derivation (Appendix B, Tables 2 and B-3), the same for every tire."""

    diameter_in: float
    deflection_in: float
    width_in: float
    contact_area_ft2: float
    recovery_lb_in: float
    #: ``((key, value), ...)`` of fields written in another unit (``("diameter_mm", 716.3)``).
    written: tuple = ()

    def as_dict(self):
        return {k: getattr(self, k) for k in SOIL_FIELDS}


# --------------------------------------------------------------------------- locating mistakes
class _Where:
    """Builds place strings ``<file>: tires[2] ('rl').track`` and finds TOML line numbers cheaply."""

    def __init__(self, source, text=None):
        self.source = source
        self.headers = {}
        self.lines = None
        if text is not None:
            self.lines = text.splitlines()
            for i, line in enumerate(self.lines):
                m = re.match(r"\s*\[\[\s*([A-Za-z_]+)\s*\]\]", line)
                if m:
                    self.headers.setdefault(m.group(1), []).append(i)

    def line(self, section=None, index=None, key=None):
        if self.lines is None:
            return None
        if section is not None and index is not None:
            starts = self.headers.get(section, [])
            if index >= len(starts):
                return None
            lo = starts[index]
            later = [s for v in self.headers.values() for s in v if s > lo]
            hi = min(later) if later else len(self.lines)
            if key is not None:
                pat = re.compile(rf"\s*{re.escape(key)}\s*=")
                for i in range(lo + 1, hi):
                    if pat.match(self.lines[i]):
                        return i + 1
            return lo + 1
        if key is not None:
            pat = re.compile(rf"\s*\[?\s*{re.escape(key)}\s*[\]=]")
            for i, line in enumerate(self.lines):
                if pat.match(line):
                    return i + 1
        return None

    def error(self, place, msg, section=None, index=None, key=None):
        ln = self.line(section, index, key)
        tail = f" (line {ln})" if ln is not None else ""
        return VehicleDescriptionError(f"{self.source}: {place}: {msg}{tail}")


def _entry_place(section, i, entry):
    nm = entry.get("name") if isinstance(entry, dict) else None
    return f"{section}[{i}]" + (f" ({nm!r})" if isinstance(nm, str) else "")


# --------------------------------------------------------------------------- the description
_TOP_KEYS = ("name", "title", "notes", "features", "parameters", "coordinates", "bodies", "suspensions",
             "tracks", "tires", "outputs", "soil", "shake_inputs")
_FEATURE_KEYS = ("hitch",)
_PARAM_KEYS = ("name", "value", "unit", "min", "max", "source", "description", "identify", "positive")
_COORD_KEYS = ("name", "unit", "mode", "seed_hz")
_BODY_KEYS = ("name", "mass", "z", "pitch", "roll", "I_pitch", "I_roll")
_ATTACH_KEYS = ("body", *length_keys("x"), *length_keys("y"))
_SUSP_KEYS = ("name", "k", "c", "wheel_side", "body_side")
_TRACK_KEYS = ("name", *length_keys("y"))
_TIRE_KEYS = ("name", "body", "track", *length_keys("x_behind_front"), "k", "c", *length_keys("x"),
              *length_keys("y"), "shake_input")
_OUTPUT_KEYS = ("name", "unit", "coordinate", "point", "scale")


@dataclass(frozen=True)
class VehicleDescription:
    """A validated vehicle description (immutable). Make one with :func:`load_description`,
    :meth:`from_dict` or :class:`~linveh.vehicles.builder.VehicleBuilder`.

    Attributes
    ----------
    name, title, notes : str
    parameters, coordinates, bodies, suspensions, tracks, tires, outputs : tuple
        The parts (:class:`ParameterSpec`, :class:`CoordinateSpec`, :class:`BodySpec`,
        :class:`SuspensionSpec`, :class:`TrackSpec`, :class:`TireSpec`, :class:`OutputSpec`).
    soil : SoilSpec or None
    hitch : bool
        ``[features] hitch = true``: hinged at a fixed hitch (the seed's trailer).
    shake_inputs : tuple of str
        Shake-CSV input names in order (top-level ``shake_inputs``, optional; default the
        tires' ``shake_input`` names in tire order).
    source : str
        Where it came from (file path, ``"<dict>"``); not part of the content.
    """

    name: str
    title: str
    notes: str
    parameters: tuple
    coordinates: tuple
    bodies: tuple
    suspensions: tuple
    tracks: tuple
    tires: tuple
    outputs: tuple
    soil: SoilSpec | None
    hitch: bool
    shake_inputs: tuple = ()
    source: str = field(default="<dict>", compare=False)

    # ------------------------------------------------------------------ reading
    @classmethod
    def from_dict(cls, d, source="<dict>", _text=None) -> "VehicleDescription":
        """Validate a description dict (the TOML/JSON content) and return the description.

        Raises
        ------
        VehicleDescriptionError
            The first mistake, named with ``source`` and its place.
        """
        return _Validator(d, _Where(source, _text)).run()

    def to_dict(self) -> dict:
        """The description as plain data (TOML/JSON content; defaults omitted)."""
        d = {"name": self.name}
        if self.title:
            d["title"] = self.title
        if self.notes:
            d["notes"] = self.notes
        if self.hitch:
            d["features"] = {"hitch": True}
        ps = []
        for p in self.parameters:
            value, unit, lo, hi = p.written or (p.value, p.unit, p.min, p.max)
            e = {"name": p.name, "value": value}
            if unit:
                e["unit"] = unit
            if lo != -math.inf:
                e["min"] = lo
            if hi != math.inf:
                e["max"] = hi
            for k in ("source", "description"):
                if getattr(p, k):
                    e[k] = getattr(p, k)
            for k in ("identify", "positive"):
                if getattr(p, k):
                    e[k] = True
            ps.append(e)
        d["parameters"] = ps
        cs = []
        for c in self.coordinates:
            e = {"name": c.name, "unit": c.unit}
            if c.mode is not None:
                e["mode"] = c.mode
            if c.seed_hz is not None:
                e["seed_hz"] = c.seed_hz
            cs.append(e)
        d["coordinates"] = cs
        bs = []
        for b in self.bodies:
            e = {"name": b.name, "mass": b.mass.source}
            for k in ("z", "pitch", "roll", "I_pitch", "I_roll"):
                x = getattr(b, k)
                if x.source != 0:
                    e[k] = x.source
            bs.append(e)
        d["bodies"] = bs
        d["suspensions"] = [{"name": s.name, "k": s.k.source, "c": s.c.source,
                             "wheel_side": _attach_dict(s.wheel_side), "body_side": _attach_dict(s.body_side)}
                            for s in self.suspensions]
        d["tracks"] = [_written({"name": t.name, "y_in": t.y_in.source}, t.written) for t in self.tracks]
        ts = []
        for t in self.tires:
            e = {"name": t.name, "body": t.body, "track": t.track, "x_behind_front_in": t.x_behind_front_in.source,
                 "k": t.k.source, "c": t.c.source}
            if t.x_in.source != 0:
                e["x_in"] = t.x_in.source
            if t.y_in is not None:
                e["y_in"] = t.y_in.source
            if t.shake_input != t.name:
                e["shake_input"] = t.shake_input
            ts.append(_written(e, t.written))
        d["tires"] = ts
        os_ = []
        for o in self.outputs:
            e = {"name": o.name, "unit": o.unit}
            if o.coordinate is not None:
                e["coordinate"] = o.coordinate
            else:
                e["point"] = _attach_dict(o.point)
            if o.scale is not None:
                e["scale"] = o.scale.source
            os_.append(e)
        d["outputs"] = os_
        if self.soil is not None:
            d["soil"] = self.soil.as_dict()
            for k, v in self.soil.written:
                own = next(f for f in SOIL_FIELDS if k.startswith(_SOIL_BASE[f] + "_"))
                d["soil"] = {(k if kk == own else kk): (v if kk == own else vv) for kk, vv in d["soil"].items()}
        if self.shake_inputs != tuple(t.shake_input for t in self.tires):
            d["shake_inputs"] = list(self.shake_inputs)
        return d

    def content_key(self) -> str:
        """SHA-256 of the canonical JSON of :meth:`to_dict`, first 16 hex digits (computed once)."""
        return self._keys[0]

    def derivation_key(self) -> str:
        """Key of what the derived code depends on (the description without parameter values,
        bounds, sources, texts, modes and soil): first 16 hex digits of a SHA-256 (computed once)."""
        return self._keys[1]

    @functools.cached_property
    def _keys(self):
        """(content key, derivation key): a description is immutable, so both are hashed once."""
        d = self.to_dict()
        content = _key(d)
        for k in ("title", "notes", "features", "soil"):
            d.pop(k, None)
        d["parameters"] = [{"name": p.name, "nonnegative": p.min >= 0 or p.positive} for p in self.parameters]
        d["coordinates"] = [{"name": c.name, "unit": c.unit} for c in self.coordinates]
        return content, _key(d)

    # ------------------------------------------------------------------ views
    def parameter(self, name) -> ParameterSpec:
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def parameter_values(self) -> dict:
        """Default values ``name -> float``, with ``g``."""
        return {**{p.name: p.value for p in self.parameters}, "g": G_IN_S2}

    def track_y(self, values=None) -> dict:
        """Lateral position of each track (in) at ``values`` (default: the defaults)."""
        v = self.parameter_values() if values is None else values
        return {t.name: t.y_in.evaluate(v) for t in self.tracks}

    def tracks_left_first(self) -> tuple:
        """Track names ordered left-most (largest y) first (ties in description order)."""
        y = self.track_y()
        order = sorted(range(len(self.tracks)), key=lambda i: -y[self.tracks[i].name])
        return tuple(self.tracks[i].name for i in order)

    def save(self, path, overwrite=False):
        """Write the description to ``path`` (``.toml`` or ``.json``, atomically); returns the Path."""
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in (".toml", ".json"):
            raise ArgumentError(f"path: a vehicle description is saved as .toml or .json, got {str(path)!r}")
        if path.exists() and not overwrite:
            raise ArgumentError(f"path: {str(path)!r} exists (pass overwrite=True to replace it)")
        text = to_toml(self.to_dict()) if suffix == ".toml" else json.dumps(self.to_dict(), indent=2) + "\n"
        _atomic_write(path, text)
        return path

    def __repr__(self):
        return (f"VehicleDescription({self.name!r}, coordinates={tuple(c.name for c in self.coordinates)}, "
                f"tires={tuple(t.name for t in self.tires)}, outputs={tuple(o.name for o in self.outputs)})")


def _attach_dict(a):
    return _written({"body": a.body, "x_in": a.x_in.source, "y_in": a.y_in.source}, a.written)


def _written(d, written):
    """``d`` with each length written in another unit than in put back under its key (``x_m``)."""
    for key, src in written:
        base = key.rpartition("_")[0]
        d = {(key if k == base + "_in" else k): (src if k == base + "_in" else v) for k, v in d.items()}
        if key not in d:
            d[key] = src
    return d


def _key(d):
    text = json.dumps(d, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _atomic_write(path, text):
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=str(path.parent))
    try:
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


# --------------------------------------------------------------------------- TOML writer (this schema only)
def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        r = repr(v)
        return r if ("." in r or "e" in r or "n" in r) else r + ".0"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"to_toml(): cannot write {type(v).__name__}")


def to_toml(d) -> str:
    """TOML text of a description dict (scalars, tables and arrays of tables with inline sub-tables)."""
    lines = []
    scalars = [(k, v) for k, v in d.items()
               if not isinstance(v, dict) and not (isinstance(v, list) and v and isinstance(v[0], dict))]
    for k, v in scalars:
        lines.append(f"{k} = {_toml_value(v)}")
    for k, v in d.items():
        if isinstance(v, dict):
            lines.append("")
            lines.append(f"[{k}]")
            for kk, vv in v.items():
                lines.append(f"{kk} = {_toml_value(vv)}")
    for k, v in d.items():
        if isinstance(v, list) and v and all(isinstance(e, dict) for e in v):
            for e in v:
                lines.append("")
                lines.append(f"[[{k}]]")
                for kk, vv in e.items():
                    lines.append(f"{kk} = {_toml_value(vv)}")
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- loading
def load_description(path, label=None) -> VehicleDescription:
    """Read and validate a ``.toml`` or ``.json`` vehicle description.

    ``label`` names the file in messages (default: ``path`` as given).

    Raises
    ------
    VehicleDescriptionError
        Naming the file and the place of the first mistake (and its line, for TOML).
    """
    if not isinstance(path, (str, Path)):
        raise ArgumentError(f"path: expected a .toml or .json file path, got {fmt(path)}")
    p = Path(path)
    label = str(path) if label is None else str(label)
    suffix = p.suffix.lower()
    if suffix not in (".toml", ".json"):
        raise VehicleDescriptionError(f"{label}: a vehicle description must be a .toml or .json file")
    try:
        if not p.is_file():
            raise VehicleDescriptionError(f"{label}: no such vehicle description file")
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise VehicleDescriptionError(f"{label}: {size} bytes; a vehicle description is at most "
                                          f"{MAX_FILE_BYTES} bytes")
        raw = p.read_bytes()
    except OSError as e:
        raise VehicleDescriptionError(f"{label}: cannot read ({e.strerror or e})") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise VehicleDescriptionError(f"{label}: not UTF-8 text (byte {e.start})") from None
    if suffix == ".toml":
        import tomllib
        try:
            d = tomllib.loads(text)
        except (tomllib.TOMLDecodeError, ValueError) as e:     # ValueError: integers beyond Python's digit limit
            raise VehicleDescriptionError(f"{label}: not valid TOML: {e}") from None
        return VehicleDescription.from_dict(d, source=label, _text=text)
    try:
        d = json.loads(text, parse_constant=_no_constant, object_pairs_hook=_unique_keys)
    except ValueError as e:
        raise VehicleDescriptionError(f"{label}: not valid JSON: {e}") from None
    return VehicleDescription.from_dict(d, source=label)


def _unique_keys(pairs):
    d = {}
    for k, v in pairs:
        if k in d:
            raise ValueError(f"key {k!r} appears twice in one object")
        d[k] = v
    return d


def _no_constant(name):
    raise ValueError(f"{name} is not a number in a vehicle description")


# --------------------------------------------------------------------------- validation
class _Validator:
    def __init__(self, d, where):
        self.d = d
        self.w = where
        self.dims = {"g": ACCELERATION}      # name -> dimensions (parameters, coordinates, g)
        self.pindex = {}                     # parameter name -> entry index
        self.params = {}                     # parameter name -> ParameterSpec

    # helpers ------------------------------------------------------------------
    def err(self, place, msg, section=None, index=None, key=None):
        return self.w.error(place, msg, section, index, key)

    def keys(self, d, allowed, place, section=None, index=None, required=()):
        unknown = [k for k in d if k not in allowed]
        if unknown:
            raise self.err(place, f"unknown key(s) {', '.join(map(repr, map(str, unknown)))}; allowed: "
                                  f"{', '.join(allowed)}", section, index, str(unknown[0]))
        for k in required:
            if k not in d:
                raise self.err(place, f"missing required key {k!r}", section, index)

    def name(self, v, place, section=None, index=None):
        if not isinstance(v, str):
            raise self.err(f"{place}.name", f"expected a string, got {fmt(v)}", section, index, "name")
        if not _NAME_RE.match(v) or len(v) > _MAX_NAME or keyword.iskeyword(v):
            raise self.err(f"{place}.name", f"{v!r} is not a valid name (letters, digits and _, not starting "
                                            f"with a digit, at most {_MAX_NAME} characters, not a Python keyword)",
                           section, index, "name")
        return v

    def string(self, d, k, place, section=None, index=None, default=""):
        v = d.get(k, default)
        if v is None or not isinstance(v, str):
            raise self.err(f"{place}.{k}", f"expected a string, got {fmt(v)}", section, index, k)
        return v

    def number(self, d, k, place, section=None, index=None, default=None, allow_inf=False):
        if k not in d:
            return default
        v = d[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(f"{place}.{k}", f"expected a number, got {fmt(v)}", section, index, k)
        if not is_finite(v) and not (allow_inf and isinstance(v, float) and math.isinf(v)):
            raise self.err(f"{place}.{k}", f"expected a finite number, got {fmt(v)}", section, index, k)
        return float(v) if isinstance(v, int) and abs(v) > 2 ** 53 else v

    def boolean(self, d, k, place, section=None, index=None):
        v = d.get(k, False)
        if not isinstance(v, bool):
            raise self.err(f"{place}.{k}", f"expected true or false, got {fmt(v)}", section, index, k)
        return v

    def table(self, v, place, section=None, index=None, key=None):
        if not isinstance(v, dict):
            raise self.err(place, f"expected a table ({{ ... }}), got {fmt(v)}", section, index, key)
        return v

    def entries(self, key, required=True):
        v = self.d.get(key, [])
        if not isinstance(v, list):
            raise self.err(key, f"expected a list of tables ([[{key}]] in TOML), got {fmt(v)}", key=key)
        if required and not v:
            raise self.err(key, f"at least one entry is required ([[{key}]])", key=key)
        if len(v) > MAX_ENTRIES:
            raise self.err(key, f"{len(v)} entries; at most {MAX_ENTRIES}", key=key)
        for i, e in enumerate(v):
            if not isinstance(e, dict):
                raise self.err(f"{key}[{i}]", f"expected a table, got {fmt(e)}", key, i)
        return v

    def unique(self, names, section, entries):
        seen = {}
        for i, (n, e) in enumerate(zip(names, entries)):
            if n in seen:
                raise self.err(_entry_place(section, i, e) + ".name",
                               f"duplicate name {n!r} (also {section}[{seen[n]}])", section, i, "name")
            seen[n] = i

    def expr(self, d, k, place, section, index, default=None, allowed=None, coords=None, required=False):
        if k not in d:
            if required:
                raise self.err(place, f"missing required key {k!r}", section, index)
            return default
        e = parse_expression(d[k], where=f"{self.w.source}: {place}.{k}")
        unknown = sorted(n for n in e.names if n not in allowed)
        if unknown:
            what = "parameter" if coords is None else "parameter or coordinate"
            known = sorted(n for n in allowed)
            raise self.err(f"{place}.{k}", f"{fmt(d[k])} names undefined {what}(s) {', '.join(map(repr, unknown))}; "
                                           f"defined: {', '.join(known) if known else '(none)'}", section, index, k)
        if coords:
            try:
                coordinate_degree(e.tree, coords)
            except _ParseError as ex:
                raise self.err(f"{place}.{k}", f"{fmt(d[k])}: {ex}", section, index, k) from None
        return e

    def parse_expr_safely(self, *a, line_key=None, **kw):
        try:
            return self.expr(*a, **kw)
        except VehicleDescriptionError as e:
            msg = str(e)
            section, index, k = a[3], a[4], line_key or a[1]
            ln = self.w.line(section, index, k)
            if ln is not None and "(line " not in msg:
                msg += f" (line {ln})"
            raise VehicleDescriptionError(msg) from None

    # the description ----------------------------------------------------------
    def run(self) -> VehicleDescription:
        d = self.d
        if not isinstance(d, dict):
            raise VehicleDescriptionError(f"{self.w.source}: expected a table/object at the top, got {fmt(d)}")
        self.keys(d, _TOP_KEYS, "top level", required=())
        if "name" not in d:
            raise self.err("name", "missing: every vehicle description has a name (e.g. name = \"my_car\")")
        name = d["name"]
        if not isinstance(name, str) or not _NAME_RE.match(name) or len(name) > _MAX_NAME \
                or keyword.iskeyword(name) or name in RESERVED:
            raise self.err("name", f"{fmt(name)} is not a valid vehicle name (letters, digits and _, not "
                                   f"starting with a digit, at most {_MAX_NAME} characters, not a Python keyword "
                                   f"nor one of {', '.join(sorted(RESERVED))})", key="name")
        title = self.string(d, "title", "title")
        notes = self.string(d, "notes", "notes")
        feats = self.table(d.get("features", {}), "features", key="features")
        self.keys(feats, _FEATURE_KEYS, "features")
        hitch = self.boolean(feats, "hitch", "features")

        params = self.parameters()
        self.params = {p.name: p for p in params}
        pnames = {p.name for p in params}
        values = {p.name: p.value for p in params}
        values["g"] = G_IN_S2
        pallowed = pnames | {"g"}
        coords = self.coordinates(pnames)
        cnames = {c.name for c in coords}
        bodies = self.bodies(pallowed, cnames, coords, values)
        bnames = {b.name for b in bodies}
        susp = self.suspensions(pallowed, bnames, values)
        tracks = self.tracks(pallowed, values)
        tires = self.tires(pallowed, bnames, {t.name for t in tracks}, values, susp)
        outputs = self.outputs(pallowed, cnames, bnames, coords, susp, tires)
        soil = self.soil()
        shake = self.shake_order(tires)
        # every coordinate moves a body
        used = set()
        for b in bodies:
            used |= (b.z.names | b.pitch.names | b.roll.names) & cnames
        for i, c in enumerate(coords):
            if c.name not in used:
                raise self.err(_entry_place("coordinates", i, {"name": c.name}),
                               "moves no body (no body's z, pitch or roll uses it: its mass would be 0)",
                               "coordinates", i)
        if len(coords) > 200:
            raise self.err("coordinates", f"{len(coords)} coordinates; at most 200")
        return VehicleDescription(name=name, title=title, notes=notes, parameters=tuple(params),
                                  coordinates=tuple(coords), bodies=tuple(bodies), suspensions=tuple(susp),
                                  tracks=tuple(tracks), tires=tuple(tires), outputs=tuple(outputs), soil=soil,
                                  hitch=hitch, shake_inputs=shake, source=self.w.source)

    def parameters(self):
        S = "parameters"
        ents = self.entries(S, required=False)
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _PARAM_KEYS, pl, S, i, required=("name", "value"))
            nm = self.name(e["name"], pl, S, i)
            if nm in RESERVED or nm.startswith(("zr_", "vr_")) or nm.endswith("_dot"):
                why = ("standard gravity, provided by linveh (386.09 in/s^2)" if nm == "g" else
                       "a name of the generated code" if nm in RESERVED else
                       "the zr_/vr_ prefixes and the _dot suffix name road inputs and rates")
                raise self.err(f"{pl}.name", f"{nm!r} is reserved ({why})", S, i, "name")
            value = self.number(e, "value", pl, S, i)
            lo = self.number(e, "min", pl, S, i, default=-math.inf, allow_inf=True)
            hi = self.number(e, "max", pl, S, i, default=math.inf, allow_inf=True)
            if lo > hi:
                raise self.err(f"{pl}.min", f"min {fmt(lo)} > max {fmt(hi)}", S, i, "min")
            unit = self.string(e, "unit", pl, S, i)
            try:
                factor, dims = to_internal(unit)
            except UnitError as ex:
                raise self.err(f"{pl}.unit", str(ex), S, i, "unit") from None
            positive = self.boolean(e, "positive", pl, S, i)
            if value < lo:
                raise self.err(f"{pl}.value", f"{fmt(value)} {unit} is below its min {fmt(lo)}".replace("  ", " "),
                               S, i, "value")
            if value > hi:
                raise self.err(f"{pl}.value", f"{fmt(value)} {unit} is above its max {fmt(hi)}".replace("  ", " "),
                               S, i, "value")
            if positive and not value > 0:
                raise self.err(f"{pl}.value", f"must be > 0 (positive = true), got {fmt(value)}", S, i, "value")
            written = None
            if factor != 1.0 or unit.replace(" ", "") not in (internal_unit(dims), "rad"):
                written = (value, unit, lo, hi)
                value, lo, hi = value * factor, lo * factor, hi * factor
                unit = "rad" if dims == DIMENSIONLESS and is_angle(unit) else internal_unit(dims)
            out.append(ParameterSpec(nm, float(value), unit, float(lo), float(hi),
                                     self.string(e, "source", pl, S, i), self.string(e, "description", pl, S, i),
                                     self.boolean(e, "identify", pl, S, i), positive, written))
            self.dims[nm] = dims
            self.pindex[nm] = i
        self.unique([p.name for p in out], S, ents)
        return out

    def kind_check(self, x, want, place, section, index, key, what, line_key=None):
        """Refuse ``x`` (an expression under ``key``) unless it has the dimensions ``want`` (a plain
        number is in the key's unit); a lone parameter of another kind is blamed on its unit."""
        try:
            d = dimensions(x.tree, self.dims)
        except DimensionError as e:
            raise self.err(f"{place}.{key}", f"{fmt(x.source)} {e}{self._units_of(x)}", section, index,
                           line_key or key) from None
        if d is None or d == tuple(want):
            return
        wanted = f"{what}, {kind(want)} ({unit_examples(want)})"
        if x.tree[0] == "name" and x.tree[1] in self.pindex:
            p = self.params[x.tree[1]]
            j = self.pindex[p.name]
            u = (p.written or (None, p.unit))[1]
            got = "no unit (a plain number)" if not u.strip() else f"{u!r} is {kind(d)}"
            if d == FORCE and tuple(want) == MASS:
                wanted += "; lb is pound-force in linveh (as in the seed): a mass in pounds is lbm"
            raise self.err(f"{_entry_place('parameters', j, {'name': p.name})}.unit",
                           f"{got}, but {p.name} is {place}.{key}: {wanted}", "parameters", j, "unit")
        raise self.err(f"{place}.{key}", f"{fmt(x.source)} is {kind(d)}{self._units_of(x)}; {key} is {wanted}",
                       section, index, line_key or key)

    def _units_of(self, x):
        us = [f"{n}: {(self.params[n].written or (None, self.params[n].unit))[1] or 'no unit'}"
              for n in sorted(x.names) if n in self.params]
        return f" ({', '.join(us)})" if us else ""

    def length(self, e, base, place, section, index, pallowed, default, line_key=None):
        """The length written under one of ``base``'s keys (``x_in``, ``x_m``, ...) as an expression in
        inches, and ``((key, source),)`` when its key is not the inch one (else ``()``)."""
        keys = [k for k in length_keys(base) if k in e]
        if len(keys) > 1:
            raise self.err(f"{place}.{keys[1]}", f"{base} is given twice ({' and '.join(keys)}): give one",
                           section, index, line_key or keys[1])
        if not keys:
            return default, ()
        k = keys[0]
        x = self.parse_expr_safely(e, k, place, section, index, allowed=pallowed, required=True, line_key=line_key)
        self.kind_check(x, LENGTH, place, section, index, k, "a position", line_key)
        if k.endswith("_in"):
            return x, ()
        if not x.names:
            try:
                v = x.evaluate({}) * to_internal(k.rpartition("_")[2])[0]
            except ZeroDivisionError:
                raise self.err(f"{place}.{k}", f"{fmt(x.source)} divides by zero", section, index,
                               line_key or k) from None
            return parse_expression(v), ((k, x.source),)
        return x, ((k, x.source),)

    def coordinates(self, pnames):
        S = "coordinates"
        ents = self.entries(S)
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _COORD_KEYS, pl, S, i, required=("name", "unit"))
            nm = self.name(e["name"], pl, S, i)
            if nm in RESERVED or nm.startswith(("zr_", "vr_")) or nm.endswith("_dot"):
                raise self.err(f"{pl}.name", f"{nm!r} is reserved (g, p, out, np, float, zr_*, vr_*, *_dot)",
                               S, i, "name")
            if nm in pnames:
                raise self.err(f"{pl}.name", f"{nm!r} is also a parameter's name", S, i, "name")
            unit = e["unit"]
            if unit not in COORDINATE_UNITS:
                raise self.err(f"{pl}.unit", f"expected \"in\" or \"rad\", got {fmt(unit)}", S, i, "unit")
            mode = e.get("mode")
            if mode is not None:
                mode = self.string(e, "mode", pl, S, i)
                if not mode.strip():
                    raise self.err(f"{pl}.mode", "empty mode name", S, i, "mode")
            hz = self.number(e, "seed_hz", pl, S, i)
            if hz is not None and not hz > 0:
                raise self.err(f"{pl}.seed_hz", f"expected a frequency > 0 Hz, got {fmt(hz)}", S, i, "seed_hz")
            out.append(CoordinateSpec(nm, unit, mode, None if hz is None else float(hz)))
            self.dims[nm] = LENGTH if unit == "in" else DIMENSIONLESS
        self.unique([c.name for c in out], S, ents)
        modes = [c.mode for c in out]
        for i, m in enumerate(modes):
            if m is not None and m in modes[:i]:
                raise self.err(f"{S}[{i}] ({out[i].name!r}).mode", f"duplicate mode name {m!r}", S, i, "mode")
        return out

    def _positive_at_defaults(self, e, values, place, section, index, key, what, strict, unit):
        try:
            v = e.evaluate(values)
        except ZeroDivisionError:
            raise self.err(f"{place}.{key}", f"{fmt(e.source)} divides by zero at the parameters' values",
                           section, index, key) from None
        if (strict and not v > 0) or v < 0:
            raise self.err(f"{place}.{key}", f"{what} {fmt(e.source)} = {fmt(v)} {unit}; a {what} must be "
                                             f"{'> 0' if strict else '>= 0'}", section, index, key)
        return v

    def bodies(self, pallowed, cnames, coords, values):
        S = "bodies"
        ents = self.entries(S)
        units = {c.name: c.unit for c in coords}
        allowed_q = pallowed | cnames
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _BODY_KEYS, pl, S, i, required=("name", "mass"))
            nm = self.name(e["name"], pl, S, i)
            mass = self.parse_expr_safely(e, "mass", pl, S, i, allowed=pallowed, required=True)
            self.kind_check(mass, MASS, pl, S, i, "mass", "a body's mass")
            self._positive_at_defaults(mass, values, pl, S, i, "mass", "mass", True, "lb*s^2/in")
            mot = {}
            for k, want in (("z", "in"), ("pitch", "rad"), ("roll", "rad")):
                x = self.parse_expr_safely(e, k, pl, S, i, default=parse_expression(0), allowed=allowed_q,
                                           coords=cnames)
                if x.tree[0] == "name" and x.tree[1] in units and units[x.tree[1]] != want:
                    raise self.err(f"{pl}.{k}", f"coordinate {x.tree[1]!r} is in {units[x.tree[1]]!r}; "
                                                f"{k} is in {want!r}", S, i, k)
                self.kind_check(x, LENGTH if k == "z" else DIMENSIONLESS, pl, S, i, k,
                                "a body's height" if k == "z" else f"a body's {k} angle")
                mot[k] = x
            if not any((mot[k].names & cnames) for k in mot):
                raise self.err(pl, "body with no coordinate: none of z, pitch, roll uses a coordinate "
                                   f"(coordinates: {', '.join(sorted(cnames))})", S, i)
            inert = {}
            for k in ("I_pitch", "I_roll"):
                x = self.parse_expr_safely(e, k, pl, S, i, default=parse_expression(0), allowed=pallowed)
                self.kind_check(x, INERTIA, pl, S, i, k, f"a body's {k[2:]} inertia")
                self._positive_at_defaults(x, values, pl, S, i, k, "inertia", False, "lb*s^2*in")
                inert[k] = x
            out.append(BodySpec(nm, mass, mot["z"], mot["pitch"], mot["roll"], inert["I_pitch"], inert["I_roll"]))
        self.unique([b.name for b in out], S, ents)
        return out

    def attachment(self, e, key, place, section, index, bnames, pallowed, required=True):
        if key not in e:
            if required:
                raise self.err(place, f"missing required key {key!r} (a table {{ body = ..., x_in = ..., "
                                      f"y_in = ... }})", section, index)
            return None
        a = self.table(e[key], f"{place}.{key}", section, index, key)
        self.keys(a, _ATTACH_KEYS, f"{place}.{key}", section, index)
        if "body" not in a:
            raise self.err(f"{place}.{key}", "missing required key 'body'", section, index, key)
        body = a["body"]
        if not isinstance(body, str):
            raise self.err(f"{place}.{key}.body", f"expected a body name (string), got {fmt(body)}",
                           section, index, key)
        if body not in bnames:
            raise self.err(f"{place}.{key}.body", f"attached to unknown body {body!r}; bodies: "
                                                  f"{', '.join(sorted(bnames))}", section, index, key)
        xs, written = {}, ()
        for k in ("x", "y"):
            xs[k], w = self.length(a, k, f"{place}.{key}", section, index, pallowed, parse_expression(0), key)
            written += w
        return Attachment(body, xs["x"], xs["y"], written)

    def suspensions(self, pallowed, bnames, values):
        S = "suspensions"
        ents = self.entries(S)
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _SUSP_KEYS, pl, S, i, required=("name", "k"))
            nm = self.name(e["name"], pl, S, i)
            k = self.parse_expr_safely(e, "k", pl, S, i, allowed=pallowed, required=True)
            self.kind_check(k, STIFFNESS, pl, S, i, "k", "a suspension's spring rate")
            self._positive_at_defaults(k, values, pl, S, i, "k", "spring rate", False, "lb/in")
            c = self.parse_expr_safely(e, "c", pl, S, i, default=parse_expression(0), allowed=pallowed)
            self.kind_check(c, DAMPING, pl, S, i, "c", "a suspension's damping")
            self._positive_at_defaults(c, values, pl, S, i, "c", "damping", False, "lb*s/in")
            ws = self.attachment(e, "wheel_side", pl, S, i, bnames, pallowed)
            bs = self.attachment(e, "body_side", pl, S, i, bnames, pallowed)
            if ws.body == bs.body:
                raise self.err(pl, f"both sides attached to the same body {ws.body!r}", S, i)
            out.append(SuspensionSpec(nm, k, c, ws, bs))
        self.unique([s.name for s in out], S, ents)
        return out

    def tracks(self, pallowed, values):
        S = "tracks"
        ents = self.entries(S)
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _TRACK_KEYS, pl, S, i, required=("name",))
            nm = self.name(e["name"], pl, S, i)
            y, written = self.length(e, "y", pl, S, i, pallowed, parse_expression(0))
            try:
                y.evaluate(values)
            except ZeroDivisionError:
                k = written[0][0] if written else "y_in"
                raise self.err(f"{pl}.{k}", "divides by zero at the parameters' values", S, i, k) from None
            out.append(TrackSpec(nm, y, written))
        self.unique([t.name for t in out], S, ents)
        ys = {}
        for i, t in enumerate(out):
            y = t.y_in.evaluate(values)
            if y in ys:
                raise self.err(_entry_place(S, i, {"name": t.name}) + ".y_in",
                               f"same lateral position {fmt(y)} in as track {ys[y]!r}", S, i, "y_in")
            ys[y] = t.name
        return out

    def tires(self, pallowed, bnames, tnames, values, susp):
        S = "tires"
        ents = self.entries(S)
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _TIRE_KEYS, pl, S, i, required=("name",))
            nm = self.name(e["name"], pl, S, i)
            if "track" not in e:
                raise self.err(pl, f"no track: every tire runs on a track (track = one of "
                                   f"{', '.join(sorted(tnames))})", S, i)
            tr = e["track"]
            if not isinstance(tr, str):
                raise self.err(f"{pl}.track", f"expected a track name (string), got {fmt(tr)}", S, i, "track")
            if tr not in tnames:
                raise self.err(f"{pl}.track", f"unknown track {tr!r}; tracks: {', '.join(sorted(tnames))}",
                               S, i, "track")
            if "body" not in e:
                raise self.err(pl, "missing required key 'body' (the body the tire is under)", S, i)
            body = e["body"]
            if not isinstance(body, str):
                raise self.err(f"{pl}.body", f"expected a body name (string), got {fmt(body)}", S, i, "body")
            if body not in bnames:
                raise self.err(f"{pl}.body", f"attached to unknown body {body!r}; bodies: "
                                             f"{', '.join(sorted(bnames))}", S, i, "body")
            xb, w1 = self.length(e, "x_behind_front", pl, S, i, pallowed, parse_expression(0))
            self._positive_at_defaults(xb, values, pl, S, i, w1[0][0] if w1 else "x_behind_front_in",
                                       "distance behind the first axle", False, "in")
            k = self.parse_expr_safely(e, "k", pl, S, i, allowed=pallowed, required=True)
            self.kind_check(k, STIFFNESS, pl, S, i, "k", "a tire's spring rate")
            self._positive_at_defaults(k, values, pl, S, i, "k", "tire spring rate", True, "lb/in")
            c = self.parse_expr_safely(e, "c", pl, S, i, default=parse_expression(0), allowed=pallowed)
            self.kind_check(c, DAMPING, pl, S, i, "c", "a tire's damping")
            self._positive_at_defaults(c, values, pl, S, i, "c", "tire damping", False, "lb*s/in")
            x_in, w2 = self.length(e, "x", pl, S, i, pallowed, parse_expression(0))
            y_in, w3 = self.length(e, "y", pl, S, i, pallowed, None)
            si = e.get("shake_input", nm)
            if not isinstance(si, str) or not _NAME_RE.match(si) or len(si) > _MAX_NAME:
                raise self.err(f"{pl}.shake_input", f"expected a name (letters, digits, _), got {fmt(si)}",
                               S, i, "shake_input")
            out.append(TireSpec(nm, body, tr, xb, k, c, x_in, y_in, si, w1 + w2 + w3))
        self.unique([t.name for t in out], S, ents)
        seen = {}
        for i, t in enumerate(out):
            if t.shake_input in seen:
                raise self.err(_entry_place(S, i, {"name": t.name}) + ".shake_input",
                               f"duplicate shake input {t.shake_input!r} (also tire {seen[t.shake_input]!r})",
                               S, i, "shake_input")
            seen[t.shake_input] = t.name
        return out

    def outputs(self, pallowed, cnames, bnames, coords, susp, tires):
        S = "outputs"
        ents = self.entries(S)
        units = {c.name: c.unit for c in coords}
        out = []
        for i, e in enumerate(ents):
            pl = _entry_place(S, i, e)
            self.keys(e, _OUTPUT_KEYS, pl, S, i, required=("name", "unit"))
            nm = self.name(e["name"], pl, S, i)
            if nm.startswith(("x_", "susp_", "tire_", "zr_", "vr_")):
                raise self.err(f"{pl}.name", f"{nm!r}: the prefixes x_, susp_, tire_, zr_, vr_ name the model's "
                                             f"other outputs and inputs", S, i, "name")
            unit = e["unit"]
            if unit not in OUTPUT_UNITS:
                raise self.err(f"{pl}.unit", f"expected one of {', '.join(map(repr, OUTPUT_UNITS))}, got "
                                             f"{fmt(unit)}", S, i, "unit")
            has_c, has_p = "coordinate" in e, "point" in e
            if has_c == has_p:
                raise self.err(pl, "give exactly one of 'coordinate' (a coordinate's acceleration) and 'point' "
                                   "(the acceleration at a body point)", S, i)
            scale = self.parse_expr_safely(e, "scale", pl, S, i, default=None, allowed=pallowed)
            coord = point = None
            out_dims = ANGULAR_ACCELERATION if unit == "rad/s^2" else ACCELERATION
            if has_c:
                coord = e["coordinate"]
                if not isinstance(coord, str) or coord not in cnames:
                    raise self.err(f"{pl}.coordinate", f"unknown coordinate {fmt(coord)}; coordinates: "
                                                       f"{', '.join(sorted(cnames))}", S, i, "coordinate")
                cu = units[coord]
                if scale is None and (cu == "rad") != (unit == "rad/s^2"):
                    raise self.err(f"{pl}.unit", f"coordinate {coord!r} is in {cu!r}: its acceleration is in "
                                                 f"{'rad/s^2' if cu == 'rad' else 'g or in/s^2'} (or give a "
                                                 f"scale)", S, i, "unit")
            else:
                point = self.attachment(e, "point", pl, S, i, bnames, pallowed)
                if scale is None and unit == "rad/s^2":
                    raise self.err(f"{pl}.unit", "the acceleration at a point is in g or in/s^2 (or give a scale)",
                                   S, i, "unit")
            if scale is not None:
                moved = ACCELERATION if point is not None else tuple(
                    d + t for d, t in zip(self.dims[coord], (0, 0, -2)))
                self.kind_check(scale, tuple(a - b for a, b in zip(out_dims, moved)), pl, S, i, "scale",
                                f"the output's unit ({unit}) over the acceleration's "
                                f"({'in/s^2' if moved == ACCELERATION else 'rad/s^2'})")
            out.append(OutputSpec(nm, unit, coord, point, scale))
        self.unique([o.name for o in out], S, ents)
        return out

    def shake_order(self, tires):
        names = tuple(t.shake_input for t in tires)
        if "shake_inputs" not in self.d:
            return names
        v = self.d["shake_inputs"]
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise self.err("shake_inputs", f"expected a list of shake input names, got {fmt(v)}", key="shake_inputs")
        if sorted(v) != sorted(names):
            raise self.err("shake_inputs", f"must list each tire's shake input once: {', '.join(names)}; got "
                                           f"{', '.join(v)}", key="shake_inputs")
        return tuple(v)

    def soil(self):
        if "soil" not in self.d:
            return None
        s = self.table(self.d["soil"], "soil", key="soil")
        given = {}                  # own key -> the key it is written under (itself or in another unit)
        for k in s:
            own = k if k in SOIL_FIELDS else next((f for f in SOIL_FIELDS if str(k).startswith(_SOIL_BASE[f] + "_")),
                                                  None)
            if own is None:
                raise self.err("soil", f"unknown key(s) {str(k)!r}; allowed: {', '.join(SOIL_FIELDS)} (or the same "
                                       f"in another unit of its kind: diameter_mm, contact_area_m2, recovery_N_m)",
                               key=str(k))
            if own in given:
                raise self.err(f"soil.{k}", f"{_SOIL_BASE[own]} is given twice ({given[own]} and {k}): give one",
                               key=str(k))
            given[own] = k
        vals, written = {}, ()
        for own in SOIL_FIELDS:
            if own not in given:
                raise self.err("soil", f"missing required key {own!r} (the soil block needs "
                                       f"{', '.join(SOIL_FIELDS)}, each possibly in another unit)", key="soil")
            k = given[own]
            v = self.number(s, k, "soil")
            if not v > 0:
                raise self.err(f"soil.{k}", f"expected a number > 0, got {fmt(v)}", key=k)
            if k != own:
                try:
                    factor = conversion_factor(suffix_unit(k[len(_SOIL_BASE[own]) + 1:]),
                                               suffix_unit(own[len(_SOIL_BASE[own]) + 1:]))
                except UnitError as e:
                    raise self.err(f"soil.{k}", f"{e} (the soil block's {_SOIL_BASE[own]} is in "
                                                f"{suffix_unit(own[len(_SOIL_BASE[own]) + 1:])})", key=k) from None
                written += ((k, v),)
                v = v * factor
            vals[own] = float(v)
        return SoilSpec(**vals, written=written)
