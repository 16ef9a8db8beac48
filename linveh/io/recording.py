"""Recordings to measurement sets: :func:`import_recording` (CLI ``linveh import``).

A test-drive recording -- an ASAM MDF 3/4 file (read with asammdf, extra ``linveh[mdf]``),
a CSV file, an HDF5 file (h5py, extra ``linveh[hdf5]``) or a Parquet file (pyarrow, extra
``linveh[parquet]``) -- becomes a measurement set (:mod:`linveh.io.manifest`): one ``ride`` run
per constant-speed stretch, the channels converted to the vehicle's (units, sign and axis
convention, sensor position), resampled with an anti-aliasing filter, and the provenance
(source file and its SHA-256, the mapping, the windows) kept in the manifest's ``provenance``.

The mapping file (TOML)
-----------------------
::

    vehicle = "trailer"              # a shipped vehicle, or a description file (relative to this file)

    [recording]
    time = "t"                       # CSV, HDF5, Parquet: the time column / dataset; MDF: each
                                     # channel's own master (time) channel, this key is not needed
    time_unit = "s"                  # optional (default s): any pint time unit
    rate_hz = 100.0                  # optional: resample every channel to this rate (anti-aliased)
    resample_mixed_rates = false     # optional: channels at different rates are resampled to rate_hz
                                     # (true, needs rate_hz) or refused (false, the default)

    [channels.bounce]                # a channel of the vehicle (Vehicle.channels)
    source = "AccZ_front"            # the file's channel (CSV column, MDF channel, HDF5 dataset path)
    unit = "m/s^2"                   # pint unit; "g" alone is standard gravity 9.80665 m/s^2. May be
                                     # omitted when the file states it (MDF); when both are given they
                                     # must be the same quantity.
    axis = "SAE J670"                # "ISO 8855" (z up, pitch nose down, roll left side up) or
                                     # "SAE J670" (z down, pitch nose up, roll left side up)
    sign = 1                         # optional extra factor, +1 or -1 (a sensor mounted upside down)
    position_in = [60.0, 0.0]        # optional: the sensor is a vertical accelerometer at x forward,
                                     # y left of the body c.g. (in; or position_m in m)

    [channels.pitch]
    source = "PitchAcc"
    unit = "deg/s^2"
    axis = "ISO 8855"

    [surfaces.hard]                  # one or more surfaces: exactly one of
    roughness_C_ft = 1.4e-5          #   the seed's roughness C (ft), or
    # profile_csv = "road.csv"       #   a profile in the set format (x_ft + the vehicle's profile
                                     #   columns), relative to this file; copied into the set, or
    # crg = "road.crg"               #   an ASAM OpenCRG road (linveh.terrain.read_crg), relative to this
    # crg_offset_m = 0.0             #   file, the vehicle's centreline this far left of its reference
                                     #   line (m, default 0); copied into the set as <surface>.crg

    [speed]                          # optional: the speed channel
    source = "v_x"
    unit = "km/h"
    tolerance_mph = 0.3              # a run is a stretch whose speed spread (max - min) is at most this
    min_duration_s = 20.0            # and that lasts at least this long
    surface = "hard"                 # surface of the runs found (optional when there is one surface)

    [[runs]]                         # explicit windows (then [speed] only gives their speed)
    id = "hard-3"                    # optional (default <surface>-<speed>mph)
    start_s = 2.0                    # recording time (s)
    end_s = 62.0
    surface = "hard"                 # optional when there is one surface
    speed_mph = 3.0                  # optional when [speed] is given (the window's mean; its spread must
                                     # then be within tolerance_mph)

Without ``[[runs]]`` the runs are the constant-speed stretches of ``[speed]`` (a stretch is grown
sample by sample from its start while the spread of its speed stays within ``tolerance_mph``;
stretches shorter than ``min_duration_s`` and speeds under 0.1 mph are dropped).

Conventions (linveh's, :doc:`ARCHITECTURE.md` "Conventions"): vertical positive up, truck pitch
nose up, roll left side up (the trailer's pitch, about its hitch, is positive nose down). A
vertical channel in SAE J670 (z down) changes sign; pitch in ISO 8855 (rotation about y left:
positive nose down) changes sign for a nose-up vehicle, in SAE J670 (about y right: nose up) for
a nose-down one; roll is left side up in both. Channels other than vertical accelerations,
pitch and roll take no ``axis`` (give ``sign``).

A sensor at ``position_in`` measures the vertical acceleration of that point of the body,
a_z(x, y) = bounce + (x·pitch + y·roll)/g (:func:`linveh.comfort.point_structure`; trailer:
bounce·(1 − x/180 in)). The vehicle channel is solved from all mapped sensors, each a row
over the coordinates' accelerations (a least-squares solve checked exact to 1e-9): on the
trailer one sensor gives bounce; on the truck a sensor off the c.g. also needs the pitch (and,
off the centre line, the roll) channel mapped, else it is refused naming what is missing.

Resampling: :func:`scipy.signal.resample_poly` (polyphase FIR, Kaiser window beta 8
(:data:`RESAMPLE_WINDOW`), the anti-aliasing low-pass at the lower Nyquist frequency; zero phase,
so channels stay aligned and a spectrum's shape below the cut-off is kept; any rational ratio,
e.g. 2048 -> 100 Hz; ends padded with a fitted line, ``padtype="line"``). Measured at 1000 -> 100 Hz:
gain 1 within 1e-4 up to 30 Hz (0.3 of the new rate), 0.99 at 40 Hz, 0.87 at 45 Hz; what would
fold into the band from 140 or 160 Hz is left at 5e-6 of its amplitude. :func:`scipy.signal.decimate` was not chosen:
integer factors only and, by default, a phase-shifting IIR filter. The whole recording is
resampled before the windows are cut, so the filter's end effects stay outside the runs.

Bad input -- a missing file channel, a vehicle channel the vehicle lacks, a unit of the wrong
kind, NaN gaps, dropped samples, non-monotonic time, channels at different rates (without
``resample_mixed_rates``), a damaged file, a window outside the recording, an unknown mapping
key -- raises :class:`RecordingError` (a :class:`~linveh.io.csvread.MeasurementError`) naming
the file, the channel or key and what was expected, before anything is written: the set
folder is written as a whole (:class:`linveh.outputs.OwnedFolder`, marker ``.linveh-import.json``),
a folder linveh did not write is refused unless ``force``, and the new set is read back with
:func:`~linveh.io.load_measurements` in its staging folder before it is moved into place.
"""

