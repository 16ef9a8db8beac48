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
* ``RT`` is read as a length, the undeflected tire radius D/2 (trailer 28.2/2 in,
  truck 35.1/2 in: the tire diameters D of Appendix B). The listings do not print it.
* Consolidation rate of any tire from the Appendix B scaling of the Table B-2 fit on
  the trailer's tire, ``P = 715 (delta/0.66) sqrt((28.2/D)(w/8.3))``: the truck's
  ``715 (0.90/0.66) sqrt((28.2/35.1)(10.75/8.3))`` = 995 lb/in (Table 2 rounds to 1000).
* The tire data (D, delta, w, contact area, recovery rate) come from the vehicle's
  description (:attr:`linveh.vehicles.Vehicle.soil_tire`); :meth:`SoilParams.from_tire`
  derives the soil of any tire.
* Recovery rates as printed in Table 2 (Equation 6's constant C is not given).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .._validate import ArgumentError, fmt
from ..data import seed_values as sv
from ..vehicles import get_vehicle

__all__ = ["SoilParams", "TireSoils", "seed_soil", "table_2_check", "E_MID_LB_FT2"]

#: Young's modulus used (lb/ft²): middle of Table B-3's range.
E_MID_LB_FT2 = 0.5 * (sv.TABLE_B3["E_max_lb_ft2"] + sv.TABLE_B3["E_min_lb_ft2"])

#: Appendix B's reference tire of the Table B-2 sinkage tests (the trailer's): diameter D (in),
#: deflection delta (in), carcass width w (in), and the fitted consolidation rate (Z = W/715).
_REFERENCE_TIRE = dict(D_in=28.2, delta_in=0.66, w_in=8.3)
_P_REFERENCE_LB_IN = 715.0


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
    def from_tire(cls, diameter_in, deflection_in, width_in, contact_area_ft2, recovery_lb_in,
                  E_lb_ft2=E_MID_LB_FT2, source=None):
        """Soil of the seed's soft course under any tire, by the Appendix B derivation.

        * effective mass ``m_e = c1·rho·a^1.5`` (Eq. B-4) and radiation damping
          ``C_s = a·b0·sqrt(E·rho / (2(1 + nu)))`` (Eq. B-3), with ``a = A/pi`` of the
          contact area A and Table B-3's constants;
        * consolidation rate scaled from the Table B-2 fit on the trailer's tire
          (715 lb/in; D = 28.2 in, delta = 0.66 in, w = 8.3 in) by Appendix B:
          ``P = 715 (delta/0.66) sqrt((28.2/D)(w/8.3))``;
        * recovery rate R as given (Table 2's are engineering estimates);
        * RT = D/2, the undeflected tire radius (the memory decay length).

        Parameters
        ----------
        diameter_in, deflection_in, width_in : float
            Tire diameter D, static deflection delta and carcass width w (in), > 0.
        contact_area_ft2 : float
            Contact area A (ft²), > 0.
        recovery_lb_in : float
            Elastic recovery rate R (lb/in), >= P.
        E_lb_ft2 : float
            Young's modulus of the soil (lb/ft²), default the middle of Table B-3.
        source : str, optional
            Where the tire data come from (kept in ``source``).

        Raises
        ------
        ArgumentError
            Naming the argument: a value that is not a finite number > 0.
        """
        vals = dict(diameter_in=diameter_in, deflection_in=deflection_in, width_in=width_in,
                    contact_area_ft2=contact_area_ft2, recovery_lb_in=recovery_lb_in, E_lb_ft2=E_lb_ft2)
        for k, v in vals.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not v > 0:
                raise ArgumentError(f"{k}: expected a finite number > 0, got {fmt(v)}")
        b3 = sv.TABLE_B3
        rho = b3["rho_lb_s2_ft4"]
        nu = b3["poisson"]
        a = contact_area_ft2 / math.pi
        m_e = b3["c1"] * rho * a ** 1.5 / 12.0                         # lb s²/ft -> lb s²/in
        c_s = a * b3["b0"] * math.sqrt(E_lb_ft2 * rho / (2.0 * (1.0 + nu))) / 12.0
        ref = _REFERENCE_TIRE
        P = _P_REFERENCE_LB_IN * deflection_in / ref["delta_in"] * math.sqrt(
            ref["D_in"] / diameter_in * width_in / ref["w_in"])
        text = (f"Table B-3 constants, Eq. B-3/B-4 (E={E_lb_ft2:g} lb/ft²), "
                f"Appendix B consolidation, Table 2 recovery; RT = tire radius")
        return cls(m_e=m_e, c_s=c_s, P=P, R=float(recovery_lb_in), rt_in=diameter_in / 2.0,
                   source=text if source is None else f"{text}; tire data: {source}")

    @classmethod
    def from_seed(cls, vehicle, E_lb_ft2=E_MID_LB_FT2):
        """Soil of the seed's soft course under ``vehicle``'s tires (:meth:`from_tire`).

        Parameters
        ----------
        vehicle : str, path or Vehicle
            A vehicle whose description has soil tire data (:attr:`linveh.vehicles.Vehicle.soil_tire`:
            the seed's ``"trailer"`` and ``"truck"``, a shipped name or a description file).
        E_lb_ft2 : float
            Young's modulus (lb/ft²), default the middle of Table B-3.

        Raises
        ------
        ArgumentError
            The vehicle has no soil tire data (named).
        """
        v = get_vehicle(vehicle)
        data = v.soil_tire
        if data is None:
            raise ArgumentError(f"soil: vehicle {v.name!r} has no soil tire data (the description's [soil] "
                                f"table: diameter_in, deflection_in, width_in, contact_area_ft2, recovery_lb_in); "
                                f"give SoilParams instead of 'seed'")
        if all(isinstance(d, dict) for d in data.values()):
            raise ArgumentError(f"soil: vehicle {v.name!r} has soil data per tire; use TireSoils.from_seed")
        return cls.from_tire(data["diameter_in"], data["deflection_in"], data["width_in"],
                             data["contact_area_ft2"], data["recovery_lb_in"], E_lb_ft2=E_lb_ft2)


@dataclass(frozen=True)
class TireSoils:
    """A different :class:`SoilParams` under each tire (for :func:`linveh.nonlinear.core.run`).

    Attributes
    ----------
    soils : dict
        Tire name -> SoilParams; every tire of the structure must be present.
    """

    soils: dict

    def __post_init__(self):
        if not isinstance(self.soils, dict) or not self.soils or \
                not all(isinstance(v, SoilParams) for v in self.soils.values()):
            raise ArgumentError("soils: expected a dict tire name -> SoilParams")

    def per_tire(self, struct):
        """The SoilParams of each tire of ``struct``, in tire order."""
        missing = [t for t in struct.tires if t not in self.soils]
        if missing:
            raise ArgumentError(f"soil: no SoilParams for tire(s) {', '.join(missing)} of {struct.vehicle!r} "
                                f"(given: {', '.join(self.soils)})")
        return [self.soils[t] for t in struct.tires]

    def replace(self, **changes):
        """Copy with the same changes applied to every tire's soil (``replace(P=800.0)``)."""
        return TireSoils({t: s.replace(**changes) for t, s in self.soils.items()})

    @classmethod
    def from_seed(cls, vehicle, E_lb_ft2=E_MID_LB_FT2):
        """Per-tire seed soil from a vehicle whose ``soil_tire`` maps tire -> tire data."""
        v = get_vehicle(vehicle)
        data = v.soil_tire or {}
        return cls({t: SoilParams.from_tire(d["diameter_in"], d["deflection_in"], d["width_in"],
                                            d["contact_area_ft2"], d["recovery_lb_in"], E_lb_ft2=E_lb_ft2)
                    for t, d in data.items()})


def seed_soil(vehicle, E_lb_ft2=E_MID_LB_FT2):
    """The seed-soil of ``vehicle``: one :class:`SoilParams` (same tires) or a :class:`TireSoils`.

    ``vehicle.soil_tire`` is either one dict of tire data (every tire) or tire name -> dict.
    """
    v = get_vehicle(vehicle)
    data = v.soil_tire
    if data is not None and data and all(isinstance(d, dict) for d in data.values()):
        return TireSoils.from_seed(v, E_lb_ft2)
    return SoilParams.from_seed(v, E_lb_ft2)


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
