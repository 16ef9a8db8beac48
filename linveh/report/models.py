"""Report section "Linear models" (seed Appendix D, Tables D-1 to D-4).

Parameter tables (Tables D-1, D-3, with sources and linveh's choices), static
loads beside Table 3, modal tables beside Tables D-2 and D-4, the
road-elevation Bode figures (one per vehicle: truck bounce/pitch/roll from the
front and rear tires, the left-right mirror tires being equal by symmetry;
trailer bounce/pitch/wheel), the table of the 15 transfer functions and the
truck-trailer coupling check.
"""

from __future__ import annotations

import numpy as np

from .core import Section, Table, ratio, num
from ..models import VEHICLES, check_model, default_params, modal_table, output_units, structure
from ..transfer import bode, coupling_check, road_tfs, symmetric_tire_groups
from ..plotstyle import unit_label
from ..data import seed_values as sv
from ..frequency import predict_rms

_DEFS = ("undamped_hz", "damped_hz", "uncoupled_hz")


def _param_table(name, title, ps, notes):
    t = Table(name, title, ["parameter", "value", "unit", "source", "description"], notes=notes)
    for p in ps._p.values():
        t.add(p.name, p.value, p.unit, p.source, p.description)
    return t


def _best(row):
    if row.seed_hz is None:
        return None, {}
    errs = {d: abs(getattr(row, d) / row.seed_hz - 1.0) for d in _DEFS}
    return min(errs, key=errs.get), errs


def _modal_table(vehicle, name, title, seed_table):
    mt = modal_table(vehicle)
    cols = ["mode", "undamped_hz", "damped_hz", "damping_ratio", "uncoupled_hz", "clamped_hz",
            f"seed_hz ({seed_table})", "ratio_undamped", "ratio_damped", "ratio_uncoupled", "best_match",
            "mode_shape (" + ", ".join(mt.dofs) + ")"]
    t = Table(name, title, cols)
    wins = {}
    for r in mt.rows:
        best, _ = _best(r)
        if best:
            wins[best] = wins.get(best, 0) + 1
        t.add(r.mode, r.undamped_hz, r.damped_hz, r.damping_ratio, r.uncoupled_hz, r.uncoupled_clamped_hz,
              r.seed_hz, ratio(r.undamped_hz, r.seed_hz), ratio(r.damped_hz, r.seed_hz),
              ratio(r.uncoupled_hz, r.seed_hz), best.replace("_hz", "") if best else None,
              " ".join(f"{num(v):+.3f}" for v in r.shape))
    return t, mt, wins


