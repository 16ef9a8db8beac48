"""Truth generator: each hidden effect moves the data the way its physics says; null set ≈ model; timing.

Paired comparisons: the same seed gives the same road and noise, so the band-power
difference between an effect set and the null set is the effect alone (noise = 0).
"""

import math
import time

import numpy as np
import pytest

from linveh.workbench.comparison import band_powers, compare
from linveh.workbench import VehicleModel
from linveh.stats import third_octave_bands
from linveh.workbench.synthetic import DEFAULT_PARAMS, EFFECTS, make_set

BANDS = third_octave_bands(0.318, 31.8)
FC = BANDS[:, 1]
PSD_RUN = [{"kind": "psd", "surface": "hard", "speed_mph": 3.0, "duration_s": 40.0}]
SHAKE_RUN = [{"kind": "shake", "levels": ["0.05in", "0.5in"], "freqs_hz": [1.0, 2.0, 4.0, 6.0, 9.0]}]


def _db(ms_a, ms_b, ch, run=0):
    """Band-power change b vs a (dB) of one channel of a psd run."""
    a, b = ms_a.runs[run].data, ms_b.runs[run].data
    pa = band_powers(a.f_hz, a.channels[ch], BANDS[:, [0, 2]])
    pb = band_powers(b.f_hz, b.channels[ch], BANDS[:, [0, 2]])
    return 10 * np.log10(pb / pa)


@pytest.fixture(scope="module")
def null_trailer():
    return make_set("trailer", None, runs=PSD_RUN, noise=0.0, seed=5)


@pytest.fixture(scope="module")
def null_shake():
    return make_set("trailer", None, runs=SHAKE_RUN, noise=0.0, seed=5)


def test_input_scale_is_exactly_the_power_ratio(null_trailer):
    ms = make_set("trailer", "input_scale", {"C_scale": 2.0}, runs=PSD_RUN, noise=0.0, seed=5)
    for ch in ("bounce", "pitch", "wheel"):
        np.testing.assert_allclose(_db(null_trailer, ms, ch), 10 * math.log10(2.0), atol=0.02)


def test_input_scale_exponent_tilts_the_spectrum(null_trailer):
    ms = make_set("trailer", "input_scale", {"C_scale": 1.0, "exponent_change": 0.5}, runs=PSD_RUN,
                  noise=0.0, seed=5)
    d = _db(null_trailer, ms, "wheel")
    # steeper roughness spectrum (w = 2.5): more long-wavelength, less short-wavelength input
    assert d[FC < 1].mean() > d[FC > 10].mean() + 3.0


def test_tire_envelopment_lowers_high_bands_only(null_trailer):
    ms = make_set("trailer", "tire_envelopment", {"length_in": 8.0}, runs=PSD_RUN, noise=0.0, seed=5)
    for ch in ("bounce", "wheel"):
        d = _db(null_trailer, ms, ch)
        assert np.all(d[FC >= 10] < -5.0), d
        assert np.all(np.abs(d[FC <= 1.0]) < 0.5), d
        # a moving average over L at 3 mph (4.4 ft/s) = sinc(f L / V): -3.9 dB at 4 Hz for L = 8 in
        lam_ft = 4.4 / 4.0
        want = 20 * math.log10(abs(np.sinc((8.0 / 12.0) / lam_ft)))
        assert d[np.argmin(np.abs(FC - 3.98))] == pytest.approx(want, abs=1.0)


def test_suspension_friction_direction(null_trailer, null_shake):
    ms = make_set("trailer", "suspension_friction", {"friction_lb": 40.0}, runs=PSD_RUN, noise=0.0, seed=5)
    d = _db(null_trailer, ms, "bounce")
    # friction damps the body resonance (~2 Hz) and locks the suspension above it:
    # less bounce near the resonance, more above 3 Hz (more force transmitted)
    assert d[(FC > 1.2) & (FC < 2.6)].mean() < -1.0, d
    assert d[(FC > 3.5) & (FC < 8)].mean() > 2.0, d
    sh = make_set("trailer", "suspension_friction", {"friction_lb": 40.0}, runs=SHAKE_RUN, noise=0.0, seed=5)
    g0, g1 = null_shake.runs[0].data, sh.runs[0].data
    # linear truth: the gain does not depend on the level (amplitude)
    b0 = g0.select(channel="bounce")
    lo, hi = b0.select(level="0.05in"), b0.select(level="0.5in")
    np.testing.assert_allclose(lo.gain, hi.gain, rtol=1e-3)
    # friction: the small level sticks more, so its gain at 6 Hz (above resonance) is higher
    b1 = g1.select(channel="bounce")
    lo1, hi1 = b1.select(level="0.05in"), b1.select(level="0.5in")
    k = list(lo1.freq_hz).index(6.0)
    assert lo1.gain[k] > 1.15 * hi1.gain[k]
    assert lo1.gain[k] > 1.5 * lo.gain[k]


