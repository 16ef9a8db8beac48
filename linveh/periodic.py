"""Exact linear response to a periodic road: a short record (an OpenCRG patch) repeated end to end.

:func:`linveh.predict_rms` on measured tracks treats them as samples of a stationary random road
(their Welch spectrum). A record of a few metres, repeated to make a run
(:func:`linveh.terrain.periodic_extension`, what :func:`linveh.simulate` drives on), is not random:
its input is a line spectrum. :func:`periodic_rms` is the linear model's steady-state response to
it, exactly:

* one period of each track (end-to-end line removed: N samples at spacing Δ, ft) is the
  Fourier series z(x) = Σ c_k e^{j2πkx/(NΔ)}, lines at f_k = k·V/(NΔ) Hz at speed V;
* linear interpolation between the samples (the input :func:`linveh.simulate` builds) is a
  convolution with a triangle: line k is scaled by sinc²(k/N) (its images above the Nyquist
  wavenumber fall far above the ride band for a centimetre grid and are left out);
* a tire x behind the front axle sees its track's lines delayed by x/V;
* the mean square of a channel in a band is Σ_k 2·|Σ_tires H(f_k)·c_k·e^{−j2πf_k x/V}|² over
  the lines inside the band (one-sided), with H the road-elevation frequency responses
  (:func:`linveh.transfer.elevation_response`).

The simulation on the repeated tracks approaches it (tested within 3 % in the band once the start-up
is discarded); the random-road prediction approaches it when the lines are dense compared with the
vehicle's resonances (V/L much below their half-power bandwidths).
"""

from __future__ import annotations

import numpy as np

from linveh._validate import ArgumentError, speed_mph as _speed
from linveh.frequency import SEED_BAND_HZ
from linveh.terrain.profile import Profile, periodic_extension
from linveh.transfer import elevation_response
from linveh.units import IN_PER_FT, mph_to_ft_s

__all__ = ["periodic_rms"]


def periodic_rms(tracks, speed, vehicle="trailer", band_hz=SEED_BAND_HZ):
    """RMS of each channel in a band for a vehicle on the periodic extension of its tracks.

    Parameters
    ----------
    tracks : Profile or sequence of Profile
        One profile per track of the vehicle, in its track order (left first; a one-track vehicle
        takes one), sharing spacing and length (e.g. :meth:`linveh.terrain.RoadSurface.profiles`);
        each is one period (its end-to-end line is removed).
    speed : float
        Speed, mph.
    vehicle : str, path or Vehicle
    band_hz : (float, float)
        Band, Hz.

    Returns
    -------
    dict
        Channel -> RMS in its unit (g, rad/s², in/s²).
    """
    from linveh.vehicles import get_vehicle
    veh = get_vehicle(vehicle)
    prs = (tracks,) if isinstance(tracks, Profile) else tuple(tracks)
    if len(prs) != veh.n_tracks or not all(isinstance(p, Profile) for p in prs):
        raise ArgumentError(f"tracks: the {veh.name} has {veh.n_tracks} track(s) ({', '.join(veh.tracks)}); "
                            f"expected one Profile per track, got {len(prs)}")
    if any(p.n != prs[0].n or p.spacing_ft != prs[0].spacing_ft for p in prs):
        raise ArgumentError("tracks: expected profiles of the same length and spacing")
    V = mph_to_ft_s(_speed(speed, "speed"))
    lo, hi = (float(b) for b in band_hz)
    s = veh.structure()
    base = [periodic_extension(p, 1) for p in prs]
    n = base[0].n - 1
    k = np.arange(1, (n + 1) // 2)
    f = k * V / (n * base[0].spacing_ft)
    keep = (f >= lo) & (f <= hi)
    k, f = k[keep], f[keep]
    if not k.size:
        raise ArgumentError(f"band_hz: no line of the {n * base[0].spacing_ft:.4g} ft period at {speed} mph "
                            f"(every {V / (n * base[0].spacing_ft):.4g} Hz) lies in {lo:g}-{hi:g} Hz")
    lines = {t: np.fft.fft(p.z_ft[:-1] * IN_PER_FT)[k] / n * np.sinc(k / n) ** 2 for t, p in zip(veh.tracks, base)}
    H = elevation_response(s, f, outputs=list(veh.channels))               # (channel, tire, line), per inch
    delay = np.exp(-2j * np.pi * f[None, :] * (np.asarray(s.tire_x_in, float)[:, None] / 12.0) / V)
    Z = np.array([lines[veh.tire_track[t]] for t in s.tires]) * delay      # (tire, line)
    Y = np.einsum("ctf,tf->cf", H, Z)
    return {ch: float(np.sqrt(2.0 * np.sum(np.abs(Y[i]) ** 2))) for i, ch in enumerate(veh.channels)}
