"""symbolic/ derivations: generated module up to date; derived = hand assembly; extensibility."""

import numpy as np
import pytest

import linveh._generated as gen
from linveh import models as lm

sp = pytest.importorskip("sympy")


@pytest.fixture(scope="module")
def fresh_source():
    from symbolic import generate
    return generate.module_source()


def test_generated_module_is_up_to_date(fresh_source):
    from symbolic import generate
    committed = generate.OUT.read_text()
    assert fresh_source == committed, "linveh/_generated.py is stale: run python -m symbolic.generate"


def test_generate_check_cli(tmp_path, monkeypatch, fresh_source):
    from symbolic import generate
    monkeypatch.setattr(generate, "module_source", lambda: fresh_source)
    out = tmp_path / "g.py"
    assert generate.main(["--out", str(out)]) == 0
    assert generate.main(["--out", str(out), "--check"]) == 0
    out.write_text(out.read_text() + "# edited\n")
    assert generate.main(["--out", str(out), "--check"]) == 1


def _hand_truck(p):
    """Independent hand assembly of the truck (x forward, y left, nose up, left up)."""
    a, b, sf, sr, t = p["a"], p["b"], p["s_front"], p["s_rear"], p["tire_half_track"]
    M = np.diag([p["m_body"], p["I_pitch"], p["I_roll"], p["m_axle_front"], p["I_axle_front"],
                 p["m_axle_rear"], p["I_axle_rear"]])
    # suspension compression = axle point - body point, dofs (zb, th, ph, zf, phf, zr, phr)
    S = np.array([
        [-1, -a, -sf, 1, sf, 0, 0],      # fl: body point (a, +sf)
        [-1, -a, +sf, 1, -sf, 0, 0],     # fr
        [-1, +b, -sr, 0, 0, 1, sr],      # rl: body point (-b, +sr)
        [-1, +b, +sr, 0, 0, 1, -sr],     # rr
    ], float)
    T = np.array([[0, 0, 0, 1, t, 0, 0], [0, 0, 0, 1, -t, 0, 0],
                  [0, 0, 0, 0, 0, 1, t], [0, 0, 0, 0, 0, 1, -t]], float)
    ks = np.array([p["k_susp_front"]] * 2 + [p["k_susp_rear"]] * 2)
    cs = np.array([p["c_susp_front"]] * 2 + [p["c_susp_rear"]] * 2)
    kt = np.full(4, p["k_tire"])
    ct = np.full(4, p["c_tire"])
    K = S.T @ np.diag(ks) @ S + T.T @ np.diag(kt) @ T
    C = S.T @ np.diag(cs) @ S + T.T @ np.diag(ct) @ T
    Fg = -p["g"] * np.array([p["m_body"], 0, 0, p["m_axle_front"], 0, p["m_axle_rear"], 0])
    return dict(M=M, S=S, T=T, K=K, C=C, Bk=T.T * kt, Bc=T.T * ct, Fg=Fg)


def _hand_trailer(p):
    M = np.diag([p["m_body"] + p["I_body"] / p["hitch_arm"] ** 2, p["m_wheel"]])
    S = np.array([[-1.0, 1.0]])
    T = np.array([[0.0, 1.0]])
    K = np.array([[p["k_susp"], -p["k_susp"]], [-p["k_susp"], p["k_susp"] + p["k_tire"]]])
    C = np.array([[p["c_susp"], -p["c_susp"]], [-p["c_susp"], p["c_susp"] + p["c_tire"]]])
    return dict(M=M, S=S, T=T, K=K, C=C, Bk=np.array([[0.0], [p["k_tire"]]]),
                Bc=np.array([[0.0], [p["c_tire"]]]), Fg=-p["g"] * np.array([p["m_body"], p["m_wheel"]]))


