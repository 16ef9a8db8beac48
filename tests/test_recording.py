"""Recordings to measurement sets (issue 20, items 3 and 4): linveh.io.import_recording, linveh import.

The recordings are written here with the file formats' own libraries (asammdf, csv, h5py,
pyarrow) from the truth generator's runs (:func:`linveh.workbench.synthetic.make_set`, a
trailer whose tire is 30 % stiffer than the model's): two constant-speed runs joined by an
acceleration ramp, channels in SI with their own names, the body accelerometer 60 in ahead of
the c.g. and stored z down (SAE J670), pitch in deg/s², a speed channel in km/h.

Tolerances: the imported runs equal the native runs to 1e-9 relative (both sets are written
with 10 significant digits; the conversions m/s² -> g and deg/s² -> rad/s² are exact to
1e-15); diagnoses of the native and the imported set select the same hypothesis and fit the same
value to 1e-6 relative (the same numbers in, the same optimizer).
"""

import csv
import hashlib
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from linveh.io import load_measurements
from linveh.io.recording import RecordingError, import_recording
from linveh.outputs import OwnershipError
from linveh.units import G_IN_S2

G_M_S2 = G_IN_S2 * 0.0254          # linveh's g in m/s^2 (386.09 in/s^2)
X_SENSOR_IN = 60.0                 # body accelerometer ahead of the c.g. (trailer: sees bounce·(1 − x/180))
RAMP = 300                         # samples of the acceleration between the runs (3 s at 100 Hz)
K_TRUE = 1.3 * 915.0               # the hidden cause: the tire's true stiffness (lb/in)


def _toml(d):
    """A small TOML writer for the mappings of these tests (tables of scalars and lists)."""
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        return repr(float(v)) if isinstance(v, float) else str(v)

    lines = [f"{k} = {val(v)}" for k, v in d.items() if not isinstance(v, (dict, list)) or
             (isinstance(v, list) and not (v and isinstance(v[0], dict)))]

    def table(prefix, t):
        out = [f"[{prefix}]"] + [f"{k} = {val(v)}" for k, v in t.items() if not isinstance(v, dict)]
        for k, v in t.items():
            if isinstance(v, dict):
                out += table(f"{prefix}.{json.dumps(k) if ' ' in k else k}", v)
        return out

    for k, v in d.items():
        if isinstance(v, dict):
            lines += table(k, v)
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                lines += [f"[[{k}]]"] + [f"{a} = {val(b)}" for a, b in item.items()]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    from linveh.workbench.synthetic import make_set
    path = tmp_path_factory.mktemp("native") / "set"
    make_set("trailer", true_params={"k_tire": K_TRUE}, runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
                                                              {"kind": "ride", "surface": "hard", "speed_mph": 6.0}],
             noise=0.02, seed=102, duration_s=40.0, path=path)
    return load_measurements(path)


def _channels(native):
    """The recording's channels (SI, own names, z down at the front sensor) and its time (s), 100 Hz."""
    a, b = native.runs
    ramp = 0.002 * np.sin(np.arange(RAMP) * 0.7)
    parts = {"bounce": [], "pitch": [], "wheel": [], "speed": []}
    for r, v in ((a, 3.0), (None, None), (b, 6.0)):
        if r is None:
            for c in ("bounce", "wheel"):
                parts[c].append(ramp)
            parts["pitch"].append(ramp * G_IN_S2 / 180.0)
            parts["speed"].append(np.linspace(3.5, 5.5, RAMP))
            continue
        for c in ("bounce", "pitch", "wheel"):
            parts[c].append(r.data.channels[c])
        parts["speed"].append(np.full(r.data.t_s.size, v))
    x = {c: np.concatenate(p) for c, p in parts.items()}
    t = np.arange(x["bounce"].size) / 100.0
    return t, {"AccZ_front": -x["bounce"] * (1.0 - X_SENSOR_IN / 180.0) * G_M_S2,     # z down (SAE J670), m/s^2
               "PitchAcc": np.degrees(x["pitch"]),                                  # deg/s^2, nose down + (ISO)
               "AccZ_axle": x["wheel"] * G_M_S2,                                    # m/s^2, z up
               "v_x": x["speed"] * 1.609344}                                        # km/h


UNITS = {"AccZ_front": "m/s^2", "PitchAcc": "deg/s^2", "AccZ_axle": "m/s^2", "v_x": "km/h"}


