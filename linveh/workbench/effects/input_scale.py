"""Input scale: the roughness level or the PSD convention is off.

Physics
-------
The road input is P(Ω) = C·Ω⁻² (seed Eq. 1). A wrong C (the seed's C comes
from a detrending choice, λ = 5 m, Table 1; the hard course's centre portion
gives .000014 against .000145 for the full trace) or a one-/two-sided or
ft/m convention slip scales every input PSD; a different waviness changes the
exponent. The input PSD becomes

    P'(Ω) = s·C·(Ω/Ω₀)^(−Δw)·Ω⁻²,    Ω₀ = 0.2 cycles/ft (5 ft wavelength),

i.e. an amplitude gain √s·(Ω/Ω₀)^(−Δw/2) on every tire (``input_gain``).
Parameters: ``C_scale`` s (fitted on a log scale) and ``exponent_change`` Δw
(ISO 8608's w = 2 + Δw).

Source: seed Table 1 and Equation 2 (the C depends on the detrending length);
ISO 8608 (waviness w). Revealed by: every kind of road data (psd, ride, rms);
not by shake tests.
"""

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register

#: Reference wavenumber of the exponent change, cycles/ft.
OMEGA0_CYC_FT = 0.2


@register
class InputScale(Effect):
    """Scale factor on C and a change of the spectrum's exponent."""

    name = "input_scale"
    reveals = ("psd", "ride", "rms")
    log_params = ("C_scale",)
    summary = "roughness level (C) and spectral exponent differ from the declared ones"

    def params(self):
        return ParameterSet([
            Parameter("C_scale", 1.0, "", "choice: start of fit", min=0.05, max=20.0, vary=True,
                      description="factor on the roughness coefficient C"),
            Parameter("exponent_change", 0.0, "", "choice: start of fit", min=-1.0, max=1.0, vary=True,
                      description="change of the PSD exponent (w = 2 + change)"),
        ], name=self.name)

    def neutral(self):
        return {"C_scale": 1.0, "exponent_change": 0.0}

    def input_gain(self, struct, p, omega_cyc_ft):
        s, dw = p["C_scale"], p["exponent_change"]
        if s == 1.0 and dw == 0.0:
            return None
        om = np.asarray(omega_cyc_ft, float)
        return np.sqrt(s) * (om / OMEGA0_CYC_FT) ** (-dw / 2.0)
