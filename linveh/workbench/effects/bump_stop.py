"""Bump stops: stiff springs that engage when the suspension travel exceeds a gap.

Physics
-------
Force on the suspension element ``f = k_b·(x − g)`` for compression x > g and
``k_b·(x + g)`` for extension x < −g (a symmetric pair of stops, as
``linveh.nonlinear.core.BumpStop``: the jounce bumper and the rebound strap),
0 in between; gap g (in) from static equilibrium, stiffness k_b (lb/in).

* Time domain / shake simulation: the true nonlinearity (``nonlinear_options``
  -> ``bump_stop={"gap_in": g, "k_lb_in": k_b}``).
* Random input: Gaussian statistical linearization (Booton 1954):
  ``k_eq = E[∂f/∂x] = k_b·P(|x| > g) = k_b·erfc(g/(σ_x·√2))``, σ_x the
  predicted RMS suspension deflection, iterated to a fixed point.
* Sine rows: the describing function of the dead-zone spring,
  ``k_eq = (2k_b/π)·(acos r − r·√(1 − r²))``, r = g/X < 1 (0 for X ≤ g), X the
  deflection amplitude.

Limitation: the Gaussian linearization has no impacts. When the stops are hit
often on a ride record, the truth's impacts add broadband power above ~15 Hz
(+7 dB on the trailer at hard 6 mph, gap 0.15 in, 3000 lb/in, in linveh's
hidden-effect tests) that no linear model gives; shake levels (describing
function, 0.5 dB from the time-domain truth) reveal the stop far better.

Source: not in the seed's models (none of its runs reached the stops as far as
its text says); standard vehicle-dynamics practice (Gillespie 1992, ch. 5).
Revealed by: large-amplitude data (rough surface, high speed, high shake
levels), as a loss of the amplitude proportionality.
"""

import math

import numpy as np
from scipy.special import erfc

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import INTERNAL_PREFIX, Effect, register


@register
class BumpStop(Effect):
    """Symmetric bump stops: gap (in) and stiffness (lb/in) at every suspension corner."""

    name = "bump_stop"
    reveals = ("psd", "ride", "rms", "shake")
    log_params = ("gap_in",)
    summary = "bump stops engaging past a travel gap (equivalent stiffness at the response level)"

    def params(self):
        return ParameterSet([
            Parameter("gap_in", 1.0, "in", "choice: start of fit", min=0.05, max=4.0, vary=True,
                      description="travel from static equilibrium to the stops (both ways)"),
            Parameter("k_lb_in", 1000.0, "lb/in", "choice: start of fit", min=0.0, max=10000.0, vary=True,
                      description="stop stiffness"),
        ], name=self.name)

    def neutral(self):
        return {"gap_in": 4.0, "k_lb_in": 0.0}

    def equivalent_linear(self, struct, p, level):
        g, k = p["gap_in"], p["k_lb_in"]
        if k == 0:
            return None
        m = np.array([not n.startswith(INTERNAL_PREFIX) for n in struct.susp], dtype=float)
        if level["kind"] == "random":
            sx = level["susp_rms_in"]
            dk = k * erfc(g / (sx * math.sqrt(2.0)))
        else:
            X = level["susp_amp_in"]
            r = np.clip(g / X, 0.0, 1.0)
            dk = 2.0 * k / math.pi * (np.arccos(r) - r * np.sqrt(1.0 - r * r))
        return dk * m, 0.0

    def nonlinear_options(self, struct, p):
        return {"bump_stop": {"gap_in": p["gap_in"], "k_lb_in": p["k_lb_in"]}}