def test_bump_stop_raises_bounce_above_resonance(null_trailer):
    ms = make_set("trailer", "bump_stop", {"gap_in": 0.1, "k_lb_in": 2000.0}, runs=PSD_RUN, noise=0.0, seed=5)
    d = _db(null_trailer, ms, "bounce")
    assert d[(FC > 2.5) & (FC < 5)].mean() > 3.0, d
    ms_far = make_set("trailer", "bump_stop", {"gap_in": 3.0, "k_lb_in": 2000.0}, runs=PSD_RUN, noise=0.0, seed=5)
    np.testing.assert_allclose(_db(null_trailer, ms_far, "bounce"), 0.0, atol=1e-6)   # never reached


def test_soil_compliance_lowers_wheel_above_hop_region(null_trailer):
    ms = make_set("trailer", "soil_compliance", {"k_lb_in": 715.0, "c_lb_s_in": 29.0}, runs=PSD_RUN, noise=0.0,
                  seed=5)
    d = _db(null_trailer, ms, "wheel")
    assert d[(FC > 4) & (FC < 16)].mean() < -2.0, d
    assert d[FC < 1].mean() > 0.0, d            # the soft spring raises the lowest bands (seed, Section 6)


def test_hitch_coupling_changes_pitch_only(null_trailer):
    ms = make_set("trailer", "hitch_coupling", {"transfer": 1.0}, runs=PSD_RUN, noise=0.0, seed=5)
    np.testing.assert_allclose(_db(null_trailer, ms, "bounce"), 0.0, atol=1e-9)
    np.testing.assert_allclose(_db(null_trailer, ms, "wheel"), 0.0, atol=1e-9)
    d = _db(null_trailer, ms, "pitch")
    assert d[(FC > 0.8) & (FC < 2.5)].mean() > 2.0, d


def test_constant_q_processing_spreads_power(null_trailer):
    ms = make_set("trailer", "constant_q_processing", {"q": 3.0}, runs=PSD_RUN, noise=0.0, seed=5)
    assert ms.runs[0].data.f_hz.size != null_trailer.runs[0].data.f_hz.size    # a scan, not a Welch grid
    d = _db(null_trailer, ms, "bounce")
    # a broad (Q = 3) analyser leaks power from the body resonance into the low bands
    assert d[FC < 0.7].mean() > 3.0, d
    # and keeps the band powers near the resonance
    assert np.all(np.abs(d[(FC > 1.5) & (FC < 3.2)]) < 1.5), d


def test_lane_coherence_truck_roll_down_bounce_up():
    runs = [{"kind": "psd", "surface": "hard", "speed_mph": 3.0, "duration_s": 30.0}]
    a = make_set("truck", None, runs=runs, noise=0.0, seed=2)
    b = make_set("truck", "lane_coherence", {"gamma": 0.8}, runs=runs, noise=0.0, seed=2)
    d_roll, d_bounce = _db(a, b, "roll"), _db(a, b, "bounce")
    assert d_roll.mean() < -3.0, d_roll          # (1 - γ) on the difference input
    assert d_bounce[FC < 3].mean() > 1.0, d_bounce   # (1 + γ) on the mean input


def test_effect_validation():
    with pytest.raises(ValueError, match="lane_coherence"):
        make_set("trailer", "lane_coherence", runs=PSD_RUN)
    with pytest.raises(ValueError, match="hitch_coupling"):
        make_set("truck", "hitch_coupling", runs=PSD_RUN)
    with pytest.raises(ValueError, match="unknown parameter"):
        make_set("trailer", "tire_envelopment", {"length_ft": 1.0}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="effect"):
        make_set("trailer", "magic", runs=PSD_RUN)
    assert set(DEFAULT_PARAMS) == set(EFFECTS)


