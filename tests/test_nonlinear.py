"""Tests of linveh.nonlinear: soil parameters, PWA core, simulate, bad input."""

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from linveh.data import seed_values as sv
from linveh.models import structure
from linveh.nonlinear import simulate, run, SoilParams, table_2_check, SimulationError
from linveh.nonlinear.inputs import road_inputs, lag
from linveh.units import mph_to_ft_s


def _rms(x):
    return float(np.sqrt(np.mean(np.asarray(x) ** 2)))


def test_table_2_soil_parameters_from_formulas():
    # m_e, C_s from Table B-3 constants: within 3 % of Table 2; P, R as documented
    for r in table_2_check():
        assert abs(r["ratio"] - 1) < 0.03, r


def test_soil_params_validation():
    with pytest.raises(ValueError, match="R >= P"):
        SoilParams(m_e=0.007, c_s=29, P=715, R=500, rt_in=14.1)
    with pytest.raises(ValueError, match="m_e"):
        SoilParams(m_e=-1, c_s=29, P=715, R=35000, rt_in=14.1)


def test_lag_exact_for_linear_input():
    # ramp through p' = w (y - p): steady lag w.r.t. the ramp is slope / w
    t = np.arange(0, 0.2, 0.001)
    p, pd = lag(t, 3.0 * t, 200.0, p0=-3.0 / 200.0)
    assert np.allclose(p, 3.0 * t - 3.0 / 200.0, atol=1e-12)
    assert np.allclose(pd, 3.0, atol=1e-9)


def test_static_sinkage_is_W_over_P_and_stays():
    st = structure("trailer")
    soil = SoilParams.from_seed("trailer")
    t = np.arange(0, 1.0 + 1e-9, 0.001)
    z = np.zeros((1, t.size))
    d = run(st, t, z, z, soil=soil, speed_mph=3.0)
    W = st.static_tire_load_lb[0]
    assert d.soil_sinkage_in[0, 0] == pytest.approx(W / soil.P, rel=1e-9)
    assert np.allclose(d.soil_sinkage_in[0], W / soil.P, rtol=1e-9)
    assert np.abs(d.outputs["bounce"]).max() < 1e-9


def test_residual_rut_after_the_wheel_leaves():
    # a 3 in drop makes the trailer wheel leave the soil: the soil springs back to
    # Y_max (1 - P/R) (Table E-2 YRES) while the memory decays
    st = structure("trailer")
    soil = SoilParams.from_seed("trailer")
    t = np.arange(0, 0.4 + 1e-9, 0.001)
    y = np.where(t < 0.1, 0.0, -3.0)[None, :]
    zr, vr = lag(t, y)
    d = run(st, t, zr, vr, soil=soil, speed_mph=3.0)
    sep = d.separated[0]
    assert sep.any(), "the drop must separate the tire"
    i = np.flatnonzero(sep)[0] + 30            # 30 ms after lift-off
    assert sep[i]
    s, m = d.soil_sinkage_in[0, i], d.ymax_in[0, i]
    assert s == pytest.approx(m * (1 - soil.P / soil.R), rel=0.02)
    assert d.residual_in[0, i] == pytest.approx(s, rel=0.02)
    assert np.all(d.tire_force_lb[0][sep] == 0.0)


def test_separation_occurs_and_is_counted_when_roughness_is_raised():
    lo = simulate("trailer", 3.0, sv.C_SIMULATION["hard"], duration_s=4.0, discard_s=1.0, seed=3)
    hi = simulate("trailer", 6.0, 10 * sv.C_SIMULATION["soft"], duration_s=2.5, discard_s=0.5, seed=3)
    assert lo.separation_fraction["tire"] == 0.0
    assert 0.0 < hi.separation_fraction["tire"] < 1.0
    f = hi.sim.tire_force_lb[0]
    assert f.min() >= 0.0
    assert np.all(f[hi.sim.separated[0]] == 0.0)


def test_soil_lowers_rms_table_6_direction():
    kw = dict(duration_s=12.0, discard_s=2.0, seed=7)
    rigid = simulate("trailer", 3.0, sv.C_SIMULATION["soft"], soil=None, **kw).rms()
    soft = simulate("trailer", 3.0, sv.C_SIMULATION["soft"], soil="seed", **kw).rms()
    for ch in ("bounce", "pitch", "wheel"):
        assert soft[ch] < rigid[ch], ch


