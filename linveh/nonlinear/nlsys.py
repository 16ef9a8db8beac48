"""The same physics as :mod:`linveh.nonlinear.core` as a ``control.nlsys`` system.

States: the dofs ``<dof>``, ``<dof>_dot``, and per tire with soil
``soil_s_<t>`` (sinkage, in, down positive), ``soil_v_<t>`` (in/s),
``soil_ymax_<t>`` (running maximum penetration, in). Inputs ``zr_<t>`` (in),
``vr_<t>`` (in/s) and, for each following tire on soil, ``old_<t>`` (the Y_max of the tire
ahead of it on its track, delayed by their spacing / V, in) and ``oldd_<t>`` (its rate, in/s). With suspension friction, one more state per
suspension element, ``fric_e_<s>`` (stick-spring deflection, in), after the soil
states (the layout of :func:`linveh.nonlinear.core.run`).
Outputs: the seed channels (g, rad/s²) then ``ftire_<t>`` (lb).

Regimes with ``np.maximum`` / ``np.where``:

* tire force ``max(0, W + k (zr - s - T q) + c (vr - s' - T q'))``;
* soil spring ``P m + R min(s - m, 0) + P max(s - m, 0)`` (continuous);
* bump stop ``k_b (max(S q - gap, 0) + min(S q + gap, 0))`` (continuous);
* friction: stick-spring force ``k e`` with ``e' = (S q)'·g``, ``g`` = 1 while
  ``|k e| < F`` and fading to 0 over a relative width ``eps_rel`` = 1e-6 of ``F``
  as the slider reaches ``±F`` moving outward (the exact stick/slip switch of
  :mod:`core` is its ``eps -> 0`` limit);
* Y_max rate ``d + max(0, s' - d)·clip(1 + (s - m)/eps, 0, 1)`` with the decay
  ``d = -lam (m - old) + old'``: Y_max follows the sinkage when the soil is at its
  maximum and being pushed deeper, decays otherwise. ``eps`` = 1e-6 in is the
  width of the blend that keeps the right-hand side continuous (the exact
  hybrid switch of :mod:`core` is its eps -> 0 limit; the sliding motion on
  s = m is otherwise a chattering discontinuity for an adaptive solver).

python-control has no time delay, so a following tire's delayed Y_max is an input; the
``ivp`` method of :func:`linveh.nonlinear.simulate` feeds it from the fast
simulation of the same run (documented in the result's ``notes``).
"""

from __future__ import annotations

import numpy as np

from ..units import mph_to_in_s
from .core import rear_pairs, STICK_STIFFNESS_FACTOR

__all__ = ["vehicle_nlsys", "EPS_IN"]

EPS_IN = 1e-6


