"""Units of vehicle descriptions: every parameter's unit read and converted, wrong kinds refused by name.

The quarter car of examples/vehicles/ is written once in linveh's US units (quarter_car.toml) and once in
SI (quarter_car_si.toml); both must give the same model. Modal frequencies in Hz do not depend on units,
so the SI file is also checked against the 2x2 eigenproblem solved in SI (kg, N/m) by numpy.
"""

import math
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

import linveh
from linveh import models as lm
from linveh import units
from linveh.vehicles import VehicleBuilder, VehicleDescription, VehicleDescriptionError, get_vehicle, load_description
from linveh.vehicles import derive as vd

ROOT = Path(__file__).resolve().parents[1]
US = ROOT / "examples" / "vehicles" / "quarter_car.toml"
SI = ROOT / "examples" / "vehicles" / "quarter_car_si.toml"
# the SI file's values (kg, N/m, N*s/m)
SI_VALUES = dict(m_body=400.0, m_wheel=45.0, k_susp=21000.0, c_susp=1600.0, k_tire=200000.0, c_tire=50.0)


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LINVEH_CACHE_DIR", str(tmp_path / "cache"))
    vd.clear_memory()
    yield
    vd.clear_memory()


# --------------------------------------------------------------------------- US and SI give one model
def test_quarter_car_us_and_si_give_the_same_modes_and_rms(cache):
    mu, ms = lm.modal_table(str(US)), lm.modal_table(str(SI))
    for a, b in zip(mu.rows, ms.rows):
        assert a.mode == b.mode
        assert math.isclose(a.undamped_hz, b.undamped_hz, rel_tol=1e-9), (a, b)
        assert math.isclose(a.damped_hz, b.damped_hz, rel_tol=1e-9), (a, b)
        assert math.isclose(a.damping_ratio, b.damping_ratio, rel_tol=1e-9), (a, b)
        assert math.isclose(a.uncoupled_hz, b.uncoupled_hz, rel_tol=1e-9), (a, b)
    for C, mph in ((1e-5, 30.0), (2.3e-4, 5.0)):
        ru = linveh.predict_rms(C, mph, vehicle=str(US))
        rs = linveh.predict_rms(C, mph, vehicle=str(SI))
        assert list(ru) == list(rs) == ["bounce", "seat", "wheel"]
        for ch in ru:
            assert math.isclose(ru[ch], rs[ch], rel_tol=1e-9), (ch, ru[ch], rs[ch])


def test_si_quarter_car_modes_against_numpy_in_si(cache):
    """Undamped modes of M x'' + K x = 0 solved in kg and N/m: the Hz are those linveh finds after converting."""
    p = SI_VALUES
    M = np.diag([p["m_body"], p["m_wheel"]])
    K = np.array([[p["k_susp"], -p["k_susp"]], [-p["k_susp"], p["k_susp"] + p["k_tire"]]])
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    want = np.sqrt(w2) / (2 * np.pi)
    got = [r.undamped_hz for r in lm.modal_table(str(SI)).rows]
    np.testing.assert_allclose(got, want, rtol=1e-9)
    assert 1.0 < got[0] < 1.2          # a passenger car's body mode (not the 0.089 Hz of 350 read as lb*s^2/in)


def test_si_values_are_converted_to_linveh_units_and_kept_as_written():
    d = load_description(SI)
    m = d.parameter("m_body")
    assert m.unit == "lb*s^2/in" and math.isclose(m.value, 400 * 0.0254 / (0.45359237 * 9.80665), rel_tol=1e-15)
    assert m.written == (400.0, "kg", 0, math.inf) and m.min == 0.0
    assert d.parameter("k_susp").unit == "lb/in" and d.parameter("c_susp").unit == "lb*s/in"
    seat = next(o for o in d.outputs if o.name == "seat").point
    assert math.isclose(seat.x_in.evaluate({}), 0.3 / 0.0254, rel_tol=1e-15)
    # to_dict gives back what the file says; the written form survives a save and reload
    e = d.to_dict()
    assert e["parameters"][0]["value"] == 400.0 and e["parameters"][0]["unit"] == "kg"
    assert e["outputs"][1]["point"] == {"body": "body", "x_m": 0.3, "y_m": 0}
    assert e["tires"][0]["x_behind_front_m"] == 0 and "x_behind_front_in" not in e["tires"][0]