def build(ctx) -> Section:
    """Build the section (see the module docstring)."""

    sec = Section("Linear models (Appendix D)")
    sec.text(
        "The truck (7 dof: body bounce, pitch, roll; front and rear solid axles, bounce and roll) and the "
        "trailer (2 dof: body c.g. and wheel bounce, body hinged at a fixed hitch 180 in ahead) are derived "
        "in `symbolic/` with sympy from the bodies' kinematics and the energies (Lagrange): the mass matrix "
        "is the Hessian of the kinetic energy, the element matrices S and T are Jacobians of the spring "
        "deflections, K and C Hessians of the potential energy and the Rayleigh function. "
        "`python -m symbolic.generate` writes `linveh/_generated.py`; a test regenerates it and checks "
        "that it is unchanged, and that the derived matrices equal an independent hand assembly. "
        "Conventions: x forward, y left, z up; pitch nose up, roll left side up. Model inputs: road "
        "elevation `zr_<tire>` (in) and its rate `vr_<tire>` (in/s, the tire damper acts on it); the "
        "elevation transfer function is H_zr + jw H_vr.")
    ctx.progress("models: parameters")
    sec.table(_param_table(
        "table_D1_params", "Table D-1: M37 truck model data (linveh truck parameter set)",
        default_params("truck"),
        "Springs and shocks are per corner, tire rate and damping per tire. `tire_half_track` is not "
        "in Table D-1: 31 in (a 62 in tread, the M37's published tread), chosen because Table D-1 gives "
        "only the spring attachments (23.1 / 27.4 in) and REFERENCE.md found that 31 in reproduces the "
        "roll column of Table D-5; users change it with `default_params('truck').replace(tire_half_track=...)`. "
        "Table D-1 gives one shock value for front and rear; linveh keeps two parameters."))
    sec.table(_param_table(
        "table_D3_params", "Table D-3: trailer model data (linveh trailer parameter set)",
        default_params("trailer"),
        "Table D-3 gives one sprung mass and no pitch inertia. The MIMIC listing (Table E-2) uses the "
        "effective mass EFFM = 1/(MB + IB/180^2) at the c.g. for a body pivoting about the hitch; linveh "
        "reads 1.63 lb*s^2/in as that effective mass (I_body = 0). Trailer pitch = bounce acceleration / "
        "180 in (rad/s^2), about the fixed hitch."))

    # static loads
    st = structure("truck")
    t3 = sv.TABLE_3
    tl = Table("static_loads", "Static tire loads: model (gravity on Table D-1 masses) vs Table 3 (measured)",
               ["tire", "model_lb", "seed_table3_lb", "ratio"])
    for name, load in zip(st.tires, st.static_tire_load_lb):
        tl.add(name, float(load), t3[name], ratio(float(load), t3[name]))
    tl.add("total", float(st.static_tire_load_lb.sum()), sum(t3.values()),
           ratio(float(st.static_tire_load_lb.sum()), sum(t3.values())))
    str_ = structure("trailer")
    tw = sv.TRAILER_WEIGHTS
    tl.add("trailer tire", float(str_.static_tire_load_lb[0]), tw["gvw_lb"],
           ratio(float(str_.static_tire_load_lb[0]), tw["gvw_lb"]))
    front = float(st.static_tire_load_lb[:2].sum() / st.static_tire_load_lb.sum())
    sw = structure("truck", {"a": st.params.value("b"), "b": st.params.value("a")})
    front_sw = float(sw.static_tire_load_lb[:2].sum() / sw.static_tire_load_lb.sum())
    w_ratio = float(st.static_tire_load_lb.sum()) / sum(t3.values())
    tl.notes = (
        "The model's static loads come from its own masses and geometry (K q = F_g), not from Table 3. "
        f"Disagreement: the model puts {num(100 * front):.1f} % of its weight on the front tires (c.g. 63.3 in "
        "behind the front axle and 48.7 in ahead of the rear one, Table D-1), the scales "
        f"{num(100 * (t3['fl'] + t3['fr']) / sum(t3.values())):.1f} %. Swapping a and b would give "
        f"{num(100 * front_sw):.1f} % front, "
        "so Table D-1's a/b labels may be interchanged (or the c.g. was measured loaded); linveh keeps "
        f"Table D-1 as printed. The model weighs {num(100 * (w_ratio - 1)):.1f} % more than the scales (Table D-1 "
        "masses). The model is left-right symmetric (Table 3 has the left side heavier). Trailer: "
        f"(m_b + m_w) g = {num(float(str_.static_tire_load_lb[0])):.0f} lb against the {num(tw['gvw_lb']):.0f} lb "
        "G.V.W. (Appendix C); the hitch takes no static load (c.g. above the tire).")
    sec.table(tl)

    ctx.progress("models: modal tables")
    t_tk, mt_tk, wins_tk = _modal_table("truck", "table_D2_modes",
                                        "Table D-2: truck resonant frequencies, linveh beside the seed", "Table D-2")
    body = [mt_tk.row(m) for m in ("body_bounce", "body_pitch", "body_roll")]
    axles = [r for r in mt_tk.rows if "axle" in r.mode]
    dev_body = max(abs(r.undamped_hz / r.seed_hz - 1) for r in body)
    ax_lo = min(min(getattr(r, d) / r.seed_hz - 1 for d in _DEFS) for r in axles)
    ax_hi = max(max(getattr(r, d) / r.seed_hz - 1 for d in _DEFS) for r in axles)
    t_tk.notes = (
        "Definitions: undamped = coupled undamped (eigenvalues of M^-1 K); damped = imaginary part of "
        "the coupled damped eigenvalue / 2 pi; uncoupled = classical undamped uncoupled (body dofs on the "
        "ride rate, i.e. suspension in series with the tires; axle dofs with the body fixed, suspension "
        "and tires in parallel); clamped = sqrt(K_ii/M_ii)/2pi with all other dofs fixed. Mode names "
        "by dominant dof (modal kinetic energy). "
        f"Best match per mode (count): {wins_tk}. Table D-2's values (\"approximate ... undamped uncoupled\", "
        f"ref. 23) match the coupled undamped body modes within {num(100 * dev_body):.1f} % (damped and undamped "
        "differ by under 0.3 % for these lightly damped modes, so the 'best match' column is not "
        f"decisive); the axle modes come out {num(100 * ax_lo):.0f}-{num(100 * ax_hi):.0f} % higher "
        "than Table D-2 with every definition, most likely because ref. 23's 'very similar M-37 model' "
        "differs in its axle data (a higher unsprung mass or softer tire would lower them); with the "
        "tire half-track 31 in the axle roll modes depend on the chosen track.")
    sec.table(t_tk)
    t_tr, mt_tr, wins_tr = _modal_table("trailer", "table_D4_modes",
                                        "Table D-4: trailer resonant frequencies, linveh beside the seed",
                                        "Table D-4")
    sp_, us_ = mt_tr.row("sprung"), mt_tr.row("unsprung")
    t_tr.notes = (
        "Same definitions as for Table D-2. "
        f"Best match per mode (count): {wins_tr}. Table D-4 matches the coupled damped frequencies best "
        f"(sprung {num(100 * (sp_.damped_hz / sp_.seed_hz - 1)):+.1f} %, unsprung "
        f"{num(100 * (us_.damped_hz / us_.seed_hz - 1)):+.1f} %); the undamped unsprung frequency "
        f"({num(us_.undamped_hz):.2f} Hz) is {num(100 * (us_.undamped_hz / us_.seed_hz - 1)):.1f} % above "
        f"{num(us_.seed_hz):.2f} Hz: the suspension damper (zeta = {num(us_.damping_ratio):.2f} in the wheel mode) "
        "lowers the damped wheel-hop frequency substantially, so the seed's value is most likely a "
        "damped (or measured) one.")
    sec.table(t_tr)
    check = Table("model_conformance", "check_model: conformance of every linveh model variant",
                  ["vehicle", "n_dof", "n_tires", "n_states", "passed"])
    for v in VEHICLES:
        s = structure(v)
        check.add(v, s.n, len(s.tires), 2 * s.n, bool(check_model(v)))
    sec.table(check)

    ctx.progress("models: Bode figures (one per vehicle)")
    sec.text("Road-elevation frequency responses (magnitude per inch of elevation under one tire, and phase). "
             "Truck tires: fl, fr (front left/right), rl, rr (rear). The seed prints no Bode plots (it "
             "refers to ref. 23 for the truck transfer functions); these are linveh's.")
    f = np.logspace(-1, np.log10(50.0), 500)
    for vehicle in ("truck", "trailer"):
        bd = bode(vehicle, f)
        groups = symmetric_tire_groups(bd)
        fig = bd.plot(tire=[g[0] for g in groups], labels={g[0]: "tire " + " = ".join(g) for g in groups})
        sym = ""
        pairs = [g for g in groups if len(g) > 1]
        if pairs:
            i0, i1 = bd.tires.index(pairs[0][0]), bd.tires.index(pairs[0][1])
            dph = np.abs((bd.phase_deg[:, i1] - bd.phase_deg[:, i0] + 180.0) % 360.0 - 180.0).max(axis=-1)
            same = [o for o, d in zip(bd.outputs, dph) if d < 90.0]
            opp = [o for o, d in zip(bd.outputs, dph) if d >= 90.0]
            sym = (" By the model's left-right symmetry " + " and ".join(" = ".join(g) for g in pairs)
                   + " in magnitude (equal within 1e-9 on this grid); their phases are "
                   + (f"equal for {', '.join(same)}" if same else "")
                   + (" and " if same and opp else "")
                   + (f"opposite (180° apart) for {', '.join(opp)}" if opp else "")
                   + ", so one curve is drawn for each pair.")
        units = ", ".join(f"{o} ({unit_label(u)}/in)" for o, u in zip(bd.outputs, bd.units))
        sec.figure(ctx.savefig(fig, f"bode_{vehicle}",
                               f"Bode: {vehicle}, road elevation under each tire to {units}; phase in degrees."
                               + sym))

    tft = Table("road_transfer_functions",
                "The 15 road-elevation transfer functions (control.TransferFunction, linveh.transfer.road_tfs)",
                ["vehicle", "output", "tire", "unit", "num_degree", "den_degree", "peak_hz", "peak_gain_per_in",
                 "gain_at_1hz_per_in"])
    fgrid = np.logspace(-1, np.log10(50.0), 2000)
    for vehicle in ("truck", "trailer"):
        units = output_units(vehicle)
        for (o, t), tf in road_tfs(vehicle).items():
            mag = np.abs(tf(2j * np.pi * fgrid))
            i = int(np.argmax(mag))
            tft.add(vehicle, o, t, units[o] + "/in", len(tf.num[0][0]) - 1, len(tf.den[0][0]) - 1,
                    float(fgrid[i]), float(mag[i]), float(abs(tf(2j * np.pi))))
    tft.notes = ("Evaluated from the TransferFunction objects (full order: modes an output does not see "
                 "cancel numerically). The trailer wheel function is improper (the tire damper acts "
                 "directly on the wheel mass).")
    sec.table(tft)

    ctx.progress("models: coupling check")
    ct = Table("coupling_check",
               "Appendix D coupling check: truck and trailer tied by the tow arm (coupled 9-dof model)",
               ["speed_mph", "trailer_I_body_fraction", "vehicle", "channel", "unit", "rms_alone",
                "rms_coupled", "change_pct", "rms_from_other_vehicle", "other_share_pct", "seed_max_change_pct"],
               digits={"change_pct": 4, "other_share_pct": 4},
               resolution={"change_pct": 1e-6, "other_share_pct": 1e-6})
    cases = [(3.0, 0.0), (6.0, 0.0), (3.0, 0.1), (3.0, 0.25), (6.0, 0.1)]
    if ctx.quick:
        cases = cases[:1] + cases[2:3]
    stats = {}
    for speed, r in cases:
        p = {"trailer_m_body": 1.63 * (1 - r), "trailer_I_body": r * 1.63 * 180.0 ** 2} if r else None
        for row in coupling_check(speed, C_ft=sv.C_LINEAR["soft"], params=p, n_f=4000):
            ct.add(speed, r, row.vehicle, row.channel, row.unit, row.rms_alone, row.rms_coupled,
                   row.change_pct, row.rms_from_other, row.other_share_pct,
                   100 * sv.COUPLING_EFFECT_MAX_FRACTION)
            key = (r, "pitch" if (row.vehicle == "trailer" and row.channel == "pitch") else row.vehicle)
            stats.setdefault(key, []).append(abs(row.change_pct))
    rng = lambda key: f"{num(min(stats[key])):.1f}-{num(max(stats[key])):.1f} %" if key in stats else "n/a"
    upto = lambda key: f"up to {num(max(stats[key])):.1f} %" if key in stats else "n/a"
    ct.notes = (
        "change_pct and other_share_pct (differences and ratios of RMS values, so round-off of the RMS "
        "is amplified where they are small) carry 4 significant digits, and 0 below 1e-6 %. "
        "Soft-course roughness (C = .000232 ft; the percentages do not depend on C), band 0.318-31.8 Hz, "
        "left/right truck lanes and the trailer lane uncorrelated, rear truck tires lagging the front ones "
        "by wheelbase/V. rms_alone: truck alone, trailer with a fixed hitch; rms_coupled: all five tires "
        "driven; rms_from_other_vehicle: only the other vehicle's tires driven. Hitch 40 in behind the "
        "truck's rear axle (a choice). With Table D-3 read as a point sprung mass (I_body = 0, fraction 0) "
        "the hinge passes no force and the coupling is exactly zero for bounce, wheel and the truck "
        "channels (the seed: under 1 %). The trailer *pitch* in the coupled model is measured about the "
        "moving hitch ((z_tb - z_hitch)/180 in, like the field measurement from the hitch and c.g. "
        f"accelerometers) and so includes the truck's motion at the hitch: it changes by {rng((0.0, 'pitch'))}. "
        "That is "
        "a difference of definition (the seed's pitch is bounce/180, which changes like bounce). "
        "Rows with fraction > 0 move a share of the effective mass into the body's pitch inertia about "
        "its c.g. (I_body = fraction * 1.63 * 180^2, m_body = (1 - fraction) * 1.63, keeping the "
        "fixed-hitch model unchanged): the coupling then exceeds the seed's 1 % for the truck "
        f"({upto((0.1, 'truck'))} at 0.1) — so the seed's trailer had little inertia about its c.g. or its coupling "
        "measure was different.")
    sec.table(ct)

    ctx.progress("models: a/b swap check")
    swap_tab, swap_votes = _ab_swap_table(mt_tk)
    sec.table(swap_tab)

    # key findings (from the values computed above)
    sec.finding(f"Truck body modes (bounce, pitch, roll) agree with Table D-2 within {num(100 * dev_body):.1f} % "
                "(coupled undamped frequencies); the axle modes come out "
                f"{num(100 * ax_lo):+.0f} to {num(100 * ax_hi):+.0f} % from Table D-2 with every frequency definition, most likely "
                "because ref. 23's 'very similar' M37 model had different axle data.")
    d_sp, d_us = sp_.damped_hz / sp_.seed_hz - 1, us_.damped_hz / us_.seed_hz - 1
    sec.finding(f"Trailer: the coupled damped frequencies match Table D-4 (sprung {num(100 * d_sp):+.1f} %, unsprung "
                f"{num(100 * d_us):+.1f} %), the undamped wheel-hop frequency does not "
                f"({num(100 * (us_.undamped_hz / us_.seed_hz - 1)):+.1f} %): the seed's value is most likely a damped "
                f"or measured one (wheel-mode ζ = {num(us_.damping_ratio):.2f}).")
    meas_front = (t3["fl"] + t3["fr"]) / sum(t3.values())
    swap_closer = abs(front_sw - meas_front) < abs(front - meas_front)
    sec.finding(f"Static loads: Table D-1's geometry puts {num(100 * front):.1f} % of the truck's weight on the front "
                f"tires, the scales of Table 3 {num(100 * meas_front):.1f} %; swapping a and b gives "
                f"{num(100 * front_sw):.1f} %, "
                + ("so Table D-1's a/b labels may be interchanged. " if swap_closer else
                   "no closer, so the swap does not explain it. ")
                + f"linveh keeps Table D-1 as printed (the model also weighs {num(100 * (w_ratio - 1)):+.1f} % against "
                "the scales). "
                + (f"The seed's own model results side with the printed a/b: of its {sum(swap_votes.values())} "
                   f"body-mode and linear-RMS numbers that depend on a/b, {swap_votes['printed']} are closer "
                   f"with a/b as printed, {swap_votes['swapped']} with them swapped (a/b swap table), so its "
                   "analyses most likely used the printed geometry."
                   if swap_votes["printed"] > swap_votes["swapped"] else
                   f"The seed's own model results side with the swapped a/b on {swap_votes['swapped']} of "
                   f"{sum(swap_votes.values())} numbers that depend on a/b (a/b swap table)."))
    if (0.1, "truck") in stats:
        sec.finding(f"Truck-trailer coupling: with Table D-3's point sprung mass the hitch passes no force (the "
                    "seed: under 1 % effect); giving the trailer body 10 % of its effective mass as pitch "
                    f"inertia already changes truck RMS by up to {num(max(stats[(0.1, 'truck')])):.1f} %.")
    return sec