from __future__ import annotations

import csv
import difflib
import gc
import math
import re
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np

from linveh._validate import fmt
from linveh.comfort import _pitch_sign as _comfort_pitch_sign, point_structure
from linveh.outputs import OwnedFolder, sha256_file
from linveh.units import G_IN_S2, pint_registry
from linveh.vehicles import get_vehicle

from .csvread import MeasurementError, read_table, read_text
from .manifest import LIMITS, MeasurementSet, load_measurements, RideData, Run, Surface, _Files, _load_profile, set_vehicle
from .writer import _safe_name, save_measurements

__all__ = ["import_recording", "read_mapping", "RecordingError", "AXES", "MARKER"]

#: Marker file of the sets written by ``linveh import``.
MARKER = ".linveh-import.json"
TOOL = "linveh import"
#: Axis conventions of a mapped channel.
AXES = ("ISO 8855", "SAE J670")
#: Largest gap (samples) tolerated as jitter: a step beyond 1.5 median steps is a dropped sample.
DROP_FACTOR = 1.5
#: Two channels are at the same rate when their rates agree within this (relative).
RATE_RTOL = 1e-6
#: Largest denominator of the resampling ratio (target/source rate, :class:`fractions.Fraction`).
MAX_RATIO_DENOMINATOR = 10_000
MIN_SPEED_MPH = LIMITS["speed_mph"].lo
#: The anti-aliasing FIR's window (scipy's default Kaiser beta 5 leaves a passband ripple of 1.3e-3).
RESAMPLE_WINDOW = ("kaiser", 8.0)
_MPH_M_S = 0.44704

_TOP = {"vehicle", "recording", "channels", "surfaces", "speed", "runs", "notes"}
_RECORDING = {"time", "time_unit", "rate_hz", "resample_mixed_rates"}
_CHANNEL = {"source", "unit", "axis", "sign", "position_in", "position_m"}
_SURFACE = {"roughness_C_ft", "profile_csv", "crg", "crg_offset_m", "notes"}
_SPEED = {"source", "unit", "tolerance_mph", "min_duration_s", "surface"}
_RUN = {"id", "start_s", "end_s", "surface", "speed_mph", "notes"}


class RecordingError(MeasurementError):
    """A recording or its mapping that cannot become a measurement set (file, channel or key, expected)."""


# ----------------------------------------------------------------------------- units (pint, lazily)
def _ureg():
    """linveh's one pint registry (:func:`linveh.units.pint_registry`: built on first use, without dask)."""
    return pint_registry()


def _quantity(unit, file, key):
    """pint Quantity of 1 ``unit`` (``g`` alone is standard gravity)."""
    if not isinstance(unit, str) or not unit.strip():
        raise RecordingError(f"{unit!r}: expected a unit (text such as 'm/s^2', 'g', 'deg/s^2')", file, key=key)
    text = re.sub(r"(?<![A-Za-z_])g(?![A-Za-z_0-9])", "standard_gravity", unit.strip())
    ureg = _ureg()
    try:
        return ureg.Quantity(1.0, text)
    except Exception as exc:         # pint raises several kinds (UndefinedUnitError, DefinitionSyntaxError, ...)
        raise RecordingError(f"{unit!r} is not a unit pint knows ({type(exc).__name__}); expected e.g. "
                             f"'m/s^2', 'g', 'deg/s^2', 'rad/s^2', 'km/h'", file, key=key) from None


def _factor(unit, target, kind, file, key):
    """Factor converting ``unit`` to ``target`` (a pint unit); a unit of another kind is refused."""
    q = _quantity(unit, file, key)
    ureg = _ureg()
    t = ureg.Quantity(1.0, target)
    if q.dimensionality != t.dimensionality:
        raise RecordingError(f"unit {unit!r} is a {q.dimensionality}, not {kind} ({t.dimensionality}); "
                             f"expected a unit such as {_EXAMPLES[kind]}", file, key=key)
    return float(q.to(target).magnitude)


_EXAMPLES = {"a linear acceleration": "'m/s^2', 'g', 'in/s^2'",
             "an angular acceleration": "'rad/s^2', 'deg/s^2' (a rate gyro's deg/s must be differentiated "
                                        "first: not done here)",
             "a speed": "'km/h', 'm/s', 'mph'", "a time": "'s', 'ms'"}
# linveh channel units -> pint
_PINT = {"g": "inch/second**2", "in/s^2": "inch/second**2", "rad/s^2": "radian/second**2"}


