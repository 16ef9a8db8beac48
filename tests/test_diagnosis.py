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
    assert d.verdict == "nothing to explain"
    assert d.report().splitlines()[2].startswith("Verdict — NOTHING TO EXPLAIN")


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


# ----------------------------------------------------------------------------- issue 10
def test_parameter_hypotheses_names_bounds_words():
    from linveh.workbench.parameters import parameter_hypothesis, parameter_names
    assert parameter_names("trailer") == ("m_body", "m_wheel", "k_susp", "c_susp", "k_tire", "c_tire")
    assert {"k_susp_front", "c_susp_rear", "I_pitch", "a", "tire_half_track"} <= set(parameter_names("truck"))
    h = parameter_hypothesis("trailer", "parameter:k_tire")
    p = h.params()["value"]
    assert (p.min, p.value, p.max, p.unit) == (457.5, 915.0, 1830.0, "lb/in")
    assert h.describe(1190.0) == "tire stiffness 1,190 lb/in instead of 915 (+30 %)"
    m = VehicleModel("trailer").with_effect("parameter:k_tire", value=1190.0)
    assert m.structure().k_tire[0] == 1190.0 and VehicleModel("trailer").structure().k_tire[0] == 915.0
    # the c.g. position keeps the wheelbase: b follows a
    t = VehicleModel("truck").with_effect("parameter:a", value=60.0)
    ps = t.base_params()
    assert ps["a"].value + ps["b"].value == pytest.approx(63.3 + 48.7)
    with pytest.raises(ValueError, match="known"):
        parameter_hypothesis("trailer", "hitch_arm")


@pytest.fixture(scope="module")
def stiff_tire_diag():
    from linveh.workbench.diagnosis import diagnose
    truth = VehicleModel("trailer", params={"k_tire": 1190.0})
    ms = _psd_set(truth, speeds=(3.0, 6.0, 9.0), seed=4)
    cands = ["parameter:k_tire", "parameter:c_susp", "parameter:m_wheel", "input_scale", "tire_envelopment"]
    return diagnose(ms, candidates=cands, progress=False)


def test_wrong_parameter_is_named_with_value_interval_and_verdict(stiff_tire_diag):
    d = stiff_tire_diag
    js = json.loads(d.to_json())
    assert js["selected"][0] == "parameter:k_tire"
    assert not any(not s.startswith("parameter:") for s in js["selected"])
    assert js["final_params"]["parameter:k_tire"] == pytest.approx(1190.0, rel=0.10)
    lo, hi = js["uncertainty"]["parameter:k_tire"]["ci95"]
    assert lo < 1190.0 < hi and hi - lo < 100.0
    assert js["verdict"] == "explained"
    text = d.report()
    first = text.split("Ranking of single hypotheses")[0]
    assert "tire stiffness" in first and "instead of 915" in first
    assert "Legend: D fit" in text
    # the step table: every trial of every step, with its score
    assert js["steps"][0]["accepted"] and len(js["steps"][0]["trials"]) == 5
    assert all("score" in t for s in js["steps"] for t in s["trials"])


