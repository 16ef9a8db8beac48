"""Linear vehicle models of NASA CR-1399 Appendix D as named python-control systems.

The matrices come from the sympy derivations in ``symbolic/`` through the
generated numpy module :mod:`linveh._generated` (no sympy at import). This
module turns them, with a :class:`~linveh.params.ParameterSet`, into a
:class:`VehicleStructure` (the shared contract of ARCHITECTURE.md) and a named
:class:`control.StateSpace`.

Vehicles
--------
``"truck"``
    M37, 7 dof (body bounce/pitch/roll, front and rear axle bounce/roll),
    Table D-1, four tires ``fl, fr, rl, rr``.
``"trailer"``
    single-wheel trailer, 2 dof (body c.g. ``z_b``, wheel ``z_w``), Table D-3,
    hitch fixed 180 in ahead of the c.g.; one tire ``tire``.
``"truck_trailer"``
    the two tied by a rigid tow arm pinned at the truck's pintle (Appendix D
    coupling check); 9 dof, five tires ``fl, fr, rl, rr, trailer``.

Choices not fixed by the seed (each is a parameter with ``source="choice: ..."``)
-------------------------------------------------------------------------------
* ``tire_half_track`` = 31 in. Table D-1 gives the suspension attachments
  (23.1 / 27.4 in from the centre line) but not the tires. The M37's published
  tread is about 62 in, and REFERENCE.md notes that a 31 in half-track
  reproduces the roll column of Table D-5.
* Table D-1's suspension springs (370 / 330 lb/in) and shocks (7 lb*s/in) are
  taken *per corner* (each of the two springs of an axle), the tire rate
  (1700 lb/in) and damping (0.35 lb*s/in) *per tire*.
* Trailer ``I_body`` = 0: Table D-3 gives one sprung mass and no pitch inertia;
  the MIMIC listing (Table E-2) uses the effective mass 1/(MB + IB/180^2) at the
  c.g. linveh reads Table D-3's 1.63 lb*s^2/in as that effective mass.
* ``hitch_behind_rear_axle`` = 40 in (coupled model only; not in the seed).

Static loads come from gravity on the model's own masses and geometry
(``K q_static = F_g``), not from the measured wheel weights of Table 3. They
differ: the model weighs g*(13.30 + 1.825 + 1.56) = 6442 lb with 2937 lb (45.6 %)
on the front tires (c.g. 63.3 in behind the front axle, 48.7 in ahead of the
rear, Table D-1), while Table 3 gives 5970 lb with 3340 lb (55.9 %) on the
front wheels. Swapping a and b would reproduce Table 3's split (56.0 % front),
so Table D-1's a/b labels may be interchanged; linveh keeps Table D-1 as
printed (with it the body modes land closer to Table D-2). Trailer: tire load
= (m_body + m_wheel)*g = 769 lb (the hitch takes none; Table D-3's masses
weigh 769 lb against the 800 lb G.V.W. of Appendix C).

Equations of motion (ARCHITECTURE.md): ``M q'' + C q' + K q = T^T (K_t z_r + C_t v_r)``,
``K = S^T K_s S + T^T K_t T``, ``C = S^T C_s S + T^T C_t T``.

Examples
--------
>>> import linveh.models as lm
>>> sys = lm.model("trailer")
>>> sys.ninputs, sys.noutputs
(2, 7)
>>> round(lm.modal_table("trailer").row("sprung").undamped_hz, 3)
1.905
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _generated
from ._validate import ArgumentError
from .params import ParameterSet
from .vehicles.registry import get_vehicle, shipped_vehicles
from .vehicles.structure import VehicleStructure, structure_from_matrices
from ._frame import to_frame

__all__ = ["VehicleStructure", "VEHICLES", "default_params", "check_params", "resolve_params", "structure",
           "structure_from_matrices",
           "state_space", "model", "velocity_input_model", "modal_table", "ModalTable", "ModalRow",
           "check_model", "output_units", "acceleration_outputs"]

#: Vehicles with generated models.
VEHICLES = tuple(_generated.VEHICLES)

def default_params(vehicle) -> ParameterSet:
    """Default parameter set of a vehicle (Table D-1 / D-3 values and documented choices).

    Parameters
    ----------
    vehicle : str, path, VehicleDescription or Vehicle
        A shipped name (``"truck"``, ``"trailer"``, ``"truck_trailer"``, ...) or a vehicle
        description (:func:`linveh.vehicles.get_vehicle`).

    Returns
    -------
    ParameterSet
        Values in in, lb, s, rad; each with its unit and source (from the vehicle's
        description, ``linveh/vehicles/data/<name>.toml`` for the shipped ones). Copy with
        changes by ``ps.replace(name=value)``; save/load with ``to_json`` /
        ``ParameterSet.from_json``.
    """
    return get_vehicle(vehicle).default_params()


def check_params(vehicle, ps) -> ParameterSet:
    """Check a vehicle's parameter set before any matrix is built.

    The parameters the description marks ``positive`` (masses, inertias, spring rates, the
    geometry lengths, and g) must be > 0 (zero makes the mass or stiffness matrix singular);
    every parameter must be >= its description's ``min`` (the seed's: 0; dampings, the
    trailer's ``I_body`` and ``hitch_behind_rear_axle`` may be 0); the bodies' masses and the
    tires' rates must evaluate > 0, inertias and suspension rates >= 0. Each value must also
    lie within its own bounds (checked when the :class:`~linveh.params.Parameter` is made).

    Raises
    ------
    ArgumentError
        Naming ``params``, the parameter, its unit and what was expected.
    """
    return get_vehicle(vehicle).check_params(ps)


def resolve_params(vehicle, params) -> ParameterSet:
    """The checked :class:`ParameterSet` of a vehicle from a ``params`` argument.

    Parameters
    ----------
    vehicle : str, path, VehicleDescription or Vehicle
    params : None, ParameterSet, dict of overrides or JSON path
        As in :func:`structure`.

    Raises
    ------
    ArgumentError
        Unknown parameter names (the known ones listed), non-finite, bool or string
        values, values outside their bounds or not positive (:func:`check_params`).
    """
    return get_vehicle(vehicle).resolve_params(params)


def structure(vehicle, params=None) -> VehicleStructure:
    """The :class:`VehicleStructure` of a vehicle.

    Parameters
    ----------
    vehicle : str, path, VehicleDescription, Vehicle or VehicleStructure
        A shipped name (``"truck"``, ``"trailer"``, ``"truck_trailer"``, ...), a ``.toml`` /
        ``.json`` vehicle description path, a description or a
        :class:`~linveh.vehicles.Vehicle` (:func:`linveh.vehicles.get_vehicle`). A structure
        is returned unchanged (``params`` must then be None).
    params : None, ParameterSet, dict or path, optional
        None: :func:`default_params`; a dict: overrides of the defaults
        (``{"k_tire": 1800.0}``); a str/Path: a ParameterSet JSON file.

    Raises
    ------
    ValueError
        Unknown vehicle, missing parameter, or a singular model.
    """
    if isinstance(vehicle, VehicleStructure):
        if params is not None:
            raise ArgumentError("params: must be None when vehicle is a VehicleStructure (structure())")
        return vehicle
    return get_vehicle(vehicle).structure(params)


def output_units(struct) -> dict:
    """Units of every output of :func:`state_space`, ``{name: unit}``."""
    s = structure(struct)
    u = {name: unit for name, (_, unit, _) in s.outputs.items()}
    u.update({f"x_{d}": un for d, un in zip(s.dofs, s.dof_units)})
    u.update({f"susp_{n}": "in" for n in s.susp})
    u.update({f"tire_{n}": "in" for n in s.tires})
    return u


def acceleration_outputs(struct) -> tuple:
    """Names of the acceleration (seed-channel) outputs, in order."""
    return tuple(structure(struct).outputs)


def _first_order(s):
    n = s.n
    Minv = np.linalg.inv(s.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ s.K, -Minv @ s.C]])
    return Minv, A


def state_space(struct):
    """Named :class:`control.StateSpace` of a :class:`VehicleStructure`.

    States ``<dof>`` then ``<dof>_dot``; inputs ``zr_<tire>`` (in) then
    ``vr_<tire>`` (in/s); outputs the acceleration channels (``scale * row @ q''``,
    e.g. bounce in g, pitch/roll in rad/s^2), then ``x_<dof>`` (in, rad),
    ``susp_<name>`` (compression, in) and ``tire_<name>`` (deflection
    ``z_r - T q``, compression positive, in).

    Acceleration outputs have a feedthrough ``scale * row @ M^-1 T^T [K_t, C_t]``
    (nonzero for the trailer ``wheel``: a point-contact tire acts directly on it).
    """
    import control
    s = structure(struct)
    n, nt = s.n, len(s.tires)
    Minv, A = _first_order(s)
    B = np.vstack([np.zeros((n, 2 * nt)), Minv @ np.hstack([s.Bk, s.Bc])])
    rows_c, rows_d, names = [], [], []
    acc_state = np.hstack([-Minv @ s.K, -Minv @ s.C])
    acc_in = Minv @ np.hstack([s.Bk, s.Bc])
    for name, (row, unit, scale) in s.outputs.items():
        rows_c.append(scale * row @ acc_state)
        rows_d.append(scale * row @ acc_in)
        names.append(name)
    Z = np.zeros((1, 2 * nt))
    for i, d in enumerate(s.dofs):
        c = np.zeros(2 * n)
        c[i] = 1.0
        rows_c.append(c)
        rows_d.append(Z[0])
        names.append(f"x_{d}")
    for i, e in enumerate(s.susp):
        rows_c.append(np.concatenate([s.S[i], np.zeros(n)]))
        rows_d.append(Z[0])
        names.append(f"susp_{e}")
    for i, t in enumerate(s.tires):
        rows_c.append(np.concatenate([-s.T[i], np.zeros(n)]))
        d = np.zeros(2 * nt)
        d[i] = 1.0
        rows_d.append(d)
        names.append(f"tire_{t}")
    states = list(s.dofs) + [f"{d}_dot" for d in s.dofs]
    inputs = [f"zr_{t}" for t in s.tires] + [f"vr_{t}" for t in s.tires]
    return control.ss(A, B, np.array(rows_c), np.array(rows_d), states=states, inputs=inputs,
                      outputs=names, name=s.vehicle)


def model(vehicle, params=None):
    """Named linear model of a vehicle: ``state_space(structure(vehicle, params))``.

    Parameters
    ----------
    vehicle : {"truck", "trailer", "truck_trailer"} or VehicleStructure
    params : None, ParameterSet, dict of overrides or JSON path

    Returns
    -------
    control.StateSpace
        See :func:`state_space` for the names and units.
    """
    return state_space(structure(vehicle, params))


def velocity_input_model(struct):
    """Realization driven by the road rates only (for Lyapunov / Parseval checks).

    States ``q~ = q - G z_r`` (``<dof>_qs``, in/rad) and ``q'`` (``<dof>_dot``),
    with ``G = K^-1 T^T K_t`` the quasi-static response to the road elevation; the
    A matrix is that of :func:`state_space` (stable). Inputs ``vr_<tire>`` (in/s);
    outputs the acceleration channels only. Body accelerations have no
    feedthrough; an output whose row meets a tire directly (trailer ``wheel``)
    has the feedthrough ``scale * row @ M^-1 T^T C_t``. With white road rates
    (one-sided level 4 pi^2 C V), the output variance is finite: it is the
    Lyapunov-equation counterpart of integrating |H|^2 G(f).
    """
    import control
    s = structure(struct)
    Minv, A = _first_order(s)
    G = np.linalg.solve(s.K, s.Bk)
    B = np.vstack([-G, Minv @ s.Bc])
    acc_state = np.hstack([-Minv @ s.K, -Minv @ s.C])
    Cm = np.array([scale * row @ acc_state for row, _, scale in s.outputs.values()])
    Dm = np.array([scale * row @ (Minv @ s.Bc) for row, _, scale in s.outputs.values()])
    return control.ss(A, B, Cm, Dm, states=[f"{d}_qs" for d in s.dofs] + [f"{d}_dot" for d in s.dofs],
                      inputs=[f"vr_{t}" for t in s.tires], outputs=list(s.outputs),
                      name=f"{s.vehicle}_velocity_input")


# --------------------------------------------------------------------------- modal table
def _mode_names(vehicle_or_struct, s):
    """(dof -> mode name, mode name -> seed Hz) of a vehicle (its description's ``mode`` and ``seed_hz``)."""
    v = get_vehicle(vehicle_or_struct if not isinstance(vehicle_or_struct, VehicleStructure) else s)
    if v.mode_names:
        return v.mode_names, v.seed_modes
    # a user variant built from a structure (e.g. truck + seat): name the dofs it shares with a shipped model
    for name in shipped_vehicles():
        nm = get_vehicle(name).mode_names
        if nm and set(nm) <= set(s.dofs):
            return nm, {}
    return {}, {}


@dataclass
class ModalRow:
    """One mode. Frequencies in Hz; ``shape`` over the dofs (largest entry +1)."""

    mode: str
    dof: str
    undamped_hz: float
    damped_hz: float
    damping_ratio: float
    shape: np.ndarray
    uncoupled_hz: float
    uncoupled_clamped_hz: float
    seed_hz: float | None


@dataclass
class ModalTable:
    """Coupled and uncoupled modes of a vehicle, beside the seed (Tables D-2, D-4).

    Definitions
    -----------
    undamped_hz
        Coupled undamped: eigenvalues of M^-1 K.
    damped_hz, damping_ratio
        Coupled damped: the eigenvalue lambda of the state matrix matched to the
        undamped mode by mode-shape correlation; ``Im(lambda)/2pi`` and
        ``-Re(lambda)/|lambda|``.
    uncoupled_hz
        Undamped uncoupled, the classical definition: a sprung-mass dof (one
        without a tire, T column zero) on its ride rate, i.e. the unsprung dofs
        statically condensed (suspension in series with the tires); an
        unsprung dof (axle, wheel) with every other dof clamped (suspension
        and tire in parallel).
    uncoupled_clamped_hz
        sqrt(K_ii / M_ii) / 2pi with every other dof clamped.
    """

    vehicle: str
    dofs: tuple
    rows: list = field(default_factory=list)

    def row(self, mode) -> ModalRow:
        for r in self.rows:
            if r.mode == mode:
                return r
        raise KeyError(f"no mode {mode!r}; modes: {[r.mode for r in self.rows]}")

    def to_frame(self):
        """One row per mode (frequencies in Hz; no shapes): a pandas DataFrame when pandas is
        installed, else a numpy structured array (:func:`linveh._frame.to_frame`)."""
        return to_frame([dict(mode=r.mode, dof=r.dof, undamped_hz=r.undamped_hz, damped_hz=r.damped_hz,
                              damping_ratio=r.damping_ratio, uncoupled_hz=r.uncoupled_hz,
                              uncoupled_clamped_hz=r.uncoupled_clamped_hz, seed_hz=r.seed_hz)
                         for r in self.rows])

    def table(self) -> str:
        """Plain-text table."""
        head = (f"{'mode':<20} {'undamped_Hz':>11} {'damped_Hz':>9} {'zeta':>6} {'uncoupled_Hz':>12} "
                f"{'clamped_Hz':>10} {'seed_Hz':>7}  shape ({', '.join(self.dofs)})")
        lines = [head]
        for r in self.rows:
            seed = f"{r.seed_hz:7.2f}" if r.seed_hz is not None else "      -"
            shape = " ".join(f"{v:+.3f}" for v in r.shape)
            lines.append(f"{r.mode:<20} {r.undamped_hz:11.3f} {r.damped_hz:9.3f} {r.damping_ratio:6.3f} "
                         f"{r.uncoupled_hz:12.3f} {r.uncoupled_clamped_hz:10.3f} {seed}  {shape}")
        return "\n".join(lines)


def _norm_shape(v):
    v = np.real_if_close(v)
    i = np.argmax(np.abs(v))
    return np.real(v / v[i])


def modal_table(vehicle_or_struct, params=None) -> ModalTable:
    """Modes of a vehicle; see :class:`ModalTable` for the definitions.

    Parameters
    ----------
    vehicle_or_struct : str or VehicleStructure
    params : optional, as in :func:`structure`

    Notes
    -----
    Each mode is named by its dominant dof (largest share of modal kinetic
    energy ``M_ii phi_i^2``).
    """
    import scipy.linalg
    s = structure(vehicle_or_struct, params)
    n = s.n
    M, K = s.M, s.K
    w2, Phi = scipy.linalg.eigh(K, M)
    Minv, A = _first_order(s)
    lam, V = np.linalg.eig(A)
    osc = np.where(lam.imag > 1e-9)[0]
    Vq = V[:n, osc]
    names, seeds = _mode_names(vehicle_or_struct, s)
    # uncoupled
    sprung = np.all(s.T == 0, axis=0)
    Ksp = K[np.ix_(sprung, sprung)] - K[np.ix_(sprung, ~sprung)] @ np.linalg.solve(
        K[np.ix_(~sprung, ~sprung)], K[np.ix_(~sprung, sprung)]) if (~sprung).any() else K[np.ix_(sprung, sprung)]
    k_unc = np.diag(K).copy()
    k_unc[sprung] = np.diag(Ksp)
    f_unc = np.sqrt(k_unc / np.diag(M)) / (2 * np.pi)
    f_clamp = np.sqrt(np.diag(K) / np.diag(M)) / (2 * np.pi)
    used = set()
    rows = []
    for j in range(n):
        phi = Phi[:, j]
        energy = np.diag(M) * phi ** 2
        i = int(np.argmax(energy))
        # match a damped eigenvalue by MAC
        best, best_mac = None, -1.0
        for kk in range(len(osc)):
            if kk in used:
                continue
            v = Vq[:, kk]
            mac = abs(np.vdot(phi, M @ v)) ** 2 / (np.vdot(phi, M @ phi).real * np.vdot(v, M @ v).real)
            if mac > best_mac:
                best, best_mac = kk, mac
        if best is not None and best_mac > 0.5:
            used.add(best)
            l = lam[osc[best]]
            fd, zeta = l.imag / (2 * np.pi), -l.real / abs(l)
        else:
            fd, zeta = float("nan"), float("nan")
        mode = names.get(s.dofs[i], s.dofs[i])
        rows.append(ModalRow(mode=mode, dof=s.dofs[i], undamped_hz=float(np.sqrt(w2[j]) / (2 * np.pi)),
                             damped_hz=float(fd), damping_ratio=float(zeta), shape=_norm_shape(phi),
                             uncoupled_hz=float(f_unc[i]), uncoupled_clamped_hz=float(f_clamp[i]),
                             seed_hz=seeds.get(mode)))
    return ModalTable(vehicle=s.vehicle, dofs=s.dofs, rows=rows)


# --------------------------------------------------------------------------- conformance
_ACC_UNITS = {"g", "rad/s^2", "in/s^2"}


def _fail(msg):
    raise AssertionError(f"check_model: {msg}")


def _check_struct(s: VehicleStructure):
    n = s.n
    if len(s.dof_units) != n:
        _fail(f"{s.vehicle}: {n} dofs but {len(s.dof_units)} dof_units")
    for d, u in zip(s.dofs, s.dof_units):
        if u not in ("in", "rad"):
            _fail(f"{s.vehicle}: dof {d!r} unit {u!r} is not 'in' or 'rad'")
    for name, arr, shape in (("M", s.M, (n, n)), ("S", s.S, (len(s.susp), n)), ("T", s.T, (len(s.tires), n)),
                             ("k_susp", s.k_susp, (len(s.susp),)), ("c_susp", s.c_susp, (len(s.susp),)),
                             ("k_tire", s.k_tire, (len(s.tires),)), ("c_tire", s.c_tire, (len(s.tires),)),
                             ("tire_x_in", s.tire_x_in, (len(s.tires),)),
                             ("tire_y_in", s.tire_y_in, (len(s.tires),)),
                             ("static_tire_load_lb", s.static_tire_load_lb, (len(s.tires),)),
                             ("static_susp_load_lb", s.static_susp_load_lb, (len(s.susp),))):
        if np.shape(arr) != shape:
            _fail(f"{s.vehicle}: {name} has shape {np.shape(arr)}, expected {shape}")
        if not np.all(np.isfinite(arr)):
            _fail(f"{s.vehicle}: {name} has non-finite entries")
    for name, Mx in (("M", s.M), ("K", s.K)):
        if not np.allclose(Mx, Mx.T, rtol=0, atol=1e-12 * np.abs(Mx).max()):
            _fail(f"{s.vehicle}: {name} is not symmetric")
        ev = np.linalg.eigvalsh(Mx)
        if ev.min() <= 1e-12 * ev.max():
            _fail(f"{s.vehicle}: {name} is not positive definite (smallest eigenvalue {ev.min():.3g})")
    ev = np.linalg.eigvalsh(s.C)
    if ev.min() < -1e-9 * max(ev.max(), 1.0):
        _fail(f"{s.vehicle}: C is not positive semidefinite")
    if np.any(np.asarray(s.k_tire) < 0) or np.any(np.asarray(s.k_susp) < 0):
        _fail(f"{s.vehicle}: negative spring rate")
    for name, (row, unit, scale) in s.outputs.items():
        if np.shape(row) != (n,):
            _fail(f"{s.vehicle}: output {name!r} row has shape {np.shape(row)}, expected ({n},)")
        if unit not in _ACC_UNITS:
            _fail(f"{s.vehicle}: output {name!r} unit {unit!r} not in {sorted(_ACC_UNITS)}")
        if unit == "g" and "g" in s.params and not math.isclose(scale * s.params.value("g"), 1.0, rel_tol=1e-9):
            _fail(f"{s.vehicle}: output {name!r} in g has scale {scale}, expected 1/g")
    # static equilibrium: tire loads carry the weight
    W = -np.sum(s.Fg[[u == "in" for u in s.dof_units]]) if s.Fg is not None else None
    if W is not None and not math.isclose(np.sum(s.static_tire_load_lb), W, rel_tol=1e-9):
        _fail(f"{s.vehicle}: static tire loads sum {np.sum(s.static_tire_load_lb):.6g} lb, weight {W:.6g} lb")


def check_model(sys_or_struct, struct=None):
    """Conformance test of a linveh model (raises ``AssertionError`` with a clear message).

    Parameters
    ----------
    sys_or_struct : control.StateSpace, VehicleStructure or vehicle name
        A structure (or name) is checked, then its :func:`state_space`.
    struct : VehicleStructure, optional
        For a StateSpace: the structure it came from; then the system must equal
        ``state_space(struct)`` on the dof states.

    Checks
    ------
    Structure: shapes, dof units, M and K symmetric positive definite, C
    semidefinite, output units and the 1/g scale of g outputs, static tire
    loads equal to the weight. System: state names ``<dof>`` and ``<dof>_dot``
    for every ``x_<dof>`` output, inputs ``zr_<tire>`` and ``vr_<tire>`` in pairs,
    outputs ``x_<dof>``, ``susp_<e>``, ``tire_<t>`` and at least one acceleration
    channel, all poles strictly stable, and the units/sign test: raising the
    whole road by 1 in raises every vertical dof by 1 in (``z...`` dofs) and
    leaves angles, suspension travels, tire deflections and accelerations at 0
    (steady state).

    Returns
    -------
    True
    """
    import control
    if isinstance(sys_or_struct, (str, VehicleStructure)):
        s = structure(sys_or_struct)
        _check_struct(s)
        return check_model(state_space(s), struct=s)
    sys = sys_or_struct
    if not isinstance(sys, control.StateSpace):
        raise ArgumentError(f"check_model(): expected a control.StateSpace, VehicleStructure or vehicle name, "
                            f"got {type(sys).__name__}")
    A, B, C, D = (np.asarray(x) for x in (sys.A, sys.B, sys.C, sys.D))
    nx, nu, ny = A.shape[0], B.shape[1], C.shape[0]
    if A.shape != (nx, nx) or B.shape[0] != nx or C.shape[1] != nx or D.shape != (ny, nu):
        _fail(f"inconsistent shapes A{A.shape} B{B.shape} C{C.shape} D{D.shape}")
    states, inputs, outputs = list(sys.state_labels), list(sys.input_labels), list(sys.output_labels)
    dofs = [o[2:] for o in outputs if o.startswith("x_")]
    if not dofs:
        _fail("no x_<dof> outputs")
    for d in dofs:
        for st in (d, f"{d}_dot"):
            if st not in states:
                _fail(f"state {st!r} missing (states: {states})")
    zr = [u[3:] for u in inputs if u.startswith("zr_")]
    vr = [u[3:] for u in inputs if u.startswith("vr_")]
    if not zr or zr != vr:
        _fail(f"inputs must be zr_<tire> and vr_<tire> for the same tires; got {inputs}")
    for t in zr:
        if f"tire_{t}" not in outputs:
            _fail(f"output tire_{t} missing")
    if not any(o.startswith("susp_") for o in outputs):
        _fail("no susp_<name> outputs")
    acc = [o for o in outputs if not o.startswith(("x_", "susp_", "tire_"))]
    if not acc:
        _fail("no acceleration outputs")
    if not np.all(np.isfinite(A)) or not np.all(np.isfinite(B)) or not np.all(np.isfinite(C)) \
            or not np.all(np.isfinite(D)):
        _fail("non-finite matrix entries")
    poles = np.linalg.eigvals(A)
    if poles.real.max() >= -1e-9:
        _fail(f"unstable or marginal pole {poles[np.argmax(poles.real)]:.4g}")
    # heave test: all zr = 1 in, vr = 0 -> steady state
    u = np.array([1.0 if lab.startswith("zr_") else 0.0 for lab in inputs])
    y = -C @ np.linalg.solve(A, B @ u) + D @ u
    for o, val in zip(outputs, y):
        if o.startswith("x_"):
            want = 1.0 if o[2:].startswith("z") else 0.0
        else:
            want = 0.0
        if abs(val - want) > 1e-8:
            _fail(f"1 in road heave: steady output {o} = {val:.6g}, expected {want} "
                  f"(sign or unit error)")
    if struct is not None:
        ref = state_space(struct)
        if list(ref.state_labels) != states[:len(ref.state_labels)] and set(ref.state_labels) - set(states):
            _fail("states do not match the structure's dofs")
        if sorted(ref.output_labels) != sorted(o for o in outputs if o in ref.output_labels):
            _fail("outputs do not match the structure")
        if list(ref.state_labels) == states and list(ref.input_labels) == inputs \
                and list(ref.output_labels) == outputs:
            for name, X, Y in (("A", ref.A, A), ("B", ref.B, B), ("C", ref.C, C), ("D", ref.D, D)):
                if not np.allclose(X, Y, rtol=1e-10, atol=1e-12):
                    _fail(f"matrix {name} differs from state_space(struct)")
    return True