# ----------------------------------------------------------------------------- the mapping
def _check_keys(d, allowed, required, file, where):
    if not isinstance(d, dict):
        raise RecordingError(f"expected a table, got {type(d).__name__}", file, key=where)
    for k in d:
        if k not in allowed:
            near = difflib.get_close_matches(k, sorted(allowed), n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise RecordingError(f"unknown key{hint}; expected any of {', '.join(sorted(allowed))}", file,
                                 key=f"{where}.{k}" if where else k)
    for k in required:
        if k not in d:
            raise RecordingError("missing key", file, key=f"{where}.{k}" if where else k)


def _num(d, k, file, where, positive=True):
    v = d[k]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (positive and v <= 0):
        raise RecordingError(f"{v!r}: expected a finite number{' > 0' if positive else ''}", file,
                             key=f"{where}.{k}")
    return float(v)


def _text(d, k, file, where):
    v = d[k]
    if not isinstance(v, str) or not v.strip():
        raise RecordingError(f"{v!r}: expected a name (text)", file, key=f"{where}.{k}")
    return v


def read_mapping(mapping):
    """Read and check a mapping (see the module docstring).

    Parameters
    ----------
    mapping : str, Path or dict
        A TOML file, or its content as a dict (relative files are then relative to the working folder).

    Returns
    -------
    (dict, Path or None, str)
        The mapping, the folder its relative files are in, and its label for messages.

    Raises
    ------
    RecordingError
        Not TOML, an unknown or missing key, a value of the wrong type.
    """
    import tomllib      # stdlib from Python 3.11: imported here so that linveh still imports on 3.10
    if isinstance(mapping, dict):
        m, base, label = mapping, Path.cwd(), "mapping"
    else:
        p = Path(mapping)
        label = str(p)
        try:
            text = read_text(p, label=label, max_bytes=1024 * 1024)
        except MeasurementError as exc:
            raise RecordingError(exc.detail, label) from None
        try:
            m = tomllib.loads(text)
        except (tomllib.TOMLDecodeError, ValueError) as exc:   # ValueError: integers beyond Python's digit limit
            raise RecordingError(f"not TOML ({exc})", label) from None
        base = p.parent
    _check_keys(m, _TOP, ("vehicle", "channels", "surfaces"), label, "")
    if not isinstance(m["channels"], dict) or not m["channels"]:
        raise RecordingError("expected a table of at least one vehicle channel ([channels.<name>])", label,
                             key="channels")
    for name, ch in m["channels"].items():
        where = f"channels.{name}"
        _check_keys(ch, _CHANNEL, ("source",), label, where)
        _text(ch, "source", label, where)
        if "axis" in ch and ch["axis"] not in AXES:
            raise RecordingError(f"{ch['axis']!r}: expected one of {', '.join(map(repr, AXES))}", label,
                                 key=f"{where}.axis")
        if "sign" in ch and (isinstance(ch["sign"], bool) or ch["sign"] not in (1, -1)):
            raise RecordingError(f"{ch['sign']!r}: expected 1 or -1", label, key=f"{where}.sign")
        if "position_in" in ch and "position_m" in ch:
            raise RecordingError("give one of position_in or position_m", label, key=f"{where}.position_m")
        for k in ("position_in", "position_m"):
            if k in ch:
                v = ch[k]
                if (not isinstance(v, list) or len(v) != 2 or
                        not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                                for x in v)):
                    raise RecordingError(f"{v!r}: expected [x forward, y left] of the body c.g., two numbers",
                                         label, key=f"{where}.{k}")
    if not isinstance(m["surfaces"], dict) or not m["surfaces"]:
        raise RecordingError("expected a table of at least one surface ([surfaces.<name>])", label,
                             key="surfaces")
    for name, s in m["surfaces"].items():
        where = f"surfaces.{name}"
        _check_keys(s, _SURFACE, (), label, where)
        given = [k for k in ("roughness_C_ft", "profile_csv", "crg") if k in s]
        if len(given) != 1:
            raise RecordingError(f"a surface needs exactly one of roughness_C_ft, profile_csv or crg, got "
                                 f"{' and '.join(given) or 'none'}", label, key=where)
        if "crg_offset_m" in s and "crg" not in s:
            raise RecordingError("applies to a crg surface only", label, key=f"{where}.crg_offset_m")
    rec = m.get("recording", {})
    _check_keys(rec, _RECORDING, (), label, "recording")
    if "speed" in m:
        _check_keys(m["speed"], _SPEED, ("source", "unit", "tolerance_mph"), label, "speed")
    runs = m.get("runs")
    if runs is not None:
        if not isinstance(runs, list) or not runs:
            raise RecordingError("expected a non-empty array of tables ([[runs]])", label, key="runs")
        for i, r in enumerate(runs):
            _check_keys(r, _RUN, ("start_s", "end_s"), label, f"runs[{i}]")
    elif "speed" not in m:
        raise RecordingError("no runs: give [[runs]] windows or a [speed] channel whose constant-speed "
                             "stretches are the runs", label, key="runs")
    return m, base, label


# ----------------------------------------------------------------------------- readers
class _Signal:
    __slots__ = ("t", "x", "unit")

    def __init__(self, t, x, unit=None):
        self.t, self.x, self.unit = t, x, unit


def _src_key(key):
    """The mapping key of a source: ``channels.<name>.source`` or ``speed.source``."""
    return "speed.source" if key == "speed" else f"channels.{key}.source"


def _missing(name, available, file, key):
    near = difflib.get_close_matches(name, list(available), n=3)
    hint = f"; close names: {', '.join(near)}" if near else ""
    avail = sorted(available)
    shown = ", ".join(avail[:12]) + (f" and {len(avail) - 12} more" if len(avail) > 12 else "")
    return RecordingError(f"channel {name!r} is not in the file{hint}; the file has {shown}", file, key=key)


def _format_of(path):
    suf = path.suffix.lower()
    if suf in (".mf4", ".mdf", ".mf3", ".dat"):
        return "mdf"
    if suf == ".csv":
        return "csv"
    if suf in (".h5", ".hdf5", ".hdf"):
        return "hdf5"
    if suf in (".parquet", ".pq"):
        return "parquet"
    raise RecordingError(f"unknown recording format {path.suffix!r}; expected .mf4/.mdf (ASAM MDF), .csv, "
                         f".h5/.hdf5 (HDF5) or .parquet", str(path))


def _need(module, extra, file):
    try:
        return __import__(module)
    except ImportError:
        raise RecordingError(f"reading this file needs the Python package {module!r}; install it with "
                             f"pip install 'linveh[{extra}]'", file) from None


