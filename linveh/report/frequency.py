"""Report section: frequency-domain random response (the seed's Appendix D).

Tables: Table D-5 (= the "Linear Model" rows of Table 4) beside the seed, with
ratios and the field values of Table C-1; the √C / √V consistency of the seed's
own table; Table A-6 (left/right correlation +1, 0, −1); the truck re-run with the
measured lane correlation (Table A-5 and the traces themselves). Figures: output
PSDs after Figures D-3 to D-11, and the measured left/right coherency.
"""

from __future__ import annotations

import numpy as np

from .core import Section, Table, ratio, num
from linveh.models import structure
from linveh.plotstyle import decade_labels, psd_unit, unit_label
from linveh.units import mph_to_in_s
from linveh.data import seed_values as sv
from linveh.frequency import predict_psd, predict_rms
from linveh.comfort import comfort_reaction

TITLE = "Frequency-domain random response (Appendix D)"

_UNITS = {"bounce": "g", "pitch": "rad/s^2", "roll": "rad/s^2", "wheel": "g"}
_CH = {"truck": ("bounce", "pitch", "roll"), "trailer": ("bounce", "pitch", "wheel")}
_LANE_TRIM_FT = {"hard": 50.0, "soft": 0.0}   # Appendix A.3: centre 300 ft of the hard traces

# Our reading of the numbering of Figures D-3..D-11: the text confirms only D-3
# (truck c.g. bounce at 3 mph, hard and soft scales); the OCR keeps the group
# captions "PSD'S OF TRUCK CG ACCELERATIONS" / "PSD'S OF TRAILER ACCELERATIONS".
_FIGS = [
    ("D-3", "truck", "bounce", [("soft", 3.0), ("hard", 3.0)]),
    ("D-4", "truck", "pitch", [("soft", 3.0), ("hard", 3.0)]),
    ("D-5", "truck", "roll", [("soft", 3.0), ("hard", 3.0)]),
    ("D-6", "truck", "bounce", [("hard", 6.0)]),
    ("D-7", "truck", "pitch", [("hard", 6.0)]),
    ("D-8", "truck", "roll", [("hard", 6.0)]),
    ("D-9", "trailer", "bounce", [("soft", 3.0), ("hard", 3.0), ("hard", 6.0)]),
    ("D-10", "trailer", "pitch", [("soft", 3.0), ("hard", 3.0), ("hard", 6.0)]),
    ("D-11", "trailer", "wheel", [("soft", 3.0), ("hard", 3.0), ("hard", 6.0)]),
]


def _lane(surface, lane):
    """Detrended seed trace (λ = 5 m), trimmed as in Appendix A.3; 15 in spacing."""
    from linveh.terrain import detrend, seed_profile
    p = detrend(seed_profile(surface, lane))
    if p.spacing_ft < 1.0:                      # the 5 in centre traces: every 3rd point
        p = p.decimate(3)
    return p.trim(_LANE_TRIM_FT[surface])


def _lane_pairs(surface):
    from linveh.terrain import cross_spectrum
    lanes = ("left", "trailer", "right") if surface == "hard" else ("left", "center", "right")
    P = {ln: _lane(surface, ln) for ln in lanes}
    pairs = [(lanes[0], lanes[1]), (lanes[1], lanes[2]), (lanes[0], lanes[2])]
    out = {}
    for a, b in pairs:
        pa, pb = P[a], P[b]
        out[(a, b)] = cross_spectrum(pa, pb)
    return out