def _mapping(**over):
    m = {"vehicle": "trailer",
         "channels": {"bounce": {"source": "AccZ_front", "unit": "m/s^2", "axis": "SAE J670",
                                 "position_in": [X_SENSOR_IN, 0.0]},
                      "pitch": {"source": "PitchAcc", "unit": "deg/s^2", "axis": "ISO 8855"},
                      "wheel": {"source": "AccZ_axle", "unit": "m/s^2", "axis": "ISO 8855"}},
         "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}},
         "speed": {"source": "v_x", "unit": "km/h", "tolerance_mph": 0.3, "min_duration_s": 20.0}}
    m.update(over)
    return m


def _write_mdf(path, t, chans, units=UNITS, times=None):
    from asammdf import MDF, Signal
    mdf = MDF(version="4.10")
    sigs = [Signal(np.asarray(x, float), np.asarray((times or {}).get(n, t), float), name=n, unit=units.get(n, ""))
            for n, x in chans.items()]
    for group in ([[s] for s in sigs] if times else [sigs]):     # own time bases: one channel group each
        mdf.append(group)
    mdf.save(str(path), overwrite=True)
    mdf.close()
    return path


def _write_csv(path, t, chans, time_name="time"):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([time_name, *chans, "Comment_channel"])
        for i in range(t.size):
            w.writerow([repr(float(t[i]))] + [repr(float(x[i])) for x in chans.values()] + ["7"])
    return path


def _map_file(tmp_path, m, name="map.toml"):
    p = tmp_path / name
    p.write_text(_toml(m))
    return p


def _same_runs(native, imported, rtol=1e-9):
    assert [r.speed_mph for r in imported.runs] == [r.speed_mph for r in native.runs]
    for a, b in zip(native.runs, imported.runs):
        assert b.data.t_s.size == a.data.t_s.size
        assert b.data.fs_hz == pytest.approx(a.data.fs_hz, rel=1e-9)
        for c, x in a.data.channels.items():
            scale = float(np.max(np.abs(x)))
            assert np.max(np.abs(b.data.channels[c] - x)) <= rtol * scale, c


# ----------------------------------------------------------------------------- formats
def test_mdf4_import_equals_the_native_runs_and_keeps_provenance(native, tmp_path):
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    mp = _map_file(tmp_path, _mapping())
    ms = import_recording(rec, mp, tmp_path / "set")
    assert [r.id for r in ms.runs] == ["hard-3mph", "hard-6mph"]
    _same_runs(native, ms)
    prov = ms.provenance
    assert prov["source"]["file"] == "drive.mf4"
    assert prov["source"]["sha256"] == hashlib.sha256(rec.read_bytes()).hexdigest()
    assert prov["source"]["format"].startswith("ASAM MDF 4")
    assert prov["mapping"]["channels"]["bounce"]["axis"] == "SAE J670"
    assert prov["mapping_sha256"] == hashlib.sha256(mp.read_bytes()).hexdigest()
    n = native.runs[0].data.t_s.size
    assert [(w["start_s"], w["samples"]) for w in prov["windows"]] == [(0.0, n), (pytest.approx((n + RAMP) / 100.0), n)]
    man = json.loads((tmp_path / "set" / "manifest.json").read_text())
    assert man["provenance"] == prov                        # in the manifest, read back as written


def test_csv_import_with_time_windows_equals_the_native_runs(native, tmp_path):
    t, chans = _channels(native)
    rec = _write_csv(tmp_path / "drive.csv", t, chans)
    n = native.runs[0].data.t_s.size
    m = _mapping(recording={"time": "time"},
                 runs=[{"id": "a", "start_s": 0.0, "end_s": (n - 1) / 100.0, "speed_mph": 3.0},
                       {"id": "b", "start_s": (n + RAMP) / 100.0, "end_s": (2 * n + RAMP - 1) / 100.0}])
    ms = import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    assert [r.id for r in ms.runs] == ["a", "b"]
    _same_runs(native, ms)
    assert ms.provenance["source"]["format"] == "CSV"


@pytest.mark.parametrize("fmt", ["hdf5", "parquet"])
def test_hdf5_and_parquet_import(native, tmp_path, fmt):
    t, chans = _channels(native)
    if fmt == "hdf5":
        import h5py
        rec = tmp_path / "drive.h5"
        with h5py.File(rec, "w") as f:
            f["time"] = t
            for n, x in chans.items():
                f[f"daq/{n}"] = x
        m = _mapping(recording={"time": "time"})
        for ch in m["channels"].values():
            ch["source"] = "daq/" + ch["source"]
        m["speed"]["source"] = "daq/v_x"
    else:
        import pyarrow as pa
        import pyarrow.parquet as pq
        rec = tmp_path / "drive.parquet"
        pq.write_table(pa.table({"time": t, **chans}), rec)
        m = _mapping(recording={"time": "time"})
    ms = import_recording(rec, m, tmp_path / "set")
    _same_runs(native, ms)


