"""Tests of linveh.effects: the catalog, identity at neutral values, composition, and each effect's physics."""

import math

import numpy as np
import pytest

from linveh.workbench import VehicleModel, catalog, get
from linveh.workbench import hypothesis, model as effects_base

HARD = {"name": "hard", "C_ft": 1.4e-5, "soil": None}
SOFT = {"name": "soft", "C_ft": 2.32e-4, "soil": "seed"}
F = np.geomspace(0.3, 40.0, 160)
KINDS = {"psd", "ride", "rms", "shake"}
BUILTIN = ("suspension_friction", "tire_envelopment", "lane_coherence", "input_scale", "bump_stop",
           "soil_compliance", "hitch_coupling", "constant_q_processing")


def _rel(a, b):
    return max(float(np.max(np.abs(a[c] - b[c]) / np.abs(b[c]))) for c in b)


def test_catalog_has_every_issue_effect():
    cat = catalog()
    for name in BUILTIN:
        assert name in cat and cat[name].name == name
    with pytest.raises(ValueError, match="unknown effect"):
        get("no_such_effect")


@pytest.mark.parametrize("name", BUILTIN)
def test_parameters_bounded_named_documented(name):
    e = get(name)()
    ps = e.params()
    assert len(ps) in (1, 2)
    for pname, p in ps.items():
        assert p.vary is True
        assert math.isfinite(p.min) and math.isfinite(p.max) and p.min < p.max
        assert p.min <= p.value <= p.max
        assert p.description
    assert set(e.reveals) <= KINDS and e.reveals
    assert set(e.vehicles) <= {"trailer", "truck"} and e.vehicles
    doc = __import__(type(e).__module__, fromlist=["x"]).__doc__
    assert "Source" in doc and "Revealed by" in doc and "Physics" in doc
    for lp in e.log_params:
        assert ps[lp].min > 0
    with pytest.raises(ValueError, match="outside its bounds"):
        e.check_values({next(iter(ps)): ps[next(iter(ps))].max + 1.0})
    with pytest.raises(ValueError, match="unknown parameter"):
        e.check_values({"nope": 1.0})


@pytest.mark.parametrize("name", [n for n in BUILTIN if get(n)().neutral() is not None])
def test_identity_at_neutral_values(name):
    e = get(name)()
    for veh in e.vehicles:
        base = VehicleModel(veh)
        m = base.with_effect(name, **e.neutral())
        for surf in (HARD, SOFT):
            assert _rel(m.predict_psd(surf, 3.0, F), base.predict_psd(surf, 3.0, F)) < 1e-9
        rows = {"level": ["a"] * 3, "input": [("tire" if veh == "trailer" else "rf")] * 3,
                "freq_hz": [1.5, 4.0, 9.0], "input_disp_pp_in": [0.2, 0.2, 0.2], "channel": ["bounce"] * 3}
        np.testing.assert_allclose(m.shake_gains(rows), base.shake_gains(rows), rtol=1e-9)


def test_shake_gains_match_linveh_shake_linear():
    from linveh.shake.simulate import linear_gains
    r = linear_gains("truck", [1.0, 2.0, 7.5], ["0.1in"], input="rf")
    g = VehicleModel("truck").shake_gains(r)
    np.testing.assert_allclose(g, r.gain, rtol=1e-9)


def test_composition_names_and_values():
    m = VehicleModel("truck").with_effect("suspension_friction", friction_lb=25.0) \
        .with_effect("lane_coherence", gamma=0.4)
    assert m.effect_names == ("suspension_friction", "lane_coherence")
    ps = m.parameters
    assert list(ps) == ["suspension_friction.friction_lb", "lane_coherence.gamma"]
    assert ps["lane_coherence.gamma"].value == 0.4
    m2 = m.with_values({"lane_coherence.gamma": -0.2})
    assert m2.parameters["lane_coherence.gamma"].value == -0.2 and m.parameters["lane_coherence.gamma"].value == 0.4
    assert m.without("lane_coherence").effect_names == ("suspension_friction",)
    with pytest.raises(ValueError, match="does not apply"):
        VehicleModel("trailer").with_effect("lane_coherence")
    with pytest.raises(ValueError, match="outside its bounds"):
        VehicleModel("trailer").with_effect("tire_envelopment", length_in=-1.0)
    with pytest.raises(ValueError, match="<effect>.<param>"):
        m.with_values({"gamma": 0.1})
    # composition of two input-path effects multiplies their gains: scale s and envelopment
    a = VehicleModel("trailer").with_effect("input_scale", C_scale=2.0).with_effect("tire_envelopment", length_in=6.0)
    b = VehicleModel("trailer").with_effect("tire_envelopment", length_in=6.0)
    pa, pb = a.predict_psd(HARD, 3.0, F), b.predict_psd(HARD, 3.0, F)
    for c in pb:
        np.testing.assert_allclose(pa[c], 2.0 * pb[c], rtol=1e-10)


