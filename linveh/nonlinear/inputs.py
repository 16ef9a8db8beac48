"""Road inputs of the time-domain simulation (Appendix E, Tables E-1 and E-2).

* Actual profile: heights along distance converted to time at the run speed,
  interpolated linearly (the seed's "linear extrapolation of the slope"),
  then the 200 rad/s first-order lag (the seed's RC filter, 31.8 cps).
* MIMIC random profile (Table E-1): Gaussian numbers held for DT = 0.01 s are
  integrated, ``sigma = 2 pi sqrt(C V / (2 DT))`` (ft/s, C in ft, V in ft/s), so
  the road PSD is ``G(f) = C V / f**2`` below 1/DT; then the same lag.
* linveh's :func:`linveh.terrain.random_profile` as an alternative random track.

The lag of a piecewise-linear signal is computed exactly on the output grid
(first-order-hold recursion); its rate is ``200 (y - p)`` exactly.
Truck: left and right tracks independent; a rear tire sees its track delayed
by wheelbase / V.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

from ..units import IN_PER_FT, mph_to_ft_s

__all__ = ["lag", "mimic_random_track", "profile_track", "road_inputs", "LAG_RAD_S", "DT_HOLD_S"]

#: Corner of the seed's input filter, rad/s.
LAG_RAD_S = 200.0
#: Hold time of the MIMIC random numbers, s (the print interval, Appendix E).
DT_HOLD_S = 0.01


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


def road_inputs(struct, speed_mph, t_s, surface, rng=None, generator="mimic", lanes=None):
    """Road elevation and rate under each tire on the uniform grid ``t_s``.

    Parameters
    ----------
    struct : VehicleStructure
    speed_mph : float
    t_s : (n,) uniform times from 0 (s)
    surface : float or Profile or dict
        A roughness C (ft): random road. A Profile: actual profile (every track).
        A dict ``{"left": Profile, "right": Profile}``: one profile per track
        (tracks by the sign of ``tire_y_in``).
    rng : numpy.random.Generator (random road)
    generator : {"mimic", "random_profile"}
    lanes : unused (reserved)

    Returns
    -------
    zr_in, vr_in : (n_tire, n) arrays (in, in/s) after the 200 rad/s lag.
    info : dict (tracks, delay_s, C_ft or profile names)
    """
    t = np.asarray(t_s, float)
    V_in_s = mph_to_ft_s(speed_mph) * IN_PER_FT
    x = np.asarray(struct.tire_x_in, float)
    y = np.asarray(getattr(struct, "tire_y_in", np.zeros(x.size)), float)
    delay = x / V_in_s
    track_of = np.where(y > 1e-9, 0, np.where(y < -1e-9, 1, 0))
    tracks = sorted(set(track_of.tolist())) if np.any(np.abs(y) > 1e-9) else [0]
    tmax_delay = float(delay.max())
    T1 = float(t[-1])
    Y = np.empty((x.size, t.size))
    info = dict(delay_s=tmax_delay, tracks=len(tracks))
    if isinstance(surface, (int, float, np.floating)):
        C = float(surface)
        if not (math.isfinite(C) and C > 0):
            raise ValueError(f"surface: expected a roughness C > 0 ft or a Profile, got {surface!r}")
        info["C_ft"] = C
        for tr in tracks:
            if generator == "mimic":
                tk, yk = mimic_random_track(C, speed_mph, -tmax_delay, T1, rng)
            elif generator == "random_profile":
                from ..terrain import random_profile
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
        profs = surface if isinstance(surface, dict) else {"left": surface, "right": surface}
        for key in ("left", "right"):
            if key not in profs:
                raise ValueError(f"surface: dict of profiles needs keys 'left' and 'right', missing {key!r}")
        for tr in tracks:
            pr = profs["left" if tr == 0 else "right"]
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
