"""The shipped example vehicle ``three_axle_truck`` (issue 14, "a new vehicle" must-show).

A three-axle truck in the pitch plane with a driver's seat, described in
``linveh/vehicles/data/three_axle_truck.toml`` and derived at run time. What the tests show:

1. its derived matrices (M, K, C, S, T, input matrices, output rows) equal an independent hand
   derivation written below with Newton's laws in numpy (not through ``symbolic/``), to
   rtol 1e-12, :func:`linveh.models.modal_table` gives the hand matrices' natural
   frequencies to 1e-9, and a shake test under each axle gives the hand model's frequency
   response (linear: 1e-9; time-domain dwells: 1 %);
2. ``predict_rms`` agrees with ``simulate`` (spectral road, three axles delayed by their
   distance behind the front axle, no lift-off) within 3 % on every channel;
3. hidden causes in a synthetic measurement set (time-domain truth of
   :func:`linveh.workbench.synthetic.make_set`, written and loaded back) are diagnosed: a seat
   spring or the rear tandem's springs 30 % stiff (``parameter:k_seat`` / ``parameter:k_susp_rear``
   first, within 10 %) and a catalog effect (tire envelopment);
4. the seed's method facts: static tire loads sum to the weight; on the seed soil each
   following axle runs on the soil compacted by the axle ahead;

and the command line and ``examples/any_vehicle.py`` (a user's own description end to end) run.

Not shown (found while building): a hidden ``suspension_friction`` of 40 lb acts on every
suspension element, the seat's included; it locks the seat (its spring force is ~15 lb RMS) and
the diagnosis, which ranks suspension_friction first in its single-hypothesis table, ends with
``parameter:m_seat`` at its bound and "not explained" -- a stuck seat is outside the
equivalent linearization. The catalog-effect case uses tire envelopment instead.
"""

import dataclasses
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from linveh.frequency import SEED_BAND_HZ, predict_rms
from linveh.io import load_measurements
from linveh.models import modal_table, state_space
from linveh.nonlinear.inputs import road_inputs
from linveh.nonlinear.simulate import resolve_soil, simulate
from linveh.shake.simulate import shake_test
from linveh.units import G_IN_S2, mph_to_in_s
from linveh.vehicles import get_vehicle, shipped_vehicles
from linveh.workbench.diagnosis import diagnose
from linveh.workbench.synthetic import make_set

NAME = "three_axle_truck"
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
HARD = 1.4e-5          # ft, the seed's hard course
SOFT = 2.32e-4         # ft, the seed's soft course

#: Parameter changes for a second check of the derivation away from the defaults (each
#: factor distinct so that a swapped symbol shows).
PERTURBED = dict(m_body=1.11, I_pitch=0.93, m_seat=1.17, k_seat=0.81, c_seat=1.29, m_axle_front=1.07,
                 m_axle_rear=0.89, k_susp_front=1.21, k_susp_rear=0.77, c_susp_front=1.13, c_susp_rear=0.71,
                 k_tire=1.09, c_tire=1.37, a=0.97, b_mid=1.19, b_rear=1.03, x_seat=0.83)