def test_si_description_round_trips_through_toml_and_json(tmp_path):
    d = load_description(SI)
    for ext in ("toml", "json"):
        e = load_description(d.save(tmp_path / f"car.{ext}"))
        assert e == d and e.content_key() == d.content_key()


def _half_car(si):
    """A half car with seat point; ``si``: every parameter and position in SI, else linveh's units."""
    m_in = 0.0254
    f_m = m_in / (0.45359237 * 9.80665)           # kg -> lb*s^2/in, N/m -> lb/in, N*s/m -> lb*s/in
    vals = dict(m=(1200.0, "kg"), I=(1800.0, "kg*m^2"), mf=(40.0, "kg"), mr=(45.0, "kg"), a=(1.2, "m"),
                b=(1500.0, "mm"), kf=(45000.0, "N/m"), kr=(50000.0, "N/m"), cf=(3000.0, "N*s/m"),
                cr=(3300.0, "N*s/m"), kt=(220000.0, "N/m"), ct=(80.0, "N*s/m"))
    to_us = {"kg": (f_m, "lb*s^2/in"), "kg*m^2": (f_m / m_in ** 2, "lb*s^2*in"), "m": (1 / m_in, "in"),
             "mm": (1e-3 / m_in, "in"), "N/m": (f_m, "lb/in"), "N*s/m": (f_m, "lb*s/in")}
    b = VehicleBuilder("half_si" if si else "half_us")
    for n, (v, u) in vals.items():
        b.parameter(n, v if si else v * to_us[u][0], u if si else to_us[u][1], min=0)
    seat = {"body": "body", "x_m": 0.4} if si else ("body", 0.4 / m_in, 0)
    (b.coordinate("z_b", "in").coordinate("theta_b", "rad").coordinate("z_f", "in").coordinate("z_r", "in")
     .body("body", mass="m", z="z_b", pitch="theta_b", I_pitch="I")
     .body("front", mass="mf", z="z_f").body("rear", mass="mr", z="z_r")
     .suspension("front", k="kf", c="cf", wheel_side="front", body_side=("body", "a", 0))
     .suspension("rear", k="kr", c="cr", wheel_side="rear", body_side=("body", "-b", 0))
     .track("center", **({"y_m": 0} if si else {}))
     .tire("front", body="front", track="center", k="kt", c="ct")
     .tire("rear", body="rear", track="center", k="kt", c="ct", x_behind_front_in="a + b")
     .output("bounce", "g", coordinate="z_b").output("pitch", "rad/s^2", coordinate="theta_b")
     .output("seat", "g", point=seat))
    return b.build()


def test_half_car_geometry_in_si_gives_the_us_model(cache):
    su, ss = get_vehicle(_half_car(False)).structure(), get_vehicle(_half_car(True)).structure()
    for f in ("M", "K", "C", "S", "T", "tire_x_in", "static_tire_load_lb"):
        np.testing.assert_allclose(getattr(ss, f), getattr(su, f), rtol=1e-12, atol=0, err_msg=f)
    np.testing.assert_allclose(ss.tire_x_in, [0.0, (1.2 + 1.5) / 0.0254], rtol=1e-12)
    np.testing.assert_allclose(ss.outputs["seat"][0], su.outputs["seat"][0], rtol=1e-12)
    hz_u = [r.undamped_hz for r in lm.modal_table(get_vehicle(_half_car(False))).rows]
    hz_s = [r.undamped_hz for r in lm.modal_table(get_vehicle(_half_car(True))).rows]
    np.testing.assert_allclose(hz_s, hz_u, rtol=1e-9)


# --------------------------------------------------------------------------- wrong units: one named error each
def _replace_in_entry(text, name, old, new):
    """Replace ``old`` by ``new`` in the [[parameters]] entry named ``name`` of a TOML text."""
    head = f'name = "{name}"\n'
    i = text.index(head)
    j = text.index(old, i)
    assert "[[" not in text[i:j], (name, old)
    return text[:j] + new + text[j + len(old):]


