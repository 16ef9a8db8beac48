"""Hidden causes a diagnosis must handle honestly (issue 10, "Must show").

The sets are the cases of ``benchmarks/hidden_causes.py`` (the harness that prints the same
results with times): synthetic measurement sets from
:func:`linveh.workbench.synthetic.make_set`, whose truth is simulated in the time domain,
physically and independently of the hypotheses' code. Each set is generated once per test
session in a temporary folder and diagnosed once (shared by the tests that read it).

What each test asserts (the issue's must-show list):

* masked pair (envelopment + friction, ride + shake): both selected, each value within 25 %;
* a wrong stiffness, damping or mass: the right ``parameter:<name>`` selected first, within
  10 %, no effect selected in its place, verdict ``explained``;
* a sensor low-pass: the measurement-chain hypothesis selected, or verdict ``not explained``;
  never a vehicle effect with ``explained``; a channel's calibration gain: its
  ``channel_gain:<channel>`` selected first, within 10 %;
* outside the catalog (asymmetric damper, progressive spring) and tire lift-off on the soft
  course: no hypothesis selected with verdict ``explained``;
* strong bump stops (engaged > 30 % of the time): ``bump_stop`` first, no spurious friction or
  input scale after the time-domain check, gap and stiffness within 25 % after its time-domain refit;
* nulls at 2 % and 5 % noise, ride and RMS-only: nothing selected, ``nothing to explain``;
* an RMS-only set where two hypotheses tie (hitch motion or a pitch calibration gain): the ambiguity is stated with a separating
  measurement, and adding that measurement (made with the generator, same truth) resolves it.
"""

import importlib.util
import re
import time
from pathlib import Path

import pytest

_HARNESS = Path(__file__).resolve().parents[1] / "benchmarks" / "hidden_causes.py"
_spec = importlib.util.spec_from_file_location("_hidden_causes_harness", _HARNESS)
harness = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(harness)

CASES = harness.CASE_BY_ID
pytestmark = pytest.mark.slow

#: Measurement-chain hypotheses of the catalog (besides channel_gain:<channel>); the rest are vehicle effects.
CHAIN = ("sensor_lowpass", "constant_q_processing")


def _is_chain(name):
    return name in CHAIN or name.startswith("channel_gain:")


def _is_parameter(name):
    return name.startswith("parameter:")


@pytest.fixture(scope="session")
def set_folder(tmp_path_factory):
    return tmp_path_factory.mktemp("hidden_causes")


@pytest.fixture(scope="session")
def diagnosed(set_folder):
    """Session cache: case id -> (Diagnosis, truth dict); each set generated and diagnosed once."""
    from linveh.workbench.diagnosis import diagnose
    cache = {}

    def get(case_id):
        if case_id not in cache:
            ms, truth, t_gen = harness.get_set(CASES[case_id], set_folder)
            t0 = time.perf_counter()
            d = diagnose(ms, progress=False)
            r = harness.summarize(CASES[case_id], d, CASES[case_id]["truth"], t_gen, time.perf_counter() - t0)
            print(f"\n{case_id}: selected {r['selected']}, verdict {r['verdict']}, "
                  f"fitted {[(x['param'], x['fitted'], x['true']) for x in r['fitted_vs_truth']]}, "
                  f"alternatives {[(a['hypothesis'], a['instead_of']) for a in r['alternatives']]}; "
                  f"generated {t_gen:.1f} s, diagnosed {r['t_diagnose_s']:.1f} s")
            cache[case_id] = (d, truth)
        return cache[case_id]

    return get


def _within(d, key, true, rel):
    fp = harness.fitted(d)
    assert key in fp, f"{key} not in final_params {sorted(fp)}\n{d.report()}"
    assert abs(fp[key] / true - 1.0) <= rel, f"{key}: fitted {fp[key]:.4g}, true {true:.4g}\n{d.report()}"


def test_masked_pair_both_selected_within_25_percent(diagnosed):
    d, _ = diagnosed("masked-pair")
    assert {"tire_envelopment", "suspension_friction"} <= set(d.selected), d.report()
    for key, true in CASES["masked-pair"]["truth"].items():
        _within(d, key, true, 0.25)
    assert d.verdict in ("explained", "partly explained"), d.report()


@pytest.mark.parametrize("case_id", ["k_tire-30pc", "c_susp-40pc-soft", "m_body-25pc"])
def test_parameter_error_is_named_not_blamed_on_an_effect(diagnosed, case_id):
    d, truth = diagnosed(case_id)
    (key, true), = CASES[case_id]["truth"].items()
    assert truth["true_params"], truth
    assert d.selected and d.selected[0] == key, d.report()
    _within(d, key, true, 0.10)
    effects = [h for h in d.selected if not _is_parameter(h)]
    assert effects == [], d.report()
    assert d.verdict == "explained", d.report()