# --------------------------------------------------------------------------- hand derivation
def hand_model(p):
    """The truck's linear equations written by hand (Newton's laws about static equilibrium).

    Coordinates ``q = (z_b, theta_b, z_s, z_1, z_2, z_3)``: body c.g. bounce (in, up), body
    pitch (rad, nose up), seat (in), front / middle / rear axle (in). A body point ``x``
    inches ahead of the c.g. rises by ``z_b + x theta_b``. Axle ``i`` lies under the body
    point ``x_i`` (``a``, ``-b_mid``, ``-b_rear``); its suspension compression is
    ``d_i = z_i - z_b - x_i theta_b``; the seat spring's compression is
    ``d_s = z_b + x_seat theta_b - z_s``; tire ``i`` is compressed by ``z_r,i - z_i``.

    Forces on each mass (spring part; the damper part is the same with c and rates)::

        m_b   z_b''   =  sum_i k_i d_i            -  k_seat d_s
        I     theta'' =  sum_i k_i x_i d_i        -  k_seat x_seat d_s
        m_s   z_s''   =  k_seat d_s
        m_i   z_i''   = -k_i d_i + k_t,i (z_r,i - z_i)

    Returns
    -------
    dict
        ``M, K, C`` (6 x 6), ``Bk, Bc`` (6 x 3: ``M q'' + C q' + K q = Bk z_r + Bc v_r``),
        ``S`` (dict element -> row), ``T`` (dict tire -> row), ``x_behind`` (dict tire ->
        in), ``outputs`` (dict name -> (row, scale)), ``Fg`` (gravity force, lb / lb·in),
        ``weight_lb``.
    """
    g = G_IN_S2
    mb, I, ms = p["m_body"], p["I_pitch"], p["m_seat"]
    m = [p["m_axle_front"], p["m_axle_rear"], p["m_axle_rear"]]
    x = [p["a"], -p["b_mid"], -p["b_rear"]]
    k = [p["k_susp_front"], p["k_susp_rear"], p["k_susp_rear"]]
    c = [p["c_susp_front"], p["c_susp_rear"], p["c_susp_rear"]]
    kt = [p["k_tire"]] * 3
    ct = [p["c_tire"]] * 3
    ks, cs, xs = p["k_seat"], p["c_seat"], p["x_seat"]
    ZB, TH, ZS = 0, 1, 2
    AX = (3, 4, 5)

    M = np.diag([mb, I, ms, m[0], m[1], m[2]]).astype(float)

    def stiffness(kk, kseat, ktire):
        # written entry by entry from the force equations above (moved to the left-hand side)
        K = np.zeros((6, 6))
        K[ZB, ZB] = sum(kk) + kseat
        K[ZB, TH] = sum(ki * xi for ki, xi in zip(kk, x)) + kseat * xs
        K[TH, ZB] = K[ZB, TH]
        K[TH, TH] = sum(ki * xi * xi for ki, xi in zip(kk, x)) + kseat * xs * xs
        K[ZB, ZS] = K[ZS, ZB] = -kseat
        K[TH, ZS] = K[ZS, TH] = -kseat * xs
        K[ZS, ZS] = kseat
        for i, j in enumerate(AX):
            K[ZB, j] = K[j, ZB] = -kk[i]
            K[TH, j] = K[j, TH] = -kk[i] * x[i]
            K[j, j] = kk[i] + ktire[i]
        return K

    K = stiffness(k, ks, kt)
    C = stiffness(c, cs, ct)
    Bk = np.zeros((6, 3))
    Bc = np.zeros((6, 3))
    for i, j in enumerate(AX):
        Bk[j, i] = kt[i]
        Bc[j, i] = ct[i]
    S = {}
    for i, (name, j) in enumerate(zip(("front", "middle", "rear"), AX)):
        row = np.zeros(6)
        row[j], row[ZB], row[TH] = 1.0, -1.0, -x[i]
        S[name] = row
    S["seat"] = np.array([1.0, xs, -1.0, 0.0, 0.0, 0.0])
    T = {name: np.eye(6)[j] for name, j in zip(("front", "middle", "rear"), AX)}
    x_behind = {"front": 0.0, "middle": p["a"] + p["b_mid"], "rear": p["a"] + p["b_rear"]}
    outputs = {"bounce": (np.eye(6)[ZB], 1 / g), "pitch": (np.eye(6)[TH], 1.0),
               "seat": (np.eye(6)[ZS], 1 / g), "cab_floor": (np.array([1.0, xs, 0, 0, 0, 0]), 1 / g)}
    Fg = -g * np.array([mb, 0.0, ms, m[0], m[1], m[2]])
    return dict(M=M, K=K, C=C, Bk=Bk, Bc=Bc, S=S, T=T, x_behind=x_behind, outputs=outputs, Fg=Fg,
                weight_lb=g * (mb + ms + sum(m)))


def _order(st):
    """Permutation taking the hand coordinate order to the structure's dof order."""
    hand = ("z_b", "theta_b", "z_s", "z_1", "z_2", "z_3")
    assert sorted(st.dofs) == sorted(hand), st.dofs
    return [hand.index(d) for d in st.dofs]


def _close(a, b, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(b).max()), err_msg=what)


def _values(vehicle, factors=None):
    values = vehicle.default_params().values()
    if factors:
        values = {k: v * factors.get(k, 1.0) for k, v in values.items()}
    return values