def _table_d5(ctx, sv, predict_rms):
    t = Table("table_D5", "Table D-5 / Table 4 \"Linear Model\" rows: RMS accelerations from the "
              "frequency domain (band 0.318-31.8 Hz, uncorrelated left/right tracks)",
              ["vehicle", "surface", "C_ft", "speed_mph", "channel", "unit", "linveh_rms",
               "seed_D5_rms", "ratio", "seed_measured_C1_rms", "ratio_linveh_to_measured"])
    got = {}
    for veh in ("truck", "trailer"):
        for (surface, speed), ref in sv.TABLE_D5[veh].items():
            r = predict_rms(sv.C_LINEAR[surface], speed, vehicle=veh)
            got[(veh, surface, speed)] = r
            for ch in _CH[veh]:
                meas = sv.TABLE_C1[veh][(surface, speed)][ch]
                t.add(veh, surface, sv.C_LINEAR[surface], speed, ch, _UNITS[ch], r[ch], ref[ch],
                      ratio(r[ch], ref[ch]), meas, ratio(r[ch], meas))
    tr = [abs(row[8] - 1) for row in t.rows if row[0] == "trailer"]
    tk = [abs(row[8] - 1) for row in t.rows
          if row[0] == "truck" and row[3] == 3.0 and row[4] in ("pitch", "roll")]
    b = {k: got[("truck",) + k]["bounce"] for k in (("soft", 3.0), ("hard", 3.0), ("hard", 6.0))}
    t.notes = (
        "Table 4's \"Linear Model\" rows print the same numbers as Table D-5, so one table serves both. "
        f"Trailer: every cell within {num(100 * max(tr)):.1f} % of the seed (test tolerance 4 %). "
        f"Truck pitch and roll at 3 mph: within {num(100 * max(tk)):.1f} % (tolerance 5 %). "
        f"**Truck bounce on the hard surface is off** (linveh {num(b[('hard', 3.0)]):.3f} g vs the seed's "
        f".110 at 3 mph, {num(b[('hard', 6.0)]):.3f} vs .137 at 6 mph) while the soft value agrees "
        f"({num(b[('soft', 3.0)]):.3f} vs .139): the seed's hard-surface bounce is not consistent with its own "
        "soft-surface bounce under the √C scaling that any linear model obeys (next table); linveh was not "
        "tuned toward it. The seed's own soft entry scaled by √C, "
        f"{num(sv.TABLE_D5['truck'][('soft', 3.0)]['bounce']):.3f}/{num(np.sqrt(sv.C_LINEAR['soft'] / sv.C_LINEAR['hard'])):.2f} = "
        f"{num(sv.TABLE_D5['truck'][('soft', 3.0)]['bounce'] / np.sqrt(sv.C_LINEAR['soft'] / sv.C_LINEAR['hard'])):.3f} g, "
        f"agrees with linveh's {num(b[('hard', 3.0)]):.3f} g; the most likely reason is an error in the seed's "
        "hard-surface truck bounce entries (both are near the soft value). "
        "The truck pitch at 6 mph is also low (ratio "
        f"{num(got[('truck', 'hard', 6.0)]['pitch'] / sv.TABLE_D5['truck'][('hard', 6.0)]['pitch']):.2f}) while roll at "
        "6 mph agrees: the seed's 6/3 mph pitch ratio (1.46) differs from linveh's; the cause is not "
        "identifiable from the printed data (the seed's lag, band or integration grid for that run are not "
        "given). The last two columns compare with the field RMS of Table C-1 (estimated from APD plots): "
        "like the seed, the linear model over-predicts most channels.")
    return t, got


def _table_consistency(sv, got):
    c_ratio = sv.C_LINEAR["soft"] / sv.C_LINEAR["hard"]
    t = Table("table_D5_consistency", "Self-consistency of Table D-5: RMS ∝ √C at fixed speed "
              "(soft/hard at 3 mph) and the 6/3 mph ratio on the hard surface",
              ["vehicle", "channel", "sqrt_C_ratio", "seed_soft_over_hard_3mph", "seed_over_sqrtC",
               "linveh_soft_over_hard_3mph", "seed_6_over_3mph_hard", "linveh_6_over_3mph_hard"])
    for veh in ("truck", "trailer"):
        d5 = sv.TABLE_D5[veh]
        for ch in _CH[veh]:
            s = d5[("soft", 3.0)][ch] / d5[("hard", 3.0)][ch]
            ls = got[(veh, "soft", 3.0)][ch] / got[(veh, "hard", 3.0)][ch]
            t.add(veh, ch, float(np.sqrt(c_ratio)), s, s / np.sqrt(c_ratio), ls,
                  d5[("hard", 6.0)][ch] / d5[("hard", 3.0)][ch],
                  got[(veh, "hard", 6.0)][ch] / got[(veh, "hard", 3.0)][ch])
    tb = sv.TABLE_D5["truck"]
    t.notes = (
        f"A linear model's output PSDs are proportional to C, so at a fixed speed the RMS ratio soft/hard must be "
        f"√(.000232/.000014) = {num(np.sqrt(c_ratio)):.2f} for every channel; linveh's is exactly that. The seed's "
        f"table holds it within 3 % for the trailer and for truck pitch and roll, but **not for truck bounce: "
        f"{num(tb[('soft', 3.0)]['bounce']):.3f}/{num(tb[('hard', 3.0)]['bounce']):.3f} = "
        f"{num(tb[('soft', 3.0)]['bounce'] / tb[('hard', 3.0)]['bounce']):.2f} instead of {num(np.sqrt(c_ratio)):.2f}** — "
        "Table D-5 is not self-consistent there. For the trailer (one input, white road rate) RMS ∝ √V, "
        "6/3 mph = √2 = 1.41, which the seed's trailer columns show; the truck's ratio differs from √2 "
        "through the wheelbase lag.")
    return t


