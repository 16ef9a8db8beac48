"""IRI (ASTM E1926): against the quarter car's closed-form sine response and an ODE solution."""

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from linveh.terrain import Profile, iri, random_profile, seed_profile
from linveh.terrain.iri import GOLDEN_CAR, IN_MI_PER_M_KM, IRI_SPEED_M_S, golden_car

M_PER_FT = 0.3048


def _closed_form_m_km(amp_m, wavelength_m, base_m):
    """IRI of y = A sin(2πx/L) in steady state: (2/π)·|jω (H_s − H_u)|·A·sinc(B/L)/V × 1000."""
    A, B = golden_car(**GOLDEN_CAR)
    w = 2 * np.pi * IRI_SPEED_M_S / wavelength_m
    H = np.linalg.solve(1j * w * np.eye(4) - A, B)          # states per unit elevation
    rel_vel = abs(H[1] - H[3])                                # |ż_s − ż_u| per unit elevation
    avg = np.sinc(base_m / wavelength_m)                      # 250 mm moving average of the slope
    return 2 / np.pi * rel_vel * amp_m * avg / IRI_SPEED_M_S * 1000.0


@pytest.mark.parametrize("wavelength_m", [1.0, 2.3, 6.0, 15.0, 40.0])
def test_iri_of_a_sine_matches_the_transfer_function(wavelength_m):
    dx_m, length_m, amp_m = 0.05, 4000.0, 0.005
    x = np.arange(int(length_m / dx_m) + 1) * dx_m
    pr = Profile(amp_m * np.sin(2 * np.pi * x / wavelength_m) / M_PER_FT, dx_m / M_PER_FT, name="sine")
    r = iri(pr)
    assert r.k == 5 and r.interval_ok
    expect = _closed_form_m_km(amp_m, wavelength_m, 5 * dx_m)
    assert r.m_km == pytest.approx(expect, rel=0.005)
    assert r.in_mi == pytest.approx(r.m_km * IN_MI_PER_M_KM)


def _iri_by_ode(pr):
    """The same quarter car integrated by solve_ivp on the 250 mm-averaged profile (continuous time)."""
    y = np.asarray(pr.z_ft) * M_PER_FT
    dx = pr.spacing_ft * M_PER_FT
    k = max(1, int(round(0.25 / dx)))
    slopes = (y[k:] - y[:-k]) / (k * dx)
    # the averaged profile: piecewise linear with these slopes (elevation input of the car)
    ys = np.concatenate([[0.0], np.cumsum(slopes) * dx])
    t_knots = np.arange(ys.size) * dx / IRI_SPEED_M_S
    A, B = golden_car(**GOLDEN_CAR)
    i11 = int(round(11.0 / dx))
    v0 = (y[i11] - y[0]) / (i11 * dx) * IRI_SPEED_M_S

    def rhs(t, s):
        u = np.interp(t, t_knots, ys)
        d = A @ s[:4] + B * u
        return np.concatenate([d, [abs(s[1] - s[3])]])

    s0 = np.array([0.0, v0, 0.0, v0, 0.0])
    sol = solve_ivp(rhs, (0.0, t_knots[-1]), s0, method="RK45", rtol=1e-6, atol=1e-9,
                    max_step=4 * dx / IRI_SPEED_M_S)
    return sol.y[4, -1] / (IRI_SPEED_M_S * t_knots[-1]) * 1000.0


def _iri_by_control(pr, sub=8):
    """python-control's forced response (elevation linear between points of a grid ``sub`` times finer)."""
    y = np.asarray(pr.z_ft) * M_PER_FT
    dx = pr.spacing_ft * M_PER_FT
    k = max(1, int(round(0.25 / dx)))
    ys = np.concatenate([[0.0], np.cumsum((y[k:] - y[:-k]) / (k * dx)) * dx])
    t_knots = np.arange(ys.size) * dx / IRI_SPEED_M_S
    t = np.linspace(0.0, t_knots[-1], (ys.size - 1) * sub + 1)
    A, B = golden_car(**GOLDEN_CAR)
    sys = control.ss(A, B[:, None], [[0.0, 1.0, 0.0, -1.0]], [[0.0]])
    i11 = int(round(11.0 / dx))
    v0 = (y[i11] - y[0]) / (i11 * dx) * IRI_SPEED_M_S
    resp = control.forced_response(sys, t, np.interp(t, t_knots, ys), X0=[0.0, v0, 0.0, v0])
    return np.trapezoid(np.abs(resp.outputs), t) / (IRI_SPEED_M_S * t[-1]) * 1000.0


def test_iri_against_python_control_random_and_seed_profiles():
    # intervals the standard accepts (<= 0.3 m); at the 15 in (0.381 m) traces the sampled
    # rectified slope and the continuous integral differ by ~1 % (the standard's discretization)
    rand = random_profile(2.32e-4, 300.0, 0.1, seed=4)           # ft: C·Ω⁻² road, 0.1 ft spacing
    for pr in (rand, seed_profile("soft", "center"), seed_profile("hard", "center")):
        assert iri(pr).m_km == pytest.approx(_iri_by_control(pr), rel=0.01)


@pytest.mark.slow
def test_iri_against_solve_ivp_seed_trace():
    pr = seed_profile("soft", "center")
    assert iri(pr).m_km == pytest.approx(_iri_by_ode(pr), rel=0.01)


def test_iri_segments_flags_and_errors():
    r = iri(seed_profile("hard", "left"), segment_ft=100.0)      # 15 in spacing: no averaging
    assert r.k == 1 and not r.interval_ok and any("exceeds" in n for n in r.notes)
    assert len(r.segments) == 4 and all(s["m_km"] > 0 for s in r.segments)
    # the whole is the length-weighted mean of the segments
    w = np.array([s["end_ft"] - s["start_ft"] for s in r.segments])
    assert np.average([s["m_km"] for s in r.segments], weights=w) == pytest.approx(r.m_km, rel=1e-9)
    with pytest.raises(ValueError, match="profile: .* ft long"):
        iri(Profile(np.zeros(20), 1.0))
    with pytest.raises(ValueError, match="profile: expected a linveh.terrain.Profile"):
        iri([1.0, 2.0])
    with pytest.raises(ValueError, match="segment_ft"):
        iri(seed_profile("hard", "left"), segment_ft=-1)


def test_cli_iri(capsys):
    from linveh.cli import main
    assert main(["iri", "soft:center", "--segment", "100"]) == 0
    out = capsys.readouterr().out
    value = iri(seed_profile("soft", "center")).m_km
    assert f"{value:.4g}"[:4] in out and "m/km" in out and "in/mi" in out and "0-100 ft" in out
    assert main(["iri", "soft:nowhere"]) == 2
