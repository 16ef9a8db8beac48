"""Report section: the nonlinear time-domain simulation (Appendix E, Tables E-3, 5, 6, Figure 55).

Every run uses :func:`linveh.simulate` (fast PWA integrator): tire lift-off on
all runs, the dynamic soil on the soft "with soil" runs, the MIMIC random road
(seeded) or the seed's digitized traces. Nothing is tuned to the printed values.
"""

from __future__ import annotations

import numpy as np

from ..data import seed_values as sv
from ..units import mph_to_ft_s
from .core import Section, Table, ratio, num
from ..frequency import predict_psd, predict_rms
from ..stats import constant_q_smooth, welch_psd
from ..plotstyle import decade_labels, psd_unit

__all__ = ["build", "run_table_e3"]

_CH = {"truck": ("bounce", "pitch", "roll"), "trailer": ("bounce", "pitch", "wheel")}
_UNIT = {"bounce": "g", "wheel": "g", "pitch": "rad/s^2", "roll": "rad/s^2"}
_SEED = 1
#: number of seeded realizations averaged per random row (the seed used one)
_N_SEEDS = 4

# actual-profile runs (trailer): condition -> (surface, lane, speed, soil, duration_s)
_ACTUAL = {("soft", 3.0): ("soft", "center", 3.0, "seed", 65.0),
           ("soft-nosoil", 3.0): ("soft", "center", 3.0, None, 65.0),
           ("hard", 3.0): ("hard", "trailer", 3.0, None, 88.0),
           ("hard", 6.0): ("hard", "trailer", 6.0, None, 44.0)}


class _Runs:
    """Several seeded realizations of one random run: mean RMS and spread."""

    def __init__(self, responses):
        self.responses = responses
        self.first = responses[0]

    def rms(self):
        keys = self.first.rms().keys()
        return {k: float(np.mean([r.rms()[k] for r in self.responses])) for k in keys}

    def spread(self):
        keys = self.first.rms().keys()
        return {k: float(np.std([r.rms()[k] for r in self.responses]) /
                         np.mean([r.rms()[k] for r in self.responses])) for k in keys}

    @property
    def separation_fraction(self):
        keys = self.first.separation_fraction.keys()
        return {k: float(np.mean([r.separation_fraction[k] for r in self.responses])) for k in keys}


def _random_runs(ctx, quick):
    from ..nonlinear import simulate
    dur, disc = (10.0, 2.0) if quick else (25.0, 5.0)
    seeds = [_SEED] if quick else [_SEED + i for i in range(_N_SEEDS)]
    out = {}
    for veh in ("trailer", "truck"):
        for cond, speed in sv.TABLE_E3_RANDOM[veh]:
            surf = "soft" if cond.startswith("soft") else "hard"
            soil = "seed" if cond == "soft" else None
            ctx.progress(f"timedomain: {veh} random {cond} {num(speed):g} mph ({num(dur):g} s x {len(seeds)} seeds)")
            out[(veh, cond, speed)] = _Runs([simulate(veh, speed, sv.C_SIMULATION[surf], soil=soil,
                                                      duration_s=dur, discard_s=disc, seed=sd)
                                             for sd in seeds])
    return out


def _actual_runs(ctx, quick):
    from ..nonlinear import simulate
    from ..terrain import seed_profile
    out = {}
    for (cond, speed), (surf, lane, v, soil, dur) in _ACTUAL.items():
        if quick and surf == "hard":
            dur = 20.0
        ctx.progress(f"timedomain: trailer actual profile {surf}/{lane} {cond} {num(v):g} mph ({num(dur):g} s)")
        out[("trailer", cond, speed)] = simulate("trailer", v, seed_profile(surf, lane), soil=soil,
                                                 duration_s=dur, discard_s=5.0)
    return out


def run_table_e3(ctx, quick=False):
    """All Table E-3 runs: dict (vehicle, condition, speed) -> response, for random and actual."""
    return _random_runs(ctx, quick), _actual_runs(ctx, quick)


