"""Measurement sets: read, write, and the seed's own field measurements.

* :func:`load_measurements` -- read a folder with ``manifest.json`` (strict:
  every error is a :class:`MeasurementError` naming file, row and column or JSON
  key; files confined to the folder, stated size limits and physical ranges; see
  :mod:`linveh.io.manifest` for the format);
* :meth:`MeasurementSet.save` -- write one (never overwrites unless asked);
* :func:`seed_measurements` -- Table C-1 of the seed as a measurement set.

Sets are of any vehicle (:func:`linveh.vehicles.get_vehicle`): the manifest names a shipped
vehicle or a description file inside the set folder, and every column, input and channel is
that vehicle's. ``VEHICLE_CHANNELS``, ``CHANNEL_COLUMN``, ``CHANNEL_UNITS`` and ``SHAKE_INPUTS``
remain as compatibility tables of the seed's two vehicles; nothing depends on them.
:func:`seed_measurements` and :data:`SEED_TRACE_LANES` are seed-specific by nature: the seed's
own field measurements of its trailer and truck.
"""

from __future__ import annotations

import importlib

from .csvread import MeasurementError, UNIFORM_RTOL
from .manifest import (CHANNEL_COLUMN, CHANNEL_UNITS, KINDS, SHAKE_INPUTS, VEHICLE_CHANNELS,
                       MeasurementSet, NAMED_SETS, PsdData, RideData, RmsData, Run, SEED_SET_DIR, Surface,
                       load_measurements)

# start-up: the writers are imported on first use (PEP 562); reading a profile or a set does not need them
_LAZY = {"save_measurements": "writer", "RunExistsError": "runs", "save_run": "runs", "write_time_history": "runs",
         "RecordingError": "recording", "import_recording": "recording"}


def __getattr__(name):
    if name not in _LAZY:
        raise AttributeError(f"module 'linveh.io' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    globals()[name] = value
    return value

__all__ = ["load_measurements", "save_measurements", "save_run", "write_time_history", "RunExistsError",
           "import_recording", "RecordingError",
           "seed_measurements", "MeasurementSet", "Surface",
           "Run", "RideData", "PsdData", "RmsData", "MeasurementError", "VEHICLE_CHANNELS",
           "CHANNEL_COLUMN", "CHANNEL_UNITS", "SHAKE_INPUTS", "KINDS", "UNIFORM_RTOL", "SEED_SET_DIR",
           "SEED_TRACE_LANES", "NAMED_SETS"]


#: The seed's surveyed traces under each vehicle's tires (Table A-1): vehicle -> surface -> lanes.
SEED_TRACE_LANES = {"trailer": {"hard": ("trailer",), "soft": ("center",)},
                    "truck": {"hard": ("left", "right"), "soft": ("left", "right")}}


def seed_measurements(vehicle, road="C") -> MeasurementSet:
    """The seed's field RMS values (Table C-1) as a measurement set.

    Parameters
    ----------
    vehicle : {"trailer", "truck"}
    road : {"C", "traces"}
        ``"C"`` (default): the surfaces as the seed's linear model saw them,
        roughness C of P(Ω) = C·Ω⁻²; ``"traces"``: the surveyed traces of
        Table A-1 under the vehicle's tires (trailer: the hard trailer lane and the
        soft centre lane; truck: the left and right lanes), whose own spectra and
        coherency then drive the model (:class:`linveh.terrain.ProfileSpectrum`).

    Returns
    -------
    MeasurementSet
        One ``rms`` run ("table_C1"); surfaces hard (C = 0.000014 ft, rigid) and
        soft (C = 0.000232 ft, soil "seed"), the C values of the seed's linear
        model (Table D-5), or the traces with the same soils. Entries the seed
        marks N/A are absent.
    """
    if vehicle not in VEHICLE_CHANNELS:
        raise ValueError(f"vehicle: expected one of {tuple(VEHICLE_CHANNELS)}, got {vehicle!r}")
    if road not in ("C", "traces"):
        raise ValueError(f"road: expected 'C' or 'traces', got {road!r}")
    ms = load_measurements(SEED_SET_DIR / f"seed_{vehicle}")
    if road == "traces":
        from linveh.terrain import seed_profile
        surfaces = {}
        for name, s in ms.surfaces.items():
            prs = tuple(seed_profile(name, lane) for lane in SEED_TRACE_LANES[vehicle][name])
            surfaces[name] = Surface(name, profile=prs[0] if len(prs) == 1 else prs, soil=s.soil,
                                     notes=f"the seed's surveyed {'/'.join(SEED_TRACE_LANES[vehicle][name])} "
                                           f"lane trace(s) of the {name} course (Table A-1)")
        ms.surfaces = surfaces
    return ms
