"""Decisions of the fit that must not follow round-off (issue 18: the same diagnosis under every BLAS kernel).

Each test perturbs an input by round-off (relative 1e-13 or a few 1e-15) and checks that the discrete
outcome (a Jacobian's slope at a bound, the chosen start, the order of tied hypotheses, the separating
measurement's maximum) does not move.
"""

import numpy as np
import pytest

from linveh.workbench.ambiguity import _first_max
from linveh.workbench.fitting import FD_STEP, _first_min, _forward_jacobian
from linveh.workbench.selection import score_key


def _noisy(u, eps):
    """A smooth two-cell response with round-off-sized noise ``eps`` (a deterministic function of u)."""
    u = np.asarray(u, float)
    noise = eps * np.sin(1e7 * u.sum())
    return np.array([2.0 * u[0] + noise, -u[0] + 3.0 * u[1] ** 2 + noise])


@pytest.mark.parametrize("eps", [0.0, 1e-12, 1e-9])
def test_forward_jacobian_absolute_step_at_a_bound(eps):
    # at u = 0 (a parameter pinned at its bound) the step is the absolute FD_STEP, inward: the slope is
    # the response's, not its noise over a 1e-12 step (scipy's relative diff_step there)
    u = np.array([0.0, 1.0])
    J = _forward_jacobian(lambda uu: _noisy(uu, eps), u, _noisy(u, eps))
    exact = np.array([[2.0, 0.0], [-1.0, 3.0 * (2.0 - FD_STEP)]])   # backward step at u1 = 1
    np.testing.assert_allclose(J, exact, atol=4 * eps / FD_STEP + 1e-12)


def test_forward_jacobian_zeroes_round_off_columns():
    # a parameter the fitted cells do not see: its column is round-off (1e-16 relative) and becomes exactly 0
    def f(u):
        return np.array([u[0] * 5.0, 1.0 + 1e-16 * np.cos(1e9 * u[1])])
    J = _forward_jacobian(f, np.array([0.3, 0.4]), f(np.array([0.3, 0.4])))
    assert np.all(J[:, 1] == 0.0)
    np.testing.assert_allclose(J[:, 0], [5.0, 0.0], atol=1e-12)


def test_score_key_orders_ties_by_name_and_keeps_real_differences():
    base = 11.198234
    names = ["suspension_friction", "bump_stop", "parameter:k_susp"]
    for rel in (0.0, 1e-15, -3e-15, 1e-13):
        scores = {"suspension_friction": base, "bump_stop": base * (1 + rel), "parameter:k_susp": base * 0.9}
        order = sorted(names, key=lambda n: score_key(scores[n], n))
        assert order == ["parameter:k_susp", "bump_stop", "suspension_friction"]
    # a difference the fits resolve (1e-6 relative) still orders by score
    assert sorted(names[:2], key=lambda n: score_key(base * (1 + 1e-6 * (n == "bump_stop")), n))[0] \
        == "suspension_friction"
    assert score_key(float("inf"), "x") > score_key(1e300, "x")


def test_first_max_takes_the_first_of_tied_maxima():
    x = np.array([1.0, 67.6966692448079, 2.0, 67.6966692448079 * (1 + 2e-16), 5.0])
    assert _first_max(x) == 1
    assert _first_max(x[::-1]) == 1          # reversed: still the first of the tie
    assert _first_max(np.array([1.0, 2.0, 2.0 * (1 + 1e-6)])) == 2   # a real difference wins


def test_fit_start_tie_is_the_first_start():
    # Fitter.fit's start choice: costs within TIE_RTOL tie and the first start wins, whatever the round-off
    assert _first_min([3.0, 1.0 + 1e-15, 1.0, 1.0 - 1e-15, 2.0]) == 1
    assert _first_min([3.0, 1.0 - 1e-15, 1.0, 1.0 + 1e-15, 2.0]) == 1
    assert _first_min([3.0, 1.0 + 1e-6, 1.0, 2.0]) == 2          # a real difference wins
    assert _first_min([0.0, 0.0]) == 0


def test_relative_steps_have_a_floor_at_a_bound():
    # the least squares' steps are relative to u (as scipy's diff_step) but not below FD_STEP x FD_REL_FLOOR:
    # at u = 1e-10 (scipy's interior point next to the bound 0) the slope is the response's, not round-off
    from linveh.workbench.fitting import FD_REL_FLOOR
    pts = []

    def f(u):
        pts.append(np.array(u, float))
        return _noisy(u, 1e-9)
    u = np.array([1e-10, 0.5])
    J = _forward_jacobian(f, u, f(u), relative=True)
    steps = [p - u for p in pts[1:]]
    assert steps[0][0] == pytest.approx(FD_STEP * FD_REL_FLOOR) and steps[1][1] == pytest.approx(FD_STEP * 0.5)
    np.testing.assert_allclose(J[:, 0], [2.0, -1.0], atol=4e-9 / (FD_STEP * FD_REL_FLOOR))