def test_tire_envelopment_is_a_sinc_filter():
    L_in, V = 8.0, 3.0 * 5280 / 3600
    m = VehicleModel("trailer").with_effect("tire_envelopment", length_in=L_in)
    p, p0 = m.predict_psd(HARD, 3.0, F), VehicleModel("trailer").predict_psd(HARD, 3.0, F)
    g2 = np.sinc(F / V * L_in / 12.0) ** 2
    for c in p0:
        np.testing.assert_allclose(p[c], g2 * p0[c], rtol=1e-9, atol=1e-30)


def test_lane_coherence_table_A6():
    """Seed Table A-6: γ = +1 gives √2 on bounce RMS and no roll; γ = −1 the reverse (√2 roll, no bounce)."""
    from linveh.data.seed_values import TABLE_A6
    base = VehicleModel("truck").predict_rms(HARD, 3.0)
    for g in (1.0, -1.0):
        r = VehicleModel("truck").with_effect("lane_coherence", gamma=g).predict_rms(HARD, 3.0)
        roll_n, bounce_n = TABLE_A6[int(g)]
        assert r["roll"] / base["roll"] == pytest.approx(roll_n, abs=2e-3)
        assert r["bounce"] / base["bounce"] == pytest.approx(bounce_n, abs=2e-3)


def test_input_scale_and_exponent():
    m = VehicleModel("truck").with_effect("input_scale", C_scale=3.0, exponent_change=0.5)
    p, p0 = m.predict_psd(HARD, 6.0, F), VehicleModel("truck").predict_psd(HARD, 6.0, F)
    om = F / (6.0 * 5280 / 3600)
    for c in p0:
        np.testing.assert_allclose(p[c], 3.0 * (om / 0.2) ** -0.5 * p0[c], rtol=1e-9)


def test_friction_equivalent_damping_fixed_point():
    """At the fixed point c_eq = F·√(2/π)/σ_v with σ_v the predicted RMS suspension rate."""
    Fr = 40.0
    m = VehicleModel("trailer").with_effect("suspension_friction", friction_lb=Fr)
    _, info = m.predict_psd(HARD, 3.0, F, return_info=True)
    assert info["converged"]
    assert info["dc_lb_s_in"][0] == pytest.approx(Fr * math.sqrt(2 / math.pi) / info["susp_rate_rms_in_s"][0],
                                                  rel=1e-5)
    # amplitude dependence: relatively more damping on the smooth course than on the rough one
    _, info_s = m.predict_psd(SOFT, 3.0, F, return_info=True)
    assert info_s["dc_lb_s_in"][0] < info["dc_lb_s_in"][0]
    # shake: the describing function fades at large amplitude (gains -> linear)
    rows = lambda a: {"level": ["x"], "input": ["tire"], "freq_hz": [8.5], "input_disp_pp_in": [a],
                      "channel": ["wheel"]}
    g_lin = VehicleModel("trailer").shake_gains(rows(0.1))[0]
    small, large = m.shake_gains(rows(0.05))[0], m.shake_gains(rows(5.0))[0]
    assert abs(large - g_lin) < abs(small - g_lin)
    assert m.nonlinear_options() == {"susp_friction_lb": Fr}


