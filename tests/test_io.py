"""Measurement sets: round trip, strict errors naming file/row/column, the seed's Table C-1 sets."""

import json

import numpy as np
import pytest

from linveh.io import (MeasurementError, MeasurementSet, RideData, Run, Surface,
                       load_measurements, seed_measurements)
from linveh.data.seed_values import TABLE_C1, C_LINEAR


def _ride_csv(n=200, fs=100.0, cols=("bounce_g", "pitch_rad_s2", "wheel_g")):
    t = np.arange(n) / fs
    rows = ["t_s," + ",".join(cols)]
    rng = np.random.default_rng(0)
    for i in range(n):
        rows.append(f"{t[i]:.6f}," + ",".join(f"{v:.6g}" for v in rng.standard_normal(len(cols))))
    return "\n".join(rows) + "\n"


def _write(folder, manifest, files):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "manifest.json").write_text(json.dumps(manifest) if not isinstance(manifest, str) else manifest)
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder


def _good(tmp_path, **changes):
    man = {"vehicle": "trailer",
           "surfaces": {"hard": {"roughness_C_ft": 1.4e-5},
                        "soft": {"roughness_C_ft": 2.32e-4, "soil": "seed"},
                        "course": {"profile_csv": "course.csv"}},
           "runs": [{"id": "hard-3", "kind": "ride", "surface": "hard", "speed_mph": 3.0, "csv": "hard-3.csv"},
                    {"id": "hard-3-psd", "kind": "psd", "surface": "hard", "speed_mph": 3.0,
                     "csv": "hard-3-psd.csv"},
                    {"id": "lab", "kind": "shake", "csv": "shake.csv"},
                    {"id": "field", "kind": "rms", "csv": "rms.csv"}]}
    files = {"hard-3.csv": _ride_csv(),
             "hard-3-psd.csv": "f_hz,bounce_g,wheel_g\n0,0,0\n0.5,1e-4,2e-4\n1.0,2e-4,3e-4\n",
             "shake.csv": ("level,input,freq_hz,input_disp_pp_in,channel,gain,phase_deg\n"
                           "0.1in,tire,1.0,0.1,bounce,1.2,-10\n0.1in,tire,2.0,0.1,wheel,1.5,-40\n"),
             "rms.csv": "surface,speed_mph,channel,rms\nsoft,3,bounce,0.144\nhard,3,wheel,0.064\n",
             "course.csv": "x_ft,z_ft\n" + "".join(f"{0.5 * i},{0.01 * np.sin(i)}\n" for i in range(20))}
    for k, v in changes.items():
        if k == "manifest":
            man = v(man)
        else:
            files[k] = v
    return _write(tmp_path / "set", man, files)


def _err(path):
    with pytest.raises(MeasurementError) as ei:
        load_measurements(path)
    assert isinstance(ei.value, ValueError)
    return str(ei.value)


def test_issue_format_loads(tmp_path):
    ms = load_measurements(_good(tmp_path))
    assert ms.vehicle == "trailer"
    assert [r.kind for r in ms.runs] == ["ride", "psd", "shake", "rms"]
    ride = ms.run("hard-3")
    assert set(ride.data.channels) == {"bounce", "pitch", "wheel"}
    assert ride.data.fs_hz == pytest.approx(100.0)
    assert set(ms.run("hard-3-psd").data.channels) == {"bounce", "wheel"}
    assert ms.surfaces["soft"].soil == "seed" and ms.surfaces["hard"].soil is None
    prof = ms.surfaces["course"].profile
    assert prof.spacing_ft == pytest.approx(0.5) and prof.n == 20
    assert len(ms.run("lab").data) == 2
    assert ms.run("field").data.rows[0] == ("soft", 3.0, "bounce", 0.144)
    assert [r.id for r in ms.runs_of("ride")] == ["hard-3"]


