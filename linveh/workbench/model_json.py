"""Save and load a composed :class:`~linveh.workbench.model.VehicleModel` as JSON.

Format (version 1)::

    {"format": "linveh.VehicleModel", "version": 1,
     "vehicle": "trailer",                           # or the vehicle's description (an object)
     "params": null | <ParameterSet.to_dict()>,      # the vehicle parameters (null = the seed's)
     "effects": [{"name": "tire_envelopment", "values": {"length_in": 8.0}}, ...]}

The vehicle is a shipped vehicle's name, or, for any other vehicle, its description
(:meth:`linveh.vehicles.VehicleDescription.to_dict`, the same keys as a description file), so
that the file is complete without the description file it came from. Effects are stored by
name with their parameter values, in composition order, and
rebuilt from the catalog (:func:`linveh.workbench.catalog`; a user's effect must be
registered with :func:`linveh.workbench.register` before loading) or, for
``parameter:<name>`` hypotheses, from the vehicle. Every problem of a file raises
:class:`ModelFileError` (a ``ValueError``) naming the file and the JSON location.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from linveh.params import ParameterSet
from linveh.vehicles.description import VehicleDescription

from .hypothesis import catalog
from .parameters import is_parameter

__all__ = ["FORMAT", "VERSION", "ModelFileError", "model_to_dict", "model_from_dict", "save_model", "load_model"]

FORMAT = "linveh.VehicleModel"
VERSION = 1
_KEYS = {"format", "version", "vehicle", "params", "effects"}


class ModelFileError(ValueError):
    """A VehicleModel JSON file that cannot be read (names the file and the location)."""


def model_to_dict(model) -> dict:
    """The JSON-ready description of ``model`` (see the module docstring)."""
    cat = catalog()
    effects = []
    for e, vals in model.effects:
        if not is_parameter(e.name) and cat.get(e.name) is not type(e):
            raise ValueError(f"model: effect {e.name!r} ({type(e).__name__}) is not the catalog's effect of that "
                             "name; register it with linveh.workbench.register so that it can be loaded")
        for k, v in vals.items():
            if not (isinstance(v, (int, float)) and math.isfinite(float(v))):
                raise ValueError(f"model: effect {e.name!r} value {k} = {v!r} is not a finite number")
        effects.append({"name": e.name, "values": {k: float(v) for k, v in vals.items()}})
    params = model.vehicle_params
    if isinstance(model.vehicle, str):
        vehicle = model.vehicle
    else:
        desc = getattr(model.vehicle, "description", None)
        if desc is None:
            raise ValueError(f"model: its vehicle {model.vehicle.name!r} has no description (built from a "
                             "structure only) and cannot be saved")
        vehicle = desc.to_dict()
    return {"format": FORMAT, "version": VERSION, "vehicle": vehicle,
            "params": None if params is None else params.to_dict(), "effects": effects}


def model_from_dict(d, origin="<dict>", *, cls):
    """Rebuild a VehicleModel from :func:`model_to_dict`'s form (:class:`ModelFileError` on problems).

    ``cls`` is the class to build (:class:`~linveh.workbench.model.VehicleModel` or a subclass; this
    module lies below it and does not import it): ``cls(vehicle, params, [])``, then ``with_effect``.
    """
    if not isinstance(d, dict):
        raise ModelFileError(f"{origin}: expected a JSON object, got {type(d).__name__}")
    unknown = sorted(set(d) - _KEYS)
    if unknown:
        raise ModelFileError(f"{origin}: unknown key(s) {unknown}; expected only {sorted(_KEYS)}")
    missing = sorted({"format", "version", "vehicle", "effects"} - set(d))
    if missing:
        raise ModelFileError(f"{origin}: missing key(s) {missing}")
    if d["format"] != FORMAT:
        raise ModelFileError(f"{origin}: format: expected {FORMAT!r}, got {d['format']!r}")
    if d["version"] != VERSION:
        raise ModelFileError(f"{origin}: version: this linveh reads version {VERSION}, got {d['version']!r}")
    params = d.get("params")
    if params is not None:
        try:
            params = ParameterSet.from_dict(params, origin=f"{origin}: params")
        except ValueError as err:
            raise ModelFileError(str(err)) from None
    if not isinstance(d["effects"], list):
        raise ModelFileError(f"{origin}: effects: expected a list, got {type(d['effects']).__name__}")
    effs = []
    for i, item in enumerate(d["effects"]):
        where = f"{origin}: effects[{i}]"
        if not isinstance(item, dict) or set(item) != {"name", "values"} or not isinstance(item["values"], dict):
            raise ModelFileError(f"{where}: expected {{\"name\": ..., \"values\": {{...}}}}, got {item!r}")
        effs.append((item["name"], item["values"]))
    vehicle = d["vehicle"]
    if isinstance(vehicle, dict):
        try:
            vehicle = VehicleDescription.from_dict(vehicle, source=f"{origin}: vehicle")
        except ValueError as err:
            raise ModelFileError(str(err)) from None
    elif not isinstance(vehicle, str):
        raise ModelFileError(f"{origin}: vehicle: expected a shipped vehicle's name or a vehicle description "
                             f"(an object), got {type(vehicle).__name__}")
    try:
        model = cls(vehicle, params, [])
        for i, (name, values) in enumerate(effs):
            try:
                model = model.with_effect(name, **values)
            except (ValueError, TypeError) as err:
                raise ModelFileError(f"{origin}: effects[{i}] ({name!r}): {err}") from None
    except ModelFileError:
        raise
    except ValueError as err:
        raise ModelFileError(f"{origin}: {err}") from None
    return model


def save_model(model, path, overwrite=False) -> Path:
    """Write ``model`` as JSON to ``path`` (refuses to overwrite unless ``overwrite=True``)."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path}: exists; pass overwrite=True to replace it")
    text = json.dumps(model_to_dict(model), indent=2) + "\n"
    path.write_text(text)
    return path


def load_model(path, *, cls):
    """Read a VehicleModel written by :func:`save_model` (``cls`` as :func:`model_from_dict`)."""
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"{path}: file not found; expected a VehicleModel JSON file")
    try:
        d = json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ModelFileError(f"{path}: invalid JSON: {err.msg} (line {err.lineno}, column {err.colno})") from None
    return model_from_dict(d, origin=str(path), cls=cls)
