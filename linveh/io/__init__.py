"""Measurement sets: read, write, and the seed's own field measurements.

* :func:`load_measurements` -- read a folder with ``manifest.json`` (strict:
  every error names file, row and column; see :mod:`linveh.io.manifest` for the
  format);
* :meth:`MeasurementSet.save` -- write one (never overwrites unless asked);
* :func:`seed_measurements` -- Table C-1 of the seed as a measurement set.
"""

from __future__ import annotations

from pathlib import Path

from .csvread import MeasurementError, UNIFORM_RTOL
from .manifest import (CHANNEL_COLUMN, CHANNEL_UNITS, KINDS, SHAKE_INPUTS, VEHICLE_CHANNELS,
                       MeasurementSet, PsdData, RideData, RmsData, Run, Surface, load_measurements)
from .writer import save_measurements

__all__ = ["load_measurements", "save_measurements", "seed_measurements", "MeasurementSet", "Surface",
           "Run", "RideData", "PsdData", "RmsData", "MeasurementError", "VEHICLE_CHANNELS",
           "CHANNEL_COLUMN", "CHANNEL_UNITS", "SHAKE_INPUTS", "KINDS", "UNIFORM_RTOL", "SEED_SET_DIR"]

#: Folder of the seed's measurement sets (package data).
SEED_SET_DIR = Path(__file__).resolve().parent.parent / "data" / "measurements"


def seed_measurements(vehicle) -> MeasurementSet:
    """The seed's field RMS values (Table C-1) as a measurement set.

    Parameters
    ----------
    vehicle : {"trailer", "truck"}

    Returns
    -------
    MeasurementSet
        One ``rms`` run ("table_C1"); surfaces hard (C = 0.000014 ft, rigid) and
        soft (C = 0.000232 ft, soil "seed"), the C values of the seed's linear
        model (Table D-5). Entries the seed marks N/A are absent.
    """
    if vehicle not in VEHICLE_CHANNELS:
        raise ValueError(f"vehicle: expected one of {tuple(VEHICLE_CHANNELS)}, got {vehicle!r}")
    return load_measurements(SEED_SET_DIR / f"seed_{vehicle}")
