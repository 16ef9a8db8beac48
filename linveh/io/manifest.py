"""Measurement sets: the manifest, the run files, and the objects they load into.

A measurement set is a folder holding ``manifest.json`` and the files it names::

    {"vehicle": "trailer",                         # or "my_car.toml": a description in the folder
     "surfaces": {"hard": {"roughness_C_ft": 1.4e-5},
                  "soft": {"roughness_C_ft": 2.32e-4, "soil": "seed"},
                  "course": {"profile_csv": "course.csv"},
                  "belgian": {"crg": "road.crg", "crg_offset_m": 0.0}},
     "runs": [{"id": "hard-3", "kind": "ride", "surface": "hard", "speed_mph": 3.0, "csv": "hard-3.csv"},
              {"id": "hard-3-psd", "kind": "psd", "surface": "hard", "speed_mph": 3.0, "csv": "hard-3-psd.csv"},
              {"id": "lab", "kind": "shake", "csv": "shake.csv"},
              {"id": "field", "kind": "rms", "csv": "rms.csv"}]}

Manifest rules
--------------
* Required keys: ``vehicle``, ``surfaces`` (an object, possibly empty for a
  shake-only set) and ``runs`` (a non-empty list). Optional: ``notes`` (any JSON
  value, kept in :attr:`MeasurementSet.notes`) and ``provenance`` (an object: where
  the set's data come from, kept in :attr:`MeasurementSet.provenance`; ``linveh import``
  (:mod:`linveh.io.recording`) writes ``written_by``, ``source`` (``file``, ``sha256``,
  ``format``, ``bytes``), ``mapping`` (the mapping as read), ``mapping_file``,
  ``mapping_sha256``, ``resampling`` (``from_hz``, ``to_hz``, ``method``) and ``windows``
  (per run: ``id``, ``start_s``, ``end_s``, ``samples``, ``surface``, ``speed_mph``)).
  Any other key is an error (a misspelt key must not be silently ignored).
* ``vehicle`` is a shipped vehicle's name (:func:`linveh.vehicles.shipped_vehicles`:
  ``"trailer"``, ``"truck"``, ...) or the path of a vehicle description (``.toml`` or
  ``.json``, :mod:`linveh.vehicles`) **relative to the set folder and inside it**, under
  the same rules as every other file of the set (see "Files and paths"). A description
  that does not load is refused naming the manifest key ``vehicle`` and the
  description's own error (file and place in it). Every column, input and channel
  below is the vehicle's (:class:`linveh.vehicles.Vehicle`): no vehicle is named in
  this module.
* A surface has exactly one of ``roughness_C_ft`` (the seed's C, ft, > 0),
  ``crg`` (an ASAM OpenCRG road surface file, :func:`linveh.terrain.read_crg`; the tracks
  under the vehicle's tires are taken from it, :meth:`~linveh.terrain.RoadSurface.profiles`,
  with the vehicle's centreline ``crg_offset_m`` (m, left positive, default 0) from the
  file's reference line; ``crg_offset_m`` only with ``crg``) or
  ``profile_csv`` (columns ``x_ft`` then the vehicle's
  :attr:`~linveh.vehicles.Vehicle.profile_columns`: ``z_ft`` for a one-track vehicle
  such as the trailer, ``<track>_ft`` per track otherwise, the truck's
  ``left_ft,right_ft``; ``x_ft`` uniform; any of them may be in another length unit,
  ``x_m``, ``z_mm``, converted to ft), optionally ``soil`` ("seed" or an object of
  soil parameter values, numbers; absent = rigid; it applies under every tire) and
  ``notes`` (any JSON; :func:`linveh.io.save_run` writes ``notes["road"]``: the generator, C and
  seed of a random road a linveh run was driven on -- a record for the reader, the comparison uses
  only ``roughness_C_ft`` / ``profile_csv`` / ``crg``).
* A run has ``id`` (unique text), ``kind`` (ride, psd, shake, rms), ``csv``
  (path relative to the folder) and, for ride and psd runs, ``surface`` (a
  surface of the manifest) and ``speed_mph`` (> 0); optional ``notes``.
  Shake and rms runs take no surface/speed (an rms CSV names them per row).

Run files (columns carry units; channel names inside linveh do not):

* ride: ``t_s`` first (uniform within :data:`~linveh.io.csvread.UNIFORM_RTOL`),
  then one or more of the vehicle's channel columns
  (:meth:`~linveh.vehicles.Vehicle.channel_column`: ``<channel>_g``,
  ``<channel>_rad_s2`` or ``<channel>_in_s2`` by the channel's unit; trailer
  ``bounce_g, pitch_rad_s2, wheel_g``; truck ``bounce_g, pitch_rad_s2, roll_rad_s2``;
  a channel may be in another unit of its kind, ``bounce_m_s2``, ``pitch_deg_s2``, converted
  to the channel's unit with linveh's g, 386.09 in/s² (:mod:`linveh.io.columns`); a suffix of
  the wrong kind or an unknown unit is refused naming the column);
* psd: ``f_hz`` first (>= 0, strictly increasing), then channel columns holding
  one-sided PSDs (unit²/Hz, >= 0; another unit of the channel's kind converted by its factor squared);
* shake: read by :meth:`linveh.shake.result.ShakeResult.from_csv` (one reader),
  then checked against the vehicle's inputs
  (:attr:`~linveh.vehicles.Vehicle.shake_inputs`: trailer ``tire``; truck
  ``rf, lf, rr, lr``) and channels;
* rms: ``surface,speed_mph,channel,rms`` (channel without unit suffix, rms > 0 in
  the channel's unit); the surface must be one of the manifest's; a repeated
  (surface, speed, channel) is an error.

Every problem raises :class:`~linveh.io.csvread.MeasurementError` (a ValueError)
naming the file, the row (CSV rows counted from 1 = header; for the manifest a
JSON location such as ``runs[2] (id 'hard-3')``) and the column or key.

Files and paths
---------------
* Every file of a set (``manifest.json``, a ``vehicle`` description, each ``csv``,
  each ``profile_csv``, each ``crg``) lies inside the set's folder **after resolving symbolic links**: an absolute
  path, a ``..`` component, a backslash, a link that leads out of the folder, a
  path over 255 characters (or a component over 255 bytes) and anything but a
  regular file are refused naming the manifest key, before anything is opened;
  an outside file is never read, so its content never appears in a message.
* Text is UTF-8 with or without BOM (the BOM is dropped); another encoding is
  refused naming the byte offset of the first non-UTF-8 byte. LF, CRLF and CR
  line ends are all read.
* The CSV rules (strict decimal numbers -- no ``1_000``, no ``１２`` --, no blank
  or ragged rows, no unknown or repeated columns) are those of
  :mod:`linveh.io.csvread`. **Repeated rows are refused in every kind of file**:
  a ``t_s``, ``f_hz`` or ``x_ft`` that repeats, an rms (surface, speed_mph,
  channel) or a shake (level, input, freq_hz, channel) that repeats.
* JSON: a key repeated in one object is refused; integers of more than 20 digits
  are read as floats (then refused by the ranges); NaN/Infinity are refused
  where a number belongs; a list or object where text belongs is refused naming
  the key; every object takes only its known keys (the message lists them),
  ``soil`` included (:data:`SOIL_KEYS`: ``"soil": {"k_lb_inch": 5}`` is an error,
  not the seed soil).

Size limits (refused with a named error before reading past them)
-----------------------------------------------------------------
=============================  ==============================================
manifest.json                  1 MiB (:data:`MAX_MANIFEST_BYTES`), JSON nesting
                               20 levels (:data:`MAX_JSON_DEPTH`)
vehicle description            1 MiB (:data:`MAX_DESCRIPTION_BYTES`), JSON
                               nesting 20 levels
runs, surfaces                 1000 runs (:data:`MAX_RUNS`), 100 surfaces
one CSV file                   64 MiB, 2,000,000 data rows, cells of 100
                               characters (:mod:`linveh.io.csvread`)
one CRG file                   256 MiB (:data:`linveh.terrain.crg.MAX_CRG_BYTES`)
all files of a set             512 MiB (:data:`MAX_SET_BYTES`)
ids, surface names             100 characters, no control characters
=============================  ==============================================

Physical ranges (:data:`LIMITS`; inclusive; chosen so that any real vehicle test
fits, and a value beyond them is a typo or a unit error, not a measurement)
------------------------------------------------------------------------------
=====================================  =======================  ==========================================
value                                  range                    reason
=====================================  =======================  ==========================================
``speed_mph`` (runs, rms rows)         0.1 to 200 mph           the public API's speed range
``roughness_C_ft``                     1e-9 to 1 ft             the API's range; ISO 8608 class H ~0.017 ft
ride ``*_g`` cells, rms in g           abs <= 100 g             beyond a ride accelerometer's range
ride ``*_rad_s2`` cells, rms rad/s²    abs <= 10,000 rad/s²     100 g at 3.9 in from the axis
ride ``*_in_s2`` cells, rms in/s²      abs <= 38,609 in/s²      100 g
rms values                             >= 1e-9 (g or rad/s²)    below any sensor's noise floor
ride ``t_s``                           abs <= 1e10 s            covers Unix time stamps
ride sample rate 1/step                1 Hz to 20 kHz           below 1 Hz no ride band; Nyquist <= 1e4 Hz
ride samples                           >= 16                    the comparison's Welch segments
ride channel, profile lane, psd        not constant (not all 0) a dead sensor or a placeholder
psd ``f_hz``                           0, or 0.001 to 1e4 Hz    the public API's frequency range
psd values                             0 to 1e8 unit²/Hz        a 100 g sine in a 1e-4 Hz bin is 5e7
psd rows                               >= 2 with f_hz > 0       a spectrum
profile ``x_ft``                       abs <= 1e7 ft            1,900 miles of road
profile heights ``*_ft``               abs <= 30,000 ft         elevations on Earth
profile spacing                        0.001 to 100 ft          profilometers, the seed's 5 and 15 in
``crg_offset_m``                       abs <= 100 m             wider than any road
soil ``k_lb_in`` (and aliases)         1 to 1e7 lb/in           seed 715 and 995; 1e7 is rigid
soil ``c_lb_s_in``                     0 to 1e5 lb·s/in         seed 29 and 37
soil ``m_e_lb_s2_in``                  1e-6 to 100 lb·s²/in     seed 0.007 and 0.010
shake ``freq_hz``                      0.001 to 10,000 Hz       the API's frequency range
shake ``input_disp_pp_in``             1e-9 to 100 in           0.025 nm to a shaker's stroke
shake ``gain``                         1e-9 to 10,000 per g     output over input acceleration
shake ``phase_deg``                    abs <= 3600 deg          ten turns of unwrapped phase
=====================================  =======================  ==========================================
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from linveh._validate import FREQ_HZ_LIMITS, ArgumentError, fmt
from linveh.channels import CHANNEL_COLUMN, CHANNEL_UNITS
from linveh.csvread import (_CONTROL, HEADER_ROW, Limit, MeasurementError, check_increasing, check_uniform,
                            read_table, read_text)
from linveh.limits import LIMITS

from .columns import UnitColumns
from .names import MAX_PATH_CHARS, relative_name_problem
from .writer import save_measurements
from linveh.vehicles import get_vehicle, shipped_vehicles
from linveh.vehicles.description import load_description
from linveh.shake.result import read_shake_csv

__all__ = ["NAMED_SETS", "SEED_SET_DIR", "named_set_dir", "VEHICLE_CHANNELS", "CHANNEL_COLUMN", "CHANNEL_UNITS", "SHAKE_INPUTS", "KINDS", "LIMITS",
           "SOIL_KEYS", "DESCRIPTION_SUFFIXES", "MAX_DESCRIPTION_BYTES", "relative_name_problem", "set_vehicle",
           "Surface", "RideData", "PsdData", "RmsData", "Run", "MeasurementSet",
           "load_measurements"]

# Compatibility tables for the seed's two vehicles (nothing in linveh depends on them: the loader asks
# the vehicle, linveh.vehicles.get_vehicle, for its channels, columns and inputs).
#: Channels of the seed's vehicles (linveh names, no unit suffix).
VEHICLE_CHANNELS = {"trailer": ("bounce", "pitch", "wheel"), "truck": ("bounce", "pitch", "roll")}
# CHANNEL_COLUMN (the seed channels' CSV columns) and CHANNEL_UNITS (their units): linveh.channels.
#: Shake inputs of the seed's vehicles (shake-CSV spelling; any vehicle: ``Vehicle.shake_inputs``).
SHAKE_INPUTS = {"trailer": ("tire",), "truck": ("rf", "lf", "rr", "lr")}
#: File endings of a vehicle description named by the manifest's ``vehicle``.
DESCRIPTION_SUFFIXES = (".toml", ".json")
#: Run kinds.
KINDS = ("ride", "psd", "shake", "rms")

_TOP_KEYS = {"vehicle", "surfaces", "runs", "notes", "provenance"}

#: Folder of the seed's measurement sets (package data).
SEED_SET_DIR = Path(__file__).resolve().parent.parent / "data" / "measurements"
#: Named sets of the data shipped with linveh: name -> folder name under :data:`SEED_SET_DIR` (the seed's
#: Table C-1 field RMS values, :func:`linveh.io.seed_measurements` with ``road="C"``).
NAMED_SETS = {"seed:trailer": "seed_trailer", "seed:truck": "seed_truck"}


def named_set_dir(path):
    """The folder of a named set (``"seed:trailer"``, ``"seed:truck"``); None for anything else.

    A string starting with ``seed:`` that is not a named set raises :class:`MeasurementError`
    listing the names (a folder of that name is not looked for).
    """
    if not isinstance(path, str) or not path.startswith("seed:"):
        return None
    if path not in NAMED_SETS:
        raise MeasurementError(f"unknown named set {path!r}; named sets: {', '.join(NAMED_SETS)} "
                               "(or give a measurement-set folder)")
    return SEED_SET_DIR / NAMED_SETS[path]

_SURFACE_KEYS = {"roughness_C_ft", "profile_csv", "crg", "crg_offset_m", "soil", "notes"}
_RUN_KEYS = {"id", "kind", "surface", "speed_mph", "csv", "notes"}

#: Soil parameters of a surface's ``soil`` object: quantity -> accepted key names
#: (the names :class:`linveh.workbench.VehicleModel` reads; a missing quantity is the seed soil's).
SOIL_KEYS = {"k_lb_in": ("k_lb_in", "consolidation_lb_in", "P_lb_in", "P"),
             "c_lb_s_in": ("c_lb_s_in", "damping_lb_s_in", "C_s_lb_s_in", "C_s"),
             "m_e_lb_s2_in": ("m_e_lb_s2_in", "effective_mass_lb_s2_in", "m_e")}

#: Largest manifest.json (bytes).
MAX_MANIFEST_BYTES = 1024 * 1024
#: Largest vehicle description file of a set (bytes).
MAX_DESCRIPTION_BYTES = 1024 * 1024
#: Deepest nesting of JSON arrays/objects in the manifest (``notes`` included).
MAX_JSON_DEPTH = 20
#: Most runs, most surfaces of one set.
MAX_RUNS = 1000
MAX_SURFACES = 100
#: Total size of the files one set names (bytes).
MAX_SET_BYTES = 512 * 1024 * 1024
#: Longest id, surface name or JSON key echoed (characters); longest file path: linveh.io.names.MAX_PATH_CHARS.
MAX_NAME_CHARS = 100
#: Fewest samples of a ride record (the comparison's Welch segments need 16).
MIN_RIDE_SAMPLES = 16

# ----------------------------------------------------------------------------- objects
@dataclass
class Surface:
    """A surface the runs were made on.

    Attributes
    ----------
    name : str
    C_ft : float or None
        Roughness coefficient C of P(Ω) = C·Ω⁻² (ft), or None when a profile is given.
    profile : linveh.terrain.Profile, tuple of Profile or None
        The measured profile of a one-track vehicle (the trailer), or one profile per track in
        the vehicle's track order (the truck: (left, right)).
    soil : None, "seed" or dict
        None = rigid; "seed" = the seed's soft-course soil; a dict of soil parameter values;
        under every tire.
    profile_csv : str or None
        File name of the profile inside the set (used when saving).
    notes : object
    crg : str or None
        File name of an OpenCRG road surface inside the set (the manifest's ``crg``); then
        ``profile`` holds its tracks under the vehicle and ``road`` the surface.
    crg_offset_m : float or None
        Lateral offset of the vehicle's centreline from the CRG reference line, m, left positive.
    road : linveh.terrain.RoadSurface or None
        The CRG surface (written to ``crg`` when saving).
    """

    name: str
    C_ft: float | None = None
    profile: object = None
    soil: object = None
    profile_csv: str | None = None
    notes: object = None
    crg: str | None = None
    crg_offset_m: float | None = None
    road: object = None

    @classmethod
    def from_crg(cls, name, road, vehicle, offset_m=0.0, crg="road.crg", soil=None, notes=None):
        """A surface from an OpenCRG :class:`~linveh.terrain.RoadSurface`: its tracks under ``vehicle``
        with the centreline ``offset_m`` (m, left positive) from the reference line; saved as the file
        ``crg`` of the set."""
        prof = _crg_tracks(road, vehicle, name, offset_m)
        return cls(name, profile=prof, soil=soil, notes=notes, crg=crg, crg_offset_m=float(offset_m), road=road)

    def __post_init__(self):
        if (self.C_ft is None) == (self.profile is None):
            raise ValueError(f"surface {self.name!r}: give exactly one of C_ft (ft) or profile")
        if self.C_ft is not None:
            c = float(self.C_ft)
            if not math.isfinite(c) or c <= 0:
                raise ValueError(f"surface {self.name!r}: C_ft must be a finite number > 0 (ft), got {self.C_ft!r}")
            self.C_ft = c
        if self.crg is not None and self.road is None:
            raise ValueError(f"surface {self.name!r}: crg {self.crg!r} needs its road (a RoadSurface)")


def _crg_tracks(road, vehicle, surface_name, offset_m):
    """A CRG surface's tracks under ``vehicle`` (one Profile, or one per track), named after the surface."""
    prs = road.profiles(vehicle, offset_m=offset_m)
    if not isinstance(prs, tuple):
        return replace(prs, surface=surface_name, name=surface_name)
    return tuple(replace(p, surface=surface_name, name=f"{surface_name}_{p.lane}") for p in prs)


@dataclass
class RideData:
    """A ride run's time series.

    Attributes
    ----------
    t_s : ndarray
        Sample times (s), uniform.
    channels : dict
        Channel name (no suffix) -> samples (g or rad/s²).
    """

    t_s: np.ndarray
    channels: dict

    @property
    def dt_s(self) -> float:
        """Sampling interval (s)."""
        return float((self.t_s[-1] - self.t_s[0]) / (self.t_s.size - 1))

    @property
    def fs_hz(self) -> float:
        """Sampling rate (Hz)."""
        return 1.0 / self.dt_s

    @property
    def duration_s(self) -> float:
        """Record length N·dt (s)."""
        return self.t_s.size * self.dt_s


@dataclass
class PsdData:
    """A psd run: one-sided PSDs on a frequency grid.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies (Hz), increasing, >= 0.
    channels : dict
        Channel -> PSD ((g)²/Hz or (rad/s²)²/Hz).
    """

    f_hz: np.ndarray
    channels: dict


@dataclass
class RmsData:
    """An rms run: a table of RMS values.

    Attributes
    ----------
    rows : list of (surface, speed_mph, channel, rms)
        ``surface`` names a surface of the set; ``speed_mph`` in mph; ``rms`` in g or rad/s².
    """

    rows: list


@dataclass
class Run:
    """One run of a measurement set.

    Attributes
    ----------
    id : str
    kind : {"ride", "psd", "shake", "rms"}
    surface : str or None
        Surface name (ride and psd runs).
    speed_mph : float or None
        Speed (mph; ride and psd runs).
    data : RideData, PsdData, linveh.shake.result.ShakeResult or RmsData
    csv : str or None
        File name inside the set (default ``<id>.csv`` when saving).
    notes : object
    """

    id: str
    kind: str
    surface: str | None
    speed_mph: float | None
    data: object
    csv: str | None = None
    notes: object = None

    @property
    def channels(self):
        """Channels present in the run's data."""
        if self.kind in ("ride", "psd"):
            return tuple(self.data.channels)
        if self.kind == "rms":
            return tuple(dict.fromkeys(r[2] for r in self.data.rows))
        return tuple(self.data.channels())


@dataclass
class MeasurementSet:
    """A loaded measurement set (see the module docstring for the format).

    Attributes
    ----------
    vehicle : str or linveh.vehicles.Vehicle
        The vehicle, as :func:`linveh.vehicles.get_vehicle` takes it: a shipped vehicle's name
        (``"trailer"``, ``"truck"``, ...), or the :class:`~linveh.vehicles.Vehicle` of a
        description (a set whose manifest names a description file). Built with anything
        ``get_vehicle`` takes (a description path, a VehicleDescription, a Vehicle); a shipped
        vehicle is kept as its name.
    path : Path or None
        Folder it was loaded from (None if built in memory).
    surfaces : dict
        Name -> :class:`Surface`.
    runs : list of :class:`Run`
    notes : object
        The manifest's ``notes``.
    vehicle_file : str or None
        The description file named by the manifest (relative to the set folder), or None for a
        shipped vehicle; :meth:`save` writes the description under this name (default
        ``vehicle.json``).
    provenance : dict or None
        The manifest's ``provenance`` (where the data come from: an imported recording's file,
        SHA-256, mapping and windows, :mod:`linveh.io.recording`).
    """

    vehicle: object
    path: Path | None
    surfaces: dict
    runs: list
    notes: object = None
    vehicle_file: str | None = None
    provenance: dict | None = None

    def __post_init__(self):
        self.vehicle = set_vehicle(self.vehicle)
        ids = [r.id for r in self.runs]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            raise ValueError(f"runs: duplicated id(s) {dup}")
        for r in self.runs:
            if r.kind not in KINDS:
                raise ValueError(f"run {r.id!r}: kind must be one of {KINDS}, got {r.kind!r}")
            if r.kind in ("ride", "psd") and r.surface not in self.surfaces:
                raise ValueError(f"run {r.id!r}: surface {r.surface!r} is not one of {sorted(self.surfaces)}")

    @property
    def spec(self):
        """The set's :class:`linveh.vehicles.Vehicle` (channels, tires, tracks, parameters)."""
        return _vehicle(self.vehicle)

    @property
    def vehicle_name(self) -> str:
        """The vehicle's name (a shipped name or the description's ``name``)."""
        return self.vehicle if isinstance(self.vehicle, str) else self.vehicle.name

    @property
    def channels(self):
        """The vehicle's channels."""
        return self.spec.channels

    def runs_of(self, kind):
        """Runs of one kind (``"ride"``, ``"psd"``, ``"shake"``, ``"rms"``), in manifest order."""
        if kind not in KINDS:
            raise ValueError(f"kind: expected one of {KINDS}, got {kind!r}")
        return [r for r in self.runs if r.kind == kind]

    def run(self, run_id):
        """The run with this id."""
        for r in self.runs:
            if r.id == run_id:
                return r
        raise ValueError(f"run_id: no run {run_id!r}; the set has {[r.id for r in self.runs]}")

    def subset(self, run_ids):
        """A new set with only the named runs (same surfaces), e.g. for held-out scoring."""
        ids = list(run_ids)
        for i in ids:
            self.run(i)
        return MeasurementSet(self.vehicle, self.path, dict(self.surfaces),
                              [r for r in self.runs if r.id in ids], self.notes, self.vehicle_file, self.provenance)

    def without(self, run_id):
        """A new set without one run (leave-one-run-out)."""
        self.run(run_id)
        return MeasurementSet(self.vehicle, self.path, dict(self.surfaces),
                              [r for r in self.runs if r.id != run_id], self.notes, self.vehicle_file, self.provenance)

    def save(self, path, overwrite=False):
        """Write the set to folder ``path`` (see :func:`linveh.io.writer.save_measurements`)."""
        return save_measurements(self, path, overwrite=overwrite)

    def __repr__(self):
        kinds = ", ".join(f"{r.id}:{r.kind}" for r in self.runs)
        return f"MeasurementSet({self.vehicle_name}, surfaces={sorted(self.surfaces)}, runs=[{kinds}])"


# ----------------------------------------------------------------------------- vehicle
def _vehicle(vehicle):
    return get_vehicle(vehicle)


def _shipped():
    return tuple(shipped_vehicles())


def set_vehicle(vehicle):
    """A set's ``vehicle`` value: a shipped vehicle's name, else its :class:`~linveh.vehicles.Vehicle`.

    Parameters
    ----------
    vehicle : str, Path, VehicleDescription or Vehicle
        Anything :func:`linveh.vehicles.get_vehicle` takes.

    Raises
    ------
    ValueError
        (:class:`linveh.ArgumentError`) naming ``vehicle``: an unknown name or a bad description.
    """
    if isinstance(vehicle, str) and vehicle in _shipped():
        return vehicle
    try:
        v = _vehicle(vehicle)
    except ArgumentError as err:
        msg = str(err)
        raise type(err)(msg if msg.startswith("vehicle") else f"vehicle: {msg}") from None
    if v.name in _shipped() and _vehicle(v.name) is v:
        return v.name
    return v


def _load_vehicle(files, value, mfile):
    """(set vehicle, description file name or None) of the manifest's ``vehicle`` value."""
    where = "top level"
    shipped = _shipped()
    expected = (f"expected a shipped vehicle ({', '.join(shipped)}) or a vehicle description file "
                f"({' or '.join(DESCRIPTION_SUFFIXES)}) inside the set folder")
    if not isinstance(value, str) or not value:
        raise MeasurementError(f"{_show(value)}: {expected}", mfile, where, key="vehicle")
    if value in shipped:
        return value, None
    if not value.lower().endswith(DESCRIPTION_SUFFIXES):
        raise MeasurementError(f"unknown vehicle {_show(value)}; {expected}", mfile, where, key="vehicle")
    real, label = files.resolve(value, mfile, where, "vehicle")
    try:
        text = read_text(real, label, MAX_DESCRIPTION_BYTES, follow_links=False)      # size and encoding
        if value.lower().endswith(".json"):
            _json_rules(text, label)
        v = _vehicle(load_description(real, label=label))
    except (ArgumentError, MeasurementError) as err:
        raise MeasurementError(f"the vehicle description {value!r} is not valid: {err}", mfile, where,
                               key="vehicle") from None
    return set_vehicle(v), value


# ----------------------------------------------------------------------------- loading
class _DuplicateKey(Exception):
    pass


def _pairs(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise _DuplicateKey(k)
        out[k] = v
    return out


def _parse_int(text):
    # a JSON integer of more than 20 digits is read as a float (inf beyond 1e308), so that it
    # is refused by the range check naming its key instead of raising OverflowError or ValueError
    return int(text) if len(text) <= 20 else float(text)


_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_JSON_BRACKET = re.compile(r"[\[\]{}]")


def _json_depth(text):
    """Deepest nesting of arrays/objects in JSON ``text`` (strings ignored)."""
    depth = deepest = 0
    for m in _JSON_BRACKET.finditer(_JSON_STRING.sub('""', text)):
        depth += 1 if m.group() in "[{" else -1
        deepest = max(deepest, depth)
    return deepest


def _json_rules(text, label):
    """The set's JSON rules on a JSON file other than the manifest (depth, repeated keys), named."""
    depth = _json_depth(text)
    if depth > MAX_JSON_DEPTH:
        raise MeasurementError(f"JSON nested {depth} levels deep; expected at most {MAX_JSON_DEPTH} "
                               f"(the stated nesting limit)", label)
    try:
        json.loads(text, object_pairs_hook=_pairs, parse_int=_parse_int)
    except _DuplicateKey as exc:
        raise MeasurementError("appears twice in one JSON object; expected each key once", label,
                               key=str(exc.args[0])[:MAX_NAME_CHARS]) from None
    except (json.JSONDecodeError, RecursionError):
        pass                               # the description loader names the syntax error


def _read_manifest(real, mfile):
    text = read_text(real, mfile, MAX_MANIFEST_BYTES, follow_links=False)
    depth = _json_depth(text)
    if depth > MAX_JSON_DEPTH:
        raise MeasurementError(f"JSON nested {depth} levels deep; expected at most {MAX_JSON_DEPTH} "
                               f"(the stated nesting limit)", mfile)
    try:
        return json.loads(text, object_pairs_hook=_pairs, parse_int=_parse_int)
    except json.JSONDecodeError as exc:
        raise MeasurementError(f"invalid JSON: {exc.msg} (column {exc.colno})", mfile, exc.lineno) from None
    except _DuplicateKey as exc:
        raise MeasurementError("appears twice in one JSON object; expected each key once",
                               mfile, key=str(exc.args[0])[:MAX_NAME_CHARS]) from None
    except RecursionError:
        raise MeasurementError(f"JSON nested too deeply; expected at most {MAX_JSON_DEPTH} levels", mfile) from None


def _number(value, file, where, key, positive=True, limit=None):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MeasurementError(f"{_show(value)}: expected a number", file, where, key=key)
    try:
        v = float(value)
    except OverflowError:
        v = math.inf
    if not math.isfinite(v) or (positive and v <= 0):
        raise MeasurementError(f"{_show(value)}: expected a finite number{' > 0' if positive else ''}",
                               file, where, key=key)
    if limit is not None:
        limit.check(v, fmt(v), file, where, key=key)
    return v


def _show(value):
    """A JSON value for a message: short, plain (never a huge echo)."""
    return fmt(value, 60)


def _name(value, file, where, key, what):
    if not isinstance(value, str) or not value:
        raise MeasurementError(f"{_show(value)}: expected {what} (non-empty text)", file, where, key=key)
    if len(value) > MAX_NAME_CHARS:
        raise MeasurementError(f"{len(value)} characters; expected {what} of at most {MAX_NAME_CHARS}",
                               file, where, key=key)
    m = _CONTROL.search(value)
    if m:
        raise MeasurementError(f"control character U+{ord(m.group()):04X}; expected {what} without control "
                               f"characters", file, where, key=key)
    return value


def _check_keys(obj, allowed, required, file, where):
    if not isinstance(obj, dict):
        raise MeasurementError(f"expected a JSON object, got {_json_type(obj)}", file, where)
    for k in obj:
        if k not in allowed:
            raise MeasurementError(f"unknown key; expected only {sorted(allowed)}", file, where,
                                   key=k[:MAX_NAME_CHARS])
    for k in required:
        if k not in obj:
            raise MeasurementError("missing key", file, where, key=k)


def _json_type(v):
    return {dict: "an object", list: "a list", str: "text", bool: "true/false", type(None): "null",
            int: "a number", float: "a number"}.get(type(v), type(v).__name__)


class _Files:
    """Confines the files of one set to its folder and keeps the total size within limits."""

    def __init__(self, folder):
        self.folder = folder
        try:
            self.real = Path(os.path.realpath(folder))
        except (OSError, ValueError) as exc:
            raise MeasurementError(f"cannot be resolved ({exc}); expected a measurement-set folder",
                                   str(folder)) from None
        self.total = 0

    def resolve(self, name, mfile, where, key):
        """(resolved path inside the folder, label) of the file ``name`` given by manifest key ``key``
        (``key=None``: the manifest itself)."""
        if not isinstance(name, str) or not name:
            raise MeasurementError(f"{_show(name)}: expected a file name (text, relative to the set folder)",
                                   mfile, where, key=key)
        bad = relative_name_problem(name)
        if bad:
            raise MeasurementError(bad, mfile, where, key=key)
        label = str(self.folder / name)
        try:
            real = Path(os.path.realpath(self.real / name))
        except (OSError, ValueError) as exc:
            raise MeasurementError(f"{name!r} cannot be resolved ({type(exc).__name__})", mfile, where,
                                   key=key) from None
        if real != self.real and self.real not in real.parents:
            if key is None:
                raise MeasurementError(f"a symbolic link leaving the set folder; expected {name} inside "
                                       f"{self.folder}", label)
            raise MeasurementError(f"{name!r} leaves the set folder through a symbolic link; expected a file "
                                   f"inside {self.folder}", mfile, where, key=key)
        by = f" (named by {mfile} {where}, key {key!r})" if key else ""
        try:
            st = os.stat(real)
        except FileNotFoundError:
            raise MeasurementError(f"file not found{by}", label) from None
        except OSError as exc:
            raise MeasurementError(f"cannot be read ({exc.strerror or type(exc).__name__}){by}", label) from None
        if not stat.S_ISREG(st.st_mode):
            raise MeasurementError(f"not a regular file{by}; expected a text file", label)
        self.total += st.st_size
        if self.total > MAX_SET_BYTES:
            raise MeasurementError(f"the set's files exceed {MAX_SET_BYTES} bytes in total (the stated limit "
                                   f"of one set)", label)
        return real, label


def _load_profile(files, fname, vehicle, surface_name, mfile, where):
    from linveh.terrain.profile import Profile
    path, label = files.resolve(fname, mfile, where, "profile_csv")
    v = _vehicle(vehicle)
    cols = ("x_ft",) + tuple(v.profile_columns)
    lim = {c: LIMITS["height_ft"] for c in cols}
    lim["x_ft"] = LIMITS["x_ft"]
    conv = UnitColumns(label, {c: (c[:-3], "ft") for c in cols}, lim, what="profile column")
    header, raw, rows = read_table(path, required=cols, numeric=cols, first="x_ft", label=label,
                                   limits=lim, follow_links=False, extra_columns=conv)
    data = conv.values(header, raw)
    x_col = header[0]
    dx = check_uniform(data["x_ft"], x_col, label, rows)
    LIMITS["spacing_ft"].check(dx, f"spacing {dx:.6g} ft", label, None, x_col)
    _check_not_constant(raw, header[1:], label, "height", "a measured profile (heights that vary)")
    x0 = float(data["x_ft"][0])
    src = f"measured profile {fname}"
    try:
        if len(cols) == 2:                 # one track: one profile
            return Profile(z_ft=data[cols[1]], spacing_ft=dx, surface=surface_name, lane=v.tracks[0],
                           source=src, name=surface_name, x0_ft=x0)
        return tuple(Profile(z_ft=data[col], spacing_ft=dx, surface=surface_name, lane=lane,
                             source=src, name=f"{surface_name}_{lane}", x0_ft=x0)
                     for lane, col in zip(v.tracks, cols[1:]))
    except ValueError as exc:
        raise MeasurementError(str(exc), label) from None


def _load_crg(files, fname, offset_m, vehicle, surface_name, mfile, where):
    """(RoadSurface, tracks) of a surface's ``crg`` file, confined to the set folder like every set file."""
    from linveh.terrain.crg import read_crg
    path, label = files.resolve(fname, mfile, where, "crg")
    road = read_crg(path, label=label, follow_links=False)          # CrgError names the file, line, key
    try:
        prof = _crg_tracks(road, vehicle, surface_name, offset_m)
    except ArgumentError as exc:
        raise MeasurementError(f"the {_vehicle(vehicle).name}'s tracks do not fit on {fname}: {exc}", mfile,
                               where, key="crg_offset_m") from None
    return road, prof


def _load_soil(soil, mfile, where):
    if soil is None or soil == "seed":
        return soil
    if isinstance(soil, dict):
        known = [n for names in SOIL_KEYS.values() for n in names]
        out, given = {}, {}
        for k, v in soil.items():
            qty = next((q for q, names in SOIL_KEYS.items() if k in names), None)
            if qty is None:
                raise MeasurementError(f"unknown soil parameter; expected any of {', '.join(known)} "
                                       f"(a missing one is the seed soil's)", mfile, where,
                                       key=f"soil.{k[:MAX_NAME_CHARS]}")
            if qty in given:
                raise MeasurementError(f"gives {qty} a second time (already as {given[qty]!r}); expected one "
                                       f"name per soil parameter", mfile, where, key=f"soil.{k}")
            given[qty] = k
            out[k] = _number(v, mfile, where, f"soil.{k}", positive=False, limit=LIMITS[qty])
        return out
    raise MeasurementError(f"{_show(soil)}: expected \"seed\", null or an object of soil parameter values",
                           mfile, where, key="soil")


def _channel_limits(v):
    return {v.channel_column(c): LIMITS["acceleration_" + v.channel_units[c]] for c in v.channels}


def _load_ride(path, label, vehicle):
    v = _vehicle(vehicle)
    chans = v.channels
    cols = [v.channel_column(c) for c in chans]
    lim = {"t_s": LIMITS["t_s"], **_channel_limits(v)}
    header, data, rows, conv = _read_with_channels(path, label, "t_s", cols, vehicle, nonneg=False, limits=lim)
    dt = check_uniform(data["t_s"], "t_s", label, rows)
    LIMITS["sample_rate_hz"].check(1.0 / dt, f"sample rate {1.0 / dt:.6g} Hz (step {dt:.6g} s)", label,
                                   None, "t_s")
    if data["t_s"].size < MIN_RIDE_SAMPLES:
        raise MeasurementError(f"{data['t_s'].size} samples; expected at least {MIN_RIDE_SAMPLES} (a ride "
                               f"record is analysed in Welch segments of 8 samples or more)", label, None, "t_s")
    _check_not_constant(data, header[1:], label, "sample", "a measured signal (a constant channel is a dead "
                                                          "sensor or a placeholder)")
    return RideData(t_s=data["t_s"], channels=_channels(conv, header, data, chans, cols))


def _check_not_constant(data, cols, label, what, expected):
    for c in cols:
        if np.ptp(data[c]) == 0:
            raise MeasurementError(f"every {what} is {fmt(float(data[c][0]))}; expected {expected}",
                                   label, None, c)


def _channels(conv, header, data, chans, cols):
    vals = conv.values(header, data)
    return {c: vals[col] for c, col in zip(chans, cols) if col in vals}


def _read_with_channels(path, label, first, cols, vehicle, nonneg, limits):
    # Channel columns in another unit of their kind are converted (linveh.io.columns); unknown
    # channel columns get a message naming the vehicle's channels.
    v = _vehicle(vehicle)
    conv = UnitColumns(label, {col: (c, v.channel_units[c]) for c, col in zip(v.channels, cols)}, limits,
                       power=2 if nonneg else 1)
    try:
        header, data, rows = read_table(path, required=(first,), optional=cols,
                                        numeric=(first, *cols), first=first, label=label,
                                        nonnegative=cols if nonneg else (), limits=limits,
                                        follow_links=False, extra_columns=conv)
    except MeasurementError as exc:
        if exc.detail.startswith("unknown column"):
            raise MeasurementError(f"unknown channel column {exc.column!r} for the {_vehicle(vehicle).name}; "
                                   f"expected {first} then any of {', '.join(cols)}",
                                   label, HEADER_ROW, exc.column) from None
        raise
    if len(header) < 2:
        raise MeasurementError(f"no channel column; expected {first} then any of {', '.join(cols)}",
                               label, HEADER_ROW)
    return header, data, rows, conv


def _load_psd(path, label, vehicle):
    v = _vehicle(vehicle)
    chans = v.channels
    cols = [v.channel_column(c) for c in chans]
    lim = {"f_hz": LIMITS["f_hz"], **{c: LIMITS["psd"] for c in cols}}
    header, data, rows, conv = _read_with_channels(path, label, "f_hz", cols, vehicle, nonneg=True, limits=lim)
    f = data["f_hz"]
    low = np.flatnonzero((f > 0) & (f < FREQ_HZ_LIMITS[0]))
    if low.size:
        i = int(low[0])
        raise MeasurementError(f"{fmt(f[i])}: outside the accepted range, 0 (the DC bin) or "
                               f"{fmt(FREQ_HZ_LIMITS[0])} to {fmt(FREQ_HZ_LIMITS[1])} Hz (the public API's "
                               f"frequency range)", label, int(rows[i]), "f_hz")
    check_increasing(f, "f_hz", label, rows, "frequencies")
    if np.count_nonzero(f > 0) < 2:
        raise MeasurementError(f"{np.count_nonzero(f > 0)} frequency > 0; expected at least 2 (a spectrum)",
                               label, None, "f_hz")
    for c in header[1:]:
        if not np.any(data[c] > 0):
            raise MeasurementError("every value is 0; expected a measured PSD (a zero channel is a dead "
                                   "sensor or a placeholder)", label, None, c)
    return PsdData(f_hz=f, channels=_channels(conv, header, data, chans, cols))


def _load_shake(path, label, vehicle):
    v = _vehicle(vehicle)
    return read_shake_csv(path, label=label, vehicle=v.name, inputs=tuple(v.shake_inputs),
                          channels=tuple(v.channels), follow_links=False)


def _load_rms(path, label, vehicle, surfaces):
    cols = ("surface", "speed_mph", "channel", "rms")
    v = _vehicle(vehicle)
    chans = v.channels
    columns = {v.channel_column(c) for c in chans}

    def check(r, cells):
        s, c = cells["surface"], cells["channel"]
        if s not in surfaces:
            raise MeasurementError(f"surface {s!r} is not in the manifest; expected one of "
                                   f"{sorted(surfaces) or '(none declared)'}", label, r, "surface")
        if c not in chans:
            hint = " (without unit suffix)" if c in columns else ""
            raise MeasurementError(f"unknown channel {c!r} for the {v.name}; expected one of "
                                   f"{', '.join(chans)}{hint}", label, r, "channel")
        LIMITS["rms_" + v.channel_units[c]].check(cells["rms"], fmt(cells["rms"]), label, r, "rms")

    header, data, rows = read_table(path, required=cols, numeric=("speed_mph", "rms"),
                                    positive=("speed_mph", "rms"), label=label,
                                    limits={"speed_mph": LIMITS["speed_mph"]}, extra_check=check,
                                    unique=("surface", "speed_mph", "channel"), follow_links=False)
    return RmsData(rows=[(data["surface"][i], float(data["speed_mph"][i]), data["channel"][i],
                          float(data["rms"][i])) for i in range(len(rows))])


def load_measurements(path) -> MeasurementSet:
    """Load a measurement set from a folder holding ``manifest.json``.

    Parameters
    ----------
    path : str or Path
        The folder (or the manifest file itself), or the name of a shipped set:
        ``"seed:trailer"``, ``"seed:truck"`` (:data:`NAMED_SETS`, the seed's Table C-1).

    Returns
    -------
    MeasurementSet

    Raises
    ------
    MeasurementError (ValueError)
        For every malformed input (see the module docstring), naming file, row
        (or JSON location) and column (or key): missing file, bad encoding or
        JSON, missing, unknown or repeated key, wrong JSON type, unknown vehicle
        or a vehicle description that does not load (its own error quoted), unknown kind, a surface with both or neither of roughness_C_ft/profile_csv, a
        run naming an unknown surface, speed missing for ride/psd runs, unknown
        channel, a path leaving the folder, a file or value beyond the stated
        limits, non-uniform time or distance, NaN/inf or non-numeric cells,
        ragged or repeated rows. Nothing outside the folder is read.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise MeasurementError(f"path: expected a folder (str or Path), got {_show(path)}")
    path = Path(named_set_dir(path) or path)
    try:
        if path.name == "manifest.json" and path.is_file():
            path = path.parent
        is_dir = path.is_dir()
    except (OSError, ValueError) as exc:
        raise MeasurementError(f"cannot be accessed ({getattr(exc, 'strerror', None) or type(exc).__name__}); "
                               f"expected a measurement-set folder", str(path)) from None
    if not is_dir:
        raise MeasurementError(f"not a folder ({path}); expected a measurement-set folder with manifest.json",
                               str(path))
    files = _Files(path)
    mfile = str(path / "manifest.json")
    try:
        mreal, _ = files.resolve("manifest.json", mfile, None, None)
    except MeasurementError as exc:
        if exc.detail.startswith("file not found"):
            raise MeasurementError("file not found; a measurement set needs manifest.json", mfile) from None
        raise
    man = _read_manifest(mreal, mfile)
    _check_keys(man, _TOP_KEYS, ("vehicle", "surfaces", "runs"), mfile, "top level")
    vehicle, vehicle_file = _load_vehicle(files, man["vehicle"], mfile)
    if not isinstance(man["surfaces"], dict):
        raise MeasurementError(f"expected an object of surfaces (may be empty), got {_json_type(man['surfaces'])}",
                               mfile, "top level", key="surfaces")
    if len(man["surfaces"]) > MAX_SURFACES:
        raise MeasurementError(f"{len(man['surfaces'])} surfaces; expected at most {MAX_SURFACES}", mfile,
                               "top level", key="surfaces")
    surfaces = {}
    for name, s in man["surfaces"].items():
        _name(name, mfile, "top level", "surfaces", "a surface name")
        where = f"surfaces.{name}"
        _check_keys(s, _SURFACE_KEYS, (), mfile, where)
        given = [k for k in ("roughness_C_ft", "profile_csv", "crg") if k in s]
        if len(given) != 1:
            raise MeasurementError("a surface needs exactly one of roughness_C_ft, profile_csv or crg, got "
                                   + (" and ".join(given) if given else "none"), mfile, where,
                                   key="/".join(given) if given else "roughness_C_ft/profile_csv/crg")
        if "crg_offset_m" in s and "crg" not in s:
            raise MeasurementError("applies to a crg surface (the vehicle's lateral offset on the CRG road); "
                                   "give crg too or remove it", mfile, where, key="crg_offset_m")
        soil = _load_soil(s.get("soil"), mfile, where)
        if "crg" in s:
            off = _number(s.get("crg_offset_m", 0.0), mfile, where, "crg_offset_m", positive=False,
                          limit=LIMITS["crg_offset_m"])
            road, prof = _load_crg(files, s["crg"], off, vehicle, name, mfile, where)
            surfaces[name] = Surface(name, profile=prof, soil=soil, notes=s.get("notes"), crg=s["crg"],
                                     crg_offset_m=off, road=road)
        elif given == ["roughness_C_ft"]:
            C = _number(s["roughness_C_ft"], mfile, where, "roughness_C_ft", limit=LIMITS["roughness_C_ft"])
            surfaces[name] = Surface(name, C_ft=C, soil=soil, notes=s.get("notes"))
        else:
            prof = _load_profile(files, s["profile_csv"], vehicle, name, mfile, where)
            surfaces[name] = Surface(name, profile=prof, soil=soil, profile_csv=s["profile_csv"],
                                     notes=s.get("notes"))
    runs_json = man["runs"]
    if not isinstance(runs_json, list) or not runs_json:
        raise MeasurementError(f"expected a non-empty list of runs, got {_json_type(runs_json)}"
                               + (" (empty)" if runs_json == [] else ""), mfile, "top level", key="runs")
    if len(runs_json) > MAX_RUNS:
        raise MeasurementError(f"{len(runs_json)} runs; expected at most {MAX_RUNS}", mfile, "top level",
                               key="runs")
    runs, ids = [], {}
    for i, r in enumerate(runs_json):
        where = f"runs[{i}]"
        if isinstance(r, dict) and isinstance(r.get("id"), str) and len(r["id"]) <= MAX_NAME_CHARS:
            where += f" (id {r['id']!r})"
        _check_keys(r, _RUN_KEYS, ("id", "kind", "csv"), mfile, where)
        rid = _name(r["id"], mfile, where, "id", "a run id")
        if rid in ids:
            raise MeasurementError(f"id {rid!r} already used by runs[{ids[rid]}]", mfile, where, key="id")
        ids[rid] = i
        kind = r["kind"]
        if not isinstance(kind, str) or kind not in KINDS:
            raise MeasurementError(f"unknown kind {_show(kind)}; expected one of {', '.join(KINDS)}",
                                   mfile, where, key="kind")
        surface = speed = None
        if kind in ("ride", "psd"):
            for k in ("surface", "speed_mph"):
                if k not in r:
                    raise MeasurementError(f"missing key (a {kind} run needs surface and speed_mph)",
                                           mfile, where, key=k)
            surface = r["surface"]
            if not isinstance(surface, str) or surface not in surfaces:
                raise MeasurementError(f"unknown surface {_show(surface)}; the manifest declares "
                                       f"{sorted(surfaces) or '(none)'}", mfile, where, key="surface")
            speed = _number(r["speed_mph"], mfile, where, "speed_mph", limit=LIMITS["speed_mph"])
        else:
            for k in ("surface", "speed_mph"):
                if k in r:
                    raise MeasurementError(f"a {kind} run takes no {k}"
                                           + (" (the rms CSV names surface and speed per row)"
                                              if kind == "rms" else ""), mfile, where, key=k)
        fpath, label = files.resolve(r["csv"], mfile, where, "csv")
        if kind == "ride":
            data = _load_ride(fpath, label, vehicle)
        elif kind == "psd":
            data = _load_psd(fpath, label, vehicle)
        elif kind == "shake":
            data = _load_shake(fpath, label, vehicle)
        else:
            data = _load_rms(fpath, label, vehicle, surfaces)
        runs.append(Run(rid, kind, surface, speed, data, csv=r["csv"], notes=r.get("notes")))
    prov = man.get("provenance")
    if prov is not None and not isinstance(prov, dict):
        raise MeasurementError(f"expected an object (where the data come from), got {_json_type(prov)}", mfile,
                               "top level", key="provenance")
    return MeasurementSet(vehicle, path, surfaces, runs, notes=man.get("notes"), vehicle_file=vehicle_file,
                          provenance=prov)