def test_null_set_matches_the_model_and_round_trips(tmp_path):
    from linveh.io import load_measurements
    t0 = time.perf_counter()
    ms = make_set("trailer", None, noise=0.02, seed=11, path=tmp_path / "null")
    t_gen = time.perf_counter() - t0
    print(f"\ndefault 4-run trailer set: {t_gen:.2f} s ({ms.truth['timings_s']})")
    loaded = load_measurements(tmp_path / "null")
    assert [r.kind for r in loaded.runs] == ["ride", "psd", "rms", "shake"]
    assert "hidden" in loaded.notes and "suspension" not in (tmp_path / "null" / "manifest.json").read_text()
    t0 = time.perf_counter()
    c = compare(loaded, VehicleModel("trailer"))
    t_cmp = time.perf_counter() - t0
    print(f"compare(): {t_cmp:.3f} s; overall {c.overall:.3f} dB; runs {c.run_rms_db}")
    # finite records (100 s): low bands scatter ~1-2 dB, high bands ~0.3 dB; shake and rms tight
    assert c.overall < 1.5
    assert c.run_rms_db["shake"] < 0.3
    assert c.run_rms_db["rms"] < 1.0
    hi = [x["error_db"] for x in c.cells if x["kind"] in ("ride", "psd") and x["band_hz"] > 3]
    assert abs(np.mean(hi)) < 0.3
    assert t_gen < 60.0 and t_cmp < 5.0


def test_same_seed_same_set():
    a = make_set("trailer", None, runs=PSD_RUN, noise=0.02, seed=9)
    b = make_set("trailer", None, runs=PSD_RUN, noise=0.02, seed=9)
    np.testing.assert_array_equal(a.runs[0].data.channels["wheel"], b.runs[0].data.channels["wheel"])


@pytest.mark.parametrize("vehicle,effect,params", [
    ("trailer", "input_scale", {"C_scale": 2.0}),
    ("trailer", "tire_envelopment", {"length_in": 6.0}),
    ("trailer", "soil_compliance", {"k_lb_in": 715.0, "c_lb_s_in": 29.0}),
    ("trailer", "constant_q_processing", {"q": 10.0}),
    ("truck", "lane_coherence", {"gamma": 0.6}),
])
def test_catalog_effect_at_the_true_values_explains_the_truth(vehicle, effect, params):
    """Cross-check of two independent code paths: time-domain truth vs frequency-domain effect."""
    runs = [{"kind": "psd", "surface": "hard", "speed_mph": 3.0, "duration_s": 60.0},
            {"kind": "rms", "conditions": [["hard", 6.0]], "duration_s": 60.0}]
    ms = make_set(vehicle, effect, params, runs=runs, noise=0.0, seed=21)
    base = VehicleModel(vehicle)
    d0 = compare(ms, base).overall
    d1 = compare(ms, base.with_effect(effect, **params)).overall
    assert d1 < 0.5 * d0, (d0, d1)


# ----------------------------------------------------------------------------- issue 10: more hidden causes
from scipy import signal as _signal                      # noqa: E402

from linveh import models                                # noqa: E402
from linveh.workbench.synthetic import OUTSIDE_CATALOG, integrate_trailer   # noqa: E402


def _road_input(seed, duration_s=20.0, fs=300.0, C_ft=2.32e-4, speed_mph=6.0):
    """A random road under the trailer's tire (in, in/s), starting at 0 (default: the soft course's C)."""
    from linveh.terrain import random_profile
    v_ft_s = speed_mph * 5280 / 3600
    pr = random_profile(C_ft, v_ft_s * duration_s + 2.0, v_ft_s / fs, seed=seed)
    n = int(duration_s * fs)
    zr = np.asarray(pr.z_ft, float)[:n][None] * 12.0
    zr -= zr[:, :1]
    return np.arange(n) / fs, zr, np.gradient(zr, 1 / fs, axis=1)


