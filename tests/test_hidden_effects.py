"""Hidden-effect tests (workbench issue, item 6).

Measurement sets come from :func:`linveh.workbench.synthetic.make_set` (H7's truth generator:
time-domain simulation with ``linveh.nonlinear.core.run`` on random profiles, the
hidden effect implemented physically and independently of ``linveh.effects``).
The diagnosis is not told which effect is hidden; it must rank it first and
adding it must remove at least half of the baseline discrepancy (held-out
basis); a null set (noise only) must select nothing. Parameters, speeds,
vehicles and noise levels vary between cases. Generated sets are cached per
session in a temporary folder.

Limits found while building these cases (stated, not hidden): (1) white measurement
noise dominates the truck's top bands under a 6 in footprint; before the comparison
estimated each channel's noise floor above the analysis bands (linveh.workbench.comparison), 1 %
noise let input_scale's exponent win and the case needed 0.2 %; it now runs at 2 %.
(2) A bump stop hit often on a ride record adds impact harmonics above 15 Hz (+7 dB)
that no equivalent-linear model gives; the case reveals it with three shake levels.
(3) Measured-profile surfaces (the seed's traces, cases ``*-profile``): the model is
driven by the trace's own estimated spectrum, so even the null set has a baseline of
about 2 dB (the Welch estimate of one 400 ft trace against the response to that very
trace). On the soft centre lane the trailer leaves the ground (6 % of the time at
3 mph): a nonlinearity no frequency-domain candidate has, which defeats a hidden
footprint there; the cases use the hard centre lane, where the tire stays down.
"""

import time
from pathlib import Path

import pytest

CASES = [
    dict(id="friction-trailer", vehicle="trailer", effect="suspension_friction", params={"friction_lb": 30.0},
         # the linear model carries friction as its random-input equivalent damping (a Gaussian-velocity
         # linearization); against the time-domain truth's stick-slip that is an approximation, not noise
         # (the fit's own 95 % interval is ±2.5 %): 20 %
         tol={"friction_lb": (0.20, "rel")},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
               {"kind": "shake"}], noise=0.02, seed=11),
    # low noise: the footprint takes the truck's body channels > 60 dB below their peak at 30 Hz,
    # where white measurement noise of 1 % of the RMS would dominate the top bands
    dict(id="envelopment-truck", vehicle="truck", effect="tire_envelopment", params={"length_in": 6.0},
         tol={"length_in": (0.05, "rel")},           # twice the fit's 95 % interval: 2.8 %
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 6.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 4.5}], noise=0.02, seed=12),
    dict(id="coherence-truck", vehicle="truck", effect="lane_coherence", params={"gamma": 0.6},
         tol={"gamma": (0.05, "abs")},                # twice the interval (±0.025)
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 4.0},
               {"kind": "psd", "surface": "soft", "speed_mph": 3.0}], noise=0.03, seed=13),
    dict(id="scale-trailer", vehicle="trailer", effect="input_scale", params={"C_scale": 2.5, "exponent_change": 0.0},
         tol={"C_scale": (0.06, "rel"), "exponent_change": (0.012, "abs")},   # twice the intervals
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 6.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 3.0}], noise=0.02, seed=14),
    # bump stops are revealed by shake levels (describing function; held out level by level);
    # on ride records with frequent stop contact the impacts add high-frequency power that a
    # Gaussian equivalent linearization cannot give (see linveh/workbench/effects/bump_stop.py)
    dict(id="bumpstop-trailer", vehicle="trailer", effect="bump_stop", params={"gap_in": 0.15, "k_lb_in": 3000.0},
         # a sine-dwell describing function against the time-domain stop (impact harmonics): 25 %
         tol={"gap_in": (0.25, "rel"), "k_lb_in": (0.25, "rel")},
         runs=[{"kind": "shake", "levels": ["0.1in", "0.3in", "0.5in"]}], noise=0.02, seed=15),
    dict(id="soil-trailer", vehicle="trailer", effect="soil_compliance", params={"k_lb_in": 600.0, "c_lb_s_in": 30.0},
         tol={"k_lb_in": (0.15, "rel"), "c_lb_s_in": (0.15, "rel")},   # twice the intervals (±7.4 %, ±6.9 %)
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}], noise=0.03, seed=16),
    dict(id="hitch-trailer", vehicle="trailer", effect="hitch_coupling", params={"transfer": 1.2},
         tol={"transfer": (0.15, "rel")},             # twice the interval (±7 %)
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}], noise=0.02, seed=17),
    dict(id="constantq-trailer", vehicle="trailer", effect="constant_q_processing", params={"q": 4.0},
         # twice the interval is 5 %; the truth's constant-Q analyser is implemented apart from the effect's
         # band-averaging model, and the final model also takes m_wheel: 8 %
         tol={"q": (0.08, "rel")},
         runs=[{"kind": "psd", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}], noise=0.02, seed=18),
    # measured road: the seed's hard centre lane (5 in, 400 ft), records as long as the trace allows
    dict(id="envelopment-profile", vehicle="trailer", effect="tire_envelopment", params={"length_in": 8.0},
         tol={"length_in": (0.05, "rel")},           # twice the interval: 2.6 %
         runs=[{"kind": "ride", "surface": "course", "speed_mph": 3.0, "duration_s": 78.0},
               {"kind": "ride", "surface": "course", "speed_mph": 6.0, "duration_s": 37.0}],
         noise=0.005, seed=20, surfaces=[("hard", "center")]),
    # the truck on the measured left/right pair (its coherency measured, not assumed)
    dict(id="envelopment-truck-profile", vehicle="truck", effect="tire_envelopment", params={"length_in": 7.0},
         tol={"length_in": (0.05, "rel")},           # twice the interval: 3.3 %
         runs=[{"kind": "ride", "surface": "course", "speed_mph": 3.0, "duration_s": 78.0},
               {"kind": "psd", "surface": "course", "speed_mph": 6.0, "duration_s": 37.0}],
         noise=0.01, seed=3, surfaces=[("hard", "left"), ("hard", "right")]),
    dict(id="null-profile", vehicle="trailer", effect=None, params={},
         runs=[{"kind": "ride", "surface": "course", "speed_mph": 3.0, "duration_s": 78.0},
               {"kind": "ride", "surface": "course", "speed_mph": 6.0, "duration_s": 37.0}],
         noise=0.005, seed=21, surfaces=[("hard", "center")]),
    dict(id="null-trailer", vehicle="trailer", effect=None, params={},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
               {"kind": "shake"}], noise=0.03, seed=19),
]