def test_friction_sine_describing_function_is_the_first_harmonic_of_the_hysteresis_loop():
    """k_eq, c_eq against a direct Fourier analysis of the elasto-plastic force under x = X sin(ωt)."""
    from linveh.workbench.effects.suspension_friction import sine_describing_function
    F_lb, k, w = 30.0, 5000.0, 2 * np.pi * 2.0
    xy = F_lb / k
    n = 20000
    th = np.linspace(0, 4 * np.pi, 2 * n, endpoint=False)      # two cycles: the second is periodic
    for X in (0.5 * xy, 1.2 * xy, 3.0 * xy, 40.0 * xy):
        x = X * np.sin(th)
        e, f = 0.0, np.empty_like(x)
        for i in range(x.size):                                   # stick spring + slider, return mapping
            de = x[i] - (x[i - 1] if i else 0.0)
            e = np.clip(e + de, -xy, xy)
            f[i] = k * e
        th2, f2 = th[n:], f[n:]
        a1 = 2 * np.mean(f2 * np.sin(th2)) / X                    # in phase with x: stiffness
        b1 = 2 * np.mean(f2 * np.cos(th2)) / (X * w)              # in phase with x': damping
        k_eq, c_eq = sine_describing_function(F_lb, k, np.array([X]), np.array([w]))
        assert k_eq[0] == pytest.approx(a1, rel=2e-3, abs=1e-3 * k)
        assert c_eq[0] == pytest.approx(b1, rel=2e-3, abs=1e-6 * k / w)
    # large amplitude: the pure Coulomb limit 4F/(π ω X)
    k_eq, c_eq = sine_describing_function(F_lb, k, np.array([1e4 * xy]), np.array([w]))
    assert c_eq[0] == pytest.approx(4 * F_lb / (math.pi * w * 1e4 * xy), rel=1e-3)
    assert k_eq[0] < 1e-3 * k


def test_bump_stop_equivalent_stiffness():
    from scipy.special import erfc
    m = VehicleModel("trailer").with_effect("bump_stop", gap_in=0.2, k_lb_in=2000.0)
    _, info = m.predict_psd(SOFT, 3.0, F, return_info=True)
    sx = info["susp_rms_in"][0]
    assert info["dk_lb_in"][0] == pytest.approx(2000.0 * erfc(0.2 / (sx * math.sqrt(2))), rel=1e-9)
    # a sine smaller than the gap never touches the stop: linear gain
    rows = {"level": ["x"], "input": ["tire"], "freq_hz": [2.0], "input_disp_pp_in": [0.05], "channel": ["bounce"]}
    assert m.shake_gains(rows)[0] == pytest.approx(VehicleModel("trailer").shake_gains(rows)[0], rel=1e-12)
    assert m.nonlinear_options() == {"bump_stop": {"gap_in": 0.2, "k_lb_in": 2000.0}}


def test_soil_compliance():
    from linveh.workbench.model import seed_soil
    s = seed_soil("trailer")
    base = VehicleModel("trailer")
    # on the seed's soft surface the effect with the seed's P and C_s is the base model exactly
    m = base.with_effect("soil_compliance", k_lb_in=s["k_lb_in"], c_lb_s_in=s["c_lb_s_in"])
    assert _rel(m.predict_psd(SOFT, 3.0, F), base.predict_psd(SOFT, 3.0, F)) < 1e-12
    # a very stiff soil tends to the rigid surface; a soft one lowers the wheel response
    stiff = base.with_effect("soil_compliance", k_lb_in=50000.0, c_lb_s_in=0.0)
    r0, rs = base.predict_rms(HARD, 3.0), stiff.predict_rms(HARD, 3.0)
    assert abs(rs["bounce"] / r0["bounce"] - 1) < 0.03
    soft = base.with_effect("soil_compliance", k_lb_in=500.0, c_lb_s_in=30.0)
    assert soft.predict_rms(HARD, 3.0)["wheel"] < 0.8 * r0["wheel"]
    # the linearized soil structure: one extra coordinate per tire, static loads carry the soil mass
    st = effects_base.with_series_soil(base.structure(), 700.0, 29.0, 0.0073)
    assert st.n == base.structure().n + 1 and st.susp[-1] == "tire_tire"


