"""Measured-profile input spectra (linveh/terrain/input_spectrum.py) and predictions on actual profiles.

Invariant: the frequency-domain prediction on a profile (its spectrum as linearly interpolated,
the 200 rad/s lag of the simulation's inputs) equals the time-domain simulation on the same
profile while no tire leaves the ground (linear = nonlinear at small amplitude).
"""

import numpy as np
import pytest

import linveh
from linveh.frequency import predict_rms
from linveh.nonlinear import simulate
from linveh.terrain import random_profile, seed_profile
from linveh.terrain.input_spectrum import ProfileSpectrum, cached_profile_spectrum
from linveh.units import mph_to_ft_s


def _time_domain(vehicle, speed, surface, length_ft):
    dur = length_ft / mph_to_ft_s(speed) - 4.0
    r = simulate(vehicle, speed, surface, duration_s=dur, discard_s=5.0, lift_off=False)
    return r.rms()


def _freq_domain(vehicle, speed, profiles):
    sp = ProfileSpectrum(profiles)
    coh = 1.0 if sp.n_tracks == 1 else sp.coherency
    return predict_rms(sp.C_ft, speed, vehicle=vehicle, coherence=coh,
                       input_filter=sp.input_filter(speed, lag_rad_s=200.0))


@pytest.mark.slow
@pytest.mark.parametrize("spacing_ft", [1.25, 5.0 / 12.0])
def test_trailer_frequency_domain_equals_simulation_on_a_long_random_profile(spacing_ft):
    # 15 in: most of the band lies above the trace's Nyquist wavenumber at 3 mph (1.76 Hz):
    # the sinc^4 images of the linear interpolation carry the wheel's input there
    pr = random_profile(1.4e-5, 2500.0, spacing_ft, seed=0)
    td = _time_domain("trailer", 3.0, pr, pr.length_ft)
    fd = _freq_domain("trailer", 3.0, pr)
    for ch in td:
        assert fd[ch] == pytest.approx(td[ch], rel=0.03), ch


@pytest.mark.slow
def test_truck_frequency_domain_equals_simulation_on_a_coherent_random_pair():
    left, right = random_profile(1.4e-5, 2500.0, 1.25, seed=1, coherence=0.6)
    td = _time_domain("truck", 3.0, {"left": left, "right": right}, left.length_ft)
    fd = _freq_domain("truck", 3.0, (left, right))
    for ch in td:
        assert fd[ch] == pytest.approx(td[ch], rel=0.03), ch
    # measured coherency of the pair: about the generated 0.6 at the long waves
    sp = ProfileSpectrum((left, right))
    assert np.median(sp.coherency(np.linspace(0.03, 0.2, 40))) == pytest.approx(0.6, abs=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("vehicle,surface,lanes", [("trailer", "hard", ("trailer",)),
                                                   ("trailer", "soft", ("left",)),
                                                   ("truck", "soft", ("left", "right"))])
def test_frequency_domain_tracks_simulation_on_the_seed_traces(vehicle, surface, lanes):
    """300-400 ft records: the Welch estimate of one short, not quite stationary trace against the
    simulation over that trace; measured 0.92-1.07 over the seed's traces, tolerance 10 %."""
    prs = tuple(seed_profile(surface, ln) for ln in lanes)
    surf = prs[0] if len(prs) == 1 else {"left": prs[0], "right": prs[1]}
    td = _time_domain(vehicle, 3.0, surf, prs[0].length_ft)
    fd = _freq_domain(vehicle, 3.0, prs if len(prs) == 2 else prs[0])
    for ch in td:
        assert fd[ch] == pytest.approx(td[ch], rel=0.10), ch


def test_spectrum_of_a_random_profile_is_C_over_omega_squared_below_nyquist():
    C = 2.0e-4
    pr = random_profile(C, 4000.0, 0.5, seed=3)
    sp = ProfileSpectrum(pr)
    w = np.linspace(0.05, 0.4, 200)                    # well below Ω_N = 1 cycle/ft
    ratio = sp.psd(w) * w ** 2 / C / np.sinc(w * 0.5) ** 4
    assert np.median(ratio) == pytest.approx(1.0, rel=0.1)
    # the images: at Ω_s ± Ω the folded density is the one at Ω, times sinc^4
    ws = 1.0 / 0.5
    assert sp.psd(ws + 0.2) == pytest.approx(np.sinc((ws + 0.2) * 0.5) ** 4 *
                                             sp.psd(0.2) / np.sinc(0.2 * 0.5) ** 4, rel=1e-9)
    assert sp.psd(ws) == pytest.approx(0.0, abs=1e-12)  # the interpolation's zero at Ω_s


def test_predict_api_accepts_profiles_and_the_workbench_uses_the_same_path():
    from linveh.workbench import VehicleModel
    pr = seed_profile("hard", "trailer")
    a = linveh.predict_rms(pr, 3.0)
    sp = ProfileSpectrum(pr)
    b = predict_rms(sp.C_ft, 3.0, input_filter=sp.input_filter())
    assert a == pytest.approx(b, rel=1e-12)
    assert linveh.predict_psd(pr, 3.0).rms() == pytest.approx(a, rel=1e-6)
    pair = (seed_profile("soft", "left"), seed_profile("soft", "right"))
    t = linveh.predict_rms(pair, 3.0, vehicle="truck")
    assert VehicleModel("truck").predict_rms({"profile": pair}, 3.0) == pytest.approx(t, rel=1e-9)
    # arrays of speeds: one call
    v = linveh.predict_rms(pr, [3.0, 6.0])
    assert v["bounce"][0] == pytest.approx(a["bounce"], rel=1e-3)
    # a single trace under the truck is the same profile on both tracks (γ = 1): no roll input
    one = linveh.predict_rms(pair[0], 3.0, vehicle="truck")
    assert one["roll"] < 1e-6 * t["roll"]


def test_cache_is_keyed_on_contents():
    pr = seed_profile("soft", "left")
    a = cached_profile_spectrum(pr)
    assert cached_profile_spectrum(seed_profile("soft", "left")) is a
    b = cached_profile_spectrum(pr.with_heights(pr.z_ft * 2.0))
    assert b is not a and b.C_ft == pytest.approx(4.0 * a.C_ft, rel=1e-9)


def test_bad_input():
    pr = seed_profile("soft", "left")
    with pytest.raises(ValueError, match="segment_ft"):
        ProfileSpectrum(pr, segment_ft=0.0)
    with pytest.raises(ValueError, match="right trace"):
        ProfileSpectrum((pr, seed_profile("soft", "center")))
    with pytest.raises(ValueError, match="profiles"):
        ProfileSpectrum([1.0, 2.0])
    import dataclasses
    with pytest.raises(ValueError, match="same stations"):
        ProfileSpectrum((pr, dataclasses.replace(seed_profile("soft", "right"), x0_ft=0.6)))
    with pytest.raises(ValueError, match="coherence"):
        linveh.predict_rms((pr, seed_profile("soft", "right")), 3.0, vehicle="truck", coherence=0.5)
    with pytest.raises(ValueError, match="no height variation"):
        ProfileSpectrum(pr.with_heights(np.ones(pr.n)))
    with pytest.raises(ValueError, match="lag_rad_s"):
        ProfileSpectrum(pr).input_filter(3.0, lag_rad_s=-1.0)
    with pytest.raises(ValueError, match="speed_mph"):
        ProfileSpectrum(pr).input_filter(None, lag_rad_s=200.0)
