"""Compatibility name for the workbench's effect API: ``from linveh.effects import VehicleModel`` keeps working.

The workbench lives in :mod:`linveh.workbench` (hypothesis protocol and catalog, composed model,
comparison, diagnosis); the effects themselves in :mod:`linveh.workbench.effects`.
"""

from linveh.workbench import (Effect, VehicleModel, catalog, get, register, SEED_BAND_HZ,
                              with_series_soil, seed_soil)

__all__ = ["Effect", "VehicleModel", "catalog", "get", "register", "SEED_BAND_HZ",
           "with_series_soil", "seed_soil"]