def test_integrator_matches_core_run_on_the_linear_trailer():
    from linveh.nonlinear.core import run
    s = models.structure("trailer")
    t, zr, vr = _road_input(1)
    k = int(3.0 / t[1])                       # after core.run's start (its equilibrium includes the first rate)
    for lift_off, tol in ((False, 1e-4), (True, 1e-2)):
        # the linear trailer: equal to core.run's exact discretization; with lift-off (a few % of the
        # time on this road) RK4 steps over the contact switches that core.run locates exactly
        a = integrate_trailer(s, t, zr, vr, lift_off=lift_off)
        b = run(s, t, zr, vr, dt_int=t[1], lift_off=lift_off)
        for c in ("bounce", "pitch", "wheel"):
            err = np.max(np.abs(a.outputs[c][k:] - b.outputs[c][k:])) / np.std(b.outputs[c][k:])
            assert err < tol, (lift_off, c, err)
    assert b.separation_fraction[0] > 0.005
    assert a.separation_fraction[0] == pytest.approx(b.separation_fraction[0], abs=2e-3)
    # the nonlinear suspension (the hidden-cause sets' values, hard course) is converged in the step:
    # dividing it by 16 changes < 0.1 %
    t, zr, vr = _road_input(1, C_ft=1.4e-5, speed_mph=6.0)
    kw = dict(c_compression_lb_s_in=6.0, c_rebound_lb_s_in=26.0, k3_lb_in3=3000.0)
    c1 = integrate_trailer(s, t, zr, vr, **kw)
    c2 = integrate_trailer(s, t, zr, vr, max_step_s=t[1] / 16, **kw)
    assert np.max(np.abs(c1.outputs["wheel"] - c2.outputs["wheel"])) < 1e-3 * np.std(c2.outputs["wheel"])


def test_asymmetric_damper_force_is_asymmetric_and_packs_the_suspension():
    s = models.structure("trailer")
    t, zr, vr = _road_input(2)
    r = integrate_trailer(s, t, zr, vr, c_compression_lb_s_in=6.0, c_rebound_lb_s_in=26.0)
    xd, fd = r.susp_rate_in_s[0], r.damper_force_lb[0]
    comp, reb = xd > 0.5, xd < -0.5
    np.testing.assert_allclose(fd[comp] / xd[comp], 6.0)
    np.testing.assert_allclose(fd[reb] / xd[reb], 26.0)
    # mean force balance: the body's mean acceleration is zero, so k·mean(x) = -mean(damper force)
    # = (c_r - c_c)/2 · mean|ẋ| > 0: stiffer rebound packs the suspension down (compression)
    k = 320.0
    x = r.susp_defl_in[0]
    kk = int(5.0 / t[1])
    want = (26.0 - 6.0) / 2 * np.mean(np.abs(xd[kk:])) / k
    assert np.mean(x[kk:]) == pytest.approx(want, rel=0.1)
    rs = integrate_trailer(s, t, zr, vr, c_compression_lb_s_in=26.0, c_rebound_lb_s_in=6.0)
    assert np.mean(rs.susp_defl_in[0][kk:]) < -0.5 * want


def test_progressive_spring_stiffens_with_amplitude():
    runs = [{"kind": "shake", "levels": ["0.05in", "0.6in"], "freqs_hz": [1.0, 3.0, 5.0]}]
    a = make_set("trailer", None, runs=runs, noise=0.0, seed=3)
    b = make_set("trailer", "progressive_spring", {"k3_lb_in3": 3000.0}, runs=runs, noise=0.0, seed=3)
    ga, gb = a.runs[0].data.select(channel="bounce"), b.runs[0].data.select(channel="bounce")
    ratio = {lv: gb.select(level=lv).gain / ga.select(level=lv).gain for lv in ("0.05in", "0.6in")}
    np.testing.assert_allclose(ratio["0.05in"], 1.0, atol=0.02)        # small strokes: the linear spring
    # large strokes: stiffer, the body resonance (≈ 1.6 Hz) moves up: much more bounce at 3 Hz
    assert ratio["0.6in"][1] > 1.5, ratio
    assert np.all(np.abs(ratio["0.6in"] - 1) >= np.abs(ratio["0.05in"] - 1) - 1e-3), ratio


def _welch_bands(ms, ch):
    d = ms.runs[0].data
    return d.f_hz, np.asarray(d.channels[ch], float)


