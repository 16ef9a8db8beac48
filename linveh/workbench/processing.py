"""Measurement-chain processing of predicted PSDs: the constant-Q analyser emulation (cached kernels).

Below :mod:`linveh.workbench.model` (its ``processing`` argument) and the catalog's
:mod:`~linveh.workbench.effects.constant_q_processing` effect, which both call :func:`constant_q_smooth`
(re-exported there); the shared formula is :func:`linveh.stats.constant_q_smooth`.
"""

import numpy as np

from linveh.stats import _bp_gain2, constant_q_smooth as _shared_constant_q_smooth

__all__ = ["constant_q_smooth"]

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