def _read_mdf(path, sources, label):
    asammdf = _need("asammdf", "mdf", label)
    hook = sys.unraisablehook
    sys.unraisablehook = lambda _u: None     # asammdf's destructor of a half-opened file complains on stderr
    try:
        try:
            mdf = asammdf.MDF(str(path))
        except Exception as exc:     # asammdf raises many kinds on a damaged file
            raise RecordingError(f"damaged or not an ASAM MDF file: it cannot be read ({type(exc).__name__}: "
                                 f"{str(exc)[:120]}); expected a complete MDF 3 or 4 file (a cut file, "
                                 f"e.g. an interrupted copy, is refused)", label) from None
        finally:
            gc.collect()
    finally:
        sys.unraisablehook = hook
    try:
        out = {}
        for key, name in sources.items():
            if name not in mdf.channels_db:
                raise _missing(name, mdf.channels_db, label, _src_key(key))
            try:
                s = mdf.get(name)
            except Exception as exc:
                raise RecordingError(f"channel {name!r} cannot be read ({type(exc).__name__}: {str(exc)[:120]}); "
                                     f"the file is damaged or the name is ambiguous", label, key=_src_key(key)) from None
            try:
                x = np.asarray(s.samples, dtype=float)
            except (TypeError, ValueError):
                raise RecordingError(f"channel {name!r} holds {s.samples.dtype} samples; expected numbers",
                                     label, key=_src_key(key)) from None
            out[key] = _Signal(np.asarray(s.timestamps, dtype=float), x, s.unit or None)
        fmt_name = f"ASAM MDF {mdf.version}"
    finally:
        mdf.close()
    return out, fmt_name


def _table(names, columns, sources, label, time_name, fmt_name):
    if time_name is None:
        raise RecordingError(f"a {fmt_name} recording needs its time column: give [recording] time", label,
                             key="recording.time")
    if time_name not in names:
        raise _missing(time_name, names, label, "recording.time")
    t = np.asarray(columns(time_name), dtype=float)
    out = {}
    for key, name in sources.items():
        if name not in names:
            raise _missing(name, names, label, _src_key(key))
        try:
            x = np.asarray(columns(name), dtype=float)
        except (TypeError, ValueError):
            raise RecordingError(f"channel {name!r} is not numeric; expected numbers", label,
                                 key=_src_key(key)) from None
        if x.shape != t.shape:
            raise RecordingError(f"channel {name!r} has {x.size} samples, the time {time_name!r} {t.size}; "
                                 f"expected one sample per time", label, key=_src_key(key))
        out[key] = _Signal(t, x)
    return out


def _read_csv(path, sources, label, time_name):
    if time_name is None:
        raise RecordingError("a CSV recording needs its time column: give [recording] time", label,
                             key="recording.time")
    with open(path, encoding="utf-8-sig", errors="replace", newline="") as fh:
        header = next(csv.reader([fh.readline()]), [])
    for key, name in [("recording.time", time_name), *((_src_key(k), n) for k, n in sources.items())]:
        if name not in header:
            raise _missing(name, header, label, key)
    wanted = list(dict.fromkeys([time_name, *sources.values()]))
    others = [h for h in header if h not in wanted]
    _, data, rows = read_table(path, required=wanted, optional=others, numeric=wanted, label=label,
                               blank_ok=[w for w in wanted if w != time_name], follow_links=True)
    t = data[time_name]
    return {key: _Signal(t, data[name]) for key, name in sources.items()}, rows


def _read_hdf5(path, sources, label, time_name):
    h5py = _need("h5py", "hdf5", label)
    try:
        f = h5py.File(str(path), "r")
    except Exception as exc:
        raise RecordingError(f"damaged or not an HDF5 file ({type(exc).__name__}: {str(exc)[:120]})", label) from None
    with f:
        names = []
        f.visit(lambda n: names.append(n) if isinstance(f[n], h5py.Dataset) else None)
        return _table(names, lambda n: f[n][()], sources, label, time_name, "HDF5")


def _read_parquet(path, sources, label, time_name):
    _need("pyarrow", "parquet", label)
    import pyarrow.parquet as pq
    try:
        tab = pq.read_table(str(path))
    except Exception as exc:
        raise RecordingError(f"damaged or not a Parquet file ({type(exc).__name__}: {str(exc)[:120]})",
                             label) from None
    return _table(tab.column_names, lambda n: tab.column(n).to_numpy(), sources, label, time_name, "Parquet")


# ----------------------------------------------------------------------------- time and samples
def _check_series(sig, name, label, key):
    """Finite, increasing, uniform time; no NaN gap. Returns the sampling rate (Hz)."""
    t, x = sig.t, sig.x
    if t.size < 2:
        raise RecordingError(f"channel {name!r}: {t.size} sample(s); expected a time series", label, key=key)
    if not np.all(np.isfinite(t)):
        i = int(np.flatnonzero(~np.isfinite(t))[0])
        raise RecordingError(f"channel {name!r}: time of sample {i} is {t[i]}; expected finite times", label, key=key)
    d = np.diff(t)
    back = np.flatnonzero(d <= 0)
    if back.size:
        i = int(back[0]) + 1
        raise RecordingError(f"channel {name!r}: time is not increasing at sample {i} ({fmt(t[i - 1])} s then "
                             f"{fmt(t[i])} s); expected strictly increasing time", label, key=key)
    step = float(np.median(d))
    gap = np.flatnonzero(d > DROP_FACTOR * step)
    if gap.size:
        i = int(gap[0])
        n = int(round(d[i] / step)) - 1
        raise RecordingError(f"channel {name!r}: dropped samples: a step of {d[i]:.6g} s after t = {fmt(t[i])} s "
                             f"(sample {i}; about {n} sample(s) missing, {gap.size} gap(s) in all); expected a "
                             f"uniform step of {step:.6g} s", label, key=key)
    jit = np.flatnonzero(np.abs(d - step) > 0.01 * step)
    if jit.size:
        i = int(jit[0])
        raise RecordingError(f"channel {name!r}: step {d[i]:.6g} s after t = {fmt(t[i])} s differs from the "
                             f"median step {step:.6g} s by more than 1 %; expected uniform sampling", label, key=key)
    bad = ~np.isfinite(x)
    if bad.any():
        idx = np.flatnonzero(bad)
        i0 = int(idx[0])
        runs = int(np.count_nonzero(np.diff(idx) > 1)) + 1
        raise RecordingError(f"channel {name!r}: {idx.size} NaN/inf sample(s) in {runs} gap(s), the first at "
                             f"t = {fmt(t[i0])} s (sample {i0}); expected a complete record (cut the run "
                             f"windows around the gaps)", label, key=key)
    return (t.size - 1) / float(t[-1] - t[0])


