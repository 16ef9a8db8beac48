"""The effect catalog of the workbench: named, composable physical augmentations of the seed's models.

``VehicleModel(vehicle).with_effect(name, **values)`` composes; ``catalog()`` lists
the effects (``name -> class``); ``get(name)`` returns one. A user writes a new
effect in one file by subclassing :class:`Effect` and decorating it with
:func:`register` (see ``examples/custom_effect.py``).

Modules (one effect each): ``suspension_friction``, ``tire_envelopment``,
``lane_coherence``, ``input_scale``, ``bump_stop``, ``soil_compliance``,
``hitch_coupling``, ``constant_q_processing``.
"""

from linveh.effects.base import (Effect, VehicleModel, catalog, get, register, SEED_BAND_HZ,
                                 with_series_soil, seed_soil)

__all__ = ["Effect", "VehicleModel", "catalog", "get", "register", "SEED_BAND_HZ",
           "with_series_soil", "seed_soil"]
