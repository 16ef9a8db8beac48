"""Measurement sets: the manifest, the run files, and the objects they load into.

A measurement set is a folder holding ``manifest.json`` and the files it names::

    {"vehicle": "trailer",
     "surfaces": {"hard": {"roughness_C_ft": 1.4e-5},
                  "soft": {"roughness_C_ft": 2.32e-4, "soil": "seed"},
                  "course": {"profile_csv": "course.csv"}},
     "runs": [{"id": "hard-3", "kind": "ride", "surface": "hard", "speed_mph": 3.0, "csv": "hard-3.csv"},
              {"id": "hard-3-psd", "kind": "psd", "surface": "hard", "speed_mph": 3.0, "csv": "hard-3-psd.csv"},
              {"id": "lab", "kind": "shake", "csv": "shake.csv"},
              {"id": "field", "kind": "rms", "csv": "rms.csv"}]}

Manifest rules
--------------
* Required keys: ``vehicle`` ("trailer" or "truck"), ``surfaces`` (an object,
  possibly empty for a shake-only set) and ``runs`` (a non-empty list). Optional:
  ``notes`` (any JSON value, kept in :attr:`MeasurementSet.notes`). Any other key
  is an error (a misspelt key must not be silently ignored).
* A surface has exactly one of ``roughness_C_ft`` (the seed's C, ft, > 0) or
  ``profile_csv`` (columns ``x_ft,z_ft`` for the trailer, ``x_ft,left_ft,right_ft``
  for the truck; ``x_ft`` uniform), optionally ``soil`` ("seed" or an object of
  soil parameter values, numbers; absent = rigid) and ``notes``.
* A run has ``id`` (unique text), ``kind`` (ride, psd, shake, rms), ``csv``
  (path relative to the folder) and, for ride and psd runs, ``surface`` (a
  surface of the manifest) and ``speed_mph`` (> 0); optional ``notes``.
  Shake and rms runs take no surface/speed (an rms CSV names them per row).

Run files (columns carry units; channel names inside linveh do not):

* ride: ``t_s`` first (uniform within :data:`~linveh.io.csvread.UNIFORM_RTOL`),
  then one or more of the vehicle's channel columns (trailer ``bounce_g,
  pitch_rad_s2, wheel_g``; truck ``bounce_g, pitch_rad_s2, roll_rad_s2``);
* psd: ``f_hz`` first (>= 0, strictly increasing), then channel columns holding
  one-sided PSDs (unit²/Hz, >= 0);
* shake: read by :meth:`linveh.shake.result.ShakeResult.from_csv` (one reader),
  then checked against the vehicle's inputs (trailer ``tire``; truck
  ``rf, lf, rr, lr``) and channels;
* rms: ``surface,speed_mph,channel,rms`` (channel without unit suffix, rms > 0 in
  g or rad/s²); the surface must be one of the manifest's; a repeated
  (surface, speed, channel) is an error.

Every problem raises :class:`~linveh.io.csvread.MeasurementError` (a ValueError)
naming the file, the row (CSV rows counted from 1 = header; for the manifest a
JSON location such as ``runs[2] (id 'hard-3')``) and the column or key.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .csvread import MeasurementError, check_uniform, read_table

__all__ = ["VEHICLE_CHANNELS", "CHANNEL_COLUMN", "CHANNEL_UNITS", "SHAKE_INPUTS", "KINDS",
           "Surface", "RideData", "PsdData", "RmsData", "Run", "MeasurementSet",
           "load_measurements"]

#: Channels of each vehicle (linveh names, no unit suffix).
VEHICLE_CHANNELS = {"trailer": ("bounce", "pitch", "wheel"), "truck": ("bounce", "pitch", "roll")}
#: Channel -> CSV column of ride and psd files.
CHANNEL_COLUMN = {"bounce": "bounce_g", "pitch": "pitch_rad_s2", "roll": "roll_rad_s2", "wheel": "wheel_g"}
#: Channel -> unit of the signal (acceleration).
CHANNEL_UNITS = {"bounce": "g", "pitch": "rad/s^2", "roll": "rad/s^2", "wheel": "g"}
#: Shake inputs of each vehicle (shake-CSV spelling).
SHAKE_INPUTS = {"trailer": ("tire",), "truck": ("rf", "lf", "rr", "lr")}
#: Run kinds.
KINDS = ("ride", "psd", "shake", "rms")

_TOP_KEYS = {"vehicle", "surfaces", "runs", "notes"}
_SURFACE_KEYS = {"roughness_C_ft", "profile_csv", "soil", "notes"}
_RUN_KEYS = {"id", "kind", "surface", "speed_mph", "csv", "notes"}


# ----------------------------------------------------------------------------- objects
@dataclass
class Surface:
    """A surface the runs were made on.

    Attributes
    ----------
    name : str
    C_ft : float or None
        Roughness coefficient C of P(Ω) = C·Ω⁻² (ft), or None when a profile is given.
    profile : linveh.terrain.Profile, (Profile, Profile) or None
        The measured profile (trailer), or (left, right) tracks (truck).
    soil : None, "seed" or dict
        None = rigid; "seed" = the seed's soft-course soil; a dict of soil parameter values.
    profile_csv : str or None
        File name of the profile inside the set (used when saving).
    notes : object
    """

    name: str
    C_ft: float | None = None
    profile: object = None
    soil: object = None
    profile_csv: str | None = None
    notes: object = None

    def __post_init__(self):
        if (self.C_ft is None) == (self.profile is None):
            raise ValueError(f"surface {self.name!r}: give exactly one of C_ft (ft) or profile")
        if self.C_ft is not None:
            c = float(self.C_ft)
            if not math.isfinite(c) or c <= 0:
                raise ValueError(f"surface {self.name!r}: C_ft must be a finite number > 0 (ft), got {self.C_ft!r}")
            self.C_ft = c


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
    vehicle : {"trailer", "truck"}
    path : Path or None
        Folder it was loaded from (None if built in memory).
    surfaces : dict
        Name -> :class:`Surface`.
    runs : list of :class:`Run`
    notes : object
        The manifest's ``notes``.
    """

    vehicle: str
    path: Path | None
    surfaces: dict
    runs: list
    notes: object = None

    def __post_init__(self):
        if self.vehicle not in VEHICLE_CHANNELS:
            raise ValueError(f"vehicle: expected one of {tuple(VEHICLE_CHANNELS)}, got {self.vehicle!r}")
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
    def channels(self):
        """The vehicle's channels."""
        return VEHICLE_CHANNELS[self.vehicle]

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
                              [r for r in self.runs if r.id in ids], self.notes)

    def without(self, run_id):
        """A new set without one run (leave-one-run-out)."""
        self.run(run_id)
        return MeasurementSet(self.vehicle, self.path, dict(self.surfaces),
                              [r for r in self.runs if r.id != run_id], self.notes)

    def save(self, path, overwrite=False):
        """Write the set to folder ``path`` (see :func:`linveh.io.writer.save_measurements`)."""
        from .writer import save_measurements
        return save_measurements(self, path, overwrite=overwrite)

    def __repr__(self):
        kinds = ", ".join(f"{r.id}:{r.kind}" for r in self.runs)
        return f"MeasurementSet({self.vehicle}, surfaces={sorted(self.surfaces)}, runs=[{kinds}])"


