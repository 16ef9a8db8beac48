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

import numpy as np

from linveh.params import Parameter, ParameterSet
from linveh.stats import _bp_gain2, constant_q_smooth as _shared_constant_q_smooth
from linveh.workbench.hypothesis import Effect, register


_KERNELS: dict = {}


def _kernel(f, fc, q):
    """The matrix W with (W @ psd) = stats.constant_q_smooth(f, psd, fc, q).psd, cached (same formula:
    trapezoid over f of |H(f; fc)|²·psd divided by the noise bandwidth π·fc/(2Q))."""
    if np.any(fc <= 0) or np.any(f < 0) or f.size < 2:
        return None
    key = (f.size, float(f[0]), float(f[-1]), fc.size, float(fc[0]), float(fc[-1]), float(fc.sum()), q)
    W = _KERNELS.get(key)
    if W is None:
        w = np.zeros(f.size)
        d = np.diff(f)
        w[:-1] += d / 2
        w[1:] += d / 2
        W = _bp_gain2(f, fc, q) * w[None, :] / (np.pi * fc / (2.0 * q))[:, None]
        if len(_KERNELS) >= 3:
            _KERNELS.clear()
        _KERNELS[key] = W
    return W


def constant_q_smooth(f_hz, psd, q, f_centers=None):
    """Constant-Q analyser emulation of a PSD: :func:`linveh.stats.constant_q_smooth` (the shared path).

    Parameters
    ----------
    f_hz : array_like
        Frequencies (Hz), increasing, ≥ 0.
    psd : array_like
        One-sided PSD on ``f_hz`` (any unit²/Hz).
    q : float
        Filter quality factor (centre frequency / bandwidth), > 0.
    f_centers : array_like, optional
        Centre frequencies (Hz, > 0) of the output; default the positive ``f_hz``.

    Returns
    -------
    ndarray
        Smoothed PSD at the centres (same unit).
    """
    f = np.asarray(f_hz, float)
    p = np.asarray(psd, float)
    if f_centers is not None and p.ndim == 1 and p.size == f.size:
        W = _kernel(f, np.asarray(f_centers, float), float(q))
        if W is not None:
            return W @ p
    if f_centers is None and np.any(f <= 0):
        out = p.copy()
        pos = f > 0
        out[pos] = _shared_constant_q_smooth(f, p, f_centers=f[pos], q=float(q)).psd
        return out
    return np.asarray(_shared_constant_q_smooth(f, p, f_centers=f_centers, q=float(q)).psd, float)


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
