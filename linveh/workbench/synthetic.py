"""Truth generator: synthetic measurement sets from time-domain simulation with hidden causes.

:func:`make_set` writes (or returns) a :class:`linveh.io.MeasurementSet` whose data
come from **time-domain** simulation of a vehicle (any vehicle of
:func:`linveh.vehicles.get_vehicle`: a shipped name, a description file, a
:class:`~linveh.vehicles.Vehicle`; its channels, tracks, tires and shake inputs are the
vehicle's) with
:func:`linveh.nonlinear.core.run` (or, for physics core.run cannot express, the
small independent integrator :func:`integrate_trailer`) on explicit random road
profiles (:func:`linveh.terrain.random_profile`), with *hidden* causes implemented
here, physically and independently of :mod:`linveh.workbench.effects` and
:mod:`linveh.workbench.model` (which the diagnosis uses: frequency domain,
equivalent linearization). The manifest states only what a user would know
(vehicle, surfaces with their nominal C and declared soil, runs); the truth is
kept in the returned set's ``truth`` attribute and never written.

Hidden causes, any number at once (``effects={name: params, ...}``; the older
``effect=name, params={...}`` hides one):

* catalog effects (parameter names as in :mod:`linveh.workbench.effects`);
* wrong base parameters (``true_params``): the truth vehicle is
  :func:`linveh.models.structure` on :func:`linveh.models.default_params` changed
  by these values (e.g. ``{"k_tire": 1.3 * 915}``), while the manifest and the
  model know only the defaults;
* the measurement chain: a sensor low-pass and a calibration gain on the recorded
  series;
* physics outside the catalog: an asymmetric damper, a progressive spring.

How each cause is made physically:

=======================  ======================================================================
cause                    truth implementation
=======================  ======================================================================
None (null set)          the vehicle's linear model, point-contact tires, rigid ground; noise only
suspension_friction      ``core.run(susp_friction_lb=friction_lb)``: elasto-plastic Coulomb
                         element on every suspension (stick stiffness 100·k_susp, core's default)
tire_envelopment         profile replaced by its moving average over ``length_in`` (boxcar in
                         space, on the fine profile) before it reaches the tires
lane_coherence           two tracks from ``random_profile(coherence=gamma)`` (coherency γ); three or
(two or more tracks)     more: a common component, pairwise coherency γ >= 0 between every two
input_scale              profile generated with ``C_scale·C``; ``exponent_change`` Δw reshapes
                         its increments by (Ω/Ω₀)^(−Δw/2), Ω₀ = 0.2 cycles/ft, before summing
bump_stop                ``core.run(bump_stop={"gap_in", "k_lb_in"})`` (a spring beyond ±gap)
soil_compliance          ``core.run(soil=SoilParams)``: the seed's dynamic soil (consolidation
                         P = ``k_lb_in``, damping C_s = ``c_lb_s_in``, recovery R = max(R, P))
                         on every surface, also those the manifest calls rigid
hitch_coupling (a hitch) a second simulation: the seed's truck (core.run, its own random lanes of the
                         same C, same speed) gives the vertical acceleration a_h of its pintle
                         (bounce − (b + 40 in)·pitch); the trailer's measured pitch is
                         (a_cg − transfer·a_h)/180 in, the hitch-relative pitch the seed's
                         instrumentation measured (Appendix C). The hitch force on the body,
                         (I/180²)·a_h, is < 1 % (seed Appendix D) and omitted.
constant_q_processing    psd runs analysed by an emulated analog constant-Q scan: the series
                         goes through a 2nd-order band-pass (bilinear, centre pre-warped, Q =
                         ``q``) at each of 60 centre frequencies per decade; Ŝ(f_c) = mean
                         square of the output (after 3 time constants) / the filter's noise
                         bandwidth (computed from its own frequency response)
sensor_lowpass           the recorded acceleration series (every channel, or ``channels``) pass
                         an analog Butterworth low-pass of ``order`` (1–4) with −3 dB corner
                         ``corner_hz`` (``scipy.signal.butter(analog=True)`` simulated by
                         ``scipy.signal.lsim`` on the 300 Hz series, the input linear between
                         samples), as an accelerometer or anti-alias filter would, before
                         decimation and noise; also on the shake dwells (gain × |H|, phase)
channel_gain             the recorded series of ``channel`` multiplied by ``gain`` (calibration)
true_params              the truth's VehicleStructure built from the changed ParameterSet
asymmetric_damper        :func:`integrate_trailer`: damper force ``c_compression_lb_s_in``·ẋ while
(2-dof form, outside)    the suspension compresses (ẋ > 0), ``c_rebound_lb_s_in``·ẋ in rebound;
                         the seed's linear spring; lift-off as core.run
progressive_spring       :func:`integrate_trailer`: spring force k·x + ``k3_lb_in3``·x³ (x the
(2-dof form, outside)    compression about the static ride height; stiffness rising with
                         deflection, symmetric); the seed's damper (or the asymmetric one)
=======================  ======================================================================

The integrator (:func:`integrate_trailer`, fixed-step RK4 at ≤ 1/600 s on the
same road input, linear between samples) agrees with core.run on the linear
trailer (tested); it cannot be combined with core.run's switching elements
(friction, bump stop, soil), which the generator refuses.

Which causes a vehicle can carry is decided by its features, not its name
(:data:`REQUIRES`): lane_coherence needs two or more tracks; soil_compliance and a
surface's ``"soil": "seed"`` the tire data of the seed-soil derivation
(:attr:`~linveh.vehicles.Vehicle.soil_tire`); hitch_coupling a hitch
(:attr:`~linveh.vehicles.Vehicle.hitch`) and a pitch channel -- seed-specific by
nature: the towing vehicle is the seed's truck, the arm the vehicle's ``hitch_arm``
(else 180 in); the causes outside the catalog the 2-dof form that
:func:`integrate_trailer` is written for (one body over one wheel, the seed's trailer
or any vehicle of that form). A surface's soil acts under every tire (per tire where
the vehicle's soil data are per tire).

Shake runs drive, by default, one input per axle on the right-most track (the
vehicle's :attr:`~linveh.vehicles.Vehicle.shake_inputs`; the truck's ``rf, rr``, the
trailer's ``tire``), at the seed's levels and frequencies for the seed's two vehicles
(their lab tests: displacement levels for the trailer, acceleration levels for the
truck) and at the truck's for any other vehicle.

Signal chain (all causes): simulation at :data:`SIM_RATE_HZ` = 300 Hz (exact
per-regime discretization of core.run with first-order-hold inputs; profile
spacing V/300 Hz; the linear interpolation's sinc² droop of the road spectrum is
pre-compensated, see :func:`_shape_tracks`), hitch motion, the sensor chain
(low-pass, gain), the first 5 s discarded (start-up transient), anti-alias
filtering and decimation to ``fs_hz`` = 100 Hz (``scipy.signal.decimate``,
Chebyshev I order 8, zero phase), then white measurement noise of standard
deviation ``noise`` × the channel's RMS. No 200 rad/s input lag (that is the
seed's MIMIC artefact, not reality).

Surfaces: random roads of the surface's ``roughness_C_ft`` (one track per track of the
vehicle), or a measured ``profile`` (one trace for every track, or one per track, the
truck's left/right pair: the records then are
the responses to that very trace, as linearly interpolated; lane_coherence and
hitch_coupling cannot be hidden on one). A surface declared
with ``"soil"`` is simulated with core.run's *nonlinear* soil (consolidation P,
recovery R, running maximum penetration); the diagnosis linearizes it, so a set
on such a surface is not a pure null set even without a hidden effect. The
default sets use the rigid hard surface only. On it the tires never unload
(lift-off is simulated, ``lift_off=True``, but does not occur in the default
road runs); on the soft course (C = 2.32e-4 ft) the trailer's tire leaves the
ground a fraction of the time that grows with speed (``truth["records"]`` gives
it per record, with the bump stops' engaged fraction).

Runs (``runs`` argument; ids default to ``<surface>-<speed>`` etc.):

* ``{"kind": "ride", "surface": "hard", "speed_mph": 3.0}`` -- a time series;
* ``{"kind": "psd", ...}`` -- the Welch PSD (Hamming, the segment rule of
  :func:`linveh.workbench.comparison.ride_segment_length`) of such a series, or the constant-Q
  scan when that effect is hidden;
* ``{"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]}`` -- RMS over
  0.318–31.8 Hz (√∫ Welch PSD) of one record per condition and channel;
* ``{"kind": "shake", "levels": ["0.1in", "0.5in"], "inputs": [...],
  "freqs_hz": [...], "ceiling_g_peak": 0.5}`` -- sine dwells on a rigid shaker
  (one run per level and input: consecutive dwells, 3 s settling + at least 2 s /
  4 whole cycles fitted by least squares); gain = output acceleration amplitude /
  input acceleration amplitude (g), with a relative scatter ``noise``
  (log-normal) for calibration/reading errors.

Each ride/psd/rms record lasts ``duration_s`` (default 100 s): with 100 s the
lowest 1/3-octave band (0.355–0.447 Hz) has a time-bandwidth product ≈ 9
(≈ 1.4 dB sampling scatter), the 10 Hz band ≈ 230 (≈ 0.3 dB). Timing on this
2-core machine (shared, loaded): default 4-run set ≈ 3–6 s (trailer or truck),
with suspension friction ≈ 10 s (trailer) to 35 s (truck: ~15 000 stick/slip
events per 100 s record in core.run); the integrator ≈ 2 s per 100 s record;
shorten ``duration_s`` for quick sets.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from scipy import signal

from linveh import models
from linveh.units import G_IN_S2, IN_PER_FT, mph_to_ft_s
from linveh.vehicles import get_vehicle
from linveh.terrain import random_profile
from linveh.terrain.input_spectrum import _as_pair
from linveh.nonlinear import soil as soil_mod
from linveh.nonlinear.core import run
from linveh.shake.result import ShakeResult
from linveh.shake.sequence import parse_level
from linveh.io import MeasurementSet, PsdData, RideData, RmsData, Run, Surface
from linveh.workbench.comparison import ride_segment_length
from linveh.stats import band_rms, welch_psd
from linveh._validate import ArgumentError

__all__ = ["make_set", "default_runs", "EFFECTS", "CATALOG_EFFECTS", "OUTSIDE_CATALOG", "DEFAULT_PARAMS",
           "REQUIRES", "SIM_RATE_HZ", "OMEGA0_CYC_FT", "constant_q_scan", "integrate_trailer",
           "default_shake_inputs"]

#: Hidden causes that are effects of the workbench's catalog (same names and parameters).
CATALOG_EFFECTS = ("suspension_friction", "tire_envelopment", "lane_coherence", "input_scale", "bump_stop",
                   "soil_compliance", "hitch_coupling", "constant_q_processing", "sensor_lowpass",
                   "channel_gain")
#: Hidden physics no catalog effect models (the trailer, through :func:`integrate_trailer`).
OUTSIDE_CATALOG = ("asymmetric_damper", "progressive_spring")
#: Causes the generator can hide (None = the null set).
EFFECTS = (None,) + CATALOG_EFFECTS + OUTSIDE_CATALOG
#: Default parameter values of each hidden cause (units as the names say; ``channel``/``channels``
#: name output channels: None = every channel).
DEFAULT_PARAMS = {
    None: {},
    "suspension_friction": {"friction_lb": 40.0},
    "tire_envelopment": {"length_in": 8.0},
    "lane_coherence": {"gamma": 0.6},
    "input_scale": {"C_scale": 2.0, "exponent_change": 0.0},
    "bump_stop": {"gap_in": 0.3, "k_lb_in": 2000.0},
    "soil_compliance": {"k_lb_in": 715.0, "c_lb_s_in": 29.0},
    "hitch_coupling": {"transfer": 1.0},
    "constant_q_processing": {"q": 10.0},
    "sensor_lowpass": {"corner_hz": 8.0, "order": 2, "channels": None},
    "channel_gain": {"gain": 1.25, "channel": "bounce"},
    "asymmetric_damper": {"c_compression_lb_s_in": 8.0, "c_rebound_lb_s_in": 24.0},
    "progressive_spring": {"k3_lb_in3": 2000.0},
}


def _two_dof(v, struct):
    """Whether ``struct`` has the 2-dof form :func:`integrate_trailer` is written for."""
    S, T, M = (np.atleast_2d(np.asarray(a, float)) for a in (struct.S, struct.T, struct.M))
    return (tuple(struct.dofs) == ("z_b", "z_w") and S.shape == (1, 2) and np.allclose(S, [[-1.0, 1.0]])
            and T.shape == (1, 2) and np.allclose(T, [[0.0, 1.0]]) and M[0, 1] == 0 and M[1, 0] == 0)


#: What a hidden cause needs of the vehicle (any other cause: nothing): name -> (test of
#: (Vehicle, structure), what it needs).
REQUIRES = {
    "lane_coherence": (lambda v, s: v.n_tracks >= 2, "two or more tracks"),
    "soil_compliance": (lambda v, s: v.soil_tire is not None,
                        "the tire data of the seed-soil derivation (the description's [soil] table)"),
    "hitch_coupling": (lambda v, s: bool(v.hitch) and "pitch" in v.channels,
                       "a hitch ([features] hitch = true) and a pitch channel"),
    "asymmetric_damper": (_two_dof, "the 2-dof form of integrate_trailer (dofs z_b, z_w; one suspension, "
                                    "one tire)"),
    "progressive_spring": (_two_dof, "the 2-dof form of integrate_trailer (dofs z_b, z_w; one suspension, "
                                     "one tire)"),
}
#: core.run's switching elements, which the independent integrator does not have.
_CORE_ONLY = ("suspension_friction", "bump_stop", "soil_compliance")
#: Simulation rate of road runs (Hz).
SIM_RATE_HZ = 300.0
#: Simulation rate of shake dwells (Hz).
SHAKE_RATE_HZ = 400.0
#: Reference wavenumber of ``exponent_change`` (cycles/ft).
OMEGA0_CYC_FT = 0.2
#: Distance of the truck's pintle behind its rear axle (in).
PINTLE_BEHIND_REAR_AXLE_IN = 40.0
#: Trailer: c.g. to hitch (in), for a vehicle with a hitch but no ``hitch_arm`` parameter.
TRAILER_ARM_IN = 180.0
#: Largest internal step of :func:`integrate_trailer` (s).
INTEGRATOR_STEP_S = 1.0 / 600.0
_SETTLE_S = 5.0
#: Road margin before the first tire and after the last sample (ft): > half the longest footprint (36 in).
_MARGIN_FT = 4.0
_BAND_HZ = (0.318, 31.8)
#: Default shake frequencies (Hz) and levels: the seed's two vehicles' lab conventions (the trailer
#: driven in displacement, the truck in acceleration), keyed by the vehicles' names; any other vehicle
#: takes the truck's ("acceleration").
_SEED_SHAKE = {"trailer": ((0.7, 1.0, 1.4, 1.8, 2.2, 2.8, 3.6, 4.5, 5.6, 7.0, 8.5, 10.0, 12.5, 15.0),
                           ("0.1in", "0.5in")),
               "truck": ((0.7, 1.0, 1.4, 1.8, 2.2, 2.8, 3.6, 4.5, 5.6, 7.0, 8.0, 10.0, 12.5, 15.0),
                         ("0.1g", "0.3g"))}
_OTHER_SHAKE = "truck"


def _shake_defaults(v):
    """(frequencies, levels) of a vehicle's default shake runs (see :data:`_SEED_SHAKE`)."""
    for name, dflt in _SEED_SHAKE.items():
        if get_vehicle(name).key == v.key and name == v.name:
            return dflt
    return _SEED_SHAKE[_OTHER_SHAKE]


