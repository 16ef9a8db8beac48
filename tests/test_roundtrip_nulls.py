"""Round trip: a null set made by linveh itself (``simulate --into``, ``save_run``, ``make_set``)
comes back "nothing to explain" from the diagnosis (issue 19, item 1).

A random-road run records the road it was driven on: the generator, C and seed in the surface's
notes; for the seed's MIMIC generator (which loses short waves, through its held numbers and its
200 rad/s input lag) also the realized road as the surface's profile, so that the comparison uses
the input the run really had, not C·Ω⁻². Before this, the README's round trip (MIMIC, C only) was
diagnosed "NOT EXPLAINED" (one run) and "EXPLAINED: sensor_lowpass" (two runs).
"""

import json

import numpy as np
import pytest

from linveh.cli import main
from linveh.io import load_measurements, save_run
from linveh.nonlinear import simulate
from linveh.terrain.input_spectrum import ProfileSpectrum
from linveh.workbench.diagnosis import diagnose
from linveh.workbench.synthetic import make_set

C_HARD = 1.4e-5


def _verdict(folder):
    rep = diagnose(load_measurements(folder), progress=False)
    return rep.verdict, list(rep.selected)


@pytest.mark.slow
@pytest.mark.parametrize("generator", [None, "mimic"])
def test_readme_round_trip_is_clean(tmp_path, capsys, generator):
    d = tmp_path / "my-set"
    extra = [] if generator is None else ["--generator", generator]
    assert main(["simulate", "--speed", "3", "--C", "0.000014", "--seed", "1", "--into", str(d),
                 "--surface", "rough", *extra]) == 0
    m = json.loads((d / "manifest.json").read_text())
    road = m["surfaces"]["rough"]["notes"]["road"]
    assert road["generator"] == (generator or "spectral") and road["seed"] == 1
    assert road["roughness_C_ft"] == C_HARD
    # the default (spectral) road is C·Ω⁻² itself; the MIMIC road is written as the profile driven
    assert ("profile_csv" in m["surfaces"]["rough"]) == (generator == "mimic")
    verdict, selected = _verdict(d)
    assert verdict == "nothing to explain" and selected == []


def test_realized_road_is_the_stretch_under_the_wheels(tmp_path):
    """The written profile covers the record's time span at the run's speed (plus the wheelbase) and
    has the roughness the generator was asked for (its spectrum within Welch scatter of C·Ω⁻² in the
    long waves, where MIMIC's short-wave loss does not act)."""
    r = simulate("truck", 3.0, C_HARD, duration_s=40.0, seed=4, generator="mimic")
    save_run(r, tmp_path / "s", surface="rough", seed=4)
    ms = load_measurements(tmp_path / "s")
    left, right = ms.surfaces["rough"].profile
    V_ft_s = 3.0 * 5280 / 3600
    wheelbase_ft = (r.road_input["tire_x_in"].max() - r.road_input["tire_x_in"].min()) / 12
    span = float(r.time[-1] - r.time[0])
    assert left.length_ft == pytest.approx(V_ft_s * span + wheelbase_ft, abs=2 * left.spacing_ft + 0.05)
    assert not np.allclose(left.z_ft, right.z_ft)                 # two independent tracks
    sp = ProfileSpectrum((left, right))
    w = np.array([0.1, 0.2, 0.4])                                 # cycles/ft, 0.44-1.8 Hz at 3 mph
    ratio = sp.psd(w) * w ** 2 / C_HARD
    assert np.all((ratio > 0.4) & (ratio < 2.5)), ratio


@pytest.mark.slow
@pytest.mark.parametrize("generator", ["mimic", "spectral"])
def test_save_run_of_two_simulate_results_is_clean(tmp_path, generator):
    d = tmp_path / "s"
    for k, (V, dur) in enumerate([(3.0, 65.0), (3.0, 90.0)]):
        save_run(simulate("trailer", V, C_HARD, duration_s=dur, seed=k + 1, generator=generator), d,
                 surface="rough", seed=k + 1)
    ms = load_measurements(d)
    assert len(ms.surfaces) == (2 if generator == "mimic" else 1)   # a realized road is a surface of its own
    verdict, selected = _verdict(d)
    assert verdict == "nothing to explain" and selected == []


def test_realized_road_opt_out_keeps_C(tmp_path):
    r = simulate("trailer", 3.0, C_HARD, duration_s=8.0, seed=2, generator="mimic")
    save_run(r, tmp_path / "s", surface="rough", realized_road=False)
    m = json.loads((tmp_path / "s" / "manifest.json").read_text())
    assert m["surfaces"]["rough"] == {"roughness_C_ft": C_HARD}


def test_generators_do_not_share_a_C_surface(tmp_path):
    save_run(simulate("trailer", 3.0, C_HARD, duration_s=8.0, seed=2, generator="spectral"), tmp_path / "s",
             surface="rough")
    with pytest.raises(ValueError, match="another random-road generator"):
        save_run(simulate("trailer", 3.0, C_HARD, duration_s=8.0, seed=3, generator="random_profile",),
                 tmp_path / "s", surface="rough", realized_road=False)


@pytest.mark.slow
def test_make_set_null_set_is_clean(tmp_path):
    ms = make_set("trailer", runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
                                   {"kind": "ride", "surface": "hard", "speed_mph": 6.0}],
                  duration_s=60.0, seed=11)
    rep = diagnose(ms, progress=False)
    assert rep.verdict == "nothing to explain" and list(rep.selected) == []
