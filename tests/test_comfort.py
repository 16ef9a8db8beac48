"""ISO 2631-1 weightings (linveh/comfort.py) against certified reference values, and invariants."""

import math

import numpy as np
import pytest

from linveh.comfort import comfort_reaction, weighted_rms, weighting, G_M_S2


# ISO 8041: weighting factors at the reference frequency 100 rad/s (15.915 Hz), as instrument
# makers quote them (Wb 0.8126, Wc 0.5145, Wd 0.1261, Wj 1.019): the same parameterized
# transfer function with other constants, so they certify Wk's code path too.
@pytest.mark.parametrize("name,value", [("Wb", 0.8126), ("Wc", 0.5145), ("Wd", 0.1261), ("Wj", 1.019)])
def test_reference_frequency_values(name, value):
    assert abs(weighting([100.0 / (2 * np.pi)], name))[0] == pytest.approx(value, abs=6e-4)


# ISO 2631-1:1997 Table 3, Wk weighting factors (x 1000) at one-third-octave centre frequencies
WK_TABLE3 = {0.5: 418, 1.0: 482, 2.0: 531, 4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988,
             16.0: 768, 31.5: 405, 80.0: 132}


def test_wk_table_3():
    f = np.array(sorted(WK_TABLE3))
    got = np.abs(weighting(f, "Wk")) * 1000
    np.testing.assert_allclose(got, [WK_TABLE3[x] for x in f], atol=1.5)


def test_weighted_rms_of_a_sine_and_of_white_noise():
    # a 6.3 Hz sine of RMS 0.1 g: its PSD as a narrow peak on a fine grid
    f = np.linspace(6.0, 6.6, 6001)
    df = f[1] - f[0]
    p = np.zeros_like(f)
    p[3000] = 0.1 ** 2 / df
    assert weighted_rms(f, p, "Wk") == pytest.approx(0.1 * G_M_S2 * abs(weighting([f[3000]], "Wk"))[0], rel=1e-3)
    # white PSD: a_w² = level · ∫|W|² df (trapezoid)
    f = np.geomspace(0.5, 80, 5000)
    lvl = 1e-4
    a = weighted_rms(f, np.full_like(f, lvl), "Wk")
    assert a == pytest.approx(math.sqrt(lvl * np.trapezoid(np.abs(weighting(f, "Wk")) ** 2, f)) * G_M_S2)
    assert weighted_rms(f, np.full_like(f, lvl), "Wk", band_hz=(1.0, 20.0)) < a