def test_round_trip_and_no_overwrite(tmp_path):
    ms = load_measurements(_good(tmp_path))
    out = tmp_path / "copy"
    ms.save(out)
    ms2 = load_measurements(out)
    assert ms2.vehicle == ms.vehicle and sorted(ms2.surfaces) == sorted(ms.surfaces)
    for r1, r2 in zip(ms.runs, ms2.runs):
        assert (r1.id, r1.kind, r1.surface, r1.speed_mph) == (r2.id, r2.kind, r2.surface, r2.speed_mph)
    a, b = ms.run("hard-3").data, ms2.run("hard-3").data
    np.testing.assert_allclose(b.t_s, a.t_s, rtol=1e-9, atol=1e-12)
    for c in a.channels:
        np.testing.assert_allclose(b.channels[c], a.channels[c], rtol=1e-9)
    np.testing.assert_allclose(ms2.run("hard-3-psd").data.channels["wheel"], ms.run("hard-3-psd").data.channels["wheel"])
    np.testing.assert_allclose(ms2.run("lab").data.gain, ms.run("lab").data.gain)
    np.testing.assert_allclose(ms2.run("lab").data.phase_deg, ms.run("lab").data.phase_deg)
    assert ms2.run("field").data.rows == ms.run("field").data.rows
    np.testing.assert_allclose(ms2.surfaces["course"].profile.z_ft, ms.surfaces["course"].profile.z_ft, rtol=1e-9,
                               atol=1e-15)
    assert ms2.surfaces["soft"].soil == "seed"
    with pytest.raises(FileExistsError, match="manifest.json"):
        ms.save(out)
    before = (out / "hard-3.csv").read_text()
    ms.save(out, overwrite=True)
    assert (out / "hard-3.csv").read_text() == before


def test_truck_profile_pair_round_trip(tmp_path):
    from linveh.terrain import random_profile
    left, right = random_profile(1.4e-5, 20.0, 0.5, seed=1, coherence=0.3)
    ms = MeasurementSet("truck", None, {"lane": Surface("lane", profile=(left, right))},
                        [Run("r", "ride", "lane", 3.0, RideData(np.arange(50) * 0.01,
                                                                 {"roll": np.linspace(0, 1, 50)}))])
    ms.save(tmp_path / "t")
    ms2 = load_measurements(tmp_path / "t")
    l2, r2 = ms2.surfaces["lane"].profile
    np.testing.assert_allclose(l2.z_ft, left.z_ft, atol=1e-12)
    np.testing.assert_allclose(r2.z_ft, right.z_ft, atol=1e-12)
    assert l2.lane == "left" and r2.lane == "right"


# ----------------------------------------------------------------------------- errors
def test_missing_manifest(tmp_path):
    (tmp_path / "empty").mkdir()
    msg = _err(tmp_path / "empty")
    assert "manifest.json" in msg and "not found" in msg


def test_missing_run_file(tmp_path):
    d = _good(tmp_path)
    (d / "rms.csv").unlink()
    msg = _err(d)
    assert "rms.csv" in msg and "not found" in msg and "runs[3]" in msg


def test_unknown_channel_column(tmp_path):
    msg = _err(_good(tmp_path, **{"hard-3.csv": _ride_csv(cols=("bounce_g", "roll_rad_s2"))}))
    assert "hard-3.csv" in msg and "row 1" in msg and "column roll_rad_s2" in msg and "trailer" in msg


def test_channel_without_unit_suffix_is_unknown(tmp_path):
    msg = _err(_good(tmp_path, **{"hard-3.csv": "t_s,bounce\n0,1\n0.01,2\n"}))
    assert "hard-3.csv" in msg and "column bounce" in msg and "bounce_g" in msg


def test_non_uniform_time(tmp_path):
    text = "t_s,bounce_g\n0,1\n0.01,1\n0.02,1\n0.035,1\n0.045,1\n"
    msg = _err(_good(tmp_path, **{"hard-3.csv": text}))
    assert "hard-3.csv" in msg and "row 5" in msg and "column t_s" in msg and "uniform" in msg


def test_time_not_increasing(tmp_path):
    msg = _err(_good(tmp_path, **{"hard-3.csv": "t_s,bounce_g\n0,1\n0.01,1\n0.01,1\n"}))
    assert "row 4" in msg and "column t_s" in msg and "increas" in msg


def test_nan_cell(tmp_path):
    text = "t_s,bounce_g,wheel_g\n0,1,1\n0.01,1,nan\n0.02,1,1\n"
    msg = _err(_good(tmp_path, **{"hard-3.csv": text}))
    assert "hard-3.csv" in msg and "row 3" in msg and "column wheel_g" in msg and "NaN" in msg


