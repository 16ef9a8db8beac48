"""Measurement sets, save_run, the truth generator and the workbench on a vehicle that is not the seed's.

The vehicle is a small three-axle truck in the pitch plane with a driver's seat, built with
:class:`linveh.vehicles.VehicleBuilder` here (one track, three tires, channels bounce, pitch and
seat): nothing in linveh knows it by name.
"""

import json
import os
import shutil

import numpy as np
import pytest

from linveh.io import MeasurementError, load_measurements, save_run, write_time_history
from linveh.vehicles import VehicleBuilder, get_vehicle
from linveh.workbench import VehicleModel, diagnose
from linveh.workbench.comparison import compare
from linveh.workbench.conformance import check_hypothesis
from linveh.workbench.hypothesis import catalog, get
from linveh.workbench.parameters import parameter_hypothesis, parameter_names
from linveh.workbench.synthetic import default_shake_inputs, make_set

DESC_NAME = "my_truck.toml"
IDENTIFIABLE = ("m_body", "I_pitch", "k_seat", "c_susp", "k_tire")


def _builder(m_body=20.0):
    b = VehicleBuilder("small_tandem", title="three-axle pitch-plane truck with a seat (test vehicle)")
    P = b.parameter
    P("m_body", m_body, "lb*s^2/in", min=0, positive=True, identify=True, description="body mass")
    P("I_pitch", 90000.0, "lb*s^2*in", min=0, positive=True, identify=True)
    P("m_seat", 0.6, "lb*s^2/in", min=0, positive=True)
    P("k_seat", 140.0, "lb/in", min=0, positive=True, identify=True, description="seat spring rate")
    P("c_seat", 3.0, "lb*s/in", min=0)
    P("m_axle", 2.0, "lb*s^2/in", min=0, positive=True)
    P("k_susp", 1500.0, "lb/in", min=0, positive=True)
    P("c_susp", 50.0, "lb*s/in", min=0, identify=True)
    P("k_tire", 4500.0, "lb/in", min=0, positive=True, identify=True)
    P("c_tire", 1.0, "lb*s/in", min=0)
    P("a", 90.0, "in", min=0, positive=True)
    P("b_mid", 40.0, "in", min=0, positive=True)
    P("b_rear", 92.0, "in", min=0, positive=True)
    P("x_seat", 70.0, "in", min=0)
    b.coordinate("z_b", "in", mode="body_bounce").coordinate("theta_b", "rad", mode="body_pitch")
    b.coordinate("z_s", "in", mode="seat").coordinate("z_1", "in", mode="front_axle")
    b.coordinate("z_2", "in", mode="middle_axle").coordinate("z_3", "in", mode="rear_axle")
    b.body("body", mass="m_body", z="z_b", pitch="theta_b", I_pitch="I_pitch")
    b.body("seat", mass="m_seat", z="z_s")
    for i in (1, 2, 3):
        b.body(f"axle{i}", mass="m_axle", z=f"z_{i}")
    for i, x in ((1, "a"), (2, "-b_mid"), (3, "-b_rear")):
        b.suspension(f"s{i}", k="k_susp", c="c_susp", wheel_side=(f"axle{i}", 0, 0), body_side=("body", x, 0))
    b.suspension("seat", k="k_seat", c="c_seat", wheel_side=("body", "x_seat", 0), body_side=("seat", 0, 0))
    b.track("center", y_in=0)
    for i, x in ((1, 0), (2, "a + b_mid"), (3, "a + b_rear")):
        b.tire(f"t{i}", body=f"axle{i}", track="center", k="k_tire", c="c_tire", x_behind_front_in=x)
    b.output("bounce", "g", coordinate="z_b").output("pitch", "rad/s^2", coordinate="theta_b")
    b.output("seat", "g", coordinate="z_s")
    b.soil(diameter_in=36.0, deflection_in=0.9, width_in=9.0, contact_area_ft2=0.28, recovery_lb_in=40000.0)
    return b


@pytest.fixture(scope="module")
def vehicle():
    return get_vehicle(_builder().build())


