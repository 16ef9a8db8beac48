"""Measurement-set channel columns in SI and other units: converted to the channel's unit, or refused by name.

linveh's g is 386.09 in/s^2 (the seed's, linveh.units.G_IN_S2), the g of every model output: an m/s^2
column is divided by 386.09 x 0.0254 = 9.806686 m/s^2, so a measured and a predicted acceleration are
compared in one unit (the standard 9.80665 m/s^2 would put a 3.7 ppm bias between them).
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from linveh.io import MeasurementError, load_measurements
from linveh.io.columns import suffix_unit
from linveh.units import G_IN_S2

G_M_S2 = G_IN_S2 * 0.0254          # linveh's g in m/s^2
N = 200


def _signals():
    rng = np.random.default_rng(3)
    return rng.standard_normal((N, 3)) * [0.05, 0.3, 0.2]       # bounce g, pitch rad/s^2, wheel g


def _ride(cols, scales, x=None):
    x = _signals() if x is None else x
    rows = ["t_s," + ",".join(cols)]
    for i in range(N):
        rows.append(f"{i / 100:.6f}," + ",".join(repr(float(v * s)) for v, s in zip(x[i], scales)))
    return "\n".join(rows) + "\n"


def _set(tmp_path, name, ride, psd=None):
    folder = tmp_path / name
    folder.mkdir()
    runs = [{"id": "r", "kind": "ride", "surface": "hard", "speed_mph": 5.0, "csv": "ride.csv"}]
    (folder / "ride.csv").write_text(ride)
    if psd is not None:
        runs.append({"id": "p", "kind": "psd", "surface": "hard", "speed_mph": 5.0, "csv": "psd.csv"})
        (folder / "psd.csv").write_text(psd)
    (folder / "manifest.json").write_text(json.dumps({"vehicle": "trailer",
                                                      "surfaces": {"hard": {"roughness_C_ft": 1.4e-5}},
                                                      "runs": runs}))
    return folder


def _err(folder):
    with pytest.raises(MeasurementError) as ei:
        load_measurements(folder)
    return str(ei.value)


def test_si_columns_are_converted_to_the_channels_units(tmp_path):
    x = _signals()
    a = load_measurements(_set(tmp_path, "g", _ride(("bounce_g", "pitch_rad_s2", "wheel_g"), (1, 1, 1), x)))
    b = load_measurements(_set(tmp_path, "si", _ride(("bounce_m_s2", "pitch_deg_s2", "wheel_in_s2"),
                                                     (G_M_S2, 180 / math.pi, G_IN_S2), x)))
    ra, rb = a.runs[0].data.channels, b.runs[0].data.channels
    assert list(ra) == list(rb) == ["bounce", "pitch", "wheel"]
    for c in ra:
        np.testing.assert_allclose(rb[c], ra[c], rtol=1e-14, atol=0, err_msg=c)
    # the m/s^2 column is the g column x 9.806686 (linveh's g), not x 9.80665
    m_s2 = np.array([float(r.split(",")[1]) for r in _ride(("bounce_m_s2", "p", "w"), (G_M_S2, 1, 1), x)
                     .splitlines()[1:]])
    np.testing.assert_allclose(m_s2 / rb["bounce"], 9.806686, rtol=1e-12)
    assert not np.allclose(m_s2 / rb["bounce"], 9.80665, rtol=1e-7, atol=0)


def test_psd_columns_convert_by_the_factor_squared(tmp_path):
    f = [float(v) for v in np.linspace(0, 10, 21)]
    p = [1e-4 * (1 + v) for v in f]
    psd_g = "f_hz,bounce_g\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(f, p))
    psd_si = "f_hz,bounce_m_s2\n" + "".join(f"{a!r},{b * G_M_S2 ** 2!r}\n" for a, b in zip(f, p))
    ride = _ride(("bounce_g",), (1,))
    a = load_measurements(_set(tmp_path, "a", ride, psd_g)).runs[1].data.channels["bounce"]
    b = load_measurements(_set(tmp_path, "b", ride, psd_si)).runs[1].data.channels["bounce"]
    np.testing.assert_allclose(b, a, rtol=1e-14)


@pytest.mark.parametrize("column,words", [
    ("bounce_rad_s2", "rad/s^2 is an angular acceleration, but channel 'bounce' is a linear acceleration (g); "
                      "expected bounce_g or the channel in another unit of its kind (bounce_g, bounce_m_s2"),
    ("pitch_m_s2", "m/s^2 is a linear acceleration, but channel 'pitch' is an angular acceleration (rad/s^2); "
                   "expected pitch_rad_s2 or the channel in another unit of its kind (pitch_rad_s2, pitch_deg_s2)"),
    ("wheel_m", "m is a length, but channel 'wheel' is a linear acceleration (g)"),
    ("bounce_furlong_s2", None),                      # a length over s^2: read (pint knows the furlong)
    ("bounce_xyz_s2", "unit suffix 'xyz_s2' of channel 'bounce': unknown unit 'xyz' in 'xyz/s^2'; expected bounce_g"),
    ("bounce_m_s2_", "unit suffix 'm_s2_' of channel 'bounce': 'm_s2_' is not a unit suffix"),
    ("bounce_kg", "kg is a mass, but channel 'bounce' is a linear acceleration (g)"),
])
def test_wrong_kind_or_unknown_suffix_is_refused_by_name(tmp_path, column, words):
    folder = _set(tmp_path, "s", _ride((column, "pitch_rad_s2", "wheel_g") if not column.startswith("pitch")
                                       else ("bounce_g", column, "wheel_g"), (1, 1, 1)))
    if words is None:
        assert load_measurements(folder).runs[0].data.channels["bounce"].size == N
        return
    msg = _err(folder)
    assert msg.startswith(f"{folder / 'ride.csv'}, row 1 (header), column {column}: ") or \
        msg.startswith(f"ride.csv, row 1 (header), column {column}: "), msg
    assert words in msg, msg


def test_one_channel_in_two_columns_is_refused(tmp_path):
    msg = _err(_set(tmp_path, "s", _ride(("bounce_g", "bounce_m_s2", "wheel_g"), (1, G_M_S2, 1))))
    assert "column bounce_m_s2: channel 'bounce' is also column bounce_g; expected one column per channel" in msg


def test_si_column_ranges_are_the_channels_ranges_in_its_unit(tmp_path):
    x = _signals()
    x[5, 0] = 150.0 / G_M_S2            # 150 m/s^2 is 15.3 g: inside the 100 g range
    load_measurements(_set(tmp_path, "ok", _ride(("bounce_m_s2",), (G_M_S2,), x)))
    x[5, 0] = 101.0                     # 101 g in m/s^2
    msg = _err(_set(tmp_path, "bad", _ride(("bounce_m_s2",), (G_M_S2,), x)))
    assert "row 7, column bounce_m_s2" in msg and "outside the accepted range" in msg and "m/s^2" in msg, msg


def test_suffix_unit_words():
    assert suffix_unit("m_s2") == "m/s^2" and suffix_unit("g") == "g" and suffix_unit("deg_s2") == "deg/s^2"
    assert suffix_unit("rad_s2") == "rad/s^2" and suffix_unit("in_s2") == "in/s^2"


def test_own_columns_load_without_pint(tmp_path):
    folder = _set(tmp_path, "s", _ride(("bounce_g", "pitch_rad_s2", "wheel_g"), (1, 1, 1)))
    code = (f"import sys; from linveh.io import load_measurements; load_measurements({str(folder)!r}); "
            "assert 'pint' not in sys.modules; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                         env={"PYTHONPATH": str(Path(__file__).resolve().parents[1]), "PATH": "/usr/bin:/bin",
                              "HOME": str(tmp_path)})
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def _profile_set(tmp_path, name, header, xs, zs):
    folder = tmp_path / name
    folder.mkdir()
    n = header.count(",")
    rows = [header] + [f"{x!r}" + f",{z!r}" * n for x, z in zip(xs, zs)]
    (folder / "course.csv").write_text("\n".join(rows) + "\n")
    (folder / "ride.csv").write_text(_ride(("bounce_g",), (1,)))
    (folder / "manifest.json").write_text(json.dumps({
        "vehicle": "trailer", "surfaces": {"course": {"profile_csv": "course.csv"}},
        "runs": [{"id": "r", "kind": "ride", "surface": "course", "speed_mph": 5.0, "csv": "ride.csv"}]}))
    return folder


def test_profile_columns_in_metres_are_converted_to_feet(tmp_path):
    x_ft = [0.5 * i for i in range(40)]
    z_ft = [0.01 * math.sin(i) for i in range(40)]
    a = load_measurements(_profile_set(tmp_path, "ft", "x_ft,z_ft", x_ft, z_ft)).surfaces["course"].profile
    b = load_measurements(_profile_set(tmp_path, "m", "x_m,z_mm", [x * 0.3048 for x in x_ft],
                                       [z * 304.8 for z in z_ft])).surfaces["course"].profile
    np.testing.assert_allclose(b.z_ft, a.z_ft, rtol=1e-13, atol=1e-17)
    assert math.isclose(b.spacing_ft, a.spacing_ft, rel_tol=1e-12)


@pytest.mark.parametrize("header,column,words", [
    ("x_ft,z_s", "z_s", "s is a time, but profile column 'z' is a length (ft); expected z_ft or the profile column "
                        "in another unit of its kind (z_ft, z_m, z_mm, z_in)"),
    ("x_m_s2,z_ft", "x_m_s2", "m/s^2 is a linear acceleration, but profile column 'x' is a length (ft)"),
    ("z_ft,x_m", "z_ft", "the first column must be x_ft"),
    ("x_ft,z_ft,z_m", "z_m", "profile column 'z' is also column z_ft; expected one column per profile column"),
])
def test_profile_columns_of_the_wrong_kind_are_refused(tmp_path, header, column, words):
    msg = _err(_profile_set(tmp_path, "p", header, [0.5 * i for i in range(40)],
                            [0.01 * math.sin(i) for i in range(40)]))
    assert "course.csv, row 1 (header)" in msg and f"column {column}" in msg and words in msg, msg
