"""Simulation -> measurement set -> diagnosis (linveh.io.save_run, write_time_history)."""

import json

import numpy as np
import pytest

from linveh.io import (CHANNEL_COLUMN, RunExistsError, load_measurements, save_run,
                       write_time_history)
from linveh.nonlinear.simulate import simulate
from linveh.shake import shake_test
from linveh.terrain import seed_profile

C_HARD = 1.4e-5


@pytest.fixture(scope="module")
def runs():
    return [simulate("trailer", v, C_HARD, seed=i, generator="spectral") for i, v in enumerate((5.0, 15.0))]


@pytest.mark.slow
def test_round_trip_simulate_set_diagnose_selects_nothing(tmp_path, runs):
    from linveh import diagnose
    folder = tmp_path / "set"
    ids = [save_run(r, folder, surface="hard") for r in runs]
    assert ids == ["hard-5mph", "hard-15mph"]
    ms = load_measurements(folder)
    assert ms.vehicle == "trailer" and ms.surfaces["hard"].C_ft == C_HARD and ms.surfaces["hard"].soil is None
    ride = ms.run("hard-15mph").data
    np.testing.assert_allclose(ride.channels["wheel"], runs[1].outputs[runs[1].output_labels.index("wheel")],
                               rtol=1e-9, atol=1e-12)
    d = diagnose(folder, progress=False)
    assert d.selected == [], d.selected


def test_save_run_files_names_and_refusals(tmp_path, runs):
    folder = tmp_path / "set"
    assert save_run(runs[0], folder, surface="hard") == "hard-5mph"
    header = (folder / "hard-5mph.csv").read_text().splitlines()[0].split(",")
    assert header == ["t_s"] + [CHANNEL_COLUMN[c] for c in ("bounce", "pitch", "wheel")]
    # the same run again: a new id, never an overwrite
    assert save_run(runs[0], folder, surface="hard") == "hard-5mph-2"
    with pytest.raises(RunExistsError, match="run id 'hard-5mph' exists"):
        save_run(runs[1], folder, surface="hard", id="hard-5mph")
    (folder / "taken.csv").write_text("x\n")
    with pytest.raises(RunExistsError, match="taken.csv: file exists"):
        save_run(runs[1], folder, surface="hard", id="taken")
    with pytest.raises(ValueError, match="surface: 'hard' differs .* C = 1.4e-05 ft.*, the run C = 0.000232 ft"):
        save_run(simulate("trailer", 5.0, 2.32e-4, seed=1, duration_s=6, discard_s=1), folder, surface="hard")
    with pytest.raises(ValueError, match="a truck result cannot go into"):
        save_run(simulate("truck", 5.0, C_HARD, seed=1, duration_s=6, discard_s=1), folder, surface="hard")
    with pytest.raises(ValueError, match="surface: expected the name"):
        save_run(runs[0], folder)
    with pytest.raises(ValueError, match="result: expected a linveh.simulate result"):
        save_run({"bounce": 1.0}, folder, surface="hard")
    # nothing half-written by the refusals
    assert [r["id"] for r in json.loads((folder / "manifest.json").read_text())["runs"]] == \
        ["hard-5mph", "hard-5mph-2"]
    assert len(load_measurements(folder).runs) == 2


def test_profile_and_soil_surfaces(tmp_path):
    pr = seed_profile("soft", "center")
    out = simulate("trailer", 5.0, pr, soil="seed", duration_s=8.0, discard_s=1.0)
    folder = tmp_path / "prof"
    save_run(out, folder, surface="soft")
    ms = load_measurements(folder)
    s = ms.surfaces["soft"]
    assert s.soil == "seed" and s.C_ft is None
    np.testing.assert_allclose(s.profile.z_ft, pr.z_ft, rtol=1e-9)
    # a second run on the same surface reuses it (and checks it is the same profile)
    save_run(out, folder, surface="soft", id="again")
    assert len(load_measurements(folder).surfaces) == 1


def test_shake_round_trip(tmp_path):
    res = shake_test("trailer", [1.0, 2.0, 4.0], ["0.1in"])
    folder = tmp_path / "lab"
    assert save_run(res, folder) == "shake"
    back = load_measurements(folder).run("shake").data
    np.testing.assert_allclose(back.gain, res.gain, rtol=1e-9)
    assert list(back.channel) == list(res.channel)
    with pytest.raises(ValueError, match="surface: a shake run takes no surface"):
        save_run(res, folder, surface="hard")


def test_write_time_history(tmp_path, runs):
    p = write_time_history(runs[0], tmp_path / "run.csv")
    arr = np.loadtxt(p, delimiter=",", skiprows=1)
    assert arr.shape == (runs[0].time.size, 4)
    np.testing.assert_allclose(arr[:, 0], runs[0].time)
    with pytest.raises(RunExistsError, match="run.csv: file exists"):
        write_time_history(runs[0], p)