_BASE = SI.read_text()
_GEOM = _BASE.replace('[[coordinates]]', '''[[parameters]]
name = "seat_x"
value = 0.3
unit = "m"
source = "choice"

[[parameters]]
name = "gain"
value = 1.0
unit = ""
source = "choice"

[[coordinates]]''', 1).replace('point = { body = "body", x_m = 0.3, y_m = 0 }',
                        'point = { body = "body", x_m = "seat_x", y_m = 0 }\nscale = "gain"')

# (what, base text, edit(text) -> text, place, words, the reported line's text)
UNIT_MISTAKES = [
    ("a stiffness in kg", _BASE, lambda t: _replace_in_entry(t, "k_susp", 'unit = "N/m"', 'unit = "kg"'),
     "parameters[2] ('k_susp').unit",
     "'kg' is a mass, but k_susp is suspensions[0] ('susp').k: a suspension's spring rate, a stiffness "
     "(force/length)", 'unit = "kg"'),
    ("a length in N", _GEOM, lambda t: _replace_in_entry(t, "seat_x", 'unit = "m"', 'unit = "N"'),
     "parameters[6] ('seat_x').unit",
     "'N' is a force, but seat_x is outputs[1] ('seat').point.x_m: a position, a length (m, mm, ft or in)",
     'unit = "N"'),
    ("a furlong stiffness", _BASE, lambda t: _replace_in_entry(t, "k_tire", 'unit = "N/m"', 'unit = "furlong"'),
     "parameters[4] ('k_tire').unit", "'furlong' is a length, but k_tire is tires[0] ('tire').k: a tire's spring "
                                      "rate, a stiffness", 'unit = "furlong"'),
    ("an unknown unit", _BASE, lambda t: _replace_in_entry(t, "k_tire", 'unit = "N/m"', 'unit = "Nn/m"'),
     "parameters[4] ('k_tire').unit", "unknown unit 'Nn' in 'Nn/m'", 'unit = "Nn/m"'),
    ("a missing unit", _BASE, lambda t: _replace_in_entry(t, "m_body", 'unit = "kg"\n', ''),
     "parameters[0] ('m_body').unit", "no unit (a plain number), but m_body is bodies[0] ('body').mass: a body's "
                                      "mass, a mass (kg, slug, lbm or lb*s^2/in)", "[[parameters]]"),
    ("an angle (a plain-number scale) in m", _GEOM, lambda t: _replace_in_entry(t, "gain", 'unit = ""', 'unit = "m"'),
     "parameters[7] ('gain').unit", "'m' is a length, but gain is outputs[1] ('seat').scale: the output's unit (g) "
                                    "over the acceleration's (in/s^2), an angle or a plain number", 'unit = "m"'),
    ("a damping in N/m", _BASE, lambda t: _replace_in_entry(t, "c_susp", 'unit = "N*s/m"', 'unit = "N/m"'),
     "parameters[3] ('c_susp').unit", "'N/m' is a stiffness (force/length), but c_susp is suspensions[0] "
                                      "('susp').c: a suspension's damping, a damping (force*time/length)",
     'unit = "N/m"'),
    ("a mass in N/m", _BASE, lambda t: _replace_in_entry(t, "m_wheel", 'unit = "kg"', 'unit = "N/m"'),
     "parameters[1] ('m_wheel').unit", "'N/m' is a stiffness (force/length), but m_wheel is bodies[1] "
                                       "('wheel').mass: a body's mass, a mass", 'unit = "N/m"'),
    ("an inertia in kg", _BASE, lambda t: t.replace('z = "z_b"\n', 'z = "z_b"\nI_pitch = "m_body"\n', 1),
     "parameters[0] ('m_body').unit", "'kg' is a mass, but m_body is bodies[0] ('body').I_pitch: a body's pitch "
                                      "inertia, an inertia (mass*length^2) (kg*m^2", 'unit = "kg"'),
    ("a bad unit expression", _BASE, lambda t: _replace_in_entry(t, "c_tire", 'unit = "N*s/m"', 'unit = "N-s/m"'),
     "parameters[5] ('c_tire').unit", "'N-s/m' is not a unit expression", 'unit = "N-s/m"'),
    ("a geometry length in seconds", _GEOM, lambda t: _replace_in_entry(t, "seat_x", 'unit = "m"', 'unit = "s"'),
     "parameters[6] ('seat_x').unit", "'s' is a time, but seat_x is outputs[1] ('seat').point.x_m: a position, "
                                      "a length", 'unit = "s"'),
    ("a mass in lb (pound-force)", _BASE, lambda t: _replace_in_entry(t, "m_body", 'value = 400.0\nunit = "kg"',
                                                                      'value = 880.0\nunit = "lb"'),
     "parameters[0] ('m_body').unit", "'lb' is a force, but m_body is bodies[0] ('body').mass: a body's mass, a "
                                      "mass (kg, slug, lbm or lb*s^2/in); lb is pound-force in linveh",
     'unit = "lb"'),
    ("a number in the unit", _BASE, lambda t: _replace_in_entry(t, "m_body", 'unit = "kg"', 'unit = "1000*g"'),
     "parameters[0] ('m_body').unit", "'1000*g' has a number in it", 'unit = "1000*g"'),
    ("a temperature", _BASE, lambda t: _replace_in_entry(t, "m_body", 'unit = "kg"', 'unit = "degC"'),
     "parameters[0] ('m_body').unit", "'degC' is not a mechanical unit (it has temperature)", 'unit = "degC"'),
    ("a sum of two kinds", _BASE, lambda t: t.replace('mass = "m_body"', 'mass = "m_body + k_susp"', 1),
     "bodies[0] ('body').mass", "'m_body + k_susp' adds a mass and a stiffness (force/length) (k_susp: N/m, "
                                "m_body: kg)", 'mass = "m_body + k_susp"'),
    ("a number added to a length", _GEOM, lambda t: t.replace('x_m = "seat_x"', 'x_m = "seat_x + 0.1"', 1),
     "outputs[1] ('seat').point.x_m", "'seat_x + 0.1' adds a plain number to a length", "point = { body"),
    ("a position given twice", _BASE, lambda t: t.replace('x_behind_front_m = 0', 'x_behind_front_m = 0\n'
                                                                                  'x_behind_front_in = 0', 1),
     "tires[0] ('tire').x_behind_front_m", "x_behind_front is given twice (x_behind_front_in and "
                                           "x_behind_front_m): give one", "x_behind_front_m = 0"),
]


