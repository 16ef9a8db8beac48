"""The vehicles shipped with linveh: their names and their descriptions (``data/<name>.toml``).

Below the derivation (:mod:`symbolic` builds the seed's systems from these descriptions) and
the registry (:mod:`linveh.vehicles.registry`, which re-exports both functions).
"""

from __future__ import annotations

import functools
from pathlib import Path

from .._validate import ArgumentError
from .description import load_description

__all__ = ["DATA_DIR", "shipped_vehicles", "shipped_description"]

#: Folder of the shipped descriptions (``<name>.toml``).
DATA_DIR = Path(__file__).resolve().parent / "data"
#: The legacy coupled model (Python-built in ``symbolic/coupled.py``; no description).
_LEGACY = ("truck_trailer",)


@functools.lru_cache(maxsize=1)
def shipped_vehicles() -> tuple:
    """Names of the vehicles shipped with linveh: truck, trailer, truck_trailer, then the other descriptions."""
    extra = sorted(p.stem for p in DATA_DIR.glob("*.toml") if p.stem not in ("truck", "trailer"))
    return ("truck", "trailer", *_LEGACY, *extra)


@functools.lru_cache(maxsize=None)
def shipped_description(name):
    """The shipped :class:`~linveh.vehicles.description.VehicleDescription` of ``name``."""
    path = DATA_DIR / f"{name}.toml"
    if not path.is_file():
        raise ArgumentError(f"vehicle: no shipped description {name!r}; shipped: {', '.join(shipped_vehicles())}")
    return load_description(path)