def test_comfort_reactions_and_bad_input():
    assert comfort_reaction(0.2) == "not uncomfortable"
    assert comfort_reaction(0.9) == "fairly uncomfortable / uncomfortable"     # ranges overlap as printed
    assert comfort_reaction(3.0) == "extremely uncomfortable"
    with pytest.raises(ValueError, match="a_w_m_s2"):
        comfort_reaction(-1.0)
    with pytest.raises(ValueError, match="name"):
        weighting([1.0], "Wz")
    with pytest.raises(ValueError, match="f_hz"):
        weighted_rms([2.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="psd_g2_hz"):
        weighted_rms([1.0, 2.0], [1.0, -1.0])
    with pytest.raises(ValueError, match="band_hz"):
        weighted_rms([1.0, 2.0], [1.0, 1.0], band_hz=(3.0, 1.0))


def test_predicted_psd_weighted_rms():
    import linveh
    f = np.geomspace(0.5, 80, 3000)
    r = linveh.predict_psd(0.000014, 3.0, vehicle="truck", f_hz=f)
    assert r.weighted_rms("bounce") == pytest.approx(weighted_rms(f, r.psd["bounce"], "Wk"))
    with pytest.raises(ValueError, match="not a linear"):
        r.weighted_rms("pitch")


# ----------------------------------------------------------------------------- beyond the c.g.
def test_point_psd_hand_checks():
    from linveh.comfort import point_psd
    from linveh.units import G_IN_S2
    C, V = 1.4e-5, 10.0
    at = {xy: point_psd(C, V, "truck", *xy) for xy in [(0, 0), (60, 0), (-60, 0), (0, 30), (0, -30)]}
    base = at[(0, 0)].psd
    np.testing.assert_allclose(base["point"], base["bounce"], rtol=1e-12)
    # S(x) = S_b + 2x·Re S_bp/g + x²·S_p/g²: the even part isolates the pitch (roll) PSD
    for (x, y), ch in (((60, 0), "pitch"), ((0, 30), "roll")):
        d = x + y
        even = (at[(x, y)].psd["point"] + at[(-x, -y)].psd["point"]) / 2 - base["bounce"]
        np.testing.assert_allclose(even, (d / G_IN_S2) ** 2 * base[ch], rtol=1e-8, atol=1e-14)
    # trailer: rotation about the hitch 180 in ahead: zero there, (1 - x/180)² × bounce elsewhere
    tr = point_psd(C, V, "trailer", 180.0)
    assert np.max(tr.psd["point"]) < 1e-20 * np.max(tr.psd["bounce"]) + 1e-30
    tr = point_psd(C, V, "trailer", -90.0)
    np.testing.assert_allclose(tr.psd["point"], 1.5 ** 2 * tr.psd["bounce"], rtol=1e-10)
    assert tr.weighted_rms("point") == pytest.approx(1.5 * tr.weighted_rms("bounce"), rel=1e-9)
    with pytest.raises(ValueError, match="y_in: the trailer model has no roll"):
        point_psd(C, V, "trailer", 0.0, 10.0)


def test_point_acceleration_time_domain_matches_rows():
    from linveh.comfort import point_acceleration
    from linveh.nonlinear.simulate import simulate
    from linveh.units import G_IN_S2
    out = simulate("truck", 10.0, 1.4e-5, seed=2, duration_s=3.0, discard_s=1.0)
    b, p, r = (out.outputs[out.output_labels.index(k)] for k in ("bounce", "pitch", "roll"))
    np.testing.assert_allclose(point_acceleration(out, 40.0, -25.0), b + (40.0 * p - 25.0 * r) / G_IN_S2)
    tr = simulate("trailer", 10.0, 1.4e-5, seed=2, duration_s=3.0, discard_s=1.0)
    np.testing.assert_allclose(point_acceleration(tr, 180.0), 0.0, atol=1e-12)
    from linveh.comfort import evaluate, evaluate_point
    e1 = evaluate_point(out, 40.0, -25.0)
    e2 = evaluate(b + (40.0 * p - 25.0 * r) / G_IN_S2, out.time[1] - out.time[0])
    assert (e1.a_w_m_s2, e1.vdv_m_s175, e1.mtvv_m_s2) == pytest.approx((e2.a_w_m_s2, e2.vdv_m_s175, e2.mtvv_m_s2),
                                                                       rel=1e-12)


def test_evaluate_sine_hand_values_and_crest_guidance():
    from linveh.comfort import evaluate
    dt, T, f0, A = 0.005, 60.0, 4.0, 0.1                   # 4 Hz sine of 0.1 g for 60 s
    t = np.arange(int(T / dt)) * dt
    ev = evaluate(A * np.sin(2 * np.pi * f0 * t), dt)
    amp = A * abs(weighting([f0], "Wk"))[0] * G_M_S2        # weighted amplitude, m/s²
    assert ev.a_w_m_s2 == pytest.approx(amp / math.sqrt(2), rel=1e-9)
    assert ev.crest_factor == pytest.approx(math.sqrt(2), rel=1e-3)
    assert ev.vdv_m_s175 == pytest.approx(amp * (3 * T / 8) ** 0.25, rel=1e-9)   # ∫sin⁴ = 3T/8
    assert ev.mtvv_m_s2 == pytest.approx(amp / math.sqrt(2), rel=1e-3)
    assert ev.basic_method_sufficient and "sufficient" in ev.guidance
    # a small sine with two shocks: crest factor > 9 -> the RMS method is not enough
    x = 0.01 * np.sin(2 * np.pi * f0 * t)
    x[[4000, 8000]] += 2.0
    ev2 = evaluate(x, dt)
    assert ev2.crest_factor > 9 and not ev2.basic_method_sufficient
    assert "crest factor" in ev2.guidance and "VDV" in ev2.guidance
    with pytest.raises(ValueError, match="dt_s"):
        evaluate(x, -1.0)