@pytest.mark.parametrize("what,base,edit,place,words,line_text", UNIT_MISTAKES, ids=[m[0] for m in UNIT_MISTAKES])
def test_wrong_units_get_one_named_error(tmp_path, what, base, edit, place, words, line_text):
    text = edit(base)
    assert text != base
    path = tmp_path / "my_car.toml"
    path.write_text(text)
    with pytest.raises(VehicleDescriptionError) as ei:
        load_description(path)
    msg = str(ei.value)
    assert msg.startswith(f"{path}: {place}: "), msg
    assert words in msg, msg
    assert "\n" not in msg
    line = int(msg.rsplit("(line ", 1)[1].rstrip(")"))
    assert text.splitlines()[line - 1].startswith(line_text), (line, text.splitlines()[line - 1], msg)


def test_the_bases_of_the_mistakes_are_valid():
    g = VehicleDescription.from_dict(tomllib.loads(_GEOM), source="geom.toml")
    assert g.parameter("seat_x").unit == "in" and math.isclose(g.parameter("seat_x").value, 0.3 / 0.0254)
    assert load_description(SI).parameter("m_body").written[1] == "kg"


def _two_masses(m, k):
    """A builder of two bodies of mass ``m`` on springs ``k`` (each ``(value, unit)``)."""
    return (VehicleBuilder("c").parameter("m", *m).parameter("k", *k)
            .coordinate("z", "in").coordinate("zw", "in").body("b", mass="m", z="z").body("w", mass="m", z="zw")
            .suspension("s", k="k", wheel_side="w", body_side="b").track("t")
            .tire("t", body="w", track="t", k="k").output("o", "g", coordinate="z"))


def test_builder_errors_name_the_builder():
    b = _two_masses((1.0, "kg"), (10.0, "kg/s"))
    with pytest.raises(VehicleDescriptionError, match=r"^VehicleBuilder\('c'\): parameters\[1\] \('k'\)\.unit: "
                                                      r"'kg/s' is a damping \(force\*time/length\), but k is "
                                                      r"suspensions\[0\] \('s'\)\.k"):
        b.build()