def _resample(x, fs_from, fs_to, label, key):
    from scipy.signal import resample_poly
    ratio = Fraction(fs_to / fs_from).limit_denominator(MAX_RATIO_DENOMINATOR)
    if abs(float(ratio) * fs_from / fs_to - 1.0) > 1e-6:
        raise RecordingError(f"cannot resample {fmt(fs_from)} Hz to {fmt(fs_to)} Hz by a ratio of whole numbers "
                             f"up to {MAX_RATIO_DENOMINATOR}; expected a rate_hz in a simple ratio to the file's",
                             label, key=key)
    if ratio == 1:
        return x
    return resample_poly(x, ratio.numerator, ratio.denominator, window=RESAMPLE_WINDOW, padtype="line")


def _common(sigs, rates, rec, label):
    """(t, {key: samples}) on one time grid; rate_hz applied; mixed rates resampled or refused."""
    keys = list(sigs)
    rate = rec.get("rate_hz")
    first = keys[0]
    mixed = [k for k in keys if abs(rates[k] / rates[first] - 1) > RATE_RTOL or sigs[k].t.size != sigs[first].t.size
             or abs(sigs[k].t[0] - sigs[first].t[0]) > 0.01 / rates[first]]
    if mixed and not (rec.get("resample_mixed_rates") and rate):
        k = mixed[0]
        raise RecordingError(f"channels at different rates or times: {first} at {rates[first]:.6g} Hz from "
                             f"t = {sigs[first].t[0]:.6g} s ({sigs[first].t.size} samples), {k} at "
                             f"{rates[k]:.6g} Hz from t = {sigs[k].t[0]:.6g} s ({sigs[k].t.size} samples); "
                             f"expected one time base, or [recording] resample_mixed_rates = true with rate_hz",
                             label, key=_src_key(k))
    if not rate:
        return sigs[first].t, {k: sigs[k].x for k in keys}, rates[first]
    out = {}
    t0s = {}
    for k in keys:
        out[k] = _resample(sigs[k].x, rates[k], rate, label, k)
        t0s[k] = float(sigs[k].t[0])
    t0 = max(t0s.values())
    for k in keys:
        shift = (t0 - t0s[k]) * rate
        if abs(shift - round(shift)) > 0.01:
            raise RecordingError(f"starts at t = {fmt(t0s[k])} s, {fmt(t0 - t0s[k])} s before the latest channel: "
                                 f"not a whole number of {fmt(1 / rate)} s steps; expected channels that start "
                                 f"on a common sample grid", label, key=k)
        out[k] = out[k][int(round(shift)):]
    n = min(v.size for v in out.values())
    return t0 + np.arange(n) / rate, {k: v[:n] for k, v in out.items()}, float(rate)


# ----------------------------------------------------------------------------- channel conversion
def _pitch_sign(struct):
    return _comfort_pitch_sign(struct.outputs) if "bounce" in struct.outputs and "pitch" in struct.outputs else 1.0


def _axis_factor(name, ch, unit, struct, label):
    key = f"channels.{name}.axis"
    axis = ch.get("axis")
    if unit != "rad/s^2":                       # a linear acceleration: vertical
        return 1.0 if axis in (None, "ISO 8855") else -1.0
    if axis is None:
        return 1.0
    if name == "roll":
        return 1.0
    if name == "pitch":
        nose_up = _pitch_sign(struct)           # +1: linveh's pitch is nose up; -1: nose down (trailer)
        return nose_up if axis == "SAE J670" else -nose_up
    raise RecordingError(f"the vehicle channel {name!r} is an angular acceleration neither pitch nor roll: "
                         f"linveh does not know its axis; give sign instead", label, key=key)


def _body_channel(name, outs):
    """True when the channel is a linear acceleration of the body: a combination of bounce, pitch, roll."""
    def row(c):
        r, _, scale = outs[c]
        return np.asarray(r, float) * float(scale)
    if name not in outs or outs[name][1] == "rad/s^2":
        return False
    body = [row(c) for c in ("bounce", "pitch", "roll") if c in outs]
    if not body:
        return False
    B = np.vstack(body)
    own = row(name)
    a, *_ = np.linalg.lstsq(B.T, own, rcond=None)
    return bool(np.linalg.norm(B.T @ a - own) <= 1e-9 * np.linalg.norm(own))


