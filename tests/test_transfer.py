"""linveh.transfer: vectorized elevation responses, transfer functions, Bode data."""

import dataclasses

import numpy as np
import pytest

import control

from linveh import models as lm
from linveh import transfer as lt

TRUCK_OUT = ["bounce", "pitch", "roll"]
TIRES = ["fl", "fr", "rl", "rr"]


def _reference(sys, f, outputs, tires):
    w = 2 * np.pi * f
    R = control.frequency_response(sys, w).complex
    o = list(sys.output_labels)
    i = list(sys.input_labels)
    return np.stack([[R[o.index(out), i.index("zr_" + t)] + 1j * w * R[o.index(out), i.index("vr_" + t)]
                      for t in tires] for out in outputs])


@pytest.mark.parametrize("vehicle", lm.VEHICLES)
def test_elevation_response_equals_control_frequency_response(vehicle):
    sys = lm.model(vehicle)
    f = np.logspace(-1, np.log10(50), 300)
    outs = list(sys.output_labels)          # every output, including x_, susp_, tire_
    tires = [u[3:] for u in sys.input_labels if u.startswith("zr_")]
    H = lt.elevation_response(sys, f, outputs=outs)
    ref = _reference(sys, f, outs, tires)
    assert H.shape == (len(outs), len(tires), f.size)
    scale = np.abs(ref).max(axis=-1, keepdims=True) + 1e-300
    assert np.max(np.abs(H - ref) / scale) < 1e-9
    nz = np.abs(ref) > 1e-3 * scale       # pointwise where not roundoff-dominated
    assert np.max(np.abs(H - ref)[nz] / np.abs(ref)[nz]) < 1e-9


def test_elevation_response_physics():
    f = np.array([1e-3, 0.5, 5.0, 40.0])
    H = lt.elevation_response("truck", f, outputs=TRUCK_OUT + ["x_z_b"])
    # left/right symmetry: same bounce and pitch, opposite roll
    np.testing.assert_allclose(H[0, 0], H[0, 1], rtol=1e-8)
    np.testing.assert_allclose(H[1, 2], H[1, 3], rtol=1e-8)
    np.testing.assert_allclose(H[2, 0], -H[2, 1], rtol=1e-8)
    # quasi-static: accelerations vanish, the four tires together lift the body by 1 in
    assert np.all(np.abs(H[:3, :, 0]) < 1e-6)
    assert abs(H[3, :, 0].sum() - 1.0) < 1e-6
    # a front input pitches the nose up at low frequency (positive x_theta)
    Hth = lt.elevation_response("truck", [1e-3], outputs=["x_theta_b"], tires=["fl"])
    assert Hth[0, 0, 0].real > 0


def test_road_tf_matches_elevation_response_all_15():
    f = np.logspace(-1, np.log10(50), 200)
    w = 2 * np.pi * f
    for vehicle, outs, tires in (("truck", TRUCK_OUT, TIRES), ("trailer", ["bounce", "pitch", "wheel"], ["tire"])):
        H = lt.elevation_response(vehicle, f, outs, tires)
        for i, o in enumerate(outs):
            for j, t in enumerate(tires):
                tf = lt.road_tf(vehicle, o, t)
                assert isinstance(tf, control.TransferFunction)
                v = tf(1j * w)
                assert np.max(np.abs(v - H[i, j]) / np.abs(H[i, j]).max()) < 1e-8, (vehicle, o, t)


def test_road_tf_wheel_is_improper_and_bounce_proper():
    tw = lt.road_tf("trailer", "wheel", "tire")
    tb = lt.road_tf("trailer", "bounce", "tire")
    assert len(tw.num[0][0]) == len(tw.den[0][0]) + 1
    assert len(tb.num[0][0]) <= len(tb.den[0][0])


def test_bad_arguments():
    with pytest.raises(ValueError, match="outputs"):
        lt.elevation_response("trailer", [1.0], outputs=["yaw"])
    with pytest.raises(ValueError, match="tires"):
        lt.elevation_response("truck", [1.0], tires=["lf"])
    with pytest.raises(ValueError, match="f_hz"):
        lt.elevation_response("truck", [-1.0])


def test_bode_data_and_plot():
    bd = lt.bode("truck")
    assert bd.magnitude.shape == (3, 4, bd.f_hz.size) and bd.units == ["g", "rad/s^2", "rad/s^2"]
    i = bd.f_hz.searchsorted(1.4)
    assert bd.magnitude[0, 0, i] > bd.magnitude[0, 0, 0]
    fig = bd.plot(output="bounce", tire="fl")
    ax = fig.axes
    assert "Hz" in ax[-1].get_xlabel() and "g/in" in ax[0].get_ylabel()
    with pytest.raises(ValueError, match="output"):
        bd.plot(output="yaw")


