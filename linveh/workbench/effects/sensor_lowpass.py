"""Sensor low-pass: the recorded accelerations went through a low-pass filter.

Physics
-------
An accelerometer (its own resonance damped into a low-pass), a signal
conditioner or a recorder's anti-alias filter passes the measured series
through a low-pass before they are written. For a Butterworth-like filter of
order n and −3 dB corner f_c the amplitude response is

    |H(f)| = 1 / √(1 + (f / f_c)^(2n)),

so each recorded channel's PSD is |H|²·S(f), its shake gains |H(f)|·gain, and
its band RMS √∫|H|²·S df. The filter acts on the *output* of every channel (the
same conditioner on every channel of the recorder), not on the road input: a
vehicle effect that lowers the high bands (tire envelopment, soil) changes the
wheel and the body differently and does not appear on a shaker's gains
measured through the same chain the way this one does. ``order`` is fitted as a
continuous number (1 to 4; the response above is defined for any n > 0).

Source: measurement practice (anti-alias filtering before sampling, e.g. ISO
8041-1 for vibration instruments; an accelerometer's usable band ends well below
its resonance). The seed's records were filtered at the 200 rad/s (31.8 Hz) end
of its analysis band (Appendix C). Revealed by: every kind of data through the
chain (ride, psd, rms, shake), most clearly above the corner.

Neutral: only the limit f_c → ∞ (no filtering); at the upper bound (100 Hz) the
largest change in the seed's band (31.8 Hz, order 1) is −0.4 dB.
"""

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register


def lowpass_gain(f_hz, corner_hz, order):
    """|H(f)| = 1/√(1 + (f/f_c)^(2n)) of a Butterworth-like low-pass.

    Parameters
    ----------
    f_hz : array_like
        Frequencies (Hz), ≥ 0.
    corner_hz : float
        −3 dB corner f_c (Hz), > 0.
    order : float
        Order n, > 0 (1 to 4 in the catalog's bounds).

    Returns
    -------
    ndarray
        Amplitude gain (-), same shape as ``f_hz``.
    """
    f = np.asarray(f_hz, float)
    return 1.0 / np.sqrt(1.0 + (np.abs(f) / float(corner_hz)) ** (2.0 * float(order)))


@register
class SensorLowpass(Effect):
    """The recorded series were low-pass filtered (corner ``corner_hz``, order ``order``) on every channel."""

    name = "sensor_lowpass"
    reveals = ("ride", "psd", "rms", "shake")
    log_params = ("corner_hz",)
    summary = "measurement chain low-pass filtered the recorded accelerations (sensor / anti-alias filter)"

    def params(self):
        return ParameterSet([
            Parameter("corner_hz", 20.0, "Hz", "choice: start of fit", min=1.0, max=100.0, vary=True,
                      description="-3 dB corner frequency of the low-pass"),
            Parameter("order", 2.0, "", "choice: start of fit", min=1.0, max=4.0, vary=True,
                      description="filter order (roll-off 20·order dB/decade)"),
        ], name=self.name)

    def neutral(self):
        return None                      # no filtering is the limit corner_hz -> infinity

    def channel_response(self, struct, p, channel, f_hz):
        return lowpass_gain(f_hz, p["corner_hz"], p["order"])