def default_shake_inputs(vehicle, struct=None):
    """The default shake inputs of a vehicle: one per axle, the tire on the right-most track.

    Parameters
    ----------
    vehicle : anything :func:`linveh.vehicles.get_vehicle` takes
    struct : VehicleStructure, optional
        Its structure (default ``vehicle.structure()``).

    Returns
    -------
    tuple of str
        Shake-CSV input names, front axle first (truck ``("rf", "rr")``, trailer ``("tire",)``).
    """
    v = get_vehicle(vehicle)
    s = struct if struct is not None else v.structure()
    tire_input = {t: i for i, t in v.shake_input_tire.items()}
    track_rank = {t: k for k, t in enumerate(v.tracks)}
    x = np.asarray(s.tire_x_in, float)
    out = []
    for xa in sorted({round(float(a), 6) for a in x}):
        on_axle = [t for t, xt in zip(s.tires, x) if round(float(xt), 6) == xa and t in tire_input]
        if on_axle:
            out.append(tire_input[max(on_axle, key=lambda t: track_rank.get(v.tire_track.get(t), -1))])
    return tuple(out)


def default_runs(vehicle):
    """The default runs of a synthetic set: ride hard 3 mph, psd hard 6 mph, rms (hard 3, 6), shake.

    Returns
    -------
    list of dict
    """
    return [{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
            {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
            {"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]},
            {"kind": "shake"}]


# ----------------------------------------------------------------------------- road
def _shape_tracks(zs, spacing_ft, dw):
    """Reshape the increments of random-walk tracks in wavenumber and sum them again.

    Two gains, applied to the white increments by circular FFT filtering (they are
    stationary, so this is exact up to the record's circularity):

    * 1/sinc(Ω·Δ) (normalized sinc, Δ = spacing): the simulation interpolates the
      heights linearly between samples, which multiplies the spectrum by sinc²(Ω·Δ)
      (−0.45 dB at 35 Hz for 200 samples/s); the pre-emphasis makes the
      piecewise-linear road's spectrum C·Ω⁻² up to the Nyquist wavenumber;
    * (Ω/Ω₀)^(−Δw/2) for ``exponent_change`` Δw (input_scale), unity at Ω₀.

    The same linear filter acts on both tracks, so their coherency is kept.
    """
    out = []
    for z in zs:
        d = np.diff(z)
        n = d.size
        om = np.fft.rfftfreq(n, d=spacing_ft)
        g = 1.0 / np.sinc(om * spacing_ft)
        if dw:
            g[1:] *= (om[1:] / OMEGA0_CYC_FT) ** (-dw / 2.0)
        g[0] = 0.0 if dw else 1.0
        d = np.fft.irfft(np.fft.rfft(d) * g, n)
        out.append(np.concatenate([[0.0], np.cumsum(d)]))
    return out


def _tracks(vehicle, C_ft, length_ft, spacing_ft, rng, eff):
    """Road tracks (ft) after the hidden road effects ``eff``: x (ft) and a list of heights, one per track
    of the vehicle (in its track order, left-most first)."""
    sc = eff.get("input_scale", {})
    C = C_ft * sc.get("C_scale", 1.0)
    dw = sc.get("exponent_change", 0.0)
    ntrack = get_vehicle(vehicle).n_tracks
    gamma = eff["lane_coherence"]["gamma"] if "lane_coherence" in eff else 0.0
    if ntrack <= 2:
        prof = random_profile(C, length_ft, spacing_ft, seed=rng, coherence=gamma if ntrack == 2 else None)
        profs = [np.asarray(q.z_ft, float) for q in (list(prof) if ntrack == 2 else [prof])]
        x = np.asarray((prof[0] if ntrack == 2 else prof).x_ft, float)
    else:
        x, profs = _many_tracks(C, length_ft, spacing_ft, rng, gamma, ntrack)
    zs = _shape_tracks(profs, spacing_ft, dw)
    return x, _envelop(x, zs, spacing_ft, eff)


def _many_tracks(C_ft, length_ft, spacing_ft, rng, gamma, ntrack):
    """Three or more random tracks with pairwise coherency γ >= 0: increments √γ·c + √(1 − γ)·e_k
    of a common white sequence c and independent e_k, the walk of :func:`linveh.terrain.random_profile`."""
    if gamma < 0:
        raise ValueError(f"params: lane_coherence.gamma must be >= 0 for a vehicle of {ntrack} tracks (a "
                         f"negative coherency between every two of three or more tracks is not a valid "
                         f"spectrum), got {gamma!r}")
    base = random_profile(C_ft, length_ft, spacing_ft, seed=rng)         # the spacing and length checks
    x = np.asarray(base.x_ft, float)
    n = x.size
    sigma = math.pi * math.sqrt(2.0 * C_ft * spacing_ft)
    common = np.diff(np.asarray(base.z_ft, float)) / sigma
    zs = []
    for _ in range(ntrack):
        e = math.sqrt(gamma) * common + math.sqrt(1.0 - gamma) * rng.standard_normal(n - 1)
        zs.append(np.concatenate([[0.0], np.cumsum(sigma * e)]))
    return x, zs


def _envelop(x, zs, spacing_ft, eff):
    """The tire_envelopment truth: each track replaced by its moving average over the footprint."""
    if "tire_envelopment" not in eff or not eff["tire_envelopment"]["length_in"] > 0:
        return zs
    # exact moving average of the piecewise-linear profile over the footprint L,
    # centred on the contact point: (Z(x + L/2) - Z(x - L/2)) / L, Z = ∫ z dx
    L = eff["tire_envelopment"]["length_in"] / IN_PER_FT
    out = []
    for z in zs:
        Z = np.concatenate([[0.0], np.cumsum(0.5 * (z[1:] + z[:-1]) * spacing_ft)])
        out.append((np.interp(x + L / 2, x, Z) - np.interp(x - L / 2, x, Z)) / L)
    return out


def _profile_tracks(vehicle, profile, length_ft, spacing_ft, eff, name):
    """Tracks (ft) from a measured profile: its linear interpolation sampled every ``spacing_ft``.

    The same piecewise-linear profile that :func:`linveh.simulate` drives over (and whose
    spectrum :class:`linveh.terrain.ProfileSpectrum` gives the model), with the simulation's
    own interpolation droop pre-compensated as for random roads; then the hidden road effects:
    input_scale (heights × √C_scale, increments reshaped by exponent_change) and
    tire_envelopment. lane_coherence cannot be hidden in a measured pair.
    """
    if "lane_coherence" in eff:
        raise ValueError(f"effect: lane_coherence needs random surfaces; surface {name!r} is a measured profile")
    v = get_vehicle(vehicle)
    if isinstance(profile, dict):
        missing = [t for t in v.tracks if t not in profile]
        if missing:
            raise ValueError(f"surfaces: {name!r}: no profile of track(s) {missing} (the {v.name}'s tracks are "
                             f"{list(v.tracks)})")
        prs = tuple(profile[t] for t in v.tracks)
    elif isinstance(profile, (tuple, list)) and len(profile) > 2:
        prs = tuple(profile)
    else:
        prs = _as_pair(profile)
    if v.n_tracks > 1 and len(prs) == 1:
        prs = prs * v.n_tracks
    if len(prs) != v.n_tracks:
        raise ValueError(f"surfaces: {name!r}: the {v.name} runs on {v.n_tracks} track(s) "
                         f"({', '.join(v.tracks)}), got {len(prs)} profiles")
    avail = min(pr.length_ft for pr in prs)
    if length_ft > avail:
        raise ValueError(f"surfaces: {name!r}: the profile covers {avail:g} ft but the run needs {length_ft:.1f} ft "
                         f"(duration_s + {_SETTLE_S:g} s settling at the run's speed, the wheelbase and "
                         f"{_MARGIN_FT:g} ft margins); shorten duration_s")
    x = prs[0].x0_ft + spacing_ft * np.arange(int(length_ft / spacing_ft) + 1)
    zs = [np.interp(x, pr.x_ft, np.asarray(pr.z_ft, float)) for pr in prs]
    sc = eff.get("input_scale", {})
    if sc:
        zs = [z * math.sqrt(sc["C_scale"]) for z in zs]
    zs = _shape_tracks(zs, spacing_ft, sc.get("exponent_change", 0.0))
    return x, _envelop(x, zs, spacing_ft, eff)


def _tire_track(z, start, n):
    """Heights z sampled at positions ``start + k`` (k = 0..n-1) in units of the spacing.

    A fractional start is a band-limited (FFT phase) shift of the increments: a
    linear interpolation between samples would low-pass the road (a half-sample
    offset costs −1.1 dB at 31.6 Hz at 200 samples/s).
    """
    m = int(math.floor(start))
    frac = start - m
    if frac > 1e-9:
        d = np.diff(z)
        k = np.fft.rfftfreq(d.size)
        d = np.fft.irfft(np.fft.rfft(d) * np.exp(2j * math.pi * k * frac), d.size)
        z = np.concatenate([[0.0], np.cumsum(d)])
    if m + n > z.size:
        raise ValueError(f"internal: track of {z.size} samples too short for {m} + {n}")
    return z[m:m + n]


def _seed_soil(vehicle):
    """The seed soil under the vehicle's tires (SoilParams, or one per tire where its data are per tire)."""
    v = get_vehicle(vehicle)
    if v.soil_tire is None:
        raise ValueError(f"surfaces: a soil of the seed's kind needs the tire data of the seed-soil derivation; the "
                         f"{v.name} has none (its description's [soil] table); declare no soil")
    fn = getattr(soil_mod, "seed_soil", None)
    return fn(v) if fn is not None else soil_mod.SoilParams.from_seed(v)


def _each_tire(soil, fn):
    """``fn`` applied to a SoilParams, or to each tire's of a per-tire soil."""
    per = getattr(soil, "soils", None)
    if per is not None:
        return type(soil)({t: fn(x) for t, x in per.items()})
    return fn(soil)


def _soil_params(vehicle, surface_soil, eff):
    if "soil_compliance" in eff:
        p = eff["soil_compliance"]
        return _each_tire(_seed_soil(vehicle), lambda base: base.replace(
            P=float(p["k_lb_in"]), c_s=float(p["c_lb_s_in"]), R=max(base.R, float(p["k_lb_in"]))))
    if surface_soil is None:
        return None
    base = _seed_soil(vehicle)
    if surface_soil == "seed":
        return base
    ch = {}
    for key, names in (("P", ("k_lb_in", "consolidation_lb_in", "P_lb_in", "P")),
                       ("c_s", ("c_lb_s_in", "damping_lb_s_in", "C_s_lb_s_in", "C_s")),
                       ("m_e", ("m_e_lb_s2_in", "effective_mass_lb_s2_in", "m_e")),
                       ("R", ("R_lb_in", "recovery_lb_in", "R"))):
        for nm in names:
            if nm in surface_soil:
                ch[key] = float(surface_soil[nm])

    def custom(b):
        s = b.replace(**ch)
        return s.replace(R=max(s.R, s.P))
    return _each_tire(base, custom)


# ----------------------------------------------------------------------------- simulation
def _run_options(eff):
    """Keyword arguments of core.run for the hidden switching elements."""
    kw = {}
    if "suspension_friction" in eff:
        kw["susp_friction_lb"] = float(eff["suspension_friction"]["friction_lb"])
    if "bump_stop" in eff:
        kw["bump_stop"] = {"gap_in": float(eff["bump_stop"]["gap_in"]), "k_lb_in": float(eff["bump_stop"]["k_lb_in"])}
    return kw


def integrate_trailer(struct, t_s, zr_in, vr_in, *, c_compression_lb_s_in=None, c_rebound_lb_s_in=None,
                      k3_lb_in3=0.0, lift_off=True, max_step_s=INTEGRATOR_STEP_S):
    """Independent time-domain integrator of the 2-DOF trailer with a nonlinear suspension.

    Equations of motion about static equilibrium (``linveh.models`` conventions: up
    positive; suspension compression x = z_w − z_b, its rate ẋ)::

        m_b z̈_b =  f_s
        m_w z̈_w = −f_s + f_t
        f_s = k·x + k3·x³ + c(ẋ)·ẋ,   c = c_compression (ẋ > 0), c_rebound (ẋ ≤ 0)
        f_t = max(k_t (z_r − z_w) + c_t (ż_r − ż_w), −W)     (lift-off: total force W + f_t ≥ 0)

    Fixed-step classical Runge–Kutta (RK4), the sample spacing split into equal
    steps ≤ ``max_step_s``; road elevation and rate linear between samples (the
    input convention of :func:`linveh.nonlinear.core.run`). With k3 = 0 and
    c_compression = c_rebound = c_susp it integrates the linear trailer that
    core.run discretizes exactly (agreement tested). Written in plain floats so that
    it shares no code with core.run or the workbench.

    Parameters
    ----------
    struct : linveh.models.VehicleStructure
        The trailer (dofs z_b, z_w; one suspension, one tire): masses lb·s²/in,
        k_susp lb/in, c_susp lb·s/in, k_tire lb/in, c_tire lb·s/in, static tire load lb.
    t_s : (nt,) array
        Uniform sample times (s).
    zr_in, vr_in : (1, nt) arrays
        Road elevation under the tire (in) and its rate (in/s).
    c_compression_lb_s_in, c_rebound_lb_s_in : float, optional
        Damping in compression and in rebound (lb·s/in); default ``struct.c_susp``.
    k3_lb_in3 : float
        Cubic spring coefficient (lb/in³), ≥ 0: a progressive spring.
    lift_off : bool
        Limit the tire force to compression.
    max_step_s : float
        Largest internal step (s).

    Returns
    -------
    types.SimpleNamespace
        ``t_s``, ``outputs`` (channel -> (nt,) array in the structure's output units:
        bounce, wheel g; pitch rad/s²), ``q``, ``qd``, ``qdd`` ((2, nt): in, in/s, in/s²),
        ``susp_defl_in`` and ``susp_rate_in_s`` ((1, nt)), ``damper_force_lb`` and
        ``spring_force_lb`` ((1, nt), lb), ``tire_force_lb`` ((1, nt), total, lb),
        ``separated`` ((1, nt) bool) and ``separation_fraction`` ((1,)).
    """
    M = np.asarray(struct.M, float)
    S = np.atleast_2d(np.asarray(struct.S, float))
    T = np.atleast_2d(np.asarray(struct.T, float))
    if (tuple(struct.dofs) != ("z_b", "z_w") or not np.allclose(S, [[-1.0, 1.0]]) or not np.allclose(T, [[0.0, 1.0]])
            or abs(M[0, 1]) > 0 or abs(M[1, 0]) > 0):
        raise ValueError("struct: integrate_trailer needs the 2-DOF trailer (dofs z_b, z_w, one suspension and one "
                         "tire, diagonal mass matrix)")
    t = np.asarray(t_s, float)
    zr_a = np.atleast_2d(np.asarray(zr_in, float))
    vr_a = np.atleast_2d(np.asarray(vr_in, float))
    if t.ndim != 1 or t.size < 2 or zr_a.shape != (1, t.size) or vr_a.shape != (1, t.size):
        raise ValueError(f"zr_in, vr_in: expected shape (1, {t.size}) matching t_s, got {zr_a.shape}, {vr_a.shape}")
    if not (np.all(np.isfinite(zr_a)) and np.all(np.isfinite(vr_a))):
        raise ValueError("zr_in, vr_in: NaN or infinite input")
    dt = float(t[1] - t[0])
    if not (dt > 0 and np.allclose(np.diff(t), dt, rtol=1e-9, atol=0.0)):
        raise ValueError("t_s: expected uniform, increasing sample times (s)")
    mb, mw = float(M[0, 0]), float(M[1, 1])
    k, c0 = float(struct.k_susp[0]), float(struct.c_susp[0])
    kt, ct = float(struct.k_tire[0]), float(struct.c_tire[0])
    W = float(struct.static_tire_load_lb[0])
    cc = c0 if c_compression_lb_s_in is None else float(c_compression_lb_s_in)
    cr = c0 if c_rebound_lb_s_in is None else float(c_rebound_lb_s_in)
    k3 = float(k3_lb_in3)
    for name, v in (("c_compression_lb_s_in", cc), ("c_rebound_lb_s_in", cr), ("k3_lb_in3", k3)):
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"{name}: expected a finite value >= 0, got {v!r}")
    nsub = max(int(math.ceil(dt / float(max_step_s) - 1e-9)), 1)
    return _rk4_trailer(struct, t, zr_a, vr_a, mb, mw, k, k3, cc, cr, kt, ct, W, lift_off, nsub)


def _rk4_trailer(struct, t, zr_a, vr_a, mb, mw, k, k3, cc, cr, kt, ct, W, lift_off, nsub):
    """The RK4 loop of :func:`integrate_trailer`; refines the step where a progressive spring stiffens.

    Accuracy rule: ω_max·h ≤ 0.15 with ω_max the wheel-hop frequency at the largest tangent
    stiffness reached, k + 3·k3·max x² (RK4's relative phase error per step is ≈ (ωh)⁵/120).
    """
    dt = float(t[1] - t[0])
    h = dt / nsub
    floor = -W if lift_off else -math.inf

    def acc(zb, zw, vb, vw, zr, vr):
        x = zw - zb
        xd = vw - vb
        fs = k * x + k3 * x * x * x + (cc if xd > 0.0 else cr) * xd
        ft = kt * (zr - zw) + ct * (vr - vw)
        if ft < floor:
            ft = floor
        return fs / mb, (ft - fs) / mw

    zr = zr_a[0].tolist()
    vr = vr_a[0].tolist()
    n = t.size
    Q = np.empty((4, n))
    zb = zw = zr[0]                    # static equilibrium on the first input sample (as core.run)
    vb = vw = 0.0
    for i in range(n):
        Q[0, i], Q[1, i], Q[2, i], Q[3, i] = zb, zw, vb, vw
        if i == n - 1:
            break
        z0, dz = zr[i], zr[i + 1] - zr[i]
        v0, dv = vr[i], vr[i + 1] - vr[i]
        for j in range(nsub):
            s0, s1 = j / nsub, (j + 0.5) / nsub
            s2 = (j + 1) / nsub
            za, va = z0 + dz * s0, v0 + dv * s0
            zm, vm = z0 + dz * s1, v0 + dv * s1
            ze, ve = z0 + dz * s2, v0 + dv * s2
            a1b, a1w = acc(zb, zw, vb, vw, za, va)
            a2b, a2w = acc(zb + 0.5 * h * vb, zw + 0.5 * h * vw, vb + 0.5 * h * a1b, vw + 0.5 * h * a1w, zm, vm)
            v2b, v2w = vb + 0.5 * h * a1b, vw + 0.5 * h * a1w
            v3b, v3w = vb + 0.5 * h * a2b, vw + 0.5 * h * a2w
            a3b, a3w = acc(zb + 0.5 * h * v2b, zw + 0.5 * h * v2w, v3b, v3w, zm, vm)
            v4b, v4w = vb + h * a3b, vw + h * a3w
            a4b, a4w = acc(zb + h * v3b, zw + h * v3w, v4b, v4w, ze, ve)
            zb += h / 6.0 * (vb + 2 * v2b + 2 * v3b + v4b)
            zw += h / 6.0 * (vw + 2 * v2w + 2 * v3w + v4w)
            vb += h / 6.0 * (a1b + 2 * a2b + 2 * a3b + a4b)
            vw += h / 6.0 * (a1w + 2 * a2w + 2 * a3w + a4w)
        if not (abs(zb) < 1e6 and abs(zw) < 1e6):
            if nsub < 1024:                  # too coarse for a stiffened spring: refine the step
                return _rk4_trailer(struct, t, zr_a, vr_a, mb, mw, k, k3, cc, cr, kt, ct, W, lift_off, 4 * nsub)
            raise ValueError(f"integrate_trailer: the state diverged at t = {t[i + 1]:.3f} s (check the parameters)")
    zb_, zw_, vb_, vw_ = Q
    x, xd = zw_ - zb_, vw_ - vb_
    k_tan = k + 3.0 * k3 * float(np.max(x * x))
    w_max = math.sqrt((k_tan + kt) / mw + k_tan / mb)
    if w_max * h > 0.15:
        return _rk4_trailer(struct, t, zr_a, vr_a, mb, mw, k, k3, cc, cr, kt, ct, W, lift_off,
                            int(math.ceil(nsub * w_max * h / 0.15)))
    f_damp = np.where(xd > 0.0, cc, cr) * xd
    f_spring = k * x + k3 * x ** 3
    fs = f_spring + f_damp
    ft_free = kt * (zr_a[0] - zw_) + ct * (vr_a[0] - vw_)
    sep = (ft_free < -W) if lift_off else np.zeros(n, bool)
    ft = np.maximum(ft_free, floor)
    qdd = np.vstack([fs / mb, (ft - fs) / mw])
    outputs = {}
    for name, (row, unit, scale) in struct.outputs.items():
        row = np.asarray(row, float)
        if row.size == 2 and unit in ("g", "rad/s^2"):
            outputs[name] = scale * (row @ qdd)
    return SimpleNamespace(t_s=t, outputs=outputs, q=Q[:2].copy(), qd=Q[2:].copy(), qdd=qdd,
                           susp_defl_in=x[None], susp_rate_in_s=xd[None], damper_force_lb=f_damp[None],
                           spring_force_lb=f_spring[None], tire_force_lb=(W + ft)[None], separated=sep[None],
                           separation_fraction=np.array([sep.mean()]))


def _simulate(struct, t, zr, vr, eff, *, soil, lift_off, dt_int, speed_mph=None):
    """One simulation of the truth: core.run, or :func:`integrate_trailer` for physics outside the catalog."""
    if any(e in eff for e in OUTSIDE_CATALOG):
        ad = eff.get("asymmetric_damper", {})
        return integrate_trailer(struct, t, zr, vr, c_compression_lb_s_in=ad.get("c_compression_lb_s_in"),
                                 c_rebound_lb_s_in=ad.get("c_rebound_lb_s_in"),
                                 k3_lb_in3=eff.get("progressive_spring", {}).get("k3_lb_in3", 0.0), lift_off=lift_off)
    kw = {"speed_mph": speed_mph} if speed_mph is not None else {}
    return run(struct, t, zr, vr, soil=soil, lift_off=lift_off, dt_int=dt_int, **kw, **_run_options(eff))


def _simulate_road(vehicle, struct, C_ft, soil, speed_mph, duration_s, rng, eff, lift_off,
                   track_effect=True, profile=None, name=""):
    """Simulate one road run; returns (outputs dict at SIM_RATE_HZ including settling, sim, k0).

    ``C_ft``: a random road of that roughness; or ``profile`` (C_ft None): the measured trace(s).
    ``k0`` is the index of the first sample after the settling time.
    """
    V = mph_to_ft_s(speed_mph)
    fs = SIM_RATE_HZ
    ds = V / fs
    T = duration_s + _SETTLE_S
    tire_x_ft = np.asarray(struct.tire_x_in, float) / IN_PER_FT
    margin = _MARGIN_FT          # fixed, so that every effect sees the same random numbers
    length = V * T + tire_x_ft.max() + 2 * margin
    road_eff = eff if track_effect else {}
    if profile is not None:
        x, zs = _profile_tracks(vehicle, profile, length, ds, road_eff, name)
    else:
        x, zs = _tracks(vehicle, C_ft, length, ds, rng, road_eff)
    n = int(round(T * fs)) + 1
    t = np.arange(n) / fs
    v = get_vehicle(vehicle)
    rank = {tr: k for k, tr in enumerate(v.tracks)}
    track = np.array([rank[v.tire_track[tire]] for tire in struct.tires], int) if len(zs) > 1 \
        else np.zeros(tire_x_ft.size, int)
    zr = np.empty((tire_x_ft.size, n))
    for i in range(tire_x_ft.size):
        zr[i] = _tire_track(zs[track[i]], (margin + tire_x_ft.max() - tire_x_ft[i]) / ds, n) * IN_PER_FT
    zr -= zr[:, :1]
    vr = np.gradient(zr, 1.0 / fs, axis=1)
    sim = _simulate(struct, t, zr, vr, eff, soil=soil, lift_off=lift_off, dt_int=1.0 / fs, speed_mph=speed_mph)
    k0 = int(round(_SETTLE_S * fs))
    return {c: np.asarray(v, float) for c, v in sim.outputs.items()}, sim, k0


def _hitch_acc(struct_truck, C_ft, soil_truck, speed_mph, duration_s, rng):
    """Vertical acceleration (in/s²) of the towing truck's pintle, from its own simulation (with settling)."""
    _, sim, _ = _simulate_road("truck", struct_truck, C_ft, soil_truck, speed_mph, duration_s, rng, {}, True)
    b = float(struct_truck.params.value("b")) if "b" in struct_truck.params else 48.7
    dofs = list(struct_truck.dofs)
    return sim.qdd[dofs.index("z_b")] - (b + PINTLE_BEHIND_REAR_AXLE_IN) * sim.qdd[dofs.index("theta_b")]


def _sensor_chain(out, fs_hz, eff):
    """The measurement chain on the recorded series (dict channel -> samples at ``fs_hz``)."""
    lp, gn = eff.get("sensor_lowpass"), eff.get("channel_gain")
    if lp is None and gn is None:
        return out
    out = dict(out)
    if lp is not None:
        b, a = signal.butter(int(lp["order"]), 2 * math.pi * float(lp["corner_hz"]), btype="low", analog=True)
        for c in (lp["channels"] or list(out)):
            if c in out:
                x = np.asarray(out[c], float)
                t = np.arange(x.size) / fs_hz
                _, y, _ = signal.lsim((b, a), x, t)
                out[c] = np.asarray(y, float)
    if gn is not None and gn["channel"] in out:
        out[gn["channel"]] = float(gn["gain"]) * np.asarray(out[gn["channel"]], float)
    return out


def _decimate(x, q):
    return signal.decimate(x, q, ftype="iir", zero_phase=True)


def _record_stats(sim, k0, eff):
    """What the truth did during a record (after settling): lift-off, bump-stop contact, deflection."""
    x = np.atleast_2d(np.asarray(sim.susp_defl_in, float))[:, k0:]
    st = {"separation_fraction": float(np.max(np.asarray(sim.separated, bool)[:, k0:].mean(axis=1))),
          "susp_rms_in": [float(v) for v in x.std(axis=1)]}
    if "bump_stop" in eff:
        st["bump_engaged_fraction"] = float(np.max((np.abs(x) > eff["bump_stop"]["gap_in"]).mean(axis=1)))
    return st


def _record(vehicle, struct, surf, speed_mph, duration_s, rng, eff, noise, fs_hz, lift_off, ctx):
    """One measured record: (dict channel -> samples at fs_hz (seed units), noisy; stats dict)."""
    soil = _soil_params(vehicle, surf.get("soil"), eff)
    out, sim, k0 = _simulate_road(vehicle, struct, surf.get("roughness_C_ft"), soil, speed_mph, duration_s, rng,
                                  eff, lift_off, profile=surf.get("profile"), name=surf.get("_name", ""))
    if "hitch_coupling" in eff:
        soil_t = _soil_params("truck", surf.get("soil"), {}) if surf.get("soil") is not None else None
        a_h = _hitch_acc(ctx["truck_struct"](), surf["roughness_C_ft"], soil_t, speed_mph, duration_s, rng)
        m = min(a_h.size, out["pitch"].size)
        arm = float(struct.params.value("hitch_arm")) if "hitch_arm" in struct.params else TRAILER_ARM_IN
        out["pitch"] = out["pitch"][:m] - eff["hitch_coupling"]["transfer"] * a_h[:m] / arm
        out = {c: v[:m] for c, v in out.items()}
    out = _sensor_chain(out, SIM_RATE_HZ, eff)
    q = int(round(SIM_RATE_HZ / fs_hz))
    rec = {}
    for c in get_vehicle(vehicle).channels:
        if c in out:
            y = out[c][k0:]
            y = _decimate(y, q) if q > 1 else y
            n_keep = int(round(duration_s * fs_hz))
            y = y[:n_keep]
            rec[c] = y + noise * np.std(y) * rng.standard_normal(y.size)
    return rec, _record_stats(sim, k0, eff)


# ----------------------------------------------------------------------------- constant-Q scan
def constant_q_scan(x, fs_hz, q=10.0, f_hz=None, settle_tau=3.0):
    """Emulated analog constant-Q analyser: PSD estimates at centre frequencies.

    Parameters
    ----------
    x : array_like
        Samples (unit u).
    fs_hz : float
        Sampling rate (Hz).
    q : float
        Quality factor (seed: 10).
    f_hz : array_like, optional
        Centre frequencies (Hz), < fs/2. Default 60 per decade from 0.3 to 40 Hz
        (capped at 0.45 fs).
    settle_tau : float
        Leading output discarded, in filter time constants Q/(π f_c), capped at
        a third of the record.

    Returns
    -------
    f_hz, psd : ndarray
        Centre frequencies (Hz) and PSD estimates (u²/Hz): mean square of the
        band-pass output over the filter's noise bandwidth ∫|H|² df.
    """
    from scipy.signal import lfilter, freqz
    x = np.asarray(x, float) - np.mean(x)
    if f_hz is None:
        f_hz = np.geomspace(0.3, min(40.0, 0.45 * fs_hz), int(round(60 * math.log10(min(40.0, 0.45 * fs_hz) / 0.3))) + 1)
    f_hz = np.asarray(f_hz, float)
    out = np.empty(f_hz.size)
    wgrid = np.linspace(0, math.pi, 16385)
    for i, fc in enumerate(f_hz):
        # RBJ band-pass (0 dB peak) at the pre-warped centre
        w0 = 2 * math.pi * fc / fs_hz
        alpha = math.sin(w0) / (2 * q)
        b = np.array([alpha, 0.0, -alpha])
        a = np.array([1 + alpha, -2 * math.cos(w0), 1 - alpha])
        y = lfilter(b, a, x)
        tau = q / (math.pi * fc)
        k0 = min(int(settle_tau * tau * fs_hz), x.size // 3)
        _, h = freqz(b, a, worN=wgrid)
        nbw = np.trapezoid(np.abs(h) ** 2, wgrid * fs_hz / (2 * math.pi))
        out[i] = np.mean(y[k0:] ** 2) / nbw
    return f_hz, out


# ----------------------------------------------------------------------------- shake
def _shake(vehicle, struct, spec, rng, eff, noise, lift_off):
    v = get_vehicle(vehicle)
    dflt_freqs, dflt_levels = _shake_defaults(v)
    ceiling = float(spec.get("ceiling_g_peak", 0.5))
    levels = [parse_level(lv, ceiling_g_peak=ceiling) for lv in spec.get("levels", dflt_levels)]
    inputs = list(spec.get("inputs", default_shake_inputs(v, struct)))
    bad = [i for i in inputs if i not in v.shake_input_tire]
    if bad:
        raise ValueError(f"runs: shake inputs {bad} are not inputs of the {v.name}; expected any of "
                         f"{', '.join(v.shake_inputs)}")
    freqs = np.asarray(spec.get("freqs_hz", dflt_freqs), float)
    fs = SHAKE_RATE_HZ
    if freqs.max() > fs / 16:
        raise ValueError(f"freqs_hz: at most {fs / 16:g} Hz (16 samples per cycle at {fs:g} Hz)")
    cols = {k: [] for k in ("level", "input", "freq_hz", "input_disp_pp_in", "channel", "gain", "phase_deg")}
    chans = [c for c in v.channels if c in struct.outputs]
    for lv in levels:
        for inp in inputs:
            it = list(struct.tires).index(v.shake_input_tire[inp])
            segs, marks, off = [], [], 0
            for f in freqs:
                A = float(lv.amplitude_in(f))
                w = 2 * math.pi * f
                n_cyc = max(int(math.ceil(2.0 * f)), 4)           # whole cycles, >= 2 s
                tt = np.arange(int(round((3.0 + n_cyc / f) * fs))) / fs
                segs.append((A, w, tt))
                marks.append((A, f, off, int(round(3.0 * fs)), int(round(n_cyc / f * fs))))
                off += tt.size
            tot = sum(s[2].size for s in segs)
            t = np.arange(tot) / fs
            zr = np.zeros((len(struct.tires), tot))
            vr = np.zeros_like(zr)
            pos = 0
            for A, w, tt in segs:
                # each dwell starts at zero displacement (the jump in rate from the previous
                # dwell is a transient that the 3 s settling absorbs). The simulation interpolates the samples linearly, which scales the
                # fundamental by sinc²(f/fs): the samples are scaled by its inverse.
                Ac = A / np.sinc(w / (2 * math.pi) / fs) ** 2
                zr[it, pos:pos + tt.size] = Ac * np.sin(w * tt)
                vr[it, pos:pos + tt.size] = Ac * w * np.cos(w * tt)
                pos += tt.size
            sim = _simulate(struct, t, zr, vr, eff, soil=None, lift_off=lift_off, dt_int=1.0 / fs)
            outs = _sensor_chain(sim.outputs, fs, eff)
            for (A, f, off, k_s, n_m) in marks:
                w = 2 * math.pi * f
                i0 = off + k_s
                tt = np.arange(n_m) / fs + (k_s / fs)
                X = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones(n_m)])
                acc_in_g = A * w * w / G_IN_S2
                for c in chans:
                    y = outs[c][i0:i0 + n_m]
                    y = y + noise * np.std(y) * rng.standard_normal(y.size)
                    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
                    amp = math.hypot(coef[0], coef[1])
                    # input acceleration = -A w² sin(w t): phase of output relative to it
                    ph_out = math.atan2(coef[1], coef[0])
                    ph = math.degrees(ph_out - math.pi)
                    ph = (ph + 180.0) % 360.0 - 180.0
                    gain = amp / acc_in_g * math.exp(noise * rng.standard_normal())
                    cols["level"].append(lv.label)
                    cols["input"].append(inp)
                    cols["freq_hz"].append(float(f))
                    cols["input_disp_pp_in"].append(2.0 * A)
                    cols["channel"].append(c)
                    cols["gain"].append(gain)
                    cols["phase_deg"].append(ph)
    return ShakeResult(np.array(cols["level"], object), np.array(cols["input"], object),
                       np.array(cols["freq_hz"]), np.array(cols["input_disp_pp_in"]),
                       np.array(cols["channel"], object), np.array(cols["gain"]), np.array(cols["phase_deg"]),
                       level_order=tuple(lv.label for lv in levels), meta={"source": "linveh.workbench.synthetic"})


# ----------------------------------------------------------------------------- make_set
def _check_one(vehicle, name, params, struct=None):
    """Validated parameters of one hidden cause (defaults filled in)."""
    if name not in EFFECTS or name is None:
        raise ValueError(f"effect: expected None or one of {EFFECTS[1:]}, got {name!r}")
    v = get_vehicle(vehicle)
    if name in REQUIRES:
        test, what = REQUIRES[name]
        if not test(v, struct if struct is not None else v.structure()):
            raise ValueError(f"effect: {name!r} applies to vehicles with {what}; the {v.name} has not")
    if params is not None and not isinstance(params, dict):
        raise ValueError(f"params of {name!r}: expected a dict of parameter values, got {type(params).__name__}")
    p = dict(DEFAULT_PARAMS[name])
    chans = v.channels
    if "channel" in p and p["channel"] not in chans:
        p["channel"] = chans[0]
    for k, v in dict(params or {}).items():
        if k not in p:
            raise ValueError(f"params: unknown parameter {k!r} of {name!r}; known: {sorted(p)}")
        if k == "channel":
            if v not in chans:
                raise ValueError(f"params: {name}.channel must be one of {chans}, got {v!r}")
            p[k] = v
            continue
        if k == "channels":
            if v is not None:
                v = [v] if isinstance(v, str) else list(v)
                bad = [c for c in v if c not in chans]
                if bad or not v:
                    raise ValueError(f"params: {name}.channels must be None (all) or channels of {chans}, got {v!r}")
            p[k] = v
            continue
        try:
            p[k] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"params: {k} must be a number, got {v!r}") from None
        if not math.isfinite(p[k]):
            raise ValueError(f"params: {k} must be finite, got {v!r}")
    if name == "sensor_lowpass":
        if not (p["order"] == int(p["order"]) and 1 <= p["order"] <= 4):
            raise ValueError(f"params: sensor_lowpass.order must be an integer 1 to 4, got {p['order']!r}")
        p["order"] = int(p["order"])
        if not 0 < p["corner_hz"] < SIM_RATE_HZ / 4:
            raise ValueError(f"params: sensor_lowpass.corner_hz must be in (0, {SIM_RATE_HZ / 4:g}) Hz, "
                             f"got {p['corner_hz']!r}")
    for k in ("gain", "c_compression_lb_s_in", "c_rebound_lb_s_in", "k3_lb_in3"):
        if k in p and not (p[k] > 0 or (k == "k3_lb_in3" and p[k] == 0)):
            raise ValueError(f"params: {name}.{k} must be > 0, got {p[k]!r}")
    return p