def _convert(m, v, struct, sigs, label):
    """{vehicle channel: samples in its unit, linveh's convention} (sensor positions solved)."""
    outs = struct.outputs
    rows, values, positioned = {}, {}, []
    for name, ch in m["channels"].items():
        unit = v.channel_units[name]
        key = f"channels.{name}"
        src_unit = ch.get("unit")
        file_unit = sigs[name].unit
        if src_unit is None and not file_unit:
            raise RecordingError(f"no unit: the file states none for {ch['source']!r}; give the unit", label,
                                 key=f"{key}.unit")
        pos = ch.get("position_in")
        if "position_m" in ch:
            pos = [x / 0.0254 for x in ch["position_m"]]
        kind = "an angular acceleration" if unit == "rad/s^2" else "a linear acceleration"
        if pos is not None and not _body_channel(name, outs):
            raise RecordingError(f"a position is for a vertical accelerometer on the body; {name!r} is not a "
                                 f"vertical acceleration of the body (bounce, pitch, roll motion)", label,
                                 key=f"{key}.position_in")
        target = "inch/second**2" if pos is not None else _PINT[unit]
        f = _factor(src_unit or file_unit, target, kind, label, f"{key}.unit")
        if src_unit is not None and file_unit:
            try:
                f_file = _factor(file_unit, target, kind, label, f"{key}.unit")
            except RecordingError as exc:          # a unit pint does not know: the mapping's is used;
                f_file = None if "not a unit pint knows" in exc.detail else math.nan   # another kind: refused
            if f_file is not None and not abs(f_file / f - 1) <= 1e-9:
                raise RecordingError(f"the mapping says {src_unit!r}, the file says {file_unit!r} for "
                                     f"{ch['source']!r}; expected the same unit (or no unit in the mapping)",
                                     label, key=f"{key}.unit")
        if unit == "g" or pos is not None:
            f = f / G_IN_S2                      # in/s^2 -> linveh's g (386.09 in/s^2)
        f *= _axis_factor(name, ch, unit, struct, label) * ch.get("sign", 1)
        values[name] = f * sigs[name].x
        if name not in outs:
            raise RecordingError(f"the vehicle channel {name!r} is not an output of the model", label, key=key)
        if pos is None:
            r, _, scale = outs[name]
            rows[name] = np.asarray(r, float) * float(scale)
        else:
            try:
                ps = point_structure(struct, pos[0], pos[1], name="_sensor")
            except ValueError as exc:
                raise RecordingError(f"cannot place a sensor: {exc}", label, key=f"{key}.position_in") from None
            rows[name] = np.asarray(ps.outputs["_sensor"][0], float)
            positioned.append(name)
    if not positioned:
        return values
    out = dict(values)
    direct = [n for n in rows if n not in positioned]
    for name in positioned:
        r, _, scale = outs[name]
        own = np.asarray(r, float) * float(scale)          # the channel's row
        sensor = rows[name]                                # the sensor's row: own·a0 + Σ direct·a_k
        for basis in ([name], [name, *direct]):            # the sensor alone first, then with the others
            B = np.vstack([own] + [rows[n] for n in basis[1:]])
            a, *_ = np.linalg.lstsq(B.T, sensor, rcond=None)
            if np.linalg.norm(B.T @ a - sensor) <= 1e-9 * np.linalg.norm(sensor) and abs(a[0]) > 1e-6:
                break
        else:
            others = [n for n in v.channels if n not in rows]
            raise RecordingError(f"a vertical accelerometer at {pos_text(m['channels'][name])} also sees motions "
                                 f"that the mapped channels do not separate from {name}; map "
                                 f"{' and '.join(others) or 'other sensors'} too, or give the sensor at the c.g.",
                                 label, key=f"channels.{name}.position_in")
        out[name] = (values[name] - sum(a[k] * values[n] for k, n in enumerate(basis[1:], 1))) / a[0]
    return out


def pos_text(ch):
    if "position_m" in ch:
        return f"({fmt(ch['position_m'][0])}, {fmt(ch['position_m'][1])}) m"
    return f"({fmt(ch['position_in'][0])}, {fmt(ch['position_in'][1])}) in"


# ----------------------------------------------------------------------------- windows
def _speed_windows(t, v_mph, tol, min_dur):
    """[(i0, i1)] of the maximal stretches (grown from their start) whose speed spread is <= tol."""
    out = []
    n = v_mph.size
    i = 0
    while i < n:
        lo = hi = v_mph[i]
        j = i + 1
        while j < n:
            x = v_mph[j]
            lo2, hi2 = min(lo, x), max(hi, x)
            if hi2 - lo2 > tol:
                break
            lo, hi = lo2, hi2
            j += 1
        if (t[j - 1] - t[i]) >= min_dur and lo >= MIN_SPEED_MPH:
            out.append((i, j))
        i = j
    return out


