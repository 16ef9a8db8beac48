"""Coulomb (inter-leaf) friction in the suspension.

Physics
-------
A leaf spring's leaves rub: a force of magnitude F (lb, per suspension corner)
opposes the suspension's compression rate, ``f = F·sign(ẋ)``. Below the
break-away force the suspension locks and the vehicle rides on its tires, so
small inputs (the hard course) see a stiffer, less damped vehicle than large ones.

* Time domain and shake simulation: the true nonlinearity, through
  ``nonlinear_options`` -> ``susp_friction_lb`` of ``linveh.nonlinear.core.run``.
* Random input (PSDs, RMS): Gaussian statistical linearization (Caughey 1963):
  for a zero-mean Gaussian rate with RMS σ_v the mean-square-optimal viscous
  equivalent is ``c_eq = E[f·ẋ]/E[ẋ²] = F·√(2/π)/σ_v``, with σ_v the predicted
  RMS suspension rate, iterated to a fixed point (``VehicleModel``).
* Sine rows of a shake test: the describing function (equal energy dissipated
  per cycle), ``c_eq = 4F/(π·ω·X)`` with X the suspension deflection amplitude.

Source: the seed names "suspension friction (inter-leaf friction)" as a cause of
the measured-versus-linear gaps (Section 5 conclusions; Appendix C discussion of
the truck's low measured bounce on the hard course) and its MIMIC models carry
none. Equivalent linearization: Roberts & Spanos (1990), ch. 5.

Revealed by: ride/psd/rms data at two or more roughness levels or speeds (the
amplitude dependence), and shake tests at two or more levels.
"""

import math

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.effects.base import Effect, register, INTERNAL_PREFIX


def _mask(struct):
    return np.array([not n.startswith(INTERNAL_PREFIX) for n in struct.susp], dtype=float)


@register
class SuspensionFriction(Effect):
    """Coulomb friction F (lb) at every suspension corner (see the module docstring)."""

    name = "suspension_friction"
    reveals = ("psd", "ride", "rms", "shake")
    vehicles = ("trailer", "truck")
    summary = "Coulomb friction in the suspension (equivalent viscous damping at the response level)"

    def params(self):
        return ParameterSet([Parameter("friction_lb", 20.0, "lb", "choice: start of fit", min=0.0, max=300.0,
                                       vary=True, description="Coulomb friction force per suspension corner")],
                            name=self.name)

    def neutral(self):
        return {"friction_lb": 0.0}

    def equivalent_linear(self, struct, p, level):
        F = p["friction_lb"]
        if F == 0:
            return None
        m = _mask(struct)
        if level["kind"] == "random":
            dc = F * math.sqrt(2.0 / math.pi) / level["susp_rate_rms_in_s"]
        else:
            dc = 4.0 * F / (math.pi * level["susp_rate_amp_in_s"])
        return 0.0, dc * m

    def nonlinear_options(self, struct, p):
        return {"susp_friction_lb": p["friction_lb"]}
