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
