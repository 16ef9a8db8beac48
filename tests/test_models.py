"""linveh.models: parameters, structures, named state-space models, modes, conformance."""

import json

import numpy as np
import pytest

from linveh import models as lm
from linveh.data import seed_values as sv
from linveh.params import ParameterSet

VEH = lm.VEHICLES


def test_import_is_sympy_free():
    """linveh.models imports neither sympy nor control (import time: benchmarks/bench_workbench.py)."""
    import subprocess
    import sys
    code = "import sys; import linveh.models; print('sympy' in sys.modules, 'control' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out[0] == "False", "linveh.models must not import sympy"
    assert out[1] == "False", "linveh.models must not import control"


def test_default_params_are_table_values_with_sources():
    ps = lm.default_params("truck")
    for name, value in sv.TABLE_D1.items():
        if name == "c_susp":
            for n in ("c_susp_front", "c_susp_rear"):
                assert ps.value(n) == value and ps[n].source == "Table D-1"
        else:
            assert ps.value(name) == value and ps[name].source == "Table D-1", name
    assert ps["tire_half_track"].source.startswith("choice")
    tr = lm.default_params("trailer")
    for name, value in sv.TABLE_D3.items():
        assert tr.value(name) == value and tr[name].source.startswith("Table D-3")
    assert tr.value("hitch_arm") == 180.0
    for ps_ in (ps, tr, lm.default_params("truck_trailer")):
        assert all(p.unit for _, p in ps_.items()), ps_.name
    with pytest.raises(ValueError, match="vehicle"):
        lm.default_params("bicycle")


def test_params_json_roundtrip_and_overrides(tmp_path):
    ps = lm.default_params("trailer").replace(k_tire=1000.0)
    path = ps.to_json(tmp_path / "trailer.json")
    st_json = lm.structure("trailer", path)
    st_dict = lm.structure("trailer", {"k_tire": 1000.0})
    st_ps = lm.structure("trailer", ParameterSet.from_json(path))
    for st in (st_json, st_dict, st_ps):
        assert st.k_tire[0] == 1000.0
    assert json.loads(path.read_text())["parameters"][0]["name"] == "m_body"
    with pytest.raises(ValueError, match="unknown parameter"):
        lm.structure("trailer", {"k_tyre": 1.0})
    with pytest.raises(ValueError, match="missing parameter"):
        lm.structure("trailer", lm.default_params("truck"))
    with pytest.raises(ValueError, match="vehicle"):
        lm.structure("tank")
    with pytest.raises(ValueError, match="params"):
        lm.structure("trailer", 3.0)


@pytest.mark.parametrize("vehicle", VEH)
def test_mass_and_stiffness_symmetric_positive_definite(vehicle):
    st = lm.structure(vehicle)
    for A in (st.M, st.K):
        np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-13 * np.abs(A).max())
        assert np.linalg.eigvalsh(A).min() > 0
    assert np.linalg.eigvalsh(st.C).min() > -1e-9


def test_static_deflection_is_weight_over_stiffness_trailer():
    p = lm.default_params("trailer").values()
    st = lm.structure("trailer")
    g = p["g"]
    W_tire = (p["m_body"] + p["m_wheel"]) * g
    assert st.static_tire_load_lb[0] == pytest.approx(W_tire, rel=1e-12)
    assert st.static_susp_load_lb[0] == pytest.approx(p["m_body"] * g, rel=1e-12)
    # deflections: tire W/k_t, suspension m_b g / k_s; body drops by both
    assert -st.static_q[1] == pytest.approx(W_tire / p["k_tire"], rel=1e-12)
    assert -st.static_q[0] == pytest.approx(W_tire / p["k_tire"] + p["m_body"] * g / p["k_susp"], rel=1e-12)