# ----------------------------------------------------------------------------- resampling and sensors
def _sines(fs, n, f1=5.0, f2=140.0, a2=0.5):
    t = np.arange(n) / fs
    return t, 0.2 * np.sin(2 * np.pi * f1 * t) + a2 * np.sin(2 * np.pi * f2 * t)


def _one_channel_mapping(**rec):
    return {"vehicle": "trailer", "recording": dict(time="time", **rec),
            "channels": {"bounce": {"source": "a", "unit": "g", "axis": "ISO 8855"}},
            "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}},
            "runs": [{"start_s": 2.0, "end_s": 18.0, "speed_mph": 5.0}]}


def test_resampling_keeps_the_band_and_removes_what_would_alias(tmp_path):
    """1000 Hz -> 100 Hz: a 5 Hz sine keeps its amplitude (2e-4); a 140 Hz one, which plain decimation
    would fold to 40 Hz with its full amplitude, is removed by the anti-aliasing filter (< 1e-4 of it)."""
    t, x = _sines(1000.0, 20_000)
    rec = tmp_path / "fast.csv"
    _write_csv(rec, t, {"a": x})
    ms = import_recording(rec, _one_channel_mapping(rate_hz=100.0), tmp_path / "set")
    r = ms.runs[0].data
    assert r.fs_hz == pytest.approx(100.0, rel=1e-9)
    y = r.channels["bounce"] * G_IN_S2 * 0.0254 / 9.80665          # back to standard g
    tt = r.t_s
    basis = np.column_stack([np.sin(2 * np.pi * f * tt) for f in (5.0, 40.0)] +
                            [np.cos(2 * np.pi * f * tt) for f in (5.0, 40.0)])
    c, *_ = np.linalg.lstsq(basis, y, rcond=None)
    amp5, amp40 = math.hypot(c[0], c[2]), math.hypot(c[1], c[3])
    assert amp5 == pytest.approx(0.2, rel=2e-4)
    assert amp40 < 1e-4 * 0.5
    assert ms.provenance["resampling"]["to_hz"] == 100.0
    assert "resample_poly" in ms.provenance["resampling"]["method"]