def _check_effects(vehicle, effect, params, effects, struct=None):
    """The hidden causes as ``{name: params}`` from either calling form."""
    if effects is not None:
        if effect is not None or params:
            raise ValueError("effects: give either effect/params (one hidden effect) or effects={name: params}, "
                             "not both")
        if not isinstance(effects, dict):
            raise ValueError(f"effects: expected a dict {{effect name: parameter dict}}, got {type(effects).__name__}")
        eff = {name: _check_one(vehicle, name, prm, struct) for name, prm in effects.items()}
    elif effect is None:
        if params:
            raise ValueError(f"params: unknown parameter(s) {sorted(params)} of the null set (effect None)")
        eff = {}
    else:
        eff = {effect: _check_one(vehicle, effect, params, struct)}
    outside = [e for e in eff if e in OUTSIDE_CATALOG]
    core = [e for e in eff if e in _CORE_ONLY]
    if outside and core:
        raise ValueError(f"effects: {outside} (integrate_trailer) cannot be combined with core.run's switching "
                         f"elements {core}")
    return eff


def _check_true_params(vehicle, true_params):
    """(ParameterSet of the truth vehicle or None, {name: value})."""
    if not true_params:
        return None, {}
    if not isinstance(true_params, dict):
        raise ValueError(f"true_params: expected a dict {{parameter name: value}}, got {type(true_params).__name__}")
    base = get_vehicle(vehicle).default_params()
    vals = {}
    for k, v in true_params.items():
        if k not in base:
            raise ValueError(f"true_params: unknown parameter {k!r} of the {get_vehicle(vehicle).name}; known: "
                             f"{', '.join(base)}")
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"true_params: {k} must be a number, got {v!r}") from None
        if not (math.isfinite(x) and x > 0):
            raise ValueError(f"true_params: {k} must be finite and > 0, got {v!r}")
        vals[k] = x
    return base.replace(**{k: {"value": x, "min": -math.inf, "max": math.inf} for k, x in vals.items()}), vals


