"""Truth generator: synthetic measurement sets from time-domain simulation with a hidden effect.

:func:`make_set` writes (or returns) a :class:`linveh.io.MeasurementSet` whose data
come from **time-domain** simulation of the seed vehicle with
:func:`linveh.nonlinear.core.run` on explicit random road profiles
(:func:`linveh.terrain.random_profile`), with at most one *hidden* physical
effect implemented here, independently of :mod:`linveh.effects` (which the
diagnosis uses: frequency domain, equivalent linearization). The manifest
states only what a user would know (vehicle, surfaces with their nominal C and
declared soil, runs); the truth is kept in the returned set's ``truth``
attribute and never written.

How each effect is made physically (parameter names as in :mod:`linveh.effects`):

=======================  ======================================================================
effect                   truth implementation
=======================  ======================================================================
None (null set)          the seed vehicle, point-contact tires, rigid ground; noise only
suspension_friction      ``core.run(susp_friction_lb=friction_lb)``: elasto-plastic Coulomb
                         element on every suspension (stick stiffness 100·k_susp, core's default)
tire_envelopment         profile replaced by its moving average over ``length_in`` (boxcar in
                         space, on the fine profile) before it reaches the tires
lane_coherence (truck)   left/right tracks from ``random_profile(coherence=gamma)`` (coherency γ)
input_scale              profile generated with ``C_scale·C``; ``exponent_change`` Δw reshapes
                         its increments by (Ω/Ω₀)^(−Δw/2), Ω₀ = 0.2 cycles/ft, before summing
bump_stop                ``core.run(bump_stop={"gap_in", "k_lb_in"})``
soil_compliance          ``core.run(soil=SoilParams)``: the seed's dynamic soil (consolidation
                         P = ``k_lb_in``, damping C_s = ``c_lb_s_in``, recovery R = max(R, P))
                         on every surface, also those the manifest calls rigid
hitch_coupling (trailer) a second simulation: the truck (core.run, its own random lanes of the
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
=======================  ======================================================================

Signal chain (all effects): simulation at :data:`SIM_RATE_HZ` = 200 Hz (exact
per-regime discretization of core.run with first-order-hold inputs; profile
spacing V/200 Hz; the linear interpolation's sinc² droop of the road spectrum is
pre-compensated, see :func:`_shape_tracks`, and the hold's sinc² zeros at
multiples of 200 Hz keep the aliasing of the sampled outputs small), the first
5 s discarded (start-up transient), anti-alias filtering and decimation by 2 to
``fs_hz`` = 100 Hz (``scipy.signal.decimate``, Chebyshev I order 8, cutoff
40 Hz, zero phase: ≤ 0.1 dB ripple below 35.5 Hz), then white
measurement noise of standard deviation ``noise`` × the channel's RMS. No
200 rad/s input lag (that is the seed's MIMIC artefact, not reality).

Surfaces: random roads of the surface's ``roughness_C_ft``, or a measured
``profile`` (one trace, or a left/right pair for the truck: the records then are
the responses to that very trace, as linearly interpolated; lane_coherence and
hitch_coupling cannot be hidden on one). A surface declared
with ``"soil"`` is simulated with core.run's *nonlinear* soil (consolidation P,
recovery R, running maximum penetration); the diagnosis linearizes it, so a set
on such a surface is not a pure null set even without a hidden effect. The
default sets use the rigid hard surface only. On it the tires never unload
(lift-off is simulated, ``lift_off=True``, but does not occur in the default
road runs, and changes the default shake gains by < 0.1 %: the shake levels'
0.5 g ceiling keeps the tires loaded).

Runs (``runs`` argument; ids default to ``<surface>-<speed>`` etc.):

* ``{"kind": "ride", "surface": "hard", "speed_mph": 3.0}`` -- a time series;
* ``{"kind": "psd", ...}`` -- the Welch PSD (Hamming, the segment rule of
  :func:`linveh.workbench.comparison.ride_segment_length`) of such a series, or the constant-Q
  scan when that effect is hidden;
* ``{"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]}`` -- RMS over
  0.318–31.8 Hz (√∫ Welch PSD) of one record per condition and channel;
* ``{"kind": "shake", "levels": ["0.1in", "0.5in"], "inputs": [...],
  "freqs_hz": [...], "ceiling_g_peak": 0.5}`` -- sine dwells through core.run on a
  rigid shaker (one run per level and input: consecutive dwells, 3 s settling +
  at least 2 s / 4 whole cycles fitted by least squares); gain = output
  acceleration amplitude / input acceleration amplitude (g), with a relative
  scatter ``noise`` (log-normal) for calibration/reading errors.

Each ride/psd/rms record lasts ``duration_s`` (default 100 s): with 100 s the
lowest 1/3-octave band (0.355–0.447 Hz) has a time-bandwidth product ≈ 9
(≈ 1.4 dB sampling scatter), the 10 Hz band ≈ 230 (≈ 0.3 dB). Timing on this
2-core machine (shared, loaded): default 4-run set ≈ 3–6 s (trailer or truck),
with suspension friction ≈ 10 s (trailer) to 35 s (truck: ~15 000 stick/slip
events per 100 s record in core.run); shorten ``duration_s`` for quick sets.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from linveh.units import G_IN_S2, IN_PER_FT, mph_to_ft_s

__all__ = ["make_set", "default_runs", "EFFECTS", "DEFAULT_PARAMS", "SIM_RATE_HZ", "OMEGA0_CYC_FT",
           "constant_q_scan"]

#: Effects the generator can hide (None = the null set).
EFFECTS = (None, "suspension_friction", "tire_envelopment", "lane_coherence", "input_scale", "bump_stop",
           "soil_compliance", "hitch_coupling", "constant_q_processing")
#: Default parameter values of each hidden effect (units as the names say).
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
}
_VEHICLES = {"suspension_friction": ("trailer", "truck"), "tire_envelopment": ("trailer", "truck"),
             "lane_coherence": ("truck",), "input_scale": ("trailer", "truck"),
             "bump_stop": ("trailer", "truck"), "soil_compliance": ("trailer", "truck"),
             "hitch_coupling": ("trailer",), "constant_q_processing": ("trailer", "truck")}
#: Simulation rate of road runs (Hz).
SIM_RATE_HZ = 300.0
#: Simulation rate of shake dwells (Hz).
SHAKE_RATE_HZ = 400.0
#: Reference wavenumber of ``exponent_change`` (cycles/ft).
OMEGA0_CYC_FT = 0.2
#: Distance of the truck's pintle behind its rear axle (in).
PINTLE_BEHIND_REAR_AXLE_IN = 40.0
#: Trailer: c.g. to hitch (in).
TRAILER_ARM_IN = 180.0
_SETTLE_S = 5.0
#: Road margin before the first tire and after the last sample (ft): > half the longest footprint (36 in).
_MARGIN_FT = 4.0
_BAND_HZ = (0.318, 31.8)
_SHAKE_FREQS = {"trailer": (0.7, 1.0, 1.4, 1.8, 2.2, 2.8, 3.6, 4.5, 5.6, 7.0, 8.5, 10.0, 12.5, 15.0),
                "truck": (0.7, 1.0, 1.4, 1.8, 2.2, 2.8, 3.6, 4.5, 5.6, 7.0, 8.0, 10.0, 12.5, 15.0)}
_SHAKE_LEVELS = {"trailer": ("0.1in", "0.5in"), "truck": ("0.1g", "0.3g")}
_SHAKE_INPUTS = {"trailer": ("tire",), "truck": ("rf", "rr")}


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


def _tracks(vehicle, C_ft, length_ft, spacing_ft, rng, effect, p):
    """Road tracks (ft) after the hidden road effects: x (ft) and a list of heights, one per track."""
    from linveh.terrain import random_profile
    C = C_ft * (p["C_scale"] if effect == "input_scale" else 1.0)
    dw = p.get("exponent_change", 0.0) if effect == "input_scale" else 0.0
    ntrack = 2 if vehicle == "truck" else 1
    gamma = p["gamma"] if effect == "lane_coherence" else 0.0
    prof = random_profile(C, length_ft, spacing_ft, seed=rng, coherence=gamma if ntrack == 2 else None)
    profs = list(prof) if ntrack == 2 else [prof]
    x = np.asarray(profs[0].x_ft, float)
    zs = _shape_tracks([np.asarray(q.z_ft, float) for q in profs], spacing_ft, dw)
    return x, _envelop(x, zs, spacing_ft, effect, p)


def _envelop(x, zs, spacing_ft, effect, p):
    """The tire_envelopment truth: each track replaced by its moving average over the footprint."""
    if effect != "tire_envelopment" or not p["length_in"] > 0:
        return zs
    # exact moving average of the piecewise-linear profile over the footprint L,
    # centred on the contact point: (Z(x + L/2) - Z(x - L/2)) / L, Z = ∫ z dx
    L = p["length_in"] / IN_PER_FT
    out = []
    for z in zs:
        Z = np.concatenate([[0.0], np.cumsum(0.5 * (z[1:] + z[:-1]) * spacing_ft)])
        out.append((np.interp(x + L / 2, x, Z) - np.interp(x - L / 2, x, Z)) / L)
    return out


def _profile_tracks(vehicle, profile, length_ft, spacing_ft, effect, p, name):
    """Tracks (ft) from a measured profile: its linear interpolation sampled every ``spacing_ft``.

    The same piecewise-linear profile that :func:`linveh.simulate` drives over (and whose
    spectrum :class:`linveh.terrain.ProfileSpectrum` gives the model), with the simulation's
    own interpolation droop pre-compensated as for random roads; then the hidden road effects:
    input_scale (heights × √C_scale, increments reshaped by exponent_change) and
    tire_envelopment. lane_coherence cannot be hidden in a measured pair.
    """
    from linveh.terrain.input_spectrum import _as_pair
    if effect == "lane_coherence":
        raise ValueError(f"effect: lane_coherence needs random surfaces; surface {name!r} is a measured profile")
    prs = _as_pair(profile)
    if vehicle == "truck" and len(prs) == 1:
        prs = (prs[0], prs[0])
    if vehicle == "trailer" and len(prs) != 1:
        raise ValueError(f"surfaces: {name!r}: the trailer runs on one trace, got {len(prs)}")
    avail = min(pr.length_ft for pr in prs)
    if length_ft > avail:
        raise ValueError(f"surfaces: {name!r}: the profile covers {avail:g} ft but the run needs {length_ft:.1f} ft "
                         f"(duration_s + {_SETTLE_S:g} s settling at the run's speed, the wheelbase and "
                         f"{_MARGIN_FT:g} ft margins); shorten duration_s")
    x = prs[0].x0_ft + spacing_ft * np.arange(int(length_ft / spacing_ft) + 1)
    zs = [np.interp(x, pr.x_ft, np.asarray(pr.z_ft, float)) for pr in prs]
    if effect == "input_scale":
        zs = [z * math.sqrt(p["C_scale"]) for z in zs]
    dw = p.get("exponent_change", 0.0) if effect == "input_scale" else 0.0
    zs = _shape_tracks(zs, spacing_ft, dw)
    return x, _envelop(x, zs, spacing_ft, effect, p)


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


def _soil_params(vehicle, surface_soil, effect, p):
    from linveh.nonlinear.soil import SoilParams
    if effect == "soil_compliance":
        base = SoilParams.from_seed(vehicle)
        return base.replace(P=float(p["k_lb_in"]), c_s=float(p["c_lb_s_in"]), R=max(base.R, float(p["k_lb_in"])))
    if surface_soil is None:
        return None
    base = SoilParams.from_seed(vehicle)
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
    s = base.replace(**ch)
    return s.replace(R=max(s.R, s.P))


def _run_options(effect, p):
    kw = {}
    if effect == "suspension_friction":
        kw["susp_friction_lb"] = float(p["friction_lb"])
    if effect == "bump_stop":
        kw["bump_stop"] = {"gap_in": float(p["gap_in"]), "k_lb_in": float(p["k_lb_in"])}
    return kw


def _simulate_road(vehicle, struct, C_ft, soil, speed_mph, duration_s, rng, effect, p, lift_off,
                   track_effect=True, profile=None, name=""):
    """Simulate one road run; returns (outputs dict at SIM_RATE_HZ after settling, SimData).

    ``C_ft``: a random road of that roughness; or ``profile`` (C_ft None): the measured trace(s).
    """
    from linveh.nonlinear.core import run
    V = mph_to_ft_s(speed_mph)
    fs = SIM_RATE_HZ
    ds = V / fs
    T = duration_s + _SETTLE_S
    tire_x_ft = np.asarray(struct.tire_x_in, float) / IN_PER_FT
    margin = _MARGIN_FT          # fixed, so that every effect sees the same random numbers
    length = V * T + tire_x_ft.max() + 2 * margin
    if profile is not None:
        x, zs = _profile_tracks(vehicle, profile, length, ds, effect if track_effect else None, p, name)
    else:
        x, zs = _tracks(vehicle, C_ft, length, ds, rng, effect if track_effect else None, p)
    n = int(round(T * fs)) + 1
    t = np.arange(n) / fs
    y = np.asarray(getattr(struct, "tire_y_in", np.zeros(tire_x_ft.size)), float)
    track = np.where(y < -1e-9, 1, 0) if len(zs) == 2 else np.zeros(y.size, int)
    zr = np.empty((tire_x_ft.size, n))
    for i in range(tire_x_ft.size):
        zr[i] = _tire_track(zs[track[i]], (margin + tire_x_ft.max() - tire_x_ft[i]) / ds, n) * IN_PER_FT
    zr -= zr[:, :1]
    vr = np.gradient(zr, 1.0 / fs, axis=1)
    kw = _run_options(effect, p)
    sim = run(struct, t, zr, vr, soil=soil, lift_off=lift_off, dt_int=1.0 / fs, speed_mph=speed_mph, **kw)
    k0 = int(round(_SETTLE_S * fs))
    return {c: np.asarray(v[k0:], float) for c, v in sim.outputs.items()}, sim, k0


def _hitch_acc(struct_truck, C_ft, soil_truck, speed_mph, duration_s, rng):
    """Vertical acceleration (in/s²) of the towing truck's pintle, from its own simulation."""
    _, sim, k0 = _simulate_road("truck", struct_truck, C_ft, soil_truck, speed_mph, duration_s, rng,
                                None, {}, True)
    b = float(struct_truck.params.value("b")) if "b" in struct_truck.params else 48.7
    dofs = list(struct_truck.dofs)
    a = sim.qdd[dofs.index("z_b")] - (b + PINTLE_BEHIND_REAR_AXLE_IN) * sim.qdd[dofs.index("theta_b")]
    return a[k0:]


