"""Tests of linveh.shake: sine-test simulation, shake CSV, amplitude diagnostics, plots."""

import math

import numpy as np
import pytest

from linveh import models
from linveh.units import G_IN_S2
from linveh.data import seed_values as sv
from linveh.shake import (ShakeLevel, ShakeResult, parse_level, seed_test_sequence, shake_test,
                          linear_gains, run_sequence, diagnose_amplitude, plot_shake)
from linveh.shake.diagnostics import FRICTION, BUMP_STOP, LINEAR

F_QUICK = np.array([0.7, 1.0, 1.4, 1.8, 2.2, 2.8, 3.6, 5.0, 8.0, 12.0])


# ------------------------------------------------------------------ levels and sequences
def test_levels_displacement_with_1g_peak_ceiling():
    lev = parse_level("0.1in")
    assert lev.kind == "disp" and lev.label == "0.1in"
    f = np.array([0.5, 5.0, 30.0])
    a = lev.amplitude_in(f)
    # below the ceiling: half the p-p displacement
    assert a[0] == pytest.approx(0.05) and a[1] == pytest.approx(0.05)
    # above: 1 g peak, so amplitude = g / w^2
    assert a[2] == pytest.approx(G_IN_S2 / (2 * np.pi * 30.0) ** 2)
    assert lev.accel_g_peak(30.0) == pytest.approx(1.0)
    # the ceiling frequency for 0.1 in p-p: sqrt(g/0.05)/(2 pi)
    fc = math.sqrt(G_IN_S2 / 0.05) / (2 * math.pi)
    assert lev.accel_g_peak(fc * 0.999) < 1.0 and lev.accel_g_peak(fc * 1.001) == pytest.approx(1.0)


def test_levels_acceleration_peak_to_peak():
    lev = parse_level("0.3g")
    assert lev.kind == "accel"
    assert lev.accel_g_peak(np.array([1.0, 7.0])) == pytest.approx([0.15, 0.15])


def test_seed_sequences():
    st = sv.SHAKE_TESTS
    tr = seed_test_sequence("trailer")
    assert [l.value for l in tr.levels] == list(st["trailer_disp_pp_in"])
    assert tr.freqs_hz[0] == st["trailer_f_start_hz"] and np.all(np.diff(tr.freqs_hz) > 0)
    assert abs(tr.n_points - st["trailer_n_inputs"]) <= 5          # "90 different inputs"
    assert all(l.ceiling_g_peak == st["trailer_ceiling_g"] for l in tr.levels)
    tk = seed_test_sequence("truck")
    assert tk.inputs == st["truck_inputs"] and [l.value for l in tk.levels] == list(st["truck_accel_pp_g"])
    assert all(l.kind == "accel" for l in tk.levels)
    with pytest.raises(ValueError, match="vehicle"):
        seed_test_sequence("bicycle")


# ------------------------------------------------------------------ linear equality
def test_trailer_simulated_equals_frequency_response():
    seq = seed_test_sequence("trailer")
    levels = ["0.1in", "1.2in"]
    lin = shake_test("trailer", seq.freqs_hz, levels)
    sim = shake_test("trailer", seq.freqs_hz, levels, method="simulate", lift_off=False)
    assert lin.meta["method"] == "frequency response" and sim.meta["method"] == "sine simulation"
    assert np.array_equal(lin.channel, sim.channel) and np.array_equal(lin.freq_hz, sim.freq_hz)
    err = np.abs(sim.gain / lin.gain - 1)
    assert err.max() < 0.005, err.max()                 # the 0.5 %
    dph = (sim.phase_deg - lin.phase_deg + 180) % 360 - 180
    assert np.abs(dph).max() < 0.5
    # linear: the gain does not depend on the level, and at low frequency the body follows the shaker
    b = lin.select(channel="bounce")
    g01 = b.select(level="0.1in").gain
    assert np.allclose(g01, b.select(level="1.2in").gain)
    assert g01[0] == pytest.approx(1.0, abs=0.1)
    # pitch of the trailer = bounce / 180 in
    assert np.allclose(lin.select(channel="pitch").gain * 180.0 / G_IN_S2, lin.select(channel="bounce").gain)