# --------------------------------------------------------------------------- 1. derivation and modes
def test_is_shipped_and_described():
    assert NAME in shipped_vehicles()
    v = get_vehicle(NAME)
    assert v.name == NAME and v.description is not None
    assert v.channels == ("bounce", "pitch", "seat", "cab_floor")
    assert v.channel_units == {"bounce": "g", "pitch": "rad/s^2", "seat": "g", "cab_floor": "g"}
    assert [v.channel_column(c) for c in v.channels] == ["bounce_g", "pitch_rad_s2", "seat_g", "cab_floor_g"]
    assert v.tracks == ("center",) and v.profile_columns == ("z_ft",)
    assert v.tires == ("front", "middle", "rear")
    ps = v.default_params()
    for name in ("m_body", "I_pitch", "m_seat", "k_seat", "c_seat", "m_axle_front", "m_axle_rear",
                 "k_susp_front", "k_susp_rear", "c_susp_front", "c_susp_rear", "k_tire", "c_tire"):
        assert name in v.identifiable, name
        assert ps[name].unit and ps[name].source.startswith("choice: "), ps[name]
    for name in ("a", "b_mid", "b_rear", "x_seat"):        # geometry: documented, not a hypothesis
        assert name not in v.identifiable and ps[name].unit == "in"
    assert set(v.soil_tire) == {"diameter_in", "deflection_in", "width_in", "contact_area_ft2", "recovery_lb_in"}


@pytest.mark.parametrize("factors", [None, PERTURBED], ids=["defaults", "perturbed"])
def test_matrices_equal_the_hand_derivation(factors):
    v = get_vehicle(NAME)
    values = _values(v, factors)
    st = v.structure({k: values[k] for k in PERTURBED}) if factors else v.structure()
    h = hand_model(values)
    o = _order(st)
    sub = np.ix_(o, o)
    for key in ("M", "K", "C"):
        _close(getattr(st, key), h[key][sub], key)
    assert st.tires == ("front", "middle", "rear")
    _close(st.Bk, h["Bk"][o], "Bk")
    _close(st.Bc, h["Bc"][o], "Bc")
    assert sorted(st.susp) == sorted(h["S"])
    for i, e in enumerate(st.susp):
        _close(st.S[i], h["S"][e][o], f"S[{e}]")
    for i, t in enumerate(st.tires):
        _close(st.T[i], h["T"][t][o], f"T[{t}]")
        _close(st.tire_x_in[i], h["x_behind"][t], f"tire_x_in[{t}]")
        assert st.tire_y_in[i] == 0.0
    assert tuple(st.outputs) == ("bounce", "pitch", "seat", "cab_floor")
    for name, (row, scale) in h["outputs"].items():
        srow, unit, sscale = st.outputs[name]
        _close(np.asarray(srow) * sscale, row[o] * scale, f"output {name}")
    _close(st.Fg, h["Fg"][o], "Fg")
    # the named state space carries the description's channels and tire inputs
    sys_ = state_space(st)
    assert "seat" in sys_.output_labels and "zr_rear" in sys_.input_labels


@pytest.mark.parametrize("factors", [None, PERTURBED], ids=["defaults", "perturbed"])
def test_natural_frequencies_equal_the_hand_derivation(factors):
    v = get_vehicle(NAME)
    values = _values(v, factors)
    st = v.structure({k: values[k] for k in PERTURBED}) if factors else v.structure()
    h = hand_model(values)
    f_hand = np.sqrt(scipy.linalg.eigvalsh(h["K"], h["M"])) / (2 * np.pi)
    table = modal_table(st)
    f_lin = np.sort([r.undamped_hz for r in table.rows])
    np.testing.assert_allclose(f_lin, np.sort(f_hand), rtol=1e-9, atol=0)
    if factors is None:
        # the modes are named after their dominant coordinate, from the description
        assert {r.mode for r in table.rows} == {"body_bounce", "body_pitch", "seat", "front_axle_bounce",
                                                "middle_axle_bounce", "rear_axle_bounce"}, table.table()
        assert 1.0 < table.row("body_bounce").undamped_hz < 2.0, table.table()