def _table_a6(sv, predict_rms, C):
    t = Table("table_A6", "Table A-6: effect of left/right profile correlation on vehicle vibration "
              "(normalized to zero correlation; linveh: M37 truck, hard surface, 3 mph, with the wheelbase lag)",
              ["correlation", "seed_roll", "seed_bounce", "two_wheel_roll", "two_wheel_bounce",
               "linveh_truck_roll", "linveh_truck_bounce", "linveh_truck_pitch"], resolution=1e-6)
    r0 = predict_rms(C, 3.0, vehicle="truck", coherence=0.0)
    for rho in (+1, 0, -1):
        r = predict_rms(C, 3.0, vehicle="truck", coherence=float(rho))
        roll_s, bounce_s = sv.TABLE_A6[rho]
        t.add(rho, roll_s, bounce_s, float(np.sqrt(1 - rho)), float(np.sqrt(1 + rho)),
              r["roll"] / r0["roll"], r["bounce"] / r0["bounce"], r["pitch"] / r0["pitch"])
    t.notes = ("The seed's two-wheel analysis gives roll ∝ √(1−ρ) and bounce ∝ √(1+ρ). For the left-right "
               "symmetric truck the same holds exactly even with the front/rear lag, and pitch follows bounce: "
               "bounce and pitch see only (L+R)/2, whose spectrum is G(1+ρ)/2, and roll only L−R, with 2G(1−ρ), "
               "at the front and (delayed) at the rear alike. With ρ = +1 the roll vanishes (tested): the "
               "computed ratio is the square root of a round-off residue, ~1e-9, so entries below 1e-6 "
               "(the table's resolution) are written as 0.")
    return t