def test_static_deflection_is_weight_over_stiffness_truck():
    p = lm.default_params("truck").values()
    st = lm.structure("truck")
    g = p["g"]
    a, b = p["a"], p["b"]
    body_front = p["m_body"] * g * b / (a + b)       # lever rule on the body
    body_rear = p["m_body"] * g * a / (a + b)
    front_tire = (body_front + p["m_axle_front"] * g) / 2
    rear_tire = (body_rear + p["m_axle_rear"] * g) / 2
    np.testing.assert_allclose(st.static_tire_load_lb, [front_tire] * 2 + [rear_tire] * 2, rtol=1e-12)
    np.testing.assert_allclose(st.static_susp_load_lb, [body_front / 2] * 2 + [body_rear / 2] * 2, rtol=1e-12)
    # tire deflection = load / k_tire; axle drop equals it (no roll)
    assert -st.static_q[3] == pytest.approx(front_tire / p["k_tire"], rel=1e-12)
    assert -st.static_q[5] == pytest.approx(rear_tire / p["k_tire"], rel=1e-12)
    assert np.allclose(st.static_q[[2, 4, 6]], 0, atol=1e-15)


@pytest.mark.parametrize("vehicle", VEH)
def test_model_names_and_stability(vehicle):
    st = lm.structure(vehicle)
    sys = lm.model(vehicle)
    assert list(sys.state_labels) == list(st.dofs) + [f"{d}_dot" for d in st.dofs]
    assert list(sys.input_labels) == [f"zr_{t}" for t in st.tires] + [f"vr_{t}" for t in st.tires]
    assert list(sys.output_labels)[:len(st.outputs)] == list(st.outputs)
    assert np.linalg.eigvals(sys.A).real.max() < 0
    assert lm.check_model(vehicle)
    assert lm.check_model(sys, struct=st)
    assert lm.check_model(lm.model(st))


def test_seed_output_channels():
    assert tuple(lm.structure("truck").outputs) == ("bounce", "pitch", "roll")
    assert tuple(lm.structure("trailer").outputs) == ("bounce", "pitch", "wheel")
    u = lm.output_units("trailer")
    assert u["bounce"] == "g" and u["pitch"] == "rad/s^2" and u["wheel"] == "g" and u["x_z_b"] == "in"


def test_trailer_pitch_is_bounce_over_180_in():
    sys = lm.model("trailer")
    C, D = sys.C, sys.D
    g = lm.default_params("trailer").value("g")
    np.testing.assert_allclose(C[1] * 180.0, C[0] * g, rtol=1e-12)
    np.testing.assert_allclose(D[1] * 180.0, D[0] * g, rtol=1e-12, atol=1e-15)


def test_check_model_catches_errors():
    import control
    sys = lm.model("trailer")
    bad = control.ss(sys.A, -sys.B, sys.C, sys.D, states=sys.state_labels, inputs=sys.input_labels,
                     outputs=sys.output_labels)
    with pytest.raises(AssertionError, match="heave"):
        lm.check_model(bad)
    A = sys.A.copy()
    A[2, 2] = +50.0
    unstable = control.ss(A, sys.B, sys.C, sys.D, states=sys.state_labels, inputs=sys.input_labels,
                          outputs=sys.output_labels)
    with pytest.raises(AssertionError, match="unstable"):
        lm.check_model(unstable)
    renamed = control.ss(sys.A, sys.B, sys.C, sys.D, inputs=["a", "b"], outputs=sys.output_labels,
                         states=sys.state_labels)
    with pytest.raises(AssertionError, match="inputs"):
        lm.check_model(renamed)
    with pytest.raises(ValueError, match="expected"):
        lm.check_model(3)


def test_modal_table_trailer_against_table_D4():
    mt = lm.modal_table("trailer")
    sprung, unsprung = mt.row("sprung"), mt.row("unsprung")
    assert sprung.seed_hz == sv.TABLE_D4["sprung"] and unsprung.seed_hz == sv.TABLE_D4["unsprung"]
    # Table D-4 matches the coupled *damped* frequencies best (see the report section)
    assert sprung.damped_hz == pytest.approx(sv.TABLE_D4["sprung"], rel=0.03)
    assert unsprung.damped_hz == pytest.approx(sv.TABLE_D4["unsprung"], rel=0.10)
    assert sprung.undamped_hz == pytest.approx(sv.TABLE_D4["sprung"], rel=0.03)
    # definitions: the uncoupled unsprung frequency is sqrt((k_s + k_t)/m_w)
    p = lm.default_params("trailer").values()
    assert unsprung.uncoupled_hz == pytest.approx(np.sqrt((p["k_susp"] + p["k_tire"]) / p["m_wheel"]) / (2 * np.pi))
    ride = p["k_susp"] * p["k_tire"] / (p["k_susp"] + p["k_tire"])
    assert sprung.uncoupled_hz == pytest.approx(np.sqrt(ride / p["m_body"]) / (2 * np.pi))
    assert "seed_Hz" in mt.table()


