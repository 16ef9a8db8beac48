"""Tests of linveh.frequency and linveh.spectral_inputs (the seed's Appendix D).

Invariants first (Parseval against the Lyapunov equation, modal = control's
frequency response, Hermitian input matrices, exact symmetry results), then the
seed's Table D-5 with the tolerances of the issue, then bad input.
"""

import dataclasses

import numpy as np
import pytest

import control

from linveh import models
from linveh.data.seed_values import C_LINEAR, TABLE_A6, TABLE_D3, TABLE_D5
from linveh.frequency import (SEED_BAND_HZ, PredictedPSD, default_grid, frequency_model,
                              predict_psd, predict_rms)
from linveh.spectral_inputs import coherence_function, elevation_psd_in2, input_csd
from linveh.units import IN_PER_FT, mph_to_ft_s

C_SOFT, C_HARD = C_LINEAR["soft"], C_LINEAR["hard"]


# ----------------------------------------------------------------------------- helpers
def _wide_grid():
    return np.geomspace(1e-3, 1e4, 400 * 7 + 1)


def _integral_all_f(pred, ch):
    """∫_0^∞ PSD df: trapezoid on the wide grid + the 1/f² tail beyond it."""
    f, p = pred.f_hz, pred.psd[ch]
    return np.trapezoid(p, f) + p[-1] * f[-1]


def _lyap_variance(struct, C_ft, speed_mph, groups):
    """Output variances from control.lyap for white road rates.

    ``groups``: list of lists of tire indices; the tires of a group share one
    white road-rate signal (identical inputs), groups are independent.
    """
    sysv = models.velocity_input_model(struct)
    A, B, Cm, D = (np.asarray(m) for m in (sysv.A, sysv.B, sysv.C, sysv.D))
    level = 4 * np.pi ** 2 * C_ft * mph_to_ft_s(speed_mph) * IN_PER_FT ** 2   # one-sided, (in/s)²/Hz
    E = np.zeros((B.shape[1], len(groups)))
    for g, tires in enumerate(groups):
        E[tires, g] = 1.0
    Bg = B @ E
    X = control.lyap(A, Bg @ Bg.T * (level / 2.0))      # two-sided intensity = one-sided / 2
    var = np.diag(Cm @ X @ Cm.T)
    # outputs with a direct feedthrough of the road rate have infinite variance
    var = np.where(np.all(np.isclose(D @ E, 0.0, atol=0), axis=1), var, np.inf)
    return dict(zip(sysv.output_labels, var))


def _no_feedthrough(fm):
    return [ch for ch, d in fm.feedthrough().items() if np.all(d == 0)]