# ----------------------------------------------------------------------------- loading
def _number(value, file, where, key, positive=True):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MeasurementError(f"{value!r}: expected a number", file, where, key=key)
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0):
        raise MeasurementError(f"{value!r}: expected a finite number{' > 0' if positive else ''}",
                               file, where, key=key)
    return v


def _check_keys(obj, allowed, required, file, where):
    if not isinstance(obj, dict):
        raise MeasurementError(f"expected a JSON object, got {type(obj).__name__}", file, where)
    for k in obj:
        if k not in allowed:
            raise MeasurementError(f"unknown key; expected only {sorted(allowed)}", file, where, key=k)
    for k in required:
        if k not in obj:
            raise MeasurementError("missing key", file, where, key=k)


def _load_profile(folder, fname, vehicle, surface_name, mfile, where):
    from linveh.terrain.profile import Profile
    if not isinstance(fname, str) or not fname:
        raise MeasurementError(f"{fname!r}: expected a file name", mfile, where, key="profile_csv")
    path = folder / fname
    label = str(path)
    cols = ("x_ft", "z_ft") if vehicle == "trailer" else ("x_ft", "left_ft", "right_ft")
    if not path.is_file():
        raise MeasurementError(f"file not found ({path}), named by {mfile} {where}", label)
    header, data, rows = read_table(path, required=cols, numeric=cols, first="x_ft", label=label)
    dx = check_uniform(data["x_ft"], "x_ft", label, rows)
    x0 = float(data["x_ft"][0])
    src = f"measured profile {fname}"
    try:
        if vehicle == "trailer":
            return Profile(z_ft=data["z_ft"], spacing_ft=dx, surface=surface_name, lane="trailer",
                           source=src, name=surface_name, x0_ft=x0)
        return tuple(Profile(z_ft=data[f"{lane}_ft"], spacing_ft=dx, surface=surface_name, lane=lane,
                             source=src, name=f"{surface_name}_{lane}", x0_ft=x0)
                     for lane in ("left", "right"))
    except ValueError as exc:
        raise MeasurementError(str(exc), label) from None