RUNS = [{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
        {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
        {"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]},
        {"kind": "shake", "levels": ["0.1g", "0.3g"], "inputs": ["t1", "t3"]}]


@pytest.fixture(scope="module")
def null_set(vehicle):
    """A synthetic set of the test vehicle with nothing hidden (time-domain truth, noise only)."""
    return make_set(vehicle, runs=RUNS, duration_s=60.0, seed=11)


def _edit_manifest(root, **changes):
    """Set top-level keys of ``root/manifest.json`` (``vehicle=...``, ``surfaces=...``); returns the manifest."""
    man = json.loads((root / "manifest.json").read_text())
    man.update(changes)
    (root / "manifest.json").write_text(json.dumps(man, indent=1))
    return man


def _description_set(root, null_set, name=DESC_NAME):
    """The null set written to ``root`` with its manifest naming a TOML description inside the folder."""
    null_set.save(root)
    man = json.loads((root / "manifest.json").read_text())
    assert man["vehicle"] == "vehicle.json"          # how save writes a non-shipped vehicle
    (root / "vehicle.json").unlink()
    _builder().save(root / name)
    _edit_manifest(root, vehicle=name)
    return root


# ----------------------------------------------------------------------------- measurement sets
def test_set_naming_a_description_loads_with_its_channels_and_compares(tmp_path, vehicle, null_set):
    root = _description_set(tmp_path / "set", null_set)
    header = (root / "hard-3.csv").read_text().splitlines()[0]
    assert header == "t_s,bounce_g,pitch_rad_s2,seat_g"
    ms = load_measurements(root)
    assert ms.vehicle_name == "small_tandem" and ms.vehicle_file == DESC_NAME
    assert ms.spec.key == vehicle.key and ms.channels == ("bounce", "pitch", "seat")
    ride = ms.run("hard-3").data
    assert set(ride.channels) == {"bounce", "pitch", "seat"}
    np.testing.assert_allclose(ride.channels["seat"], null_set.run("hard-3").data.channels["seat"], rtol=1e-9)
    assert set(ms.run("shake").data.channels()) == {"bounce", "pitch", "seat"}
    comp = compare(ms, VehicleModel(ms.vehicle))
    assert {c["channel"] for c in comp.cells} == {"bounce", "pitch", "seat"}
    # the generator's model is the comparison's: a null set agrees within its noise (about 1 dB)
    assert np.isfinite(comp.overall) and comp.overall < 2.0
    # saved again: the description goes along (as JSON) and the copy loads to the same vehicle
    ms.save(tmp_path / "copy")
    ms2 = load_measurements(tmp_path / "copy")
    assert ms2.vehicle_file == "my_truck.json" and ms2.spec.key == vehicle.key


def test_columns_are_the_vehicle_s(tmp_path, null_set):
    root = _description_set(tmp_path / "set", null_set)
    p = root / "hard-3.csv"
    p.write_text(p.read_text().replace("seat_g", "wheel_g", 1))
    with pytest.raises(MeasurementError) as err:
        load_measurements(root)
    msg = str(err.value)
    assert "hard-3.csv" in msg and "'wheel_g'" in msg and "small_tandem" in msg and "seat_g" in msg


def test_profile_surface_of_a_one_track_vehicle(tmp_path, null_set):
    root = _description_set(tmp_path / "set", null_set)
    x = np.arange(400) * 0.5
    z = 0.01 * np.sin(x / 3.0)
    (root / "course.csv").write_text("x_ft,z_ft\n" + "\n".join(f"{a:.10g},{b:.10g}" for a, b in zip(x, z)) + "\n")
    surfaces = json.loads((root / "manifest.json").read_text())["surfaces"]
    _edit_manifest(root, surfaces=dict(surfaces, course={"profile_csv": "course.csv", "soil": "seed"}))
    ms = load_measurements(root)
    prof = ms.surfaces["course"].profile
    assert not isinstance(prof, tuple) and prof.lane == "center"
    np.testing.assert_allclose(prof.z_ft, z, rtol=1e-9)
    (root / "course.csv").write_text("x_ft,left_ft,right_ft\n0,0,0\n1,1,1\n2,0,1\n")
    with pytest.raises(MeasurementError, match="course.csv"):
        load_measurements(root)


@pytest.mark.parametrize("where", ["dotdot", "absolute", "link", "subdir_dotdot", "backslash"])
def test_description_outside_the_set_is_refused(tmp_path, null_set, where):
    root = _description_set(tmp_path / "set", null_set)
    outside = tmp_path / "outside"
    outside.mkdir()
    secret = "SECRET-CONTENT-123"
    _builder().save(outside / DESC_NAME)
    with open(outside / DESC_NAME, "a") as fh:
        fh.write(f"# {secret}\n")
    name = {"dotdot": f"../outside/{DESC_NAME}", "absolute": str(outside / DESC_NAME),
            "link": "linked.toml", "subdir_dotdot": f"sub/../../outside/{DESC_NAME}",
            "backslash": f"..\\outside\\{DESC_NAME}"}[where]
    if where == "link":
        os.symlink(outside / DESC_NAME, root / "linked.toml")
    _edit_manifest(root, vehicle=name)
    with pytest.raises(MeasurementError) as err:
        load_measurements(root)
    msg = str(err.value)
    assert "manifest.json" in msg and "key 'vehicle'" in msg and secret not in msg


def test_bad_description_names_the_key_and_the_description_s_error(tmp_path, null_set):
    from linveh.vehicles.description import VehicleDescriptionError, load_description
    root = _description_set(tmp_path / "set", null_set)
    bad = root / DESC_NAME
    text = bad.read_text()
    assert 'track = "center"' in text
    bad.write_text(text.replace('track = "center"', 'track = "nowhere"', 1))
    with pytest.raises(VehicleDescriptionError) as own:
        load_description(bad)
    with pytest.raises(MeasurementError) as err:
        load_measurements(root)
    msg = str(err.value)
    assert "manifest.json" in msg and "key 'vehicle'" in msg and str(own.value) in msg and "nowhere" in msg
    bad.write_text("name = [\n")
    with pytest.raises(MeasurementError, match=r"key 'vehicle'.*my_truck\.toml"):
        load_measurements(root)
    bad.unlink()
    with pytest.raises(MeasurementError, match=r"my_truck\.toml.*file not found"):
        load_measurements(root)


@pytest.mark.parametrize("case", ["too_big", "not_utf8", "a_folder", "duplicate_json_key"])
def test_hostile_description_files_are_refused_named(tmp_path, null_set, case):
    from linveh.io.manifest import MAX_DESCRIPTION_BYTES
    root = _description_set(tmp_path / "set", null_set)
    p = root / DESC_NAME
    name = DESC_NAME
    if case == "too_big":
        p.write_text(p.read_text() + "#" * (MAX_DESCRIPTION_BYTES + 1) + "\n")
        expect = "bytes"
    elif case == "not_utf8":
        p.write_bytes(p.read_bytes().replace(b"test vehicle", b"test v\xe9hicle"))
        expect = "UTF-8"
    elif case == "a_folder":
        p.unlink()
        p.mkdir()
        expect = "not a regular file"
    else:
        name = "my_truck.json"
        d = _builder().to_dict()
        text = json.dumps(d)
        (root / name).write_text(text[:-1] + ', "name": "other"}')
        expect = "name"
        _edit_manifest(root, vehicle=name)
    with pytest.raises(MeasurementError) as err:
        load_measurements(root)
    msg = str(err.value)
    assert name in msg and expect in msg and "key 'vehicle'" in msg, msg


def test_json_description_in_the_set(tmp_path, null_set, vehicle):
    root = _description_set(tmp_path / "set", null_set)
    (root / DESC_NAME).unlink()
    (root / "desc").mkdir()
    _builder().save(root / "desc" / "v.json")
    _edit_manifest(root, vehicle="desc/v.json")
    ms = load_measurements(root)
    assert ms.spec.key == vehicle.key and ms.vehicle_file == "desc/v.json"


def test_unknown_vehicle_names_the_alternatives(tmp_path, null_set):
    root = _description_set(tmp_path / "set", null_set)
    _edit_manifest(root, vehicle="my_truck")
    with pytest.raises(MeasurementError) as err:
        load_measurements(root)
    msg = str(err.value)
    assert "key 'vehicle'" in msg and "my_truck" in msg and "trailer" in msg and ".toml" in msg


# ----------------------------------------------------------------------------- save_run
def test_save_run_and_write_time_history_of_any_vehicle(tmp_path, vehicle):
    from linveh import simulate
    res = simulate(vehicle, 3.0, 1.4e-5, duration_s=12.0, seed=2)
    with pytest.raises(ValueError, match="vehicle="):
        save_run(res, tmp_path / "s", surface="hard")
    rid = save_run(res, tmp_path / "s", surface="hard", vehicle=vehicle)
    ms = load_measurements(tmp_path / "s")
    assert ms.spec.key == vehicle.key and set(ms.run(rid).data.channels) == {"bounce", "pitch", "seat"}
    # a second run finds the vehicle in the set by its name
    rid2 = save_run(res, tmp_path / "s", surface="hard")
    assert rid2 != rid and len(load_measurements(tmp_path / "s").runs) == 2
    p = write_time_history(res, tmp_path / "th.csv", vehicle=vehicle)
    assert p.read_text().splitlines()[0] == "t_s,bounce_g,pitch_rad_s2,seat_g"
    with pytest.raises(ValueError, match="cannot go into"):
        save_run(simulate("trailer", 3.0, 1.4e-5, duration_s=8.0, seed=1), tmp_path / "s", surface="hard")


# ----------------------------------------------------------------------------- workbench
def test_applicability_by_features(vehicle):
    cat = catalog(vehicle)
    assert "channel_gain:seat" in cat and get("channel_gain:seat") is cat["channel_gain:seat"]
    applies = {n for n, cls in cat.items() if cls().applies_to(vehicle)}
    assert {"channel_gain:bounce", "channel_gain:pitch", "channel_gain:seat", "tire_envelopment",
            "suspension_friction", "soil_compliance", "input_scale"} <= applies
    # one track, no hitch, no roll or wheel channel
    assert not {"lane_coherence", "hitch_coupling", "channel_gain:roll", "channel_gain:wheel"} & applies
    # the seed's two: the compatibility view gives today's lists
    assert cat["lane_coherence"].vehicles == ("truck",) and cat["hitch_coupling"].vehicles == ("trailer",)
    assert cat["channel_gain:seat"].vehicles == () and cat["tire_envelopment"].vehicles == ("trailer", "truck")
    with pytest.raises(ValueError, match="does not apply"):
        VehicleModel(vehicle).with_effect("lane_coherence", gamma=0.3)


def test_parameter_hypotheses_from_the_description(vehicle):
    assert parameter_names(vehicle) == IDENTIFIABLE
    h = parameter_hypothesis(vehicle, "k_seat")
    assert h.unit == "lb/in" and h.bounds == (70.0, 280.0) and h.applies_to(vehicle)
    assert not h.applies_to("truck") and h.vehicles == ()
    assert h.describe(168.0) == "seat spring rate 168 lb/in instead of 140 (+20 %)"
    with pytest.raises(ValueError, match="k_susp"):
        parameter_hypothesis(vehicle, "k_susp")           # not marked identifiable
    # the seed's lists are today's
    assert parameter_names("trailer") == ("m_body", "m_wheel", "k_susp", "c_susp", "k_tire", "c_tire")
    assert len(parameter_names("truck")) == 17


def test_conformance_on_the_vehicle(vehicle):
    rep = check_hypothesis(parameter_hypothesis(vehicle, "k_tire"))
    assert "small_tandem: identity at the neutral values" in rep.passed_checks, str(rep)
    rep = check_hypothesis("channel_gain:seat", vehicles=[vehicle])
    assert "small_tandem: declared data kinds honoured" in rep.passed_checks, str(rep)
    rep = check_hypothesis("lane_coherence", vehicles=[vehicle], raise_on_fail=False)
    assert not rep.passed and any("does not apply" in f for f in rep.failures)


def test_model_json_of_a_description_vehicle(tmp_path, vehicle):
    m = VehicleModel(vehicle).with_effect("channel_gain:seat", gain=1.2).with_effect("parameter:k_tire", value=5000.0)
    p = m.to_json(tmp_path / "m.json")
    assert json.loads(p.read_text())["vehicle"]["name"] == "small_tandem"     # the description, inline
    m2 = VehicleModel.from_json(p)
    assert m2.spec.key == vehicle.key and m2.effect_names == m.effect_names
    surf = {"name": "hard", "C_ft": 1.4e-5, "soil": None}
    f = np.geomspace(0.5, 20.0, 30)
    a, b = m.predict_psd(surf, 5.0, f), m2.predict_psd(surf, 5.0, f)
    assert set(a) == {"bounce", "pitch", "seat"}
    for c in a:
        np.testing.assert_array_equal(a[c], b[c])


def test_generator_defaults_follow_the_vehicle(vehicle):
    assert default_shake_inputs(vehicle) == ("t1", "t2", "t3")        # one per axle, one track
    assert default_shake_inputs("truck") == ("rf", "rr") and default_shake_inputs("trailer") == ("tire",)
    with pytest.raises(ValueError, match="applies to vehicles with two or more tracks"):
        make_set(vehicle, "lane_coherence", runs=RUNS[:1], duration_s=5.0)
    with pytest.raises(ValueError, match="channel must be one of"):
        make_set(vehicle, "channel_gain", {"channel": "wheel"}, runs=RUNS[:1], duration_s=5.0)


def test_null_set_of_a_new_vehicle_selects_nothing(null_set, vehicle):
    d = diagnose(null_set, progress=False)
    assert not d.selected and d.verdict == "nothing to explain", d.report()
    tried = {r.new for r in d.ranking}
    assert {f"parameter:{p}" for p in IDENTIFIABLE} <= tried and "channel_gain:seat" in tried, tried
    assert "lane_coherence" not in tried and "hitch_coupling" not in tried
