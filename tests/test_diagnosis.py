"""Tests of linveh.workbench.diagnosis: JSON fields, ranking and selection, identifiability, held-out schemes, overwrite refusal."""

import json
import time

import numpy as np
import pytest

from linveh.workbench import VehicleModel

JSON_FIELDS = {"vehicle", "metric", "baseline_error", "ranking", "selected", "final_error"}
RANK_FIELDS = {"effect", "params", "error", "heldout_error", "improvement", "identifiable"}


def _psd_set(model, speeds=(3.0, 6.0), scatter_db=0.3, seed=0):
    """In-memory set of psd runs: the model's PSDs times a log-normal scatter (a controlled test input)."""
    from linveh.io import MeasurementSet, PsdData, Run, Surface
    rng = np.random.default_rng(seed)
    f = np.geomspace(0.3, 36.0, 240)
    surf = Surface("hard", C_ft=1.4e-5)
    runs = []
    for v in speeds:
        p = model.predict_psd(surf, v, f)
        ch = {c: x * 10 ** (scatter_db * rng.standard_normal(f.size) / 10) for c, x in p.items()}
        runs.append(Run(f"hard-{v:g}", "psd", "hard", v, PsdData(f_hz=f, channels=ch)))
    return MeasurementSet(model.vehicle, None, {"hard": surf}, runs)


@pytest.fixture(scope="module")
def env_diag():
    from linveh.workbench.diagnosis import diagnose
    truth = VehicleModel("trailer").with_effect("tire_envelopment", length_in=8.0)
    ms = _psd_set(truth)
    return diagnose(ms, candidates=["tire_envelopment", "hitch_coupling", "input_scale"], progress=False), ms


def test_json_fields_and_ranking(env_diag):
    d, _ = env_diag
    js = json.loads(d.to_json())
    assert JSON_FIELDS <= set(js)
    assert js["vehicle"] == "trailer" and isinstance(js["metric"], str)
    for r in js["ranking"]:
        assert RANK_FIELDS <= set(r)
    scores = [r["score"] for r in js["ranking"]]
    assert scores == sorted(scores)
    top = js["ranking"][0]
    assert top["effect"] == "tire_envelopment"
    assert top["params"]["length_in"] == pytest.approx(8.0, rel=0.03)
    assert top["improvement"] > 0.8 and top["identifiable"] is True
    assert js["selected"] == ["tire_envelopment"]
    assert js["final_error"] < 0.2 * js["baseline_error"]
    assert js["improvement_basis"] == "held-out" and js["heldout_scheme"] == "leave-one-run-out"
    assert set(top["fold_params"]) == {"hard-3", "hard-6"}


def test_identifiability_flags(env_diag):
    d, _ = env_diag
    hitch = next(r for r in d.ranking if r.effect == "hitch_coupling")
    # no hitch motion in the data: the transfer goes to its bound 0, "cannot reveal"
    assert hitch.identifiable is False
    assert "bound" in hitch.identifiability["transfer"]["reason"]
    assert "cannot reveal" in d.report()


def test_null_set_selects_nothing():
    from linveh.workbench.diagnosis import diagnose
    ms = _psd_set(VehicleModel("trailer"), scatter_db=0.5, seed=3)
    d = diagnose(ms, candidates=["tire_envelopment", "suspension_friction"], progress=False)
    assert d.selected == []
    assert d.final_error == d.baseline_error
    assert 0 < d.noise_floor_db < 0.5          # band powers average the 0.5 dB per-point scatter


def test_single_run_is_in_sample_and_rms_conditions_fold():
    from linveh.workbench.diagnosis import diagnose
    from linveh.io import seed_measurements
    ms = _psd_set(VehicleModel("trailer"), speeds=(3.0,))
    d = diagnose(ms, candidates=["input_scale"], progress=False)
    assert d.improvement_basis == "in-sample" and "in-sample" in d.report()
    d2 = diagnose(seed_measurements("trailer"), candidates=["tire_envelopment"], progress=False)
    assert "condition" in d2.heldout_scheme
    assert set(d2.ranking[0].fold_params) == {"soft 3 mph", "hard 3 mph", "hard 6 mph"}
    assert any("few" in n or "numbers" in n for n in d2.notes)


def test_unknown_candidate_rejected():
    from linveh.workbench.diagnosis import diagnose
    ms = _psd_set(VehicleModel("trailer"), speeds=(3.0,))
    with pytest.raises(ValueError, match="unknown effect"):
        diagnose(ms, candidates=["warp_drive"], progress=False)
    with pytest.raises(ValueError, match="does not apply"):
        diagnose(ms, candidates=["lane_coherence"], progress=False)


def test_run_cli_refuses_overwrite_and_writes_report(tmp_path, env_diag):
    from linveh.workbench.diagnosis_files import run_cli
    _, ms = env_diag
    folder = ms.save(tmp_path / "set")
    out = tmp_path / "d.json"
    out.write_text("{}")
    with pytest.raises(FileExistsError):
        run_cli(folder, json_out=out, candidates=["tire_envelopment"], progress=False)
    assert out.read_text() == "{}"
    d = run_cli(folder, json_out=out, report_out=tmp_path / "rep", force=True, candidates=["tire_envelopment"],
                progress=False)
    js = json.loads(out.read_text())
    assert js["selected"] == ["tire_envelopment"] and JSON_FIELDS <= set(js)
    md = (tmp_path / "rep" / "diagnosis.md").read_text()
    assert "error_map_0.png" in md and "error_map_1.png" in md
    assert (tmp_path / "rep" / "psd_hard-3.png").exists()
    with pytest.raises(FileExistsError):
        d.to_json(out)


@pytest.mark.slow
def test_speed_of_a_four_run_set(tmp_path):
    """Issue item 8: a 4-run set (ride, psd, rms, shake) diagnoses in under 60 s; measured and printed."""
    from linveh.workbench.diagnosis import diagnose
    from linveh.workbench.synthetic import make_set
    ms = make_set("trailer", "tire_envelopment", params={"length_in": 7.0}, seed=5)
    assert len(ms.runs) == 4
    t0 = time.perf_counter()
    d = diagnose(ms, progress=False)
    el = time.perf_counter() - t0
    print(f"\n4-run trailer set ({', '.join(r.kind for r in ms.runs)}): diagnosis {el:.1f} s, "
          f"{len(d.ranking)} candidates, selected {d.selected}")
    assert d.ranking[0].effect == "tire_envelopment"


def test_top_level_names_stay_functions_after_submodule_imports():
    """linveh.diagnose / linveh.compare are the functions even when their modules were imported first
    (the modules are named for what they own, linveh.workbench.diagnosis and linveh.workbench.comparison, so the import
    system never binds a module over the function)."""
    import importlib
    import linveh
    importlib.import_module("linveh.workbench.diagnosis")
    importlib.import_module("linveh.workbench.comparison")
    importlib.import_module("linveh.report.diagnosis")
    assert callable(linveh.diagnose) and callable(linveh.compare)
    from linveh.workbench.diagnosis import diagnose
    from linveh.workbench.comparison import compare
    assert linveh.diagnose is diagnose and linveh.compare is compare
