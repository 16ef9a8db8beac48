"""Vehicles as descriptions: what a vehicle is, written once, derived at run time.

* :func:`get_vehicle` returns the :class:`Vehicle` every analysis asks (channels, tires,
  tracks, parameters, structure) for a shipped name, a ``.toml``/``.json`` description, a
  :class:`VehicleDescription`, a structure or a Vehicle.
* :func:`load_description` reads and validates a description file (named errors,
  :class:`VehicleDescriptionError`); :class:`VehicleBuilder` builds one in Python.
* :mod:`linveh.vehicles.derive` derives a new description's model with sympy and caches the
  generated numpy code in the user cache folder.

See ARCHITECTURE.md, "Vehicles".
"""

from .builder import VehicleBuilder
from .description import VehicleDescription, VehicleDescriptionError, load_description
from .registry import Vehicle, get_vehicle, shipped_description, shipped_vehicles

__all__ = ["Vehicle", "get_vehicle", "shipped_vehicles", "shipped_description", "VehicleDescription",
           "VehicleDescriptionError", "load_description", "VehicleBuilder"]
