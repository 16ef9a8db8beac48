"""The spectral random-road generator: the road asked for, C·Ω⁻² through the seed's band."""

import numpy as np
import pytest

from linveh import stats
from linveh.frequency import SEED_BAND_HZ, predict_rms
from linveh.models import structure
from linveh.nonlinear.inputs import road_inputs
from linveh.nonlinear.simulate import simulate
from linveh.units import IN_PER_FT, mph_to_ft_s


def test_spectral_road_psd_rate_and_delay():
    st = structure("truck")
    C, V, h = 1.4e-5, 10.0, 1e-3
    t = h * np.arange(40001)
    zr, vr, info = road_inputs(st, V, t, C, rng=np.random.default_rng(3), generator="spectral")
    assert info["generator"] == "spectral" and info["f_max_hz"] == 50.0
    # road rate PSD ((in/s)²/Hz): white at 4π²·C·V (G(f) = C·V/f² in ft²/Hz) through the band,
    # then nothing above f_max (50 Hz)
    sp = stats.welch_psd(vr[0], 1 / h, nperseg=4096)
    f, p = sp.f, sp.psd
    level = 4 * np.pi ** 2 * C * mph_to_ft_s(V) * IN_PER_FT ** 2
    m = (f > 0.318) & (f < 31.8)
    assert np.mean(p[m]) / level == pytest.approx(1.0, abs=0.03)
    assert np.mean(p[(f > 0.318) & (f < 5)]) / level == pytest.approx(1.0, abs=0.06)
    assert np.mean(p[(f > 20) & (f < 31.8)]) / level == pytest.approx(1.0, abs=0.06)
    assert np.mean(p[(f > 80) & (f < 400)]) < 1e-3 * level
    # rate is the derivative of the elevation
    err = vr[0, 1:-1] - np.gradient(zr[0], h)[1:-1]          # central difference: 1.6 % low at 50 Hz
    assert np.std(err) < 0.01 * np.std(vr[0])
    # rear tire of a track = front tire delayed by wheelbase / V (exact phase shift)
    front, rear = st.tires.index("fl"), st.tires.index("rl")
    lag = (st.tire_x_in[rear] - st.tire_x_in[front]) / (mph_to_ft_s(V) * IN_PER_FT)
    k = int(round(lag / h))
    d = rear_minus = zr[rear, k + 10:] - zr[front, 10:-k]
    assert np.std(d) < 0.05 * np.std(zr[front]) and rear_minus.size > 0
    # left and right tracks are uncorrelated
    left, right = zr[st.tires.index("fl")], zr[st.tires.index("fr")]
    assert abs(np.corrcoef(np.diff(left), np.diff(right))[0, 1]) < 0.05


def test_generator_named_error():
    with pytest.raises(ValueError, match="generator: expected one of"):
        simulate("trailer", 10, 1.4e-5, generator="white")


def _band_ms(out, band=SEED_BAND_HZ):
    """In-band mean squares of each channel from the record's periodogram (rectangular window).

    The spectral road is periodic with the kept record's length, so the record holds one
    period of the steady-state response and its periodogram is exact (no window leakage).
    """
    y = np.atleast_2d(np.asarray(out.outputs))
    n = y.shape[1]
    f = np.fft.rfftfreq(n, out.time[1] - out.time[0])
    p = 2 * np.abs(np.fft.rfft(y, axis=1)) ** 2 / n ** 2
    m = (f >= band[0]) & (f <= band[1])
    return {k: float(p[i, m].sum()) for i, k in enumerate(out.output_labels)}


def _in_band_ratio(vehicle, seeds, generator="spectral", C=1.4e-5, speed=10.0):
    pred = predict_rms(C, speed, vehicle)
    ms = {k: [] for k in pred}
    for s in seeds:
        out = simulate(vehicle, speed, C, seed=s, generator=generator)
        assert max(out.separation_fraction.values()) == 0.0          # linear regime
        for k, v in _band_ms(out).items():
            ms[k].append(v)
    return {k: float(np.sqrt(np.mean(v)) / pred[k]) for k, v in ms.items()}


@pytest.mark.slow
@pytest.mark.parametrize("vehicle", ["trailer", "truck"])
def test_spectral_in_band_rms_matches_predict_rms(vehicle):
    ratio = _in_band_ratio(vehicle, range(3))
    for ch, r in ratio.items():
        assert abs(r - 1.0) < 0.01, (vehicle, ch, r)       # measured <= 0.2 % (target 2 %)


def test_mimic_loses_short_waves():
    """The seed's generator (the default) is what the spectral one corrects: wheel ~0.9 × predict_rms."""
    r = _in_band_ratio("trailer", [0], generator="mimic")
    assert r["wheel"] < 0.95