def test_truck_rear_soil_runs_on_front_memory():
    r = simulate("truck", 3.0, sv.C_SIMULATION["soft"], soil="seed", duration_s=4.0, discard_s=1.0,
                 seed=2)
    sim = r.sim
    st = structure("truck")
    # rear 'old' input equals the front Y_max delayed by wheelbase / V
    tau = 112.0 / (mph_to_ft_s(3.0) * 12)
    t = sim.t_s
    k = np.searchsorted(t, 3.5)
    front = np.interp(t[k] - tau, t, sim.ymax_in[0])
    assert sim.old_in[0, k] == pytest.approx(front, rel=1e-6)
    # the rear memory never is below the compacted front's
    assert np.all(sim.ymax_in[2] >= sim.old_in[0] - 1e-9)
    assert set(r.rms()) == {"bounce", "pitch", "roll"}
    assert st.tire_x_in[2] == 112.0


def test_fast_matches_ivp_defaults():
    kw = dict(duration_s=1.5, discard_s=0.5, seed=5, soil="seed")
    a = simulate("trailer", 3.0, sv.C_SIMULATION["soft"], method="fast", **kw)
    b = simulate("trailer", 3.0, sv.C_SIMULATION["soft"], method="ivp", **kw)
    for i, ch in enumerate(a.output_labels):
        ya, yb = a.outputs[i], b.outputs[i]
        assert _rms(ya) == pytest.approx(_rms(yb), rel=0.01), ch
        assert np.abs(ya).max() == pytest.approx(np.abs(yb).max(), rel=0.05), ch


@pytest.mark.slow
def test_fast_matches_tight_reference():
    from linveh.nonlinear.nlsys import vehicle_nlsys
    st = structure("trailer")
    soil = SoilParams.from_seed("trailer")
    t = np.arange(0, 1.0 + 1e-9, 0.001)
    zr, vr, _ = road_inputs(st, 3.0, t, 4 * sv.C_SIMULATION["soft"], rng=np.random.default_rng(11))
    d = run(st, t, zr, vr, soil=soil, speed_mph=3.0)
    assert d.n_events > 0
    _assert_matches_tight_reference(st, t, np.vstack([zr, vr]), d, vehicle_nlsys(st, soil, 3.0), skip=200)


def _assert_matches_tight_reference(st, t, U, d, sysn, skip):
    """The fast run ``d`` against the nlsys under LSODA rtol 1e-8: RMS within 1 %, peaks within 5 %."""
    import control
    ref = control.input_output_response(sysn, t, U, X0=d.states[:, 0], solve_ivp_method="LSODA",
                                        solve_ivp_kwargs=dict(rtol=1e-8, atol=1e-10))
    for i, ch in enumerate(st.outputs):
        a, b = d.outputs[ch][skip:], ref.outputs[i][skip:]
        assert _rms(a) == pytest.approx(_rms(b), rel=0.01), ch
        assert np.abs(a).max() == pytest.approx(np.abs(b).max(), rel=0.05), ch


@pytest.mark.slow
@pytest.mark.parametrize("vehicle", ["trailer", "truck"])
def test_fast_matches_tight_reference_with_friction_and_bump_stops(vehicle):
    """The nlsys (smooth-blend) friction and bump stop against the exact hybrid core, on a road that
    makes the suspensions stick, slip and hit their stops."""
    from linveh.nonlinear.nlsys import vehicle_nlsys
    st = structure(vehicle)
    t = np.arange(0, 1.5 + 1e-9, 0.001)
    zr, vr, _ = road_inputs(st, 6.0, t, sv.C_SIMULATION["soft"], rng=np.random.default_rng(3))
    opts = dict(susp_friction_lb=30.0, bump_stop=dict(gap_in=0.15, k_lb_in=3000.0))
    d = run(st, t, zr, vr, **opts)
    assert d.n_events > 20
    assert np.any(np.abs(d.susp_defl_in) > 0.15)                   # the stops are hit
    _assert_matches_tight_reference(st, t, np.vstack([zr, vr]), d, vehicle_nlsys(st, **opts), skip=300)
    # and through simulate(method="ivp")
    r = simulate(vehicle, 6.0, sv.C_SIMULATION["soft"], duration_s=0.6, discard_s=0.1, seed=3,
                 method="ivp", **opts)
    assert np.all(np.isfinite(r.outputs))