def test_mixed_rates_refused_or_resampled_when_asked(tmp_path):
    t1, x1 = _sines(200.0, 4000, a2=0.0)
    t2 = np.arange(2000) / 100.0
    x2 = 0.2 * np.sin(2 * np.pi * 5.0 * t2)
    rec = _write_mdf(tmp_path / "mixed.mf4", None, {"A": x1, "P": x2}, units={"A": "g", "P": "rad/s^2"},
                     times={"A": t1, "P": t2})
    m = {"vehicle": "trailer", "channels": {"bounce": {"source": "A", "axis": "ISO 8855"},
                                            "pitch": {"source": "P", "axis": "ISO 8855"}},
         "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}}, "runs": [{"start_s": 2.0, "end_s": 18.0, "speed_mph": 5.0}]}
    with pytest.raises(RecordingError, match=r"different rates.*200 Hz.*100 Hz.*resample_mixed_rates"):
        import_recording(rec, m, tmp_path / "refused")
    assert not (tmp_path / "refused").exists()
    m["recording"] = {"rate_hz": 100.0, "resample_mixed_rates": True}
    ms = import_recording(rec, m, tmp_path / "set")
    d = ms.runs[0].data
    ref = 0.2 * np.sin(2 * np.pi * 5.0 * d.t_s)
    # bounce (200 Hz -> 100 Hz, standard g -> linveh g) and pitch (already 100 Hz) on one grid
    assert np.max(np.abs(d.channels["bounce"] * G_IN_S2 * 0.0254 / 9.80665 - ref)) < 2e-3 * 0.2
    assert np.max(np.abs(d.channels["pitch"] - ref)) < 1e-9


def _truck_signals(n=3000, seed=1):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 100.0
    b, p, r = (np.convolve(rng.standard_normal(n), np.ones(5) / 5, "same") * s for s in (0.05, 2.0, 1.5))
    return t, b, p, r


def test_truck_accelerometer_off_the_cg_becomes_bounce(tmp_path):
    """A vertical accelerometer at (x, y) on the truck body reads bounce + (x·pitch + y·roll)/g (ARCHITECTURE
    conventions: pitch nose up, roll left side up); with pitch and roll mapped, bounce comes back (1e-9)."""
    t, b, p, r = _truck_signals()
    x_in, y_in = 80.0, -25.0
    sensor = b + (x_in * p + y_in * r) / G_IN_S2
    rec = tmp_path / "truck.csv"
    _write_csv(rec, t, {"az": sensor * G_M_S2, "q": p, "rr": r})
    m = {"vehicle": "truck", "recording": {"time": "time"},
         "channels": {"bounce": {"source": "az", "unit": "m/s^2", "axis": "ISO 8855", "position_in": [x_in, y_in]},
                      "pitch": {"source": "q", "unit": "rad/s^2", "axis": "SAE J670"},
                      "roll": {"source": "rr", "unit": "rad/s^2", "axis": "ISO 8855"}},
         "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}}, "runs": [{"start_s": 1.0, "end_s": 29.0, "speed_mph": 20.0}]}
    ms = import_recording(rec, m, tmp_path / "set")
    d = ms.runs[0].data
    i0 = int(round(1.0 * 100))
    sl = slice(i0, i0 + d.t_s.size)
    assert np.max(np.abs(d.channels["bounce"] - b[sl])) <= 1e-9 * np.max(np.abs(b))
    assert np.max(np.abs(d.channels["pitch"] - p[sl])) <= 1e-9 * np.max(np.abs(p))
    # without the roll channel the sensor's roll part cannot be separated: refused, naming roll
    del m["channels"]["roll"]
    with pytest.raises(RecordingError, match=r"channels.bounce.position_in.*map roll"):
        import_recording(rec, m, tmp_path / "refused")
    assert not (tmp_path / "refused").exists()


def test_iso_pitch_changes_sign_on_the_truck(tmp_path):
    """ISO 8855 pitch is positive nose down, linveh's truck pitch nose up: the import flips it."""
    t, b, p, r = _truck_signals()
    rec = tmp_path / "truck.csv"
    _write_csv(rec, t, {"q": -np.degrees(p)})
    m = {"vehicle": "truck", "recording": {"time": "time"},
         "channels": {"pitch": {"source": "q", "unit": "deg/s^2", "axis": "ISO 8855"}},
         "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}}, "runs": [{"start_s": 0.0, "end_s": 29.99, "speed_mph": 20.0}]}
    ms = import_recording(rec, m, tmp_path / "set")
    assert np.max(np.abs(ms.runs[0].data.channels["pitch"] - p)) <= 1e-9 * np.max(np.abs(p))


def test_profile_surface_is_copied_into_the_set(native, tmp_path):
    from linveh.terrain import random_profile
    pr = random_profile(1e-5, 2000.0, 0.5, seed=3)
    (tmp_path / "road.csv").write_text("x_ft,z_ft\n" + "".join(f"{float(x)!r},{float(z)!r}\n" for x, z in zip(pr.x_ft, pr.z_ft)))
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    m = _mapping(surfaces={"road": {"profile_csv": "road.csv"}})
    ms = import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    s = ms.surfaces["road"]
    assert s.C_ft is None and np.allclose(s.profile.z_ft, pr.z_ft, rtol=1e-9, atol=1e-15)
    assert (tmp_path / "set" / s.profile_csv).is_file()


_OPENCRG = Path(__file__).resolve().parent / "data" / "opencrg"


def test_crg_surface_is_copied_into_the_set(native, tmp_path):
    """A CRG road beside the mapping: the set's surface is that file (copied), its track the one the
    trailer's centreline sees at crg_offset_m."""
    from linveh.terrain import read_crg
    shutil.copy(_OPENCRG / "handmade_straight.crg", tmp_path / "road.crg")
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    m = _mapping(surfaces={"road": {"crg": "road.crg", "crg_offset_m": 0.5}})
    ms = import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    s = ms.surfaces["road"]
    assert s.crg == "road.crg" and s.crg_offset_m == 0.5
    assert (tmp_path / "set" / "road.crg").is_file()
    ref = read_crg(tmp_path / "road.crg").profiles("trailer", offset_m=0.5)
    assert np.allclose(s.profile.z_ft, ref.z_ft, rtol=1e-12, atol=1e-15)
    assert ms.provenance["mapping"]["surfaces"]["road"] == {"crg": "road.crg", "crg_offset_m": 0.5}


def test_damaged_crg_is_refused_and_nothing_written(native, tmp_path):
    shutil.copy(_OPENCRG / "belgian_block_damaged.crg", tmp_path / "road.crg")
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    m = _mapping(surfaces={"road": {"crg": "road.crg"}})
    with pytest.raises(RecordingError, match=r"road.crg.*cut"):
        import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    assert not (tmp_path / "set").exists()
    m = _mapping(surfaces={"road": {"crg": "road.crg", "profile_csv": "road.csv"}})
    with pytest.raises(RecordingError, match=r"exactly one of roughness_C_ft, profile_csv or crg, got profile_csv "
                                             r"and crg"):
        import_recording(rec, m, tmp_path / "set")


# ----------------------------------------------------------------------------- bad input
def _set(path, value):
    """A spoil that sets one mapping key (``path``: keys from the top)."""
    def spoil(t, c, m):
        d = m
        for k in path[:-1]:
            d = d[k]
        d[path[-1]] = value
        return t, c, m
    return spoil


def _bad_cases():
    """(name, how to spoil the recording/mapping, pattern of the message)."""
    channel_missing = _set(("channels", "wheel", "source"), "AccZ_axel")
    vehicle_channel = _set(("channels", "roll"), {"source": "PitchAcc", "unit": "deg/s^2"})
    unit_kind = _set(("channels", "pitch", "unit"), "m/s^2")
    unit_disagrees = _set(("channels", "wheel", "unit"), "g")
    unknown_key = _set(("channels", "pitch", "axes"), "ISO 8855")
    bad_axis = _set(("channels", "pitch", "axis"), "z up")

    def nan_gap(t, c, m):
        c["AccZ_axle"] = c["AccZ_axle"].copy()
        c["AccZ_axle"][1000:1020] = np.nan
        return t, c, m

    def dropped(t, c, m):
        keep = np.ones(t.size, bool)
        keep[2000:2005] = False
        return t[keep], {k: x[keep] for k, x in c.items()}, m

    def backwards(t, c, m):
        t = t.copy()
        t[1500], t[1501] = t[1501], t[1500]
        return t, c, m

    def outside(t, c, m):
        m["runs"] = [{"start_s": 10.0, "end_s": t[-1] + 5.0, "speed_mph": 3.0}]
        return t, c, m

    return [("file channel missing", channel_missing, r"key 'channels.wheel.source'.*'AccZ_axel' is not in the file.*AccZ_axle"),
            ("vehicle channel unknown", vehicle_channel, r"key 'channels.roll'.*trailer has no channel 'roll'.*bounce, pitch, wheel"),
            ("unit of the wrong kind", unit_kind, r"key 'channels.pitch.unit'.*'m/s\^2'.*not an angular acceleration"),
            ("unit disagrees with the file", unit_disagrees, r"channels.wheel.unit.*mapping says 'g', the file says 'm/s\^2'"),
            ("NaN gap", nan_gap, r"'AccZ_axle'.*20 NaN/inf sample\(s\) in 1 gap\(s\).*t = 10.0 s"),
            ("dropped samples", dropped, r"dropped samples.*t = 19.99 s.*about 5 sample\(s\) missing"),
            ("non-monotonic time", backwards, r"time is not increasing at sample 1501"),
            ("window outside", outside, r"runs\[0\].*outside the recording.*0.0 to 82.99 s"),
            ("unknown mapping key", unknown_key, r"channels.pitch.axes.*unknown key \(did you mean 'axis'\?\)"),
            ("bad axis", bad_axis, r"channels.pitch.axis.*'z up': expected one of 'ISO 8855', 'SAE J670'")]


@pytest.mark.parametrize("name,spoil,pattern", _bad_cases(), ids=[c[0] for c in _bad_cases()])
def test_bad_input_is_one_named_error_and_nothing_is_written(native, tmp_path, name, spoil, pattern):
    del name                                             # the case's id
    t, chans = _channels(native)
    t, chans, m = spoil(t, dict(chans), _mapping())
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    with pytest.raises(RecordingError, match=pattern) as err:
        import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    assert str(err.value).count("\n") == 0
    assert not (tmp_path / "set").exists()


@pytest.mark.parametrize("keep", [0.9, 0.5, 0.05])
def test_damaged_mdf_is_refused(native, tmp_path, keep, capfd):
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    raw = rec.read_bytes()
    cut = tmp_path / "cut.mf4"
    cut.write_bytes(raw[:int(len(raw) * keep)])
    with pytest.raises(RecordingError, match=r"cut\.mf4: damaged or not an ASAM MDF file.*a cut file.*is refused"):
        import_recording(cut, _mapping(), tmp_path / "set")
    assert not (tmp_path / "set").exists()
    assert "Traceback" not in capfd.readouterr().err


def test_mdf3_file_is_read(native, tmp_path):
    from asammdf import MDF, Signal
    t, chans = _channels(native)
    mdf = MDF(version="3.30")
    mdf.append([Signal(x, t, name=n, unit=UNITS[n]) for n, x in chans.items()])
    rec = tmp_path / "drive.mdf"
    mdf.save(str(rec), overwrite=True)
    mdf.close()
    ms = import_recording(rec, _mapping(), tmp_path / "set")
    assert ms.provenance["source"]["format"].startswith("ASAM MDF 3")
    _same_runs(native, ms)


def test_a_missing_optional_package_is_named(native, tmp_path, monkeypatch):
    import sys
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    monkeypatch.setitem(sys.modules, "asammdf", None)          # as if not installed
    with pytest.raises(RecordingError, match=r"needs the Python package 'asammdf'.*linveh\[mdf\]"):
        import_recording(rec, _mapping(), tmp_path / "set")
    assert not (tmp_path / "set").exists()


def _csv_bounce(tmp_path, **channel):
    t = np.arange(2000) / 100.0
    rec = _write_csv(tmp_path / "one.csv", t, {"a": 0.1 * np.sin(2 * np.pi * 3.0 * t)})
    m = _one_channel_mapping()
    m["channels"]["bounce"].update(channel)
    m["channels"]["bounce"] = {k: v for k, v in m["channels"]["bounce"].items() if v is not None}
    return rec, m


@pytest.mark.parametrize("channel,pattern", [
    ({"unit": None}, r"channels.bounce.unit.*no unit: the file states none for 'a'"),
    ({"unit": "deg/s^2"}, r"channels.bounce.unit.*not a linear acceleration"),
    ({"unit": "bananas/s^2"}, r"channels.bounce.unit.*not a unit pint knows"),
    ({"position_in": [180.0, 0.0]}, r"channels.bounce.position_in.*do not separate"),   # the trailer's hitch
    ({"position_in": [0.0, 10.0]}, r"channels.bounce.position_in.*cannot place a sensor.*no roll"),
    ({"sign": 2}, r"channels.bounce.sign.*expected 1 or -1"),
])
def test_bad_channel_entries(tmp_path, channel, pattern):
    rec, m = _csv_bounce(tmp_path, **channel)
    with pytest.raises(RecordingError, match=pattern):
        import_recording(rec, m, tmp_path / "set")
    assert not (tmp_path / "set").exists()


def test_a_position_on_a_channel_that_is_not_the_body_is_refused(native, tmp_path):
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    m = _mapping()
    m["channels"]["wheel"]["position_in"] = [0.0, 0.0]
    with pytest.raises(RecordingError, match=r"channels.wheel.position_in.*'wheel' is not a vertical acceleration "
                                             r"of the body"):
        import_recording(rec, m, tmp_path / "set")


def test_no_constant_speed_stretch_is_named(native, tmp_path):
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    m = _mapping()
    m["speed"]["min_duration_s"] = 60.0                      # the runs last 40 s
    with pytest.raises(RecordingError, match=r"key 'speed'.*no constant-speed stretch of at least 60.0 s"):
        import_recording(rec, m, tmp_path / "set")
    m = _mapping(runs=[{"start_s": 30.0, "end_s": 50.0}])      # a window across the ramp: not constant speed
    with pytest.raises(RecordingError, match=r"runs\[0\].*speed varies by 3 mph.*tolerance_mph 0.3"):
        import_recording(rec, m, tmp_path / "set")


def test_a_vehicle_description_in_the_mapping(tmp_path):
    """A user's vehicle (a description file beside the mapping): its channels, its description in the set."""
    src = Path(__file__).resolve().parents[1] / "examples" / "vehicles" / "half_car_seat.toml"
    shutil.copy(src, tmp_path / "car.toml")
    t = np.arange(3000) / 100.0
    seat = 0.05 * np.sin(2 * np.pi * 2.0 * t)
    rec = _write_csv(tmp_path / "car.csv", t, {"seat_az": seat * G_M_S2})
    m = {"vehicle": "car.toml", "recording": {"time": "time"},
         "channels": {"seat": {"source": "seat_az", "unit": "m/s^2", "axis": "SAE J670"}},
         "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}}, "runs": [{"start_s": 0.0, "end_s": 29.99, "speed_mph": 30.0}]}
    ms = import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    assert ms.vehicle_name == "half_car_seat" and (tmp_path / "set" / "vehicle.json").is_file()
    assert np.max(np.abs(ms.runs[0].data.channels["seat"] + seat)) <= 1e-9 * 0.05      # z down: sign changed
    with pytest.raises(RecordingError, match=r"half_car_seat has no channel 'wheel'.*bounce, pitch, seat"):
        m["channels"]["wheel"] = {"source": "seat_az", "unit": "g"}
        import_recording(rec, _map_file(tmp_path, m), tmp_path / "set2")


def test_csv_text_nan_is_a_recording_error_naming_row_and_column(tmp_path):
    t = np.arange(100) / 100.0
    rec = _write_csv(tmp_path / "one.csv", t, {"a": np.sin(t)})
    lines = rec.read_text().splitlines()
    lines[10] = lines[10].split(",")[0] + ",nan,7"
    rec.write_text("\n".join(lines) + "\n")
    m = _one_channel_mapping()
    with pytest.raises(RecordingError, match=r"one.csv, row 11, column a"):
        import_recording(rec, m, tmp_path / "set")


def test_mapping_file_errors(tmp_path):
    rec, m = _csv_bounce(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text("vehicle = trailer\n")                    # a bare word: not TOML
    with pytest.raises(RecordingError, match=r"bad.toml: not TOML"):
        import_recording(rec, bad, tmp_path / "set")
    m["surfaces"]["soft"] = {"roughness_C_ft": 2.32e-4}
    with pytest.raises(RecordingError, match=r"key 'runs\[0\].surface'.*which surface\? the mapping has hard, soft"):
        import_recording(rec, m, tmp_path / "set")
    m["runs"][0]["surface"] = "gravel"
    with pytest.raises(RecordingError, match=r"unknown surface 'gravel'"):
        import_recording(rec, m, tmp_path / "set")
    del m["runs"]
    with pytest.raises(RecordingError, match=r"key 'runs'.*no runs: give \[\[runs\]\] windows or a \[speed\] channel"):
        import_recording(rec, m, tmp_path / "set")
    assert not (tmp_path / "set").exists()


def test_manifest_provenance_must_be_an_object(native, tmp_path):
    from linveh.io import MeasurementError
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    import_recording(rec, _mapping(), tmp_path / "set")
    mf = tmp_path / "set" / "manifest.json"
    man = json.loads(mf.read_text())
    man["provenance"] = "from somewhere"
    mf.write_text(json.dumps(man))
    with pytest.raises(MeasurementError, match=r"key 'provenance'.*expected an object"):
        load_measurements(tmp_path / "set")


def test_a_set_beyond_the_formats_limits_is_refused_and_not_left_behind(tmp_path):
    """A unit slip (mm/s^2 recorded, m/s^2 mapped): 2000 g is beyond a ride accelerometer (the set format's
    limit of 100 g): refused naming the channel, the time and the unit key; nothing is written."""
    t = np.arange(2000) / 100.0
    rec = _write_csv(tmp_path / "one.csv", t, {"a": 2000.0 * 9.80665 * np.sin(2 * np.pi * 3.0 * t)})
    m = _one_channel_mapping()
    m["channels"]["bounce"]["unit"] = "m/s^2"
    with pytest.raises(RecordingError, match=r"key 'channels.bounce.unit'.*'a' as bounce: 374.761 g at t = 0.01 s is outside -100.0 to 100.0 g.*check its unit"):
        import_recording(rec, m, tmp_path / "set")
    assert not (tmp_path / "set").exists()


def test_csv_nan_cell_and_blank_cells(native, tmp_path):
    t, chans = _channels(native)
    rec = _write_csv(tmp_path / "drive.csv", t, chans)
    lines = rec.read_text().splitlines()
    cells = lines[500].split(",")
    cells[3] = ""                                        # a blank cell of AccZ_axle: a gap
    lines[500] = ",".join(cells)
    rec.write_text("\n".join(lines) + "\n")
    with pytest.raises(RecordingError, match=r"'AccZ_axle'.*1 NaN/inf sample\(s\).*t = 4.99 s"):
        import_recording(rec, _mapping(recording={"time": "time"}), tmp_path / "set")
    assert not (tmp_path / "set").exists()


def test_a_users_folder_is_not_overwritten_and_a_reimport_replaces_its_own(native, tmp_path):
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    user = tmp_path / "user"
    user.mkdir()
    (user / "manifest.json").write_text("{\"mine\": 1}\n")
    with pytest.raises(OwnershipError, match="not written by 'linveh import'"):
        import_recording(rec, _mapping(), user)
    assert (user / "manifest.json").read_text() == "{\"mine\": 1}\n"
    ms = import_recording(rec, _mapping(), tmp_path / "set")
    first = ms.provenance["source"]["sha256"]
    chans2 = dict(chans, AccZ_axle=chans["AccZ_axle"] * 1.01)
    _write_mdf(rec, t, chans2)
    ms2 = import_recording(rec, _mapping(), tmp_path / "set")           # its own files: replaced
    assert ms2.provenance["source"]["sha256"] != first
    assert ms2.runs[0].data.channels["wheel"] == pytest.approx(ms.runs[0].data.channels["wheel"] * 1.01, rel=1e-9)


def test_cli_import(native, tmp_path, capsys):
    from linveh.cli import main
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    mp = _map_file(tmp_path, _mapping())
    assert main(["import", str(rec), "--map", str(mp), "--into", str(tmp_path / "set")]) == 0
    out = capsys.readouterr().out
    assert "2 ride run(s)" in out and "hard-6mph" in out and "ASAM MDF 4" in out
    bad = _mapping()
    bad["channels"]["wheel"]["source"] = "nope"
    assert main(["import", str(rec), "--map", str(_map_file(tmp_path, bad, "bad.toml")), "--into",
                 str(tmp_path / "set2")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'nope' is not in the file" in err and "Traceback" not in err


# ----------------------------------------------------------------------------- diagnosis round trip
@pytest.fixture(scope="module")
def native_diagnosis(native):
    from linveh.workbench.diagnosis import diagnose
    return diagnose(native, progress=False)


def _same_diagnosis(d_native, d_imported):
    assert d_native.selected == ["parameter:k_tire"], d_native.report()
    assert d_imported.selected == d_native.selected, d_imported.report()
    a, b = d_native.final_params(), d_imported.final_params()
    assert set(a) == set(b)
    for k in a:
        assert b[k] == pytest.approx(a[k], rel=1e-6), (k, a, b)
    assert abs(a["parameter:k_tire"] / K_TRUE - 1) < 0.10
    assert d_imported.verdict == d_native.verdict


@pytest.mark.slow
def test_diagnosis_of_an_mdf4_recording_finds_the_hidden_cause(native, native_diagnosis, tmp_path):
    from linveh.workbench.diagnosis import diagnose
    t, chans = _channels(native)
    rec = _write_mdf(tmp_path / "drive.mf4", t, chans)
    ms = import_recording(rec, _map_file(tmp_path, _mapping()), tmp_path / "set")
    _same_diagnosis(native_diagnosis, diagnose(ms, progress=False))


@pytest.mark.slow
def test_diagnosis_of_a_csv_recording_finds_the_hidden_cause(native, native_diagnosis, tmp_path):
    from linveh.workbench.diagnosis import diagnose
    t, chans = _channels(native)
    rec = _write_csv(tmp_path / "drive.csv", t, chans)
    ms = import_recording(rec, _map_file(tmp_path, _mapping(recording={"time": "time"})), tmp_path / "set")
    _same_diagnosis(native_diagnosis, diagnose(ms, progress=False))


@pytest.mark.slow
def test_diagnosis_of_a_300_hz_recording_resampled_to_100_hz(native_diagnosis, tmp_path):
    """The same truth recorded at 300 Hz (make_set's own rate, no decimation) and resampled by the import
    to 100 Hz: the same hypothesis, its value within 5 % of the native 100 Hz set's and 10 % of the truth
    (the noise of the two records differs: it is drawn per sample)."""
    from linveh.workbench.diagnosis import diagnose
    from linveh.workbench.synthetic import make_set
    fast = make_set("trailer", true_params={"k_tire": K_TRUE},
                    runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
                          {"kind": "ride", "surface": "hard", "speed_mph": 6.0}],
                    noise=0.02, seed=102, duration_s=40.0, fs_hz=300.0)
    t, chans = _channels(fast)
    rec = _write_mdf(tmp_path / "drive.mf4", t / 3.0, chans)           # _channels counts 100 Hz steps
    m = _mapping(recording={"rate_hz": 100.0})
    ms = import_recording(rec, _map_file(tmp_path, m), tmp_path / "set")
    assert all(r.data.fs_hz == pytest.approx(100.0, rel=1e-9) for r in ms.runs)
    d = diagnose(ms, progress=False)
    assert d.selected == native_diagnosis.selected == ["parameter:k_tire"], d.report()
    k, k0 = d.final_params()["parameter:k_tire"], native_diagnosis.final_params()["parameter:k_tire"]
    assert abs(k / k0 - 1) < 0.05 and abs(k / K_TRUE - 1) < 0.10, (k, k0)