def _runs(m, t, data, speed_mph, label):
    surfaces = list(m["surfaces"])
    sp = m.get("speed", {})
    tol = sp.get("tolerance_mph")
    if tol is not None:
        tol = _num(sp, "tolerance_mph", label, "speed")
    span = f"the recording runs from {fmt(t[0])} to {fmt(t[-1])} s"

    def surface_of(d, where):
        s = d.get("surface")
        if s is None:
            if len(surfaces) > 1:
                raise RecordingError(f"which surface? the mapping has {', '.join(surfaces)}", label,
                                     key=f"{where}.surface")
            return surfaces[0]
        if s not in m["surfaces"]:
            raise RecordingError(f"unknown surface {s!r}; the mapping's surfaces are {', '.join(surfaces)}", label,
                                 key=f"{where}.surface")
        return s

    windows = []
    if m.get("runs") is not None:
        for k, r in enumerate(m["runs"]):
            where = f"runs[{k}]"
            a, b = _num(r, "start_s", label, where, False), _num(r, "end_s", label, where, False)
            if not a < b:
                raise RecordingError(f"start_s {fmt(a)} s is not before end_s {fmt(b)} s", label, key=where)
            eps = 1e-9 * max(1.0, abs(t[-1]))
            if a < t[0] - eps or b > t[-1] + eps:
                raise RecordingError(f"window {fmt(a)} to {fmt(b)} s is outside the recording: {span}; expected a "
                                     f"window inside it", label, key=where)
            i0 = int(np.searchsorted(t, a - eps))
            i1 = int(np.searchsorted(t, b + eps, side="right"))
            if "speed_mph" in r:
                v = _num(r, "speed_mph", label, where)
            elif speed_mph is not None:
                v = float(np.mean(speed_mph[i0:i1]))
            else:
                raise RecordingError("no speed: give speed_mph or a [speed] channel", label, key=f"{where}.speed_mph")
            if speed_mph is not None and tol is not None:
                spread = float(np.ptp(speed_mph[i0:i1]))
                if spread > tol:
                    raise RecordingError(f"the speed varies by {spread:.3g} mph in the window; expected a "
                                         f"constant-speed run (spread <= tolerance_mph {fmt(tol)})", label, key=where)
            windows.append(dict(id=r.get("id"), i0=i0, i1=i1, surface=surface_of(r, where), speed_mph=v,
                                notes=r.get("notes")))
    else:
        min_dur = _num(sp, "min_duration_s", label, "speed") if "min_duration_s" in sp else 10.0
        found = _speed_windows(t, speed_mph, tol, min_dur)
        if not found:
            raise RecordingError(f"no constant-speed stretch of at least {fmt(min_dur)} s (speed spread <= "
                                 f"{fmt(tol)} mph, speed >= {fmt(MIN_SPEED_MPH)} mph) in the recording; {span}, "
                                 f"speeds {fmt(float(np.min(speed_mph)))} to {fmt(float(np.max(speed_mph)))} mph",
                                 label, key="speed")
        s = surface_of(sp, "speed")
        for i0, i1 in found:
            windows.append(dict(id=None, i0=i0, i1=i1, surface=s, speed_mph=float(np.mean(speed_mph[i0:i1])),
                                notes=None))
    runs, ids = [], set()
    for w in windows:
        if w["i1"] - w["i0"] < 16:
            raise RecordingError(f"window of {w['i1'] - w['i0']} samples; expected at least 16", label, key="runs")
        rid = w["id"] or f"{w['surface']}-{w['speed_mph']:.3g}mph"
        base, k = rid, 2
        while rid in ids:
            rid, k = f"{base}-{k}", k + 1
        if w["id"] and base != rid:
            raise RecordingError(f"run id {base!r} used twice", label, key="runs")
        ids.add(rid)
        sl = slice(w["i0"], w["i1"])
        runs.append(Run(rid, "ride", w["surface"], round(w["speed_mph"], 6),
                        RideData(t_s=t[sl].copy(), channels={c: x[sl].copy() for c, x in data.items()}),
                        csv=f"{_safe_name(rid)}.csv", notes=w["notes"]))
        w.update(id=rid, start_s=float(t[w["i0"]]), end_s=float(t[w["i1"] - 1]), samples=w["i1"] - w["i0"])
    return runs, [{k: w[k] for k in ("id", "start_s", "end_s", "samples", "surface", "speed_mph")} for w in windows]


# ----------------------------------------------------------------------------- surfaces
def _surfaces(m, base, vehicle, label):
    out = {}
    for name, s in m["surfaces"].items():
        where = f"surfaces.{name}"
        if "roughness_C_ft" in s:
            C = _num(s, "roughness_C_ft", label, where)
            LIMITS["roughness_C_ft"].check(C, fmt(C), label, where, "roughness_C_ft")
            out[name] = Surface(name, C_ft=C, notes=s.get("notes"))
        elif "profile_csv" in s:
            fname = _text(s, "profile_csv", label, where)
            prof = _load_profile(_Files(base), fname, vehicle, name, label, where)
            out[name] = Surface(name, profile=prof, profile_csv=f"profile_{_safe_name(name)}.csv",
                                notes=s.get("notes"))
        else:
            from linveh.terrain.crg import read_crg
            fname = _text(s, "crg", label, where)
            fpath, flabel = _Files(base).resolve(fname, label, where, f"{where}.crg")
            road = read_crg(fpath, label=flabel)                  # CrgError names the file, line and key
            off = _num(s, "crg_offset_m", label, where, positive=False) if "crg_offset_m" in s else 0.0
            LIMITS["crg_offset_m"].check(off, fmt(off), label, where, key="crg_offset_m")
            try:
                out[name] = Surface.from_crg(name, road, vehicle, offset_m=off, crg=f"{_safe_name(name)}.crg",
                                             notes=s.get("notes"))
            except ValueError as exc:         # an offset that puts a track off the surveyed width
                raise RecordingError(str(exc), label, where, key="crg_offset_m") from None
    return out


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return str(x)                   # TOML dates and times


# ----------------------------------------------------------------------------- import_recording
def import_recording(path, mapping, set_dir, force=False, say=None) -> MeasurementSet:
    """Make a measurement set of a recording (see the module docstring for the mapping).

    Parameters
    ----------
    path : str or Path
        The recording: ``.mf4``/``.mdf`` (ASAM MDF 3 or 4), ``.csv``, ``.h5``/``.hdf5``, ``.parquet``.
    mapping : str, Path or dict
        The mapping (TOML file or its content).
    set_dir : str or Path
        The measurement-set folder to write (created; a folder not written by ``linveh import`` is
        refused unless ``force``, and a file linveh did not write is never overwritten without it).
    force : bool
        Write into a folder that ``linveh import`` did not write (:class:`linveh.outputs.OwnedFolder`).
    say : callable, optional
        Where notes go (default: stderr).

    Returns
    -------
    MeasurementSet
        The set as read back from ``set_dir``; its ``provenance`` holds the source file, its SHA-256,
        format, the mapping, the resampling and the windows.

    Raises
    ------
    RecordingError
        For every problem of the recording or the mapping (file, channel or key, what was expected);
        nothing is written then.
    linveh.outputs.OutputPathError, linveh.outputs.OwnershipError
        ``set_dir`` cannot be written, or holds files linveh did not write.
    """
    try:
        return _import(path, mapping, set_dir, force, say)
    except RecordingError:
        raise
    except MeasurementError as exc:       # the strict CSV reader's and the profile loader's: same place
        if isinstance(exc.row, str):      # a location in a mapping or manifest: the column is a key
            raise RecordingError(exc.detail, exc.file, exc.row, key=exc.column) from None
        raise RecordingError(exc.detail, exc.file, exc.row, exc.column) from None