# ----------------------------------------------------------------------------- invariants
def test_modal_response_equals_control_frequency_response():
    for veh in ("trailer", "truck"):
        sys = models.model(veh)
        fm = frequency_model(veh)
        f = np.geomspace(0.1, 50, 37)
        fr = control.frequency_response(sys, 2 * np.pi * f)
        resp = np.asarray(fr.complex)            # (nout, nin, nf)
        nt = len(fm.tires)
        s = 2j * np.pi * f
        for o, ch in enumerate(fm.outputs):
            k = list(sys.output_labels).index(ch)
            ref = resp[k, :nt, :] + s[None, :] * resp[k, nt:, :]      # H_zr + s·H_vr
            got = fm.response(f)[:, o, :].T
            assert np.allclose(got, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
            assert np.allclose(fm.response(f, method="direct")[:, o, :].T, ref, rtol=1e-9,
                               atol=1e-12 * np.abs(ref).max())


def test_modal_response_equals_transfer_elevation_response():
    from linveh.transfer import elevation_response
    f = np.geomspace(0.05, 80, 41)
    for veh in ("trailer", "truck"):
        fm = frequency_model(veh)
        ref = elevation_response(models.structure(veh), f, outputs=list(fm.outputs))
        got = np.moveaxis(fm.response(f), 0, -1)
        assert np.allclose(got, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_parseval_trailer_equals_lyapunov():
    st = models.structure("trailer")
    fm = frequency_model("trailer")
    chans = _no_feedthrough(fm)
    assert set(chans) == {"bounce", "pitch"}          # the wheel has tire-damping feedthrough
    pred = predict_psd(C_SOFT, 3.0, vehicle="trailer", f_hz=_wide_grid())
    var = _lyap_variance(st, C_SOFT, 3.0, [[0]])
    for ch in chans:
        err = _integral_all_f(pred, ch) / var[ch] - 1
        assert abs(err) < 0.01, (ch, err)


@pytest.mark.parametrize("layout", ["independent", "one_track"])
def test_parseval_truck_equals_lyapunov(layout):
    """Four independent tracks / all four tires on one track, no lag (a time delay has no
    finite Lyapunov realization): the cross terms of S_u are exercised by 'one_track'."""
    st = models.structure("truck")
    nt = len(st.tires)
    if layout == "independent":
        y = np.arange(nt, dtype=float) * 10.0
        groups = [[i] for i in range(nt)]
    else:
        y = np.zeros(nt)
        groups = [list(range(nt))]
    st2 = dataclasses.replace(st, tire_x_in=np.zeros(nt), tire_y_in=y)
    fm = frequency_model(structure=st2)
    chans = _no_feedthrough(fm)
    assert set(chans) == {"bounce", "pitch", "roll"}
    pred = predict_psd(C_HARD, 6.0, structure=st2, f_hz=_wide_grid())
    var = _lyap_variance(st2, C_HARD, 6.0, groups)
    for ch in chans:
        if var[ch] < 1e-12 * max(var.values()):
            continue                                  # roll of identical left/right inputs: 0
        err = _integral_all_f(pred, ch) / var[ch] - 1
        assert abs(err) < 0.01, (layout, ch, err)


def test_input_csd_hermitian_lag_and_coherence():
    st = models.structure("truck")
    f = np.geomspace(0.3, 30, 50)
    for coh in (0.0, 0.574, -0.3, lambda om: 0.5 * np.exp(-om) * np.exp(1j * om)):
        S = input_csd(f, 3.0, st.tire_x_in, st.tire_y_in, coh)
        assert np.allclose(S, np.conj(np.swapaxes(S, 1, 2)))
        assert np.all(np.linalg.eigvalsh(S) > -1e-12)                 # positive semidefinite
    tau = (st.tire_x_in[2] - st.tire_x_in[0]) / (mph_to_ft_s(3.0) * IN_PER_FT)
    S = input_csd(f, 3.0, st.tire_x_in, st.tire_y_in, 0.5)
    i = {t: k for k, t in enumerate(st.tires)}
    assert np.allclose(S[:, i["rl"], i["fl"]], np.exp(-2j * np.pi * f * tau))
    assert np.allclose(S[:, i["fl"], i["fr"]], 0.5)
    assert np.allclose(S[:, i["rr"], i["fl"]], 0.5 * np.exp(-2j * np.pi * f * tau))
    assert np.allclose(S[:, i["fl"], i["fl"]], 1.0)
    # G(f) = C·V/f² in²/Hz
    assert np.isclose(elevation_psd_in2(1e-4, 3.0, 2.0), 1e-4 * 4.4 / 4.0 * 144)


def test_fast_path_equals_explicit_H_Su_HH():
    """predict_psd's per-track sums equal diag(H·S_u·Hᴴ) with the explicit 4x4 S_u."""
    fm = frequency_model("truck")
    f = np.geomspace(0.318, 31.8, 300)
    for coh in (0.0, 0.574, lambda om: 0.6 * np.exp(-3 * om) * np.exp(0.5j * om)):
        Su = input_csd(f, 4.0, fm.tire_x_in, fm.tire_y_in, coh)
        ref = fm.output_psd(f, Su * elevation_psd_in2(C_HARD, 4.0, f)[:, None, None])
        got = predict_psd(C_HARD, 4.0, vehicle="truck", f_hz=f, coherence=coh)
        for o, ch in enumerate(fm.outputs):
            assert np.allclose(got.psd[ch], ref[:, o], rtol=1e-9, atol=1e-12 * ref[:, o].max())


def test_grid_convergence():
    """Doubling both grid densities changes no RMS by more than 0.1 %."""
    for veh, v in (("trailer", 3.0), ("truck", 3.0), ("truck", 6.0)):
        fm = frequency_model(veh)
        wb = float(np.ptp(fm.tire_x_in))
        base = predict_rms(C_SOFT, v, vehicle=veh)
        f2 = default_grid(v, SEED_BAND_HZ, wb, points_per_decade=800, points_per_lag_period=32)
        fine = predict_psd(C_SOFT, v, vehicle=veh, f_hz=f2).rms(SEED_BAND_HZ)
        for ch in base:
            assert abs(base[ch] / fine[ch] - 1) < 1e-3, (veh, v, ch)


def test_coherence_plus_one_kills_roll_and_table_A6():
    """Symmetric truck: bounce and pitch ∝ √(1+ρ), roll ∝ √(1−ρ) (Table A-6), lag or not."""
    r = {rho: predict_rms(C_HARD, 3.0, vehicle="truck", coherence=float(rho)) for rho in (1, 0, -1)}
    assert r[1]["roll"] < 1e-6 * r[0]["roll"]
    assert r[-1]["bounce"] < 1e-6 * r[0]["bounce"] and r[-1]["pitch"] < 1e-6 * r[0]["pitch"]
    for rho, (roll_n, bounce_n) in TABLE_A6.items():
        assert r[rho]["roll"] / r[0]["roll"] == pytest.approx(roll_n, abs=2e-3)
        assert r[rho]["bounce"] / r[0]["bounce"] == pytest.approx(bounce_n, abs=2e-3)


def test_arrays_sqrtC_and_sweep_consistency():
    C = np.array([C_HARD, C_SOFT])
    r = predict_rms(C, 3.0, vehicle="truck")
    one = predict_rms(C_HARD, 3.0, vehicle="truck")
    for ch in one:
        assert r[ch].shape == (2,)
        assert r[ch][0] == pytest.approx(one[ch], rel=1e-12)
        assert r[ch][1] / r[ch][0] == pytest.approx(np.sqrt(C_SOFT / C_HARD), rel=1e-12)
    speeds = np.array([2.0, 3.0, 6.0])
    sw = predict_rms(C_HARD, speeds, vehicle="truck")
    for k, v in enumerate(speeds):
        single = predict_rms(C_HARD, v, vehicle="truck")
        for ch in single:
            assert sw[ch][k] == pytest.approx(single[ch], rel=1e-3)
    # the trailer (white road rate, no lag): RMS ∝ √(C·V) exactly
    t3, t6 = predict_rms(C_HARD, 3.0), predict_rms(C_HARD, 6.0)
    assert t6["bounce"] / t3["bounce"] == pytest.approx(np.sqrt(2.0), rel=1e-9)


def _coh_callable(om):
    """A complex, wavenumber-dependent coherency (|γ| ≤ 0.6)."""
    return 0.6 * np.exp(-3 * om) * np.exp(0.5j * om)


@pytest.mark.parametrize("veh", ["trailer", "truck"])
@pytest.mark.parametrize("coh", [0.0, 0.5, _coh_callable], ids=["0", "0.5", "callable"])
def test_speed_array_equals_per_speed_calls(veh, coh):
    """One call with 40 speeds (1-30 mph, shared grids per speed band) = 40 one-speed calls."""
    speeds = np.concatenate([np.linspace(1.0, 30.0, 37), [1.05, 2.0, 29.9]])
    arr = predict_rms(C_SOFT, speeds, vehicle=veh, coherence=coh)
    for k, v in enumerate(speeds):
        one = predict_rms(C_SOFT, float(v), vehicle=veh, coherence=coh)
        for ch in one:
            assert arr[ch][k] == pytest.approx(one[ch], rel=1e-3), (veh, v, ch)
    # the slowest speed of the first band is computed on its own default grid: identical
    first = predict_rms(C_SOFT, 1.0, vehicle=veh, coherence=coh)
    for ch in first:
        assert arr[ch][0] == pytest.approx(first[ch], rel=1e-12)


def _lag_structures():
    st = models.structure("truck")
    return {"truck": st,
            # three axle positions, 56 in apart: the lag 56 in comes from two position pairs
            "three_positions": dataclasses.replace(st, tire_x_in=np.array([0.0, 0.0, 56.0, 112.0])),
            # unequal lags and tracks of different lengths
            "staggered": dataclasses.replace(st, tire_x_in=np.array([0.0, 20.0, 112.0, 150.0]))}


@pytest.mark.parametrize("name", ["truck", "three_positions", "staggered"])
def test_mean_square_kernels_equal_integrated_psd(name):
    """The per-lag kernel products of mean_square_unit_C = ∫ psd_unit_C df on the same grid."""
    st = _lag_structures()[name]
    fm = frequency_model(structure=st)
    f = default_grid(2.0, SEED_BAND_HZ, float(np.ptp(fm.tire_x_in)))
    speeds = np.array([2.0, 3.3, 7.0, 25.0])
    q = np.zeros(f.size)
    q[1:] += 0.5 * np.diff(f)
    q[:-1] += 0.5 * np.diff(f)
    filt = lambda om: 1.0 / (1.0 + 1j * om / 0.3)
    for coh, flt in ((0.0, None), (0.5, None), (-0.4 + 0.3j, None), (_coh_callable, None),
                     (0.5, filt), (_coh_callable, filt)):
        ms = fm.mean_square_unit_C(f, speeds, coh, flt)
        for k, v in enumerate(speeds):
            ref = q @ fm.psd_unit_C(f, v, coh, flt)
            assert np.allclose(ms[k], ref, rtol=1e-9, atol=1e-14 * ref.max()), (name, coh, v)


def test_sweep_bands_and_bad_arguments():
    fm = frequency_model("truck")
    sp = np.array([[6.0, 1.5], [3.0, 1.5]])
    ms = fm.sweep_mean_square_unit_C(sp)
    assert ms.shape == (4, len(fm.outputs))
    assert np.array_equal(ms[1], ms[3])                           # repeated speeds
    one_band = fm.sweep_mean_square_unit_C(sp, band_ratio=100.0)  # one grid (1.5 mph) for all
    assert np.allclose(ms, one_band, rtol=1e-3)
    with pytest.raises(ValueError, match="^band_ratio"):
        fm.sweep_mean_square_unit_C(sp, band_ratio=1.0)
    with pytest.raises(ValueError, match="^speeds_mph"):
        fm.sweep_mean_square_unit_C([3.0, -1.0])
    with pytest.raises(ValueError, match="^speeds_mph"):
        fm.mean_square_unit_C(default_grid(3.0), [0.0])
    with pytest.raises(ValueError, match="^input_filter"):
        predict_rms(C_HARD, [3.0, 6.0], vehicle="truck", input_filter=lambda om: np.nan * om)
    with pytest.raises(ValueError, match="^input_filter"):
        predict_rms(C_HARD, [3.0, 6.0], vehicle="truck", input_filter=0.5)
    with pytest.raises(ValueError, match="^coherence"):
        predict_rms(C_HARD, [3.0, 6.0], vehicle="truck", coherence=lambda om: 1.5 + 0 * om)


def test_input_filter_and_params():
    base = predict_rms(C_SOFT, 3.0, vehicle="truck")
    half = predict_rms(C_SOFT, 3.0, vehicle="truck", input_filter=lambda om: 0.5)
    phase = predict_rms(C_SOFT, 3.0, vehicle="truck", input_filter=lambda om: np.exp(2j * om))
    for ch in base:
        assert half[ch] == pytest.approx(0.5 * base[ch], rel=1e-12)
        assert phase[ch] == pytest.approx(base[ch], rel=1e-12)
    p_half = predict_psd(C_SOFT, 3.0, vehicle="truck", input_filter=lambda om: 0.5 + 0 * om).rms()
    for ch in base:
        assert p_half[ch] == pytest.approx(0.5 * base[ch], rel=1e-9)
    stiff = predict_rms(C_SOFT, 3.0, vehicle="trailer", params={"k_tire": 2000.0})
    assert stiff["wheel"] != pytest.approx(predict_rms(C_SOFT, 3.0)["wheel"], rel=1e-3)
    st = models.structure("trailer", {"k_tire": 2000.0})
    assert predict_rms(C_SOFT, 3.0, structure=st)["wheel"] == pytest.approx(stiff["wheel"], rel=1e-12)


def test_measured_cross_spectrum_as_coherence():
    from linveh.terrain import Profile, cross_spectrum
    rng = np.random.default_rng(1)
    common = np.cumsum(rng.standard_normal(400)) * 0.01
    left = Profile(common + 0.002 * rng.standard_normal(400), 1.25, name="L")
    right = Profile(common + 0.002 * rng.standard_normal(400), 1.25, name="R")
    cs = cross_spectrum(left, right)
    g = coherence_function(cs)
    om = np.array([cs.f[3], cs.f[-1] * 2])
    val = g(om)
    assert val[0] == pytest.approx(cs.co[3] - 1j * cs.quad[3])
    assert val[1] == 0.0                                      # beyond the measured band: 0
    r_meas = predict_rms(C_HARD, 3.0, vehicle="truck", coherence=cs)
    r0 = predict_rms(C_HARD, 3.0, vehicle="truck")
    assert r_meas["roll"] < r0["roll"]                        # correlated long waves: less roll


def test_predicted_psd_object():
    p = predict_psd(C_SOFT, 3.0, vehicle="truck")
    assert isinstance(p, PredictedPSD)
    assert p.units == {"bounce": "g^2/Hz", "pitch": "(rad/s^2)^2/Hz", "roll": "(rad/s^2)^2/Hz"}
    assert p.rms_units["bounce"] == "g"
    r = p.rms()
    assert r == pytest.approx(predict_rms(C_SOFT, 3.0, vehicle="truck"), rel=1e-12)
    sub = p.rms((1.0, 10.0))
    assert all(sub[ch] < r[ch] for ch in r)
    with pytest.raises(ValueError, match="band_hz"):
        p.rms((0.1, 10.0))
    fig = p.plot()
    assert len(fig.axes) == 3 and "Hz" in fig.axes[0].get_ylabel()


# ----------------------------------------------------------------------------- the seed
#: Standard gravity (in/s²) from its definition, 9.80665 m/s² exactly: not linveh's constant.
_G_IN_S2_DEFINED = 9.80665 / 0.0254


def _trailer_band_rms_by_hand(C_ft, speed_mph, band_hz=SEED_BAND_HZ):
    """Band RMS of the seed's trailer built by hand from Table D-3 (Parseval, adaptive quadrature).

    Independent of linveh's model building, modal evaluation, frequency grid and unit constants:
    the 2-dof equations m_b z_b'' = −k_s(z_b − z_w) − c_s(z_b' − z_w'), m_w z_w'' = k_s(z_b − z_w) +
    c_s(z_b' − z_w') − k_t(z_w − z_r) − c_t(z_w' − z_r'), the road's one-sided elevation PSD C·V/f²
    (ft²/Hz, from P(Ω) = C·Ω⁻², Ω in cycles/ft: REFERENCE.md), bounce and wheel in g of 9.80665 m/s²,
    pitch = z_b''/180 in (the hitch arm, Table E-2).
    """
    from scipy.integrate import quad
    d = TABLE_D3
    M = np.diag([d["m_body"], d["m_wheel"]])
    K = np.array([[d["k_susp"], -d["k_susp"]], [-d["k_susp"], d["k_susp"] + d["k_tire"]]])
    Cd = np.array([[d["c_susp"], -d["c_susp"]], [-d["c_susp"], d["c_susp"] + d["c_tire"]]])
    V_ft_s = speed_mph * 5280.0 / 3600.0

    def psd(f, i, scale):
        s = 2j * np.pi * f
        acc = s * s * np.linalg.solve(K + s * Cd + s * s * M, np.array([0.0, d["k_tire"] + s * d["c_tire"]]))
        return abs(acc[i] * scale) ** 2 * C_ft * V_ft_s / f ** 2 * 144.0     # (unit)²/Hz
    edges = np.geomspace(*band_hz, 41)
    out = {}
    for ch, i, scale in (("bounce", 0, 1 / _G_IN_S2_DEFINED), ("pitch", 0, 1 / 180.0), ("wheel", 1, 1 / _G_IN_S2_DEFINED)):
        out[ch] = float(np.sqrt(sum(quad(psd, a, b, args=(i, scale), epsabs=0, epsrel=1e-10, limit=200)[0]
                                    for a, b in zip(edges[:-1], edges[1:]))))
    return out


def test_trailer_table_D5_within_4_percent():
    """Table D-5 within 4 % (the seed's printed values and its method), and — guarding both directions
    of a small error the 4 % band cannot see (one value sits at 0.969) — within 1e-4 of the trailer built
    by hand (:func:`_trailer_band_rms_by_hand`). 1e-4 holds the default grid's quadrature error (3e-6
    measured) and linveh's g = 386.09 against the defined 386.0886 in/s² (4e-6); a 1 % error in g, a
    mass or a stiffness is 100 times that."""
    for (surface, speed), ref in TABLE_D5["trailer"].items():
        got = predict_rms(C_LINEAR[surface], speed, vehicle="trailer")
        by_hand = _trailer_band_rms_by_hand(C_LINEAR[surface], speed)
        for ch, v in ref.items():
            assert got[ch] / v == pytest.approx(1.0, abs=0.04), (surface, speed, ch, got[ch], v)
            assert got[ch] == pytest.approx(by_hand[ch], rel=1e-4), (surface, speed, ch, got[ch], by_hand[ch])


def test_truck_pitch_roll_3mph_within_5_percent():
    for (surface, speed), ref in TABLE_D5["truck"].items():
        if speed != 3.0:
            continue
        got = predict_rms(C_LINEAR[surface], speed, vehicle="truck")
        for ch in ("pitch", "roll"):
            assert got[ch] / ref[ch] == pytest.approx(1.0, abs=0.05), (surface, ch, got[ch], ref[ch])


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kw, name", [
    (dict(C=0.0), "C"), (dict(C=-1e-4), "C"), (dict(C=[1e-4, -1e-4]), "C"),
    (dict(speed=0.0), "speed"), (dict(speed=-3.0), "speed"),
    (dict(band_hz=(5.0, 5.0)), "band_hz"), (dict(band_hz=(10.0, 1.0)), "band_hz"),
    (dict(coherence=1.5), "coherence"), (dict(coherence=-1.01), "coherence"),
    (dict(coherence=lambda om: 2.0 + 0 * om), "coherence"), (dict(coherence="high"), "coherence"),
    (dict(vehicle="bus"), "vehicle"),
])
def test_bad_input_raises_naming_it(kw, name):
    args = dict(C=C_HARD, speed=3.0, vehicle="truck")
    args.update(kw)
    C, speed = args.pop("C"), args.pop("speed")
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        predict_rms(C, speed, **args)
    if "band_hz" not in kw and not isinstance(C, list):
        with pytest.raises(ValueError, match=rf"^{name}\b"):
            predict_psd(C, speed, **args)
