"""Channel gain: one recorded channel's calibration is off by a factor.

Physics
-------
A wrong sensitivity (mV/g) of one accelerometer, a wrong amplifier setting or a
unit slip on one channel multiplies that channel's recorded series by a gain
``gain``: its PSD by gain², its RMS and shake gains by gain; the other channels
and the vehicle are unchanged. Nothing in the vehicle does that to a single
channel at every frequency (the trailer's pitch, for instance, is its bounce
acceleration over the 180 in hitch arm: a gain on one of them breaks that ratio).

The module registers one hypothesis per output channel, named
``channel_gain:<channel>`` (``channel_gain:bounce``, ``channel_gain:pitch``,
``channel_gain:wheel`` for the trailer, ``channel_gain:roll`` for the truck),
each with its one parameter ``gain``, so that a diagnosis tries each channel as a
separate one-parameter cause.

Source: measurement practice (calibration of transducers, ISO 16063). Revealed
by: every kind of data through the chain (ride, psd, rms, shake).
"""

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register

#: Channels with a gain hypothesis, and the vehicles that record them.
CHANNEL_VEHICLES = {"bounce": ("trailer", "truck"), "pitch": ("trailer", "truck"), "wheel": ("trailer",),
                    "roll": ("truck",)}


class ChannelGain(Effect):
    """Calibration gain ``gain`` on the recorded channel :attr:`channel` (one subclass per channel)."""

    name = ""
    channel = ""
    reveals = ("ride", "psd", "rms", "shake")
    log_params = ("gain",)
    #: A pure gain is monotone in its parameter: a coarse start grid suffices.
    fit_grid = 7

    def params(self):
        return ParameterSet([Parameter("gain", 1.0, "", "choice: start of fit", min=0.5, max=2.0, vary=True,
                                       description=f"calibration factor of the {self.channel} channel")],
                            name=self.name)

    def neutral(self):
        return {"gain": 1.0}

    def channel_response(self, struct, p, channel, f_hz):
        if channel != self.channel:
            return None
        return np.full(np.shape(f_hz), float(p["gain"]))


def _variant(channel, vehicles):
    cls = type(f"ChannelGain_{channel}", (ChannelGain,),
               {"name": f"channel_gain:{channel}", "channel": channel, "vehicles": vehicles,
                "summary": f"calibration of the {channel} channel is off by a factor",
                "__doc__": f"Calibration gain on the recorded {channel} channel.", "__module__": __name__})
    return register(cls)


VARIANTS = {ch: _variant(ch, v) for ch, v in CHANNEL_VEHICLES.items()}