def test_pound_mass_and_other_spellings():
    """lbm is pound-mass (converted with the standard g of its definition); slug, kN/m, mm, deg read by pint."""
    def one(value, unit, slot="mass"):
        m, k = ((value, unit), (10.0, "lb/in")) if slot == "mass" else ((1.0, "lb*s^2/in"), (value, unit))
        return _two_masses(m, k).build().parameter("m" if slot == "mass" else "k").value
    assert math.isclose(one(3500.0, "lbm"), 3500.0 * 0.45359237 * 0.0254 / (0.45359237 * 9.80665), rel_tol=1e-14)
    assert math.isclose(one(3500.0, "lbm"), 3500.0 / 386.08858267716535, rel_tol=1e-14)
    assert math.isclose(one(2.0, "slug"), 2.0 / 12.0, rel_tol=1e-14)          # 1 slug = 1 lb*s^2/ft
    assert math.isclose(one(21.0, "kN/m", "k"), 21000.0 * 0.0254 / 4.4482216152605, rel_tol=1e-14)
    assert math.isclose(one(120.0, "lbf/in", "k"), 120.0, rel_tol=0)
    assert math.isclose(one(21.0, "N/mm", "k"), 21000.0 * 0.0254 / 4.4482216152605, rel_tol=1e-14)
    d = _two_masses((1.0, "lb*s^2/in"), (10.0, "lb/in")).parameter("tilt", 3.0, "deg").parameter("r", 50.0,
                                                                                                   "percent").build()
    assert d.parameter("tilt").unit == "rad" and math.isclose(d.parameter("tilt").value, math.radians(3.0))
    assert d.parameter("r").unit == "" and d.parameter("r").value == 0.5


def test_units_of_linveh_read_without_pint_agree_with_pint():
    for text, (factor, dims) in units._INTERNAL.items():
        f, d = units.to_internal(text, use_pint=True)
        assert d == dims and math.isclose(f, factor, rel_tol=1e-15), text
    assert units.to_internal("deg", use_pint=True)[0] == pytest.approx(math.pi / 180, rel=1e-15)
    assert units.conversion_factor("m/s^2", "g") == pytest.approx(1 / (0.0254 * 386.09), rel=1e-15)
    assert units.conversion_factor("m/s²", "g") == units.conversion_factor("m/s^2", "g")
    assert units.conversion_factor("N·s/m", "lb*s/in") == pytest.approx(0.0254 / 4.4482216152605, rel=1e-15)
    with pytest.raises(units.UnitError, match=r"'rad/s\^2' is an angular acceleration; expected a linear"):
        units.conversion_factor("rad/s^2", "g")