def _import(path, mapping, set_dir, force, say):
    m, base, mlabel = read_mapping(mapping)
    path = Path(path)
    label = str(path)
    if not path.is_file():
        raise RecordingError("file not found; expected a recording file", label)
    fmt_kind = _format_of(path)
    folder = OwnedFolder(set_dir, MARKER, TOOL, force=force, option="--into", say=say)
    folder.check()

    vspec = m["vehicle"]
    if isinstance(vspec, str) and (vspec.endswith(".toml") or vspec.endswith(".json")):
        vspec = str(base / vspec)
    try:
        vehicle = set_vehicle(vspec)
    except ValueError as exc:
        raise RecordingError(f"{exc}", mlabel, key="vehicle") from None
    v = get_vehicle(vehicle)
    for name in m["channels"]:
        if name not in v.channels:
            raise RecordingError(f"the {v.name} has no channel {name!r}; expected any of {', '.join(v.channels)}",
                                 mlabel, key=f"channels.{name}")
    struct = v.structure()
    surfaces = _surfaces(m, base, vehicle, mlabel)
    rec = m.get("recording", {})
    if "rate_hz" in rec:
        r = _num(rec, "rate_hz", mlabel, "recording")
        LIMITS["sample_rate_hz"].check(r, fmt(r), mlabel, "recording", "rate_hz")
    if rec.get("resample_mixed_rates") and "rate_hz" not in rec:
        raise RecordingError("resample_mixed_rates needs rate_hz (the common rate)", mlabel, key="recording.rate_hz")
    sources = {name: ch["source"] for name, ch in m["channels"].items()}
    if "speed" in m:
        sources["speed"] = _text(m["speed"], "source", mlabel, "speed")
    time_name = rec.get("time")
    if fmt_kind == "mdf":
        sigs, fmt_name = _read_mdf(path, sources, label)
    elif fmt_kind == "csv":
        sigs, _ = _read_csv(path, sources, label, time_name)
        fmt_name = "CSV"
    elif fmt_kind == "hdf5":
        sigs, fmt_name = _read_hdf5(path, sources, label, time_name), "HDF5"
    else:
        sigs, fmt_name = _read_parquet(path, sources, label, time_name), "Parquet"
    tf = 1.0 if fmt_kind == "mdf" else _factor(rec.get("time_unit", "s"), "second", "a time", mlabel,
                                                  "recording.time_unit")     # MDF time is in s
    rates = {}
    for key, sig in sigs.items():
        sig.t = sig.t * tf
        rates[key] = _check_series(sig, sources[key], label, f"channels.{key}" if key != "speed" else "speed")
    t, xs, fs = _common(sigs, rates, rec, label)
    speed_mph = None
    if "speed" in m:
        sp = xs.pop("speed")
        speed_mph = sp * _factor(m["speed"]["unit"], "m/s", "a speed", mlabel, "speed.unit") / _MPH_M_S
    for name in list(xs):
        sigs[name].x = xs[name]
    data = _convert(m, v, struct, sigs, mlabel)
    data = {c: data[c] for c in v.channels if c in data}
    for c, x in data.items():                # the set format's ranges, named in the recording's terms
        lim = LIMITS["acceleration_" + v.channel_units[c]]
        out = np.flatnonzero((x < lim.lo) | (x > lim.hi))
        if out.size:
            i = int(out[0])
            raise RecordingError(f"channel {m['channels'][c]['source']!r} as {c}: {x[i]:.6g} {v.channel_units[c]} at "
                                 f"t = {fmt(float(t[i]))} s is outside {fmt(lim.lo)} to {fmt(lim.hi)} "
                                 f"{v.channel_units[c]} ({lim.reason}); check its unit", mlabel,
                                 key=f"channels.{c}.unit")
    runs, windows = _runs(m, t, data, speed_mph, mlabel)
    provenance = {
        "written_by": TOOL,
        "source": {"file": path.name, "sha256": sha256_file(path), "format": fmt_name, "bytes": path.stat().st_size},
        "mapping": _jsonable(m),
        "mapping_file": None if isinstance(mapping, dict) else Path(mapping).name,
        "resampling": {"from_hz": {k: round(r, 9) for k, r in rates.items()}, "to_hz": round(fs, 9),
                       "method": "scipy.signal.resample_poly (polyphase FIR, Kaiser window beta 8, padtype line)"
                       if any(abs(r / fs - 1) > RATE_RTOL for r in rates.values()) else "none"},
        "windows": windows,
    }
    if not isinstance(mapping, dict):
        provenance["mapping_sha256"] = sha256_file(mapping)
    mset = MeasurementSet(vehicle, None, surfaces, runs, notes=m.get("notes"),
                          vehicle_file=None if isinstance(vehicle, str) else "vehicle.json")
    mset.provenance = provenance
    staging = folder.stage()
    try:
        save_measurements(mset, staging)
        back = load_measurements(staging)     # the set reads back, within the format's limits
    except MeasurementError as exc:
        folder.abort()
        where = str(exc).replace(str(staging), str(set_dir))         # name the set's file, not the staging copy
        raise RecordingError(f"the imported set does not pass the set format ({where}); check the mapping's "
                             f"units and channels", label) from None
    except BaseException:
        folder.abort()
        raise
    folder.commit(info={"source": path.name, "sha256": provenance["source"]["sha256"]})
    back.path = Path(set_dir)                 # the same files, moved into place
    return back