@pytest.mark.slow
def test_rigid_low_roughness_rms_equals_linear_prediction():
    # no separation at low roughness: the nonlinear model is linear, and its RMS over a
    # long run equals the frequency-domain RMS of the same input (held-number spectrum
    # sinc² and the 200 rad/s lag included)
    from linveh.frequency import predict_rms
    V = mph_to_ft_s(3.0)
    C = sv.C_SIMULATION["hard"]
    r = simulate("trailer", 3.0, C, duration_s=305.0, discard_s=5.0, seed=21, dt_out=0.002)
    assert r.separation_fraction["tire"] == 0.0

    def filt(omega):
        f = omega * V
        return np.sinc(f * 0.01) / (1 + 1j * 2 * np.pi * f / 200.0)

    lin = predict_rms(C, 3.0, "trailer", band_hz=(0.01, 240.0), input_filter=filt)
    sim = r.rms()
    for ch in ("bounce", "pitch", "wheel"):
        # statistical error of an RMS over 300 s: a few per cent
        assert sim[ch] == pytest.approx(lin[ch], rel=0.06), ch


# ---------------------------------------------------------------------------------- bad input
def test_bad_inputs_raise_valueerror_naming_them():
    C = sv.C_SIMULATION["soft"]
    with pytest.raises(ValueError, match="speed"):
        simulate("trailer", 0.0, C)
    with pytest.raises(ValueError, match="speed"):
        simulate("trailer", -3.0, C)
    with pytest.raises(ValueError, match="duration_s"):
        simulate("trailer", 3.0, C, duration_s=5.0, discard_s=5.0)
    with pytest.raises(ValueError, match="soil"):
        simulate("trailer", 3.0, C, soil="clay")
    with pytest.raises(ValueError, match="method"):
        simulate("trailer", 3.0, C, method="euler")
    from linveh.terrain import seed_profile
    p = seed_profile("soft", "center")           # 300 ft = 68 s at 3 mph
    with pytest.raises(ValueError, match="surface.*covers"):
        simulate("trailer", 3.0, p, duration_s=80.0)
    bad = SimpleNamespace(z_ft=np.array([0.0, 0.1, np.nan, 0.2] * 200), spacing_ft=5 / 12,
                          name="user", x0_ft=0.0)
    with pytest.raises(ValueError, match="NaN"):
        simulate("trailer", 3.0, bad, duration_s=6.0, discard_s=1.0)


def test_unstable_simulation_raises_with_hint():
    st = structure("trailer")
    unstable = dataclasses.replace(st, c_susp=np.array([-400.0]))
    t = np.arange(0, 3.0, 0.001)
    z = np.zeros((1, t.size))
    z[0, 10:] = 0.5
    zr, vr = lag(t, z)
    with pytest.raises(SimulationError, match="hint"):
        run(st if False else unstable, t, zr, vr, lift_off=False)


def test_run_rejects_bad_arrays():
    st = structure("trailer")
    t = np.arange(0, 0.1, 0.001)
    z = np.zeros((1, t.size))
    with pytest.raises(ValueError, match="zr_in"):
        run(st, t, np.zeros((2, t.size)), z)
    zz = z.copy()
    zz[0, 3] = np.nan
    with pytest.raises(ValueError, match="vr_in"):
        run(st, t, z, zz)
    with pytest.raises(ValueError, match="dt_int"):
        run(st, t, z, z, dt_int=0.0007)


# ---------------------------------------------------------------------------------- shared core
def _trailer_inputs(dur=2.0, C=None, seed=4):
    st = structure("trailer")
    t = np.arange(0, dur + 1e-9, 0.001)
    zr, vr, _ = road_inputs(st, 3.0, t, C or sv.C_SIMULATION["hard"], rng=np.random.default_rng(seed))
    return st, t, zr, vr


def test_friction_zero_and_bump_stop_far_change_nothing():
    st, t, zr, vr = _trailer_inputs()
    base = run(st, t, zr, vr)
    fr = run(st, t, zr, vr, susp_friction_lb=[0.0], susp_k_stick=[1e4])
    bs = run(st, t, zr, vr, bump_stop=dict(gap_in=50.0, k_lb_in=1e4))
    for ch in base.outputs:
        assert np.allclose(fr.outputs[ch], base.outputs[ch], atol=1e-9 * (1 + np.abs(base.outputs[ch]).max()))
        assert np.allclose(bs.outputs[ch], base.outputs[ch], atol=1e-12)