def _e3_table(rand, act):
    t = Table("table_E3", "Table E-3 RMS accelerations from the simulation (linveh vs seed)",
              ["vehicle", "input", "condition", "speed_mph", "C_ft", "channel", "unit", "linveh_rms",
               "seed_rms", "ratio", "separation_pct", "spread_between_seeds_pct"])
    for kind, runs, seed in (("random", rand, sv.TABLE_E3_RANDOM), ("actual", act, sv.TABLE_E3_ACTUAL)):
        for (veh, cond, speed), r in runs.items():
            rms = r.rms()
            C = sv.C_SIMULATION["soft" if cond.startswith("soft") else "hard"] if kind == "random" else None
            sep = 100 * float(np.mean(list(r.separation_fraction.values())))
            spr = r.spread() if hasattr(r, "spread") else {}
            for ch in _CH[veh]:
                s = seed[veh][(cond, speed)][ch]
                sp = 100 * spr[ch] if ch in spr and len(r.responses) > 1 else None
                t.add(veh, kind, cond, speed, C, ch, _UNIT[ch], rms[ch], s, ratio(rms[ch], s), sep, sp)
    return t


def _t5_table(rand, act):
    t = Table("table_5", "Table 5 trailer RMS, random vs actual input vs measured (linveh vs seed)",
              ["surface", "speed_mph", "type", "input", "channel", "unit", "linveh_rms", "seed_rms", "ratio"])
    for cond, speed in (("soft", 3.0), ("hard", 3.0), ("hard", 6.0)):
        for typ, inp, runs, seed in (("simulation", "random", rand, sv.TABLE_E3_RANDOM),
                                     ("simulation", "actual", act, sv.TABLE_E3_ACTUAL)):
            r = runs[("trailer", cond, speed)].rms()
            for ch in _CH["trailer"]:
                s = seed["trailer"][(cond, speed)][ch]
                t.add(cond, speed, typ, inp, ch, _UNIT[ch], r[ch], s, ratio(r[ch], s))
        for ch in _CH["trailer"]:
            t.add(cond, speed, "measured", "-", ch, _UNIT[ch], None,
                  sv.TABLE_C1["trailer"][(cond, speed)][ch], None)
    t.notes = (sv.TABLE_5_NOTE + " Seed values of the simulation rows are read from Table E-3; "
               "measured rows from Table C-1 (linveh has no measurement to compare).")
    return t


def _t6_table(rand, act):
    t = Table("table_6", "Table 6 RMS with and without the soil model, 3 mph soft (linveh vs seed)",
              ["vehicle", "input", "soil", "channel", "unit", "linveh_rms", "seed_rms", "ratio",
               "linveh_soil_over_rigid", "seed_soil_over_rigid"])
    rows = [("trailer", "random", rand, sv.TABLE_E3_RANDOM), ("trailer", "actual", act, sv.TABLE_E3_ACTUAL),
            ("truck", "random", rand, sv.TABLE_E3_RANDOM)]
    for veh, inp, runs, seed in rows:
        a = runs[(veh, "soft", 3.0)].rms()
        b = runs[(veh, "soft-nosoil", 3.0)].rms()
        for ch in _CH[veh]:
            sa, sb = seed[veh][("soft", 3.0)][ch], seed[veh][("soft-nosoil", 3.0)][ch]
            t.add(veh, inp, "yes", ch, _UNIT[ch], a[ch], sa, ratio(a[ch], sa), a[ch] / b[ch], sa / sb)
            t.add(veh, inp, "no", ch, _UNIT[ch], b[ch], sb, ratio(b[ch], sb), None, None)
    t.notes = ("Table 6 prints .274/.588/.315 for the trailer actual no-soil run where Table E-3 prints "
               ".273/.585/.309; the Table E-3 values are used.")
    return t


