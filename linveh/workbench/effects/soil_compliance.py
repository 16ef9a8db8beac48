"""Soil compliance: a yielding surface under the tire.

Physics
-------
On soft soil the tire rests on a soil "spring" in series with the tire spring:
the seed's soil model (Section 4, Appendix B, Table 2) has a consolidation rate
P (lb/in) while the wheel pushes the soil deeper, a recovery rate R on
unloading, radiation damping C_s = (A/π)·b₀·√(Eρ/(2(1+ν))) (Eq. B-3) and an
effective soil mass m_e = c₁ρ(A/π)^{3/2}. For random input about a loaded
state linveh linearizes it as the spring k = P in series with the tire, the
damper c = C_s across it, and the mass m_e at the contact point
(:func:`linveh.workbench.model.with_series_soil`). The series compliance lowers the
wheel-hop frequency and adds damping, which lowers wheel and body accelerations
(the seed's Table E-3: soil lowers the trailer's soft-course bounce from .435 to
.342 g).

This effect fits k (``k_lb_in``) and c (``c_lb_s_in``) on every surface of a set:
on a surface declared rigid it adds the soil (m_e from the seed's Table 2 for
the vehicle); on a surface declared ``"soil": "seed"`` it replaces the seed's
average P and C_s (the seed: "average soil parameters on a course that firms
up"). In time-domain simulation it gives the same values to
``linveh.nonlinear.core.run``'s soil (``nonlinear_options``).

Applies to: every vehicle whose description gives the tire data of the seed-soil
derivation (feature ``"soil_tire"``, :attr:`linveh.vehicles.Vehicle.soil_tire`: the
effective soil mass m_e and the recovery rate come from it); the soil acts under
every tire.

Source: seed Section 4, Appendix B, Tables 2 and B-3. Revealed by: ride/psd/rms
data on the yielding surface (wheel channel most; shake tests on a rigid shaker
cannot reveal it).
"""

from linveh.nonlinear.soil import SoilParams
from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register
from linveh.workbench.model import seed_soil


@register
class SoilCompliance(Effect):
    """Linear soil spring (lb/in) and damper (lb·s/in) in series with every tire."""

    name = "soil_compliance"
    reveals = ("psd", "ride", "rms")
    requires = ("soil_tire",)
    log_params = ("k_lb_in",)
    summary = "a yielding surface: soil spring and damper in series with the tire"

    def params(self):
        return ParameterSet([
            Parameter("k_lb_in", 1000.0, "lb/in", "choice: start of fit (seed Table 2: 715 trailer, 1000 truck)",
                      min=50.0, max=50000.0, vary=True, description="soil spring rate in series with the tire"),
            Parameter("c_lb_s_in", 30.0, "lb*s/in", "choice: start of fit (seed Table 2: 29 trailer, 37 truck)",
                      min=0.0, max=300.0, vary=True, description="soil (radiation) damping"),
        ], name=self.name)

    def neutral(self):
        return None                      # rigid ground is the limit k -> infinity

    def soil(self, soil, p, vehicle):
        m_e = soil["m_e_lb_s2_in"] if soil is not None else seed_soil(vehicle)["m_e_lb_s2_in"]
        return {"k_lb_in": p["k_lb_in"], "c_lb_s_in": p["c_lb_s_in"], "m_e_lb_s2_in": m_e}

    def nonlinear_options(self, struct, p):
        """``soil=SoilParams`` for core.run: the seed's soil with P = k and C_s = c (R ≥ P kept)."""
        base = SoilParams.from_seed(struct.vehicle)
        return {"soil": _fitted(base, p)}


def _fitted(base, p):
    """The seed soil ``base`` (SoilParams, or one per tire) with P = k, C_s = c and R >= P."""
    soils = getattr(base, "soils", None)
    if soils is not None:
        return type(base)({t: _fitted(s, p) for t, s in soils.items()})
    return base.replace(P=p["k_lb_in"], c_s=p["c_lb_s_in"], R=max(base.R, p["k_lb_in"]))