def test_truck_simulated_equals_frequency_response_and_input_names():
    f = np.array([1.2, 1.8, 7.5])
    lin = shake_test("truck", f, ["0.3g"], input=["rf", "rr"])
    sim = shake_test("truck", f, ["0.3g"], input=["rf", "rr"], method="simulate", lift_off=False,
                     fit_min_s=1.0)
    assert np.abs(sim.gain / lin.gain - 1).max() < 0.005
    assert lin.inputs() == ["rf", "rr"] and lin.channels() == ["bounce", "pitch", "roll"]
    # rf -> linveh tire fr; the linveh spelling is accepted too
    alt = shake_test("truck", f, ["0.3g"], input="fr")
    assert np.allclose(alt.gain, lin.select(input="rf").gain) and alt.inputs() == ["rf"]
    # left-right symmetry: the left front input gives the same roll gain magnitude as the right front
    lf = shake_test("truck", f, ["0.3g"], input="lf")
    assert np.allclose(lf.select(channel="roll").gain, lin.select(input="rf", channel="roll").gain)


def test_statespace_model_and_duck_typed_hook():
    sys = models.model("trailer")
    a = shake_test("trailer", F_QUICK, ["0.5in"], model=sys)
    b = shake_test("trailer", F_QUICK, ["0.5in"])
    assert np.allclose(a.gain, b.gain)
    with pytest.raises(ValueError, match="StateSpace"):
        shake_test("trailer", F_QUICK, ["0.5in"], model=sys, susp_friction_lb=10.0)

    class Effect:
        def shake_gains(self, freqs_hz, levels, input):
            return linear_gains("trailer", freqs_hz, levels, input)

    c = shake_test("trailer", F_QUICK, ["0.5in"], model=Effect())
    assert np.allclose(c.gain, b.gain)


def test_workbench_model_hook_and_simulation():
    from linveh.workbench.model import VehicleModel
    f = np.array([1.4, 2.2, 5.0])
    lin = shake_test("trailer", f, ["0.1in"], model=VehicleModel("trailer"))
    assert lin.meta["method"] == "model.shake_gains"
    assert np.allclose(lin.gain, shake_test("trailer", f, ["0.1in"]).gain, rtol=1e-9)
    vm = VehicleModel("trailer").with_effect("suspension_friction", friction_lb=25.0)
    df = shake_test("trailer", f, ["0.1in", "1.2in"], model=vm, channels=["bounce"])       # describing function
    sim = shake_test("trailer", f, ["0.1in", "1.2in"], model=vm, method="simulate", channels=["bounce"])
    assert sim.meta["method"] == "sine simulation" and sim.meta["susp_friction_lb"] == 25.0
    # describing-function linearization vs true friction simulation: same fundamental within 5 %
    assert np.abs(df.gain / sim.gain - 1).max() < 0.05


# ------------------------------------------------------------------ nonlinear behaviour and flags
@pytest.fixture(scope="module")
def trailer_friction():
    return shake_test("trailer", F_QUICK, ["0.1in", "0.5in", "1.2in"], susp_friction_lb=25.0)


def _peak(res, level, channel="bounce"):
    from linveh.shake.diagnostics import resonances
    return [r for r in resonances(res) if r["level"] == level and r["channel"] == channel][0]["peak_freq_hz"]