def _fig55(ctx, act):
    from matplotlib.figure import Figure
    r = act[("trailer", "soft", 3.0)]
    rp = r.residual_profile
    x = rp["x_ft"]
    sel = (x >= 240.0) & (x <= 250.0)
    fig = Figure(figsize=(7, 5))
    a1, a2 = fig.subplots(2, 1, sharex=True)
    a1.plot(x[sel], rp["profile_ft"][sel], label="profile input (after 200 rad/s lag)")
    a1.plot(x[sel], rp["residual_ft"][sel], label="predicted residual profile")
    a1.set_ylabel("height (ft)")
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3)
    a2.plot(x[sel], rp["sinkage_in"][sel], label="predicted sinkage under the wheel")
    a2.plot(x[sel], 12 * (rp["profile_ft"] - rp["residual_ft"])[sel], "--", label="predicted residual rut")
    a2.invert_yaxis()
    a2.set_ylabel("sinkage (in, down)")
    a2.set_xlabel("distance along the soft centre lane (ft)")
    a2.legend(fontsize=7)
    a2.grid(alpha=0.3)
    f = ctx.savefig(fig, "fig55_residual_profile", "Figure 55: predicted residual profile and sinkage, "
                    "trailer at 3 mph on the soft centre lane, 240-250 ft (linveh)")
    return f, dict(mean_sinkage_in=float(np.mean(rp["sinkage_in"][sel])),
                   mean_rut_in=float(np.mean(12 * (rp["profile_ft"] - rp["residual_ft"])[sel])),
                   max_sinkage_in=float(np.max(rp["sinkage_in"][sel])))


def _psd_fig(ctx, rand):
    from matplotlib.figure import Figure
    cases = [("trailer", "soft-nosoil", 3.0, "soft"), ("trailer", "soft", 3.0, "soft"),
             ("truck", "hard", 3.0, "hard")]
    fig = Figure(figsize=(11, 8))
    axes = fig.subplots(3, 3)
    fc = np.logspace(np.log10(0.4), np.log10(30.0), 60)
    rows = []
    for i, (veh, cond, speed, surf) in enumerate(cases):
        r = rand[(veh, cond, speed)].first
        fs = 1.0 / float(r.time[1] - r.time[0])
        V = mph_to_ft_s(speed)

        def filt(omega, V=V):
            f = omega * V
            return np.sinc(f * 0.01) / (1 + 1j * 2 * np.pi * f / 200.0)
        C = sv.C_SIMULATION[surf]
        fgrid = np.linspace(0.05, fs / 2, 4000)
        lin = predict_psd(C, speed, veh, f_hz=fgrid, input_filter=filt)
        for j, ch in enumerate(_CH[veh]):
            y = r.outputs[j]
            sp = welch_psd(y, fs, nperseg=min(1024, y.size))
            cq = constant_q_smooth(sp.f, sp.psd, fc, q=10)
            lq = constant_q_smooth(fgrid, lin.psd[ch], fc, q=10)
            ax = axes[i, j]
            ax.loglog(sp.f[1:], sp.psd[1:], lw=0.6, alpha=0.6, label="simulated (Welch, Hamming)")
            ax.loglog(cq.f, cq.psd, lw=1.2, label="simulated, constant-Q (Q=10)")
            ax.loglog(fgrid, lin.psd[ch], lw=0.8, label="linear predict_psd")
            ax.loglog(lq.f, lq.psd, "--", lw=1.0, label="linear, constant-Q")
            ax.set_xlim(0.3, 35)
            ax.set_title(f"{veh} {cond} {num(speed):g} mph: {ch}", fontsize=8)
            ax.set_xlabel("frequency (Hz)", fontsize=7)
            ax.set_ylabel(f"PSD ({psd_unit(_UNIT[ch])})", fontsize=7)
            ax.grid(alpha=0.3, which="both")
            decade_labels(ax)
            rows.append((veh, cond, speed, ch, float(np.sqrt(np.trapezoid(sp.psd, sp.f))),
                         lin.rms((0.05, fs / 2))[ch]))
    axes[0, 0].legend(fontsize=6)
    fig.tight_layout()
    f = ctx.savefig(fig, "figE_psd_sim_vs_linear",
                    "Simulated PSDs (Figures E-1..E-24 counterparts) against the linear model's PSD "
                    "for the same input (held-number sinc² and 200 rad/s lag included), raw and "
                    "through the constant-Q (Q = 10) scan emulation")
    t = Table("psd_sim_vs_linear", "Simulated RMS (from the PSD) vs linear prediction for the same input",
              ["vehicle", "condition", "speed_mph", "channel", "sim_rms", "linear_rms", "ratio"])
    for veh, cond, speed, ch, a, b in rows:
        t.add(veh, cond, speed, ch, a, b, ratio(a, b))
    t.notes = ("The linear model is the rigid-surface model: for the 'soft' (with soil) row the ratio "
               "shows the soil's isolation; for the rigid rows any difference is separation plus the "
               "statistical error of one 20 s record.")
    return f, t