def test_hitch_coupling_only_pitch():
    base = VehicleModel("trailer")
    p0 = base.predict_psd(HARD, 3.0, F)
    p1 = base.with_effect("hitch_coupling", transfer=1.0).predict_psd(HARD, 3.0, F)
    p2 = base.with_effect("hitch_coupling", transfer=2.0).predict_psd(HARD, 3.0, F)
    np.testing.assert_allclose(p1["bounce"], p0["bounce"], rtol=1e-12)
    np.testing.assert_allclose(p1["wheel"], p0["wheel"], rtol=1e-12)
    assert np.all(p1["pitch"] > p0["pitch"])
    np.testing.assert_allclose(p2["pitch"] - p0["pitch"], 4.0 * (p1["pitch"] - p0["pitch"]), rtol=1e-9)


def test_constant_q_processing():
    from linveh.stats import constant_q_smooth as shared
    m = VehicleModel("trailer").with_effect("constant_q_processing", q=10.0)
    base = VehicleModel("trailer")
    p, p0 = m.predict_psd(HARD, 3.0, F), base.predict_psd(HARD, 3.0, F)
    # same kernel as linveh.stats on the model's fine grid
    fg = np.geomspace(F.min() / 4, F.max() * 4, 1000)
    ref = shared(fg, base.predict_psd(HARD, 3.0, fg)["wheel"], f_centers=F, q=10.0).psd
    np.testing.assert_allclose(p["wheel"], ref, rtol=0.02)
    # smoothing lowers the wheel-hop peak and conserves power to a few per cent across the band
    k = np.argmax(p0["wheel"])
    assert p["wheel"][k] < p0["wheel"][k]
    assert np.trapezoid(p["wheel"], F) == pytest.approx(np.trapezoid(p0["wheel"], F), rel=0.05)
    # RMS values are not processed; ride runs are not processed when the caller says so
    assert m.predict_rms(HARD, 3.0) == base.predict_rms(HARD, 3.0)
    assert _rel(m.predict_psd(HARD, 3.0, F, run_kind="ride"), p0) < 1e-12


def test_custom_effect_example():
    import importlib.util
    from pathlib import Path
    path = Path(__file__).resolve().parent.parent / "examples" / "custom_effect.py"
    spec = importlib.util.spec_from_file_location("custom_effect_example", path)
    mod = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(mod)
        m = mod.main()
        assert "stiff_suspension" in catalog()
        assert "stiff_suspension.factor" in m.parameters
        base = VehicleModel("trailer")
        assert _rel(base.with_effect("stiff_suspension", factor=1.0).predict_psd(HARD, 3.0, F),
                    base.predict_psd(HARD, 3.0, F)) < 1e-12
    finally:
        hypothesis._REGISTRY.pop("stiff_suspension", None)     # keep the catalog of other tests clean


def test_bad_inputs():
    m = VehicleModel("trailer")
    with pytest.raises(ValueError, match="speed_mph"):
        m.predict_psd(HARD, -1.0, F)
    with pytest.raises(ValueError, match="C_ft"):
        m.predict_psd({"name": "x", "C_ft": -1.0}, 3.0, F)
    with pytest.raises(ValueError, match="surface soil"):
        m.predict_psd({"name": "x", "C_ft": 1e-5, "soil": "mud"}, 3.0, F)
    with pytest.raises(ValueError, match="channel"):
        m.shake_gains({"level": ["a"], "input": ["tire"], "freq_hz": [1.0], "input_disp_pp_in": [0.1],
                       "channel": ["roll"]})
    with pytest.raises(ValueError, match="vehicle"):
        VehicleModel("bus")


# --------------------------------------------------------------------------- predict_rms paths
RMS_CASES = [
    ("trailer", ()), ("truck", ()),
    ("trailer", (("suspension_friction", {"friction_lb": 75.0}),)),
    ("truck", (("suspension_friction", {"friction_lb": 225.0}),)),
    ("trailer", (("tire_envelopment", {"length_in": 27.0}),)),
    ("truck", (("lane_coherence", {"gamma": 0.5}), ("input_scale", {"C_scale": 0.5, "exponent_change": -0.5}))),
    ("truck", (("bump_stop", {"gap_in": 0.15, "k_lb_in": 2500.0}),)),
    ("trailer", (("soil_compliance", {"k_lb_in": 300.0, "c_lb_s_in": 75.0}),)),
]