def test_sensor_lowpass_measured_transfer_matches_the_filter():
    lp = {"corner_hz": 8.0, "order": 2}
    a = make_set("trailer", None, runs=PSD_RUN, noise=0.0, seed=5)
    b = make_set("trailer", "sensor_lowpass", lp, runs=PSD_RUN, noise=0.0, seed=5)
    f, sa = _welch_bands(a, "bounce")
    _, sb = _welch_bands(b, "bounce")
    bb, aa = _signal.butter(2, 2 * math.pi * 8.0, analog=True)
    _, h = _signal.freqs(bb, aa, worN=2 * math.pi * f)
    H2 = np.abs(h) ** 2
    for lo, _, hi in BANDS:
        m = (f >= lo) & (f < hi)
        if m.sum() < 3 or hi > 25:
            continue
        want = 10 * math.log10(np.sum(H2[m] * sa[m]) / np.sum(sa[m]))
        got = 10 * math.log10(np.sum(sb[m]) / np.sum(sa[m]))
        assert got == pytest.approx(want, abs=0.1), (lo, got, want)
    # shake dwells through the same chain: gain × |H|, phase + arg H
    runs = [{"kind": "shake", "levels": ["0.2in"], "freqs_hz": [2.0, 6.0, 10.0, 14.0]}]
    sa_, sb_ = make_set("trailer", None, runs=runs, noise=0.0, seed=5), make_set(
        "trailer", "sensor_lowpass", lp, runs=runs, noise=0.0, seed=5)
    ra, rb = sa_.runs[0].data.select(channel="wheel"), sb_.runs[0].data.select(channel="wheel")
    _, h = _signal.freqs(bb, aa, worN=2 * math.pi * ra.freq_hz)
    np.testing.assert_allclose(rb.gain / ra.gain, np.abs(h), rtol=5e-3)
    dph = (rb.phase_deg - ra.phase_deg + 180) % 360 - 180
    np.testing.assert_allclose(dph, np.degrees(np.angle(h)), atol=1.0)


def test_channel_gain_scales_one_channel_only():
    a = make_set("trailer", None, runs=PSD_RUN, noise=0.0, seed=5)
    b = make_set("trailer", "channel_gain", {"channel": "pitch", "gain": 1.3}, runs=PSD_RUN, noise=0.0, seed=5)
    np.testing.assert_allclose(_db(a, b, "pitch"), 20 * math.log10(1.3), atol=1e-9)
    np.testing.assert_allclose(_db(a, b, "bounce"), 0.0, atol=1e-9)
    np.testing.assert_allclose(_db(a, b, "wheel"), 0.0, atol=1e-9)


def _hand_transfer(m_b, m_w, k, c, k_t, c_t, f_hz):
    """Body and wheel acceleration per road elevation of the 2-DOF trailer, by Cramer's rule (in/s² per in)."""
    w = 2 * np.pi * np.asarray(f_hz, float)
    zs, zt = k + 1j * w * c, k_t + 1j * w * c_t
    a11, a12, a22 = zs - w ** 2 * m_b, -zs, zs + zt - w ** 2 * m_w
    det = a11 * a22 - a12 * a12
    zb, zw = -a12 * zt / det, a11 * zt / det
    return -w ** 2 * zb, -w ** 2 * zw


def _hand_modes_hz(m_b, m_w, k, k_t):
    """Undamped natural frequencies (Hz) of the 2-DOF trailer: roots of det(K - ω² M) = 0."""
    a = m_b * m_w
    b = -(m_b * (k + k_t) + m_w * k)
    cc = k * k_t
    r = np.sqrt(b * b - 4 * a * cc)
    return np.sqrt(np.array([(-b - r) / (2 * a), (-b + r) / (2 * a)])) / (2 * np.pi)