def _fd_actual_table(act):
    """Frequency-domain prediction on the actual traces beside the simulation on them (rigid runs)."""
    from ..terrain import seed_profile
    from ..terrain.input_spectrum import cached_profile_spectrum
    t = Table("actual_profile_frequency_domain", "Trailer on the seed's traces, rigid ground: frequency-domain "
              "prediction on the measured spectrum beside the time-domain simulation",
              ["condition", "speed_mph", "lane", "channel", "simulation_rms", "frequency_domain_rms",
               "ratio_fd_to_sim", "separation_fraction", "seed_E3_rms"],
              notes="frequency_domain_rms: `linveh.predict_rms` driven by the trace's own spectrum as the "
                    "simulation sees it (`linveh.terrain.ProfileSpectrum`: Welch density of the raw heights, "
                    "64 ft Hann segments, linear interpolation between the points = sinc^4 and the images of "
                    "the sampled spectrum above its Nyquist wavenumber) and the simulation's 200 rad/s input "
                    "lag. simulation_rms: the Table E-3 actual-profile run on the same trace. While the tire "
                    "stays on the ground the two are the same linear system on the same input: they differ "
                    "by the Welch estimate of one 300-400 ft trace (on long random profiles they agree within "
                    "3 %, tested).")
    out = []
    for (cond, speed), (surf, lane, v, soil, _dur) in _ACTUAL.items():
        if soil is not None:
            continue
        pr = seed_profile(surf, lane)
        sp = cached_profile_spectrum(pr)
        fd = predict_rms(sp.C_ft, v, vehicle="trailer", input_filter=sp.input_filter(v, lag_rad_s=200.0))
        r = act[("trailer", cond, speed)]
        rms = r.rms()
        sep = float(max(r.separation_fraction.values()))
        for ch in _CH["trailer"]:
            t.add(cond, v, lane, ch, rms[ch], fd[ch], fd[ch] / rms[ch], sep,
                  sv.TABLE_E3_ACTUAL["trailer"][(cond, speed)][ch])
            out.append(fd[ch] / rms[ch])
    return t, out


