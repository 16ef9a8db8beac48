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
``channel_gain:wheel`` for the trailer, ``channel_gain:roll`` for the truck,
``channel_gain:seat`` for a vehicle with a ``seat`` channel), each with its one
parameter ``gain``, so that a diagnosis tries each channel as a separate
one-parameter cause. They are a family
(:func:`~linveh.workbench.hypothesis.register_family`): the variants of the seed's
channels are registered on import, those of any other vehicle's channels when the
catalog is asked for that vehicle (``catalog(vehicle)``) or the name is looked up.
A variant applies to every vehicle that has its channel (``requires_channels``).

Source: measurement practice (calibration of transducers, ISO 16063). Revealed
by: every kind of data through the chain (ride, psd, rms, shake).
"""

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import _REGISTRY, Effect, register, register_family

#: Channels of the seed's vehicles, whose variants are registered on import.
SEED_CHANNELS = ("bounce", "pitch", "wheel", "roll")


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


#: The variants made so far: channel -> class.
VARIANTS: dict = {}


def variant(channel):
    """The ``channel_gain:<channel>`` effect class (made and registered on first use)."""
    if not (isinstance(channel, str) and channel.isidentifier()):
        raise ValueError(f"channel_gain: expected a channel name (an identifier), got {channel!r}")
    if channel not in VARIANTS:
        cls = type(f"ChannelGain_{channel}", (ChannelGain,),
                   {"name": f"channel_gain:{channel}", "channel": channel, "requires_channels": (channel,),
                    "summary": f"calibration of the {channel} channel is off by a factor",
                    "__doc__": f"Calibration gain on the recorded {channel} channel.", "__module__": __name__})
        VARIANTS[channel] = cls
    cls = VARIANTS[channel]
    if _REGISTRY.get(cls.name) is not cls:       # (again, after a registry reset)
        register(cls)
    return cls


for _ch in SEED_CHANNELS:
    variant(_ch)
register_family("channel_gain:", variant, lambda v: v.channels)
