"""Building blocks for deriving linear vehicle models with sympy.

A :class:`System` collects generalized coordinates, rigid bodies, spring-damper
elements between two points, tires (spring-damper between a wheel point and the
road) and acceleration outputs. :meth:`System.derive` applies Lagrange's
equations to the energies:

* kinetic energy  ``T = 1/2 sum(m v_cg^2 + I_pitch dtheta^2 + I_roll dphi^2)``,
  velocities from the (exact, then linearized) kinematics of each body;
* potential energy ``V = 1/2 sum k_s d_s^2 + 1/2 sum k_t (z_r - w_t)^2 + g sum m z_cg``;
* Rayleigh dissipation ``D = 1/2 sum c_s dd_s^2 + 1/2 sum c_t (dz_r - dw_t)^2``;

and returns, all as sympy matrices in the parameter symbols:

``M = d2T/dqd2``, ``K = d2V/dq2``, ``C = d2D/dqd2``, ``S = d(d_s)/dq``,
``T = d(w_t)/dq``, ``Bk = -d2V/dq dz_r`` (= T^T K_t), ``Bc = -d2D/dqd dvr``
(= T^T C_t), and the gravity force ``Fg = -dV_g/dq``.

Conventions (linveh ARCHITECTURE.md): x forward, y left, z up (inches);
pitch positive nose up, roll positive left side up; a suspension element's
deflection is ``wheel side minus body side`` (compression positive).

Kinematics: the height of a body point at body coordinates (x, y) is the z
component of ``r_cg + R_roll(phi) R_pitch(theta) (x, y, 0)``, with the nose-up
pitch a rotation by ``-theta`` about +y and the left-up roll a rotation by
``+phi`` about +x. Everything is linearized at q = 0 (small motions about the
static equilibrium), so the model is exact to first order.

Example
-------
>>> import sympy as sp
>>> from symbolic.elements import System
>>> s = System("quarter")
>>> z_b, z_w = s.coord("z_b", "in"), s.coord("z_w", "in")
>>> mb, mw, ks, cs, kt, ct = sp.symbols("m_b m_w k_s c_s k_t c_t", positive=True)
>>> body = s.body("body", mb, z=z_b)
>>> wheel = s.body("wheel", mw, z=z_w)
>>> s.spring_damper("susp", ks, cs, wheel.point(), body.point())
>>> s.tire("tire", kt, ct, wheel.point(), x=0, y=0)
>>> d = s.derive()
>>> d.K
Matrix([
[ k_s,      -k_s],
[-k_s, k_s + k_t]])
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

__all__ = ["System", "Body", "Derived", "G_SYMBOL"]

#: Gravity symbol used in the potential energy (in/s^2).
G_SYMBOL = sp.Symbol("g", positive=True)


def _rot_x(a):
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), -sp.sin(a)], [0, sp.sin(a), sp.cos(a)]])


def _rot_y(a):
    return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])


@dataclass
class Body:
    """A rigid body moving vertically, in pitch and in roll.

    ``z``, ``pitch`` and ``roll`` are sympy expressions of the system's
    coordinates (a coordinate itself, a constraint such as a hinge, or 0).
    """

    system: "System"
    name: str
    mass: sp.Expr
    z: sp.Expr = 0
    pitch: sp.Expr = 0
    roll: sp.Expr = 0
    I_pitch: sp.Expr = 0
    I_roll: sp.Expr = 0

    def point(self, x=0, y=0):
        """Exact height (in) of the body point at body coordinates ``x`` (forward), ``y`` (left).

        The system linearizes it at q = 0 when it is used.
        """
        r = _rot_x(self.roll) * _rot_y(-self.pitch) * sp.Matrix([x, y, 0])
        return sp.sympify(self.z) + r[2]


@dataclass
class Element:
    name: str
    k: sp.Expr
    c: sp.Expr
    wheel_side: sp.Expr
    body_side: sp.Expr


@dataclass
class Tire:
    name: str
    k: sp.Expr
    c: sp.Expr
    wheel: sp.Expr
    x: sp.Expr
    y: sp.Expr


@dataclass
class Derived:
    """Result of :meth:`System.derive`: sympy matrices and the element bookkeeping."""

    name: str
    dofs: tuple
    dof_units: tuple
    M: sp.Matrix
    K: sp.Matrix
    C: sp.Matrix
    S: sp.Matrix
    T: sp.Matrix
    Bk: sp.Matrix
    Bc: sp.Matrix
    Fg: sp.Matrix
    susp: tuple
    k_susp: tuple
    c_susp: tuple
    tires: tuple
    k_tire: tuple
    c_tire: tuple
    tire_x: tuple
    tire_y: tuple
    outputs: dict
    symbols: tuple

    def parameter_symbols(self):
        """Sorted names of every free symbol in the matrices (the model's parameters)."""
        syms = set()
        for m in (self.M, self.K, self.C, self.S, self.T, self.Fg):
            syms |= m.free_symbols
        for e in (*self.k_susp, *self.c_susp, *self.k_tire, *self.c_tire, *self.tire_x, *self.tire_y):
            syms |= sp.sympify(e).free_symbols
        for row, unit, scale in self.outputs.values():
            syms |= row.free_symbols | sp.sympify(scale).free_symbols
        return tuple(sorted(s.name for s in syms))


@dataclass
class System:
    """A multibody vehicle model assembled from bodies and force elements."""

    name: str
    coords: list = field(default_factory=list)
    units: list = field(default_factory=list)
    bodies: list = field(default_factory=list)
    elements: list = field(default_factory=list)
    tires_: list = field(default_factory=list)
    outputs: dict = field(default_factory=dict)

    def coord(self, name, unit):
        """Add a generalized coordinate ``name`` (``unit`` "in" or "rad"); returns its symbol."""
        if name in [c.name for c in self.coords]:
            raise ValueError(f"coord(): duplicate coordinate name {name!r}")
        if unit not in ("in", "rad"):
            raise ValueError(f"coord(): unit must be 'in' or 'rad', got {unit!r}")
        s = sp.Symbol(name)
        self.coords.append(s)
        self.units.append(unit)
        return s

    def body(self, name, mass, z=0, pitch=0, roll=0, I_pitch=0, I_roll=0):
        """Add a rigid body; see :class:`Body`. Masses lb*s^2/in, inertias lb*s^2*in."""
        b = Body(self, name, mass, sp.sympify(z), sp.sympify(pitch), sp.sympify(roll),
                 sp.sympify(I_pitch), sp.sympify(I_roll))
        self.bodies.append(b)
        return b

    def spring_damper(self, name, k, c, wheel_side, body_side):
        """Linear spring (``k`` lb/in) and damper (``c`` lb*s/in) between two points.

        Its deflection is ``wheel_side - body_side`` (in, compression positive):
        the force pushes the body-side point up and the wheel-side point down.
        """
        self.elements.append(Element(name, sp.sympify(k), sp.sympify(c),
                                     sp.sympify(wheel_side), sp.sympify(body_side)))

    def tire(self, name, k, c, wheel, x, y):
        """Point-contact tire: spring ``k`` and damper ``c`` between ``wheel`` and the road.

        ``x`` is the tire's distance behind the front axle (in), ``y`` its lateral
        position (in, + left); the road elevation under it is the input ``zr_<name>``.
        """
        self.tires_.append(Tire(name, sp.sympify(k), sp.sympify(c), sp.sympify(wheel),
                                sp.sympify(x), sp.sympify(y)))

    def output(self, name, expr, unit, scale=1):
        """Acceleration output ``scale * d2(expr)/dt2`` in ``unit`` (expr linear in q)."""
        self.outputs[name] = (sp.sympify(expr), unit, sp.sympify(scale))

    # derivation ---------------------------------------------------------------
    def _lin(self, expr):
        """Row vector (1 x n) of the linearization of ``expr`` at q = 0."""
        q0 = {c: 0 for c in self.coords}
        return sp.Matrix([[sp.expand(sp.diff(expr, c).subs(q0)) for c in self.coords]])

    def derive(self) -> Derived:
        """Lagrange's equations for the small motions about q = 0; see the module docstring."""
        n = len(self.coords)
        if n == 0:
            raise ValueError(f"system {self.name!r}: no coordinates")
        qd = sp.Matrix(sp.symbols([f"{c.name}_dot" for c in self.coords]))
        q = sp.Matrix(self.coords)
        g = G_SYMBOL
        # kinetic energy with linearized velocities (exact to second order)
        Tk = 0
        Vg = 0
        for b in self.bodies:
            vz = (self._lin(b.z) * qd)[0]
            wth = (self._lin(b.pitch) * qd)[0]
            wph = (self._lin(b.roll) * qd)[0]
            Tk += sp.Rational(1, 2) * (b.mass * vz**2 + b.I_pitch * wth**2 + b.I_roll * wph**2)
            Vg += g * b.mass * (self._lin(b.z) * q)[0]
        zr = sp.Matrix(sp.symbols([f"zr_{t.name}" for t in self.tires_])) if self.tires_ else sp.zeros(0, 1)
        vr = sp.Matrix(sp.symbols([f"vr_{t.name}" for t in self.tires_])) if self.tires_ else sp.zeros(0, 1)
        S = sp.Matrix.vstack(*[self._lin(e.wheel_side - e.body_side) for e in self.elements]) \
            if self.elements else sp.zeros(0, n)
        T = sp.Matrix.vstack(*[self._lin(t.wheel) for t in self.tires_]) if self.tires_ else sp.zeros(0, n)
        V = 0
        D = 0
        for i, e in enumerate(self.elements):
            d = (S[i, :] * q)[0]
            dd = (S[i, :] * qd)[0]
            V += sp.Rational(1, 2) * e.k * d**2
            D += sp.Rational(1, 2) * e.c * dd**2
        for i, t in enumerate(self.tires_):
            d = zr[i] - (T[i, :] * q)[0]
            dd = vr[i] - (T[i, :] * qd)[0]
            V += sp.Rational(1, 2) * t.k * d**2
            D += sp.Rational(1, 2) * t.c * dd**2
        M = sp.hessian(Tk, list(qd))
        K = sp.hessian(V, list(q))
        C = sp.hessian(D, list(qd))
        Bk = sp.Matrix(n, len(zr), lambda i, j: -sp.diff(V, q[i], zr[j]))
        Bc = sp.Matrix(n, len(vr), lambda i, j: -sp.diff(D, qd[i], vr[j]))
        Fg = sp.Matrix([-sp.diff(Vg, c) for c in self.coords])
        outs = {}
        for name, (expr, unit, scale) in self.outputs.items():
            outs[name] = (self._lin(expr), unit, scale)
        simp = lambda m: m.applyfunc(lambda e: sp.factor_terms(sp.expand(e)))
        return Derived(
            name=self.name, dofs=tuple(c.name for c in self.coords), dof_units=tuple(self.units),
            M=simp(M), K=simp(K), C=simp(C), S=S, T=T, Bk=simp(Bk), Bc=simp(Bc), Fg=simp(Fg),
            susp=tuple(e.name for e in self.elements),
            k_susp=tuple(e.k for e in self.elements), c_susp=tuple(e.c for e in self.elements),
            tires=tuple(t.name for t in self.tires_),
            k_tire=tuple(t.k for t in self.tires_), c_tire=tuple(t.c for t in self.tires_),
            tire_x=tuple(t.x for t in self.tires_), tire_y=tuple(t.y for t in self.tires_),
            outputs=outs, symbols=tuple(self.coords))
