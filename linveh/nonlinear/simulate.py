"""``linveh.simulate``: the seed's Appendix E time-domain runs.

A vehicle (any the registry gives, :func:`linveh.vehicles.get_vehicle`) runs at
``speed`` mph over a random road of roughness C (MIMIC generator, Table E-1) or
an actual profile, on a rigid surface or on the dynamic soil of Section 4.1 /
Appendix B. The tire force is limited to compression. Outputs are the seed
channels in g and rad/s², from ``discard_s`` on (start-up transients dropped,
as the seed did with ~5 s), sampled every ``dt_out``.

``method="fast"`` uses the exact piecewise-affine integrator of
:mod:`linveh.nonlinear.core`; ``method="ivp"`` runs the same physics as a
``control.nlsys`` through ``control.input_output_response`` with its defaults,
for comparison (on soil the delayed Y_max of the tire ahead that feeds a following
tire's soil is taken from the fast run, since python-control has no delay).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .. import _validate as check
from ..units import IN_PER_FT, mph_to_ft_s
from .core import run, run_batch, SimulationError, check_run_options
from .inputs import road_inputs
from .soil import SoilParams, seed_soil
from ..vehicles import get_vehicle
from ..spectral_inputs import tire_tracks
from .nlsys import vehicle_nlsys
from linveh import stats

__all__ = ["simulate", "simulate_many", "resolve_soil"]

_DT_INT_S = 1e-3


#: ``run`` options that the ``ivp`` method's nlsys also models.
_IVP_OPTIONS = {"susp_friction_lb", "susp_k_stick", "bump_stop"}
#: nonlinear elements' options of ``run`` (checked by :func:`linveh.nonlinear.core.check_run_options`).
_ELEMENT_OPTIONS = {"susp_friction_lb", "susp_k_stick", "bump_stop"}
#: every ``run`` keyword ``simulate`` passes on.
_RUN_OPTIONS = _ELEMENT_OPTIONS | {"max_events_per_step"}


def resolve_soil(vehicle, soil):
    """``None`` | ``"seed"`` | dict | SoilParams | TireSoils -> the soil of :func:`core.run` (named error otherwise).

    ``"seed"``: the seed's soft-course soil under the vehicle's tires, derived from the
    vehicle's soil tire data (:attr:`linveh.vehicles.Vehicle.soil_tire`,
    :func:`linveh.nonlinear.soil.seed_soil`); refused, named, for a vehicle without them.
    A dict gives changes to that seed soil (keys: the fields of :class:`SoilParams`,
    ``m_e``, ``c_s``, ``P``, ``R``, ``rt_in``; applied under every tire); unknown keys are refused.

    Parameters
    ----------
    vehicle : str, path, Vehicle or VehicleStructure
        The vehicle (as :func:`linveh.vehicles.get_vehicle` accepts).
    soil : None, "seed", dict, SoilParams or an object with ``per_tire(struct)``
    """
    if soil is None:
        return None
    if isinstance(soil, (str, dict)):
        if isinstance(soil, str) and soil != "seed":
            raise check.ArgumentError(f"soil: expected None (rigid), 'seed', a dict of changes to the seed soil "
                                      f"or SoilParams, got unknown soil {check.fmt(soil)}")
        seed = seed_soil(get_vehicle(vehicle))
        if isinstance(soil, str):
            return seed
        changes = check.options(soil, "soil", SoilParams.FIELDS)
        try:
            if isinstance(seed, SoilParams):
                return seed.replace(**changes, source=seed.source + "; user changes " + ", ".join(changes))
            return seed.replace(**changes)
        except (TypeError, ValueError) as e:
            raise check.ArgumentError(f"soil: {e}") from None
    if isinstance(soil, SoilParams) or hasattr(soil, "per_tire"):
        return soil
    raise check.ArgumentTypeError(f"soil: expected None, 'seed', a dict or a SoilParams, got {check.fmt(soil)}")


def _internal_step(dto, dt_int):
    """Internal step (s): ``dt_int`` if it divides ``dt_out`` into whole steps, else <= 1 ms dividing it."""
    if dt_int is None:
        return dto / max(1, math.ceil(dto / _DT_INT_S - 1e-9))
    h = check.number(dt_int, "dt_int", "s", lo=0.0, lo_open=True, what="an internal step")
    if h > dto:
        raise check.ArgumentError(f"dt_int: expected at most dt_out = {check.fmt(dto)} s (a whole fraction of "
                                  f"it), got {check.fmt(h)} s")
    ratio = dto / h
    if abs(ratio - round(ratio)) > 1e-6 * ratio:
        raise check.ArgumentError(f"dt_int: expected a whole fraction of dt_out = {check.fmt(dto)} s "
                                  f"(dt_out / dt_int an integer), got {check.fmt(h)} s")
    return h


def _track_profiles(veh, st, surface):
    """One profile per track of the structure (left-most first) from a dict or a sequence.

    A dict is keyed by the vehicle's track names (``veh.tracks``); a two-track vehicle also
    takes ``left`` / ``right`` (today's format; the truck's tracks are named so). A one-track
    vehicle given ``left`` / ``right`` runs on ``left`` (as before).
    """
    n_tr = int(tire_tracks(st.tire_y_in).max()) + 1
    if isinstance(surface, dict):
        names = tuple(veh.tracks) if len(veh.tracks) == n_tr else ()
        if set(surface) == {"left", "right"} and n_tr <= 2:
            return dict(surface)
        if not names or set(surface) != set(names):
            expect = list(names) if names else f"{n_tr} track(s)"
            raise check.ArgumentError(f"surface: expected one profile per track of {st.vehicle!r}, keys "
                                      f"{expect}" + (" (or 'left', 'right')" if n_tr == 2 else "") +
                                      f", got keys {sorted(surface)}")
        return [surface[k] for k in names]
    items = list(surface)
    if len(items) != n_tr:
        raise check.ArgumentError(f"surface: expected {n_tr} profile(s), one per track of {st.vehicle!r} "
                                  f"(left-most first), got {len(items)}")
    return items


def simulate(vehicle, speed, surface, soil=None, duration_s=25.0, discard_s=5.0, dt_out=0.01,
             seed=None, method="fast", params=None, generator="mimic", lift_off=True,
             dt_int=None, **run_kwargs):
    """Time-domain simulation of ``vehicle`` at ``speed`` over ``surface``.

    Parameters
    ----------
    vehicle : str, path, Vehicle or VehicleStructure
        ``"trailer"``, ``"truck"``, a shipped name or a ``.toml``/``.json`` description
        file (:func:`linveh.vehicles.get_vehicle`), or a structure.
    speed : float
        Speed, mph, 0.1 to 200 mph (not a bool).
    surface : float, Profile, dict or sequence of Profile
        Roughness C (ft, 1e-9 to 1 ft) for a random road (independent tracks); a
        :class:`linveh.terrain.Profile` for an actual profile (all tracks); one profile per
        track as a dict keyed by the vehicle's track names (``Vehicle.tracks``; a two-track
        vehicle also takes ``{"left": Profile, "right": Profile}``) or a sequence, left-most
        track first.
    soil : None, "seed", dict, SoilParams or TireSoils
        None: rigid; "seed": the seed's soft-course soil under the vehicle's tires (from its
        soil tire data, :func:`resolve_soil`); a dict: changes to the seed soil (keys ``m_e``,
        ``c_s``, ``P``, ``R``, ``rt_in`` of :class:`SoilParams`; others refused). Each
        following tire runs on the soil compacted by the tire ahead of it on its track.
    duration_s : float
        Simulated time, s (> discard_s); at most 2,000,000 internal steps
        (``linveh._validate.MAX_SAMPLES``: 2000 s at the default 1 ms), refused before allocating.
    discard_s : float
        Start-up time dropped from the result, s (>= 0).
    dt_out : float
        Output sample interval, s (1e-5 <= dt_out <= 0.1).
    seed : None, int, sequence of int, SeedSequence or Generator
        Random seed (random road), as ``numpy.random.default_rng`` accepts (not a
        bool, float or string).
    method : {"fast", "ivp"}
    params : ParameterSet or None
        Vehicle parameters (default: the seed's).
    generator : {"mimic", "random_profile", "spectral"}
        Random road generator. "mimic" (default): the seed's (Table E-1), for the
        seed's numbers; it loses short waves (in-band wheel RMS ~0.9 × predict_rms).
        "spectral": C·Ω⁻² exactly up to 1/(2·dt_out), no 200 rad/s lag, in-band RMS
        as :func:`linveh.predict_rms` (see :mod:`linveh.nonlinear.inputs`).
    lift_off : bool
        Limit tire forces to compression (the seed always does).
    dt_int : float, optional
        Internal step (s) of the fast method, a whole fraction of ``dt_out``
        (dt_out / dt_int an integer); default <= 1 ms dividing dt_out.
    **run_kwargs
        Passed to :func:`linveh.nonlinear.core.run`: ``susp_friction_lb``,
        ``susp_k_stick``, ``bump_stop`` (checked by
        :func:`linveh.nonlinear.core.check_run_options`: finite, in range, only
        known dict keys) and ``max_events_per_step``; other keywords are refused.

    Returns
    -------
    control.TimeResponseData
        ``time`` from ``discard_s``; outputs named by the vehicle's channels (the seed's
        ``bounce``, ``pitch``, ``roll`` | ``wheel``; g, rad/s², in/s²; units in ``units``).
        Extra attributes: ``rms()`` (dict), ``separation_fraction`` (dict per tire), ``sim``
        (:class:`SimData` on the full run), ``structure`` (the simulated VehicleStructure),
        ``residual_profile`` (dict with ``x_ft``, ``profile_ft``, ``residual_ft``,
        ``sinkage_in`` along the first tire's track, with soil),
        ``road`` (the ``surface`` argument, for :func:`linveh.io.save_run`), ``road_input`` (dict: ``t_s``
        the internal time grid, ``zr_in`` (n_tire, n) the elevation each tire was driven by, after the
        generator's lag, ``tire_x_in``, ``tire_y_in``; :func:`linveh.io.save_run` writes it), ``notes``.

    Raises
    ------
    ValueError
        Bad arguments (named). :class:`SimulationError` if the run diverges.
    """
    job = _setup(vehicle, speed, surface, soil, duration_s, discard_s, dt_out, seed, method, params, generator,
                 lift_off, dt_int, run_kwargs)
    _road(job)
    a = _run_arguments(job)
    sim = run(a.pop("struct"), a.pop("t_s"), a.pop("zr_in"), a.pop("vr_in"), **a)
    return _result(job, sim)


class _Job:
    """One run of :func:`simulate` between its checks and its result (checked arguments, road, structure)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _setup(vehicle, speed, surface, soil, duration_s, discard_s, dt_out, seed, method, params, generator,
           lift_off, dt_int, run_kwargs, structures=None):
    """The checks of :func:`simulate` (named errors, no simulation): a :class:`_Job`.

    ``structures``: a batch's dict of the structures built, by vehicle and parameter set (built once).
    """
    V = check.speed_mph(speed, "speed")
    dur = check.number(duration_s, "duration_s", "s", lo=0.0, lo_open=True, what="a duration")
    disc = check.number(discard_s, "discard_s", "s", lo=0.0, what="a duration")
    if dur <= disc:
        raise check.ArgumentError(f"duration_s: expected duration_s > discard_s ({check.fmt(disc)} s), "
                                  f"got {check.fmt(dur)}")
    dto = check.number(dt_out, "dt_out", "s", lo=1e-5, hi=0.1, what="a sample interval")
    h = _internal_step(dto, dt_int)
    check.sample_count(dur / h + 1, "duration_s", f"internal steps of {check.fmt(h)} s")
    nsamp = int(round(dur / h)) + 1
    check.choice(method, "method", ("fast", "ivp"))
    if not isinstance(lift_off, (bool, np.bool_)):
        raise check.ArgumentTypeError(f"lift_off: expected True or False, got {check.fmt(lift_off)}")
    unknown = sorted(set(run_kwargs) - _RUN_OPTIONS)
    if unknown:
        raise check.ArgumentTypeError(f"simulate(): unknown keyword argument(s) {', '.join(unknown)}; "
                                      f"known options of the nonlinear run: {', '.join(sorted(_RUN_OPTIONS))}")
    if hasattr(vehicle, "dofs"):
        if params is not None:
            raise check.ArgumentError("params: must be None when vehicle is a VehicleStructure")
        st = vehicle
        veh = get_vehicle(st)
    else:
        veh = get_vehicle(vehicle)
        key = (id(veh), id(params))
        if structures is not None and key in structures:
            st = structures[key][1]
        elif params is None:
            st = _seed_structure(veh)
        else:
            st = veh.structure(params)
            if structures is not None:
                structures[key] = (params, st)      # params kept: its id stays unique while the batch runs
    vname = st.vehicle
    sp = resolve_soil(veh, soil)
    if isinstance(surface, (str, bytes, bool, np.bool_)) or surface is None:
        raise check.ArgumentTypeError(f"surface: expected a roughness C (ft) or a Profile, got {check.fmt(surface)}")
    if isinstance(surface, (numbers.Real, np.floating, np.integer)):
        surface = check.roughness_C(surface, "surface")
    elif isinstance(surface, (dict, list, tuple)):
        surface = _track_profiles(veh, st, surface)
    if not all(hasattr(p, "z_ft") for p in (surface.values() if isinstance(surface, dict) else
                                            surface if isinstance(surface, (list, tuple)) else
                                            () if isinstance(surface, float) else (surface,))):
        raise check.ArgumentTypeError(f"surface: expected a roughness C (ft), a linveh.terrain.Profile, one "
                                      f"Profile per track (a dict keyed by the tracks {list(veh.tracks)} or a "
                                      f"list) , got {check.fmt(surface)}")
    check_run_options(st, **{k: v for k, v in run_kwargs.items() if k in _ELEMENT_OPTIONS})
    t = h * np.arange(nsamp)
    rng = check.rng(seed, "seed")
    stride = int(round(dto / h))
    i0 = int(math.ceil(disc / h - 1e-9))
    i0 += (-i0) % stride if stride > 1 else 0
    idx = np.arange(i0, nsamp, stride)
    return _Job(V=V, disc=disc, dur=dur, dto=dto, h=h, method=method, lift_off=lift_off, run_kwargs=run_kwargs,
                st=st, vname=vname, sp=sp, surface=surface, t=t, rng=rng, stride=stride, idx=idx,
                generator=generator)


#: Structures of vehicles at their own parameters (``params=None``), by vehicle object (kept with it, so its
#: id stays unique): read-only arrays, built once instead of on every run (~1 ms each).
_SEED_STRUCTURES = {}


def _seed_structure(veh):
    """``veh.structure(None)``, kept (at most 32 vehicles)."""
    hit = _SEED_STRUCTURES.get(id(veh))
    if hit is not None and hit[0] is veh:
        return hit[1]
    st = veh.structure(None)
    if len(_SEED_STRUCTURES) >= 32:
        _SEED_STRUCTURES.pop(next(iter(_SEED_STRUCTURES)))
    _SEED_STRUCTURES[id(veh)] = (veh, st)
    return st


def _road(job):
    """The road inputs of a :class:`_Job` (``zr``, ``vr`` in, in/s under each tire; ``info``)."""
    # "spectral" road: periodic with the kept record's length (one period of the steady state)
    job.zr, job.vr, job.info = road_inputs(job.st, job.V, job.t, job.surface, rng=job.rng, generator=job.generator,
                                           f_max_hz=0.5 / job.dto, period_s=job.idx.size * job.stride * job.h)


def _run_arguments(job):
    """The arguments of :func:`linveh.nonlinear.core.run` for a :class:`_Job` (a :func:`run_batch` member)."""
    return dict(struct=job.st, t_s=job.t, zr_in=job.zr, vr_in=job.vr, soil=job.sp, speed_mph=job.V,
                lift_off=job.lift_off, dt_int=job.h, **job.run_kwargs)


def _result(job, sim):
    """The ``TimeResponseData`` of :func:`simulate` from a :class:`_Job` and its :class:`SimData`."""
    import control

    st, sp, V, t, zr, idx, dto, vname = job.st, job.sp, job.V, job.t, job.zr, job.idx, job.dto, job.vname
    method, run_kwargs, lift_off, surface, info = job.method, job.run_kwargs, job.lift_off, job.surface, job.info
    vr = job.vr
    notes = []
    outputs = sim.outputs
    if method == "ivp":
        unsupported = sorted(set(run_kwargs) - _IVP_OPTIONS)
        if unsupported:
            raise check.ArgumentError(f"method: 'ivp' supports {sorted(_IVP_OPTIONS)}, not {unsupported}")
        sysn = vehicle_nlsys(st, sp, V, lift_off=lift_off, **run_kwargs)
        U = [zr, vr]
        if sp is not None and sim.old_in is not None and sim.old_in.shape[0]:
            U += [sim.old_in, np.gradient(sim.old_in, t, axis=1)]
            notes.append("ivp: the following tires' delayed Y_max of the tire ahead is taken from the fast run "
                         "(python-control has no time delay)")
        resp = control.input_output_response(sysn, t, np.vstack(U), X0=sim.states[:, 0])
        y = np.atleast_2d(resp.outputs)
        if not np.all(np.isfinite(y)):
            raise SimulationError("ivp: non-finite outputs; hint: the solver failed (see resp.message) "
                                  "- try method='fast' or check the parameters")
        outputs = {k: y[i] for i, k in enumerate(st.outputs)}
        notes.append(f"ivp: solve_ivp message: {resp.message}")
    names = list(st.outputs)
    units = {k: u for k, (_, u, _) in st.outputs.items()}
    Y = np.array([outputs[k][idx] for k in names])
    out = control.TimeResponseData(t[idx], Y, output_labels=names, issiso=False,
                                   title=f"{vname} at {V:g} mph", sysname=vname)
    out.sim = sim
    out.vehicle = vname
    out.structure = st              # the simulated structure (e.g. for linveh.comfort.point_acceleration)
    out.units = units
    out.speed_mph = V
    out.soil = sp
    out.surface_info = info
    out.road = surface              # the road input as given (C or profile(s)), e.g. for linveh.io.save_run
    out.road_input = dict(t_s=t, zr_in=zr, tire_x_in=np.asarray(st.tire_x_in, float),   # what the tires got
                          tire_y_in=np.asarray(getattr(st, "tire_y_in", np.zeros(zr.shape[0])), float))
    out.notes = notes
    out.separation_fraction = {tn: float(sim.separated[i, idx].mean()) for i, tn in enumerate(st.tires)}
    rmsd = {k: float(np.sqrt(np.mean(outputs[k][idx] ** 2))) for k in names}
    out.rms = lambda _r=rmsd: dict(_r)
    _attach_statistics(out, names, Y, dto, units)
    out.residual_profile = None
    if sp is not None:
        Vft = mph_to_ft_s(V)
        x0 = 0.0
        if not isinstance(surface, (int, float, np.floating)):
            pr = surface["left"] if isinstance(surface, dict) else \
                surface[0] if isinstance(surface, (list, tuple)) else surface
            x0 = float(getattr(pr, "x0_ft", 0.0)) + info["delay_s"] * Vft
        prof_ft = zr[0] / IN_PER_FT
        out.residual_profile = dict(
            x_ft=x0 + Vft * t, profile_ft=prof_ft, residual_ft=prof_ft - sim.residual_in[0] / IN_PER_FT,
            sinkage_in=sim.soil_sinkage_in[0], ymax_in=sim.ymax_in[0], tire=st.tires[0],
            note="profile after the 200 rad/s lag, relative to its first point; residual = "
                 "profile - Y_max (1 - P/R) (Table E-2 YRES); first tire's track")
    return out


#: ``simulate`` arguments and their defaults (the per-run and shared keys of :func:`simulate_many`).
_SIM_DEFAULTS = dict(soil=None, duration_s=25.0, discard_s=5.0, dt_out=0.01, seed=None, method="fast",
                     params=None, generator="mimic", lift_off=True, dt_int=None)


def _batch_shape(job):
    """What the members of :func:`simulate_many` must share, with how to say it."""
    st = job.st
    return dict(vehicle=((st.vehicle, tuple(st.dofs), tuple(st.tires)), f"vehicle {st.vehicle!r}"),
                duration_s=(job.dur, f"duration_s = {job.dur:g} s"), discard_s=(job.disc, f"discard_s = {job.disc:g} s"),
                dt_out=(job.dto, f"dt_out = {job.dto:g} s"), dt_int=(job.h, f"an internal step of {job.h:g} s"),
                soil=(job.sp is None, "no soil" if job.sp is None else "soil"),
                lift_off=(bool(job.lift_off), f"lift_off={bool(job.lift_off)}"),
                options=(tuple(sorted(job.run_kwargs)), f"options {sorted(job.run_kwargs) or 'none'}"))


def simulate_many(runs, **common):
    """Many :func:`simulate` runs of one vehicle layout and duration, stepped together.

    Each run is :func:`simulate` with the arguments ``{**common, **runs[i]}``: road seeds,
    speeds, roughness, parameter sets (``params``), soils or element options may differ; the
    vehicle layout, ``duration_s``, ``discard_s``, ``dt_out``, the internal step, soil or not,
    ``lift_off`` and which element options are given must not. Every run is checked before
    any is simulated; the runs are stepped in one compiled kernel call (per chunk of
    :data:`linveh.nonlinear.core.BATCH_CHUNK_BYTES`), sharing the regime matrices of runs with
    equal vehicle parameters, soil, speed and options. ``method="fast"`` only.

    Parameters
    ----------
    runs : sequence of dict
        Per-run arguments of :func:`simulate` (e.g. ``[{"seed": s} for s in range(64)]``).
    **common
        Arguments shared by every run (``vehicle``, ``speed``, ``surface``, ``soil``, ...).

    Returns
    -------
    list of control.TimeResponseData
        One per run, as :func:`simulate` returns (equal to it).

    Raises
    ------
    ValueError, TypeError
        Before any run: ``runs[i]: <argument>: ...`` for a bad or NaN argument of run i, or a
        run whose vehicle layout, duration or time step differs from run 0's (one error, named).
    SimulationError
        A run diverged (named ``runs[i]``).
    """
    if isinstance(runs, (dict, str, bytes)) or not hasattr(runs, "__iter__"):
        raise check.ArgumentTypeError(f"runs: expected a sequence of dicts of simulate() arguments, got "
                                      f"{check.fmt(runs)}")
    runs = list(runs)
    if not runs:
        raise check.ArgumentError("runs: expected at least one run")
    labels, jobs, first, structures = [], [], None, {}
    for i, r in enumerate(runs):
        lab = f"runs[{i}]"
        if not isinstance(r, dict):
            raise check.ArgumentTypeError(f"{lab}: expected a dict of simulate() arguments, got {check.fmt(r)}")
        a = {**_SIM_DEFAULTS, **common, **r}
        missing = [k for k in ("vehicle", "speed", "surface") if k not in a]
        if missing:
            raise check.ArgumentError(f"{lab}: missing {', '.join(missing)} (give them in runs[i] or as shared "
                                      f"keyword arguments)")
        if a["method"] != "fast":
            raise check.ArgumentError(f"{lab}: method: a batch runs method='fast' only, got {check.fmt(a['method'])}")
        named = ("vehicle", "speed", "surface", *_SIM_DEFAULTS)
        try:
            job = _setup(*(a[k] for k in named[:3]), *(a[k] for k in named[3:]),
                         {k: v for k, v in a.items() if k not in named}, structures)
        except check.ArgumentError as e:
            raise type(e)(f"{lab}: {e}") from None
        shape = _batch_shape(job)
        if first is None:
            first = shape
        for k, (v, say) in shape.items():
            if v != first[k][0]:
                raise check.ArgumentError(f"{lab}: {say}, but runs[0] has {first[k][1]}: the runs of a batch share "
                                          f"the vehicle layout, duration and time steps (run it in another batch)")
        labels.append(lab)
        jobs.append(job)
    for lab, job in zip(labels, jobs):
        try:
            _road(job)
        except check.ArgumentError as e:
            raise type(e)(f"{lab}: {e}") from None
    sims = run_batch([_run_arguments(j) for j in jobs], labels)
    return [_result(j, s) for j, s in zip(jobs, sims)]


def _attach_statistics(out, names, Y, dt_s, units):
    """Give a simulation result the shared statistics of :mod:`linveh.stats` per channel.

    ``out.psd(channel, nperseg=None)`` -> Welch PSD (Hamming window), (unit)²/Hz;
    ``out.apd(channel, bins=40)`` -> amplitude probability distribution with its Gaussian reference;
    ``out.constant_q_psd(channel, f_centers_hz, q=10)`` -> the seed's constant-Q analog scan (Appendix C).
    The same functions process measurements, so simulation and field data are compared alike.
    """
    fs = 1.0 / dt_s
    rows = dict(zip(names, Y))

    def _series(channel):
        if channel not in rows:
            raise check.ArgumentError(f"channel: expected one of {names}, got {channel!r}")
        return rows[channel]

    def psd(channel, nperseg=None):
        u = units.get(channel, "units")
        return stats.welch_psd(_series(channel), fs, nperseg=nperseg, units=f"({u})^2/Hz", label=channel)

    def apd(channel, bins=40):
        return stats.apd(_series(channel), bins=bins, units=units.get(channel, "units"), label=channel)

    def constant_q_psd(channel, f_centers_hz, q=10.0):
        u = units.get(channel, "units")
        return stats.constant_q_psd(_series(channel), fs, f_centers_hz, q=q, units=f"({u})^2/Hz",
                                    label=channel)

    out.psd, out.apd, out.constant_q_psd = psd, apd, constant_q_psd