def test_linearized_heldout_agrees_with_exact_refit():
    from linveh.workbench.fitting import Fitter, heldout_exact, heldout_linearized, specs_of
    truth = VehicleModel("trailer").with_effect("tire_envelopment", length_in=8.0)
    ms = _psd_set(truth, speeds=(3.0, 6.0, 9.0), seed=2)
    m = VehicleModel("trailer").with_effect("tire_envelopment")
    n = compare_cells = len(__import__("linveh").compare(ms, m).cells)
    fitter = Fitter(ms, None, n)
    specs = specs_of(m, ["tire_envelopment"])
    u, _, full, jac = fitter.fit(m, specs)
    folds = np.array([c for c in ["hard-3", "hard-6", "hard-9"] for _ in range(n // 3)], dtype=object)
    ho_l, _ = heldout_linearized(u, full, jac, folds, ["hard-3", "hard-6", "hard-9"])
    ho_e, _ = heldout_exact(fitter, m, specs, u, folds, ["hard-3", "hard-6", "hard-9"])
    assert compare_cells == n
    assert abs(np.sqrt(np.mean(ho_l ** 2)) - np.sqrt(np.mean(ho_e ** 2))) < 0.05


def test_unexplained_bump_gives_not_explained_and_says_what_remains():
    """A resonance-like +6 dB bump no hypothesis offered can make: the verdict says so first."""
    from linveh.workbench.diagnosis import diagnose
    ms = _psd_set(VehicleModel("trailer"), speeds=(3.0, 6.0), seed=5)
    for run in ms.runs:
        f = run.data.f_hz
        bump = 10 ** (0.6 * np.exp(-0.5 * (np.log(f / 2.5) / 0.15) ** 2))
        for ch in ("bounce", "pitch"):
            run.data.channels[ch] = run.data.channels[ch] * bump
    d = diagnose(ms, candidates=["input_scale", "parameter:c_tire"], progress=False, time_check=False)
    assert d.verdict in ("not explained", "partly explained")
    lines = d.report().splitlines()
    assert lines[2].startswith("Verdict — NOT EXPLAINED") or lines[2].startswith("Verdict — PARTLY")
    words = "\n".join(lines[:8])
    assert "What remains" in words and "bounce" in words and "too low" in words
    js = json.loads(d.to_json())
    assert any(t["fails"] for t in js["residual_test"]["final"])


def test_separating_measurement_between_two_fitted_models():
    from linveh.workbench.ambiguity import about_as_well, separating_measurement
    ms = _psd_set(VehicleModel("trailer"), speeds=(3.0,))
    a = VehicleModel("trailer").with_effect("parameter:k_tire", value=1190.0)
    b = VehicleModel("trailer").with_effect("input_scale", C_scale=1.3)
    sep = separating_measurement(a, b, ms)
    assert sep["ratio"] > 3 and sep["kind"] in ("ride", "rms", "shake")
    if sep["kind"] == "ride":
        f = np.geomspace(*sep["band_hz"], 50)
        surf = ms.surfaces[sep["surface"]]
        pa = np.trapezoid(a.predict_psd(surf, sep["speed_mph"], f)[sep["channel"]], f)
        pb = np.trapezoid(b.predict_psd(surf, sep["speed_mph"], f)[sep["channel"]], f)
        assert 10 * np.log10(pa / pb) == pytest.approx(sep["difference_db"], abs=0.1)
    assert about_as_well(1.05, 1.0, 0.2, 0.10) and not about_as_well(2.0, 1.0, 0.2, 0.10)


def test_report_never_crashes(env_diag):
    import dataclasses
    d, _ = env_diag
    broken = dataclasses.replace(d, sigma=None, baseline_tests=[{"bad": 1}])
    text = broken.report()
    assert "could not be written" in text and "Ranking" in text


@pytest.mark.slow
def test_time_domain_gap_zero_for_linear_and_large_for_strong_bump_stops():
    """The time-domain check's linearization gap: the same road through the equivalent linear structure."""
    from linveh.stats import third_octave_bands
    from linveh.workbench.comparison import SEED_BAND_HZ
    from linveh.workbench.timecheck import is_amplitude_dependent, linearization_gap
    from linveh.io import Surface
    edges = third_octave_bands(*SEED_BAND_HZ)[:, [0, 2]]
    hard = Surface("hard", C_ft=1.4e-5)
    lin = VehicleModel("trailer").with_effect("tire_envelopment", length_in=8.0)
    assert not is_amplitude_dependent(lin)
    g0, _ = linearization_gap(lin, hard, 6.0, edges)
    assert max(float(np.max(np.abs(g0[ch]))) for ch in ("bounce", "wheel")) < 0.05
    bump = VehicleModel("trailer").with_effect("bump_stop", gap_in=0.15, k_lb_in=3000.0)
    assert is_amplitude_dependent(bump)
    g1, _ = linearization_gap(bump, hard, 6.0, edges)
    assert max(float(np.max(np.abs(g1[ch]))) for ch in ("bounce", "wheel")) > 0.5
