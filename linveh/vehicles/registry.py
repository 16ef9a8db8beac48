"""The vehicle registry: every analysis asks :func:`get_vehicle` what a vehicle is.

A :class:`Vehicle` answers the questions the analyses used to answer by naming
``"truck"`` or ``"trailer"``: its parameters, its :class:`~linveh.vehicles.structure.VehicleStructure`,
its measurement channels and their units and CSV columns, its tires and the tracks they
run on, its shake inputs, the soil data of its tires, its mode names and seed
frequencies, the parameters a diagnosis may vary and the features it has (a hitch).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import _generated
from .._validate import ArgumentError, ArgumentTypeError, fmt
from ..params import Parameter, ParameterSet
from ..channels import COLUMN_SUFFIX
from ..units import G_IN_S2, UnitError, conversion_factor
from .derive import check_function, model_function
from .description import VehicleDescription, load_description
from .shipped import _LEGACY, DATA_DIR, shipped_description, shipped_vehicles
from .structure import VehicleStructure, structure_from_matrices

__all__ = ["Vehicle", "get_vehicle", "shipped_vehicles", "shipped_description", "COLUMN_SUFFIX", "DATA_DIR"]

# COLUMN_SUFFIX (CSV column suffix of each acceleration unit): linveh.channels, re-exported.


class Vehicle:
    """A vehicle as the analyses see it (read-only; obtain one with :func:`get_vehicle`).

    Attributes
    ----------
    name : str
        The description's name (``"truck"``), also ``structure().vehicle``.
    description : VehicleDescription or None
        The description it was built from (None for the legacy ``truck_trailer``).
    key : str
        Content key of the description (16 hex digits; the name for legacy vehicles).
    channels : tuple of str
        Acceleration outputs (measurement channels), in order.
    channel_units : dict
        Channel -> unit ("g", "rad/s^2", "in/s^2").
    tires : tuple of str
        Tire names in structure order.
    tire_track : dict
        Tire -> track name.
    tracks : tuple of str
        Track names, left-most (largest y) first.
    profile_columns : tuple of str
        Elevation columns of a profile CSV: ``("z_ft",)`` for one track, else ``<track>_ft``.
    shake_inputs : tuple of str
        Shake-CSV input names; ``shake_input_tire`` maps each to its tire.
    soil_tire : dict or None
        ``diameter_in, deflection_in, width_in, contact_area_ft2, recovery_lb_in`` of the
        tires for the seed-soil derivation, or None.
    mode_names : dict
        dof -> mode name; ``seed_modes`` mode name -> seed frequency (Hz).
    identifiable : tuple of str
        Parameters a parameter hypothesis may vary.
    hitch : bool
        Whether the vehicle is hinged at a fixed hitch (the seed's trailer).
    """

    __slots__ = ("_name", "_description", "_key", "_params", "_positive", "_lower", "_function",
                 "_channels", "_channel_units", "_tires", "_tire_track", "_tracks", "_shake_inputs",
                 "_shake_input_tire", "_soil_tire", "_mode_names", "_seed_modes", "_identifiable",
                 "_hitch", "_checks")

    def __init__(self, *, name, key, params, function, channels, channel_units, tires, tire_track,
                 tracks, shake_inputs, shake_input_tire, soil_tire=None, mode_names=None, seed_modes=None,
                 identifiable=(), hitch=False, description=None, positive=(), lower=None, checks=()):
        self._name = str(name)
        self._description = description
        self._key = str(key)
        self._params = tuple(params)          # Parameter objects, in order
        self._positive = frozenset(positive)  # names that must be > 0
        self._lower = dict(lower or {})       # name -> physical lower bound (>=)
        self._function = function             # p -> matrix dict (linveh._generated convention)
        self._channels = tuple(channels)
        self._channel_units = dict(channel_units)
        self._tires = tuple(tires)
        self._tire_track = dict(tire_track)
        self._tracks = tuple(tracks)
        self._shake_inputs = tuple(shake_inputs)
        self._shake_input_tire = dict(shake_input_tire)
        self._soil_tire = None if soil_tire is None else dict(soil_tire)
        self._mode_names = dict(mode_names or {})
        self._seed_modes = dict(seed_modes or {})
        self._identifiable = tuple(identifiable)
        self._hitch = bool(hitch)
        self._checks = tuple(checks)          # (what, callable(values) -> float, strict) extra value checks

    def __setattr__(self, name, value):
        if name in Vehicle.__slots__ and not hasattr(self, name):
            object.__setattr__(self, name, value)
        else:
            raise AttributeError(f"Vehicle is read-only (cannot set {name!r})")

    # ------------------------------------------------------------------ identity
    name = property(lambda self: self._name)
    description = property(lambda self: self._description)
    key = property(lambda self: self._key)

    def __repr__(self):
        return (f"Vehicle({self._name!r}, key={self._key!r}, channels={self._channels}, tires={self._tires}, "
                f"tracks={self._tracks})")

    def __reduce__(self):
        # pickled (e.g. to study workers) as what get_vehicle() rebuilds it from; the model function is
        # compiled again there (from the cache for a new description)
        if self._name in shipped_vehicles() and (self._description is None
                                                 or self._description.content_key() == self._key):
            return (get_vehicle, (self._name,))
        return (get_vehicle, (self._description,))

    # ------------------------------------------------------------------ parameters and structure
    def default_params(self):
        """Default :class:`~linveh.params.ParameterSet` (values, units, bounds, sources)."""
        return ParameterSet(self._params, name=self._name)

    def check_params(self, ps):
        """Check a parameter set before any matrix is built (see :func:`linveh.models.check_params`)."""
        for name, p in ps.items():
            if name in self._positive and not p.value > 0:
                raise ArgumentError(f"params: {name} must be > 0 {p.unit} (a mass, inertia, spring rate or "
                                    f"length; 0 makes the model singular), got {fmt(p.value)}")
            lo = self._lower.get(name)
            if lo is not None and p.value < lo:
                raise ArgumentError(f"params: {name} must be >= {fmt(lo)} {p.unit}, got {fmt(p.value)}")
        if self._checks:
            vals = ps.values()
            for what, fn, strict in self._checks:
                try:
                    v = float(fn(vals))
                except KeyError:
                    continue              # a missing parameter is reported by structure()
                if (strict and not v > 0) or v < 0:
                    raise ArgumentError(f"params: {what} of {self._name!r} must be {'>' if strict else '>='} 0, "
                                        f"got {fmt(v)}")
        return ps

    def resolve_params(self, params):
        """The checked :class:`~linveh.params.ParameterSet` from a ``params`` argument.

        ``params``: None (defaults), a ParameterSet, a dict of overrides of the defaults or a
        ParameterSet JSON path (as :func:`linveh.models.structure`). An override is a number in
        the parameter's unit (``default_params()[name].unit``: linveh's, lb*s^2/in for a mass,
        whatever unit the description was written in), or a value with its unit, ``(400, "kg")``,
        converted (:func:`linveh.units.to_internal`; a unit of another kind is refused).
        """
        if params is None:
            return self.default_params()
        if isinstance(params, ParameterSet):
            ps = params
        elif isinstance(params, dict):
            bad = [k for k in params if not isinstance(k, str)]
            if bad:
                raise ArgumentTypeError(f"params: parameter names must be strings, got {fmt(bad)}")
            ps = self.default_params()
            unknown = [k for k in params if k not in ps]
            if unknown:
                raise ArgumentError(f"params: unknown parameter(s) {', '.join(map(repr, unknown))} for "
                                    f"{self._name!r}; known: {', '.join(ps)}")
            params = {k: _in_own_unit(k, v, ps[k].unit) for k, v in params.items()}
            try:
                ps = ps.replace(**params)
            except ArgumentError as e:
                raise type(e)(f"params: {e}") from None
        elif isinstance(params, (str, Path)):
            ps = ParameterSet.from_json(params)
        else:
            raise ArgumentTypeError(f"params: expected None, a ParameterSet, a dict of overrides or a JSON path; "
                                    f"got {fmt(params)}")
        return self.check_params(ps)

    def _model_function(self):
        fn = self._function
        if fn is None:                          # a new description: derived (or read from the cache) on first use
            fn, _ = model_function(self._description)
            object.__setattr__(self, "_function", fn)
        return fn

    def matrices(self, values):
        """The numeric matrix dict of the model for parameter ``values`` (name -> float)."""
        return self._model_function()(values)

    def structure(self, params=None):
        """The :class:`~linveh.models.VehicleStructure` (``params`` as :meth:`resolve_params`)."""
        ps = self.resolve_params(params)
        try:
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                mats = self.matrices(ps.values())
        except KeyError as e:
            raise ArgumentError(f"params: missing parameter {e.args[0]!r} for {self._name!r}") from None
        except ZeroDivisionError:
            raise ArgumentError(f"params: a parameter of {self._name!r} divides by zero (a length or mass "
                                f"of 0?)") from None
        return structure_from_matrices(self._name, mats, ps)

    # ------------------------------------------------------------------ channels
    channels = property(lambda self: self._channels)
    channel_units = property(lambda self: dict(self._channel_units))

    def channel_column(self, channel) -> str:
        """CSV column of a channel: ``<channel>_<unit suffix>`` (``bounce_g``, ``pitch_rad_s2``)."""
        if channel not in self._channel_units:
            raise ArgumentError(f"channel: {self._name!r} has the channels {', '.join(self._channels)}, "
                                f"got {fmt(channel)}")
        return f"{channel}_{COLUMN_SUFFIX[self._channel_units[channel]]}"

    # ------------------------------------------------------------------ tires and tracks
    tires = property(lambda self: self._tires)
    tire_track = property(lambda self: dict(self._tire_track))
    tracks = property(lambda self: self._tracks)
    n_tracks = property(lambda self: len(self._tracks))

    @property
    def profile_columns(self):
        if len(self._tracks) == 1:
            return ("z_ft",)
        return tuple(f"{t}_ft" for t in self._tracks)

    shake_inputs = property(lambda self: self._shake_inputs)
    shake_input_tire = property(lambda self: dict(self._shake_input_tire))
    soil_tire = property(lambda self: None if self._soil_tire is None else dict(self._soil_tire))

    # ------------------------------------------------------------------ modes, identification, features
    mode_names = property(lambda self: dict(self._mode_names))
    seed_modes = property(lambda self: dict(self._seed_modes))
    identifiable = property(lambda self: self._identifiable)
    hitch = property(lambda self: self._hitch)


# ---------------------------------------------------------------------------------------------------------
# Shipped descriptions and the registry

_BY_KEY = {}        # content key -> Vehicle
_BY_NAME = {}       # name -> Vehicle of descriptions loaded in this process
_BY_PATH = {}       # (resolved path, mtime_ns, size) -> content key
_SHIPPED_CACHE = {}


def _in_own_unit(name, v, unit):
    """An override ``(value, unit)`` as a number in ``unit``; anything else as is (checked later)."""
    if not (isinstance(v, tuple) and len(v) == 2 and isinstance(v[1], str)):
        return v
    value, given = v
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ArgumentTypeError(f"params: {name}: expected (number, unit) such as (400, \"kg\"), got {fmt(v)}")
    try:
        return float(value) * conversion_factor(given.strip(), unit or "")
    except UnitError as e:
        raise ArgumentError(f"params: {name}: {e} ({name} is in {unit or 'no unit'})") from None


def _params_of(desc, prefix=""):
    return [Parameter(prefix + p.name, p.value, p.unit, p.source, min=p.min, max=p.max, description=p.description)
            for p in desc.parameters]


def _g_param():
    return Parameter("g", G_IN_S2, "in/s^2", "linveh.units.G_IN_S2", min=1e-6, description="standard gravity")


def _value_checks(desc):
    """(what, fn(values), strict) of the masses, inertias and element rates of a description."""
    checks = []
    for b in desc.bodies:
        checks.append((f"the mass of body {b.name!r} ({b.mass})", b.mass.evaluate, True))
        for k in ("I_pitch", "I_roll"):
            e = getattr(b, k)
            if e.names:
                checks.append((f"{k} of body {b.name!r} ({e})", e.evaluate, False))
    for e in desc.suspensions:
        for k in ("k", "c"):
            x = getattr(e, k)
            if x.names:
                checks.append((f"{k} of suspension {e.name!r} ({x})", x.evaluate, False))
    for t in desc.tires:
        if t.k.names:
            checks.append((f"k of tire {t.name!r} ({t.k})", t.k.evaluate, True))
        if t.c.names:
            checks.append((f"c of tire {t.name!r} ({t.c})", t.c.evaluate, False))
    return checks


def _shipped_function(desc):
    """linveh._generated's function when it is this description's model, else None."""
    fn = getattr(_generated, desc.name, None)
    if fn is None or check_function(fn, desc) is not None:
        return None
    return fn


def _from_description(desc, function=None):
    tracks = desc.tracks_left_first()
    return Vehicle(
        name=desc.name, key=desc.content_key(), description=desc, params=_params_of(desc) + [_g_param()],
        function=function, positive={p.name for p in desc.parameters if p.positive} | {"g"},
        lower={p.name: p.min for p in desc.parameters if p.min != -math.inf},
        checks=_value_checks(desc),
        channels=tuple(o.name for o in desc.outputs), channel_units={o.name: o.unit for o in desc.outputs},
        tires=tuple(t.name for t in desc.tires), tire_track={t.name: t.track for t in desc.tires},
        tracks=tracks, shake_inputs=desc.shake_inputs,
        shake_input_tire={t.shake_input: t.name for t in desc.tires},
        soil_tire=None if desc.soil is None else desc.soil.as_dict(),
        mode_names={c.name: c.mode for c in desc.coordinates if c.mode is not None},
        seed_modes={c.mode: c.seed_hz for c in desc.coordinates if c.mode is not None and c.seed_hz is not None},
        identifiable=tuple(p.name for p in desc.parameters if p.identify), hitch=desc.hitch)


def _truck_trailer():
    truck, trailer = get_vehicle("truck"), get_vehicle("trailer")
    td, rd = truck.description, trailer.description
    params = _params_of(td) + _params_of(rd, "trailer_") + [
        Parameter("hitch_behind_rear_axle", 40.0, "in", "choice: not in the seed; M37 pintle near the rear bumper",
                  min=0.0, max=math.inf, description="rear axle to pintle hitch"), _g_param()]
    positive = {p.name for p in td.parameters if p.positive} | {"trailer_" + p.name for p in rd.parameters
                                                                 if p.positive} | {"g"}
    lower = {p.name: p.min for p in params if p.min != -math.inf and p.name != "g"}
    chans = tuple(f"truck_{c}" for c in truck.channels) + tuple(f"trailer_{c}" for c in trailer.channels)
    units = {**{f"truck_{c}": u for c, u in truck.channel_units.items()},
             **{f"trailer_{c}": u for c, u in trailer.channel_units.items()}}
    tires = truck.tires + ("trailer",)
    tt = dict(truck.tire_track, trailer="trailer")
    return Vehicle(
        name="truck_trailer", key="truck_trailer", params=params, function=_generated.truck_trailer,
        positive=positive, lower=lower, channels=chans, channel_units=units, tires=tires, tire_track=tt,
        tracks=(truck.tracks[0], "trailer", *truck.tracks[1:]), shake_inputs=tires,
        shake_input_tire={t: t for t in tires}, soil_tire=None,
        mode_names=dict(truck.mode_names, z_tb="trailer_sprung", z_tw="trailer_unsprung"),
        seed_modes=dict(truck.seed_modes, **{f"trailer_{k}": v for k, v in trailer.seed_modes.items()}),
        identifiable=(), hitch=False)


def _shipped(name):
    v = _SHIPPED_CACHE.get(name)
    if v is None:
        if name in _LEGACY:
            v = _truck_trailer()
        else:
            desc = shipped_description(name)
            v = _from_description(desc, _shipped_function(desc))
            _BY_KEY.setdefault(v.key, v)
        _SHIPPED_CACHE[name] = v
    return v


def _of_description(desc):
    key = desc.content_key()
    v = _BY_KEY.get(key)
    if v is not None:
        return v
    if desc.name in shipped_vehicles():
        ship = _shipped(desc.name)
        if ship.key == key:
            return ship
        raise ArgumentError(f"{desc.source}: name: {desc.name!r} is the name of a shipped vehicle; a changed "
                            f"description needs a name of its own (e.g. {desc.name + '_mine'!r})")
    v = _from_description(desc)
    _BY_KEY[key] = v
    _BY_NAME[desc.name] = v
    return v


def _of_path(vehicle, base_dir):
    p = Path(vehicle)
    if base_dir is not None:
        base = Path(base_dir).resolve()
        full = (p if p.is_absolute() else base / p).resolve()
        if not full.is_relative_to(base):
            raise ArgumentError(f"vehicle: the description {str(vehicle)!r} lies outside the folder "
                                f"{str(base_dir)!r}")
        label = str(vehicle) if p.is_absolute() else str(Path(base_dir) / p)
    else:
        full, label = p.resolve(), str(vehicle)
    try:
        st = full.stat()
        cache_key = (str(full), st.st_mtime_ns, st.st_size)
    except OSError:
        cache_key = None
    if cache_key is not None and cache_key in _BY_PATH and _BY_PATH[cache_key] in _BY_KEY:
        return _BY_KEY[_BY_PATH[cache_key]]
    desc = load_description(full, label=label)
    v = _of_description(desc)
    if cache_key is not None:
        _BY_PATH[cache_key] = v.key
    return v


def get_vehicle(vehicle, base_dir=None) -> Vehicle:
    """The :class:`Vehicle` of a name, description file, description, structure or Vehicle.

    Parameters
    ----------
    vehicle : str, Path, VehicleDescription, Vehicle or VehicleStructure
        A shipped name (:func:`shipped_vehicles`), a ``.toml``/``.json`` description path, a
        description, a Vehicle (returned as is) or a structure (its vehicle: a shipped one, a
        description loaded in this process, else a Vehicle made from the structure alone).
    base_dir : str or Path, optional
        Folder against which a relative description path is resolved; the path must then lie
        inside it.

    Returns
    -------
    Vehicle
        Cached per content key: calling again is cheap.

    Raises
    ------
    ArgumentError
        Unknown name (the shipped ones listed, and that a .toml/.json path is accepted), a
        description with a mistake (:class:`~linveh.vehicles.description.VehicleDescriptionError`).
    """
    if isinstance(vehicle, Vehicle):
        return vehicle
    if isinstance(vehicle, VehicleStructure):
        name = vehicle.vehicle
        if name in shipped_vehicles():
            v = _shipped(name)
        else:
            v = _BY_NAME.get(name)
        if v is not None and v.tires == tuple(vehicle.tires) and set(v.channels) == set(vehicle.outputs):
            return v
        return _from_structure(vehicle)
    if isinstance(vehicle, VehicleDescription):
        return _of_description(vehicle)
    if isinstance(vehicle, str) and vehicle in shipped_vehicles():
        return _shipped(vehicle)
    if isinstance(vehicle, (str, Path)) and Path(vehicle).suffix.lower() in (".toml", ".json"):
        return _of_path(vehicle, base_dir)
    raise ArgumentError(f"vehicle: expected a shipped vehicle ({', '.join(shipped_vehicles())}), a .toml or .json "
                        f"vehicle description path, a VehicleDescription, a Vehicle or a VehicleStructure; "
                        f"got {fmt(vehicle)}")


def _from_structure(s):
    """A Vehicle made from a structure alone (a user variant without a description)."""
    ys = sorted({float(y) for y in s.tire_y_in}, reverse=True)
    tracks = (("center",) if len(ys) == 1 else ("left", "right") if len(ys) == 2
              else tuple(f"track_{i}" for i in range(len(ys))))
    track_of = dict(zip(ys, tracks))

    def function(values):   # pragma: no cover - _StructureVehicle.structure never calls it
        raise ArgumentError(f"vehicle: {s.vehicle!r} has no parameterized model")

    return _StructureVehicle(s, name=s.vehicle, key=s.vehicle, params=[s.params[n] for n in s.params],
                             function=function, channels=tuple(s.outputs),
                             channel_units={n: u for n, (_, u, _) in s.outputs.items()}, tires=s.tires,
                             tire_track={t: track_of[float(y)] for t, y in zip(s.tires, s.tire_y_in)},
                             tracks=tracks, shake_inputs=s.tires, shake_input_tire={t: t for t in s.tires})


class _StructureVehicle(Vehicle):
    __slots__ = ("_struct",)

    def __init__(self, struct, **kw):
        super().__init__(**kw)
        object.__setattr__(self, "_struct", struct)

    def __reduce__(self):
        return (get_vehicle, (self._struct,))

    def structure(self, params=None):
        if params is None:
            return self._struct
        raise ArgumentError(f"params: {self._name!r} was built from a VehicleStructure only; it has no "
                            f"parameterized model (params must be None)")