def _table_lanes(ctx, sv, predict_rms, got):
    ctx.progress("frequency: left/right cross spectra of the seed traces")
    cs = {}
    pair_rows = Table("table_A5_lane_rho", "Table A-5: correlation coefficients between profile lanes "
                      "(detrended, λ = 5 m; hard: centre 300 ft; 15 in spacing)",
                      ["surface", "lane_a", "lane_b", "linveh_rho", "seed_A5_rho_as_read", "ratio"])
    for surface in ("hard", "soft"):
        pairs = _lane_pairs(surface)
        for k, ((a, b), c) in enumerate(pairs.items()):
            seed_rho = sv.TABLE_A5[surface][k]
            pair_rows.add(surface, a, b, c.rho, seed_rho, ratio(c.rho, seed_rho))
        cs[surface] = pairs[[k for k in pairs if k[0] == "left" and k[1] == "right"][0]]
    pair_rows.notes = ("The OCR lost Table A-5's row labels; `seed_values.TABLE_A5` reads them as (adjacent, "
                       "adjacent, outer pair) with the left-right (outer) pair least correlated. linveh's "
                       "left-right coefficient from the traces is set beside the third row; where it is closer "
                       "to another row, the seed's row order is the likely difference.")
    t = Table("table_truck_lane_correlation", "Truck RMS with the measured left/right correlation beside the "
              "uncorrelated prediction (band 0.318-31.8 Hz)",
              ["surface", "speed_mph", "channel", "unit", "uncorrelated", "rho_A5_outer", "rho_traces",
               "measured_coherency", "seed_D5", "seed_measured_C1"])
    for (surface, speed) in sv.RUNS:
        C = sv.C_LINEAR[surface]
        rho_a5 = sv.TABLE_A5[surface][2]
        ra = predict_rms(C, speed, vehicle="truck", coherence=rho_a5)
        rt = predict_rms(C, speed, vehicle="truck", coherence=cs[surface].rho)
        rm = predict_rms(C, speed, vehicle="truck", coherence=cs[surface])
        r0 = got[("truck", surface, speed)]
        for ch in _CH["truck"]:
            t.add(surface, speed, ch, _UNITS[ch], r0[ch], ra[ch], rt[ch], rm[ch],
                  sv.TABLE_D5["truck"][(surface, speed)][ch], sv.TABLE_C1["truck"][(surface, speed)][ch])
    fmax = {s: float(cs[s].f[-1]) for s in cs}
    # where the correlation sits: mean Re γ below / inside the wavenumbers the band covers at 3 mph
    om_lo, mean_co = _band_coherence(cs)
    t.notes = (
        "Columns: ρ constant from Table A-5's outer pair (hard .574, soft .285); ρ constant from linveh's "
        f"left-right traces (hard {num(cs['hard'].rho):.3f}, soft {num(cs['soft'].rho):.3f}); and the measured coherency "
        "γ(Ω) = co − j·quad of the left/right cross spectrum (one-segment periodogram, Hamming spectral "
        f"window), evaluated at Ω = f/V. The traces resolve Ω ≤ {num(fmax['hard']):.2f} cycles/ft (f ≤ 1.8 Hz at "
        "3 mph); above that γ is taken as 0 (the seed's assumption), not extrapolated. "
        "A constant positive ρ raises bounce and pitch by √(1+ρ) and lowers roll by √(1−ρ) (Table A-6), the "
        "direction the seed expected (Appendix A.3) and the direction of the field data (Table C-1) for roll. "
        "The wavenumber-resolved coherency changes much less, and is the better estimate: the correlation of "
        f"the traces sits in waves longer than 1/{num(om_lo):.3f} = {num(1 / om_lo):.0f} ft, below the band at 3 mph "
        f"(mean Re γ there: hard {num(mean_co['hard'][0]):.2f}, soft {num(mean_co['soft'][0]):.2f}), while over "
        f"{num(om_lo):.3f}-{num(fmax['hard']):.2f} cycles/ft, the part of the band the traces resolve at 3 mph, the mean "
        f"Re γ is {num(mean_co['hard'][1]):.2f} (hard) and {num(mean_co['soft'][1]):.2f} (soft). A single ρ is dominated "
        "by the long waves (P ∝ Ω⁻²), so the seed's constant-ρ reasoning of Table A-6 overstates the effect "
        "of lane correlation on the vehicle; left/right correlation does not explain the seed's over-prediction "
        "of roll (Table C-1).")
    return pair_rows, t, cs


#: Linear-frequency zoom of the truck PSD figures (Hz): the wheelbase notches, spaced V/wheelbase
#: (0.47 Hz at 3 mph), merge into a band on the log axis above about 5 Hz.
_ZOOM_HZ = (5.0, 12.0)


def _wheelbase_in():
    x = structure("truck").tire_x_in
    return float(np.max(x) - np.min(x))