def make_set(vehicle, effect=None, params=None, runs=None, noise=0.005, seed=0, path=None, overwrite=False,
             surfaces=None, duration_s=100.0, fs_hz=100.0, lift_off=True, progress=None, effects=None,
             true_params=None):
    """Generate a synthetic measurement set carrying hidden causes (or none).

    Parameters
    ----------
    vehicle : str, Path, VehicleDescription or Vehicle
        Any vehicle :func:`linveh.vehicles.get_vehicle` takes (``"trailer"``, ``"truck"``, a shipped
        name, a description file); the set records the vehicle (a shipped one by name).
    effect : str or None
        One hidden cause of :data:`EFFECTS` (None: the null set, noise only);
        shorthand for ``effects={effect: params}``.
    params : dict, optional
        Its parameter values (names and defaults: :data:`DEFAULT_PARAMS`;
        friction_lb lb, length_in in, gamma -, C_scale -, exponent_change -,
        gap_in in, k_lb_in lb/in, c_lb_s_in lb·s/in, transfer -, q -, corner_hz Hz,
        order -, gain -, c_compression_lb_s_in / c_rebound_lb_s_in lb·s/in,
        k3_lb_in3 lb/in³; ``channel``/``channels`` are channel names).
    runs : list of dict, optional
        Run specifications (see the module docstring); default :func:`default_runs`.
    noise : float
        Measurement noise: white noise of ``noise`` × channel RMS on every series,
        and a log-normal relative scatter ``noise`` on shake gains (default 0.005).
        White noise is a floor in the bands where a channel has little power: at
        0.02 it lifts the truck's bounce band above 28 Hz by ≈ 3 dB (a real
        measurement feature that no catalog effect models); at 0.005 by ≈ 0.2 dB.
    seed : int
        Random seed (profiles, noise); the same seed gives the same set, and the
        same road and noise whatever is hidden (except hitch_coupling, which draws
        the truck's road too): paired sets differ by the hidden causes alone.
    path : str or Path, optional
        Write the set there (``overwrite`` as in :meth:`MeasurementSet.save`).
    surfaces : dict, optional
        Manifest-style surfaces ``name -> {"roughness_C_ft": C, "soil": ...}`` (random
        roads) or ``name -> {"profile": Profile or (left, right), "soil": ...}`` (measured
        roads, driven over as linearly interpolated; every record must fit on the
        trace); default ``{"hard": {"roughness_C_ft": 1.4e-5}}`` (+ ``soft`` C =
        2.32e-4 if a run names it).
    duration_s : float
        Length of each ride/psd/rms record (s), default 100; a run may override it.
    fs_hz : float
        Sampling rate of the written series (Hz), a divisor of 300 Hz, default 100.
    lift_off : bool
        Tire force limited to compression in the truth (default True).
    progress : callable, optional
        Called with one message per run (stderr progress).
    effects : dict, optional
        Several hidden causes at once, ``{name: {param: value}}`` (e.g.
        ``{"tire_envelopment": {"length_in": 8.0}, "suspension_friction": {"friction_lb": 30.0}}``).
    true_params : dict, optional
        Base parameters of the truth vehicle that differ from
        :func:`linveh.models.default_params` (``{"k_tire": 1189.5}``: lb/in, lb·s/in,
        lb·s²/in as the ParameterSet's units); the manifest does not say so.

    Returns
    -------
    MeasurementSet
        With an extra attribute ``truth`` (dict: effect, params (the single hidden
        effect's, for one cause), effects, true_params, noise, seed, records (per
        record: lift-off fraction, suspension RMS deflection, bump-stop engaged
        fraction), timings) that is not written to disk.
    """
    t_start = time.perf_counter()
    try:
        veh = get_vehicle(vehicle)
    except ArgumentError as err:
        raise ValueError(str(err) if str(err).startswith("vehicle") else f"vehicle: {err}") from None
    truth_ps, true_vals = _check_true_params(veh, true_params)
    struct = veh.structure() if truth_ps is None else veh.structure(truth_ps)
    eff = _check_effects(veh, effect, params, effects, struct)
    if not (isinstance(noise, (int, float)) and 0 <= noise < 1):
        raise ValueError(f"noise: expected a fraction in [0, 1), got {noise!r}")
    q_dec = SIM_RATE_HZ / fs_hz
    if abs(q_dec - round(q_dec)) > 1e-9 or round(q_dec) < 1:
        raise ValueError(f"fs_hz: expected a divisor of {SIM_RATE_HZ:g} Hz, got {fs_hz!r}")
    runs = default_runs(vehicle) if runs is None else list(runs)
    surfs = dict(surfaces) if surfaces is not None else {"hard": {"roughness_C_ft": 1.4e-5}}
    if surfaces is None and any(r.get("surface") == "soft" or any(c[0] == "soft" for c in r.get("conditions", []))
                                for r in runs):
        surfs["soft"] = {"roughness_C_ft": 2.32e-4}
    for name, s in surfs.items():
        if ("roughness_C_ft" in s) == ("profile" in s):
            raise ValueError(f"surfaces: {name!r} needs exactly one of roughness_C_ft (ft, a random road) or "
                             "profile (a linveh.terrain.Profile or a (left, right) pair: a measured road)")
        if "profile" in s and "hitch_coupling" in eff:
            raise ValueError(f"effect: hitch_coupling needs random surfaces (the towing truck's own road); "
                             f"surface {name!r} is a measured profile")
        if s.get("soil") is not None and any(e in eff for e in OUTSIDE_CATALOG):
            raise ValueError(f"surfaces: {name!r} declares soil, which integrate_trailer (needed for "
                             f"{[e for e in eff if e in OUTSIDE_CATALOG]}) does not model")
    surfs = {name: dict(s, _name=name) for name, s in surfs.items()}
    rng = np.random.default_rng(seed)
    vehicle = veh
    cache = {}

    def truck_struct():
        if "truck" not in cache:
            cache["truck"] = models.structure("truck")
        return cache["truck"]

    ctx = {"truck_struct": truck_struct}
    out_runs, timings, records = [], {}, {}
    for k, spec in enumerate(runs):
        t0 = time.perf_counter()
        kind = spec.get("kind")
        dur = float(spec.get("duration_s", duration_s))
        stats = None
        if kind in ("ride", "psd"):
            sname, v = spec["surface"], float(spec["speed_mph"])
            if sname not in surfs:
                raise ValueError(f"runs[{k}]: surface {sname!r} not in surfaces {sorted(surfs)}")
            rid = spec.get("id", f"{sname}-{v:g}" + ("-psd" if kind == "psd" else ""))
            if progress:
                progress(f"synthetic: {rid} ({kind}, {dur:g} s)")
            rec, stats = _record(vehicle, struct, surfs[sname], v, dur, rng, eff, noise, fs_hz, lift_off, ctx)
            if kind == "ride":
                n = next(iter(rec.values())).size
                data = RideData(t_s=np.arange(n) / fs_hz, channels=rec)
            elif "constant_q_processing" in eff:
                chans = {}
                for c, y in rec.items():
                    f, chans[c] = constant_q_scan(y, fs_hz, q=eff["constant_q_processing"]["q"])
                data = PsdData(f_hz=f, channels=chans)
            else:
                chans = {}
                for c, y in rec.items():
                    s = welch_psd(y, fs_hz, nperseg=ride_segment_length(y.size))
                    f, chans[c] = s.f, s.psd
                data = PsdData(f_hz=f, channels=chans)
            out_runs.append(Run(rid, kind, sname, v, data))
        elif kind == "rms":
            rid = spec.get("id", "rms")
            if progress:
                progress(f"synthetic: {rid} (rms, {len(spec['conditions'])} conditions)")
            rows, stats = [], {}
            for sname, v in spec["conditions"]:
                if sname not in surfs:
                    raise ValueError(f"runs[{k}]: surface {sname!r} not in surfaces {sorted(surfs)}")
                rec, st = _record(vehicle, struct, surfs[sname], float(v), dur, rng, eff, noise, fs_hz,
                                  lift_off, ctx)
                stats[f"{sname}-{float(v):g}"] = st
                for c, y in rec.items():
                    s = welch_psd(y, fs_hz, nperseg=ride_segment_length(y.size))
                    rows.append((sname, float(v), c, band_rms(s.f, s.psd, _BAND_HZ)))
            out_runs.append(Run(rid, "rms", None, None, RmsData(rows)))
        elif kind == "shake":
            rid = spec.get("id", "shake")
            if progress:
                progress(f"synthetic: {rid} (shake)")
            out_runs.append(Run(rid, "shake", None, None, _shake(vehicle, struct, spec, rng, eff, noise, lift_off)))
        else:
            raise ValueError(f"runs[{k}]: kind must be ride, psd, rms or shake, got {kind!r}")
        r = out_runs[-1]
        if "id" not in spec and any(x.id == r.id for x in out_runs[:-1]):
            j = 2
            while any(x.id == f"{r.id}-{j}" for x in out_runs):
                j += 1
            r.id = f"{r.id}-{j}"              # a repeated condition gets a numbered id
        timings[r.id] = time.perf_counter() - t0
        if stats is not None:
            records[r.id] = stats
    sset = {n: (Surface(n, C_ft=float(s["roughness_C_ft"]), soil=s.get("soil")) if "roughness_C_ft" in s else
                Surface(n, profile=s["profile"], soil=s.get("soil"))) for n, s in surfs.items()}
    mset = MeasurementSet(vehicle, None, sset, out_runs,
                          notes="synthetic set from linveh.workbench.synthetic (time-domain truth; hidden effect not recorded)")
    if path is not None:
        mset.save(path, overwrite=overwrite)
        mset.path = Path(path)
    timings["total"] = time.perf_counter() - t_start
    single = next(iter(eff)) if len(eff) == 1 else None
    mset.truth = {"effect": single, "params": dict(eff[single]) if single else {},
                  "effects": {k: dict(v) for k, v in eff.items()}, "true_params": dict(true_vals),
                  "noise": noise, "seed": seed, "lift_off": lift_off, "duration_s": duration_s,
                  "records": records, "timings_s": timings}
    return mset