def get_set(case, folder):
    """The case's measurement set, generated once and cached in ``folder``."""
    from linveh.io import load_measurements
    from linveh.workbench.synthetic import make_set
    path = Path(folder) / case["id"]
    if (path / "manifest.json").exists():
        return load_measurements(path)
    surfaces = None
    if "surfaces" in case:
        from linveh.terrain import seed_profile
        prs = tuple(seed_profile(*lane) for lane in case["surfaces"])
        surfaces = {"course": {"profile": prs[0] if len(prs) == 1 else prs}}
    make_set(case["vehicle"], case["effect"], params=case["params"], runs=case["runs"], noise=case["noise"],
             seed=case["seed"], path=path, surfaces=surfaces)
    return load_measurements(path)


#: Cases the engine of this version misses, with what was measured (kept as strict xfails, not weakened).
_KNOWN_MISSES = {}
#: Fitted values the engine of this version misses beyond the stated tolerance: (case, parameter) -> measured.
_KNOWN_VALUE_MISSES = {
    ("bumpstop-trailer", "k_lb_in"): (
        "stop stiffness fitted 5,005 lb/in against 3,000 (+67 %; the fit's own 95 % interval 4,937-5,073): the "
        "sine-dwell describing function of the stop does not hold the time-domain truth's impacts, and a stiffer "
        "stop with a larger gap (fitted 0.171 in against 0.15) gives nearly the same gains at the three levels"),
}


@pytest.fixture(scope="session")
def set_folder(tmp_path_factory):
    return tmp_path_factory.mktemp("hidden_sets")


_DIAGNOSES = {}


def get_diagnosis(case, folder):
    """The diagnosis of the case's set (computed once per session; its run time beside it)."""
    if case["id"] not in _DIAGNOSES:
        from linveh.workbench.diagnosis import diagnose
        ms = get_set(case, folder)
        t0 = time.perf_counter()
        d = diagnose(ms, progress=False)
        _DIAGNOSES[case["id"]] = (d, time.perf_counter() - t0)
    return _DIAGNOSES[case["id"]]


@pytest.mark.slow
@pytest.mark.parametrize("case", [
    pytest.param(c, marks=pytest.mark.xfail(strict=True, reason=_KNOWN_MISSES[c["id"]])) if c["id"] in _KNOWN_MISSES
    else c for c in CASES], ids=[c["id"] for c in CASES])
def test_hidden_effect(case, set_folder):
    d, el = get_diagnosis(case, set_folder)
    ranking = [r.effect for r in d.ranking]
    print(f"\n{case['id']}: baseline {d.baseline_error:.2f} dB, ranking "
          + ", ".join(f"{r.effect} {r.score:.2f} ({r.improvement:+.0%})" for r in d.ranking[:3])
          + f"; selected {d.selected}; {el:.1f} s")
    if case["effect"] is None:
        assert d.selected == [], d.report()
        return
    assert ranking[0] == case["effect"], d.report()
    top = d.ranking[0]
    assert top.improvement >= 0.5, d.report()
    assert d.selected and d.selected[0] == case["effect"], d.report()
    print("  true", case["params"], "fitted", {k: round(v, 4) for k, v in top.params.items()})


_VALUES = [(c, name) for c in CASES if c["effect"] is not None for name in c["params"]]


@pytest.mark.slow
@pytest.mark.parametrize("case, name", [
    pytest.param(c, n, marks=pytest.mark.xfail(strict=True, reason=_KNOWN_VALUE_MISSES[(c["id"], n)]))
    if (c["id"], n) in _KNOWN_VALUE_MISSES else (c, n) for c, n in _VALUES],
    ids=[f"{c['id']}-{n}" for c, n in _VALUES])
def test_hidden_effect_fitted_value(case, name, set_folder):
    """The hidden effect's fitted parameter (the top-ranked fit of it alone) against the truth, within the
    case's stated tolerance (``tol`` in :data:`CASES`): at least twice the fit's own 95 % interval as
    measured in this version (the measurement noise and record length: e.g. ±1.4 % for a 6 in footprint,
    ±0.025 for a coherence, ±7 % for a soil stiffness), rounded up; larger where the linear model
    approximates the truth's physics (friction, bump stop, constant-Q processing), as stated there."""
    d, _ = get_diagnosis(case, set_folder)
    top = d.ranking[0]
    assert top.effect == case["effect"], d.report()
    got, true = top.params[name], case["params"][name]
    tol, kind = case["tol"][name]
    err = abs(got - true) / abs(true) if kind == "rel" else abs(got - true)
    assert err <= tol, f"{case['id']}: {name} fitted {got:.4g} against {true:.4g} ({kind} error {err:.3g} > {tol})"
