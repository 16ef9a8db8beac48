"""Dynamic soil parameters (Section 4.1, Appendix B, Tables 2 and B-3).

Per tire the seed's soil is a mass ``m_e`` (Equation 4 / B-4), a radiation
damper ``C_s`` (Equation 5 / B-3) and a spring that consolidates at rate ``P``
(Table B-2 sinkage tests; truck by the Appendix B scaling) and recovers
elastically at rate ``R`` (Table 2, "engineering estimates"). The running maximum
penetration decays at ``2 V / RT`` while the soil is not pushed deeper
(Table E-2: ``1DYM = NVOR*YMAX``, ``NVOR = -2.*VELC/RT``).

Decisions (documented, changeable with :func:`dataclasses.replace`):

* ``E = 0.7e6 lb/ft²``: the middle of Table B-3's range (0.4e6 .. 1.0e6); with it
  the ``(1 + nu)`` form of Equation B-3 reproduces Table 2's 29 and 37 lb·s/in
  (Table 2 prints ``2(1 - U)``, which gives 35.5 and 45.7).
* ``RT`` is read as a length, the undeflected tire radius: trailer 28.2/2 in,
  truck 35.1/2 in (tire diameters D of Appendix B). The listings do not print it.
* Truck consolidation rate from the Appendix B scaling
  ``k1 = 715 (0.90/0.66) sqrt((28.2/35.1)(10.75/8.3))`` = 995 lb/in (Table 2
  rounds to 1000).
* Recovery rates as printed in Table 2 (Equation 6's constant C is not given).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .._validate import ArgumentError, fmt
from ..data import seed_values as sv

__all__ = ["SoilParams", "table_2_check", "E_MID_LB_FT2"]

#: Young's modulus used (lb/ft²): middle of Table B-3's range.
E_MID_LB_FT2 = 0.5 * (sv.TABLE_B3["E_max_lb_ft2"] + sv.TABLE_B3["E_min_lb_ft2"])

# Appendix B tire data: diameter D (in), deflection delta (in), carcass width w (in)
_TIRE = {"trailer": dict(D_in=28.2, delta_in=0.66, w_in=8.3),
         "truck": dict(D_in=35.1, delta_in=0.90, w_in=10.75)}


@dataclass(frozen=True)
class SoilParams:
    """Soil model under one tire.

    Attributes
    ----------
    m_e : float
        Effective soil mass, lb·s²/in.
    c_s : float
        Radiation damping, lb·s/in.
    P : float
        Consolidation rate, lb/in.
    R : float
        Elastic recovery rate, lb/in.
    rt_in : float
        Length RT of the memory decay ``Y_max' = -(2V/RT) Y_max`` (in).
    source : str
        Where the values come from.
    """

    m_e: float
    c_s: float
    P: float
    R: float
    rt_in: float
    source: str = ""

    #: The numeric fields (lb·s²/in, lb·s/in, lb/in, lb/in, in).
    FIELDS = ("m_e", "c_s", "P", "R", "rt_in")

    def __post_init__(self):
        for k in self.FIELDS:
            v = getattr(self, k)
            if isinstance(v, bool) or not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ArgumentError(f"SoilParams.{k}: expected a finite number, got {fmt(v)}")
        if self.m_e <= 0 or self.P <= 0 or self.R <= 0 or self.rt_in <= 0 or self.c_s < 0:
            raise ArgumentError("SoilParams: expected m_e > 0 lb·s²/in, c_s >= 0 lb·s/in, "
                             f"P > 0 and R > 0 lb/in, rt_in > 0 in; got {self}")
        if self.R < self.P:
            raise ArgumentError(f"SoilParams: expected R >= P (recovery stiffer than consolidation), "
                             f"got R={self.R} lb/in < P={self.P} lb/in")

    @property
    def residual_ratio(self):
        """Residual rut / maximum penetration, ``1 - P/R``."""
        return 1.0 - self.P / self.R

    def replace(self, **changes):
        """Copy with changes, e.g. ``soil.replace(P=800.0)``."""
        return replace(self, **changes)

    @classmethod
    def from_seed(cls, vehicle, E_lb_ft2=E_MID_LB_FT2):
        """Soil of the seed's soft course for ``vehicle`` ("trailer" | "truck").

        Parameters
        ----------
        vehicle : str
        E_lb_ft2 : float
            Young's modulus (lb/ft²), default the middle of Table B-3.
        """
        if vehicle not in ("trailer", "truck"):
            raise ArgumentError(f"vehicle: expected 'trailer' or 'truck', got {vehicle!r}")
        b3 = sv.TABLE_B3
        rho = b3["rho_lb_s2_ft4"]
        nu = b3["poisson"]
        A = b3[f"area_{vehicle}_ft2"]
        a = A / math.pi
        m_e = b3["c1"] * rho * a ** 1.5 / 12.0                         # lb s²/ft -> lb s²/in
        c_s = a * b3["b0"] * math.sqrt(E_lb_ft2 * rho / (2.0 * (1.0 + nu))) / 12.0
        P_tr = 715.0                                                     # Table B-2 fit Z = W/715
        if vehicle == "trailer":
            P = P_tr
        else:
            t1, t2 = _TIRE["truck"], _TIRE["trailer"]
            P = P_tr * t1["delta_in"] / t2["delta_in"] * math.sqrt(
                t2["D_in"] / t1["D_in"] * t1["w_in"] / t2["w_in"])
        R = sv.TABLE_2[vehicle]["recovery_lb_in"]
        return cls(m_e=m_e, c_s=c_s, P=P, R=R, rt_in=_TIRE[vehicle]["D_in"] / 2.0,
                   source=f"Table B-3 constants, Eq. B-3/B-4 (E={E_lb_ft2:g} lb/ft²), "
                          f"Appendix B consolidation, Table 2 recovery; RT = tire radius")


def table_2_check():
    """Rows comparing :meth:`SoilParams.from_seed` with Table 2.

    Returns
    -------
    list of dict
        ``vehicle, quantity, unit, linveh, seed, ratio``.
    """
    rows = []
    keys = [("m_e", "effective_mass_lb_s2_in", "lb*s^2/in"), ("c_s", "damping_lb_s_in", "lb*s/in"),
            ("P", "consolidation_lb_in", "lb/in"), ("R", "recovery_lb_in", "lb/in")]
    for veh in ("truck", "trailer"):
        sp = SoilParams.from_seed(veh)
        for attr, key, unit in keys:
            a, b = getattr(sp, attr), sv.TABLE_2[veh][key]
            rows.append(dict(vehicle=veh, quantity=attr, unit=unit, linveh=a, seed=b, ratio=a / b))
    return rows