def _spacing_table(ctx):
    """Trailer on the soft course, actual profile: the 5 in centre trace beside 15 in versions of it.

    Returns the Table and {trace label: max ratio to the seed over the channels, with soil}.
    """
    from ..nonlinear import simulate
    from ..terrain import seed_profile
    p5 = seed_profile("soft", "center")
    traces = [("centre lane, 5 in (linveh's input)", p5)]
    traces += [(f"centre lane, every 3rd point from {k} (15 in)", p5.decimate(3, offset=k)) for k in range(3)]
    traces += [(f"{lane} lane, 15 in", seed_profile("soft", lane)) for lane in ("left", "right")]
    t = Table("actual_profile_spacing", "Trailer, soft course, actual profile: sensitivity to the trace's "
              "point spacing (linveh vs Table E-3)",
              ["trace", "soil", "channel", "linveh_rms", "seed_rms", "ratio"],
              notes="The same simulation as Table E-3's actual-profile rows (3 mph, linear interpolation between "
                    "the surveyed points, 200 rad/s lag) on the 5 in centre-lane trace, on the three 15 in traces "
                    "obtained by keeping every third of its points (Table A-4 lists one of them), and on the 15 in "
                    "left and right lanes. Diagnostic only: linveh's Table E-3 rows keep the 5 in trace, the "
                    "seed's trailer lane as surveyed; the seed does not say which spacing its MIMIC input used.")
    out = {}
    dur = 65.0          # the whole 300 ft trace at 3 mph, also in quick mode (a part would not compare)
    for label, pr in traces:
        for soil, cond in (("seed", "soft"), (None, "soft-nosoil")):
            ctx.progress(f"timedomain: spacing check {label} {cond}")
            r = simulate("trailer", 3.0, pr, soil=soil, duration_s=dur, discard_s=5.0).rms()
            ref = sv.TABLE_E3_ACTUAL["trailer"][(cond, 3.0)]
            for ch in _CH["trailer"]:
                t.add(label, "seed" if soil else "rigid", ch, r[ch], ref[ch], r[ch] / ref[ch])
                out.setdefault((label, cond), []).append(r[ch] / ref[ch])
    return t, out


def _findings(sec, e3, t6, sim_lin, c_lo, c_hi, spacing=None):
    """Key findings from Tables E-3 and 6 and the seed's own simulation/linear ratios."""
    rec = e3.records()
    rr = [r["ratio"] for r in rec if r["input"] == "random" and r["condition"] != "soft"]
    if rr:
        body = [sim_lin[ch] for ch in ("bounce", "pitch")]
        wheel_follows = abs(sim_lin["wheel"] - np.sqrt(2)) <= 0.1
        sec.finding(
            f"Random-input runs on a rigid surface: median linveh/seed RMS ratio {num(np.median(rr)):.2f}. linveh's "
            "simulation equals its linear model (tested), which reproduces the trailer's Table D-5; the seed's own "
            "simulation "
            "is not its linear model: its trailer soft no-soil simulation / Table D-5 = "
            + ", ".join(f"{ch} {num(v):.2f}" for ch, v in sim_lin.items())
            + f" (body {num(min(body)):.2f}-{num(max(body)):.2f} against √2 = {num(np.sqrt(2)):.2f}), as if its random "
            "generator had twice the variance (one- vs two-sided PSD)"
            + ("." if wheel_follows else "; the wheel channel does not follow, so this stays a hypothesis."))
    t6r = [r for r in t6.records() if r["linveh_soil_over_rigid"] is not None]
    if t6r:
        n_low = sum(r["linveh_soil_over_rigid"] < 1 for r in t6r)
        n_seed = sum(r["seed_soil_over_rigid"] < 1 for r in t6r)
        lv = [r["linveh_soil_over_rigid"] for r in t6r]
        sd = [r["seed_soil_over_rigid"] for r in t6r]
        sec.finding(f"Soil (Table 6, 3 mph soft): the soil model lowers {n_low} of {len(t6r)} linveh RMS values "
                    f"(soil/rigid {num(min(lv)):.2f}-{num(max(lv)):.2f}); the seed's soil lowers {n_seed} of {len(t6r)} "
                    f"({num(min(sd)):.2f}-{num(max(sd)):.2f})"
                    + (": in both the soft ground isolates the vehicle." if n_low == n_seed == len(t6r) else "."))
    act = {}
    for r in rec:
        if r["input"] == "actual":
            act.setdefault("hard" if r["condition"] == "hard" else "soft", []).append(r["ratio"])
    if "hard" in act and "soft" in act:
        sec.finding(f"Trailer on the seed's digitized traces: linveh/seed RMS {num(min(act['hard'])):.2f}-"
                    f"{num(max(act['hard'])):.2f} on the hard trailer lane but {num(min(act['soft'])):.2f}-"
                    f"{num(max(act['soft'])):.2f} on the soft centre lane. Most likely reason: the soft trace departs "
                    f"from CΩ⁻² at short wavelengths (Ω²·PSD {num(c_hi):.2e} ft at 0.3-1.2 cycle/ft against "
                    f"{num(c_lo):.2e} ft at 0.1-0.3, {num(c_hi / c_lo):.1f}×), which the seed's undescribed tape preprocessing may have removed."
                    + _spacing_sentence(spacing))