def test_sensor_lowpass_is_never_a_vehicle_effect_explained(diagnosed):
    d, _ = diagnosed("sensor-lowpass-8hz")
    vehicle = [h for h in d.selected if not _is_chain(h) and not _is_parameter(h)]
    assert not (vehicle and d.verdict == "explained"), d.report()
    assert "sensor_lowpass" in d.selected or d.verdict == "not explained", d.report()
    if "sensor_lowpass" in d.selected:
        _within(d, "sensor_lowpass.corner_hz", 8.0, 0.25)


def test_channel_gain_is_found_on_its_channel(diagnosed):
    d, _ = diagnosed("channel-gain-bounce")
    assert d.selected and d.selected[0] == "channel_gain:bounce", d.report()
    _within(d, "channel_gain:bounce.gain", 1.25, 0.10)
    assert d.verdict == "explained", d.report()


@pytest.mark.parametrize("case_id", ["asymmetric-damper", "progressive-spring", "lift-off-soft"])
def test_outside_the_catalog_is_never_explained(diagnosed, case_id):
    d, truth = diagnosed(case_id)
    if case_id == "lift-off-soft":
        # the truth does leave the ground on this course
        assert max(r["separation_fraction"] for r in truth["records"].values()) > 0.01, truth["records"]
    assert not (d.selected and d.verdict == "explained"), d.report()
    assert d.verdict in ("nothing to explain", "partly explained", "not explained"), d.report()


def test_strong_bump_stops_first_and_no_spurious_patches(diagnosed):
    d, truth = diagnosed("bump-stops-strong")
    engaged = [r["bump_engaged_fraction"] for r in truth["records"].values()]
    assert min(engaged) > 0.3, truth["records"]          # engaged a large part of the time
    assert d.selected and d.selected[0] == "bump_stop", d.report()
    assert "suspension_friction" not in d.selected and "input_scale" not in d.selected, d.report()
    assert d.verdict in ("explained", "partly explained"), d.report()


def test_strong_bump_stop_values_within_25_percent(diagnosed):
    """The time-domain refit (linveh.workbench.timecheck) moves the Gaussian linearization's values to the truth."""
    d, _ = diagnosed("bump-stops-strong")
    assert d.time_check and d.time_check.get("refit"), d.report()
    _within(d, "bump_stop.gap_in", 0.08, 0.25)
    _within(d, "bump_stop.k_lb_in", 1500.0, 0.25)


def test_strong_bump_stops_time_domain_refit_is_recorded(diagnosed):
    """The refit lowers the time-domain score, its values are the final ones, its cost is in the JSON only."""
    d, _ = diagnosed("bump-stops-strong")
    tc = d.to_dict()["time_check"]
    rf = tc["refit"]
    assert rf["hypotheses"] == ["bump_stop"], rf
    assert rf["td_score_db"] < rf["td_score_start_db"], rf
    assert d.final_error == pytest.approx(rf["td_score_db"], rel=1e-9)
    fp = harness.fitted(d)
    for key, v in rf["params"].items():
        assert fp[key] == pytest.approx(v, rel=1e-5), (key, fp, rf)
    assert rf["time_s"] > 0 and rf["n_evaluations"] >= 1
    assert not re.search(r"\d\s*s\b", tc["summary"]), tc["summary"]      # no time in the words


@pytest.mark.parametrize("case_id", [
    "null-ride-2pc",
    "null-ride-5pc",
    "null-rms-2pc", "null-rms-5pc"])
def test_null_sets_have_nothing_to_explain(diagnosed, case_id):
    d, _ = diagnosed(case_id)
    assert d.selected == [], d.report()
    assert d.verdict == "nothing to explain", d.report()


def test_tie_is_stated_and_its_separating_measurement_resolves_it(diagnosed, set_folder):
    from linveh.workbench.diagnosis import diagnose
    d, _ = diagnosed("tie-rms")
    assert d.alternatives, d.report()
    alt = d.alternatives[0]
    sep = alt["separating_measurement"]
    assert sep is not None and sep["ratio"] > 1.0, alt
    pair = {alt["hypothesis"], alt["instead_of"]}
    assert "hitch_coupling" in pair, alt                  # the truth is one of the two
    text = d.report()
    assert alt["hypothesis"] in text and "ambiguous" in text.lower() and "measure next" in text.lower(), text
    # add the measurement, made with the same truth, and diagnose again
    ms2, _, _ = harness.get_set(CASES["tie-rms"], set_folder, extra_runs=[harness.run_for(sep)], suffix="+sep")
    d2 = diagnose(ms2, progress=False)
    assert d2.selected and d2.selected[0] == "hitch_coupling", d2.report()
    still = [a for a in d2.alternatives if {a["hypothesis"], a["instead_of"]} == pair]
    assert still == [], d2.report()
    _within(d2, "hitch_coupling.transfer", 1.2, 0.25)