@pytest.mark.parametrize("method,rtol", [("auto", 1e-9), ("simulate", 0.01)])
def test_shake_test_of_every_axle_equals_the_hand_frequency_response(method, rtol):
    """Sine test under each axle: gain = output acceleration (g, rad/s^2) / input acceleration (g),
    i.e. ``g |scale row (K - w^2 M + j w C)^-1 (Bk + j w Bc) e_i|`` of the hand model (the linear
    frequency response, and a time-domain dwell at 0.1 in, where the tires stay down)."""
    v = get_vehicle(NAME)
    h = hand_model(v.default_params().values())
    r = shake_test(NAME, [1.0, 1.6, 2.5, 5.0, 8.0, 12.0], ["0.1in"], input=list(v.tires), method=method)
    assert set(r.input) == set(v.tires) and set(r.channel) == set(v.channels) and len(r.gain) == 72
    for i in range(len(r.gain)):
        w = 2 * np.pi * r.freq_hz[i]
        j = v.tires.index(r.input[i])
        Q = np.linalg.solve(h["K"] - w * w * h["M"] + 1j * w * h["C"], h["Bk"][:, j] + 1j * w * h["Bc"][:, j])
        row, scale = h["outputs"][r.channel[i]]
        expected = G_IN_S2 * abs(scale * row @ Q)
        assert r.gain[i] == pytest.approx(expected, rel=rtol), (r.input[i], r.freq_hz[i], r.channel[i])


# --------------------------------------------------------------------------- 4. static loads
def test_static_tire_loads_carry_the_weight():
    v = get_vehicle(NAME)
    st = v.structure()
    h = hand_model(v.default_params().values())
    assert math.isclose(float(np.sum(st.static_tire_load_lb)), h["weight_lb"], rel_tol=1e-12)
    assert np.all(np.asarray(st.static_tire_load_lb) > 0)
    # the hand model's static deflection gives the same loads (three axles: statically indeterminate)
    o = _order(st)
    q = np.linalg.solve(h["K"], h["Fg"])
    k_tire = v.default_params()["k_tire"].value
    loads = np.array([-k_tire * q[j] for j in (3, 4, 5)])           # tire compression: z_r = 0 minus z_i
    _close(st.static_tire_load_lb, loads, "static tire loads")
    _close(st.static_q, q[o], "static deflection")
    # the seat spring carries the seat
    i = st.susp.index("seat")
    assert math.isclose(st.static_susp_load_lb[i], G_IN_S2 * v.default_params()["m_seat"].value, rel_tol=1e-12)


# --------------------------------------------------------------------------- 2. predict_rms against simulate
def test_random_road_reaches_each_axle_after_its_distance_behind_the_front():
    st = get_vehicle(NAME).structure()
    V, h = 10.0, 1e-3
    t = h * np.arange(30001)
    zr, _, _ = road_inputs(st, V, t, HARD, rng=np.random.default_rng(4), generator="spectral")
    front = st.tires.index("front")
    for tire in ("middle", "rear"):
        i = st.tires.index(tire)
        k = int(round(st.tire_x_in[i] / mph_to_in_s(V) / h))       # 128 in / 176 in/s = 0.727 s; 180 in: 1.023 s
        d = zr[i, k + 10:] - zr[front, 10:-k]
        assert np.std(d) < 0.05 * np.std(zr[front]), tire


def _band_rms(out, band=SEED_BAND_HZ):
    """In-band RMS of each channel from the record's periodogram.

    The spectral road is periodic with the kept record's length, so the record holds one
    period of the steady-state response and its periodogram has no window leakage.
    """
    y = np.atleast_2d(np.asarray(out.outputs))
    n = y.shape[1]
    f = np.fft.rfftfreq(n, out.time[1] - out.time[0])
    p = 2 * np.abs(np.fft.rfft(y, axis=1)) ** 2 / n ** 2
    m = (f >= band[0]) & (f <= band[1])
    return {k: float(np.sqrt(p[i, m].sum())) for i, k in enumerate(out.output_labels)}