def _psd_figure(ctx, sv, predict_psd, fig_no, veh, ch, runs, wheelbase_in):
    """One "after Figure D-n" PSD figure; truck figures get a linear-frequency zoom of the notches."""
    from matplotlib.figure import Figure
    zoom = veh == "truck"
    fig = Figure(figsize=(6.4, 5.6 if zoom else 3.6))
    axes = fig.subplots(2, 1, height_ratios=[1.25, 1]) if zoom else [fig.add_subplot(1, 1, 1)]
    ax = axes[0]
    unit = psd_unit(_UNITS[ch])
    for k, (surface, speed) in enumerate(runs):
        C = sv.C_LINEAR[surface]
        p = predict_psd(C, speed, vehicle=veh)
        rms = p.rms()[ch]
        ax.loglog(p.f_hz, p.psd[ch], lw=0.7, color=f"C{k}",
                  label=f"{surface} (C = {num(C):g} ft), {num(speed):g} mph: RMS {num(rms):.3g} "
                        f"(seed {num(sv.TABLE_D5[veh][(surface, speed)][ch]):.3g}) {unit_label(_UNITS[ch])}")
        if zoom:
            fz = np.linspace(*_ZOOM_HZ, 1400)
            pz = predict_psd(C, speed, vehicle=veh, f_hz=fz)
            axes[1].semilogy(fz, pz.psd[ch], lw=0.8, color=f"C{k}")
    ax.set_xlabel("frequency (Hz = cps)", fontsize=8)
    ax.set_ylabel(f"{ch} PSD ({unit})", fontsize=8)
    ax.set_title(f"after Figure {fig_no}: {veh} {ch} acceleration PSD", fontsize=9)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=6.5, loc="lower left")
    cap = ""
    if zoom:
        ax.axvspan(*_ZOOM_HZ, color="0.85", zorder=0, lw=0)
        az = axes[1]
        speeds = sorted({v for _, v in runs})
        spacing = [mph_to_in_s(v) / wheelbase_in for v in speeds]
        az.set_xlim(*_ZOOM_HZ)
        az.set_xlabel("frequency (Hz, linear axis)", fontsize=8)
        az.set_ylabel(f"{ch} PSD ({unit})", fontsize=8)
        az.set_title(f"zoom {num(_ZOOM_HZ[0]):g}-{num(_ZOOM_HZ[1]):g} Hz (shaded above): wheelbase notches every "
                     + ", ".join(f"{num(d):.2f} Hz" for d in spacing) + " (V/wheelbase at "
                     + ", ".join(f"{num(v):g}" for v in speeds) + " mph)", fontsize=8)
        az.grid(True, which="major", alpha=0.3)
        cap = (f" Lower panel: {num(_ZOOM_HZ[0]):g}-{num(_ZOOM_HZ[1]):g} Hz on a linear frequency axis (1400 points), "
               "where the notches of the front-to-rear lag (spacing V/wheelbase, wheelbase "
               f"{num(wheelbase_in):g} in) merge into a band on the log axis.")
    for a in axes:
        a.tick_params(labelsize=7)
        decade_labels(a)
    fig.subplots_adjust(hspace=0.45)
    return ctx.savefig(fig, f"fig_{fig_no.replace('-', '')}_{veh}_{ch}",
                       f"After Figure {fig_no}: {veh} {ch} acceleration PSD "
                       f"({', '.join(f'{s} {num(v):g} mph' for s, v in runs)}), linveh linear model, "
                       "uncorrelated left/right tracks. The numbering of D-4..D-11 is our reading." + cap)


