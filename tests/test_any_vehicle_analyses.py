"""Every analysis on a vehicle that is not one of the seed's (issue 14).

The vehicles here are built in the test: a three-axle pitch-plane truck (one track; tires 0,
140 and 190 in behind the first axle) as a :class:`linveh.models.VehicleStructure` from its
force elements, a two-track variant (six tires), a three-track variant (coherence between
every pair of tracks), and the same truck as a ``.toml`` description for the command line.
The seed's numbers are checked unchanged by the existing test files (test_nonlinear.py,
test_frequency.py, test_shake.py, test_cli.py, test_study.py) and, for the soil derivation,
below.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from linveh import models
from linveh.data import seed_values as sv
from linveh.frequency import FrequencyModel, default_grid, frequency_model, predict_psd, predict_rms
from linveh.nonlinear import simulate
from linveh.nonlinear.core import following_tires, run
from linveh.nonlinear.soil import SoilParams, TireSoils
from linveh.params import Parameter, ParameterSet
from linveh.shake.sequence import default_test_sequence, shake_sequence, seed_test_sequence
from linveh.shake.simulate import shake_test
from linveh.spectral_inputs import input_csd
from linveh.units import G_IN_S2, mph_to_ft_s

# ----------------------------------------------------------------------------- test vehicles
#: body point of each axle: x forward of the c.g. (in); the tires' x behind the first axle
#: follow (0, 140, 190 in).
AXLE_X_IN = (80.0, -60.0, -110.0)
M_BODY, I_BODY = 20.0, 60000.0            # lb s^2/in, lb s^2 in
M_AXLE = (1.8, 1.6, 1.6)                  # lb s^2/in
K_SUSP, C_SUSP = (700.0, 650.0, 650.0), (14.0, 13.0, 13.0)   # lb/in, lb s/in
K_TIRE, C_TIRE = 3400.0, 0.7              # lb/in, lb s/in


def _params():
    ps = [Parameter("m_body", M_BODY, "lb*s^2/in", "test", min=0.0),
          Parameter("g", G_IN_S2, "in/s^2", "linveh.units.G_IN_S2", min=1e-6)]
    return ParameterSet(ps, name="three_axle_test")


def three_axle_structure(track_y_in=(0.0,), name="three_axle_test"):
    """Pitch-plane three-axle truck; each axle a bounce dof carrying one tire per track.

    dofs z_b (in), theta_b (rad, nose up), z_1..z_3 (in); suspension i compression
    = z_i - (z_b + x_i theta_b); tire j of axle i on track y: wheel centre z_i.
    """
    n = 5
    M = np.diag([M_BODY, I_BODY, *M_AXLE])
    S = np.zeros((3, n))
    for i, x in enumerate(AXLE_X_IN):
        S[i, 0], S[i, 1], S[i, 2 + i] = -1.0, -x, 1.0
    tires, T, tx, ty, kt, ct = [], [], [], [], [], []
    for i in range(3):
        for j, y in enumerate(track_y_in):
            tires.append(f"a{i + 1}" if len(track_y_in) == 1 else f"a{i + 1}t{j}")
            row = np.zeros(n)
            row[2 + i] = 1.0
            T.append(row)
            tx.append(AXLE_X_IN[0] - AXLE_X_IN[i])
            ty.append(y)
            kt.append(K_TIRE / len(track_y_in))
            ct.append(C_TIRE / len(track_y_in))
    T = np.array(T)
    Fg = -G_IN_S2 * np.array([M_BODY, 0.0, *M_AXLE])
    e = np.eye(n)
    mats = dict(M=M, S=S, T=T, k_susp=np.array(K_SUSP), c_susp=np.array(C_SUSP), k_tire=np.array(kt),
                c_tire=np.array(ct), Fg=Fg, dofs=("z_b", "theta_b", "z_1", "z_2", "z_3"),
                dof_units=("in", "rad", "in", "in", "in"), susp=("s1", "s2", "s3"), tires=tuple(tires),
                tire_x_in=np.array(tx), tire_y_in=np.array(ty),
                outputs={"bounce": (e[0], "g", 1.0 / G_IN_S2), "pitch": (e[1], "rad/s^2", 1.0)})
    return models.structure_from_matrices(name, mats, _params())


@pytest.fixture(scope="module")
def st3():
    return three_axle_structure()


def _trapz_weights(f):
    q = np.zeros(f.size)
    q[1:] += 0.5 * np.diff(f)
    q[:-1] += 0.5 * np.diff(f)
    return q


# ----------------------------------------------------------------------------- frequency domain
def test_three_axle_predict_rms_equals_explicit_input_matrix(st3):
    """predict_rms delays every axle behind the first by x/V: equal to ∫ diag(H S_u Hᴴ) df with the
    explicit cross-spectral matrix of input_csd on the same grid."""
    V = 8.0
    fm = FrequencyModel(st3)
    f = default_grid(V, (0.318, 31.8), float(np.ptp(st3.tire_x_in)))
    Su = input_csd(f, V, st3.tire_x_in, st3.tire_y_in)
    G = 144.0 * mph_to_ft_s(V) / f ** 2                        # in^2/Hz per ft of C
    ref = _trapz_weights(f) @ (fm.output_psd(f, Su) * G[:, None])
    rms = predict_rms(2.3e-4, V, structure=st3)
    for i, ch in enumerate(fm.outputs):
        assert rms[ch] == pytest.approx(np.sqrt(2.3e-4 * ref[i]), rel=1e-9), ch
    # the lags matter: without them (all tires at the first axle) the pitch differs a lot
    import dataclasses
    flat = dataclasses.replace(st3, tire_x_in=np.zeros(3))
    assert predict_rms(2.3e-4, V, structure=flat)["pitch"] < 0.8 * rms["pitch"]


@pytest.mark.parametrize("tracks", [(30.0, -30.0), (40.0, 0.0, -40.0)], ids=["two", "three"])
def test_coherence_between_every_pair_of_tracks(tracks):
    """Two and three tracks, three axles: the track-sum form of predict_psd equals H S_u Hᴴ with
    coherence γ between every pair of tracks (left one to right one)."""
    st = three_axle_structure(tracks)
    fm = FrequencyModel(st)
    V, coh = 6.0, 0.55
    f = np.geomspace(0.4, 25.0, 300)
    got = predict_psd(1e-4, V, structure=st, f_hz=f, coherence=coh)
    Su = input_csd(f, V, st.tire_x_in, st.tire_y_in, coherence=coh)
    ref = fm.output_psd(f, Su) * (144.0 * 1e-4 * mph_to_ft_s(V) / f ** 2)[:, None]
    for i, ch in enumerate(fm.outputs):
        np.testing.assert_allclose(got.psd[ch], ref[:, i], rtol=1e-9, atol=1e-15 * ref[:, i].max())
    # coherence changes the answer (the pitch sees every track alike; a symmetric model's bounce
    # grows with coherence)
    assert predict_rms(1e-4, V, structure=st, coherence=coh)["bounce"] > \
        predict_rms(1e-4, V, structure=st)["bounce"]
    if len(tracks) == 3:
        # one constant γ on every pair is a valid input spectrum only for γ >= -1/2: refused, named
        with pytest.raises(ValueError, match="^coherence: with 3 tracks"):
            predict_rms(1e-4, V, structure=st, coherence=-0.6)


def test_frequency_model_takes_a_vehicle_object_and_a_structure(st3):
    from linveh.vehicles import get_vehicle
    truck = get_vehicle("truck")
    assert frequency_model(truck) is frequency_model("truck")           # cached by the vehicle key
    assert predict_rms(2.3e-4, 3.0, vehicle=truck) == predict_rms(2.3e-4, 3.0, vehicle="truck")
    a = predict_rms(2.3e-4, 3.0, vehicle=st3)
    b = predict_rms(2.3e-4, 3.0, structure=st3)
    assert a == b
    assert predict_psd(2.3e-4, 3.0, vehicle=st3).vehicle == "three_axle_test"


# ----------------------------------------------------------------------------- time domain
def test_following_tires_chain(st3):
    assert following_tires(st3) == {1: (0, 140.0), 2: (1, 50.0)}
    st6 = three_axle_structure((30.0, -30.0))
    # each track its own chain (tires a1t0, a1t1, a2t0, ...)
    assert following_tires(st6) == {2: (0, 140.0), 3: (1, 140.0), 4: (2, 50.0), 5: (3, 50.0)}
    assert following_tires(models.structure("truck")) == {2: (0, 112.0), 3: (1, 112.0)}
    assert following_tires(models.structure("trailer")) == {}


def test_soil_chain_second_and_third_tire_on_compacted_soil(st3):
    """Three axles on one track over soft soil: the second tire runs on the soil of the first
    (delayed 140 in / V), the third on that of the second (50 in / V), never below it."""
    V = 3.0
    soil = SoilParams.from_tire(30.0, 0.8, 9.0, 0.25, 37000.0)
    # a softer soil under the middle tire: it digs a deeper rut than the first one
    soils = TireSoils({"a1": soil, "a2": soil.replace(P=0.4 * soil.P), "a3": soil})
    t = np.arange(5001) * 1e-3
    rng = np.random.default_rng(4)
    # a 1.5 in bump 0.2 s long at t = 0.3 s on a slightly rough road; the tires behind meet it
    # 140 and 190 in later (one track)
    bump = np.where(np.abs(t - 0.4) < 0.1, 0.75 * (1 + np.cos(np.pi * (t - 0.4) / 0.1)), 0.0)
    z0 = bump + np.cumsum(rng.standard_normal(t.size)) * 1e-3
    from linveh.units import IN_PER_FT
    v_in_s = mph_to_ft_s(V) * IN_PER_FT
    zr = np.array([np.interp(t - x / v_in_s, t, z0, left=0.0) for x in (0.0, 140.0, 190.0)])
    vr = np.gradient(zr, t, axis=1)
    sim = run(st3, t, zr, vr, soil=soils, speed_mph=V)
    assert sim.old_in.shape == (2, t.size)
    for k, (ahead, gap) in enumerate(((0, 140.0), (1, 50.0))):
        tau = gap / v_in_s
        for tk in (1.5, 2.2, 2.9):
            i = np.searchsorted(t, tk)
            assert sim.old_in[k, i] == pytest.approx(np.interp(t[i] - tau, t, sim.ymax_in[ahead]), rel=1e-6,
                                                     abs=1e-12)
        # the following tire's memory never falls below the compacted soil it meets
        assert np.all(sim.ymax_in[ahead + 1] >= sim.old_in[k] - 1e-9)
        # at the static start it meets the soil the tire ahead left at rest
        assert sim.old_in[k, 0] == pytest.approx(sim.ymax_in[ahead, 0], rel=1e-10)
    # at rest a following tire meets the rut of the tire ahead: its memory is at least that deep and
    # it sinks no deeper than its memory (it rides the compacted soil elastically or deepens it)
    y0, s0 = sim.ymax_in[:, 0], sim.soil_sinkage_in[:, 0]
    assert y0[2] >= y0[1] - 1e-9 and y0[1] >= y0[0] - 1e-9 and y0[0] > 0
    assert np.all(s0 <= y0 + 1e-9)
    # the third tire meets the deeper rut the second one left, not the first one's: a chain, not a star
    assert y0[1] > 1.2 * y0[0]
    for tk in (1.0, 4.5):
        i = np.searchsorted(t, tk)
        first = np.interp(t[i] - 190.0 / v_in_s, t, sim.ymax_in[0])
        assert sim.old_in[1, i] > 1.2 * first


def test_soil_per_tire_and_from_tire_equals_the_seed_derivation():
    # from_seed of the seed's two: today's numbers (bit for bit: the same expression)
    tr = SoilParams.from_seed("trailer")
    assert tr.P == 715.0 and tr.R == 35000.0 and tr.rt_in == 14.1
    tk = SoilParams.from_seed("truck")
    b3 = sv.TABLE_B3
    assert tk.P == 715.0 * 0.90 / 0.66 * np.sqrt(28.2 / 35.1 * 10.75 / 8.3)
    a = b3["area_truck_ft2"] / np.pi
    assert tk.m_e == b3["c1"] * b3["rho_lb_s2_ft4"] * a ** 1.5 / 12.0
    assert tk == SoilParams.from_tire(35.1, 0.90, 10.75, 0.27, 39680.0)
    assert tk.P == pytest.approx(sv.TABLE_2["truck"]["consolidation_lb_in"], rel=0.01)
    with pytest.raises(ValueError, match="^width_in"):
        SoilParams.from_tire(30.0, 0.8, -9.0, 0.25, 37000.0)
    # a different soil under each tire: the softer front soil sinks more at rest
    st = three_axle_structure()
    hard = SoilParams.from_tire(30.0, 0.8, 9.0, 0.25, 37000.0)
    soft = hard.replace(P=0.5 * hard.P)
    t = np.arange(11) * 1e-3
    z = np.zeros((3, t.size))
    same = run(st, t, z, z, soil=hard, speed_mph=0.0)
    mixed = run(st, t, z, z, soil=TireSoils({"a1": soft, "a2": hard, "a3": hard}), speed_mph=0.0)
    assert mixed.soil_sinkage_in[0, 0] > 1.5 * same.soil_sinkage_in[0, 0]
    with pytest.raises(ValueError, match="a3"):
        run(st, t, z, z, soil=TireSoils({"a1": soft, "a2": hard}), speed_mph=0.0)


def test_simulate_rigid_and_soil_with_lift_off(st3):
    rough = simulate(st3, 10.0, 2e-3, duration_s=3.0, discard_s=0.5, seed=1)
    assert set(rough.rms()) == {"bounce", "pitch"}
    assert max(rough.separation_fraction.values()) > 0.01          # tires leave the ground
    assert set(rough.separation_fraction) == {"a1", "a2", "a3"}
    soil = SoilParams.from_tire(30.0, 0.8, 9.0, 0.25, 37000.0)
    soft = simulate(st3, 3.0, sv.C_SIMULATION["soft"], soil=soil, duration_s=3.0, discard_s=0.5, seed=1)
    assert soft.sim.old_in.shape[0] == 2 and soft.sim.ymax_in.shape[0] == 3
    assert np.all(np.isfinite(soft.outputs))
    # no soil tire data for a vehicle built from a structure: 'seed' is refused, named
    with pytest.raises(ValueError, match="^soil: .*no soil tire data"):
        simulate(st3, 3.0, 1e-4, soil="seed", duration_s=1.0, discard_s=0.1)
    # one profile per track of a one-track vehicle; a list of the wrong length is refused
    from linveh.terrain import seed_profile
    pr = seed_profile("soft", "center")
    r = simulate(st3, 3.0, [pr], duration_s=2.0, discard_s=0.5)
    assert np.all(np.isfinite(r.outputs))
    with pytest.raises(ValueError, match="^surface: expected 1 profile"):
        simulate(st3, 3.0, [pr, pr], duration_s=2.0, discard_s=0.5)


# ----------------------------------------------------------------------------- shake
def test_shake_every_input_of_a_new_vehicle(st3):
    seq = default_test_sequence(st3)
    assert seq.inputs == ("a1", "a2", "a3") and [l.label for l in seq.levels] == ["0.1g", "0.3g"]
    f = seq.freqs_hz[[2, 6, 15]]
    lin = shake_test(st3, f, ["0.3g"], list(seq.inputs))
    sim = shake_test(st3, f, ["0.3g"], list(seq.inputs), method="simulate")
    assert set(lin.inputs()) == {"a1", "a2", "a3"} and lin.channels() == ["bounce", "pitch"]
    np.testing.assert_allclose(sim.gain, lin.gain, rtol=5e-3)
    with pytest.raises(ValueError, match="^input: 'rf' is not a tire"):
        shake_test(st3, f, ["0.3g"], "rf")
    # the seed's sequences are unchanged and shake_sequence picks them
    for veh, inputs in (("truck", ("rf", "rr")), ("trailer", ("tire",))):
        got, seed = shake_sequence(veh), seed_test_sequence(veh)
        assert got.inputs == seed.inputs == inputs and got.levels == seed.levels
        assert np.array_equal(got.freqs_hz, seed.freqs_hz)
    with pytest.raises(ValueError, match="^vehicle: the seed shake-tested"):
        seed_test_sequence(st3)


# ----------------------------------------------------------------------------- description file + CLI
def _toml(path):
    """The three-axle truck as a description file (issue 14 contract format)."""
    lines = ['name = "three_axle_cli"', 'title = "three-axle pitch-plane truck (test)"', ""]
    params = [("m_body", M_BODY, "lb*s^2/in"), ("I_body", I_BODY, "lb*s^2*in")]
    params += [(f"m_axle{i + 1}", m, "lb*s^2/in") for i, m in enumerate(M_AXLE)]
    params += [(f"k_susp{i + 1}", k, "lb/in") for i, k in enumerate(K_SUSP)]
    params += [(f"c_susp{i + 1}", c, "lb*s/in") for i, c in enumerate(C_SUSP)]
    params += [("k_tire", K_TIRE, "lb/in"), ("c_tire", C_TIRE, "lb*s/in")]
    for name, value, unit in params:
        lines += ["[[parameters]]", f'name = "{name}"', f"value = {value!r}", f'unit = "{unit}"', "min = 0",
                  'source = "test"', ""]
    lines += ["[[coordinates]]", 'name = "z_b"', 'unit = "in"', "",
              "[[coordinates]]", 'name = "theta_b"', 'unit = "rad"', ""]
    for i in range(3):
        lines += ["[[coordinates]]", f'name = "z_{i + 1}"', 'unit = "in"', ""]
    lines += ["[[bodies]]", 'name = "body"', 'mass = "m_body"', 'z = "z_b"', 'pitch = "theta_b"',
              'I_pitch = "I_body"', ""]
    for i in range(3):
        lines += ["[[bodies]]", f'name = "axle{i + 1}"', f'mass = "m_axle{i + 1}"', f'z = "z_{i + 1}"', ""]
    for i, x in enumerate(AXLE_X_IN):
        lines += ["[[suspensions]]", f'name = "s{i + 1}"', f'k = "k_susp{i + 1}"', f'c = "c_susp{i + 1}"',
                  f'wheel_side = {{ body = "axle{i + 1}", x_in = 0, y_in = 0 }}',
                  f'body_side = {{ body = "body", x_in = {x!r}, y_in = 0 }}', ""]
    lines += ["[[tracks]]", 'name = "center"', "y_in = 0", ""]
    for i, x in enumerate(AXLE_X_IN):
        lines += ["[[tires]]", f'name = "a{i + 1}"', f'body = "axle{i + 1}"', 'track = "center"',
                  f"x_behind_front_in = {AXLE_X_IN[0] - x!r}", 'k = "k_tire"', 'c = "c_tire"', ""]
    lines += ["[[outputs]]", 'name = "bounce"', 'unit = "g"', 'coordinate = "z_b"', "",
              "[[outputs]]", 'name = "pitch"', 'unit = "rad/s^2"', 'coordinate = "theta_b"', ""]
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


@pytest.fixture
def toml_path(tmp_path):
    path = _toml(tmp_path / "three_axle.toml")
    from linveh.vehicles import get_vehicle
    try:
        get_vehicle(str(path))
    except ValueError as e:             # pragma: no cover - until the description files land
        if "vehicle: expected one of" in str(e):
            pytest.skip("vehicle description files not supported yet by linveh.vehicles")
        raise
    return path


def test_description_file_analyses_match_the_structure(toml_path, st3):
    """The .toml truck gives the same predictions as the hand-built structure."""
    a = predict_rms(2.3e-4, 5.0, vehicle=str(toml_path))
    b = predict_rms(2.3e-4, 5.0, structure=st3)
    for ch in b:
        assert a[ch] == pytest.approx(b[ch], rel=1e-9), ch


def test_cli_predict_and_modes_on_a_description_file(toml_path, st3, capsys):
    from linveh.cli import main
    assert main(["predict", "--vehicle", str(toml_path), "--C", "0.00023", "--speed", "5", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    ref = predict_rms(2.3e-4, 5.0, structure=st3)
    assert set(got) == set(ref)
    for ch in ref:
        assert got[ch] == pytest.approx(ref[ch], rel=1e-3)
    # one track: coherence refused, named, from n_tracks
    assert main(["predict", "--vehicle", str(toml_path), "--C", "0.00023", "--speed", "5",
                 "--coherence", "0.5"]) == 2
    assert "three_axle_cli runs on one track" in capsys.readouterr().err
    assert main(["modes", "--vehicle", str(toml_path)]) == 0
    out = capsys.readouterr().out
    hz = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(st3.M, st3.K)).real)) / (2 * np.pi)
    for f in hz:
        assert f"{f:.3f}" in out


def test_cli_vehicle_errors_and_help(capsys):
    from linveh.cli import main
    assert main(["predict", "--vehicle", "no_such_car", "--C", "1e-5", "--speed", "3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--vehicle" in err and ".toml" in err
    assert main(["simulate", "--help"]) == 0
    out = capsys.readouterr().out
    assert "NAME|FILE" in out and ".toml/.json description file of the vehicle model (default: trailer)" in " ".join(out.split())


def test_cli_simulate_on_a_description_file(toml_path, capsys):
    from linveh.cli import main
    assert main(["simulate", "--vehicle", str(toml_path), "--C", "0.0002", "--speed", "5", "--duration", "1.5",
                 "--discard", "0.5", "--seed", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["vehicle"] == "three_axle_cli" and set(out["rms"]) == {"bounce", "pitch"}
    assert out["units"] == {"bounce": "g", "pitch": "rad/s^2"} and set(out["separation_fraction"]) == {"a1", "a2", "a3"}
    # a one-track vehicle given a left,right pair: refused, named
    assert main(["simulate", "--vehicle", str(toml_path), "--profile", "soft:left,soft:right", "--speed", "3"]) == 2
    assert "three_axle_cli runs on one track" in capsys.readouterr().err


def test_study_on_a_description_file_next_to_the_spec(toml_path, tmp_path):
    """A spec file names its vehicle by a path relative to its own folder; parameters are checked
    against that vehicle's defaults."""
    from linveh.study import SpecError, load_spec, run_study
    spec = {"name": "three axles", "vehicle": toml_path.name, "seed": 1,
            "vary": {"speed_mph": [5.0, 10.0], "param.k_susp2": [500.0, 900.0]}, "fixed": {"C_ft": 0.0001},
            "outputs": ["predict_rms", {"kind": "shake_test", "freqs_hz": [1.5, 8.0], "levels": ["0.3g"]}]}
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(spec), encoding="utf-8")
    sp = load_spec(path)
    assert sp.vehicle == str(toml_path.resolve())
    res = run_study(path, client="serial")
    df = res.to_frame()
    rms = df[(df.output == "predict_rms") & (df.speed_mph == 10.0) & (df["param.k_susp2"] == 900.0)]
    ref = predict_rms(1e-4, 10.0, vehicle=str(toml_path), params={"k_susp2": 900.0})
    assert dict(zip(rms.channel, rms.value)) == pytest.approx(ref, rel=1e-12)
    assert set(df[df.output == "shake_test"].quantity.str.split(",").str[-1]) == {"a1", "a2", "a3"}
    for change, key in (({"vary": {"speed_mph": [5.0], "param.k_susp_front": [1.0]}}, "vary.param.k_susp_front"),
                        ({"vary": {"speed_mph": [5.0], "param.k_susp2": [-1.0]}}, "vary.param.k_susp2[0]"),
                        ({"vehicle": "../elsewhere.toml"}, "vehicle"), ({"vehicle": "bus"}, "vehicle")):
        path.write_text(json.dumps(dict(spec, **change)), encoding="utf-8")
        with pytest.raises(SpecError, match=re.escape(f"key {key!r}")):
            load_spec(path)