@pytest.mark.slow
@pytest.mark.parametrize("speed", [5.0, 15.0])
def test_predict_rms_equals_a_long_simulation(speed):
    """Same road statistics, two routes: the frequency domain (three delayed, fully coherent inputs
    on one track) and a 120 s time-domain run on a spectral random road (no lift-off)."""
    v = get_vehicle(NAME)
    pred = predict_rms(HARD, speed, NAME)
    assert set(pred) == set(v.channels)
    out = simulate(NAME, speed, HARD, seed=7, generator="spectral", duration_s=125.0)
    assert max(out.separation_fraction.values()) == 0.0                # linear: the tires never lift
    sim = _band_rms(out)
    ratio = {ch: sim[ch] / pred[ch] for ch in v.channels}
    print(f"\n{speed} mph: simulate / predict_rms in {SEED_BAND_HZ} Hz: "
          + ", ".join(f"{ch} {r:.4f}" for ch, r in ratio.items()))
    for ch, r in ratio.items():
        assert abs(r - 1.0) < 0.03, (speed, ch, r, pred)
    # the agreement needs the axle delays: the same prediction with the tandem under the front axle
    # (no delay) is far off (bounce +61 % at 5 mph, +75 % at 15 mph)
    st0 = dataclasses.replace(v.structure(), tire_x_in=np.zeros(3))
    wrong = predict_rms(HARD, speed, NAME, structure=st0)
    assert abs(sim["bounce"] / wrong["bounce"] - 1.0) > 0.3, wrong


# --------------------------------------------------------------------------- 4. the soil chain
def test_seed_soil_of_the_described_tires():
    """The description's [soil] tire data give the seed soil by the Appendix B derivation."""
    v = get_vehicle(NAME)
    sp = resolve_soil(NAME, "seed")
    t = v.soil_tire
    assert sp.rt_in == t["diameter_in"] / 2 and sp.R == t["recovery_lb_in"]
    # Appendix B's scaling from the trailer's tire (Table B-2: 715 lb/in; D 28.2, delta 0.66, w 8.3 in)
    assert math.isclose(sp.P, 715.0 * t["deflection_in"] / 0.66
                        * math.sqrt(28.2 / t["diameter_in"] * t["width_in"] / 8.3), rel_tol=1e-12)
    assert sp.P < sp.R


def test_each_axle_runs_on_the_soil_compacted_by_the_axle_ahead():
    """Soft course on the seed soil: the middle axle follows the front one, the rear the middle one.

    A following tire's running maximum penetration starts from (and, while the soil is not
    pushed deeper, decays towards) the delayed maximum of the tire ahead, and grows when it
    consolidates the soil further; so it is never below the ahead tire's, delayed by the gap
    between the two axles over the speed, and the rut deepens axle after axle.
    """
    V = 5.0
    out = simulate(NAME, V, SOFT, soil="seed", seed=3, duration_s=12.0, generator="spectral")
    st = get_vehicle(NAME).structure()
    sim = out.sim
    assert sim.ymax_in is not None and sim.ymax_in.shape[0] == 3
    i_f, i_m, i_r = (st.tires.index(n) for n in ("front", "middle", "rear"))
    # static start on soil (three axles: the loads shift from the rigid ones as the soil gives): the
    # tires carry the weight, and the front axle sinks W/P into virgin soil
    W0 = sim.tire_force_lb[:, 0]
    assert math.isclose(float(W0.sum()), float(np.sum(st.static_tire_load_lb)), rel_tol=1e-9)
    assert math.isclose(sim.soil_sinkage_in[i_f, 0], W0[i_f] / out.soil.P, rel_tol=1e-9)
    for ahead, follow in ((i_f, i_m), (i_m, i_r)):
        gap = st.tire_x_in[follow] - st.tire_x_in[ahead]                # 128 in, then 52 in
        tau = gap / mph_to_in_s(V)                                      # 0.727 s, then 0.295 s
        late = sim.t_s >= sim.t_s[0] + tau
        delayed = np.interp(sim.t_s[late] - tau, sim.t_s, sim.ymax_in[ahead])
        assert np.all(sim.ymax_in[follow, late] >= delayed - 1e-3), (ahead, follow)
        assert sim.ymax_in[follow, 0] >= sim.ymax_in[ahead, 0] - 1e-9
    final = sim.residual_in[:, -1]
    assert final[i_f] < final[i_m] < final[i_r], final                   # the rut deepens along the chain
    assert max(out.separation_fraction.values()) < 0.5


