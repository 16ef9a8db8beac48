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
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
               {"kind": "shake"}], noise=0.02, seed=11),
    # low noise: the footprint takes the truck's body channels > 60 dB below their peak at 30 Hz,
    # where white measurement noise of 1 % of the RMS would dominate the top bands
    dict(id="envelopment-truck", vehicle="truck", effect="tire_envelopment", params={"length_in": 6.0},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 6.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 4.5}], noise=0.02, seed=12),
    dict(id="coherence-truck", vehicle="truck", effect="lane_coherence", params={"gamma": 0.6},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 4.0},
               {"kind": "psd", "surface": "soft", "speed_mph": 3.0}], noise=0.03, seed=13),
    dict(id="scale-trailer", vehicle="trailer", effect="input_scale", params={"C_scale": 2.5, "exponent_change": 0.0},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 6.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 3.0}], noise=0.02, seed=14),
    # bump stops are revealed by shake levels (describing function; held out level by level);
    # on ride records with frequent stop contact the impacts add high-frequency power that a
    # Gaussian equivalent linearization cannot give (see linveh/workbench/effects/bump_stop.py)
    dict(id="bumpstop-trailer", vehicle="trailer", effect="bump_stop", params={"gap_in": 0.15, "k_lb_in": 3000.0},
         runs=[{"kind": "shake", "levels": ["0.1in", "0.3in", "0.5in"]}], noise=0.02, seed=15),
    dict(id="soil-trailer", vehicle="trailer", effect="soil_compliance", params={"k_lb_in": 600.0, "c_lb_s_in": 30.0},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}], noise=0.03, seed=16),
    dict(id="hitch-trailer", vehicle="trailer", effect="hitch_coupling", params={"transfer": 1.2},
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}], noise=0.02, seed=17),
    dict(id="constantq-trailer", vehicle="trailer", effect="constant_q_processing", params={"q": 4.0},
         runs=[{"kind": "psd", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}], noise=0.02, seed=18),
    # measured road: the seed's hard centre lane (5 in, 400 ft), records as long as the trace allows
    dict(id="envelopment-profile", vehicle="trailer", effect="tire_envelopment", params={"length_in": 8.0},
         runs=[{"kind": "ride", "surface": "course", "speed_mph": 3.0, "duration_s": 78.0},
               {"kind": "ride", "surface": "course", "speed_mph": 6.0, "duration_s": 37.0}],
         noise=0.005, seed=20, surfaces=[("hard", "center")]),
    # the truck on the measured left/right pair (its coherency measured, not assumed)
    dict(id="envelopment-truck-profile", vehicle="truck", effect="tire_envelopment", params={"length_in": 7.0},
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


@pytest.fixture(scope="session")
def set_folder(tmp_path_factory):
    return tmp_path_factory.mktemp("hidden_sets")


@pytest.mark.slow
@pytest.mark.parametrize("case", [
    pytest.param(c, marks=pytest.mark.xfail(strict=True, reason=_KNOWN_MISSES[c["id"]])) if c["id"] in _KNOWN_MISSES
    else c for c in CASES], ids=[c["id"] for c in CASES])
def test_hidden_effect(case, set_folder):
    from linveh.workbench.diagnosis import diagnose
    ms = get_set(case, set_folder)
    t0 = time.perf_counter()
    d = diagnose(ms, progress=False)
    el = time.perf_counter() - t0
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