def _perturbed(vehicle, seed):
    rng = np.random.default_rng(seed)
    ps = lm.default_params(vehicle)
    vals = {k: v * rng.uniform(0.7, 1.3) for k, v in ps.values().items()}
    if vehicle == "trailer":
        vals["I_body"] = 50000.0 * rng.uniform(0.5, 1.5)   # exercise the hinge inertia term
    return vals


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("vehicle,hand", [("truck", _hand_truck), ("trailer", _hand_trailer)])
def test_derived_equals_hand_assembly(vehicle, hand, seed):
    p = lm.default_params(vehicle).values() if seed == 0 else _perturbed(vehicle, seed)
    g = gen.VEHICLES[vehicle](p)
    h = hand(p)
    for key in ("M", "S", "T", "K", "C", "Bk", "Bc", "Fg"):
        np.testing.assert_allclose(g[key], h[key], rtol=1e-13, atol=1e-13 * np.abs(h[key]).max(), err_msg=key)


def test_coupled_reduces_to_truck_and_trailer():
    """With the hitch motion removed, the coupled matrices split into truck and trailer blocks."""
    ps = lm.default_params("truck_trailer")
    p = ps.values()
    g = gen.truck_trailer(p)
    t = gen.truck(p)
    tr = gen.trailer({k[8:]: v for k, v in p.items() if k.startswith("trailer_")} | {"g": p["g"]})
    np.testing.assert_allclose(g["K"][:7, :7], t["K"])
    np.testing.assert_allclose(g["K"][7:, 7:], tr["K"])
    np.testing.assert_allclose(g["K"][:7, 7:], 0.0)      # hinge with I_body = 0: no stiffness coupling
    # hand assembly of the hinge inertia: trailer nose-up pitch = (z_h - z_tb)/L,
    # z_h = z_b - (b + d) theta_b  ->  I_body/L^2 * (row)^T (row)
    L, d, b = p["trailer_hitch_arm"], p["hitch_behind_rear_axle"], p["b"]
    p2 = dict(p, trailer_I_body=30000.0)
    g2 = gen.truck_trailer(p2)
    row = np.zeros(9)
    row[0], row[1], row[7] = 1.0 / L, -(b + d) / L, -1.0 / L
    dM = g2["M"] - g["M"]
    np.testing.assert_allclose(dM, 30000.0 * np.outer(row, row), rtol=1e-12, atol=1e-12)


def test_user_added_seat_dof_gives_conforming_model():
    """The extensibility path of examples/add_degree_of_freedom.py."""
    from symbolic.elements import System  # noqa: F401
    from symbolic.truck import build_truck
    from symbolic.generate import compile_function
    s, bodies = build_truck("truck_seat")
    z_s = s.coord("z_s", "in")
    m_s, k_s, c_s, x_s = sp.symbols("m_seat k_seat c_seat x_seat", positive=True)
    seat = s.body("seat", m_s, z=z_s)
    s.spring_damper("seat", k_s, c_s, wheel_side=bodies["body"].point(x_s, 0), body_side=seat.point())
    s.output("seat", z_s, "g", 1 / sp.Symbol("g", positive=True))
    fn = compile_function(s.derive(), "truck_seat")
    from linveh.params import Parameter
    ps = lm.default_params("truck").add(Parameter("m_seat", 0.5, "lb*s^2/in", "example"),
                                        Parameter("k_seat", 200.0, "lb/in", "example"),
                                        Parameter("c_seat", 5.0, "lb*s/in", "example"),
                                        Parameter("x_seat", 20.0, "in", "example"))
    st = lm.structure_from_matrices("truck_seat", fn(ps.values()), ps)
    assert st.dofs[-1] == "z_s" and st.n == 8
    assert lm.check_model(st)
    # weight of the seat is carried by the tires too
    W = ps.value("g") * (ps.value("m_body") + ps.value("m_axle_front") + ps.value("m_axle_rear") + 0.5)
    assert np.isclose(st.static_tire_load_lb.sum(), W, rtol=1e-12)