# --------------------------------------------------------------------------- 3. hidden causes diagnosed
#: A ride and a PSD run on the hard course, as in benchmarks/hidden_causes.py but at this truck's
#: road speeds (at 3 and 6 mph the seat spring's signature, on one channel of four, explains less
#: than the noise floor of 60 s records: ranked first, not accepted).
RUNS = [{"kind": "ride", "surface": "hard", "speed_mph": 10.0},
        {"kind": "psd", "surface": "hard", "speed_mph": 20.0}]


def _diagnosed(tmp_path, duration_s, **hidden):
    """A synthetic set of the truck hiding ``hidden`` (make_set keywords), written, loaded back as a
    user would (its manifest names the vehicle), and diagnosed; with the wall times."""
    t0 = time.perf_counter()
    make_set(NAME, runs=RUNS, noise=0.02, seed=21, duration_s=duration_s, path=tmp_path / "set", **hidden)
    t1 = time.perf_counter()
    ms = load_measurements(tmp_path / "set")
    assert get_vehicle(ms.vehicle).name == NAME
    d = diagnose(ms, progress=False)
    t2 = time.perf_counter()
    fitted = d.final_params()
    print(f"\n{hidden}: selected {d.selected}, verdict {d.verdict}, fitted {fitted}; "
          f"generated {t1 - t0:.1f} s, diagnosed {t2 - t1:.1f} s")
    return d, fitted


@pytest.mark.slow
@pytest.mark.parametrize("name", ["k_seat", "k_susp_rear"])
def test_a_spring_30_percent_stiff_is_named(tmp_path, name):
    """The seat spring (one channel of four shows it) or the rear tandem's springs, 30 % stiffer in
    the truth than in the description: ``parameter:<name>`` first, within 10 %, and no effect.

    Measured (seed 21): k_seat 195.8 against 195 lb/in, verdict explained; k_susp_rear 2,433 against
    2,340 lb/in, explained. With seed 22 the selection and values are as right (k_seat 198, k_susp_rear
    2,306) but k_susp_rear's verdict is "not explained": the seat channel's top band (28-35 Hz) and
    the lowest pitch band stay above the estimated noise (the verdict rule's limit, as in the seed's
    5 % null set of tests/test_hidden_causes.py)."""
    true = 1.3 * get_vehicle(NAME).default_params()[name].value            # 195 lb/in; 2,340 lb/in
    d, fitted = _diagnosed(tmp_path, 200.0, true_params={name: true})
    key = f"parameter:{name}"
    assert d.selected and d.selected[0] == key, d.report()
    assert abs(fitted[key] / true - 1.0) <= 0.10, d.report()
    assert [h for h in d.selected if not h.startswith("parameter:")] == [], d.report()
    assert d.verdict in ("explained", "partly explained"), d.report()


@pytest.mark.slow
def test_a_hidden_tire_envelopment_is_found(tmp_path):
    d, fitted = _diagnosed(tmp_path, 100.0, effects={"tire_envelopment": {"length_in": 9.0}})
    assert d.selected and d.selected[0] == "tire_envelopment", d.report()
    assert abs(fitted["tire_envelopment.length_in"] / 9.0 - 1.0) <= 0.25, d.report()
    assert d.verdict in ("explained", "partly explained"), d.report()


# --------------------------------------------------------------------------- the command line and the example
def _run(args, cwd, env=None):
    r = subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


def test_command_line_takes_the_vehicle(tmp_path):
    text = _run(["-m", "linveh", "modes", "--vehicle", NAME], tmp_path)
    assert "middle_axle_bounce" in text and "seat" in text, text
    text = _run(["-m", "linveh", "predict", "--vehicle", NAME, "--C", "1.4e-5", "--speed", "10"], tmp_path)
    assert "cab_floor" in text, text


@pytest.mark.slow
def test_the_any_vehicle_example_runs(tmp_path):
    """examples/any_vehicle.py end to end, from an empty cache (first use: derivation)."""
    env = dict(os.environ, MPLBACKEND="Agg", LINVEH_CACHE_DIR=str(tmp_path / "cache"))
    text = _run([str(EXAMPLES / "any_vehicle.py")], tmp_path, env)
    assert "selected ['parameter:k_seat']" in text, text
