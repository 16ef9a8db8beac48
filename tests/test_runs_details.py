"""save_run details the round-trip tests do not reach: a user's vehicle given as vehicle=, a
result's notes, a two-track profile surface, a soil of the user's values, and what is not a result."""

import json
import types
from pathlib import Path

import numpy as np
import pytest

from linveh.io import load_measurements, save_run
from linveh.nonlinear.simulate import simulate
from linveh.nonlinear.soil import SoilParams, seed_soil
from linveh.terrain import seed_profile

TRAILER_TOML = Path(__file__).resolve().parents[1] / "linveh" / "vehicles" / "data" / "trailer.toml"


@pytest.fixture(scope="module")
def my_trailer(tmp_path_factory):
    p = tmp_path_factory.mktemp("veh") / "my_trailer.toml"
    p.write_text(TRAILER_TOML.read_text().replace('name = "trailer"', 'name = "my_trailer"', 1))
    return p


def test_a_users_vehicle_given_as_vehicle_goes_into_a_new_set(tmp_path, my_trailer):
    out = simulate(my_trailer, 5.0, 1.4e-5, seed=1, duration_s=6.0, discard_s=1.0)
    with pytest.raises(ValueError, match="result: its vehicle 'my_trailer' is not a shipped vehicle; pass vehicle="):
        save_run(out, tmp_path / "a", surface="hard")
    assert save_run(out, tmp_path / "b", surface="hard", vehicle=my_trailer, notes={"driver": "me"}) == "hard-5mph"
    ms = load_measurements(tmp_path / "b")
    assert ms.vehicle_name == "my_trailer" and ms.runs[0].notes == {"driver": "me"}
    assert json.loads((tmp_path / "b" / "manifest.json").read_text())["runs"][0]["notes"] == {"driver": "me"}
    # into the existing set: its own vehicle, the run's notes; a realized (mimic) road is a surface of its
    # own, hard-2, beside hard (linveh.io.runs: a set records the road that drove each run)
    assert save_run(out, tmp_path / "b", surface="hard", notes=[1, 2]) == "hard-2-5mph"
    assert json.loads((tmp_path / "b" / "manifest.json").read_text())["runs"][1]["notes"] == [1, 2]
    other = simulate("trailer", 5.0, 1.4e-5, seed=1, duration_s=6.0, discard_s=1.0)
    with pytest.raises(ValueError, match="result: a trailer result cannot go into .*, a set of the my_trailer"):
        save_run(other, tmp_path / "b", surface="hard", vehicle="trailer")


def test_what_is_not_a_simulate_result_is_refused_by_name(tmp_path):
    fake = types.SimpleNamespace(output_labels=["bounce"], vehicle="trailer", time=None, outputs=[[0.0]])
    with pytest.raises(ValueError, match="result: expected a linveh.simulate result .* got SimpleNamespace"):
        save_run(fake, tmp_path / "s", surface="hard")


def test_a_two_track_profile_and_a_users_soil_round_trip(tmp_path):
    left, right = seed_profile("soft", "left"), seed_profile("soft", "right")
    out = simulate("truck", 3.0, {"left": left, "right": right}, duration_s=4.0, discard_s=1.0)
    save_run(out, tmp_path / "t", surface="soft")                             # a new set
    save_run(out, tmp_path / "t", surface="soft2")                            # a new surface of an existing set
    for name in ("soft", "soft2"):
        s = load_measurements(tmp_path / "t").surfaces[name]
        np.testing.assert_allclose(s.profile[0].z_ft, left.z_ft, rtol=1e-9)
        np.testing.assert_allclose(s.profile[1].z_ft, right.z_ft, rtol=1e-9)
    assert (tmp_path / "t" / "profile_soft2.csv").read_text().startswith("x_ft,")
    base = seed_soil("trailer")
    base = getattr(base, "soils", {"x": base})
    first = next(iter(base.values()))
    mine = SoilParams(m_e=first.m_e * 2, c_s=first.c_s, P=first.P, R=first.R, rt_in=first.rt_in, source="mine")
    out = simulate("trailer", 3.0, seed_profile("soft", "center"), soil=mine, duration_s=4.0, discard_s=1.0)
    save_run(out, tmp_path / "u", surface="soft")
    entry = json.loads((tmp_path / "u" / "manifest.json").read_text())["surfaces"]["soft"]["soil"]
    assert entry == {"m_e": mine.m_e, "c_s": mine.c_s, "P": mine.P, "R": mine.R, "rt_in": mine.rt_in}


def test_a_shake_result_that_does_not_say_its_vehicle_takes_vehicle(tmp_path):
    from linveh.shake import shake_test
    res = shake_test("trailer", [1.0, 2.0, 4.0], ["0.1in"])
    res.meta.pop("vehicle", None)
    with pytest.raises(ValueError, match=r"result: shake result without a vehicle; set result.meta\['vehicle'\]"):
        save_run(res, tmp_path / "lab")
    assert save_run(res, tmp_path / "lab", vehicle="trailer") == "shake"
    assert load_measurements(tmp_path / "lab").vehicle == "trailer"