def test_modal_table_truck_against_table_D2():
    mt = lm.modal_table("truck")
    assert sorted(r.mode for r in mt.rows) == sorted(sv.TABLE_D2)
    # Table D-2 matches the coupled undamped frequencies best (see the report section)
    for mode in ("body_bounce", "body_pitch", "body_roll"):
        assert mt.row(mode).undamped_hz == pytest.approx(sv.TABLE_D2[mode], rel=0.03), mode
    for mode in ("front_axle_bounce", "rear_axle_bounce", "front_axle_roll", "rear_axle_roll"):
        assert mt.row(mode).undamped_hz == pytest.approx(sv.TABLE_D2[mode], rel=0.20), mode
    for r in mt.rows:
        assert 0 < r.damping_ratio < 1
        assert r.damped_hz < r.undamped_hz * 1.05
        assert np.max(np.abs(r.shape)) == pytest.approx(1.0)


def test_modes_match_eigenvalues_of_state_matrix():
    for vehicle in VEH:
        sys = lm.model(vehicle)
        lam = np.linalg.eigvals(sys.A)
        lam = lam[lam.imag > 0]
        mt = lm.modal_table(vehicle)
        got = sorted(r.damped_hz for r in mt.rows)
        np.testing.assert_allclose(got, np.sort(lam.imag / (2 * np.pi)), rtol=1e-10)


@pytest.mark.parametrize("vehicle", ["truck", "trailer"])
def test_velocity_input_model_lyapunov_equals_parseval(vehicle):
    """Variance of body accelerations under white road rate: Lyapunov = integral of |H|^2 G."""
    import control
    from linveh.transfer import elevation_response
    st = lm.structure(vehicle)
    vs = lm.velocity_input_model(st)
    assert lm.check_model(lm.model(st))
    body = [i for i, o in enumerate(vs.output_labels) if np.allclose(vs.D[i], 0)]
    assert body, "body accelerations must have no feedthrough"
    W = 1.0                                   # one-sided road-rate level, (in/s)^2/Hz
    B = vs.B
    Q = W / 2 * np.eye(B.shape[1])            # two-sided intensity of independent white rates
    P = control.lyap(vs.A, B @ Q @ B.T)
    var_lyap = np.array([vs.C[i] @ P @ vs.C[i] for i in body])
    f = np.logspace(-4, 4, 40000)
    H = elevation_response(st, f, outputs=[vs.output_labels[i] for i in body])
    G = W / (2 * np.pi * f) ** 2              # elevation PSD of a white rate
    var_int = np.trapezoid((np.abs(H) ** 2 * G).sum(axis=1), f, axis=-1)
    np.testing.assert_allclose(var_int, var_lyap, rtol=2e-3)
    # its frequency response is the elevation response divided by jw
    f2 = np.logspace(-2, 2, 9)
    fr = control.frequency_response(vs, 2 * np.pi * f2)
    He = elevation_response(st, f2, outputs=[vs.output_labels[i] for i in body])
    np.testing.assert_allclose(fr.complex[body], He / (2j * np.pi * f2), rtol=1e-8)


def test_model_builds_are_independent():
    """Each call builds a fresh StateSpace with the same matrices (build time: benchmarks/bench_workbench.py)."""
    a, b = lm.model("truck"), lm.model("truck")
    assert a is not b
    np.testing.assert_array_equal(a.A, b.A)
    np.testing.assert_array_equal(a.B, b.B)