@pytest.mark.parametrize("name,factor", [("k_tire", 1.3), ("c_susp", 0.6), ("m_body", 1.25)])
def test_wrong_parameter_truth_moves_the_response_as_the_hand_formula_says(name, factor):
    nominal = models.default_params("trailer")
    nom = {k: nominal[k].value for k in ("m_body", "m_wheel", "k_susp", "c_susp", "k_tire", "c_tire")}
    true = dict(nom, **{name: factor * nom[name]})
    a = make_set("trailer", None, runs=PSD_RUN, noise=0.0, seed=5)
    b = make_set("trailer", true_params={name: true[name]}, runs=PSD_RUN, noise=0.0, seed=5)
    assert b.truth["true_params"] == {name: pytest.approx(true[name])}
    assert name not in (getattr(b, "notes", "") or "")
    f, _ = _welch_bands(a, "wheel")
    args = lambda p: (p["m_body"], p["m_wheel"], p["k_susp"], p["c_susp"], p["k_tire"], p["c_tire"], f)  # noqa: E731
    Hn, Ht = _hand_transfer(*args(nom)), _hand_transfer(*args(true))
    for ch, i in (("bounce", 0), ("wheel", 1)):
        _, sa = _welch_bands(a, ch)
        _, sb = _welch_bands(b, ch)
        with np.errstate(invalid="ignore", divide="ignore"):       # f = 0 (in no band)
            r2 = np.abs(Ht[i]) ** 2 / np.abs(Hn[i]) ** 2
        for lo, _, hi in BANDS:
            m = (f >= lo) & (f < hi)
            if m.sum() < 3:
                continue
            want = 10 * math.log10(np.sum(r2[m] * sa[m]) / np.sum(sa[m]))
            got = 10 * math.log10(np.sum(sb[m]) / np.sum(sa[m]))
            # 0.3 dB: the Welch window's leakage (40 s record) smears the sharper body resonance
            assert got == pytest.approx(want, abs=0.3), (ch, lo, got, want)
    # and the modes move as the hand formula says (stiffer tire: wheel hop up by the formula's ratio)
    fn = _hand_modes_hz(nom["m_body"], nom["m_wheel"], nom["k_susp"], nom["k_tire"])
    ft = _hand_modes_hz(true["m_body"], true["m_wheel"], true["k_susp"], true["k_tire"])
    if name == "k_tire":
        assert ft[1] / fn[1] == pytest.approx(math.sqrt((320 + 1.3 * 915) / (320 + 915)), rel=0.03)
    if name == "m_body":
        assert ft[0] / fn[0] == pytest.approx(1 / math.sqrt(1.25), rel=0.03)


def test_several_hidden_effects_combine_and_the_old_signature_still_works():
    env = {"length_in": 8.0}
    one = make_set("trailer", "tire_envelopment", env, runs=PSD_RUN, noise=0.0, seed=5)
    same = make_set("trailer", effects={"tire_envelopment": env}, runs=PSD_RUN, noise=0.0, seed=5)
    np.testing.assert_array_equal(one.runs[0].data.channels["wheel"], same.runs[0].data.channels["wheel"])
    both = make_set("trailer", effects={"tire_envelopment": env, "input_scale": {"C_scale": 2.0}}, runs=PSD_RUN,
                    noise=0.0, seed=5)
    np.testing.assert_allclose(_db(one, both, "wheel"), 10 * math.log10(2.0), atol=0.02)
    assert set(both.truth["effects"]) == {"tire_envelopment", "input_scale"} and both.truth["effect"] is None


def test_records_report_bump_stop_contact_and_lift_off():
    ms = make_set("trailer", "bump_stop", {"gap_in": 0.08, "k_lb_in": 1500.0}, runs=PSD_RUN, noise=0.0, seed=5)
    assert ms.truth["records"]["hard-3-psd"]["bump_engaged_fraction"] > 0.3
    soft = [{"kind": "ride", "surface": "soft", "speed_mph": 9.0, "duration_s": 40.0}]
    ms = make_set("trailer", None, runs=soft, noise=0.0, seed=5)
    assert ms.truth["records"]["soft-9"]["separation_fraction"] > 0.01


def test_cause_validation():
    with pytest.raises(ValueError, match="not both"):
        make_set("trailer", "tire_envelopment", effects={"input_scale": {}}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="cannot be combined"):
        make_set("trailer", effects={"asymmetric_damper": {}, "suspension_friction": {}}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="applies to"):
        make_set("truck", "progressive_spring", runs=PSD_RUN)
    with pytest.raises(ValueError, match="unknown parameter 'k_tyre'"):
        make_set("trailer", true_params={"k_tyre": 1000.0}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="k_tire must be finite and > 0"):
        make_set("trailer", true_params={"k_tire": -1.0}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="channel must be one of"):
        make_set("trailer", "channel_gain", {"channel": "roll"}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="order must be an integer 1 to 4"):
        make_set("trailer", "sensor_lowpass", {"order": 5}, runs=PSD_RUN)
    with pytest.raises(ValueError, match="soil"):
        make_set("trailer", "asymmetric_damper", runs=PSD_RUN, surfaces={"hard": {"roughness_C_ft": 1e-5,
                                                                                  "soil": "seed"}})
    assert set(OUTSIDE_CATALOG) <= set(EFFECTS)