@pytest.mark.parametrize("veh,effects", RMS_CASES)
def test_predict_rms_fast_path_equals_psd_path(veh, effects):
    """The fast frequency path of predict_rms equals the PSD path (200 points/decade) within 0.1 %
    at the seed's Table C-1 conditions, and both are within 0.1 % of a converged integral (4000 points/decade;
    measured: ≤ 0.04 %, the largest with stiff equivalent-linear elements)."""
    m = VehicleModel(veh, effects=effects)
    assert m._rms_fast_path_ok()
    fref = np.geomspace(0.318, 31.8, 8001)
    for surf, v in ((HARD, 3.0), (HARD, 6.0), (SOFT, 3.0)):
        new, old = m.predict_rms(surf, v), m._predict_rms_psd_path(surf, v)
        assert set(new) == set(old) == set(effects_base.CHANNELS[veh])
        ref = {c: math.sqrt(np.trapezoid(p, fref))
               for c, p in m.predict_psd(surf, v, fref, with_processing=False).items()}
        for c in old:
            assert new[c] == pytest.approx(old[c], rel=1e-3)
            assert new[c] == pytest.approx(ref[c], rel=1e-3)
            assert old[c] == pytest.approx(ref[c], rel=1e-3)


def test_predict_rms_fast_path_resolves_truck_lag_at_low_speed():
    """At 0.5 mph the truck's wheelbase-lag ripple (period V/wheelbase = 0.08 Hz) is finer than the
    200 points/decade log grid at the band's top; the fast path's lag-resolving grid converges."""
    m = VehicleModel("truck")
    from linveh.frequency import default_grid
    wb = float(np.ptp(m.structure().tire_x_in))
    f = default_grid(0.5, wheelbase_in=wb, points_per_decade=1600, points_per_lag_period=64)
    ref = {c: math.sqrt(np.trapezoid(p, f)) for c, p in m.predict_psd(HARD, 0.5, f).items()}
    new = m.predict_rms(HARD, 0.5)
    for c in ref:
        assert new[c] == pytest.approx(ref[c], rel=1e-3)


@pytest.mark.parametrize("veh", ["trailer", "truck"])
def test_predict_rms_base_model_is_frequency_predict_rms(veh):
    """Without effects, on a rigid surface, the workbench's RMS is linveh.frequency.predict_rms (Table D-5)."""
    from linveh.frequency import predict_rms
    for v in (3.0, 6.0):
        got = VehicleModel(veh).predict_rms(HARD, v)
        ref = predict_rms(HARD["C_ft"], v, vehicle=veh)
        assert set(got) == set(ref)
        for c in ref:
            assert got[c] == pytest.approx(ref[c], rel=1e-12)


def test_predict_rms_extra_psd_keeps_psd_path():
    """An extra_psd hook (hitch coupling) cannot be expressed as a mean square: the PSD path is used."""
    m = VehicleModel("trailer").with_effect("hitch_coupling", transfer=1.0)
    assert not m._rms_fast_path_ok()
    assert m.predict_rms(HARD, 3.0) == m._predict_rms_psd_path(HARD, 3.0)
    assert m.predict_rms(HARD, 3.0)["pitch"] > VehicleModel("trailer").predict_rms(HARD, 3.0)["pitch"]


def test_predict_rms_bad_input():
    m = VehicleModel("truck")
    with pytest.raises(ValueError, match="speed_mph"):
        m.predict_rms(HARD, 0.0)
    with pytest.raises(ValueError, match="band_hz"):
        m.predict_rms(HARD, 3.0, band_hz=(10.0, 1.0))
    with pytest.raises(ValueError, match="C_ft"):
        m.predict_rms({"name": "x", "C_ft": -1.0}, 3.0)


def test_surface_soil_with_an_unknown_key_is_refused_not_replaced_by_the_seed_soil():
    """``{"k_lb_inch": 5}`` (a typo) used to fall back silently on the seed soil (issue 11)."""
    from linveh.io import Surface
    with pytest.raises(ValueError, match=r"unknown keys \['k_lb_inch'\]"):
        VehicleModel("trailer").predict_rms(Surface("s", C_ft=2.32e-4, soil={"k_lb_inch": 5}), 3.0)
