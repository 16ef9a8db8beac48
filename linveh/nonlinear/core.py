"""Piecewise-affine (PWA) vehicle simulator with exact discretization per regime.

Every nonlinearity of the seed's time-domain model (Appendix E, Tables E-1, E-2)
is piecewise linear: tire force limited to compression (``LIM``), the soil
spring switching between consolidation (rate P) and elastic recovery (rate R)
with a running maximum penetration, and -- for other linveh users -- an
elasto-plastic suspension friction element and a bump stop. Within one
*regime* (one mode per switching element) the model is affine::

    x' = A_r x + B_r u + b_r

with ``u`` the road inputs (elevation ``zr`` in, rate ``vr`` in/s and, for the soils
under following tires, the delayed maximum penetration of the tire ahead on the track). Inputs are
first-order-hold (linear) between internal steps, so the augmented state
``xi = [x; u; w; 1]`` (``w`` = du/dt over the step) obeys ``xi' = F_r xi`` and
is propagated exactly by ``E_r(h) = expm(F_r h)``.

Algorithm
---------
* For each regime visited, ``E_r(dt/2**j)``, j = 0..K, are computed once (one
  ``scipy.linalg.expm`` and K squarings) and cached.
* Each internal step propagates with ``E_r(dt)`` and evaluates all guard
  functions of the regime (affine in ``xi``). If a guard became negative, the
  crossing is located by linear interpolation of the guard between the step's
  ends, rounded to the nearest multiple of ``dt/2**K`` (K = 7 by default, so the
  event time is off by at most dt/256), the state is propagated exactly to that
  instant (composition of the cached dyadic exponentials), the element switches
  mode (with its reset map, e.g. Y_max := Y_s on re-consolidation) and the rest
  of the step is propagated in the new regime, checking again.
* Accuracy: between events the solution is exact for the piecewise-linear
  inputs; the only errors are the event-time rounding (<= dt/256) and the linear
  location of the guard (second order in dt). Against a tight-tolerance
  reference (the same physics as ``control.nlsys``, LSODA, rtol 1e-8) the RMS and
  the peaks agree to better than 1e-4 % on the seed's soft course with soil, and
  to better than 1e-4 % (max pointwise error 0.002 % of the RMS) at four times its
  roughness with tire separation and 32 mode switches in 2 s, at dt = 1 ms (``benchmarks/bench_nonlinear.py``; tests/test_nonlinear.py).

Stepping: with numba installed the steps run in the compiled kernel of
:mod:`linveh.nonlinear._kernel` (the same algorithm on the same regime matrices; results
equal to the numpy loop ``_step_numpy`` to 1e-12 of each quantity's peak, tests/test_kernel.py);
without numba, or with ``LINVEH_NO_NUMBA=1``, the numpy loop runs. Regimes are computed here
(``expm``) when a run first enters them, in both paths.

New piecewise-linear effects are one small :class:`SwitchingElement` subclass:
its modes, its contribution to the affine dynamics per mode, its guards
(affine rows over ``xi`` with the target mode, switch when the row < 0) and an
optional reset map.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field

import math
import os
import threading

import numpy as np
import scipy.linalg

from .. import _validate as check
from ..units import mph_to_in_s

__all__ = ["run", "run_batch", "compiled", "check_run_options", "SimData", "SwitchingElement", "TireContact", "SoilElement",
           "SuspensionFriction", "BumpStop", "PWASystem", "SimulationError", "following_tires",
           "rear_pairs"]


#: Default stick stiffness of the suspension friction element, as a multiple of the
#: suspension spring rate (shared with the workbench's describing function).
STICK_STIFFNESS_FACTOR = 100.0


class SimulationError(RuntimeError):
    """The simulation became unstable or produced non-finite numbers."""


# ----------------------------------------------------------------------------------------------
# layout of the augmented state
# ----------------------------------------------------------------------------------------------
class Layout:
    """Index bookkeeping of ``xi = [q, qd, element states, u, w, 1]``."""

    def __init__(self, n_dof, n_el_states, n_inputs):
        self.n = n_dof
        self.nx = 2 * n_dof + n_el_states
        self.nu = n_inputs
        self.N = self.nx + 2 * n_inputs + 1

    def q(self, i):
        return i

    def qd(self, i):
        return self.n + i

    def u(self, j):
        return self.nx + j

    def w(self, j):
        return self.nx + self.nu + j

    @property
    def one(self):
        return self.N - 1


class SwitchingElement:
    """Base class of a piecewise-linear element.

    Attributes
    ----------
    name : str
        Element name (e.g. ``"tire_fl"``).
    modes : tuple of str
        Mode names; mode 0 is the default initial mode.
    n_states : int
        Number of own states (placed after q, qd).
    state_names : tuple of str
        Names of the own states.
    """

    modes = ("linear",)
    n_states = 0
    state_names = ()

    def contribute(self, mode, Fq, Fx, lay):
        """Add this element's terms for ``mode``.

        ``Fq`` (n_dof, N): generalized forces on the dofs (lb, lb·in) as rows over xi;
        ``Fx`` (nx, N): direct time-derivative rows of the state (own states).
        """

    def guards(self, mode, lay):
        """List of (row over xi (N,), target mode index): leave ``mode`` when row·xi < 0."""
        return []

    def reset_rows(self, mode, lay):
        """Reset map on entering ``mode``: list of (state index, row over xi (N,)).

        On entering ``mode`` each listed state becomes ``row @ xi`` (rows evaluated on the
        state before the reset); the compiled kernel applies the same rows.
        """
        return []

    def reset(self, mode, xi, lay):
        """Apply the reset map of ``mode`` (:meth:`reset_rows`) in place on ``xi``."""
        rows = self.reset_rows(mode, lay)
        vals = [row @ xi for _, row in rows]
        for (i, _), v in zip(rows, vals):
            xi[i] = v

    def initial_mode(self, xi, lay):
        """Mode consistent with the state ``xi`` (default: 0)."""
        return 0


class TireContact(SwitchingElement):
    """Point-contact tire, force ``W + k(zr - s - T q) + c(vr - s' - T q')`` limited to >= 0.

    ``s`` is the sinkage (down positive) of the soil element under the tire, 0 on a
    rigid surface. Mode ``contact`` applies the force, ``separated`` applies none;
    the guard in both modes is the sign of the unlimited force (the MIMIC ``LIM``).
    The force pushes the wheel up (``T^T f``) and the soil mass down.
    """

    modes = ("contact", "separated")

    def __init__(self, name, i_tire, T_row, k, c, W, lift_off=True, soil=None):
        self.name = name
        self.i = i_tire
        self.T = np.asarray(T_row, float)
        self.k, self.c, self.W = float(k), float(c), float(W)
        self.lift_off = bool(lift_off)
        self.soil = soil
        if not lift_off:
            self.modes = ("contact",)

    def force_row(self, lay):
        r = np.zeros(lay.N)
        r[lay.one] = self.W
        r[lay.u(self.i)] += self.k
        r[lay.u(self.nt + self.i)] += self.c
        r[:lay.n] -= self.k * self.T
        r[lay.n:2 * lay.n] -= self.c * self.T
        if self.soil is not None:
            r[self.soil.i_s] -= self.k
            r[self.soil.i_v] -= self.c
        return r

    def contribute(self, mode, Fq, Fx, lay):
        if mode != 0:
            return
        f = self.force_row(lay)
        Fq += np.outer(self.T, f)
        if self.soil is not None:
            Fx[self.soil.i_v] += f / self.soil.m_e

    def guards(self, mode, lay):
        if not self.lift_off:
            return []
        f = self.force_row(lay)
        return [(f, 1)] if mode == 0 else [(-f, 0)]

    def initial_mode(self, xi, lay):
        if not self.lift_off:
            return 0
        return 0 if self.force_row(lay) @ xi >= 0.0 else 1


class SoilElement(SwitchingElement):
    """Dynamic soil under one tire (Section 4.1, Appendix B, Tables E-1/E-2).

    States: sinkage ``s`` (in, down positive), its rate ``v`` (in/s) and the
    running maximum penetration ``m`` (in). Soil-mass equation
    ``m_e s'' = f_tire - C_s s' - F_soil`` with

    * ``consolidating``: ``F_soil = P s`` and ``m' = s'`` (Y_max follows Y_s);
    * ``elastic``: ``F_soil = P m + R (s - m)`` and
      ``m' = -lam (m - old) + old'`` (the memory decays as the wheel rolls on;
      ``lam = 2 V / RT``, Table E-2 ``NVOR = -2·VELC/RT``; ``old`` = 0 for a
      wheel on virgin soil, the delayed Y_max of the tire ahead for a following
      tire, Table E-1 ``20MX = OLDR + NU20``).

    Guards: consolidating -> elastic when ``s' < m'`` of the elastic law (the soil
    is not pushed deeper than the memory decays); elastic -> consolidating when
    ``s > m`` (then ``m := s``). The residual rut left behind is ``m (1 - P/R)``.
    """

    modes = ("consolidating", "elastic")
    n_states = 3

    def __init__(self, name, m_e, c_s, P, R, lam, i_old=None):
        self.name = name
        self.state_names = (f"soil_s_{name}", f"soil_v_{name}", f"soil_ymax_{name}")
        self.m_e, self.c_s, self.P, self.R, self.lam = map(float, (m_e, c_s, P, R, lam))
        self.i_old = i_old          # input index of the delayed front Y_max, or None

    def place(self, offset):
        self.i_s, self.i_v, self.i_m = offset, offset + 1, offset + 2

    def _decay_row(self, lay):
        r = np.zeros(lay.N)
        r[self.i_m] = -self.lam
        if self.i_old is not None:
            r[lay.u(self.i_old)] = self.lam
            r[lay.w(self.i_old)] = 1.0
        return r

    def contribute(self, mode, Fq, Fx, lay):
        Fx[self.i_s, self.i_v] += 1.0
        Fx[self.i_v, self.i_v] -= self.c_s / self.m_e
        if mode == 0:
            Fx[self.i_v, self.i_s] -= self.P / self.m_e
            Fx[self.i_m, self.i_v] += 1.0
        else:
            Fx[self.i_v, self.i_s] -= self.R / self.m_e
            Fx[self.i_v, self.i_m] -= (self.P - self.R) / self.m_e
            Fx[self.i_m] += self._decay_row(lay)

    def guards(self, mode, lay):
        if mode == 0:
            r = -self._decay_row(lay)
            r[self.i_v] += 1.0
            return [(r, 1)]
        r = np.zeros(lay.N)
        r[self.i_m] = 1.0
        r[self.i_s] = -1.0
        return [(r, 0)]

    def reset_rows(self, mode, lay):
        if mode != 0:
            return []
        r = np.zeros(lay.N)
        r[self.i_s] = 1.0
        return [(self.i_m, r)]                # Y_max := Y_s on re-consolidation

    def initial_mode(self, xi, lay):
        return 0 if xi[self.i_s] >= xi[self.i_m] - 1e-12 else 1


class SuspensionFriction(SwitchingElement):
    """Elasto-plastic Coulomb friction in parallel with a suspension element.

    A stick spring ``k_stick`` (lb/in) in series with a slider of force ``F_c``
    (lb). State ``e`` (in): stick-spring deflection; friction force
    ``k_stick·e`` acts like the suspension force (pushes body up, wheel down).
    Modes: ``stick`` (``e' = d/dt(S q)``), ``slip+`` / ``slip-`` (``e' = 0``,
    ``e = ±F_c/k_stick``). Guards: stick -> slip± when ``|k e| > F_c``;
    slip+ -> stick when the element velocity becomes negative, slip- -> stick when
    it becomes positive.
    """

    modes = ("stick", "slip+", "slip-")
    n_states = 1

    def __init__(self, name, S_row, F_c, k_stick):
        self.name = name
        self.state_names = (f"fric_e_{name}",)
        self.S = np.asarray(S_row, float)
        self.F_c, self.k = float(F_c), float(k_stick)
        if self.F_c < 0 or self.k <= 0:
            raise check.ArgumentError(f"susp friction {name}: expected F_c >= 0 lb and k_stick > 0 lb/in")

    def place(self, offset):
        self.i_e = offset

    def contribute(self, mode, Fq, Fx, lay):
        f = np.zeros(lay.N)
        f[self.i_e] = self.k
        Fq -= np.outer(self.S, f)
        if mode == 0:
            Fx[self.i_e, lay.n:2 * lay.n] += self.S

    def guards(self, mode, lay):
        if mode == 0:
            a = np.zeros(lay.N)
            a[self.i_e] = -self.k
            a[lay.one] = self.F_c
            b = np.zeros(lay.N)
            b[self.i_e] = self.k
            b[lay.one] = self.F_c
            return [(a, 1), (b, 2)]
        v = np.zeros(lay.N)
        v[lay.n:2 * lay.n] = self.S
        return [(v, 0)] if mode == 1 else [(-v, 0)]

    def reset_rows(self, mode, lay):
        if mode == 0:
            return []
        r = np.zeros(lay.N)
        r[lay.one] = self.F_c / self.k if mode == 1 else -self.F_c / self.k    # e := ±F_c / k_stick
        return [(self.i_e, r)]


class BumpStop(SwitchingElement):
    """Spring ``k_b`` (lb/in) engaged when the suspension compression ``S q`` exceeds ``±gap``.

    Modes ``free``, ``compression`` (``S q > gap``, force ``k_b (S q - gap)``) and
    ``extension`` (``S q < -gap``, force ``k_b (S q + gap)``); the force acts like
    the suspension force.
    """

    modes = ("free", "compression", "extension")

    def __init__(self, name, S_row, gap_in, k_lb_in):
        self.name = name
        self.S = np.asarray(S_row, float)
        self.d, self.k = float(gap_in), float(k_lb_in)
        if self.d < 0 or self.k < 0:
            raise check.ArgumentError("bump_stop: expected gap_in >= 0 in and k_lb_in >= 0 lb/in")

    def _defl(self, lay):
        r = np.zeros(lay.N)
        r[:lay.n] = self.S
        return r

    def contribute(self, mode, Fq, Fx, lay):
        if mode == 0:
            return
        f = self.k * self._defl(lay)
        f[lay.one] -= self.k * self.d * (1 if mode == 1 else -1)
        Fq -= np.outer(self.S, f)

    def guards(self, mode, lay):
        dl = self._defl(lay)
        one = np.zeros(lay.N)
        one[lay.one] = self.d
        if mode == 0:
            return [(one - dl, 1), (dl + one, 2)]
        if mode == 1:
            return [(dl - one, 0)]
        return [(-dl - one, 0)]

    def initial_mode(self, xi, lay):
        d = self._defl(lay) @ xi
        return 1 if d > self.d else (2 if d < -self.d else 0)


# ----------------------------------------------------------------------------------------------
# the PWA system
# ----------------------------------------------------------------------------------------------
class PWASystem:
    """Vehicle force elements + switching elements -> regime matrices (cached)."""

    def __init__(self, struct, elements, n_inputs, K=7):
        self.struct = struct
        self.elements = list(elements)
        n = len(struct.dofs)
        off = 2 * n
        for e in self.elements:
            if e.n_states:
                e.place(off)
                off += e.n_states
        self.lay = Layout(n, off - 2 * n, n_inputs)
        self.Minv = np.linalg.inv(np.asarray(struct.M, float))
        S = np.asarray(struct.S, float)
        lay = self.lay
        base = np.zeros((n, lay.N))
        base[:, :n] -= S.T @ (np.asarray(struct.k_susp, float)[:, None] * S)
        base[:, n:2 * n] -= S.T @ (np.asarray(struct.c_susp, float)[:, None] * S)
        # q = 0 is the static equilibrium on rigid ground: gravity is balanced by the
        # static tire loads, which the tire elements include in their (total) force
        base[:, lay.one] -= np.asarray(struct.T, float).T @ np.asarray(struct.static_tire_load_lb, float)
        self._Fq_base = base
        self.K = K
        self._cache = {}
        self._tables = {}                 # internal step -> the compiled kernel's regime tables (_RegimeTables)
        self._static = OrderedDict()      # inputs -> static state (static_state, bounded)
        self._lock = threading.Lock()

    def generator(self, modes):
        lay = self.lay
        Fq = self._Fq_base.copy()
        Fx = np.zeros((lay.nx, lay.N))
        for e, m in zip(self.elements, modes):
            e.contribute(m, Fq, Fx, lay)
        F = np.zeros((lay.N, lay.N))
        F[:lay.nx] = Fx
        n = lay.n
        F[:n, n:2 * n] += np.eye(n)
        F[n:2 * n] += self.Minv @ Fq
        for j in range(lay.nu):
            F[lay.u(j), lay.w(j)] = 1.0
        return F

    def regime(self, modes, dt):
        key = (tuple(modes), float(dt))
        r = self._cache.get(key)
        if r is not None:
            return r
        with self._lock:                  # a kept system may serve runs on several threads
            return self._new_regime(key, modes, dt)

    def _new_regime(self, key, modes, dt):
        r = self._cache.get(key)
        if r is None:
            F = self.generator(modes)
            Ek = scipy.linalg.expm(F * (dt / 2 ** self.K))
            pows = [Ek]
            for _ in range(self.K):
                pows.append(pows[-1] @ pows[-1])
            pows = pows[::-1]          # pows[j] = E(dt / 2**j)
            rows, targets = [], []
            for ie, (e, m) in enumerate(zip(self.elements, modes)):
                for row, tgt in e.guards(m, self.lay):
                    rows.append(row)
                    targets.append((ie, tgt))
            G = np.array(rows) if rows else np.zeros((0, self.lay.N))
            EG = np.vstack([pows[0], G @ pows[0]])
            r = dict(F=F, E=pows[0], EG=EG, pows=pows, G=G, targets=targets, id=len(self._cache))
            self._cache[key] = r
        return r

    def propagate(self, reg, xi, nfrac):
        """Propagate by ``nfrac * dt / 2**K`` (integer nfrac) using the dyadic powers."""
        K = self.K
        for j in range(K, -1, -1):
            if nfrac & (1 << (K - j)):
                xi = reg["pows"][j] @ xi
        return xi


@dataclass
class SimData:
    """Result of :func:`run` (all arrays sampled at ``t_s``).

    Attributes
    ----------
    t_s : (nt,) s
    outputs : dict name -> (nt,) array in seed units (g, rad/s²)
    q, qd, qdd : (n_dof, nt) in|rad, in/s|rad/s, in/s²|rad/s²
    tire_force_lb : (n_tire, nt) total tire force, compression positive (lb)
    susp_defl_in : (n_susp, nt) suspension compression about static (in)
    separated : (n_tire, nt) bool, tire force zero
    separation_fraction : (n_tire,) fraction of samples separated
    soil_sinkage_in, ymax_in, residual_in : (n_tire, nt) or None
        soil sinkage (down positive), running maximum penetration and residual
        rut ``Y_max (1 - P/R)`` (in).
    n_events : int, number of mode switches; n_regimes: regimes visited.
    """

    t_s: np.ndarray
    outputs: dict
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tire_force_lb: np.ndarray
    susp_defl_in: np.ndarray
    separated: np.ndarray
    separation_fraction: np.ndarray
    soil_sinkage_in: np.ndarray | None = None
    ymax_in: np.ndarray | None = None
    residual_in: np.ndarray | None = None
    n_events: int = 0
    n_regimes: int = 0
    states: np.ndarray | None = field(default=None, repr=False)
    old_in: np.ndarray | None = field(default=None, repr=False)
    modes: np.ndarray | None = field(default=None, repr=False)


def _check_inputs(struct, t_s, zr_in, vr_in):
    t = np.asarray(t_s, float)
    if t.ndim != 1 or t.size < 2:
        raise check.ArgumentError("t_s: expected a 1-D array of at least 2 times (s)")
    dts = np.diff(t)
    if not np.all(np.isfinite(t)) or dts.min() <= 0 or (dts.max() - dts.min()) > 1e-9 * max(1.0, t[-1]):
        raise check.ArgumentError("t_s: expected uniformly spaced, increasing, finite times (s)")
    nt = len(struct.tires)
    out = []
    for name, a in (("zr_in", zr_in), ("vr_in", vr_in)):
        a = np.asarray(a, float)
        if a.shape != (nt, t.size):
            raise check.ArgumentError(f"{name}: expected shape (n_tire={nt}, len(t_s)={t.size}), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise check.ArgumentError(f"{name}: contains NaN or inf")
        out.append(a)
    return t, float(dts.mean()), out[0], out[1]


def following_tires(struct):
    """Each following tire and the tire immediately ahead of it on the same track.

    A tire *follows* when another tire of the same track (same ``tire_y_in``, within
    1e-6 in) runs ahead of it (smaller ``tire_x_in``, by more than 1e-9 in); the tire
    ahead is the nearest such one. With soil, a following tire runs on the soil that
    tire compacted (its Y_max delayed by ``gap_in / V``); a chain of axles on one track
    is a chain of such pairs (the third axle follows the second, which follows the first).

    Returns
    -------
    dict
        Following tire index -> ``(index of the tire ahead, gap_in)``, the gap
        ``x_follow - x_ahead`` (in, > 0), in tire order.
    """
    x = np.asarray(struct.tire_x_in, float)
    y = np.asarray(getattr(struct, "tire_y_in", np.zeros(len(x))), float)
    out = {}
    for i in range(len(x)):
        ahead = [j for j in range(len(x)) if abs(y[j] - y[i]) < 1e-6 and x[j] < x[i] - 1e-9]
        if ahead:
            j = max(ahead, key=lambda k: (x[k], -k))     # the nearest ahead (first listed on a tie)
            out[i] = (j, float(x[i] - x[j]))
    return out


def rear_pairs(struct):
    """Map following tire index -> index of the tire immediately ahead on the same track.

    See :func:`following_tires` (which also gives the gaps); for a two-axle vehicle this is
    rear tire -> front tire.
    """
    return {i: j for i, (j, _) in following_tires(struct).items()}


#: Stated limits of the nonlinear elements' options (lb, lb/in, in).
FRICTION_LB_LIMITS = (0.0, 1e6)
STICK_LB_IN_LIMITS = (0.0, 1e10)
BUMP_GAP_IN_LIMITS = (0.0, 100.0)
BUMP_K_LB_IN_LIMITS = (0.0, 1e10)


def check_run_options(struct, susp_friction_lb=None, susp_k_stick=None, bump_stop=None):
    """Check the nonlinear elements' options of :func:`run` (named errors, before any run).

    Parameters
    ----------
    struct : VehicleStructure
    susp_friction_lb : None, float or (n_susp,) array
        Coulomb friction force per suspension element, 0 to 1e6 lb (finite, not a bool).
    susp_k_stick : None, float or (n_susp,) array
        Stick stiffness, > 0 and <= 1e10 lb/in; only with ``susp_friction_lb``.
    bump_stop : None or dict
        ``dict(gap_in=..., k_lb_in=...)``, both keys required, no others: gap 0 to 100 in,
        rate 0 to 1e10 lb/in.

    Returns
    -------
    dict
        ``friction`` and ``k_stick`` as (n_susp,) arrays or None, ``bump_stop`` as
        ``(gap_in, k_lb_in)`` floats or None.
    """
    ns = len(struct.susp)

    def per_element(x, name, unit, limits, lo_open, what):
        a = check.positive_array(x, name, unit, limits, what=what, lo_open=lo_open)
        if a.ndim > 1 or a.size not in (1, ns):
            raise check.ArgumentError(f"{name}: expected one value or {ns} (one per suspension element "
                                      f"{', '.join(struct.susp)}), got shape {a.shape}")
        return np.broadcast_to(a.ravel() if a.ndim else a, (ns,)).astype(float)

    Fc = ks = bump = None
    if susp_friction_lb is not None:
        Fc = per_element(susp_friction_lb, "susp_friction_lb", "lb", FRICTION_LB_LIMITS, False, "friction forces")
    if susp_k_stick is not None:
        if susp_friction_lb is None:
            raise check.ArgumentError("susp_k_stick: only meaningful with susp_friction_lb (the friction "
                                      "element's stick spring)")
        ks = per_element(susp_k_stick, "susp_k_stick", "lb/in", STICK_LB_IN_LIMITS, True, "stick stiffnesses")
    if bump_stop is not None:
        d = check.options(bump_stop, "bump_stop", ("gap_in", "k_lb_in"), required=("gap_in", "k_lb_in"))
        bump = (check.in_range(d["gap_in"], "bump_stop['gap_in']", BUMP_GAP_IN_LIMITS, "in"),
                check.in_range(d["k_lb_in"], "bump_stop['k_lb_in']", BUMP_K_LB_IN_LIMITS, "lb/in"))
    return dict(friction=Fc, k_stick=ks, bump_stop=bump)


def build_system(struct, *, soil=None, speed_mph=None, lift_off=True, susp_friction_lb=None,
                 susp_k_stick=None, bump_stop=None):
    """Assemble the :class:`PWASystem` for ``struct`` (see :func:`run` for the arguments).

    Returns
    -------
    sysw : PWASystem
    info : dict with ``tires``, ``soils`` (list or None), ``pairs`` (following tire -> the tire
        ahead of it on its track, :func:`following_tires`) and ``tau_s`` (the delay of each
        following tire behind the tire ahead, s, in the order of ``sorted(pairs)``; None without).
    """
    nt = len(struct.tires)
    T = np.asarray(struct.T, float)
    kt = np.asarray(struct.k_tire, float)
    ct = np.asarray(struct.c_tire, float)
    W = np.asarray(struct.static_tire_load_lb, float)
    soils, pairs, tau = None, {}, None
    n_inputs = 2 * nt
    if soil is not None:
        sp_v = 0.0 if speed_mph is None else speed_mph
        try:
            sp_v = float(sp_v)
        except (TypeError, ValueError):
            raise check.ArgumentError(f"speed_mph: expected a speed >= 0 mph, got {check.fmt(speed_mph)}") from None
        if not (math.isfinite(sp_v) and sp_v >= 0):
            raise check.ArgumentError(f"speed_mph: expected a speed >= 0 mph, got {check.fmt(speed_mph)}")
        V = mph_to_in_s(sp_v)
        # stationary vehicle (shake test): no memory decay, every tire on its own soil
        follow = following_tires(struct) if V > 0 else {}
        pairs = {i: j for i, (j, _) in follow.items()}
        sp = soil.per_tire(struct) if hasattr(soil, "per_tire") else [soil] * nt
        if len(sp) != nt:
            raise check.ArgumentError(f"soil: expected one soil per tire ({nt}), got {len(sp)}")
        soils = []
        rear_list = sorted(pairs)
        for i in range(nt):
            p = sp[i]
            i_old = (2 * nt + rear_list.index(i)) if i in pairs else None
            soils.append(SoilElement(struct.tires[i], p.m_e, p.c_s, p.P, p.R,
                                     2.0 * V / p.rt_in, i_old=i_old))
        n_inputs += len(rear_list)
        if pairs:
            tau = [float(follow[i][1] / V) for i in rear_list]
    tires = []
    for i in range(nt):
        tc = TireContact(f"tire_{struct.tires[i]}", i, T[i], kt[i], ct[i], W[i],
                         lift_off=lift_off, soil=None if soils is None else soils[i])
        tc.nt = nt
        tires.append(tc)
    elements = list(tires) + (soils or [])
    S = np.asarray(struct.S, float)
    ns = S.shape[0]
    opts = check_run_options(struct, susp_friction_lb, susp_k_stick, bump_stop)
    if opts["friction"] is not None:
        Fc = opts["friction"]
        ks = opts["k_stick"] if opts["k_stick"] is not None else \
            np.broadcast_to(STICK_STIFFNESS_FACTOR * np.asarray(struct.k_susp, float), (ns,))
        for j in range(ns):
            elements.append(SuspensionFriction(struct.susp[j], S[j], Fc[j], ks[j]))
    if opts["bump_stop"] is not None:
        gap, kb = opts["bump_stop"]
        for j in range(ns):
            elements.append(BumpStop(struct.susp[j], S[j], gap, kb))
    return PWASystem(struct, elements, n_inputs), dict(tires=tires, soils=soils, pairs=pairs,
                                                       tau_s=tau)


def static_state(sysw, u0, modes=None, max_iter=20):
    """Equilibrium ``xi`` of the PWA system for constant inputs ``u0`` (consistent modes).

    Solved per regime (least squares; reset maps make tied states consistent),
    iterating until the modes implied by the state and the guards agree.
    """
    kept = getattr(sysw, "_static", None)
    key = (np.asarray(u0, float).tobytes(), None if modes is None else tuple(modes), max_iter)
    hit = None if kept is None else kept.get(key)       # get: safe beside another thread's eviction
    if hit is not None:
        return hit[0].copy(), list(hit[1])
    xi, modes = _static_state(sysw, u0, modes, max_iter)
    if kept is not None:
        kept[key] = (xi.copy(), tuple(modes))
        while len(kept) > 64:
            kept.popitem(last=False)
    return xi, modes


def _static_state(sysw, u0, modes, max_iter):
    lay = sysw.lay
    modes = [0] * len(sysw.elements) if modes is None else list(modes)
    xi = np.zeros(lay.N)
    for _ in range(max_iter):
        F = sysw.generator(modes)
        A = F[:lay.nx, :lay.nx]
        rhs = -(F[:lay.nx, lay.nx:lay.nx + lay.nu] @ u0 + F[:lay.nx, lay.one])
        x = np.linalg.lstsq(A, rhs, rcond=None)[0]
        xi = np.concatenate([x, u0, np.zeros(lay.nu), [1.0]])
        for e, m in zip(sysw.elements, modes):
            e.reset(m, xi, lay)
        new = list(modes)
        for ie, e in enumerate(sysw.elements):
            for row, tgt in e.guards(modes[ie], lay):
                if row @ xi < -1e-9:
                    new[ie] = tgt
                    break
        if new == modes:
            return xi, modes
        modes = new
    return xi, modes


def run(struct, t_s, zr_in, vr_in, *, soil=None, lift_off=True, susp_friction_lb=None,
        susp_k_stick=None, bump_stop=None, dt_int=None, x0=None, speed_mph=None,
        max_events_per_step=32):
    """Simulate the piecewise-affine vehicle model (exact per-regime discretization).

    Parameters
    ----------
    struct : linveh.models.VehicleStructure
        Vehicle (M, S, k_susp, c_susp, T, k_tire, c_tire, static loads, outputs).
    t_s : (nt,) array, s
        Uniform sample times of the inputs and the outputs.
    zr_in, vr_in : (n_tire, nt) arrays, in and in/s
        Road elevation under each tire and its rate (already through the
        200 rad/s lag, see :mod:`linveh.nonlinear.inputs`), linear between samples.
    soil : None or SoilParams (or object with ``per_tire(struct)``)
        None: rigid surface. Otherwise a dynamic soil element under each tire (one
        SoilParams for all, or an object whose ``per_tire(struct)`` gives one per tire);
        each following tire runs on the delayed Y_max of the tire immediately ahead of
        it on its track (:func:`following_tires`; the seed's truck: rear behind front).
    lift_off : bool
        Limit the tire force to compression (seed: always on).
    susp_friction_lb : None or (n_susp,) array, lb
        Coulomb friction force of an elasto-plastic element on each suspension.
    susp_k_stick : None or (n_susp,) array, lb/in
        Its stick stiffness (default 100 × k_susp).
    bump_stop : None or dict(gap_in=..., k_lb_in=...)
        Bump stop on every suspension element.
    dt_int : float, s, optional
        Internal step; must divide the sample spacing (default: spacing split so
        that dt_int <= 1 ms).
    x0 : array (nx,), optional
        Initial state [q, qd, element states]; default the static equilibrium at
        the first input sample (sinkage W/P under each tire with soil).
    speed_mph : float or None
        Vehicle speed (mph) with soil: memory decay 2V/RT and each following tire's
        delay (x_follow - x_ahead)/V behind the tire ahead. None or 0: a stationary
        vehicle (shake test on soil): no decay, every tire on its own soil.
    max_events_per_step : int
        Cap on mode switches inside one internal step (chatter guard).

    Returns
    -------
    SimData

    Raises
    ------
    ValueError
        Bad shapes, NaN in the inputs, bad dt_int, bad element data.
    SimulationError
        Non-finite or diverging state (hint: reduce dt_int or check the parameters).
    """
    p = _prepare(struct, t_s, zr_in, vr_in, soil=soil, lift_off=lift_off, susp_friction_lb=susp_friction_lb,
                 susp_k_stick=susp_k_stick, bump_stop=bump_stop, dt_int=dt_int, x0=x0, speed_mph=speed_mph,
                 max_events_per_step=max_events_per_step)
    if _kernel() is None:
        _step_numpy(p)
    else:
        _step_compiled([p])
    return p.result()


#: keyword arguments of :func:`run` a member of :func:`run_batch` may give (besides struct, t_s, zr_in, vr_in).
_RUN_KEYWORDS = ("soil", "lift_off", "susp_friction_lb", "susp_k_stick", "bump_stop", "dt_int", "x0",
                 "speed_mph", "max_events_per_step")

#: Bytes of stacked kernel arrays per chunk of a batch (larger batches are stepped in chunks).
BATCH_CHUNK_BYTES = 256 * 2 ** 20


def _value_key(x):
    """A hashable stand-in for an argument (by value where cheap, else by identity: ``("id", id(x))``)."""
    if x is None or isinstance(x, (bool, int, float, str)):
        return x
    if isinstance(getattr(x, "soils", None), dict):                   # TireSoils: tire -> SoilParams
        return ("soils", tuple(sorted((k, _value_key(v)) for k, v in x.soils.items())))
    if isinstance(x, dict):
        return tuple(sorted((k, _value_key(v)) for k, v in x.items()))
    if isinstance(x, (list, tuple, np.ndarray)):
        try:
            return ("array", tuple(np.asarray(x, float).ravel().tolist()))
        except (TypeError, ValueError):
            return ("id", id(x))
    try:
        hash(x)
        return x
    except TypeError:
        return ("id", id(x))


#: The fields of a VehicleStructure that :func:`build_system` reads.
_SYSTEM_FIELDS = ("M", "S", "k_susp", "c_susp", "T", "k_tire", "c_tire", "static_tire_load_lb", "tire_x_in",
                  "tire_y_in")


#: Keys of recent structures by object (kept with them, so the ids stay unique; at most 64).
_STRUCTURE_KEYS = {}


def _structure_key(struct):
    """The structure by the values :func:`build_system` uses (equal parameter sets share a system).

    A structure whose arrays are read-only (those of :mod:`linveh.vehicles`) has its key kept.
    """
    hit = _STRUCTURE_KEYS.get(id(struct))
    if hit is not None and hit[0] is struct:
        return hit[1]
    key = _structure_values(struct)
    if all(isinstance(getattr(struct, f, None), np.ndarray) and not getattr(struct, f).flags.writeable
           for f in _SYSTEM_FIELDS):
        if len(_STRUCTURE_KEYS) >= 64:
            _STRUCTURE_KEYS.pop(next(iter(_STRUCTURE_KEYS)))
        _STRUCTURE_KEYS[id(struct)] = (struct, key)
    return key


def _structure_values(struct):
    return (tuple(struct.dofs), tuple(struct.tires), tuple(struct.susp)) + tuple(
        _value_key(getattr(struct, f, None)) for f in _SYSTEM_FIELDS)


#: The :func:`run` options :func:`build_system` reads.
_SYSTEM_OPTIONS = ("soil", "speed_mph", "lift_off", "susp_friction_lb", "susp_k_stick", "bump_stop")

#: Systems kept between runs (their regime matrices: one ``expm`` per regime saved on every later run of
#: the same vehicle values, soil, speed and options), least recently used first; bounded by count and by
#: the regimes they hold.
_SYSTEMS = OrderedDict()
_SYSTEMS_LOCK = threading.Lock()
SYSTEM_CACHE_SIZE = 32
SYSTEM_CACHE_REGIMES = 4096


def _by_value(key):
    """True when ``key`` holds no identity stand-in (safe to keep beyond the objects' lifetime)."""
    if isinstance(key, tuple):
        return not (len(key) == 2 and key[0] == "id") and all(_by_value(k) for k in key)
    return True


def _system(struct, options, local=None):
    """The ``(PWASystem, info)`` of :func:`build_system`, shared by runs with equal values.

    Kept process-wide (:data:`_SYSTEMS`) when every argument has a value key; otherwise in
    ``local`` (a batch's dict, whose objects stay alive while it runs), or built anew.
    """
    if local is not None:               # a batch: each structure object's key computed once
        skey = local.setdefault(("structure", id(struct)), (struct, _structure_key(struct)))[1]
    else:
        skey = _structure_key(struct)
    key = (skey,) + tuple(_value_key(options[k]) for k in _SYSTEM_OPTIONS)
    if not _by_value(key):
        if local is None:
            return build_system(struct, **options)
        if key not in local:
            local[key] = build_system(struct, **options)
        return local[key]
    with _SYSTEMS_LOCK:
        if key in _SYSTEMS:
            _SYSTEMS.move_to_end(key)
            return _SYSTEMS[key]
    system = build_system(struct, **options)
    with _SYSTEMS_LOCK:
        system = _SYSTEMS.setdefault(key, system)
        while len(_SYSTEMS) > SYSTEM_CACHE_SIZE or (
                len(_SYSTEMS) > 1 and sum(len(sw._cache) for sw, _ in _SYSTEMS.values()) > SYSTEM_CACHE_REGIMES):
            _SYSTEMS.popitem(last=False)
    return system


def _layout(p):
    """What every member of a batch must share: the state layout, elements and time grid."""
    lay = p.sysw.lay
    return dict(elements=tuple((type(e).__name__, len(e.modes)) for e in p.sysw.elements),
                layout=(lay.n, lay.nx, lay.nu),
                following_tires=tuple(p.rear_list), samples=p.n_samp, internal_steps=p.n_steps,
                dt_int_s=p.h, t0_s=float(p.t[0]))


_SAY = {"layout": lambda v: f"(dofs, states, inputs) = {v}",
        "elements": lambda v: f"elements {[e for e, _ in v]}",
        "following_tires": lambda v: f"following tires {list(v)}",
        "samples": lambda v: f"{v} samples", "internal_steps": lambda v: f"{v} internal steps",
        "dt_int_s": lambda v: f"an internal step of {v:g} s", "t0_s": lambda v: f"a start time of {v:g} s"}


def _describe(key, v):
    return _SAY[key](v)


def run_batch(members, labels=None):
    """Many :func:`run` s of one layout stepped together (one compiled kernel call per chunk).

    Members that share the vehicle structure object, soil, speed and options share their
    system (the regime matrices are computed once).

    Parameters
    ----------
    members : sequence of dict
        Each the arguments of :func:`run`: ``struct``, ``t_s``, ``zr_in``, ``vr_in`` and any
        of its keywords (``soil``, ``speed_mph``, ``susp_friction_lb``, ...).
    labels : sequence of str, optional
        Names of the members in error messages (default ``members[i]``).

    Returns
    -------
    list of SimData
        One per member, equal to :func:`run` of that member.

    Raises
    ------
    ValueError
        Before any member is stepped: a member's bad argument (NaN, shape, ...) or a member whose
        layout differs from the first's (another vehicle layout, element set, duration, sample
        count or internal step), named: ``members[3]: ...``.
    SimulationError
        A member diverged (named).
    """
    members = list(members)
    if not members:
        raise check.ArgumentError("members: expected at least one run")
    labels = [f"members[{i}]" for i in range(len(members))] if labels is None else list(labels)
    preps, systems, first = [], {}, None
    for lab, m in zip(labels, members):
        if not isinstance(m, dict):
            raise check.ArgumentTypeError(f"{lab}: expected a dict of run() arguments, got {check.fmt(m)}")
        missing = [k for k in ("struct", "t_s", "zr_in", "vr_in") if k not in m]
        unknown = sorted(set(m) - {"struct", "t_s", "zr_in", "vr_in", *_RUN_KEYWORDS})
        if missing or unknown:
            raise check.ArgumentError(f"{lab}: " + (f"missing {missing}" if missing else "") +
                                      ("; " if missing and unknown else "") +
                                      (f"unknown keys {unknown} (known: {list(_RUN_KEYWORDS)})" if unknown else ""))
        kw = {k: m.get(k) for k in _RUN_KEYWORDS}
        kw["lift_off"] = m.get("lift_off", True)
        kw["max_events_per_step"] = m.get("max_events_per_step", 32)
        try:
            system = _system(m["struct"], {k: kw[k] for k in _SYSTEM_OPTIONS}, systems)
            p = _prepare(m["struct"], m["t_s"], m["zr_in"], m["vr_in"], system=system, **kw)
        except check.ArgumentError as e:
            raise type(e)(f"{lab}: {e}") from None
        lay = _layout(p)
        if first is None:
            first = lay
        for k, v in lay.items():
            if v != first[k]:
                raise check.ArgumentError(f"{lab}: {_describe(k, v)}, but {labels[0]} has "
                                          f"{_describe(k, first[k])}: a batch steps its members together "
                                          f"(one layout and time grid; run the others in another batch)")
        preps.append(p)
    if _kernel() is None:
        for lab, p in zip(labels, preps):
            try:
                _step_numpy(p)
            except SimulationError as e:
                raise SimulationError(f"{lab}: {e}") from None
    else:
        p0 = preps[0]
        per = 8 * (2 * p0.U.size + p0.sysw.lay.nx * p0.n_samp + p0.mhist.size) + 1
        n = max(1, int(BATCH_CHUNK_BYTES // per))
        for i in range(0, len(preps), n):
            _step_compiled(preps[i:i + n], labels[i:i + n])
    return [p.result() for p in preps]


class _Run:
    """One run between :func:`_prepare` and :meth:`result`: its system, inputs, state and, once stepped,
    ``X`` (states at the samples), ``RID`` (regime id per sample), ``MODES``, ``regs_by_id``, ``n_events``."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def result(self):
        U = self.U[:, ::self.nsub] if self.nsub > 1 else self.U
        return _collect(self.struct, self.sysw, self.info, self.t, U, self.X, self.RID, self.MODES,
                        self.regs_by_id, self.n_events)


#: Environment variable that forces the numpy stepping loop even where numba is installed.
NO_NUMBA_ENV = "LINVEH_NO_NUMBA"


def _kernel():
    """The compiled kernel module, or None (numba missing, or ``LINVEH_NO_NUMBA`` set to anything but 0/empty)."""
    if os.environ.get(NO_NUMBA_ENV, "").strip() not in ("", "0"):
        return None
    try:
        # heavy optional dependency (numba, ~0.5 s to import): only when a time-domain run starts
        from . import _kernel as kern
    except ImportError:
        return None
    return kern


def compiled():
    """True when :func:`run` steps with the compiled (numba) kernel, False for the numpy loop."""
    return _kernel() is not None


def _prepare(struct, t_s, zr_in, vr_in, *, soil, lift_off, susp_friction_lb, susp_k_stick, bump_stop,
             dt_int, x0, speed_mph, max_events_per_step, system=None):
    """Checks, system, inputs on the internal grid and the initial state of one :func:`run` (a :class:`_Run`).

    ``system``: a ``(PWASystem, info)`` of :func:`build_system` to share (its regime cache) between
    runs of one batch; None builds it here.
    """
    t, dt_s, zr, vr = _check_inputs(struct, t_s, zr_in, vr_in)
    max_events_per_step = check.integer(max_events_per_step, "max_events_per_step", 1, 10_000)
    if dt_int is None:
        nsub = int(np.ceil(dt_s / 1e-3 - 1e-9))
    else:
        dt_int = check.number(dt_int, "dt_int", "s", lo=0.0, hi=dt_s * (1 + 1e-9), lo_open=True,
                              what="an internal step")
        check.sample_count(dt_s / dt_int * t.size, "dt_int", "internal steps")
        nsub = int(round(dt_s / dt_int))
        if nsub < 1 or abs(nsub * dt_int - dt_s) > 1e-6 * dt_s:
            raise check.ArgumentError(f"dt_int: expected a divisor of the sample spacing {check.fmt(dt_s)} s, "
                                      f"got {check.fmt(dt_int)}")
    h = dt_s / nsub
    if system is None:
        system = _system(struct, dict(soil=soil, speed_mph=speed_mph, lift_off=lift_off,
                                      susp_friction_lb=susp_friction_lb, susp_k_stick=susp_k_stick,
                                      bump_stop=bump_stop))
    sysw, info = system
    lay = sysw.lay
    nt_t = len(struct.tires)
    pairs = info["pairs"]
    rear_list = sorted(pairs)
    soils = info["soils"]
    n_samp = t.size
    n_steps = (n_samp - 1) * nsub
    # inputs on the internal grid (linear interpolation = FOH of the samples)
    # (zeros: the delayed-memory rows are filled below and on the fly)
    if nsub > 1:
        ti = t[0] + h * np.arange(n_steps + 1)
        U = np.zeros((lay.nu, n_steps + 1))
        for i in range(nt_t):
            U[i] = np.interp(ti, t, zr[i])
            U[nt_t + i] = np.interp(ti, t, vr[i])
    else:
        U = np.zeros((lay.nu, n_steps + 1))
        U[:nt_t] = zr
        U[nt_t:2 * nt_t] = vr
    # initial state
    u0 = U[:, 0].copy()
    if rear_list:
        # a following tire meets soil compacted by the tire ahead at static equilibrium: a
        # fixed point (the memory ahead depends on the following loads through the body;
        # along a chain of axles it settles one link per iteration), started from virgin soil
        front_m = [soils[pairs[ir]].i_m for ir in rear_list]
        for _ in range(20 + len(rear_list)):
            xs, _ = static_state(sysw, u0)
            prev = u0[2 * nt_t:].copy()
            u0[2 * nt_t:] = xs[front_m]
            if np.abs(u0[2 * nt_t:] - prev).max() <= 1e-12 * (1.0 + np.abs(prev).max()):
                break
        U[2 * nt_t:, :] = u0[2 * nt_t:, None]
    if x0 is None:
        xi, modes = static_state(sysw, u0)
    else:
        x0 = np.asarray(x0, float)
        if x0.shape != (lay.nx,) or not np.all(np.isfinite(x0)):
            raise check.ArgumentError(f"x0: expected {lay.nx} finite initial states")
        xi = np.concatenate([x0, u0, np.zeros(lay.nu), [1.0]])
        modes = [e.initial_mode(xi, lay) for e in sysw.elements]
    # delay bookkeeping
    nx, nu, N = lay.nx, lay.nu, lay.N
    dsteps, dsteps_each, ds_col, rows_f, front_m_idx, mhist, m_static, io0 = \
        1.0, np.zeros(0), None, None, np.zeros(0, np.int64), np.zeros((0, n_steps + 1)), np.zeros(0), 2 * nt_t
    if rear_list:
        # one delay per following tire: (x_follow - x_ahead) / V, in internal steps
        dsteps_each = np.array(info["tau_s"], float) / h
        dsteps = float(dsteps_each.min())
        if dsteps < 1.0:
            raise check.ArgumentError("dt_int: the delay between a tire and the tire ahead of it on its track "
                                      "must exceed the internal step")
        ds_col = dsteps_each[:, None]
        rows_f = np.arange(len(rear_list))[:, None]
        front_m_idx = np.array([soils[pairs[ir]].i_m for ir in rear_list])
        mhist = np.empty((len(rear_list), n_steps + 1))
        mhist[:, 0] = xi[front_m_idx]
        m_static = mhist[:, 0].copy()
        io0 = 2 * nt_t
    # input rates over each step (FOH); the delayed rows are filled on the fly
    WdT = np.ascontiguousarray((np.diff(U, axis=1) / h).T)
    reg = sysw.regime(modes, h)
    return _Run(struct=struct, sysw=sysw, info=info, t=t, h=h, nsub=nsub, n_samp=n_samp, n_steps=n_steps,
                U=U, WdT=WdT, xi=xi, modes=list(modes), reg0=reg, rear_list=rear_list, dsteps=dsteps,
                dsteps_each=dsteps_each, ds_col=ds_col, rows_f=rows_f, front_m_idx=front_m_idx,
                mhist=mhist, m_static=m_static, io0=io0, max_events_per_step=max_events_per_step)


def _step_numpy(p):
    """Today's stepping loop in numpy (the reference the compiled kernel equals; used without numba)."""
    sysw, t, h, nsub, n_samp, n_steps = p.sysw, p.t, p.h, p.nsub, p.n_samp, p.n_steps
    U, WdT, xi, modes, reg = p.U, p.WdT, p.xi, p.modes, p.reg0
    rear_list, dsteps, ds_col, rows_f = p.rear_list, p.dsteps, p.ds_col, p.rows_f
    front_m_idx, mhist, m_static, io0 = p.front_m_idx, p.mhist, p.m_static, p.io0
    max_events_per_step = p.max_events_per_step
    lay = sysw.lay
    nx, nu, N = lay.nx, lay.nu, lay.N
    X = np.empty((nx, n_samp))
    RID = np.empty(n_samp, dtype=np.int64)
    X[:, 0] = xi[:nx]
    RID[0] = reg["id"]
    regs_by_id = {reg["id"]: (tuple(modes), reg)}
    full = 1 << sysw.K
    n_events = 0
    tol = 1e-9
    scale_lim = 1e6
    wsl = slice(nx + nu, nx + 2 * nu)
    EG, ng = reg["EG"], reg["G"].shape[0]
    last_check = 0
    rid = reg["id"]
    next_fill = 0
    for k in range(n_steps):
        if rear_list and k >= next_fill:
            # delayed front Y_max at t_{j} - tau for the next block of steps: the history
            # it needs (>= tau old) is already computed, so fill a block at once
            blk = max(1, int(dsteps) - 1)
            j = np.arange(k + 1, min(k + 1 + blk, n_steps + 1))
            jj = j[None, :] - ds_col                                  # (n_follow, block)
            ja = np.floor(jj).astype(int)
            fa = jj - ja
            jac = np.clip(ja, 0, k)
            jb = np.clip(ja + 1, 0, k)
            vals = mhist[rows_f, jac] * (1 - fa) + mhist[rows_f, jb] * fa
            vals = np.where(jj <= 0, m_static[:, None], vals)
            U[io0:, j] = vals
            WdT[j - 1, io0:] = ((U[io0:, j] - U[io0:, j - 1]) / h).T
            next_fill = j[-1]
        xi[wsl] = WdT[k]
        y = EG @ xi
        if ng and y[N:].min() < -tol:
            # event handling inside the step
            pos = 0
            cur = xi
            end = y[:N]
            nev = 0
            while True:
                g0 = reg["G"] @ cur
                g1 = reg["G"] @ end
                viol = np.flatnonzero(g1 < -tol)
                if viol.size == 0 or nev >= max_events_per_step:
                    break
                den = g0[viol] - g1[viol]
                fr = np.where(den > 0, np.clip(g0[viol], 0, None) / np.where(den > 0, den, 1), 0.0)
                a = int(np.argmin(fr))
                remaining = full - pos
                nf = min(max(int(round(fr[a] * remaining)), 0), remaining)
                if nf > 0:
                    cur = sysw.propagate(reg, cur, nf)
                pos += nf
                ie, tgt = reg["targets"][viol[a]]
                modes[ie] = tgt
                cur = cur.copy()
                sysw.elements[ie].reset(tgt, cur, lay)
                reg = sysw.regime(modes, h)
                if reg["id"] not in regs_by_id:
                    regs_by_id[reg["id"]] = (tuple(modes), reg)
                n_events += 1
                nev += 1
                if pos >= full:
                    end = cur
                    break
                end = sysw.propagate(reg, cur, full - pos)
            xi = end.copy()
            EG, ng, rid = reg["EG"], reg["G"].shape[0], reg["id"]
        else:
            xi = y[:N]
        if rear_list:
            mhist[:, k + 1] = xi[front_m_idx]
        if nsub == 1:
            X[:, k + 1] = xi[:nx]
            RID[k + 1] = rid
        elif (k + 1) % nsub == 0:
            js = (k + 1) // nsub
            X[:, js] = xi[:nx]
            RID[js] = rid
        if k - last_check >= 255 or k == n_steps - 1:
            last_check = k
            if not np.isfinite(xi).all() or np.abs(xi[:nx]).max() > scale_lim:
                raise _diverged(t[0] + (k + 1) * h, xi[:nx])
    p.X, p.RID, p.regs_by_id, p.n_events = X, RID, regs_by_id, n_events
    p.MODES = _modes_per_sample(RID, regs_by_id)


def _diverged(t_s, x, prefix=""):
    return SimulationError(
        f"{prefix}simulation diverged or produced NaN near t = {t_s:.4f} s (max |state| = "
        f"{np.nanmax(np.abs(x)):.3g}); hint: check the vehicle/soil parameters "
        f"(positive masses, stiffnesses, damping) and the input amplitude, or reduce dt_int")


def _modes_per_sample(RID, regs_by_id):
    """(n_el, n_samp) int8 modes of the regime ``RID`` of each sample."""
    ids = sorted(regs_by_id)
    table = np.zeros((len(regs_by_id[ids[0]][0]), ids[-1] + 1), dtype=np.int8)      # (n_el, id)
    table[:, ids] = np.array([regs_by_id[i][0] for i in ids], dtype=np.int8).T
    return np.take(table, RID, axis=1)


class _RegimeTables:
    """The regimes of a batch's systems as the arrays of :func:`linveh.nonlinear._kernel.step` (grown on demand)."""

    #: The arrays the kernel reads (shared, never written once kept on a system: copied before growing).
    SHARED = ("EGt", "G", "NG", "TG_EL", "TG_MODE", "POWS", "keys", "key_ids")

    def __init__(self, systems, h, n_runs):
        s0 = systems[0]
        self.n_runs = n_runs
        kept = s0._tables.get(float(h)) if len(systems) == 1 else None
        if kept is not None:
            # the tables of earlier runs of this system: no regime to add, no table to build
            self.__dict__.update(kept)
            self.systems, self.table, self.shared = systems, list(kept["table"]), True
            self.VISITED = np.zeros((n_runs, self.cap), np.int8)
            return
        self.shared = False
        lay = s0.lay
        self.systems, self.h, self.N = systems, h, lay.N
        self.K = s0.K
        n_modes = [len(e.modes) for e in s0.elements]
        self.radix = np.cumprod([1] + n_modes[:-1]).astype(np.int64)
        self.stride = int(np.prod(n_modes, dtype=object))
        self.ngmax = max(sum(max(len(e.guards(m, lay)) for m in range(len(e.modes))) for e in s.elements)
                         for s in systems)
        rs = [[[e.reset_rows(m, lay) for m in range(len(e.modes))] for e in s.elements] for s in systems]
        n_rs = max([1] + [len(r) for a in rs for b in a for r in b])
        shape = (len(systems), len(n_modes), max(n_modes), n_rs)
        self.RS_IDX = np.full(shape, -1, np.int64)
        self.RS_ROW = np.zeros(shape + (lay.N,))
        for si, a in enumerate(rs):
            for ie, b in enumerate(a):
                for m, rows in enumerate(b):
                    for j, (idx, row) in enumerate(rows):
                        self.RS_IDX[si, ie, m, j] = idx
                        self.RS_ROW[si, ie, m, j] = row
        self.table = []
        self._alloc(16)

    def keep(self):
        """Keep these tables on their system (one-system batches) for its later runs (read-only from now)."""
        if len(self.systems) != 1 or self.shared:
            return
        names = self.SHARED + ("RS_IDX", "RS_ROW", "radix", "stride", "ngmax", "K", "N", "h", "cap")
        kept = {k: getattr(self, k) for k in names}
        kept["table"] = tuple(self.table)
        self.systems[0]._tables[float(self.h)] = kept
        self.shared = True

    def fits(self):
        """The regime keys fit int64 (else the batch steps with the numpy loop)."""
        return self.stride * len(self.systems) < 2 ** 62

    def _alloc(self, cap):
        N, ng, K = self.N, self.ngmax, self.K
        old = getattr(self, "EGt", None)
        arrays = dict(EGt=np.zeros((cap, N, N + ng)), G=np.zeros((cap, ng, N)), NG=np.zeros(cap, np.int64),
                      TG_EL=np.zeros((cap, ng), np.int64), TG_MODE=np.zeros((cap, ng), np.int64),
                      POWS=np.zeros((cap, K + 1, N, N)), keys=np.zeros(cap, np.int64),
                      key_ids=np.zeros(cap, np.int64), VISITED=np.zeros((self.n_runs, cap), np.int8))
        if old is not None:
            n = old.shape[0]
            for name, a in arrays.items():
                a[:n] = getattr(self, name) if name != "VISITED" else 0
            arrays["VISITED"][:, :n] = self.VISITED
        self.__dict__.update(arrays)
        self.cap = cap

    def key(self, si, modes):
        return int(si) * self.stride + int(np.dot(np.asarray(modes, np.int64), self.radix))

    def find(self, si, modes):
        """Global id of the regime ``modes`` of system ``si``, computing it if new."""
        key = self.key(si, modes)
        n = len(self.table)
        at = int(np.searchsorted(self.keys[:n], key))
        if at < n and self.keys[at] == key:
            return int(self.key_ids[at])
        reg = self.systems[si].regime([int(m) for m in modes], self.h)
        if self.shared:                       # kept tables are read by other runs: grow a copy
            for name in self.SHARED:
                setattr(self, name, getattr(self, name).copy())
            self.shared = False
        if n >= self.cap:
            self._alloc(2 * self.cap)
        g = n
        ng = reg["G"].shape[0]
        self.EGt[g, :, :self.N + ng] = reg["EG"].T
        self.G[g, :ng] = reg["G"]
        self.NG[g] = ng
        for i, (ie, tgt) in enumerate(reg["targets"]):
            self.TG_EL[g, i], self.TG_MODE[g, i] = ie, tgt
        self.POWS[g] = np.array(reg["pows"]).transpose(0, 2, 1)       # transposed: the kernel's column order
        self.keys[at + 1:n + 1] = self.keys[at:n].copy()
        self.key_ids[at + 1:n + 1] = self.key_ids[at:n].copy()
        self.keys[at], self.key_ids[at] = key, g
        self.table.append((tuple(int(m) for m in modes), reg))
        return g


def _step_compiled(runs, labels=None):
    """Step the prepared runs (one layout) in one compiled kernel call (regimes added on demand)."""
    kern = _kernel()
    p0 = runs[0]
    lay = p0.sysw.lay
    B, N, nx, nu = len(runs), lay.N, lay.nx, lay.nu
    systems, SYS = [], np.empty(B, np.int64)
    for b, p in enumerate(runs):
        si = next((i for i, s in enumerate(systems) if s is p.sysw), None)
        if si is None:
            si = len(systems)
            systems.append(p.sysw)
        SYS[b] = si
    tab = _RegimeTables(systems, p0.h, B)
    if not tab.fits():
        for p in runs:
            _step_numpy(p)
        return
    n_samp, n_steps = p0.n_samp, p0.n_steps

    def batch(name):
        """The runs' arrays ``name`` stacked (one run: a view of its own, no copy)."""
        arrays = [getattr(p, name) for p in runs]
        return arrays[0][None] if B == 1 else np.stack(arrays)
    U, WdT = batch("U"), batch("WdT")
    XI = np.stack([p.xi for p in runs]).astype(float)
    MODE = np.array([p.modes for p in runs], np.int64).reshape(B, len(p0.sysw.elements))
    REG = np.array([tab.find(SYS[b], p.modes) for b, p in enumerate(runs)], np.int64)
    tab.VISITED[np.arange(B), REG] = 1
    X = np.empty((B, nx, n_samp))
    X[:, :, 0] = XI[:, :nx]
    RID = np.empty((B, n_samp), np.int64)
    RID[:, 0] = REG
    zi = lambda dtype=np.int64: np.zeros(B, dtype)          # noqa: E731
    KK, PEND, PEND_POS, PEND_NEV, NEXT_FILL, LAST_CHECK, NEV = (zi() for _ in range(7))
    mhist = batch("mhist")
    m_static = np.stack([p.m_static for p in runs]).reshape(B, -1)
    ds_each = np.stack([p.dsteps_each for p in runs]).reshape(B, -1).astype(float)
    dsteps = np.array([p.dsteps for p in runs], float)
    front = np.asarray(p0.front_m_idx, np.int64)
    b0 = 0
    while True:
        status, b, k = kern.step(
            b0, tab.K, p0.nsub, n_steps, p0.h, 1e-9, 1e6, p0.max_events_per_step, nx, nu, p0.io0,
            U, WdT, XI, MODE, REG, KK, PEND, PEND_POS, PEND_NEV, NEXT_FILL, LAST_CHECK, NEV,
            X, RID, tab.VISITED, mhist, m_static, ds_each, dsteps, front,
            SYS, tab.radix, tab.stride, tab.keys, tab.key_ids, len(tab.table),
            tab.EGt, tab.G, tab.NG, tab.TG_EL, tab.TG_MODE, tab.POWS, tab.RS_IDX, tab.RS_ROW)
        if status == kern.DONE:
            break
        if status == kern.DIVERGED:
            prefix = "" if labels is None else f"{labels[b]}: "
            raise _diverged(runs[b].t[0] + (k + 1) * runs[b].h, XI[b, :nx], prefix)
        tab.find(SYS[b], MODE[b])
        b0 = b
    tab.keep()
    for b, p in enumerate(runs):
        p.U, p.X, p.RID, p.n_events = U[b], X[b], RID[b], int(NEV[b])
        p.regs_by_id = {int(g): tab.table[g] for g in np.flatnonzero(tab.VISITED[b, :len(tab.table)])}
        p.MODES = _modes_per_sample(p.RID, p.regs_by_id)


def _on_samples(A, X, Us, Wd, lay):
    """Rows ``A`` (m, N) over xi applied to the samples ``[X; Us; Wd(); 1]`` without stacking them
    (``Wd``: a callable giving the input rates, called only when a row uses them)."""
    nx, nu = lay.nx, lay.nu
    Aw = A[:, nx + nu:nx + 2 * nu]
    y = A[:, :nx] @ X + A[:, nx:nx + nu] @ Us
    if np.any(Aw):
        y = y + Aw @ Wd()
    return y + A[:, lay.one][:, None]


def _rows_compiled(kern, A, rid, X, Us, Wd, lay):
    """Rows ``A`` (n_reg, m, N) of each sample's regime ``rid`` on the samples, in the compiled loop."""
    nx, nu = lay.nx, lay.nu
    use_w = bool(np.any(A[:, :, nx + nu:nx + 2 * nu]))
    out = np.empty((A.shape[1], X.shape[1]))
    kern.rows_on_samples(A, rid, X, Us, Wd() if use_w else np.zeros((nu, 1)), use_w, out)
    return out


def _collect(struct, sysw, info, t, Us, X, RID, MODES, regs_by_id, n_events):
    lay = sysw.lay
    n = lay.n
    nsamp = t.size
    kern = _kernel()
    # input rates for the outputs (they only matter through old' in the soil memory): computed once, if used
    rates = []

    def Wd():
        if not rates:
            rates.append(np.gradient(Us, t, axis=1) if nsamp > 1 else np.zeros_like(Us))
        return rates[0]
    if kern is not None:
        # per-sample products in the compiled loops: a BLAS product of these small, long matrices
        # runs multi-threaded and on a loaded machine costs ~10x more than the loop (issue 21)
        Aq = np.zeros((max(regs_by_id) + 1, n, lay.N))
        for rid, (key, reg) in regs_by_id.items():
            Aq[rid] = reg["F"][n:2 * n]
        qdd = _rows_compiled(kern, Aq, RID, X, Us, Wd, lay)
    else:
        qdd = np.empty((n, nsamp))
        for rid, (key, reg) in regs_by_id.items():
            sel = np.flatnonzero(RID == rid)
            if sel.size == nsamp:
                qdd[:] = _on_samples(reg["F"][n:2 * n], X, Us, Wd, lay)
            elif sel.size:
                qdd[:, sel] = _on_samples(reg["F"][n:2 * n], X[:, sel], Us[:, sel], lambda: Wd()[:, sel], lay)
    q, qd = X[:n], X[n:2 * n]
    tires = info["tires"]
    ntire = len(tires)
    sep = MODES[:ntire] != 0
    F_tire = np.array([tc.force_row(lay) for tc in tires])
    S = np.asarray(struct.S, float)
    out_rows = np.array([np.asarray(spec[0], float) for spec in struct.outputs.values()]).reshape(-1, n)
    if kern is not None:
        tf_all = _rows_compiled(kern, F_tire[None], np.zeros(0, np.int64), X, Us, Wd, lay)
        Y = np.empty((out_rows.shape[0], nsamp))
        kern.matmul(out_rows, qdd, Y)
        susp = np.empty((S.shape[0], nsamp))
        kern.matmul(np.ascontiguousarray(S), np.ascontiguousarray(q), susp)
    else:
        tf_all = _on_samples(F_tire, X, Us, Wd, lay)
        Y = out_rows @ qdd
        susp = S @ q
    tf = np.where(sep, 0.0, tf_all)
    outputs = {}
    for i, (name, spec) in enumerate(struct.outputs.items()):
        outputs[name] = float(spec[2]) * Y[i]
    data = SimData(t_s=t, outputs=outputs, q=q, qd=qd, qdd=qdd, tire_force_lb=tf,
                   susp_defl_in=susp, separated=sep, separation_fraction=sep.mean(axis=1),
                   n_events=n_events, n_regimes=len(regs_by_id), states=X, modes=MODES,
                   old_in=Us[2 * len(struct.tires):])
    soils = info["soils"]
    if soils is not None:
        data.soil_sinkage_in = np.array([X[s.i_s] for s in soils])
        data.ymax_in = np.array([X[s.i_m] for s in soils])
        data.residual_in = np.array([X[s.i_m] * (1.0 - s.P / s.R) for s in soils])
    return data