def _load_soil(soil, mfile, where):
    if soil is None or soil == "seed":
        return soil
    if isinstance(soil, dict):
        out = {}
        for k, v in soil.items():
            out[k] = _number(v, mfile, where, f"soil.{k}", positive=False)
        return out
    raise MeasurementError(f"{soil!r}: expected \"seed\" or an object of soil parameter values",
                           mfile, where, key="soil")


def _load_ride(path, label, vehicle):
    chans = VEHICLE_CHANNELS[vehicle]
    cols = [CHANNEL_COLUMN[c] for c in chans]
    header, data, rows = _read_with_channels(path, label, "t_s", cols, vehicle, nonneg=False)
    check_uniform(data["t_s"], "t_s", label, rows)
    return RideData(t_s=data["t_s"], channels={c: data[CHANNEL_COLUMN[c]] for c in chans
                                               if CHANNEL_COLUMN[c] in header})


def _read_with_channels(path, label, first, cols, vehicle, nonneg):
    # Unknown channel columns get a message naming the vehicle's channels.
    try:
        header, data, rows = read_table(path, required=(first,), optional=cols,
                                        numeric=(first, *cols), first=first, label=label,
                                        nonnegative=cols if nonneg else ())
    except MeasurementError as exc:
        if exc.detail.startswith("unknown column"):
            raise MeasurementError(f"unknown channel column {exc.column!r} for the {vehicle}; "
                                   f"expected {first} then any of {', '.join(cols)}",
                                   label, 1, exc.column) from None
        raise
    if len(header) < 2:
        raise MeasurementError(f"no channel column; expected {first} then any of {', '.join(cols)}",
                               label, 1)
    return header, data, rows