def test_inf_and_text_cells(tmp_path):
    msg = _err(_good(tmp_path, **{"hard-3-psd.csv": "f_hz,bounce_g\n0,0\n1,inf\n"}))
    assert "hard-3-psd.csv" in msg and "row 3" in msg and "column bounce_g" in msg
    msg = _err(_good(tmp_path, **{"hard-3-psd.csv": "f_hz,bounce_g\n0,0\n1,abc\n"}))
    assert "row 3" in msg and "column bounce_g" in msg and "'abc' is not a number" in msg


def test_ragged_and_blank_rows(tmp_path):
    msg = _err(_good(tmp_path, **{"hard-3.csv": "t_s,bounce_g\n0,1\n0.01\n"}))
    assert "hard-3.csv" in msg and "row 3" in msg and "cells" in msg
    msg = _err(_good(tmp_path, **{"hard-3.csv": "t_s,bounce_g\n0,1\n\n0.02,1\n"}))
    assert "row 3" in msg and "empty row" in msg


def test_negative_psd(tmp_path):
    msg = _err(_good(tmp_path, **{"hard-3-psd.csv": "f_hz,bounce_g\n0,0\n1,-1e-3\n"}))
    assert "row 3" in msg and "column bounce_g" in msg and ">= 0" in msg


def test_run_names_unknown_surface(tmp_path):
    def m(man):
        man["runs"][0]["surface"] = "gravel"
        return man
    msg = _err(_good(tmp_path, manifest=m))
    assert "manifest.json" in msg and "runs[0]" in msg and "'surface'" in msg and "gravel" in msg


def test_rms_row_names_unknown_surface_or_channel(tmp_path):
    msg = _err(_good(tmp_path, **{"rms.csv": "surface,speed_mph,channel,rms\nhard,3,bounce,0.1\nmud,3,bounce,0.1\n"}))
    assert "rms.csv" in msg and "row 3" in msg and "column surface" in msg and "mud" in msg
    msg = _err(_good(tmp_path, **{"rms.csv": "surface,speed_mph,channel,rms\nhard,3,bounce_g,0.1\n"}))
    assert "row 2" in msg and "column channel" in msg and "unit suffix" in msg
    msg = _err(_good(tmp_path, **{"rms.csv": "surface,speed_mph,channel,rms\nhard,3,bounce,0.1\nhard,3,bounce,0.2\n"}))
    assert "row 3" in msg and "repeats" in msg


def test_shake_channel_not_of_vehicle(tmp_path):
    text = ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,bounce,1\n"
            "0.1in,tire,2,0.1,roll,1\n")
    msg = _err(_good(tmp_path, **{"shake.csv": text}))
    assert "shake.csv" in msg and "row 3" in msg and "column channel" in msg and "roll" in msg
    text = "level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,rf,1,0.1,bounce,1\n"
    msg = _err(_good(tmp_path, **{"shake.csv": text}))
    assert "row 2" in msg and "column input" in msg


def test_shake_bad_gain_uses_shake_reader(tmp_path):
    text = "level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,bounce,nan\n"
    msg = _err(_good(tmp_path, **{"shake.csv": text}))
    assert "shake.csv" in msg and "row 2" in msg and "column gain" in msg


@pytest.mark.parametrize("key", ["vehicle", "surfaces", "runs"])
def test_missing_manifest_key(tmp_path, key):
    def m(man):
        del man[key]
        return man
    msg = _err(_good(tmp_path, manifest=m))
    assert "manifest.json" in msg and f"key '{key}'" in msg and "missing" in msg


def test_missing_run_keys_and_speed(tmp_path):
    def m(man):
        del man["runs"][1]["speed_mph"]
        return man
    msg = _err(_good(tmp_path, manifest=m))
    assert "runs[1]" in msg and "'speed_mph'" in msg and "missing" in msg

    def m2(man):
        del man["runs"][2]["csv"]
        return man
    msg = _err(_good(tmp_path, manifest=m2))
    assert "runs[2]" in msg and "'csv'" in msg


def test_unknown_vehicle_kind_and_key(tmp_path):
    msg = _err(_good(tmp_path, manifest=lambda m: {**m, "vehicle": "tank"}))
    assert "key 'vehicle'" in msg and "tank" in msg

    def m(man):
        man["runs"][0]["kind"] = "video"
        return man
    msg = _err(_good(tmp_path, manifest=m))
    assert "runs[0]" in msg and "key 'kind'" in msg and "video" in msg

    def m2(man):
        man["runs"][0]["speed"] = 3
        return man
    msg = _err(_good(tmp_path, manifest=m2))
    assert "runs[0]" in msg and "key 'speed'" in msg and "unknown key" in msg


