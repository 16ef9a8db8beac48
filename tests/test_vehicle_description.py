"""Vehicle descriptions (linveh.vehicles): shipped truck and trailer, user descriptions, named errors, cache."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import linveh._generated as gen
from linveh import models as lm
from linveh._validate import ArgumentError
from linveh.data import seed_values as sv
from linveh.units import G_IN_S2
from linveh.vehicles import (VehicleBuilder, VehicleDescription, VehicleDescriptionError, get_vehicle,
                             load_description, shipped_description, shipped_vehicles)
from linveh.vehicles import derive as vd
from linveh.vehicles.description import parse_expression

sp = pytest.importorskip("sympy")

STRUCT_FIELDS = ("M", "S", "T", "k_susp", "c_susp", "k_tire", "c_tire", "tire_x_in", "tire_y_in",
                 "static_tire_load_lb", "static_susp_load_lb", "Fg", "static_q")


def _same_structure(a, b):
    assert (a.vehicle, a.dofs, a.dof_units, a.susp, a.tires) == (b.vehicle, b.dofs, b.dof_units, b.susp, b.tires)
    for f in STRUCT_FIELDS:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    assert list(a.outputs) == list(b.outputs)
    for k in a.outputs:
        ra, ua, sa = a.outputs[k]
        rb, ub, sb = b.outputs[k]
        assert np.array_equal(ra, rb) and ua == ub and sa == sb, k
    assert np.array_equal(a.K, b.K) and np.array_equal(a.C, b.C)


# --------------------------------------------------------------------------- shipped descriptions
#: The seed's parameter sets as linveh has shipped them since issue 1 (name, value, unit, source, min);
#: max is +inf for all. Pinned here: the move into linveh/vehicles/data/*.toml must not change them.
TRUCK_PARAMS = [
    ("m_body", 13.30, "lb*s^2/in", "Table D-1", 0.0), ("I_pitch", 38000.0, "lb*s^2*in", "Table D-1", 0.0),
    ("I_roll", 5800.0, "lb*s^2*in", "Table D-1", 0.0), ("m_axle_front", 1.825, "lb*s^2/in", "Table D-1", 0.0),
    ("m_axle_rear", 1.56, "lb*s^2/in", "Table D-1", 0.0), ("I_axle_front", 1250.0, "lb*s^2*in", "Table D-1", 0.0),
    ("I_axle_rear", 1070.0, "lb*s^2*in", "Table D-1", 0.0), ("k_susp_front", 370.0, "lb/in", "Table D-1", 0.0),
    ("k_susp_rear", 330.0, "lb/in", "Table D-1", 0.0), ("c_susp_front", 7.0, "lb*s/in", "Table D-1", 0.0),
    ("c_susp_rear", 7.0, "lb*s/in", "Table D-1", 0.0), ("k_tire", 1700.0, "lb/in", "Table D-1", 0.0),
    ("c_tire", 0.35, "lb*s/in", "Table D-1", 0.0), ("s_front", 23.10, "in", "Table D-1", 0.0),
    ("s_rear", 27.40, "in", "Table D-1", 0.0), ("a", 63.30, "in", "Table D-1", 0.0),
    ("b", 48.70, "in", "Table D-1", 0.0),
    ("tire_half_track", 31.0, "in",
     "choice: not in Table D-1; M37 tread ~62 in; reproduces Table D-5 roll (REFERENCE.md)", 0.0),
    ("g", G_IN_S2, "in/s^2", "linveh.units.G_IN_S2", 1e-6),
]
TRAILER_PARAMS = [
    ("m_body", 1.63, "lb*s^2/in", "Table D-3 (taken as the effective mass at the c.g.)", 0.0),
    ("m_wheel", 0.363, "lb*s^2/in", "Table D-3", 0.0),
    ("I_body", 0.0, "lb*s^2*in",
     "choice: Table D-3 gives none; Table E-2 EFFM = 1/(MB + IB/180^2); 0 makes m_body the effective mass", 0.0),
    ("k_susp", 320.0, "lb/in", "Table D-3", 0.0), ("c_susp", 16.0, "lb*s/in", "Table D-3", 0.0),
    ("k_tire", 915.0, "lb/in", "Table D-3", 0.0), ("c_tire", 0.9, "lb*s/in", "Table D-3", 0.0),
    ("hitch_arm", 180.0, "in", "Appendix D / Table E-2 (180 in boom, c.g. to hitch)", 1e-6),
    ("g", G_IN_S2, "in/s^2", "linveh.units.G_IN_S2", 1e-6),
]


@pytest.mark.parametrize("vehicle,expected", [("truck", TRUCK_PARAMS), ("trailer", TRAILER_PARAMS)])
def test_shipped_default_params_unchanged(vehicle, expected):
    ps = lm.default_params(vehicle)
    assert ps.name == vehicle
    got = [(p.name, p.value, p.unit, p.source, p.min) for p in (ps[n] for n in ps)]
    assert got == expected
    assert all(ps[n].max == math.inf and not ps[n].vary and ps[n].description for n in ps)


def test_shipped_values_are_the_seed_tables():
    t, r = lm.default_params("truck").values(), lm.default_params("trailer").values()
    for k, v in sv.TABLE_D1.items():
        assert t["c_susp_front" if k == "c_susp" else k] == v
    for k, v in sv.TABLE_D3.items():
        assert r[k] == v
    assert get_vehicle("truck").seed_modes == sv.TABLE_D2
    assert get_vehicle("trailer").seed_modes == sv.TABLE_D4
    for name in ("truck", "trailer"):
        soil = get_vehicle(name).soil_tire
        assert soil["contact_area_ft2"] == sv.TABLE_B3[f"area_{name}_ft2"]
        assert soil["recovery_lb_in"] == sv.TABLE_2[name]["recovery_lb_in"]


@pytest.mark.parametrize("vehicle", ["truck", "trailer"])
def test_deriving_shipped_description_reproduces_generated_module_textually(vehicle):
    """The committed linveh/_generated.py function is exactly what the shipped .toml derives to."""
    from symbolic.description import derive
    from symbolic.generate import function_source
    src = function_source(derive(shipped_description(vehicle)))
    committed = Path(gen.__file__).read_text()
    assert src in committed
    assert f"def {vehicle}(p):" in src


@pytest.mark.parametrize("vehicle", ["truck", "trailer"])
def test_shipped_description_derived_at_run_time_gives_identical_structure(vehicle, tmp_path, monkeypatch):
    """The run-time path (derive + compile) and the committed module give bit-identical structures."""
    monkeypatch.setenv("LINVEH_CACHE_DIR", str(tmp_path))
    vd.clear_memory()
    desc = shipped_description(vehicle)
    fn, how = vd.model_function(desc)
    assert how == "derived"
    for params in (None, {"k_tire": 1234.5, "c_tire": 0.6}):
        ps = lm.resolve_params(vehicle, params)
        s_run = lm.structure_from_matrices(vehicle, fn(ps.values()), ps)
        _same_structure(s_run, lm.structure(vehicle, params))


def test_shipped_vehicle_attributes():
    t = get_vehicle("truck")
    assert t.name == "truck" and t.description is shipped_description("truck")
    assert t.channels == ("bounce", "pitch", "roll")
    assert [t.channel_column(c) for c in t.channels] == ["bounce_g", "pitch_rad_s2", "roll_rad_s2"]
    assert t.tires == ("fl", "fr", "rl", "rr") and t.tracks == ("left", "right") and t.n_tracks == 2
    assert t.tire_track == {"fl": "left", "fr": "right", "rl": "left", "rr": "right"}
    assert t.profile_columns == ("left_ft", "right_ft")
    assert t.shake_inputs == ("rf", "lf", "rr", "lr")
    assert t.shake_input_tire == {"rf": "fr", "lf": "fl", "rr": "rr", "lr": "rl"}
    assert t.mode_names["theta_b"] == "body_pitch" and not t.hitch
    assert t.identifiable == ("m_body", "I_pitch", "I_roll", "m_axle_front", "m_axle_rear", "I_axle_front",
                              "I_axle_rear", "k_susp_front", "k_susp_rear", "c_susp_front", "c_susp_rear",
                              "k_tire", "c_tire", "s_front", "s_rear", "a", "tire_half_track")
    r = get_vehicle("trailer")
    assert r.channels == ("bounce", "pitch", "wheel") and r.channel_column("wheel") == "wheel_g"
    assert r.tracks == ("center",) and r.profile_columns == ("z_ft",) and r.shake_inputs == ("tire",)
    assert r.mode_names == {"z_b": "sprung", "z_w": "unsprung"} and r.hitch
    assert r.identifiable == ("m_body", "m_wheel", "k_susp", "c_susp", "k_tire", "c_tire")
    with pytest.raises(ArgumentError, match="channel: 'trailer' has the channels bounce, pitch, wheel"):
        r.channel_column("roll")
    # structure round trip and caching
    assert get_vehicle(lm.structure("truck")) is t and get_vehicle("truck") is t
    assert lm.structure(t).vehicle == "truck"
    assert shipped_vehicles()[:3] == ("truck", "trailer", "truck_trailer")


def test_modal_table_names_and_seed_from_descriptions():
    mt = lm.modal_table("truck")
    assert {r.mode for r in mt.rows} == set(sv.TABLE_D2)
    assert all(r.seed_hz == sv.TABLE_D2[r.mode] for r in mt.rows)
    mt = lm.modal_table("truck_trailer")
    assert mt.row("trailer_sprung").seed_hz == sv.TABLE_D4["sprung"]


def test_check_params_messages_unchanged():
    with pytest.raises(ArgumentError, match=r"params: k_tire must be > 0 lb/in \(a mass, inertia, spring rate"):
        lm.structure("truck", {"k_tire": 0.0})
    ps = lm.default_params("trailer")
    from linveh.params import Parameter, ParameterSet
    bad = ParameterSet([Parameter(n, -1.0 if n == "c_susp" else ps[n].value, ps[n].unit) for n in ps])
    with pytest.raises(ArgumentError, match=r"params: c_susp must be >= 0.0 lb\*s/in, got -1.0"):
        lm.structure("trailer", bad)
    with pytest.raises(ArgumentError, match="params: unknown parameter"):
        lm.structure("trailer", {"k_spring": 1.0})


# --------------------------------------------------------------------------- user descriptions
def _quarter_builder(name="quarter_car"):
    return (VehicleBuilder(name, title="quarter car")
            .parameter("m_body", 1.2, "lb*s^2/in", min=0, positive=True, identify=True, source="test")
            .parameter("m_wheel", 0.15, "lb*s^2/in", min=0, positive=True)
            .parameter("k_susp", 110.0, "lb/in", min=0, identify=True)
            .parameter("c_susp", 4.5, "lb*s/in", min=0)
            .parameter("k_tire", 1100.0, "lb/in", min=0)
            .parameter("c_tire", 0.4, "lb*s/in", min=0)
            .coordinate("z_b", "in", mode="sprung", seed_hz=1.5).coordinate("z_w", "in", mode="unsprung")
            .body("body", mass="m_body", z="z_b").body("wheel", mass="m_wheel", z="z_w")
            .suspension("susp", k="k_susp", c="c_susp", wheel_side="wheel", body_side="body")
            .track("center")
            .tire("tire", body="wheel", track="center", k="k_tire", c="c_tire")
            .output("bounce", "g", coordinate="z_b")
            .output("wheel", "in/s^2", point=("wheel", 0, 0)))


@pytest.fixture
def cache(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv("LINVEH_CACHE_DIR", str(d))
    vd.clear_memory()
    yield d
    vd.clear_memory()


def test_quarter_car_against_hand_matrices(cache):
    desc = _quarter_builder().build()
    v = get_vehicle(desc)
    s = v.structure({"k_susp": 150.0})
    p = dict(v.default_params().values(), k_susp=150.0)
    ks, cs, kt, ct, mb, mw = (p[k] for k in ("k_susp", "c_susp", "k_tire", "c_tire", "m_body", "m_wheel"))
    np.testing.assert_array_equal(s.M, np.diag([mb, mw]))
    np.testing.assert_array_equal(s.S, [[-1.0, 1.0]])
    np.testing.assert_array_equal(s.T, [[0.0, 1.0]])
    np.testing.assert_allclose(s.K, [[ks, -ks], [-ks, ks + kt]], rtol=1e-15)
    np.testing.assert_allclose(s.C, [[cs, -cs], [-cs, cs + ct]], rtol=1e-15)
    np.testing.assert_allclose(s.static_tire_load_lb, [(mb + mw) * G_IN_S2], rtol=1e-12)
    np.testing.assert_allclose(s.static_susp_load_lb, [mb * G_IN_S2], rtol=1e-12)
    row, unit, scale = s.outputs["bounce"]
    assert unit == "g" and np.array_equal(row, [1.0, 0.0]) and math.isclose(scale, 1 / G_IN_S2, rel_tol=1e-15)
    row, unit, scale = s.outputs["wheel"]
    assert unit == "in/s^2" and np.array_equal(row, [0.0, 1.0]) and scale == 1.0
    assert lm.check_model(s)
    # undamped modes against the closed form of the 2x2 problem
    a, b, c = mb * mw, -(mb * (ks + kt) + mw * ks), ks * kt
    w2 = np.sort([(-b - math.sqrt(b * b - 4 * a * c)) / (2 * a), (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)])
    mt = lm.modal_table(v, {"k_susp": 150.0})
    np.testing.assert_allclose([r.undamped_hz for r in mt.rows], np.sqrt(w2) / (2 * np.pi), rtol=1e-12)
    assert mt.row("sprung").seed_hz == 1.5 and mt.row("unsprung").seed_hz is None
    assert v.identifiable == ("m_body", "k_susp") and v.profile_columns == ("z_ft",)
    assert v.channel_column("wheel") == "wheel_in_s2" and v.soil_tire is None and not v.hitch


def _half_car():
    return (VehicleBuilder("half_car")
            .parameter("m", 10.0, "lb*s^2/in", min=0, positive=True).parameter("I", 30000.0, "lb*s^2*in", min=0)
            .parameter("mf", 1.0, "lb*s^2/in", min=0).parameter("mr", 1.2, "lb*s^2/in", min=0)
            .parameter("a", 50.0, "in", min=0).parameter("b", 60.0, "in", min=0)
            .parameter("kf", 300.0, "lb/in", min=0).parameter("kr", 350.0, "lb/in", min=0)
            .parameter("cf", 8.0, "lb*s/in", min=0).parameter("cr", 9.0, "lb*s/in", min=0)
            .parameter("kt", 1500.0, "lb/in", min=0).parameter("ct", 0.5, "lb*s/in", min=0)
            .parameter("x_seat", 20.0, "in")
            .coordinate("z_b", "in").coordinate("theta_b", "rad").coordinate("z_f", "in").coordinate("z_r", "in")
            .body("body", mass="m", z="z_b", pitch="theta_b", I_pitch="I")
            .body("front", mass="mf", z="z_f").body("rear", mass="mr", z="z_r")
            .suspension("front", k="kf", c="cf", wheel_side="front", body_side=("body", "a", 0))
            .suspension("rear", k="kr", c="cr", wheel_side="rear", body_side=("body", "-b", 0))
            .track("center")
            .tire("front", body="front", track="center", k="kt", c="ct")
            .tire("rear", body="rear", track="center", k="kt", c="ct", x_behind_front_in="a + b")
            .output("bounce", "g", coordinate="z_b").output("pitch", "rad/s^2", coordinate="theta_b")
            .output("seat", "g", point=("body", "x_seat", 0)))


def test_half_car_point_output_and_axle_delay(cache):
    v = get_vehicle(_half_car().build())
    s = v.structure()
    p = v.default_params().values()
    a, b = p["a"], p["b"]
    np.testing.assert_array_equal(s.S, [[-1, -a, 1, 0], [-1, b, 0, 1]])     # nose up raises the front point
    np.testing.assert_array_equal(s.T, [[0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_array_equal(s.M, np.diag([p["m"], p["I"], p["mf"], p["mr"]]))
    np.testing.assert_array_equal(s.tire_x_in, [0.0, a + b])
    row, unit, scale = s.outputs["seat"]
    np.testing.assert_array_equal(row, [1.0, p["x_seat"], 0, 0])
    assert unit == "g" and math.isclose(scale, 1 / G_IN_S2, rel_tol=1e-15)
    assert lm.check_model(s)


def test_builder_save_and_load_round_trip(tmp_path, cache):
    b = _quarter_builder()
    desc = b.build()
    s0 = get_vehicle(desc).structure()
    for ext in ("toml", "json"):
        path = b.save(tmp_path / f"car.{ext}")
        loaded = load_description(path)
        assert loaded == desc and loaded.content_key() == desc.content_key()
        v = get_vehicle(path)
        assert v.key == desc.content_key()
        _same_structure(v.structure(), s0)
        _same_structure(lm.structure(str(path)), s0)
    with pytest.raises(ArgumentError, match="exists"):
        b.save(tmp_path / "car.toml")
    with pytest.raises(ArgumentError, match=r"saved as \.toml or \.json"):
        b.save(tmp_path / "car.yaml")


def test_shipped_descriptions_round_trip_through_writer(tmp_path):
    for name in ("truck", "trailer"):
        d = shipped_description(name)
        for ext in ("toml", "json"):
            e = load_description(d.save(tmp_path / f"{name}.{ext}"))
            assert e == d and e.content_key() == d.content_key()
        # an identical copy elsewhere is the shipped vehicle; a changed copy must be renamed
        assert get_vehicle(tmp_path / f"{name}.toml") is get_vehicle(name)
        changed = json.loads((tmp_path / f"{name}.json").read_text())
        changed["parameters"][0]["value"] *= 1.1
        (tmp_path / f"{name}2.json").write_text(json.dumps(changed))
        with pytest.raises(ArgumentError, match=f"{name}2.json: name: '{name}' is the name of a shipped vehicle"):
            get_vehicle(tmp_path / f"{name}2.json")


def test_get_vehicle_paths_and_errors(tmp_path, cache):
    _quarter_builder().save(tmp_path / "car.toml")
    v = get_vehicle("car.toml", base_dir=tmp_path)
    assert v.name == "quarter_car" and get_vehicle(str(tmp_path / "car.toml")) is v
    outside = tmp_path.parent / "elsewhere.toml"
    with pytest.raises(ArgumentError, match="outside the folder"):
        get_vehicle("../elsewhere.toml", base_dir=tmp_path)
    with pytest.raises(ArgumentError, match="outside the folder"):
        get_vehicle(outside, base_dir=tmp_path)
    with pytest.raises(ArgumentError, match=r"expected a shipped vehicle \(truck, trailer, truck_trailer.*"
                                            r"\.toml or \.json vehicle description path.*got 'car'"):
        get_vehicle("car")
    with pytest.raises(VehicleDescriptionError, match="nope.toml: no such vehicle description file"):
        get_vehicle(tmp_path / "nope.toml")
    with pytest.raises(ArgumentError, match="got 5"):
        lm.structure(5)


# --------------------------------------------------------------------------- named errors
@pytest.fixture(scope="module")
def base_toml(tmp_path_factory):
    p = tmp_path_factory.mktemp("desc") / "car.toml"
    _quarter_builder().save(p)
    return p.read_text()


def _replace(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


# (mutation of the TOML text, expected place, expected words)
MISTAKES = [
    ("element attached to an unknown body",
     ('wheel_side = { body = "wheel"', 'wheel_side = { body = "wheeel"'),
     "suspensions[0] ('susp').wheel_side.body", "attached to unknown body 'wheeel'; bodies: body, wheel"),
    ("missing parameter", ('k = "k_susp"', 'k = "k_spring"'),
     "suspensions[0] ('susp').k", "names undefined parameter(s) 'k_spring'"),
    ("negative mass (below its min)", ('value = 0.15', 'value = -0.15'),
     "parameters[1] ('m_wheel').value", "-0.15 lb*s^2/in is below its min 0.0"),
    ("negative mass (no min)", ('value = 0.15\nunit = "lb*s^2/in"\nmin = 0.0\npositive = true',
                                'value = -0.15\nunit = "lb*s^2/in"'),
     "bodies[1] ('wheel').mass", "mass 'm_wheel' = -0.15 lb*s^2/in; a mass must be > 0"),
    ("negative stiffness", ('value = 110.0\nunit = "lb/in"\nmin = 0.0', 'value = -110.0\nunit = "lb/in"'),
     "suspensions[0] ('susp').k", "spring rate 'k_susp' = -110.0 lb/in; a spring rate must be >= 0"),
    ("tire without a track", ('track = "center"\n', ''), "tires[0] ('tire')", "no track"),
    ("tire on an unknown track", ('track = "center"', 'track = "middle"'),
     "tires[0] ('tire').track", "unknown track 'middle'; tracks: center"),
    ("unknown keys", ('mass = "m_wheel"', 'mass = "m_wheel"\ncolour = "red"\nsize = 3'),
     "bodies[1] ('wheel')", "unknown key(s) 'colour', 'size'; allowed: name, mass"),
    ("duplicate names", ('name = "wheel"\nmass', 'name = "body"\nmass'),
     "bodies[1] ('body').name", "duplicate name 'body' (also bodies[0])"),
    ("wrong type", ('value = 110.0', 'value = "110"'), "parameters[2] ('k_susp').value", "expected a number"),
    ("bad expression (call)", ('k = "k_susp"', 'k = "__import__(k_susp)"'), "suspensions[0] ('susp').k",
     "unexpected '('"),
    ("bad expression (power)", ('k = "k_susp"', 'k = "k_susp**2"'), "suspensions[0] ('susp').k",
     "'**' at position 7 is not allowed"),
    ("bad expression (character)", ('k = "k_susp"', 'k = "k_susp; 1"'), "suspensions[0] ('susp').k",
     "character ';' at position 7 is not allowed"),
    ("coordinate unit", ('unit = "in"\nmode = "sprung"', 'unit = "mm"\nmode = "sprung"'),
     "coordinates[0] ('z_b').unit", 'expected "in" or "rad"'),
    ("output unit", ('unit = "g"', 'unit = "m/s^2"'), "outputs[0] ('bounce').unit",
     "expected one of 'g', 'rad/s^2', 'in/s^2'"),
    ("body with no coordinate", ('mass = "m_wheel"\nz = "z_w"', 'mass = "m_wheel"'), "bodies[1] ('wheel')",
     "body with no coordinate"),
    ("not linear", ('z = "z_b"', 'z = "z_b * z_b"'), "bodies[0] ('body').z", "not linear in the coordinates"),
    ("reserved gravity", ('name = "c_tire"', 'name = "g"'), "parameters[5] ('g').name", "is reserved"),
    ("coordinate moves no body", ('[[bodies]]', '[[coordinates]]\nname = "z_x"\nunit = "in"\n\n[[bodies]]'),
     "coordinates[2] ('z_x')", "moves no body"),
]


@pytest.mark.parametrize("what,change,place,words", MISTAKES, ids=[m[0] for m in MISTAKES])
def test_mistakes_get_named_errors_with_file_and_place(tmp_path, base_toml, what, change, place, words):
    path = tmp_path / "my_car.toml"
    path.write_text(_replace(base_toml, *change))
    with pytest.raises(VehicleDescriptionError) as ei:
        load_description(path)
    msg = str(ei.value)
    assert msg.startswith(f"{path}: {place}: "), msg
    assert words in msg, msg
    assert "(line " in msg or what == "reserved gravity", msg   # TOML entries carry their line
    assert isinstance(ei.value, ArgumentError) and "\n" not in msg


def test_line_number_points_at_the_key(tmp_path, base_toml):
    text = _replace(base_toml, 'track = "center"', 'track = "middle"')
    path = tmp_path / "my_car.toml"
    path.write_text(text)
    with pytest.raises(VehicleDescriptionError) as ei:
        load_description(path)
    line = int(str(ei.value).rsplit("(line ", 1)[1].rstrip(")"))
    assert text.splitlines()[line - 1] == 'track = "middle"'


def test_json_and_builder_errors_name_their_source(tmp_path):
    d = _quarter_builder().build().to_dict()
    d["tires"][0]["track"] = "nowhere"
    p = tmp_path / "car.json"
    p.write_text(json.dumps(d))
    with pytest.raises(VehicleDescriptionError, match=r"^.*car\.json: tires\[0\] \('tire'\)\.track: unknown track"):
        load_description(p)
    p.write_text("{not json")
    with pytest.raises(VehicleDescriptionError, match=r"car\.json: not valid JSON"):
        load_description(p)
    with pytest.raises(VehicleDescriptionError, match=r"^VehicleBuilder\('quarter_car'\): tires\[1\] \('tire2'\)\.body: "
                                                      r"attached to unknown body 'axle'"):
        _quarter_builder().tire("tire2", body="axle", track="center", k="k_tire").build()
    with pytest.raises(VehicleDescriptionError, match=r"outputs\[2\] \('pitch'\): give exactly one of"):
        _quarter_builder().output("pitch", "rad/s^2").build()
    with pytest.raises(VehicleDescriptionError, match=r"tracks: at least one entry is required"):
        VehicleDescription.from_dict({k: v for k, v in d.items() if k != "tracks"}, source="x")
    p = tmp_path / "huge.toml"
    p.write_text("name = " + "1" * 5000 + "\n")
    with pytest.raises(VehicleDescriptionError, match="huge.toml: not valid TOML"):
        load_description(p)
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * 1_100_000)
    with pytest.raises(VehicleDescriptionError, match="big.toml: .* bytes; a vehicle description is at most"):
        load_description(big)


def test_runtime_parameter_checks_of_a_user_description(cache):
    v = get_vehicle(_quarter_builder().build())
    with pytest.raises(ArgumentError, match=r"params: m_body must be > 0"):
        v.structure({"m_body": 0.0})
    from linveh.params import Parameter, ParameterSet
    ps = ParameterSet([Parameter(n, -1.0 if n == "k_tire" else p.value, p.unit) for n, p in
                       v.default_params().items()])
    with pytest.raises(ArgumentError, match=r"params: k_tire must be >= 0.0 lb/in"):
        v.structure(ps)


def test_expression_parser_whitelist():
    e = parse_expression("-(a + 2.5) * b / c - -1")
    assert e.names == {"a", "b", "c"}
    assert e.evaluate({"a": 1.5, "b": 2.0, "c": 4.0}) == -(1.5 + 2.5) * 2.0 / 4.0 + 1
    for bad in ("a.b", "a[0]", "lambda: 1", "a ** 2", "a ^ 2", "f(a)", "(a", "a)", "", "1e", "'a'", "a b",
                "a+" * 300 + "a", "(" * 150 + "a" + ")" * 150, "\u0663", "a\x00"):
        with pytest.raises(VehicleDescriptionError, match="expr"):
            parse_expression(bad, where="expr")
    for bad in (True, None, float("inf"), [1]):
        with pytest.raises(VehicleDescriptionError, match="expr"):
            parse_expression(bad, where="expr")


# --------------------------------------------------------------------------- cache
def test_cache_first_use_derives_then_reads(cache, monkeypatch):
    desc = _half_car().build()
    fn1, how = vd.model_function(desc)
    assert how == "derived"
    path = vd.cache_path(desc)
    assert path.parent.parent == cache and path.is_file()
    text = path.read_text()
    assert f"# key: {desc.derivation_key()}" in text and "import numpy as np" in text
    vd.clear_memory()

    def no_sympy(d):
        raise AssertionError("derived again although the cache is valid")
    monkeypatch.setattr(vd, "generated_source", no_sympy)
    fn2, how = vd.model_function(desc)
    assert how == "cache"
    p = desc.parameter_values()
    a, b = fn1(p), fn2(p)
    for k in ("M", "K", "C", "S", "T", "Fg"):
        assert np.array_equal(a[k], b[k])
    assert vd.model_function(desc)[1] == "memory"
    # a change of a default value is the same derivation (same file)
    d2 = desc.to_dict()
    d2["parameters"][0]["value"] = 11.0
    assert vd.cache_path(VehicleDescription.from_dict(d2)) == path


@pytest.mark.parametrize("tamper", ["body", "header", "truncate", "wrong_function"])
def test_tampered_cache_is_not_trusted(cache, tamper):
    desc = _quarter_builder().build()
    fn, how = vd.model_function(desc)
    path = vd.cache_path(desc)
    good = path.read_text()
    if tamper == "body":
        bad = good.replace("out['k_susp'] = np.array([k_susp]", "out['k_susp'] = np.array([2*k_susp]")
    elif tamper == "header":
        bad = good.replace("# generator: ", "# generator: 0")
    elif tamper == "truncate":
        bad = good[: len(good) // 2]
    else:   # a consistent record around the wrong code: the function check refuses it
        body = good.split("\n", 5)[5].replace("'bounce'", "'bump'")
        import hashlib
        head = good.split("\n", 5)[:4]
        bad = "\n".join(head) + f"\n# sha256: {hashlib.sha256(body.encode()).hexdigest()}\n" + body
    assert bad != good
    path.write_text(bad)
    vd.clear_memory()
    fn2, how = vd.model_function(desc)
    assert how == "derived"
    assert path.read_text() == good
    assert np.array_equal(fn2(desc.parameter_values())["k_susp"], [110.0])


def test_cache_folder_default_and_unwritable(tmp_path, monkeypatch):
    monkeypatch.delenv("LINVEH_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert vd.cache_dir() == tmp_path / "xdg" / "linveh"
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("LINVEH_CACHE_DIR", str(blocker))
    vd.clear_memory()
    with pytest.warns(RuntimeWarning, match="cannot write the vehicle cache"):
        fn, how = vd.model_function(_quarter_builder("quarter_nocache").build())
    assert how == "derived" and fn(_quarter_builder().build().parameter_values())["M"].shape == (2, 2)
    vd.clear_memory()


def test_vehicles_pickle_as_their_source(cache):
    import pickle
    desc = _half_car().build()
    v = get_vehicle(desc)
    s = v.structure()
    assert get_vehicle(s) is v                     # a structure of a loaded description finds its Vehicle
    for w in (v, get_vehicle("truck"), get_vehicle("truck_trailer")):
        assert pickle.loads(pickle.dumps(w)) is w
    vd.clear_memory()
    w = pickle.loads(pickle.dumps(v))
    _same_structure(w.structure(), s)


def _mutations(rng, d, n):
    """n copies of ``d`` with one random leaf or entry replaced by a hostile value."""
    hostile = [None, True, -1.0, 0, float("nan"), float("inf"), "", "x" * 100, "a**b", "__import__", [], {},
               [1, 2], {"k": 1}, "z_b * z_b", "1/0", "-m_body", 10 ** 400, "wheel", "center", "g", "rad"]
    out = []
    for _ in range(n):
        e = json.loads(json.dumps(d))
        node, path = e, []
        while True:
            keys = list(node.keys()) if isinstance(node, dict) else list(range(len(node)))
            if not keys:
                break
            k = keys[rng.integers(len(keys))]
            path.append(k)
            if isinstance(node[k], (dict, list)) and node[k] and rng.random() < 0.75:
                node = node[k]
                continue
            choice = rng.integers(len(hostile) + 1)
            if choice == len(hostile) and isinstance(node, dict):
                del node[k]
            else:
                node[k] = hostile[choice % len(hostile)]
            break
        out.append((path, e))
    return out


def test_hostile_descriptions_raise_only_named_errors():
    """Random one-place mutations of a valid description: valid, or one VehicleDescriptionError naming the source."""
    rng = np.random.default_rng(14)
    base = _half_car().build().to_dict()
    n_err = 0
    for path, d in _mutations(rng, base, 400):
        try:
            VehicleDescription.from_dict(d, source="mut.json")
        except VehicleDescriptionError as e:
            n_err += 1
            assert str(e).startswith("mut.json: ") and "\n" not in str(e), (path, str(e))
    assert n_err > 200


def test_shipped_models_need_no_sympy_and_symbolic_is_installed(tmp_path):
    """Outside the repository: the shipped truck builds without sympy; `symbolic` is importable (installed)."""
    import subprocess
    import sys
    code = ("import sys, importlib.util; import linveh.models as lm; lm.structure('truck'); lm.structure('trailer'); "
            "assert 'sympy' not in sys.modules, 'sympy imported'; "
            "assert importlib.util.find_spec('symbolic') is not None, 'symbolic not installed'; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


def test_json_description_with_a_repeated_key_is_refused(tmp_path):
    p = tmp_path / "twice.json"
    p.write_text('{"name": "a", "name": "b"}')
    with pytest.raises(VehicleDescriptionError, match=r"twice\.json: not valid JSON: key 'name' appears twice"):
        load_description(p)