def test_friction_reproduces_the_seed_trend(trailer_friction):
    st = models.structure("trailer")
    lin = shake_test("trailer", np.geomspace(0.5, 15, 400), ["1in"])
    f_lin = _peak(lin, "1in")
    f_tire_only = math.sqrt(st.k_tire[0] / (st.M[0, 0] + st.M[1, 1])) / (2 * math.pi)   # suspension locked
    f_small, f_mid, f_large = (_peak(trailer_friction, l) for l in ("0.1in", "0.5in", "1.2in"))
    assert f_lin < f_large < f_mid < f_small < f_tire_only
    assert abs(f_large - f_lin) < 0.1 * f_lin            # large amplitude: close to the linear model
    assert abs(f_small - f_lin) > 0.2 * f_lin            # small amplitude: far from it
    d = diagnose_amplitude(trailer_friction, "trailer")
    assert d.flag == FRICTION
    assert not d.homogeneous
    c = [r["c_susp_lb_s_in"] for r in d.refit_rows]
    assert c[0] > c[-1]
    assert "friction-like" in d.report()


def test_bump_stop_flagged_hardening():
    res = shake_test("trailer", F_QUICK, ["0.1in", "1.2in"], bump_stop=dict(gap_in=0.3, k_lb_in=1500.0))
    d = diagnose_amplitude(res, "trailer")
    assert d.flag == BUMP_STOP, d.report()
    k = [r["k_susp_lb_in"] for r in d.refit_rows]
    assert k[-1] > 1.1 * k[0]
    # the small level never reaches the 0.3 in gap: it refits to the nominal stiffness
    assert k[0] == pytest.approx(sv.TABLE_D3["k_susp"], rel=0.02)


def test_linear_flagged_linear():
    seq = seed_test_sequence("trailer")
    d = diagnose_amplitude(run_sequence(seq), "trailer")
    assert d.flag == LINEAR and d.homogeneous
    for r in d.refit_rows:
        assert r["k_susp_lb_in"] == pytest.approx(sv.TABLE_D3["k_susp"], rel=1e-3)
        assert r["c_susp_lb_s_in"] == pytest.approx(sv.TABLE_D3["c_susp"], rel=1e-3)
    dt = diagnose_amplitude(run_sequence(seed_test_sequence("truck")), "truck")
    assert dt.flag == LINEAR


def test_homogeneity_uses_repeats(tmp_path):
    lin = shake_test("trailer", F_QUICK, ["0.1in", "1.2in"])
    rng = np.random.default_rng(1)
    noisy = ShakeResult.concat([lin, lin])
    noisy.gain = noisy.gain * np.exp(0.02 * rng.standard_normal(len(noisy)))
    d = diagnose_amplitude(noisy, "trailer")
    assert d.sigma_within == pytest.approx(0.02, rel=0.3)
    assert d.homogeneous and d.flag == LINEAR


# ------------------------------------------------------------------ CSV
def test_csv_roundtrip(tmp_path, trailer_friction):
    p = trailer_friction.to_csv(tmp_path / "s.csv")
    with pytest.raises(FileExistsError):
        trailer_friction.to_csv(p)
    back = ShakeResult.from_csv(p)
    assert back.levels() == ["0.1in", "0.5in", "1.2in"]
    assert np.array_equal(back.gain, trailer_friction.gain)
    assert np.array_equal(back.phase_deg, trailer_friction.phase_deg)
    header = p.read_text().splitlines()[0]
    assert header == "level,input,freq_hz,input_disp_pp_in,channel,gain,phase_deg"


def test_csv_without_phase_and_with_truck_inputs(tmp_path):
    p = tmp_path / "m.csv"
    p.write_text("level,input,freq_hz,input_disp_pp_in,channel,gain\n"
                 "0.1g,rf,2.0,0.0245,bounce,0.5\n0.1g,rr,2.0,0.0245,roll,0.02\n")
    r = ShakeResult.from_csv(p)
    assert np.isnan(r.phase_deg).all() and r.inputs() == ["rf", "rr"]


