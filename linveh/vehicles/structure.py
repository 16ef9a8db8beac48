"""The shared contract of a linear vehicle: :class:`VehicleStructure` (ARCHITECTURE.md).

A frozen dataclass of force elements (mass matrix, suspension and tire elements, output rows) and
:func:`structure_from_matrices`, which builds one from a generated matrix dict (``linveh._generated``
or a run-time derivation). Below the registry (:mod:`linveh.vehicles.registry`, whose
``Vehicle.structure`` builds it) and :mod:`linveh.models` (which re-exports both names).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import ArgumentError
from ..params import ParameterSet

__all__ = ["VehicleStructure", "structure_from_matrices"]


@dataclass(frozen=True, eq=False)
class VehicleStructure:
    """A linear vehicle as force elements (ARCHITECTURE.md contract).

    Attributes
    ----------
    vehicle : str
    dofs, dof_units : tuple of str
        Coordinates (displacements from static equilibrium; "in" or "rad").
    M : ndarray (n, n)
        Mass matrix (lb*s^2/in, lb*s^2*in for rotations).
    susp : tuple of str
    S : ndarray (ns, n)
        Suspension compression = S @ q (wheel side minus body side, in).
    k_susp, c_susp : ndarray (ns,)
        lb/in, lb*s/in.
    tires : tuple of str
    T : ndarray (nt, n)
        Vertical displacement of each tire's wheel centre = T @ q (in).
    k_tire, c_tire : ndarray (nt,)
        lb/in, lb*s/in.
    tire_x_in, tire_y_in : ndarray (nt,)
        Distance behind the front axle (in) and lateral position (in, + left).
    static_tire_load_lb, static_susp_load_lb : ndarray
        Static element forces (compression positive, lb) from gravity.
    outputs : dict
        ``name -> (row (n,), unit, scale)``: output = scale * row @ q''.
    params : ParameterSet
    Fg : ndarray (n,)
        Generalized gravity force (lb, lb*in), an addition to the contract.
    static_q : ndarray (n,)
        Static deflection under gravity from the unloaded springs (in, rad),
        ``K^-1 Fg``; an addition.
    """

    vehicle: str
    dofs: tuple
    dof_units: tuple
    M: np.ndarray
    susp: tuple
    S: np.ndarray
    k_susp: np.ndarray
    c_susp: np.ndarray
    tires: tuple
    T: np.ndarray
    k_tire: np.ndarray
    c_tire: np.ndarray
    tire_x_in: np.ndarray
    tire_y_in: np.ndarray
    static_tire_load_lb: np.ndarray
    static_susp_load_lb: np.ndarray
    outputs: dict
    params: ParameterSet
    Fg: np.ndarray = None
    static_q: np.ndarray = None

    @property
    def n(self) -> int:
        """Number of degrees of freedom."""
        return len(self.dofs)

    @property
    def K(self) -> np.ndarray:
        """Stiffness matrix S^T K_s S + T^T K_t T."""
        return self.S.T @ (self.k_susp[:, None] * self.S) + self.T.T @ (self.k_tire[:, None] * self.T)

    @property
    def C(self) -> np.ndarray:
        """Damping matrix S^T C_s S + T^T C_t T."""
        return self.S.T @ (self.c_susp[:, None] * self.S) + self.T.T @ (self.c_tire[:, None] * self.T)

    @property
    def Bk(self) -> np.ndarray:
        """Road elevation input matrix T^T K_t (n, nt)."""
        return self.T.T * self.k_tire[None, :]

    @property
    def Bc(self) -> np.ndarray:
        """Road rate input matrix T^T C_t (n, nt)."""
        return self.T.T * self.c_tire[None, :]

    def __repr__(self):
        return (f"VehicleStructure({self.vehicle!r}, dofs={self.dofs}, susp={self.susp}, "
                f"tires={self.tires}, outputs={tuple(self.outputs)})")


def _ro(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def structure_from_matrices(vehicle, mats, params) -> VehicleStructure:
    """Build a :class:`VehicleStructure` from a generated matrix dict.

    Parameters
    ----------
    vehicle : str
        Name given to the structure.
    mats : dict
        What a generated function returns (``linveh._generated.truck(p)`` or
        ``symbolic.generate.compile_function(derived)(p)``).
    params : ParameterSet
        The parameters used (kept in the structure).
    """
    M = np.asarray(mats["M"], float)
    S = np.asarray(mats["S"], float)
    T = np.asarray(mats["T"], float)
    k_s, c_s = np.asarray(mats["k_susp"], float), np.asarray(mats["c_susp"], float)
    k_t, c_t = np.asarray(mats["k_tire"], float), np.asarray(mats["c_tire"], float)
    K = S.T @ (k_s[:, None] * S) + T.T @ (k_t[:, None] * T)
    for key, ref in (("K", K), ("C", S.T @ (c_s[:, None] * S) + T.T @ (c_t[:, None] * T))):
        if key in mats and not np.allclose(mats[key], ref, rtol=1e-12, atol=1e-9 * np.abs(ref).max()):
            raise ArgumentError(f"structure_from_matrices(): derived {key} differs from its element assembly")
    Fg = np.asarray(mats["Fg"], float)
    for key, X in (("mass", M), ("stiffness", K)):
        if not np.all(np.isfinite(X)) or not np.all(np.isfinite(Fg)):
            raise ArgumentError(f"params: the {key} matrix of {vehicle!r} is not finite (parameter values "
                                f"too large?)")
        ev = np.linalg.eigvalsh(X)                  # M and K are symmetric: positive definite and conditioned
        if not ev[0] > 1e-14 * ev[-1]:
            raise ArgumentError(f"params: the {key} matrix of {vehicle!r} is singular or ill-conditioned "
                                f"(eigenvalues {ev[0]:.3g} to {ev[-1]:.3g}; a dof without mass or spring, or "
                                f"parameter values many orders of magnitude apart)")
    q_st = np.linalg.solve(K, Fg)
    outputs = {name: (_ro(row), unit, float(scale)) for name, (row, unit, scale) in mats["outputs"].items()}
    return VehicleStructure(
        vehicle=vehicle, dofs=tuple(mats["dofs"]), dof_units=tuple(mats["dof_units"]), M=_ro(M),
        susp=tuple(mats["susp"]), S=_ro(S), k_susp=_ro(k_s), c_susp=_ro(c_s),
        tires=tuple(mats["tires"]), T=_ro(T), k_tire=_ro(k_t), c_tire=_ro(c_t),
        tire_x_in=_ro(mats["tire_x_in"]), tire_y_in=_ro(mats["tire_y_in"]),
        static_tire_load_lb=_ro(k_t * (-(T @ q_st))), static_susp_load_lb=_ro(k_s * (S @ q_st)),
        outputs=outputs, params=params, Fg=_ro(Fg), static_q=_ro(q_st))