def vehicle_nlsys(struct, soil=None, speed_mph=None, lift_off=True, eps_in=EPS_IN, susp_friction_lb=None,
                  susp_k_stick=None, bump_stop=None, eps_rel=1e-6):
    """Build the ``control.nlsys`` model of ``struct`` (rigid or on soil).

    Parameters
    ----------
    struct : VehicleStructure
    soil : SoilParams or None
    speed_mph : float, needed with soil
    lift_off : bool, limit the tire force to compression
    susp_friction_lb, susp_k_stick, bump_stop
        The suspension friction (lb, stick stiffness lb/in, default
        ``STICK_STIFFNESS_FACTOR`` × the spring rate) and bump stops
        (``dict(gap_in=..., k_lb_in=...)``) of :func:`linveh.nonlinear.core.run`.

    Returns
    -------
    control.NonlinearIOSystem
    """
    import control

    n = len(struct.dofs)
    nt = len(struct.tires)
    M = np.asarray(struct.M, float)
    Minv = np.linalg.inv(M)
    S = np.asarray(struct.S, float)
    Ks = S.T @ (np.asarray(struct.k_susp, float)[:, None] * S)
    Cs = S.T @ (np.asarray(struct.c_susp, float)[:, None] * S)
    T = np.asarray(struct.T, float)
    kt = np.asarray(struct.k_tire, float)
    ct = np.asarray(struct.c_tire, float)
    W = np.asarray(struct.static_tire_load_lb, float)
    gvec = T.T @ W
    rows = np.array([scale * np.asarray(row, float) for row, _, scale in struct.outputs.values()])
    tn = list(struct.tires)
    states = list(struct.dofs) + [f"{d}_dot" for d in struct.dofs]
    inputs = [f"zr_{t}" for t in tn] + [f"vr_{t}" for t in tn]
    has_soil = soil is not None
    pairs = rear_pairs(struct) if has_soil else {}
    rear = sorted(pairs)
    if has_soil:
        if speed_mph is None or not speed_mph > 0:
            raise ValueError("speed_mph: expected a speed > 0 mph with soil")
        sp = soil.per_tire(struct) if hasattr(soil, "per_tire") else [soil] * nt
        me = np.array([p.m_e for p in sp])
        cs = np.array([p.c_s for p in sp])
        P = np.array([p.P for p in sp])
        R = np.array([p.R for p in sp])
        lam = np.array([2.0 * mph_to_in_s(speed_mph) / p.rt_in for p in sp])
        for t in tn:
            states += [f"soil_s_{t}", f"soil_v_{t}", f"soil_ymax_{t}"]
        inputs += [f"old_{tn[i]}" for i in rear] + [f"oldd_{tn[i]}" for i in rear]
    nr = len(rear)
    outputs = list(struct.outputs) + [f"ftire_{t}" for t in tn]
    ns = S.shape[0]
    nsoil = 3 * nt if has_soil else 0
    has_fric = susp_friction_lb is not None
    if has_fric:
        Fc = np.broadcast_to(np.asarray(susp_friction_lb, float), (ns,)).copy()
        kst = np.broadcast_to(np.asarray(susp_k_stick if susp_k_stick is not None else
                                         STICK_STIFFNESS_FACTOR * np.asarray(struct.k_susp, float), float),
                              (ns,)).copy()
        if np.any(Fc < 0) or np.any(kst <= 0):
            raise ValueError("susp_friction_lb, susp_k_stick: expected F >= 0 lb and k_stick > 0 lb/in")
        states += [f"fric_e_{nm}" for nm in struct.susp]
    if bump_stop is not None:
        try:
            gap, kb = float(bump_stop["gap_in"]), float(bump_stop["k_lb_in"])
        except (KeyError, TypeError, ValueError):
            raise ValueError("bump_stop: expected dict(gap_in=..., k_lb_in=...)") from None

    def susp_force(x, q):
        """Extra suspension-element forces (lb, compression positive): friction and bump stop."""
        f = np.zeros(ns)
        if has_fric:
            f = f + kst * x[2 * n + nsoil:]
        if bump_stop is not None:
            d = S @ q
            f = f + kb * (np.maximum(d - gap, 0.0) + np.minimum(d + gap, 0.0))
        return f

    def qdd_of(x, f):
        q, qd = x[:n], x[n:2 * n]
        return Minv @ (-Ks @ q - Cs @ qd - S.T @ susp_force(x, q) + T.T @ f - gvec)

    def fric_rate(x):
        dv = S @ x[n:2 * n]
        r = kst * x[2 * n + nsoil:] / np.where(Fc > 0, Fc, 1.0)
        room = np.where(dv > 0, 1.0 - r, 1.0 + r)
        g = np.clip(room / eps_rel, 0.0, 1.0)
        return np.where(Fc > 0, dv * g, 0.0)

    def tire_force(x, u):
        q, qd = x[:n], x[n:2 * n]
        f = W + kt * (u[:nt] - T @ q) + ct * (u[nt:2 * nt] - T @ qd)
        if has_soil:
            ss = x[2 * n:2 * n + nsoil].reshape(nt, 3)
            f = f - kt * ss[:, 0] - ct * ss[:, 1]
        return np.maximum(f, 0.0) if lift_off else f

    def updfcn(t, x, u, params=None):
        qd = x[n:2 * n]
        f = tire_force(x, u)
        qdd = qdd_of(x, f)
        tail = [fric_rate(x)] if has_fric else []
        if not has_soil:
            return np.concatenate([qd, qdd] + tail)
        ss = x[2 * n:2 * n + nsoil].reshape(nt, 3)
        s, v, m = ss[:, 0], ss[:, 1], ss[:, 2]
        old = np.zeros(nt)
        oldd = np.zeros(nt)
        if nr:
            old[rear] = u[2 * nt:2 * nt + nr]
            oldd[rear] = u[2 * nt + nr:2 * nt + 2 * nr]
        d = s - m
        fsoil = P * m + R * np.minimum(d, 0.0) + P * np.maximum(d, 0.0)
        vdot = (f - cs * v - fsoil) / me
        decay = -lam * (m - old) + oldd
        mdot = decay + np.maximum(v - decay, 0.0) * np.clip(1.0 + d / eps_in, 0.0, 1.0)
        return np.concatenate([qd, qdd, np.column_stack([v, vdot, mdot]).ravel()] + tail)

    def outfcn(t, x, u, params=None):
        f = tire_force(x, u)
        return np.concatenate([rows @ qdd_of(x, f), f])

    return control.nlsys(updfcn, outfcn, states=states, inputs=inputs, outputs=outputs,
                         name=f"{struct.vehicle}_nl")