@pytest.mark.parametrize("text, where", [
    ("level,input,freq_hz,channel,gain\n0.1in,tire,1,bounce,1\n", "row 1 (header): missing column(s) input_disp_pp_in"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,bounce,1\n0.1in,tire,abc,0.1,bounce,1\n",
     "row 3, column freq_hz: 'abc' is not a number"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,bounce,-1\n", "row 2, column gain"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,yaw,1\n", "row 2, column channel"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,left,1,0.1,bounce,1\n", "row 2, column input"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain,phase_deg\n0.1in,tire,1,0.1,bounce,1,x\n",
     "row 2, column phase_deg"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain,notes\n0.1in,tire,1,0.1,bounce,1,a\n", "unknown column"),
    ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1\n", "row 2: 4 cells"),
])
def test_csv_errors_name_file_row_column(tmp_path, text, where):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError) as e:
        ShakeResult.from_csv(p)
    assert str(p) in str(e.value) and where in str(e.value)


# ------------------------------------------------------------------ bad input
def test_bad_arguments():
    with pytest.raises(ValueError, match="freqs_hz"):
        shake_test("trailer", [0.0, 1.0], ["0.1in"])
    with pytest.raises(ValueError, match="freqs_hz"):
        shake_test("trailer", [-1.0], ["0.1in"])
    with pytest.raises(ValueError, match="freqs_hz"):
        shake_test("trailer", [], ["0.1in"])
    with pytest.raises(ValueError, match="levels"):
        shake_test("trailer", [1.0], [])
    with pytest.raises(ValueError, match="level"):
        shake_test("trailer", [1.0], ["0.1 furlong"])
    with pytest.raises(ValueError, match="input"):
        shake_test("trailer", [1.0], ["0.1in"], input="rf")
    with pytest.raises(ValueError, match="channels"):
        shake_test("trailer", [1.0], ["0.1in"], channels=["roll"])
    with pytest.raises(ValueError, match="susp_k_stick"):
        shake_test("trailer", [1.0], ["0.1in"], susp_k_stick=1e4)
    with pytest.raises(ValueError, match="method"):
        shake_test("trailer", [1.0], ["0.1in"], method="guess")
    with pytest.raises(ValueError, match="ShakeLevel value"):
        ShakeLevel("disp", -0.1)
    with pytest.raises(ValueError, match="at least 2 levels"):
        diagnose_amplitude(shake_test("trailer", F_QUICK, ["0.1in"]), "trailer")


# ------------------------------------------------------------------ plots
def test_plot_shake(tmp_path, trailer_friction):
    p = trailer_friction.to_csv(tmp_path / "m.csv")
    fig = plot_shake(p, model="linear", vehicle="trailer")
    axes = fig.get_axes()
    assert len(axes) == 2 * 3                       # magnitude + phase for bounce, pitch, wheel
    assert axes[0].get_xscale() == "log" and axes[0].get_yscale() == "log"
    assert "Hz" in axes[3].get_xlabel() and "g/g" in axes[0].get_ylabel()     # row 2 = phase
    fig2 = trailer_friction.plot(model={"linear": shake_test("trailer", F_QUICK, ["0.1in"])}, channels=["bounce"])
    assert len(fig2.get_axes()) == 2
    with pytest.raises(ValueError, match="channels"):
        plot_shake(trailer_friction, channels=["roll"])


def test_resonance_refinement_on_the_coarse_seed_grid():
    from linveh.shake.diagnostics import resonances
    dense = shake_test("trailer", np.geomspace(0.5, 15, 2000), ["1in"], channels=["bounce"])
    coarse = shake_test("trailer", seed_test_sequence("trailer").freqs_hz, ["1in"], channels=["bounce"])
    fd, fc = resonances(dense)[0], resonances(coarse)[0]
    assert fc["peak_freq_hz"] == pytest.approx(fd["peak_freq_hz"], rel=0.01)
    assert fc["peak_gain"] == pytest.approx(fd["peak_gain"], rel=0.01)
    assert not fc["at_edge"]
