"""Road inputs of the time-domain simulation (Appendix E, Tables E-1 and E-2).

* Actual profile: heights along distance converted to time at the run speed,
  interpolated linearly (the seed's "linear extrapolation of the slope"),
  then the 200 rad/s first-order lag (the seed's RC filter, 31.8 cps).
* MIMIC random profile (Table E-1): Gaussian numbers held for DT = 0.01 s are
  integrated, ``sigma = 2 pi sqrt(C V / (2 DT))`` (ft/s, C in ft, V in ft/s), so
  the road PSD is ``G(f) = C V / f**2`` below 1/DT; then the same lag.
* linveh's :func:`linveh.terrain.random_profile` as an alternative random track.
* ``"spectral"`` (:func:`spectral_random_tracks`): the road asked for, C·Ω⁻²
  through the seed's band, without the 200 rad/s lag (see below).

Which generator (``simulate(..., generator=...)``)
--------------------------------------------------
``"mimic"`` is the default: it is the seed's generator, so linveh's time-domain
numbers reproduce the seed's Appendix E runs (the comparisons and the report
use it). It costs accuracy at short waves: the held rate has the spectrum
``sinc²(f·DT)`` (0.71 at 31.8 Hz) and the 200 rad/s lag halves the power at
31.8 Hz, so in the 0.318-31.8 Hz band the trailer's wheel RMS is about
0.89-0.91 × and its bounce 0.95-0.98 × :func:`linveh.predict_rms` (the linear
model of the same road, which has neither). ``"spectral"`` follows C·Ω⁻² exactly
up to its upper frequency (default the output's Nyquist frequency, 1/(2·dt_out)),
so simulation and :func:`linveh.predict_rms` agree in the band within the
statistics of the record (tested: 2 %, trailer and truck); it costs one FFT per
track (negligible) and it is not the seed's road (numbers differ from the
seed's simulated RMS by the short-wave content above).

The spectral road is the random-phase sum z(t) = Σ_k A_k cos(2π f_k t + φ_k),
f_k = k/P, A_k = √(2·G(f_k)/P) with G(f) = C·V/f² (ft²/Hz), φ_k uniform: its
periodogram is G on the lines f_k exactly. :func:`linveh.simulate` takes P = the
kept record (duration_s − discard_s), so the record holds exactly one period of the
steady-state response and its in-band power is Σ|H(f_k)|²·G(f_k)/P without the
scatter of a random record (measured: within 0.1 % of ``predict_rms`` per seed,
trailer and truck; Welch estimates over the same record scatter by a few %).
Two tracks are (s ± a)/√2 of two independent random-phase roads s, a: each has
PSD G, their co-spectrum is zero in every line and the symmetric and antimetric
inputs have deterministic amplitudes. The rate ż is the analytic derivative (not a
difference), as the core's first-order hold of (z, ż) needs. Each tire's input
is evaluated at its own delay by the phase factor e^(−j2πf·τ) (exact, no
interpolation). Content above the upper frequency is left out so that the
outputs, sampled every dt_out without an anti-alias filter, do not alias into
the band (the seed's wheel PSD is flat at high frequency through the tire
damping).

The lag of a piecewise-linear signal is computed exactly on the output grid
(first-order-hold recursion); its rate is ``200 (y - p)`` exactly.
Truck: left and right tracks independent; a rear tire sees its track delayed
by wheelbase / V.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.fft
import scipy.signal

from ..units import IN_PER_FT, mph_to_ft_s
from ..spectral_inputs import tire_tracks
from ..terrain import random_profile

__all__ = ["lag", "mimic_random_track", "spectral_random_tracks", "profile_track", "road_inputs", "LAG_RAD_S",
           "DT_HOLD_S", "GENERATORS"]

#: Corner of the seed's input filter, rad/s.
LAG_RAD_S = 200.0
#: Hold time of the MIMIC random numbers, s (the print interval, Appendix E).
DT_HOLD_S = 0.01
#: Random-road generators of :func:`road_inputs` (the first is the default).
GENERATORS = ("mimic", "random_profile", "spectral")


def lag(t_s, y, omega_rad_s=LAG_RAD_S, p0=None):
    """First-order lag ``p' = omega (y - p)`` of ``y`` linear between the samples ``t_s``.

    Parameters
    ----------
    t_s : (n,) uniform times, s
    y : (..., n) input (any unit)
    omega_rad_s : float
        Corner frequency (rad/s).
    p0 : initial output (default ``y[..., 0]``: at rest).

    Returns
    -------
    p, pdot : arrays like ``y`` (unit, unit/s)
    """
    y = np.asarray(y, float)
    h = float(t_s[1] - t_s[0])
    a = math.exp(-omega_rad_s * h)
    beta = (1.0 - a) / (omega_rad_s * h)
    b = [1.0 - beta, beta - a]
    p0 = y[..., 0] if p0 is None else np.asarray(p0, float)
    # zi so that p[0] = p0 : lfilter direct form II transposed, p0 = b0 y0 + z0
    zi = (p0 - b[0] * y[..., 0])[..., None]
    p, _ = scipy.signal.lfilter(b, [1.0, -a], y, axis=-1, zi=zi)
    return p, omega_rad_s * (y - p)


def mimic_random_track(C_ft, speed_mph, t0_s, t1_s, rng, dt_hold_s=DT_HOLD_S):
    """Knots of the MIMIC random road: integrated held Gaussian numbers (Table E-1).

    Parameters
    ----------
    C_ft : float, roughness coefficient (ft)
    speed_mph : float
    t0_s, t1_s : float, time span covered (s)
    rng : numpy.random.Generator
    dt_hold_s : float, hold time (s)

    Returns
    -------
    t_knots_s, y_in : arrays (knot times, s; elevation, in, starting at 0)
    """
    V = mph_to_ft_s(speed_mph)
    sigma_ft_s = 2.0 * math.pi * math.sqrt(C_ft * V / (2.0 * dt_hold_s))
    n = int(math.ceil((t1_s - t0_s) / dt_hold_s - 1e-9)) + 1
    rate = rng.standard_normal(n - 1) * sigma_ft_s * IN_PER_FT
    y = np.concatenate([[0.0], np.cumsum(rate) * dt_hold_s])
    return t0_s + dt_hold_s * np.arange(n), y


def spectral_random_tracks(C_ft, speed_mph, t_s, delays_s, n_tracks, rng, f_max_hz, period_s=None):
    """Random-phase roads of roughness C under each tire, exact at each tire's delay.

    Parameters
    ----------
    C_ft : float
        Roughness coefficient C of P(Ω) = C·Ω⁻² (ft).
    speed_mph : float
    t_s : (n,) uniform times from 0 (s)
    delays_s : (n_tire,) ndarray
        Delay of each tire behind the first one on its track (s, >= 0).
    n_tracks : int
        Number of independent tracks.
    rng : numpy.random.Generator
    f_max_hz : float
        Highest frequency of the road content (Hz).
    period_s : float, optional
        Period P of the road in time (s; the road repeats every V·P). Default: the
        run plus the largest delay (the road never repeats). :func:`linveh.simulate`
        passes the length of the kept record, which then holds exactly one period of
        the steady-state response: its power spectrum is the road's lines times
        |H|², without the scatter of a partial period (a "periodic random" input).

    Returns
    -------
    z_in, zdot_in_s : (n_tracks, n_tire, n) arrays
        Elevation (in, the first tire's starting at 0) and its rate (in/s) of each
        tire as if it ran on each track; the caller picks the tire's own track.
    """
    t = np.asarray(t_s, float)
    h = float(t[1] - t[0])
    d = np.asarray(delays_s, float)
    V = mph_to_ft_s(speed_mph)
    if period_s is None:
        span = float(t[-1] + d.max()) + h
        n = scipy.fft.next_fast_len(int(math.ceil(span / h)) + 1, real=True)
    else:
        n = max(int(round(float(period_s) / h)), 8)
    P = n * h
    f = np.arange(n // 2 + 1) / P
    keep = (f > 0) & (f <= f_max_hz) & (f < 0.5 / h)          # below the grid's Nyquist bin
    amp = np.zeros(f.size)
    amp[keep] = np.sqrt(2.0 * C_ft * V / f[keep] ** 2 / P) * IN_PER_FT        # in
    shift = np.exp(-2j * np.pi * f[None, :] * d[:, None])                        # (n_tire, nf)
    phasors = np.exp(2j * np.pi * rng.random((n_tracks, f.size)))
    if n_tracks == 2:
        # left = (s + a)/√2, right = (s − a)/√2 with s, a independent random-phase roads of
        # PSD G: each track has PSD G, their co-spectrum is 0 in every bin, and the
        # symmetric (bounce, pitch) and antimetric (roll) inputs of a vehicle have
        # deterministic amplitudes (independent phases per track would make |L ± R|
        # random per bin and the outputs' RMS scatter by ~10 % over 40 s records)
        phasors = np.array([phasors[0] + phasors[1], phasors[0] - phasors[1]]) / math.sqrt(2.0)
    m = t.size
    reps = int(math.ceil(m / n))
    z = np.empty((n_tracks, d.size, m))
    zd = np.empty_like(z)
    for k in range(n_tracks):
        coef = amp * phasors[k] * shift                                          # (n_tire, nf)
        # z(t) = Σ A cos(2π f t + φ) = Re Σ A e^{jφ} e^{j2πft}: irfft scaled by n/2 (one-sided)
        z[k] = np.tile(scipy.fft.irfft(coef * (n / 2.0), n, axis=-1), reps)[:, :m]
        zd[k] = np.tile(scipy.fft.irfft(coef * (2j * np.pi * f) * (n / 2.0), n, axis=-1), reps)[:, :m]
        z[k] -= z[k, 0, 0]
    return z, zd


def profile_track(profile, speed_mph, name="profile"):
    """(distance-from-start function) for a :class:`linveh.terrain.Profile`: knots in time.

    Returns
    -------
    t_knots_s, y_in, length_s : knot times (s) from the profile start, heights (in),
    and the time the wheel needs to cross the profile (s).
    """
    z = np.asarray(profile.z_ft, float)
    if not np.all(np.isfinite(z)):
        i = int(np.flatnonzero(~np.isfinite(z))[0])
        raise ValueError(f"{name}: NaN or inf height at index {i}")
    V = mph_to_ft_s(speed_mph)
    t = np.arange(z.size) * profile.spacing_ft / V
    return t, (z - z[0]) * IN_PER_FT, float(t[-1])


def road_inputs(struct, speed_mph, t_s, surface, rng=None, generator="mimic", lanes=None, f_max_hz=None,
                period_s=None):
    """Road elevation and rate under each tire on the uniform grid ``t_s``.

    Parameters
    ----------
    struct : VehicleStructure
    speed_mph : float
    t_s : (n,) uniform times from 0 (s)
    surface : float, Profile, dict or sequence of Profile
        A roughness C (ft): random road (independent tracks). A Profile: actual profile
        (every track). A sequence: one profile per track, left-most first (tracks are the
        distinct ``tire_y_in``, :func:`linveh.spectral_inputs.tire_tracks`). A dict
        ``{"left": Profile, "right": Profile}``: the two tracks of a two-track vehicle (a
        one-track vehicle runs on ``left``).
    rng : numpy.random.Generator (random road)
    generator : {"mimic", "random_profile", "spectral"}
        Random road (see the module docstring: "mimic" is the seed's and the default).
    lanes : unused (reserved)
    f_max_hz : float, optional
        ``"spectral"``: highest road frequency (Hz); default 50 Hz (the Nyquist
        frequency of the default 0.01 s output). :func:`linveh.simulate` passes 1/(2·dt_out).
    period_s : float, optional
        ``"spectral"``: period of the road in time (see :func:`spectral_random_tracks`).

    Returns
    -------
    zr_in, vr_in : (n_tire, n) arrays (in, in/s) after the 200 rad/s lag ("spectral": no lag).
    info : dict (tracks, delay_s, C_ft or profile names)
    """
    t = np.asarray(t_s, float)
    V_in_s = mph_to_ft_s(speed_mph) * IN_PER_FT
    x = np.asarray(struct.tire_x_in, float)
    y = np.asarray(getattr(struct, "tire_y_in", np.zeros(x.size)), float)
    delay = x / V_in_s
    track_of = tire_tracks(y)                  # 0 = the left-most track (largest y)
    tracks = sorted(set(track_of.tolist()))
    tmax_delay = float(delay.max())
    T1 = float(t[-1])
    Y = np.empty((x.size, t.size))
    D = np.empty_like(Y)
    info = dict(delay_s=tmax_delay, tracks=len(tracks))
    if isinstance(surface, (int, float, np.floating)):
        C = float(surface)
        if not (math.isfinite(C) and C > 0):
            raise ValueError(f"surface: expected a roughness C > 0 ft or a Profile, got {surface!r}")
        info["C_ft"] = C
        info["generator"] = generator
        if generator not in GENERATORS:
            raise ValueError(f"generator: expected one of {GENERATORS}, got {generator!r}")
        if generator == "spectral":
            fmax = 50.0 if f_max_hz is None else float(f_max_hz)
            if not (math.isfinite(fmax) and fmax > 0):
                raise ValueError(f"f_max_hz: expected a frequency > 0 Hz, got {f_max_hz!r}")
            info["f_max_hz"] = fmax
            z, zd = spectral_random_tracks(C, speed_mph, t, delay, len(tracks), rng, fmax, period_s)
            for j, tr in enumerate(tracks):
                for i in np.flatnonzero(track_of == tr):
                    Y[i], D[i] = z[j, i], zd[j, i]
            return Y, D, info
        for tr in tracks:
            if generator == "mimic":
                tk, yk = mimic_random_track(C, speed_mph, -tmax_delay, T1, rng)
            elif generator == "random_profile":
                Vft = mph_to_ft_s(speed_mph)
                spacing_ft = Vft * DT_HOLD_S
                L = Vft * (T1 + tmax_delay) + 2 * spacing_ft
                pr = random_profile(C, L, spacing_ft, seed=rng)
                tk = -tmax_delay + np.arange(pr.z_ft.size) * DT_HOLD_S
                yk = (np.asarray(pr.z_ft) - pr.z_ft[0]) * IN_PER_FT
            else:
                raise ValueError(f"generator: expected 'mimic' or 'random_profile', got {generator!r}")
            for i in np.flatnonzero(track_of == tr):
                Y[i] = np.interp(t - delay[i], tk, yk)
    else:
        if isinstance(surface, (list, tuple)):
            if len(surface) != len(tracks):
                raise ValueError(f"surface: expected one profile per track ({len(tracks)}, left-most first), "
                                 f"got {len(surface)}")
            by_track = list(surface)
        elif isinstance(surface, dict):
            for key in ("left", "right"):
                if key not in surface:
                    raise ValueError(f"surface: dict of profiles needs keys 'left' and 'right', missing {key!r}")
            if len(tracks) > 2:
                raise ValueError(f"surface: a left/right pair of profiles for {len(tracks)} tracks; give one "
                                 "profile per track (a list, left-most first)")
            by_track = [surface["left"], surface["right"]][:len(tracks)]
        else:
            by_track = [surface] * len(tracks)
        for tr in tracks:
            pr = by_track[tr]
            if not hasattr(pr, "z_ft"):
                raise ValueError(f"surface: expected a roughness C (ft) or a linveh.terrain.Profile, "
                                 f"got {type(pr).__name__}")
            tk, yk, length_s = profile_track(pr, speed_mph, name=f"surface ({getattr(pr, 'name', 'profile')})")
            # the rear tire starts wheelbase behind the front one: the front starts at
            # distance wheelbase along the trace so every tire stays on the measured trace
            need = T1 + tmax_delay
            if need > length_s + 1e-9:
                raise ValueError(
                    f"surface: profile {getattr(pr, 'name', '')!r} covers {length_s:.2f} s at "
                    f"{speed_mph:g} mph ({pr.spacing_ft * (pr.z_ft.size - 1):.1f} ft) but the run needs "
                    f"{need:.2f} s (duration_s plus the wheelbase delay); shorten duration_s")
            for i in np.flatnonzero(track_of == tr):
                Y[i] = np.interp(t + tmax_delay - delay[i], tk, yk)
            info.setdefault("profiles", []).append(getattr(pr, "name", "profile"))
    zr, vr = lag(t, Y)
    return zr, vr, info