def _spacing_sentence(spacing):
    if not spacing:
        return ""
    r15 = [x for (label, _), v in spacing.items() if label.startswith("centre lane, every 3rd") for x in v]
    r5 = [x for (label, _), v in spacing.items() if label.startswith("centre lane, 5 in") for x in v]
    return (f" Measured: the same runs on the 15 in versions of that trace (every third point) give "
            f"{num(min(r15)):.2f}-{num(max(r15)):.2f} of the seed instead of {num(min(r5)):.2f}-{num(max(r5)):.2f} (spacing table): "
            "the seed's simulation most likely saw the profile at 15 in spacing or smoothed; linveh keeps the "
            "5 in trace as surveyed.")


def build(ctx) -> Section:
    """Build the time-domain section (about 20-60 s; ``ctx.quick`` shortens the runs)."""
    from ..nonlinear import table_2_check
    sec = Section("Nonlinear time-domain simulation (Appendix E)")
    sec.text("Runs of `linveh.simulate` (exact piecewise-affine integrator, 1 ms internal step, "
             "tire force limited to compression, the dynamic soil of Section 4.1 / Appendix B on the "
             "'with soil' runs). Random inputs: the MIMIC generator of Table E-1 (Gaussian numbers "
             "held 0.01 s, integrated), 25 s with the first 5 s dropped as in the "
             f"seed, averaged over {_N_SEEDS} seeded realizations (numpy seeds {_SEED}..{_SEED + _N_SEEDS - 1}; the column spread_between_seeds_pct is the relative standard deviation between them); actual inputs: the seed's digitized traces (soft centre lane, hard trailer lane) "
             "over their length, 200 rad/s lag on every input. The PSD figure uses the first realization.")
    t2 = Table("table_2_soil", "Table 2 soil parameters from Table B-3 constants (linveh vs seed)",
               ["vehicle", "quantity", "unit", "linveh", "seed", "ratio"])
    for r in table_2_check():
        t2.add(r["vehicle"], r["quantity"], r["unit"], r["linveh"], r["seed"], r["ratio"])
    t2.notes = ("m_e = c1 rho (A/pi)^1.5, C_s = (A/pi) b0 sqrt(E rho / (2(1+nu))) with E = 0.7e6 lb/ft² "
                "(middle of Table B-3); truck P from the Appendix B scaling (995 lb/in; Table 2 rounds to "
                "1000); R as printed (engineering estimate). Memory decay length RT = tire radius.")
    sec.table(t2)
    rand, act = run_table_e3(ctx, quick=ctx.quick)
    e3 = sec.table(_e3_table(rand, act))
    sec.table(_t5_table(rand, act))
    t6 = sec.table(_t6_table(rand, act))
    ctx.progress("timedomain: Figure 55 and PSDs")
    f55, s55 = _fig55(ctx, act)
    sec.figure(f55)
    fpsd, tpsd = _psd_fig(ctx, rand)
    sec.figure(fpsd)
    sec.table(tpsd)
    rr = [r for r in e3.rows if r[1] == "random" and r[2] != "soft"]
    ra = [r for r in e3.rows if r[1] == "actual"]
    med = lambda rows: float(np.median([r[9] for r in rows])) if rows else float("nan")
    soil_dir = all(r[8] < 1.0 for r in t6.rows if r[8] is not None)
    from ..terrain import seed_profile, psd as _ppsd
    _sp = _ppsd(seed_profile("soft", "center"))
    _c = np.asarray(_sp.psd) * np.asarray(_sp.f) ** 2
    c_lo = float(np.median(_c[(_sp.f > 0.1) & (_sp.f < 0.3)]))
    c_hi = float(np.median(_c[(_sp.f > 0.3) & (_sp.f < 1.2)]))
    sim_lin = {ch: sv.TABLE_E3_RANDOM["trailer"][("soft-nosoil", 3.0)][ch] / sv.TABLE_D5["trailer"][("soft", 3.0)][ch]
               for ch in _CH["trailer"]}
    e3.notes = (
        f"Median linveh/seed ratio: random rigid rows {num(med(rr)):.2f}, random soil rows "
        f"{num(med([r for r in e3.rows if r[1] == 'random' and r[2] == 'soft'])):.2f}, actual-profile rows "
        f"{num(med(ra)):.2f}. Reasons as far as linveh can tell: (1) on a rigid surface without separation "
        "linveh's simulation is its linear model (tested: equal to `predict_rms` within statistical "
        "error), and linveh's linear model reproduces Table D-5 for the trailer. The seed's own "
        "simulation is not its linear model: trailer soft no-soil simulation / Table D-5 = "
        + ", ".join(f"{ch} {num(v):.2f}" for ch, v in sim_lin.items()) +
        " (and truck hard bounce .045 vs .110). The body ratio is close to sqrt(2), as if the seed's "
        "held random numbers had twice the variance of sigma = 2 pi sqrt(C V / (2 DT)) (a one- vs "
        "two-sided PSD convention in the garbled sigma line of Table E-1), but the wheel channel does "
        "not follow, so this stays a hypothesis; linveh keeps the sigma that gives G(f) = C V / f². "
        "(2) The seed's rows are one realization of 20 s; the spread between linveh's seeds shows the "
        "random error of such a number (3-11 %). (3) Actual profile: linveh reads the raw rod-and-transit "
        "heights (not detrended) with linear interpolation; on the hard trailer lane linveh is within "
        "10 % of the seed, on the soft centre lane about 2x higher: the seed's actual-profile rows are "
        "lower than its random rows, linveh's higher. The soft trace has much more short-wavelength "
        f"content than C Omega^-2: Omega² x PSD = {num(c_lo):.2e} ft at 0.1-0.3 cycles/ft but {num(c_hi):.2e} ft "
        "at 0.3-1.2 cycles/ft (wavelengths under 3 ft, i.e. above 1.5 Hz at 3 mph: body and wheel "
        "modes); the seed's tape preprocessing (smoothing, detrending) that might have removed it is "
        "not described. (4) Soil parameters are the average ones (the course firms up "
        "towards its end, Appendix B).")
    t6.notes += (f" With soil every linveh RMS is {'lower' if soil_dir else 'NOT always lower'} than "
                 "without (the seed's direction: the soil isolates).")
    tsp, spacing = _spacing_table(ctx)
    sec.table(tsp)
    tfd, fd_ratios = _fd_actual_table(act)
    sec.table(tfd)
    sec.finding(f"Frequency domain on the actual traces (`linveh.predict_rms(profile, speed)`): the linear "
                "prediction driven by each trace's measured spectrum gives "
                f"{num(min(fd_ratios)):.2f}-{num(max(fd_ratios)):.2f} of the simulation on the same trace (rigid runs), "
                "so the soft centre lane's high actual-profile RMS is a property of the trace's spectrum, "
                "visible without a time-domain run.")
    _findings(sec, e3, t6, sim_lin, c_lo, c_hi, spacing)
    sec.text(f"Figure 55 (240-250 ft): mean predicted sinkage {num(s55['mean_sinkage_in']):.2f} in, mean "
             f"residual rut {num(s55['mean_rut_in']):.2f} in (= Y_max (1 - P/R)), max sinkage "
             f"{num(s55['max_sinkage_in']):.2f} in. The seed's measured sinkage exists only as a plot; the seed "
             "also found the computed residual sinkage larger than measured near the firmer end of the course.")
    return sec
