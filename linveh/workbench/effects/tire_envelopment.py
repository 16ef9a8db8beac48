"""Tire envelopment: the footprint averages the profile over its length.

Physics
-------
A point-contact tire follows every wavelength; a real tire's contact patch of
length L bridges short bumps. With the rectangular (uniform) footprint average,
the effective input is the profile's moving average over L, whose gain at
wavenumber Ω (cycles/ft) is

    F(Ω) = sin(π·Ω·L)/(π·Ω·L) = sinc(Ω·L)     (L in ft = length_in/12),

applied to every tire (``input_gain``). Alternatives: the exponential footprint
1/(1 + (2πΩL/2)²)^½ is smoother past the first zero; linveh uses the rectangle
because the hidden-effect truth generator averages the profile in space over the
footprint (a moving average). At 3 mph (4.4 ft/s) the seed's band edge 31.8 Hz
is a 1.7 in wavelength, shorter than a 6 in footprint, so the side lobes of the
sinc matter there; the choice of footprint shape is then visible in the data.

Source: the seed (Section 5 and Appendix D) lists the point-contact tire ("no
envelopment") among the model's simplifications; Bekker/Lins, and Captain,
Boghani & Wormley (1979) "Analytical tire models for dynamic vehicle simulation".
Revealed by: ride/psd data at high frequency (wheel hop, pitch) and rms data at
low speed (short wavelengths carry the high frequencies).
"""

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register


@register
class TireEnvelopment(Effect):
    """Rectangular footprint of length ``length_in`` (in) filtering every tire's input."""

    name = "tire_envelopment"
    reveals = ("psd", "ride", "rms")
    summary = "tire footprint averages the profile over its length (sinc filter in wavenumber)"

    def params(self):
        return ParameterSet([Parameter("length_in", 6.0, "in", "choice: start of fit", min=0.0, max=36.0,
                                       vary=True, description="footprint (averaging) length")],
                            name=self.name)

    def neutral(self):
        return {"length_in": 0.0}

    def input_gain(self, struct, p, omega_cyc_ft):
        L_ft = p["length_in"] / 12.0
        if L_ft == 0:
            return None
        return np.sinc(np.asarray(omega_cyc_ft, float) * L_ft)