def _decimate(x, q):
    from scipy.signal import decimate
    return decimate(x, q, ftype="iir", zero_phase=True)


def _record(vehicle, struct, surf, speed_mph, duration_s, rng, effect, p, noise, fs_hz, lift_off, ctx):
    """One measured record: dict channel -> samples at fs_hz (seed units), noisy."""
    soil = _soil_params(vehicle, surf.get("soil"), effect, p)
    out, _, _ = _simulate_road(vehicle, struct, surf.get("roughness_C_ft"), soil, speed_mph, duration_s, rng,
                               effect, p, lift_off, profile=surf.get("profile"), name=surf.get("_name", ""))
    if effect == "hitch_coupling":
        soil_t = _soil_params("truck", surf.get("soil"), None, {}) if surf.get("soil") is not None else None
        a_h = _hitch_acc(ctx["truck_struct"](), surf["roughness_C_ft"], soil_t, speed_mph, duration_s, rng)
        m = min(a_h.size, out["pitch"].size)
        out["pitch"] = out["pitch"][:m] - p["transfer"] * a_h[:m] / TRAILER_ARM_IN
        out = {c: v[:m] for c, v in out.items()}
    q = int(round(SIM_RATE_HZ / fs_hz))
    rec = {}
    for c in ("bounce", "pitch", "roll", "wheel"):
        if c in out:
            y = _decimate(out[c], q) if q > 1 else out[c]
            n_keep = int(round(duration_s * fs_hz))
            y = y[:n_keep]
            rec[c] = y + noise * np.std(y) * rng.standard_normal(y.size)
    return rec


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
def _shake(vehicle, struct, spec, rng, effect, p, noise, lift_off):
    from linveh.nonlinear.core import run
    from linveh.shake.result import ShakeResult
    from linveh.shake.sequence import parse_level, tire_name
    ceiling = float(spec.get("ceiling_g_peak", 0.5))
    levels = [parse_level(lv, ceiling_g_peak=ceiling) for lv in spec.get("levels", _SHAKE_LEVELS[vehicle])]
    inputs = list(spec.get("inputs", _SHAKE_INPUTS[vehicle]))
    freqs = np.asarray(spec.get("freqs_hz", _SHAKE_FREQS[vehicle]), float)
    fs = SHAKE_RATE_HZ
    if freqs.max() > fs / 16:
        raise ValueError(f"freqs_hz: at most {fs / 16:g} Hz (16 samples per cycle at {fs:g} Hz)")
    kw = _run_options(effect, p)
    cols = {k: [] for k in ("level", "input", "freq_hz", "input_disp_pp_in", "channel", "gain", "phase_deg")}
    chans = [c for c in ("bounce", "pitch", "roll", "wheel") if c in struct.outputs]
    for lv in levels:
        for inp in inputs:
            it = list(struct.tires).index(tire_name(inp))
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
            sim = run(struct, t, zr, vr, soil=None, lift_off=lift_off, dt_int=1.0 / fs, **kw)
            for (A, f, off, k_s, n_m) in marks:
                w = 2 * math.pi * f
                i0 = off + k_s
                tt = np.arange(n_m) / fs + (k_s / fs)
                X = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones(n_m)])
                acc_in_g = A * w * w / G_IN_S2
                for c in chans:
                    y = sim.outputs[c][i0:i0 + n_m]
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
def _check_effect(vehicle, effect, params):
    if effect not in EFFECTS:
        raise ValueError(f"effect: expected None or one of {EFFECTS[1:]}, got {effect!r}")
    if effect is not None and vehicle not in _VEHICLES[effect]:
        raise ValueError(f"effect: {effect!r} applies to {_VEHICLES[effect]}, not the {vehicle}")
    p = dict(DEFAULT_PARAMS[effect])
    for k, v in dict(params or {}).items():
        if k not in p:
            raise ValueError(f"params: unknown parameter {k!r} of {effect!r}; known: {sorted(p)}")
        try:
            p[k] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"params: {k} must be a number, got {v!r}") from None
        if not math.isfinite(p[k]):
            raise ValueError(f"params: {k} must be finite, got {v!r}")
    return p


