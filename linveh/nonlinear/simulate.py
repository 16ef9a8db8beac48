"""``linveh.simulate``: the seed's Appendix E time-domain runs.

A vehicle (trailer or truck, from :func:`linveh.models.structure`) runs at
``speed`` mph over a random road of roughness C (MIMIC generator, Table E-1) or
an actual profile, on a rigid surface or on the dynamic soil of Section 4.1 /
Appendix B. The tire force is limited to compression. Outputs are the seed
channels in g and rad/s², from ``discard_s`` on (start-up transients dropped,
as the seed did with ~5 s), sampled every ``dt_out``.

``method="fast"`` uses the exact piecewise-affine integrator of
:mod:`linveh.nonlinear.core`; ``method="ivp"`` runs the same physics as a
``control.nlsys`` through ``control.input_output_response`` with its defaults,
for comparison (for the truck on soil the delayed front-wheel Y_max that feeds
the rear soils is taken from the fast run, since python-control has no delay).
"""

from __future__ import annotations

import math

import numpy as np

from ..units import IN_PER_FT, mph_to_ft_s
from .core import run, SimulationError
from .inputs import road_inputs
from .soil import SoilParams

__all__ = ["simulate", "resolve_soil"]

_DT_INT_S = 1e-3


#: ``run`` options that the ``ivp`` method's nlsys also models.
_IVP_OPTIONS = {"susp_friction_lb", "susp_k_stick", "bump_stop"}


def resolve_soil(vehicle, soil):
    """``None`` | ``"seed"`` | SoilParams -> SoilParams or None (ValueError otherwise)."""
    if soil is None:
        return None
    if isinstance(soil, str):
        if soil != "seed":
            raise ValueError(f"soil: expected None (rigid), 'seed' or SoilParams, got unknown soil {soil!r}")
        if vehicle not in ("trailer", "truck"):
            raise ValueError(f"soil: 'seed' soil exists only for 'trailer' and 'truck', got vehicle {vehicle!r}")
        return SoilParams.from_seed(vehicle)
    if isinstance(soil, SoilParams) or hasattr(soil, "per_tire"):
        return soil
    raise ValueError(f"soil: expected None, 'seed' or a SoilParams, got {type(soil).__name__}")


def _num(v, name, unit):
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number ({unit}), got {v!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}: expected a finite number ({unit}), got {v!r}")
    return x


