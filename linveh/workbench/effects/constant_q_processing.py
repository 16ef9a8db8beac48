"""Constant-Q processing: the measurement chain's analog filter scan smooths the PSD.

Physics
-------
The seed's measured PSDs come from a constant-Q (Q = 10) analog filter scan
(Appendix C): the analyser's output at centre frequency f_c is the power through
a band-pass filter of bandwidth ∝ f_c, divided by its noise bandwidth,

    Ŝ(f_c) = ∫ |H(f; f_c)|² S(f) df / ∫ |H(f; f_c)|² df,
    |H(f; f_c)|² = 1 / (1 + Q²·(f/f_c − f_c/f)²),

(the second-order resonant band-pass; noise bandwidth π·f_c/(2Q) over all f).
It smooths sharp peaks (a lightly damped wheel hop) and leaks power into
neighbouring frequencies. The kernel is :func:`linveh.stats.constant_q_smooth`
(the statistics path shared with measurements); :class:`~linveh.workbench.VehicleModel`
evaluates the model PSD on a fine log grid (300 points per decade) reaching a
factor 4 beyond the requested one (the filter skirts see power outside it;
|H|² is below 1.8 % there for Q ≥ 2) and samples the smoothed PSD at
the requested frequencies. The effect's parameter is Q.

Limitation: the effect should smooth the prediction of a psd file (processed
by the analyser), not of a ride record (turned into a PSD by linveh's Welch
estimate). ``VehicleModel.predict_psd(..., run_kind=...)`` makes that
distinction when the caller passes the run's kind; without it every predicted
PSD is smoothed (on ride data a Q ≥ 10 smoothing changes 1/3-octave band powers
little).

Source: seed Appendix C ("constant Q (Q = 10) filter"). Revealed by: psd data
with sharp resonances (weakly: in 1/3-octave band powers a Q ≥ 5 smoothing
mostly moves power within a band); not by ride records (linveh's own Welch
estimate processes them), rms values (taken from time series; the smoothing
conserves power to first order) or shake gains.
"""

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, register
from linveh.workbench.processing import constant_q_smooth  # noqa: F401  (also this module's public name)


@register
class ConstantQProcessing(Effect):
    """The measured PSDs were smoothed by a constant-Q analyser of quality ``q``."""

    name = "constant_q_processing"
    reveals = ("psd",)
    log_params = ("q",)
    summary = "measurement chain smoothed the PSDs with a constant-Q filter scan"

    def params(self):
        return ParameterSet([Parameter("q", 10.0, "", "seed Appendix C: Q = 10", min=2.0, max=60.0, vary=True,
                                       description="analysis filter quality factor")], name=self.name)

    def neutral(self):
        return None                      # no smoothing is the limit Q -> infinity

    def process_psd(self, f_hz, psd, p, f_out=None):
        return constant_q_smooth(f_hz, psd, p["q"], f_centers=f_out)