def _load_psd(path, label, vehicle):
    chans = VEHICLE_CHANNELS[vehicle]
    cols = [CHANNEL_COLUMN[c] for c in chans]
    header, data, rows = _read_with_channels(path, label, "f_hz", cols, vehicle, nonneg=True)
    f = data["f_hz"]
    if f[0] < 0:
        raise MeasurementError(f"{f[0]!r}: expected frequencies >= 0", label, int(rows[0]), "f_hz")
    bad = np.flatnonzero(np.diff(f) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise MeasurementError(f"{f[i]!r} does not increase from the previous row; expected strictly "
                               f"increasing frequencies", label, int(rows[i]), "f_hz")
    return PsdData(f_hz=f, channels={c: data[CHANNEL_COLUMN[c]] for c in chans
                                     if CHANNEL_COLUMN[c] in header})


def _data_row_numbers(path):
    """File row numbers (header = 1) of the non-blank data rows, as ShakeResult.from_csv counts them."""
    import csv
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return [r for r, row in enumerate(rows[1:], start=2) if any(c.strip() for c in row)]


def _load_shake(path, label, vehicle):
    from linveh.shake.result import ShakeResult
    if not path.is_file():
        raise MeasurementError(f"file not found ({path})", label)
    try:
        res = ShakeResult.from_csv(path)
    except MeasurementError:
        raise
    except ValueError as exc:
        raise MeasurementError(str(exc)) from None
    rownum = _data_row_numbers(path)
    for col, allowed in (("input", SHAKE_INPUTS[vehicle]), ("channel", VEHICLE_CHANNELS[vehicle])):
        vals = getattr(res, col)
        for i, v in enumerate(vals):
            if v not in allowed:
                raise MeasurementError(f"{v!r} is not a {col} of the {vehicle}; expected one of "
                                       f"{', '.join(allowed)}", label, rownum[i], col)
    return res


def _load_rms(path, label, vehicle, surfaces):
    cols = ("surface", "speed_mph", "channel", "rms")
    header, data, rows = read_table(path, required=cols, numeric=("speed_mph", "rms"),
                                    positive=("speed_mph", "rms"), label=label)
    chans = VEHICLE_CHANNELS[vehicle]
    out, seen = [], {}
    for i, r in enumerate(rows):
        s, v, c, x = data["surface"][i], data["speed_mph"][i], data["channel"][i], data["rms"][i]
        if s not in surfaces:
            raise MeasurementError(f"surface {s!r} is not in the manifest; expected one of "
                                   f"{sorted(surfaces) or '(none declared)'}", label, int(r), "surface")
        if c not in chans:
            hint = " (without unit suffix)" if any(c == CHANNEL_COLUMN[k] for k in CHANNEL_COLUMN) else ""
            raise MeasurementError(f"unknown channel {c!r} for the {vehicle}; expected one of "
                                   f"{', '.join(chans)}{hint}", label, int(r), "channel")
        key = (s, float(v), c)
        if key in seen:
            raise MeasurementError(f"repeats surface {s}, {v:g} mph, channel {c} of row {seen[key]}",
                                   label, int(r), "channel")
        seen[key] = int(r)
        out.append((s, float(v), c, float(x)))
    return RmsData(rows=out)


def load_measurements(path) -> MeasurementSet:
    """Load a measurement set from a folder holding ``manifest.json``.

    Parameters
    ----------
    path : str or Path
        The folder (or the manifest file itself).

    Returns
    -------
    MeasurementSet

    Raises
    ------
    MeasurementError (ValueError)
        Naming file, row (or JSON location) and column (or key) for: missing
        file, bad JSON, missing or unknown manifest key, unknown vehicle or kind,
        a surface with both or neither of roughness_C_ft/profile_csv, a run naming
        an unknown surface, speed missing for ride/psd runs, unknown channel,
        non-uniform time or distance, NaN/inf or non-numeric cells, ragged rows.
    """
    path = Path(path)
    if path.is_file() and path.name == "manifest.json":
        path = path.parent
    mpath = path / "manifest.json"
    mfile = str(mpath)
    if not path.is_dir():
        raise MeasurementError(f"not a folder ({path}); expected a measurement-set folder with manifest.json",
                               str(path))
    if not mpath.is_file():
        raise MeasurementError("file not found; a measurement set needs manifest.json", mfile)
    try:
        man = json.loads(mpath.read_text())
    except json.JSONDecodeError as exc:
        raise MeasurementError(f"invalid JSON: {exc.msg} (column {exc.colno})", mfile, exc.lineno) from None
    _check_keys(man, _TOP_KEYS, ("vehicle", "surfaces", "runs"), mfile, "top level")
    vehicle = man["vehicle"]
    if vehicle not in VEHICLE_CHANNELS:
        raise MeasurementError(f"unknown vehicle {vehicle!r}; expected one of {', '.join(VEHICLE_CHANNELS)}",
                               mfile, "top level", key="vehicle")
    if not isinstance(man["surfaces"], dict):
        raise MeasurementError("expected an object of surfaces (may be empty)", mfile, "top level",
                               key="surfaces")
    surfaces = {}
    for name, s in man["surfaces"].items():
        where = f"surfaces.{name}"
        _check_keys(s, _SURFACE_KEYS, (), mfile, where)
        has_c, has_p = "roughness_C_ft" in s, "profile_csv" in s
        if has_c == has_p:
            raise MeasurementError("a surface needs exactly one of roughness_C_ft or profile_csv, got "
                                   + ("both" if has_c else "neither"), mfile, where,
                                   key="roughness_C_ft/profile_csv")
        soil = _load_soil(s.get("soil"), mfile, where)
        if has_c:
            surfaces[name] = Surface(name, C_ft=_number(s["roughness_C_ft"], mfile, where, "roughness_C_ft"),
                                     soil=soil, notes=s.get("notes"))
        else:
            prof = _load_profile(path, s["profile_csv"], vehicle, name, mfile, where)
            surfaces[name] = Surface(name, profile=prof, soil=soil, profile_csv=s["profile_csv"],
                                     notes=s.get("notes"))
    runs_json = man["runs"]
    if not isinstance(runs_json, list) or not runs_json:
        raise MeasurementError("expected a non-empty list of runs", mfile, "top level", key="runs")
    runs, ids = [], {}
    for i, r in enumerate(runs_json):
        where = f"runs[{i}]"
        if isinstance(r, dict) and isinstance(r.get("id"), str):
            where += f" (id {r['id']!r})"
        _check_keys(r, _RUN_KEYS, ("id", "kind", "csv"), mfile, where)
        rid = r["id"]
        if not isinstance(rid, str) or not rid:
            raise MeasurementError(f"{rid!r}: expected a non-empty text id", mfile, where, key="id")
        if rid in ids:
            raise MeasurementError(f"id {rid!r} already used by runs[{ids[rid]}]", mfile, where, key="id")
        ids[rid] = i
        kind = r["kind"]
        if kind not in KINDS:
            raise MeasurementError(f"unknown kind {kind!r}; expected one of {', '.join(KINDS)}",
                                   mfile, where, key="kind")
        surface = speed = None
        if kind in ("ride", "psd"):
            for k in ("surface", "speed_mph"):
                if k not in r:
                    raise MeasurementError(f"missing key (a {kind} run needs surface and speed_mph)",
                                           mfile, where, key=k)
            surface = r["surface"]
            if surface not in surfaces:
                raise MeasurementError(f"unknown surface {surface!r}; the manifest declares "
                                       f"{sorted(surfaces) or '(none)'}", mfile, where, key="surface")
            speed = _number(r["speed_mph"], mfile, where, "speed_mph")
        else:
            for k in ("surface", "speed_mph"):
                if k in r:
                    raise MeasurementError(f"a {kind} run takes no {k}"
                                           + (" (the rms CSV names surface and speed per row)"
                                              if kind == "rms" else ""), mfile, where, key=k)
        fname = r["csv"]
        if not isinstance(fname, str) or not fname:
            raise MeasurementError(f"{fname!r}: expected a file name", mfile, where, key="csv")
        fpath = path / fname
        label = str(fpath)
        if not fpath.is_file():
            raise MeasurementError(f"file not found (named by {mfile} {where}, key 'csv')", label)
        if kind == "ride":
            data = _load_ride(fpath, label, vehicle)
        elif kind == "psd":
            data = _load_psd(fpath, label, vehicle)
        elif kind == "shake":
            data = _load_shake(fpath, label, vehicle)
        else:
            data = _load_rms(fpath, label, vehicle, surfaces)
        runs.append(Run(rid, kind, surface, speed, data, csv=fname, notes=r.get("notes")))
    return MeasurementSet(vehicle, path, surfaces, runs, notes=man.get("notes"))