def simulate(vehicle, speed, surface, soil=None, duration_s=25.0, discard_s=5.0, dt_out=0.01,
             seed=None, method="fast", params=None, generator="mimic", lift_off=True,
             dt_int=None, **run_kwargs):
    """Time-domain simulation of ``vehicle`` at ``speed`` over ``surface``.

    Parameters
    ----------
    vehicle : str or VehicleStructure
        ``"trailer"`` or ``"truck"`` (or a structure).
    speed : float
        Speed, mph (> 0).
    surface : float, Profile or dict
        Roughness C (ft) for a random road; a :class:`linveh.terrain.Profile` for
        an actual profile (all tracks), or ``{"left": Profile, "right": Profile}``.
    soil : None, "seed" or SoilParams
        None: rigid; "seed": the seed's soft-course soil for the vehicle.
    duration_s : float
        Simulated time, s (> discard_s).
    discard_s : float
        Start-up time dropped from the result, s (>= 0).
    dt_out : float
        Output sample interval, s.
    seed : int or None
        Random seed (random road).
    method : {"fast", "ivp"}
    params : ParameterSet or None
        Vehicle parameters (default: the seed's).
    generator : {"mimic", "random_profile"}
        Random road generator.
    lift_off : bool
        Limit tire forces to compression (the seed always does).
    dt_int : float, optional
        Internal step (s) of the fast method; default <= 1 ms dividing dt_out.
    **run_kwargs
        Passed to :func:`linveh.nonlinear.core.run` (susp_friction_lb, bump_stop...).

    Returns
    -------
    control.TimeResponseData
        ``time`` from ``discard_s``; outputs named ``bounce``, ``pitch``,
        ``roll`` | ``wheel`` (g, rad/s²). Extra attributes: ``rms()`` (dict),
        ``separation_fraction`` (dict per tire), ``sim`` (:class:`SimData` on the
        full run), ``residual_profile`` (dict with ``x_ft``, ``profile_ft``,
        ``residual_ft``, ``sinkage_in`` along the first tire's track, with soil),
        ``notes``.

    Raises
    ------
    ValueError
        Bad arguments (named). :class:`SimulationError` if the run diverges.
    """
    from ..models import structure
    import control

    V = _num(speed, "speed", "mph")
    if V <= 0:
        raise ValueError(f"speed: expected a speed > 0 mph, got {speed!r}")
    dur = _num(duration_s, "duration_s", "s")
    disc = _num(discard_s, "discard_s", "s")
    if disc < 0:
        raise ValueError(f"discard_s: expected >= 0 s, got {discard_s!r}")
    if dur <= disc:
        raise ValueError(f"duration_s: expected duration_s > discard_s ({disc:g} s), got {duration_s!r}")
    dto = _num(dt_out, "dt_out", "s")
    if not 0 < dto <= 0.1:
        raise ValueError(f"dt_out: expected 0 < dt_out <= 0.1 s, got {dt_out!r}")
    if method not in ("fast", "ivp"):
        raise ValueError(f"method: expected 'fast' or 'ivp', got {method!r}")
    st = vehicle if hasattr(vehicle, "dofs") else structure(vehicle, params)
    vname = st.vehicle
    sp = resolve_soil(vname, soil)
    if isinstance(surface, str):
        raise ValueError(f"surface: expected a roughness C (ft) or a Profile, got the string {surface!r}")
    h = dto / math.ceil(dto / _DT_INT_S - 1e-9) if dt_int is None else float(dt_int)
    nsamp = int(round(dur / h)) + 1
    t = h * np.arange(nsamp)
    rng = np.random.default_rng(seed)
    zr, vr, info = road_inputs(st, V, t, surface, rng=rng, generator=generator)
    sim = run(st, t, zr, vr, soil=sp, speed_mph=V, lift_off=lift_off, dt_int=h, **run_kwargs)
    notes = []
    outputs = sim.outputs
    if method == "ivp":
        unsupported = sorted(set(run_kwargs) - _IVP_OPTIONS)
        if unsupported:
            raise ValueError(f"method: 'ivp' supports {sorted(_IVP_OPTIONS)}, not {unsupported}")
        from .nlsys import vehicle_nlsys
        sysn = vehicle_nlsys(st, sp, V, lift_off=lift_off, **run_kwargs)
        U = [zr, vr]
        if sp is not None and sim.old_in is not None and sim.old_in.shape[0]:
            U += [sim.old_in, np.gradient(sim.old_in, t, axis=1)]
            notes.append("ivp: the rear soils' delayed front Y_max is taken from the fast run "
                         "(python-control has no time delay)")
        resp = control.input_output_response(sysn, t, np.vstack(U), X0=sim.states[:, 0])
        y = np.atleast_2d(resp.outputs)
        if not np.all(np.isfinite(y)):
            raise SimulationError("ivp: non-finite outputs; hint: the solver failed (see resp.message) "
                                  "- try method='fast' or check the parameters")
        outputs = {k: y[i] for i, k in enumerate(st.outputs)}
        notes.append(f"ivp: solve_ivp message: {resp.message}")
    stride = int(round(dto / h))
    i0 = int(math.ceil(disc / h - 1e-9))
    i0 += (-i0) % stride if stride > 1 else 0
    idx = np.arange(i0, nsamp, stride)
    names = list(st.outputs)
    Y = np.array([outputs[k][idx] for k in names])
    out = control.TimeResponseData(t[idx], Y, output_labels=names, issiso=False,
                                   title=f"{vname} at {V:g} mph", sysname=vname)
    out.sim = sim
    out.vehicle = vname
    out.speed_mph = V
    out.soil = sp
    out.surface_info = info
    out.notes = notes
    out.separation_fraction = {tn: float(sim.separated[i, idx].mean()) for i, tn in enumerate(st.tires)}
    rmsd = {k: float(np.sqrt(np.mean(outputs[k][idx] ** 2))) for k in names}
    out.rms = lambda _r=rmsd: dict(_r)
    _attach_statistics(out, names, Y, dto)
    out.residual_profile = None
    if sp is not None:
        Vft = mph_to_ft_s(V)
        x0 = 0.0
        if not isinstance(surface, (int, float, np.floating)):
            pr = surface if not isinstance(surface, dict) else surface["left"]
            x0 = float(getattr(pr, "x0_ft", 0.0)) + info["delay_s"] * Vft
        prof_ft = zr[0] / IN_PER_FT
        out.residual_profile = dict(
            x_ft=x0 + Vft * t, profile_ft=prof_ft, residual_ft=prof_ft - sim.residual_in[0] / IN_PER_FT,
            sinkage_in=sim.soil_sinkage_in[0], ymax_in=sim.ymax_in[0], tire=st.tires[0],
            note="profile after the 200 rad/s lag, relative to its first point; residual = "
                 "profile - Y_max (1 - P/R) (Table E-2 YRES); first tire's track")
    return out


_UNITS = {"bounce": "g", "wheel": "g", "pitch": "rad/s^2", "roll": "rad/s^2"}


def _attach_statistics(out, names, Y, dt_s):
    """Give a simulation result the shared statistics of :mod:`linveh.stats` per channel.

    ``out.psd(channel, nperseg=None)`` -> Welch PSD (Hamming window), (unit)²/Hz;
    ``out.apd(channel, bins=40)`` -> amplitude probability distribution with its Gaussian reference;
    ``out.constant_q_psd(channel, f_centers_hz, q=10)`` -> the seed's constant-Q analog scan (Appendix C).
    The same functions process measurements, so simulation and field data are compared alike.
    """
    from linveh import stats
    fs = 1.0 / dt_s
    rows = dict(zip(names, Y))

    def _series(channel):
        if channel not in rows:
            raise ValueError(f"channel: expected one of {names}, got {channel!r}")
        return rows[channel]

    def psd(channel, nperseg=None):
        u = _UNITS.get(channel, "units")
        return stats.welch_psd(_series(channel), fs, nperseg=nperseg, units=f"({u})^2/Hz", label=channel)

    def apd(channel, bins=40):
        return stats.apd(_series(channel), bins=bins, units=_UNITS.get(channel, "units"), label=channel)

    def constant_q_psd(channel, f_centers_hz, q=10.0):
        u = _UNITS.get(channel, "units")
        return stats.constant_q_psd(_series(channel), fs, f_centers_hz, q=q, units=f"({u})^2/Hz",
                                    label=channel)

    out.psd, out.apd, out.constant_q_psd = psd, apd, constant_q_psd