def test_surface_both_or_neither(tmp_path):
    def both(man):
        man["surfaces"]["hard"]["profile_csv"] = "course.csv"
        return man
    msg = _err(_good(tmp_path, manifest=both))
    assert "surfaces.hard" in msg and "both" in msg

    def neither(man):
        man["surfaces"]["hard"] = {"soil": "seed"}
        return man
    msg = _err(_good(tmp_path, manifest=neither))
    assert "surfaces.hard" in msg and "neither" in msg


def test_bad_json_names_line(tmp_path):
    d = _good(tmp_path)
    (d / "manifest.json").write_text('{"vehicle": "trailer",\n "runs": [,]}\n')
    msg = _err(d)
    assert "manifest.json" in msg and "row 2" in msg and "invalid JSON" in msg


def test_truck_profile_columns(tmp_path):
    def m(man):
        man["vehicle"] = "truck"
        man["runs"] = [man["runs"][3]]
        return man
    msg = _err(_good(tmp_path, manifest=m))        # course.csv has x_ft,z_ft, the truck needs left/right
    assert "course.csv" in msg and "row 1" in msg and ("left_ft" in msg or "z_ft" in msg)


def test_shake_only_set_with_empty_surfaces(tmp_path):
    man = {"vehicle": "trailer", "surfaces": {}, "runs": [{"id": "lab", "kind": "shake", "csv": "s.csv"}]}
    d = _write(tmp_path / "s", man, {"s.csv": "level,input,freq_hz,input_disp_pp_in,channel,gain\n"
                                              "0.1in,tire,1,0.1,bounce,1\n"})
    ms = load_measurements(d)
    assert ms.surfaces == {} and ms.runs[0].kind == "shake"


# ----------------------------------------------------------------------------- seed sets
@pytest.mark.parametrize("vehicle", ["trailer", "truck"])
def test_seed_sets_are_table_C1(vehicle):
    ms = seed_measurements(vehicle)
    assert ms.vehicle == vehicle
    assert ms.surfaces["hard"].C_ft == C_LINEAR["hard"] and ms.surfaces["soft"].C_ft == C_LINEAR["soft"]
    assert ms.surfaces["soft"].soil == "seed" and ms.surfaces["hard"].soil is None
    (run,) = ms.runs
    got = {(s, v, c): x for s, v, c, x in run.data.rows}
    want = {(s, v, c): x for (s, v), chans in TABLE_C1[vehicle].items() for c, x in chans.items() if x is not None}
    assert got == want
    # N/A entries are absent, and the set says so
    n_na = sum(x is None for chans in TABLE_C1[vehicle].values() for x in chans.values())
    assert len(got) == 9 - n_na
    assert "N/A" in ms.notes
    assert (ms.path / "SOURCE.md").is_file()


def test_seed_measurements_on_the_surveyed_traces():
    """road='traces': Table A-1's lanes under the tires, soils kept; the seed's Table 5 observation that the
    actual hard profile brings the trailer's wheel close to the measurement (3 mph) holds for the linear
    model on the trace's spectrum: within 2 dB (measured 1.1 dB; on C·Ω⁻² it is 11.8 dB too high)."""
    from linveh.workbench.comparison import compare
    from linveh.workbench import VehicleModel
    from linveh.io import seed_measurements
    ms = seed_measurements("truck", road="traces")
    assert [p.name for p in ms.surfaces["soft"].profile] == ["soft_left", "soft_right"]
    assert ms.surfaces["soft"].soil == "seed" and ms.surfaces["hard"].soil is None
    tr = seed_measurements("trailer", road="traces")
    assert tr.surfaces["hard"].profile.name == "hard_trailer"
    cell = {(c["surface"], c["speed_mph"], c["channel"]): c for c in compare(tr, VehicleModel("trailer")).cells}
    assert abs(cell[("hard", 3.0, "wheel")]["error_db"]) < 2.0
    cC = {(c["surface"], c["speed_mph"], c["channel"]): c
          for c in compare(seed_measurements("trailer"), VehicleModel("trailer")).cells}
    assert cC[("hard", 3.0, "wheel")]["error_db"] < -6.0
    with pytest.raises(ValueError, match="road"):
        seed_measurements("trailer", road="profile")