def test_shipped_three_axle_truck_runs_every_analysis():
    """The shipped three-axle truck (H4's description): seed soil under every tire with the chain,
    its default shake sequence over every tire, and the CLI."""
    from linveh.vehicles import get_vehicle, shipped_vehicles
    if "three_axle_truck" not in shipped_vehicles():      # pragma: no cover - until it is shipped
        pytest.skip("three_axle_truck not shipped yet")
    v = get_vehicle("three_axle_truck")
    st = v.structure()
    chain = following_tires(st)
    assert len(chain) == 2 and all(gap > 0 for _, gap in chain.values())
    r = simulate("three_axle_truck", 3.0, sv.C_SIMULATION["soft"], soil="seed", duration_s=2.0, discard_s=0.5,
                 seed=2)
    assert set(r.rms()) == set(v.channels) and r.sim.old_in.shape[0] == 2
    assert r.soil == SoilParams.from_tire(**v.soil_tire)
    seq = shake_sequence("three_axle_truck")
    assert seq.inputs == v.shake_inputs and seq.freqs_hz[0] == 0.5
    res = shake_test("three_axle_truck", seq.freqs_hz[:4], list(seq.levels)[:1], list(seq.inputs))
    assert set(res.inputs()) == set(v.shake_inputs) and set(res.channels()) == set(v.channels)


def test_shake_plot_labels_a_non_seed_channel_in_its_own_unit():
    import matplotlib
    matplotlib.use("Agg")
    from linveh.shake.plot import plot_shake
    from linveh.shake.simulate import shake_test
    fig = plot_shake(shake_test("three_axle_truck", [1.0, 5.0], ["0.1g"], input="front"))
    labels = [a.get_ylabel() for a in fig.axes if a.get_ylabel().startswith("gain")]
    assert "gain seat, g/g" in labels and "gain pitch, (rad/s²)/g" in labels, labels
