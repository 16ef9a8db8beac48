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