def test_import_and_shipped_vehicles_do_not_import_pint(tmp_path):
    code = ("import sys, linveh; assert 'pint' not in sys.modules, 'import'; "
            "r = linveh.predict_rms(1e-5, 10.0, vehicle='truck'); r = linveh.predict_rms(1e-5, 10.0); "
            "import linveh.models as lm; [lm.structure(v) for v in ('truck', 'trailer', 'three_axle_truck')]; "
            f"lm.structure({str(US)!r}); "
            "assert 'pint' not in sys.modules, 'shipped or US description'; "
            f"lm.structure({str(SI)!r}); assert 'pint' in sys.modules; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                         env={"LINVEH_CACHE_DIR": str(tmp_path / "cache"), "PATH": "/usr/bin:/bin",
                              "PYTHONPATH": str(ROOT), "HOME": str(tmp_path)})
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_pint_is_imported_without_dask_and_dask_still_imports(tmp_path):
    """linveh.units imports pint with dask hidden (pint would import it: +0.5-1 s); dask imports fine after."""
    code = ("import sys; from linveh.units import to_internal; to_internal('kg'); "
            "assert 'pint' in sys.modules and 'dask' not in sys.modules, 'dask imported by pint'; "
            "import dask, dask.array; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                         env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(ROOT), "HOME": str(tmp_path)})
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_si_vehicle_model_round_trips_through_model_json(tmp_path, cache):
    """A model of the SI car saved as JSON keeps the description as written (kg, x_m) and predicts the same."""
    import json as _json
    from linveh.workbench import VehicleModel
    m = VehicleModel(str(SI))
    p = m.to_json(tmp_path / "m.json")
    stored = _json.loads(Path(p).read_text())["vehicle"]
    assert stored["parameters"][0]["unit"] == "kg" and stored["outputs"][1]["point"]["x_m"] == 0.3
    back = VehicleModel.from_json(p)
    from linveh.io import Surface
    hard = Surface("hard", C_ft=1.4e-5)
    a, b = m.predict_rms(hard, 20.0), back.predict_rms(hard, 20.0)
    assert list(a) == list(b) == ["bounce", "seat", "wheel"]
    for ch in a:
        assert math.isclose(a[ch], b[ch], rel_tol=1e-12), ch


def test_soil_tire_data_in_si_is_the_shipped_trailers():
    """The trailer's [soil] block written in mm, m^2 and N/m gives the shipped soil tire data (to 1e-12)."""
    import json as _json
    from linveh.vehicles import shipped_description
    d = shipped_description("trailer").to_dict()
    d["name"] = "trailer_si"
    d["soil"] = {"diameter_mm": 28.2 * 25.4, "deflection_mm": 0.66 * 25.4, "width_in": 8.3,
                 "contact_area_m2": 0.21 * 0.3048 ** 2, "recovery_N_m": 35000.0 * 4.4482216152605 / 0.0254}
    e = VehicleDescription.from_dict(_json.loads(_json.dumps(d)), source="t.json")
    want = shipped_description("trailer").soil.as_dict()
    for k, v in e.soil.as_dict().items():
        assert math.isclose(v, want[k], rel_tol=1e-12), k
    assert e.to_dict()["soil"] == d["soil"]
    bad = dict(d, soil={**{k: v for k, v in d["soil"].items() if k != "recovery_N_m"}, "recovery_N": 1.0})
    with pytest.raises(VehicleDescriptionError, match=r"^t\.json: soil\.recovery_N: 'N' is a force; expected a "
                                                      r"stiffness \(force/length\)"):
        VehicleDescription.from_dict(bad, source="t.json")
    bad["soil"] = dict(d["soil"], diameter_in=28.2)
    with pytest.raises(VehicleDescriptionError, match=r"soil\.diameter_in: diameter is given twice"):
        VehicleDescription.from_dict(bad, source="t.json")


def test_hostile_unit_texts_give_a_unit_error_or_a_reading():
    """Random texts of unit characters: to_internal returns (factor > 0, int dims) or raises UnitError only."""
    rng = np.random.default_rng(18)
    alphabet = list("kgmsNlbinftdegrad*/^()-.0123456789 _") + ["kg", "m", "s", "N", "lb", "in", "^2", "**"]
    n_ok = 0
    for _ in range(600):
        text = "".join(rng.choice(alphabet, size=rng.integers(0, 30)))
        try:
            f, d = units.to_internal(text, use_pint=True)
        except units.UnitError as e:
            assert str(e) and "\n" not in str(e), text
            continue
        n_ok += 1
        assert 0 < f < math.inf and len(d) == 3 and all(isinstance(x, int) for x in d), (text, f, d)
    assert n_ok > 10


def test_params_overrides_take_a_unit(cache):
    """predict_rms(params=...) overrides in the parameter's unit, or with a unit of their own, converted."""
    base = linveh.predict_rms(1e-5, 30.0, vehicle=str(US), params={"m_body": 2.5})
    kg = 2.5 / (0.0254 / 4.4482216152605)                      # 2.5 lb*s^2/in in kg
    for v in ((kg, "kg"), (kg / 1000, "t")):
        got = linveh.predict_rms(1e-5, 30.0, vehicle=str(SI), params={"m_body": v})
        for ch in base:
            assert math.isclose(got[ch], base[ch], rel_tol=1e-9), (v, ch)
    with pytest.raises(linveh._validate.ArgumentError,
                       match=r"params: m_body: 'N/m' is a stiffness \(force/length\); expected a mass .*"
                             r"\(m_body is in lb\*s\^2/in\)"):
        linveh.predict_rms(1e-5, 30.0, vehicle=str(SI), params={"m_body": (400, "N/m")})
    with pytest.raises(linveh._validate.ArgumentTypeError, match=r"params: k_susp: expected \(number, unit\)"):
        linveh.predict_rms(1e-5, 30.0, vehicle="trailer", params={"k_susp": ("lots", "lb/in")})