def make_set(vehicle, effect=None, params=None, runs=None, noise=0.005, seed=0, path=None, overwrite=False,
             surfaces=None, duration_s=100.0, fs_hz=100.0, lift_off=True, progress=None):
    """Generate a synthetic measurement set carrying one hidden effect (or none).

    Parameters
    ----------
    vehicle : {"trailer", "truck"}
    effect : str or None
        One of :data:`EFFECTS` (None: the null set, noise only).
    params : dict, optional
        The effect's parameter values (names and defaults: :data:`DEFAULT_PARAMS`;
        friction_lb lb, length_in in, gamma -, C_scale -, exponent_change -,
        gap_in in, k_lb_in lb/in, c_lb_s_in lb·s/in, transfer -, q -).
    runs : list of dict, optional
        Run specifications (see the module docstring); default :func:`default_runs`.
    noise : float
        Measurement noise: white noise of ``noise`` × channel RMS on every series,
        and a log-normal relative scatter ``noise`` on shake gains (default 0.005).
        White noise is a floor in the bands where a channel has little power: at
        0.02 it lifts the truck's bounce band above 28 Hz by ≈ 3 dB (a real
        measurement feature that no catalog effect models); at 0.005 by ≈ 0.2 dB.
    seed : int
        Random seed (profiles, noise); the same seed gives the same set.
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
        Sampling rate of the written series (Hz), a divisor of 200 Hz, default 100.
    lift_off : bool
        Tire force limited to compression in the truth (default True).
    progress : callable, optional
        Called with one message per run (stderr progress).

    Returns
    -------
    MeasurementSet
        With an extra attribute ``truth`` (dict: effect, params, noise, seed,
        timings) that is not written to disk.
    """
    from linveh import models
    from linveh.io import MeasurementSet, PsdData, RideData, RmsData, Run, Surface
    from linveh.workbench.comparison import ride_segment_length
    from linveh.stats import welch_psd, band_rms
    t_start = time.perf_counter()
    if vehicle not in ("trailer", "truck"):
        raise ValueError(f"vehicle: expected 'trailer' or 'truck', got {vehicle!r}")
    p = _check_effect(vehicle, effect, params)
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
        if "profile" in s and effect == "hitch_coupling":
            raise ValueError(f"effect: hitch_coupling needs random surfaces (the towing truck's own road); "
                             f"surface {name!r} is a measured profile")
    surfs = {name: dict(s, _name=name) for name, s in surfs.items()}
    rng = np.random.default_rng(seed)
    struct = models.structure(vehicle)
    cache = {}

    def truck_struct():
        if "truck" not in cache:
            cache["truck"] = models.structure("truck")
        return cache["truck"]

    ctx = {"truck_struct": truck_struct}
    out_runs, timings = [], {}
    for k, spec in enumerate(runs):
        t0 = time.perf_counter()
        kind = spec.get("kind")
        dur = float(spec.get("duration_s", duration_s))
        if kind in ("ride", "psd"):
            sname, v = spec["surface"], float(spec["speed_mph"])
            if sname not in surfs:
                raise ValueError(f"runs[{k}]: surface {sname!r} not in surfaces {sorted(surfs)}")
            rid = spec.get("id", f"{sname}-{v:g}" + ("-psd" if kind == "psd" else ""))
            if progress:
                progress(f"synthetic: {rid} ({kind}, {dur:g} s)")
            rec = _record(vehicle, struct, surfs[sname], v, dur, rng, effect, p, noise, fs_hz, lift_off, ctx)
            if kind == "ride":
                n = next(iter(rec.values())).size
                data = RideData(t_s=np.arange(n) / fs_hz, channels=rec)
            elif effect == "constant_q_processing":
                chans = {}
                for c, y in rec.items():
                    f, chans[c] = constant_q_scan(y, fs_hz, q=p["q"])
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
            rows = []
            for sname, v in spec["conditions"]:
                if sname not in surfs:
                    raise ValueError(f"runs[{k}]: surface {sname!r} not in surfaces {sorted(surfs)}")
                rec = _record(vehicle, struct, surfs[sname], float(v), dur, rng, effect, p, noise, fs_hz,
                              lift_off, ctx)
                for c, y in rec.items():
                    s = welch_psd(y, fs_hz, nperseg=ride_segment_length(y.size))
                    rows.append((sname, float(v), c, band_rms(s.f, s.psd, _BAND_HZ)))
            out_runs.append(Run(rid, "rms", None, None, RmsData(rows)))
        elif kind == "shake":
            rid = spec.get("id", "shake")
            if progress:
                progress(f"synthetic: {rid} (shake)")
            out_runs.append(Run(rid, "shake", None, None, _shake(vehicle, struct, spec, rng, effect, p, noise,
                                                                 lift_off)))
        else:
            raise ValueError(f"runs[{k}]: kind must be ride, psd, rms or shake, got {kind!r}")
        r = out_runs[-1]
        if "id" not in spec and any(x.id == r.id for x in out_runs[:-1]):
            j = 2
            while any(x.id == f"{r.id}-{j}" for x in out_runs):
                j += 1
            r.id = f"{r.id}-{j}"              # a repeated condition gets a numbered id
        timings[r.id] = time.perf_counter() - t0
    sset = {n: (Surface(n, C_ft=float(s["roughness_C_ft"]), soil=s.get("soil")) if "roughness_C_ft" in s else
                Surface(n, profile=s["profile"], soil=s.get("soil"))) for n, s in surfs.items()}
    mset = MeasurementSet(vehicle, None, sset, out_runs,
                          notes="synthetic set from linveh.workbench.synthetic (time-domain truth; hidden effect not recorded)")
    if path is not None:
        mset.save(path, overwrite=overwrite)
        mset.path = Path(path)
    timings["total"] = time.perf_counter() - t_start
    mset.truth = {"effect": effect, "params": p, "noise": noise, "seed": seed, "lift_off": lift_off,
                  "duration_s": duration_s, "timings_s": timings}
    return mset