def _ab_swap_table(mt_printed):
    """The truck with Table D-1's a and b as printed and swapped, against the seed's model results.

    Returns the Table and the vote count {"printed": n, "swapped": n} (which geometry comes closer to
    each seed number: Table D-2 body modes, Table D-5 truck RMS).
    """
    st = structure("truck")
    a, b = st.params.value("a"), st.params.value("b")
    swapped = st.params.replace(a=b, b=a)
    mt_sw = modal_table("truck", params=swapped)
    tab = Table("ab_swap_check", "Truck with Table D-1's a/b as printed and swapped, against the seed's own "
                "model results", ["quantity", "seed", "printed_ab", "swapped_ab", "ratio_printed",
                                  "ratio_swapped", "closer"],
                notes=f"Table D-1: a = {num(a):g} in (c.g. behind the front axle), b = {num(b):g} in. Swapping them moves "
                      "the static front load to the scales' value (static loads table); this table asks which "
                      "geometry the seed's own model results (Table D-2 body modes, coupled undamped; Table D-5 "
                      "truck RMS, uncorrelated tracks, C of Table D-5) agree with. Diagnostic only: linveh keeps "
                      "Table D-1 as printed either way.")
    votes = {"printed": 0, "swapped": 0}

    def add(name, seed, x0, x1, counted=True):
        r0, r1 = x0 / seed, x1 / seed
        if counted:
            closer = "printed" if abs(np.log(r0)) <= abs(np.log(r1)) else "swapped"
            votes[closer] += 1
        else:
            closer = "not counted: the seed's entry is not sqrt(C)-consistent (frequency section)"
        tab.add(name, seed, x0, x1, r0, r1, closer)

    for mode in ("body_bounce", "body_pitch"):          # roll does not depend on a/b
        r0, r1 = mt_printed.row(mode), mt_sw.row(mode)
        add(f"Table D-2 {mode} (Hz)", r0.seed_hz, r0.undamped_hz, r1.undamped_hz)
    for (surface, speed), ref in sv.TABLE_D5["truck"].items():
        C = sv.C_LINEAR[surface]
        p0 = predict_rms(C, speed, vehicle="truck")
        p1 = predict_rms(C, speed, vehicle="truck", params=swapped)
        for ch in ("bounce", "pitch"):
            add(f"Table D-5 {surface} {num(speed):g} mph {ch}", ref[ch], float(p0[ch]), float(p1[ch]),
                counted=not (surface == "hard" and ch == "bounce"))
    return tab, votes