def test_friction_that_sticks_is_a_parallel_spring():
    # a slider that never slips is the stick spring in parallel with the suspension
    st, t, zr, vr = _trailer_inputs()
    stuck = run(st, t, zr, vr, susp_friction_lb=[1e6], susp_k_stick=[200.0])
    stiff = run(dataclasses.replace(st, k_susp=st.k_susp + 200.0), t, zr, vr)
    assert stuck.n_events == 0
    assert np.allclose(stuck.outputs["bounce"], stiff.outputs["bounce"], rtol=1e-6, atol=1e-9)
    slips = run(st, t, 20 * zr, 20 * vr, susp_friction_lb=[5.0], susp_k_stick=[2000.0], lift_off=False)
    assert slips.n_events > 0


def test_bump_stop_limits_travel():
    st, t, zr, vr = _trailer_inputs(C=sv.C_SIMULATION["soft"])
    free = run(st, t, zr, vr)
    gap = 0.5 * np.abs(free.susp_defl_in).max()
    bs = run(st, t, zr, vr, bump_stop=dict(gap_in=gap, k_lb_in=5000.0))
    assert bs.n_events > 0
    assert np.abs(bs.susp_defl_in).max() < np.abs(free.susp_defl_in).max()


def test_constant_q_scan_of_white_noise_is_flat():
    from linveh.stats import constant_q_psd, constant_q_smooth
    fs = 100.0
    x = np.random.default_rng(0).standard_normal(400_000)
    s = constant_q_psd(x, fs, [1.0, 5.0, 20.0], q=10)
    assert np.allclose(s.psd, 2.0 / fs, rtol=0.08)
    f = np.linspace(0, 200, 200001)
    flat = constant_q_smooth(f, np.ones_like(f), [2.0, 10.0, 30.0], q=10)
    assert np.allclose(flat.psd, 1.0, rtol=0.01)


def test_truck_rear_memory_starts_at_the_front_static_memory():
    """Regression: the delayed-memory inputs were read from uninitialized memory at t = 0,
    so the static start (and every later sample) changed from run to run."""
    from linveh.models import structure
    from linveh.nonlinear.core import rear_pairs
    from linveh.nonlinear.simulate import resolve_soil
    st = structure("truck")
    sp = resolve_soil("truck", "seed")
    t = np.arange(301) * 0.001
    rng = np.random.default_rng(1)
    zr = np.cumsum(rng.standard_normal((4, t.size)), axis=1) * 1e-3
    vr = np.gradient(zr, t, axis=1)
    runs = [run(st, t, zr, vr, soil=sp, speed_mph=3.0) for _ in range(3)]
    pairs = rear_pairs(st)
    for sim in runs:
        for k, ir in enumerate(sorted(pairs)):
            # the rear wheel starts on soil compacted to the front wheel's static Y_max
            assert sim.old_in[k, 0] == pytest.approx(sim.ymax_in[pairs[ir], 0], abs=1e-12)
        np.testing.assert_array_equal(sim.states, runs[0].states)


@pytest.mark.slow
def test_truck_fast_matches_ivp_with_rear_memory():
    kw = dict(duration_s=2.6, discard_s=0.5, seed=5, soil="seed")
    a = simulate("truck", 3.0, sv.C_SIMULATION["soft"], method="fast", **kw)
    b = simulate("truck", 3.0, sv.C_SIMULATION["soft"], method="ivp", **kw)
    for i, ch in enumerate(a.output_labels):
        assert _rms(a.outputs[i]) == pytest.approx(_rms(b.outputs[i]), rel=0.01), ch
        assert np.abs(a.outputs[i]).max() == pytest.approx(np.abs(b.outputs[i]).max(), rel=0.05), ch


def test_result_statistics_use_the_shared_path():
    """resp.psd / apd / constant_q_psd: Parseval against the RMS, Gaussian reference, named errors."""
    import linveh
    resp = linveh.simulate("trailer", 3.0, 0.000014, duration_s=25.0, seed=3)
    rms = resp.rms()
    s = resp.psd("bounce")
    assert s.rms() == pytest.approx(rms["bounce"], rel=0.05)
    a = resp.apd("wheel")
    assert a.units == "g" and a.n == len(resp.time)
    assert np.sqrt(a.std ** 2 + a.mean ** 2) == pytest.approx(rms["wheel"], rel=1e-9)
    assert np.sum(a.density * np.diff(a.edges)) == pytest.approx(1.0)
    fc = np.array([1.0, 2.0, 5.0])
    cq = resp.constant_q_psd("bounce", fc)
    assert np.all(np.isfinite(np.asarray(cq.psd))) and np.all(np.asarray(cq.psd) > 0)
    with pytest.raises(ValueError, match="channel"):
        resp.psd("roll")