def _figures(ctx, sv, predict_psd, cs):
    from matplotlib.figure import Figure
    wb = _wheelbase_in()
    figs = [_psd_figure(ctx, sv, predict_psd, fig_no, veh, ch, runs, wb) for fig_no, veh, ch, runs in _FIGS]
    if cs is None:
        return figs
    # truck PSDs with and without the measured correlation
    fig = Figure(figsize=(6.5, 6.0))
    axes = fig.subplots(3, 1, sharex=True)
    for i, ch in enumerate(_CH["truck"]):
        ax = axes[i]
        for lab, coh in (("uncorrelated", 0.0), ("ρ = .574 (Table A-5)", sv.TABLE_A5["hard"][2]),
                         ("measured γ(Ω)", cs["hard"])):
            p = predict_psd(sv.C_LINEAR["hard"], 3.0, vehicle="truck", coherence=coh)
            ax.loglog(p.f_hz, p.psd[ch], lw=0.7, label=lab)
        ax.set_ylabel(f"{ch} PSD ({psd_unit(_UNITS[ch])})", fontsize=8)
        ax.grid(True, which="major", alpha=0.3)
        ax.tick_params(labelsize=7)
        decade_labels(ax)
    axes[-1].set_xlabel("frequency (Hz)")
    h, lab = axes[0].get_legend_handles_labels()
    fig.legend(h, lab, loc="upper center", ncol=3, fontsize=7, frameon=False)
    fig.subplots_adjust(top=0.93, hspace=0.12)
    figs.append(ctx.savefig(fig, "fig_truck_lane_correlation",
                            "Truck acceleration PSDs on the hard surface at 3 mph: uncorrelated tracks (the seed's "
                            "Appendix D), constant ρ = .574, and the measured left/right coherency."))
    fig = Figure(figsize=(6.0, 3.6))
    ax = fig.add_subplot(1, 1, 1)
    for s in ("hard", "soft"):
        ax.plot(cs[s].f, cs[s].co, lw=0.9, label=f"{s}: co-spectrum (normalized), ρ = {num(cs[s].rho):.3f}")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("wavenumber Ω (cycles/ft)")
    ax.set_ylabel("Re γ (dimensionless)")
    ax.set_ylim(-1.05, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
    figs.append(ctx.savefig(fig, "fig_lane_coherency", "Normalized left/right co-spectrum of the seed traces "
                            "(after Tables A-14/A-15), used as the measured coherency γ(Ω)."))
    return figs


def build(ctx) -> Section:
    """Build the section (tables and figures listed in the module docstring)."""

    sec = Section(TITLE)
    sec.text(
        "linveh reproduces the seed's linear prediction: the road elevation under each tire has the one-sided "
        "PSD G(f) = C·V/f² (ft²/Hz; C in ft, V in ft/s), the rear tires see the front tires' profile delayed "
        "by wheelbase/V (112 in), left and right tracks are uncorrelated unless stated, and the output PSDs are "
        "S_y = H·S_u·Hᴴ with H from the models of the symbolic derivation (Tables D-1, D-3; tire half-track "
        "31 in, a linveh choice). RMS values integrate the PSD over 0.318-31.8 Hz (2-200 rad/s, Appendix C) on "
        "a log grid (400 points/decade) merged with a linear grid resolving the lag ripple (16 points per "
        "V/wheelbase); doubling both changes no RMS by more than 0.1 % (tested). Parseval: ∫PSD df over all "
        "frequencies equals the Lyapunov variance for white road velocity within 1e-5 for every output without "
        "a direct road-velocity feedthrough (tested).")
    ctx.progress("frequency: Table D-5")
    t5, got = _table_d5(ctx, sv, predict_rms)
    sec.table(t5)
    sec.table(_table_consistency(sv, got))
    ctx.progress("frequency: Table A-6")
    sec.table(_table_a6(sv, predict_rms, sv.C_LINEAR["hard"]))
    try:
        pairs, lanes, cs = _table_lanes(ctx, sv, predict_rms, got)
    except (FileNotFoundError, TypeError, ValueError) as e:
        sec.text(f"**Measured lane correlation not computed**: the seed traces could not be read ({e}).")
        cs = None
    else:
        sec.table(pairs)
        sec.table(lanes)
    ctx.progress("frequency: figures D-3..D-11")
    for fig in _figures(ctx, sv, predict_psd, cs):
        sec.figure(fig)
    _findings(sec, sv, t5, got, lanes if cs is not None else None, cs)
    _comfort_table(sec, sv)
    return sec


def _band_coherence(cs):
    """Lowest wavenumber of the band at 3 mph (cycles/ft) and, per surface, the mean Re γ of the traces
    below it and inside it (up to the traces' resolution)."""
    om_lo = 0.318 / (3.0 * 5280 / 3600)                           # cycles/ft
    mean_co = {s: (float(np.mean(cs[s].co[cs[s].f < om_lo])), float(np.mean(cs[s].co[cs[s].f >= om_lo])))
               for s in cs}
    return om_lo, mean_co


def _lane_verdict(records, cs):
    """The lane-correlation conclusion from the records of ``table_truck_lane_correlation``.

    Returns a dict: ``max_change`` (largest |RMS with the measured coherency / uncorrelated − 1| over the
    truck channels and runs), ``roll_rho`` ((min, max) roll scaling with a constant ρ), ``measured_over_linear``
    (largest Table C-1 roll / uncorrelated linveh roll), ``explains`` (whether the measured coherency could
    account for the roll over-prediction), ``band_gamma`` ({surface: mean Re γ inside the band at 3 mph}) and
    ``rho`` ({surface: constant ρ of the traces}).
    """
    ch_m = max(abs(r["measured_coherency"] / r["uncorrelated"] - 1) for r in records)
    roll = [r for r in records if r["channel"] == "roll"]
    roll_rho = [r[k] / r["uncorrelated"] for r in roll for k in ("rho_A5_outer", "rho_traces")]
    meas = max(r["seed_measured_C1"] / r["uncorrelated"] for r in roll)
    _, mean_co = _band_coherence(cs)
    return dict(max_change=ch_m, roll_rho=(min(roll_rho), max(roll_rho)), measured_over_linear=meas,
                explains=not meas < 1 - ch_m, band_gamma={s: v[1] for s, v in mean_co.items()},
                rho={s: float(cs[s].rho) for s in cs})


class _Quiet:
    """Stand-in context without progress output (for :func:`lane_correlation_summary`)."""

    def progress(self, msg):
        pass


def lane_correlation_summary():
    """The frequency section's lane-correlation verdict, computed afresh (see :func:`_lane_verdict`).

    For other sections (the diagnosis) that must compare their conclusion with this one; the
    sections may be built in separate processes, so nothing is shared at run time.
    """
    got = {("truck", s, v): predict_rms(sv.C_LINEAR[s], v, vehicle="truck") for s, v in sv.RUNS}
    _, lanes, cs = _table_lanes(_Quiet(), sv, predict_rms, got)
    return _lane_verdict(lanes.records(), cs)


def lane_consistency_note(gamma_fit, n_values, summary=None):
    """Markdown note for a section that selects a constant lane coherence (the diagnosis), set against this
    section's conclusion; ``None`` when the two agree.

    Parameters
    ----------
    gamma_fit : float
        The constant left/right coherency the other section fitted (dimensionless).
    n_values : int
        Number of measured values it was fitted to.
    summary : dict, optional
        :func:`lane_correlation_summary` (computed if omitted).

    Returns
    -------
    (str, str) or None
        The paragraph and a one-sentence finding.
    """
    v = summary or lane_correlation_summary()
    if v["explains"]:
        return None
    a5 = sv.TABLE_A5
    above = [f"{s} {num(x):.3f}" for s, x in (("hard", a5["hard"][2]), ("soft", a5["soft"][2])) if gamma_fit > x]
    bg = v["band_gamma"]
    para = (
        "**Two sections, two conclusions on lane correlation.** The frequency section (Appendix D, truck lane "
        "correlation table) finds that lane correlation does not explain the truck's roll over-prediction: with "
        f"the surveyed traces' own left/right coherency γ(Ω) the truck RMS moves at most {num(100 * v['max_change']):.0f} % "
        f"from the uncorrelated prediction, while the measured roll (Table C-1) is at most "
        f"{num(v['measured_over_linear']):.2f} × linveh's. This diagnosis selects lane_coherence with a constant γ = {num(gamma_fit):.2f}. **Believe the "
        "frequency section on the cause.** It uses the profiles themselves, wavenumber by wavenumber: inside the "
        f"band the traces' mean Re γ is {num(bg['hard']):+.2f} (hard) and {num(bg['soft']):+.2f} (soft); their single ρ "
        f"({num(v['rho']['hard']):.2f} hard, {num(v['rho']['soft']):.2f} soft) comes from waves longer than the band sees. "
        f"The diagnosis fits one constant γ to {n_values} RMS values of Table C-1 and sees no profile: there γ is "
        "the one parameter that lowers roll against bounce and pitch, so it absorbs any cause of that pattern "
        "(suspension friction, the measurement chain, linveh's own departure from Table D-5's truck bounce). "
        + (f"Its γ = {num(gamma_fit):.2f} is above the traces' in-band coherence"
           + (f" and above Table A-5's outer-lane ρ ({', '.join(above)})" if above else "") + ". "
           if gamma_fit > max(bg.values()) else "")
        + "Read the selection as \"the measured roll is low relative to bounce and pitch\", not as evidence "
        "that the lanes are correlated.")
    finding = (f"Lane correlation, two sections: the diagnosis's lane_coherence (γ = {num(gamma_fit):.2f}, fitted to "
               f"{n_values} RMS values) contradicts the frequency section, which finds from the surveyed traces "
               f"(in-band Re γ {num(bg['hard']):+.2f} hard, {num(bg['soft']):+.2f} soft) that lane correlation does not "
               "explain the roll over-prediction; the frequency section's profile data are the better evidence, "
               "the selection only says that measured roll is low relative to bounce and pitch.")
    return para, finding


def _findings(sec, sv, t5, got, lanes, cs=None):
    """Key findings from Table D-5, its √C consistency and the lane-correlation table."""
    rec = t5.records()
    tr = max(abs(r["ratio"] - 1) for r in rec if r["vehicle"] == "trailer")
    tk = max(abs(r["ratio"] - 1) for r in rec if r["vehicle"] == "truck" and r["speed_mph"] == 3.0
             and r["channel"] in ("pitch", "roll"))
    p6 = next(r["ratio"] for r in rec if r["vehicle"] == "truck" and r["surface"] == "hard"
              and r["speed_mph"] == 6.0 and r["channel"] == "pitch")
    sec.finding(f"Table D-5 (linear RMS, uncorrelated tracks): every trailer entry within {num(100 * tr):.1f} % of the "
                f"seed; truck pitch and roll at 3 mph within {num(100 * tk):.1f} %; truck pitch at 6 mph (hard) is "
                f"{num(p6):.2f} × the seed's, a difference whose cause the printed data do not identify.")
    sq = float(np.sqrt(sv.C_LINEAR["soft"] / sv.C_LINEAR["hard"]))
    d5 = sv.TABLE_D5["truck"]
    seed_sh = d5[("soft", 3.0)]["bounce"] / d5[("hard", 3.0)]["bounce"]
    lin_sh = got[("truck", "soft", 3.0)]["bounce"] / got[("truck", "hard", 3.0)]["bounce"]
    hb = got[("truck", "hard", 3.0)]["bounce"]
    soft_r = got[("truck", "soft", 3.0)]["bounce"] / d5[("soft", 3.0)]["bounce"]
    consistent = abs(seed_sh / sq - 1) <= 0.03
    sec.finding(f"Truck bounce on the hard course: linveh {num(hb):.3f} g against the seed's "
                f"{num(d5[('hard', 3.0)]['bounce']):.3f} g at 3 mph. Any linear model's RMS scales with √C, so "
                f"soft/hard must be √(C_soft/C_hard) = {num(sq):.2f} (linveh: {num(lin_sh):.2f}); the seed's own "
                f"table gives {num(seed_sh):.2f}"
                + (", consistent." if consistent else
                   f", so its hard-course truck bounce is inconsistent with its soft one (which linveh "
                   f"matches: ratio {num(soft_r):.2f}), most likely an error in the seed's entry."))
    if lanes is None or cs is None:
        return
    v = _lane_verdict(lanes.records(), cs)
    sec.finding(f"Left/right lane correlation: with the traces' measured coherency γ(Ω) the truck RMS moves at "
                f"most {num(100 * v['max_change']):.0f} % from the uncorrelated prediction (a constant ρ, from Table A-5 "
                f"or from the traces, as in the seed's Table A-6 reasoning, would scale roll by "
                f"{num(v['roll_rho'][0]):.2f}-{num(v['roll_rho'][1]):.2f}, overstating the effect: the correlation sits in "
                f"waves longer than the band sees), while the measured roll (Table C-1) is at most "
                f"{num(v['measured_over_linear']):.2f} × linveh's: lane correlation "
                + ("could account for" if v["explains"] else "does not explain")
                + " the linear model's over-prediction of roll.")


def _comfort_table(sec, sv):
    """ISO 2631-1 Wk-weighted body acceleration at the seed's Table D-5 conditions (beyond the seed)."""
    f = np.geomspace(0.5, 80.0, 4000)
    t = Table("iso2631_comfort", "ISO 2631-1 frequency-weighted vertical body acceleration (Wk) at the seed's "
              "Table D-5 conditions (linear model, uncorrelated tracks)",
              ["vehicle", "surface", "speed_mph", "bounce_rms_g_0p318_31p8Hz", "a_w_Wk_m_s2_0p5_80Hz",
               "comfort_reaction_ISO2631_C23"],
              notes="Beyond the seed, which reports unweighted RMS: a_w = sqrt(∫ |W_k|² PSD df) over 0.5-80 Hz "
                    "(linveh.comfort; the weighting is tested against ISO 8041's reference values), and the "
                    "comfort reaction of ISO 2631-1 Annex C.2.3. The channel is the body c.g. vertical "
                    "acceleration (the seed's bounce), not the seat surface ISO 2631-1 asks for; the trailer "
                    "carries no occupant, its row shows the severity of the course.")
    rows = []
    for veh in ("trailer", "truck"):
        for (surface, speed) in sv.TABLE_D5[veh]:
            r = predict_psd(sv.C_LINEAR[surface], speed, vehicle=veh, f_hz=f)
            aw = r.weighted_rms("bounce", "Wk")
            rms_seed_band = predict_rms(sv.C_LINEAR[surface], speed, vehicle=veh)["bounce"]
            t.add(veh, surface, speed, rms_seed_band, aw, comfort_reaction(aw))
            rows.append((veh, surface, speed, aw))
    sec.table(t)
    tk = [r for r in rows if r[0] == "truck"]
    lo, hi = min(tk, key=lambda r: r[3]), max(tk, key=lambda r: r[3])
    sec.finding(f"ISO 2631-1 (beyond the seed): the truck body's Wk-weighted vertical acceleration ranges from "
                f"{num(lo[3]):.2f} m/s² ({lo[1]}, {num(lo[2]):g} mph: '{comfort_reaction(lo[3])}') to {num(hi[3]):.2f} m/s² "
                f"({hi[1]}, {num(hi[2]):g} mph: '{comfort_reaction(hi[3])}') in the linear model, at the body c.g. "
                "rather than the seat.")