def test_vectorized_response_across_chunks_equals_pointwise():
    """More frequencies than one batch (_CHUNK): every chunk equals the point-by-point solution."""
    sys = lm.model("truck_trailer")
    f = np.logspace(-1, 2, lt._CHUNK + 7)
    H = lt.elevation_response(sys, f)
    for k in (0, lt._CHUNK - 1, lt._CHUNK, f.size - 1):
        np.testing.assert_allclose(H[..., k], lt.elevation_response(sys, f[k:k + 1])[..., 0], rtol=1e-10, atol=1e-14)


def test_symmetric_tire_groups_and_grid_plot():
    """The truck's mirror tires are equal up to sign (roll opposite); the grid figure draws each group once."""
    bd = lt.bode("truck")
    assert lt.symmetric_tire_groups(bd) == [("fl", "fr"), ("rl", "rr")]
    i_roll, i_b = bd.outputs.index("roll"), bd.outputs.index("bounce")
    np.testing.assert_allclose(bd.magnitude[:, 0], bd.magnitude[:, 1], rtol=1e-9)
    dph_roll = (bd.phase_deg[i_roll, 1] - bd.phase_deg[i_roll, 0]) % 360.0
    np.testing.assert_allclose(np.minimum(dph_roll, 360 - dph_roll), 180.0, atol=1e-6)
    np.testing.assert_allclose(bd.phase_deg[i_b, 1], bd.phase_deg[i_b, 0], atol=1e-6)
    assert lt.symmetric_tire_groups(lt.bode("trailer")) == [("tire",)]
    # an asymmetric truck (left rate doubled) keeps all four tires apart
    st = lm.structure("truck")
    k = st.k_tire.copy()
    k[0] *= 2
    asym = dataclasses.replace(st, k_tire=k)
    assert len(lt.symmetric_tire_groups(lt.bode(asym))) == 4
    # curves start in (-90, 270] deg; phase ticks on multiples of 90 deg; legend off the axes
    assert np.all((bd.phase_deg[..., 0] > -90) & (bd.phase_deg[..., 0] <= 270))
    fig = bd.plot(tire=["fl", "rl"], labels={"fl": "tire fl = fr", "rl": "tire rl = rr"})
    axes = fig.axes
    assert len(axes) == 6
    for ax in axes[3:]:
        ticks = ax.get_yticks()
        assert ticks.size >= 2 and np.allclose(np.mod(ticks, 90.0), 0.0)
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["tire fl = fr", "tire rl = rr"]
    assert "rad/s²/in" in axes[1].get_ylabel()
    fmt = axes[0].yaxis.get_major_formatter()                 # decades as plain text, no mathtext
    assert fmt(0.01) == "10⁻²" and fmt(10.0) == "10¹" and fmt(0.02) == ""


def test_coupling_check_structure():
    rows = lt.coupling_check(3.0, n_f=1500)
    by = {(r.vehicle, r.channel): r for r in rows}
    assert set(by) == {("truck", c) for c in TRUCK_OUT} | {("trailer", c) for c in ("bounce", "pitch", "wheel")}
    # point sprung mass (I_body = 0): the massless hinge passes no force
    for key in [("truck", c) for c in TRUCK_OUT] + [("trailer", "bounce"), ("trailer", "wheel")]:
        assert abs(by[key].change_pct) < 1e-8 and by[key].rms_from_other < 1e-12 * by[key].rms_alone
    # trailer pitch about the moving hitch sees the truck's motion
    assert by[("trailer", "pitch")].rms_from_other > 0
    # with pitch inertia, the truck feels the trailer in bounce and pitch, not in roll (symmetry)
    r = 0.1
    rows2 = lt.coupling_check(3.0, n_f=1500, params={"trailer_m_body": 1.63 * (1 - r),
                                                    "trailer_I_body": r * 1.63 * 180.0 ** 2})
    by2 = {(x.vehicle, x.channel): x for x in rows2}
    assert by2[("truck", "bounce")].rms_from_other > 0 and by2[("truck", "pitch")].rms_from_other > 0
    assert by2[("truck", "roll")].rms_from_other < 1e-12
    # the stand-alone trailer (fixed hitch) keeps its effective mass: same rms_alone
    assert by2[("trailer", "bounce")].rms_alone == pytest.approx(by[("trailer", "bounce")].rms_alone, rel=1e-12)
    with pytest.raises(ValueError, match="speed_mph"):
        lt.coupling_check(0.0)


def test_road_tfs_count():
    assert len(lt.road_tfs("truck")) == 12 and len(lt.road_tfs("trailer")) == 3
