"""Report section: terrain (NASA CR-1399 Appendix A, Tables A-1, A-2, A-4, A-5, 1; Figures A-2..A-6).

Every table puts linveh's value beside the seed's (from
:mod:`linveh.data.seed_values`) with their ratio. linveh's default filter is the
direct convolution with the two-sided exponential kernel renormalized at the ends
(:mod:`linveh.terrain.detrend`, ``method="kernel"``), λ = 16.4040 ft; the
discrete variants appear only in the filter-investigation table.

Decisions (documented here and in the notes):

* "every 3rd point" rows: ``Profile.decimate(3, offset=2)`` (N//3 points, as the
  seed's 320 and 240 points);
* "center 300'" rows: filter the 400 ft trace, then keep ``[50, 350)`` ft
  (240 points at 15 in, 720 at 5 in);
* Table A-5 (row labels lost in the OCR): the rows are read as
  (left-T, right-T, left-right), T being the trailer lane (hard: the trailer
  lane, close to the left lane; soft: the centre lane, which is the trailer
  lane). The two adjacent pairs keep the order of the columns of Tables
  A-14/A-15 (CO-LR, CO-LT, CO-RT) with the outer left-right pair -- the least
  correlated -- last. Each pair uses 15 in traces on the same positions (the soft
  centre lane decimated from index 0), detrended; the hard traces are trimmed to
  the centre 300 ft after filtering, as the seed states. ρ is the zero-lag
  Pearson correlation coefficient.
"""

from __future__ import annotations

import numpy as np

from linveh import terrain as T
from linveh.data import seed_values as S
from linveh.plotstyle import decade_labels
from linveh.terrain.spikes import interpolate_spikes, isolated_spikes
from .core import Section, Table, ratio, num
from linveh.terrain import seed_cross as SC

__all__ = ["build", "a4_profile", "table_a5_pairs", "correlation"]

TOL = dict(rms=0.06, aa=0.06, ratio=0.05, C=0.12, rho=0.07)


def a4_profile(row):
    """The raw profile of a Table A-4 row (decimated for the "every 3rd point" rows)."""
    p = T.seed_profile(row["surface"], row["lane"])
    if row["decimate"] > 1:
        p = p.decimate(row["decimate"], offset=2)
    return p


def _a4_label(row):
    lab = f"{row['surface']} {row['lane']}"
    if row["trim_ft"]:
        lab += " (center 300 ft)"
    if row["decimate"] > 1:
        lab += " (every 3rd point)"
    return lab


def table_a5_pairs(surface):
    """Lane pairs of the three Table A-5 rows for ``surface`` (see the module docstring)."""
    t = "trailer" if surface == "hard" else "center"
    return [("left", t), ("right", t), ("left", "right")]


def _a5_trace(surface, lane, method="kernel"):
    p = T.seed_profile(surface, lane)
    y = T.detrend(p, method=method)
    if y.spacing_ft < 1.0:  # 5 in trace -> 15 in, aligned with the truck lanes (x = 0, 1.25, ...)
        y = y.decimate(3, offset=0)
    if surface == "hard":
        y = y.trim(50.0)
    return y


def correlation(surface, lane_a, lane_b, method="kernel"):
    """Correlation coefficient of two detrended seed lanes as used for Table A-5."""
    return T.cross_spectrum(_a5_trace(surface, lane_a, method), _a5_trace(surface, lane_b, method)).rho


def _within(a, b, rel=None, abs_=None):
    if rel is not None:
        return abs(a / b - 1) <= rel
    return abs(a - b) <= abs_


def _hard_diagnostics():
    """Live numbers for the hard-course note: 50 ft window RMS, low-frequency RMS, extra detrending."""
    win_break, win_other, low, tot, extra = [], [], [], [], []
    for row in S.TABLE_A4:
        if row["surface"] != "hard" or not row["trim_ft"]:
            continue
        p = a4_profile(row)
        y = T.detrend(p)
        x = y.x_ft
        for a in range(50, 350, 50):
            m = (x >= a) & (x < a + 50)
            (win_break if 150 <= a < 250 else win_other).append(float(np.sqrt(np.mean(y.z_ft[m] ** 2))))
        c = y.trim(row["trim_ft"])
        sp = T.psd(c)
        low.append(sp.rms((0, 0.02)))
        tot.append(sp.rms())
        again = T.detrend(c).z_ft
        quad = c.z_ft - np.polyval(np.polyfit(c.x_ft, c.z_ft, 2), c.x_ft)
        extra += [float(np.sqrt(np.mean(v ** 2))) / row["rms_ft"] for v in (again, quad)]
    return dict(win_break=(min(win_break), max(win_break)), win_other=(min(win_other), max(win_other)),
                low=(min(low), max(low)), tot=(min(tot), max(tot)), extra=(min(extra), max(extra)))


def _table_a2_despiked(p):
    """Diagnostic variant of Table A-2: the soft centre trace with its isolated spikes interpolated."""
    sp = isolated_spikes(p)
    q = interpolate_spikes(p, sp)
    t = Table("table_A2_despiked", "Table A-2, diagnostic variant: soft centre lane with its isolated "
              "single-point spikes interpolated (the shipped trace stays as printed)",
              ["lambda_m", "seed_rms_ft", "rms_ratio_as_printed", "rms_ratio_despiked", "seed_aa_ft",
               "aa_ratio_as_printed", "aa_ratio_despiked", "seed_rms_over_aa", "rms_over_aa_despiked",
               "share_of_rms_excess_removed"])
    shares = []
    for m, (lf, rms, aa, rat, _C) in S.TABLE_A2.items():
        r0, r1 = T.roughness(p, lf), T.roughness(q, lf)
        share = (r0.rms_ft - r1.rms_ft) / (r0.rms_ft - rms) if r0.rms_ft > rms else None
        if share is not None:
            shares.append(share)
        t.add(m, rms, r0.rms_ft / rms, r1.rms_ft / rms, aa, r0.aa_ft / aa, r1.aa_ft / aa, rat, r1.ratio, share)
    rec = t.records()
    rng = lambda k: (min(x[k] for x in rec), max(x[k] for x in rec))
    # heights are printed to 0.01 ft, so an excess over the neighbours' mean is a multiple of 0.005 ft:
    # 3 decimals write it exactly (2 would round a tie, which way depending on the last bit)
    pos = ", ".join(f"{num(x):.2f} ({num(e):+.3f})" for x, e in zip(sp.x_ft, sp.excess_ft))
    t.notes = (
        "Definition (linveh.terrain.spikes, decided before comparing): with s the robust scale of the trace's "
        "first differences (1.4826 × their median absolute deviation), a point is a spike candidate when the "
        "jumps into and out of it have the same sign and both exceed k·s; an isolated spike is a candidate "
        "whose neighbours are not candidates. k is the level at which a Gaussian random walk (the seed's "
        f"P = CΩ⁻² road) of the same length would give {num(sp.false_alarm):g} false candidates per trace: "
        f"k = {num(sp.k):.2f}, s = {num(sp.scale_ft):.4f} ft. The trace has {sp.n_candidates} candidates, "
        f"{len(sp)} of them isolated, replaced by the mean of their two neighbours; at x (ft) and height "
        f"above that mean (ft): {pos}. The larger jumps of the filter-forms note (x ≈ 88.3-88.8, 215.4, "
        "283.8-284.2 ft) span two or more points and are not isolated spikes. "
        f"Result: the RMS ratio goes from {num(rng('rms_ratio_as_printed')[0]):.3f}-{num(rng('rms_ratio_as_printed')[1]):.3f} "
        f"to {num(rng('rms_ratio_despiked')[0]):.3f}-{num(rng('rms_ratio_despiked')[1]):.3f} over λ = 1-10 m, the AA ratio "
        f"from {num(rng('aa_ratio_as_printed')[0]):.3f}-{num(rng('aa_ratio_as_printed')[1]):.3f} to "
        f"{num(rng('aa_ratio_despiked')[0]):.3f}-{num(rng('aa_ratio_despiked')[1]):.3f}: the isolated spikes explain "
        f"{num(100 * min(shares)):.0f}-{num(100 * max(shares)):.0f} % of linveh's RMS excess over Table A-2 "
        "(share_of_rms_excess_removed), not all of it; the small-λ excess that remains sits in multi-point "
        "features and the digitizing itself. Diagnostic only: the shipped trace, and every other table, use "
        "the trace as printed.")
    return t, dict(n=len(sp), rms=rng("rms_ratio_despiked"), share=(min(shares), max(shares)),
                   rms0=rng("rms_ratio_as_printed"))


def _table_a4(ctx):
    t = Table("table_A4", "Table A-4: summary of surface roughness (λ = 16.4040 ft)",
              ["trace", "n_points", "seed_n_points", "rms_ft", "seed_rms_ft", "rms_ratio",
               "aa_ft", "seed_aa_ft", "aa_ratio", "rms_over_aa", "seed_rms_over_aa",
               "C_ft", "seed_C_ft", "C_ratio", "within_tolerance", "rms_ratio_fwd_bwd_recursion",
               "end_handling_spread", "tests_filter"])
    res = []
    for row in S.TABLE_A4:
        p = a4_profile(row)
        r = T.roughness(p, trim_ft=row["trim_ft"])
        rc = T.roughness(p, trim_ft=row["trim_ft"], method="cascade")
        ok = (_within(r.rms_ft, row["rms_ft"], TOL["rms"]) and _within(r.aa_ft, row["aa_ft"], TOL["aa"])
              and _within(r.ratio, row["ratio"], abs_=TOL["ratio"]) and _within(r.C_ft, row["C_ft"], TOL["C"]))
        spread = rc.rms_ft / r.rms_ft
        t.add(_a4_label(row), r.n_points, row["n_points"], r.rms_ft, row["rms_ft"], ratio(r.rms_ft, row["rms_ft"]),
              r.aa_ft, row["aa_ft"], ratio(r.aa_ft, row["aa_ft"]), r.ratio, row["ratio"],
              r.C_ft, row["C_ft"], ratio(r.C_ft, row["C_ft"]), ok, ratio(rc.rms_ft, row["rms_ft"]),
              spread, end_handling_tests_filter(spread))
        res.append((row, r, ok))
    hd = _hard_diagnostics()
    ends = _end_handling_summary(res, t)
    soft_ok = sum(ok for row, _, ok in res if row["surface"] == "soft")
    hard_ok = sum(ok for row, _, ok in res if row["surface"] == "hard")
    t.notes = (
        f"Tolerances: RMS and AA within {num(TOL['rms']):.0%}, RMS/AA within {TOL['ratio']}, C within "
        f"{num(TOL['C']):.0%}. Within tolerance: soft {soft_ok}/4 rows, hard {hard_ok}/9 rows.\n\n"
        "**Soft course.** On the 15 in lanes linveh's RMS and AA are 4-5 % above the seed's with the "
        "RMS/AA ratio right; the 5 in centre lane is further off in AA (see the filter-investigation "
        "table for the causes examined). **Hard course: linveh disagrees with the seed.** The hard "
        "traces run down a hill whose grade changes from about −0.056 to −0.003 ft/ft between x ≈ 150 "
        "and 250 ft. Any zero-phase filter with Equation 2's response and λ = 16.4 ft leaves that grade "
        "break as a slow residual of about −0.1 ft there (50 ft windows of the centre 300 ft: RMS "
        f"{num(hd['win_break'][0]):.3f}-{num(hd['win_break'][1]):.3f} ft at 150-250 ft, {num(hd['win_other'][0]):.3f}-"
        f"{num(hd['win_other'][1]):.3f} ft elsewhere), so linveh's centre-300 ft RMS is about twice the seed's and the 400 ft "
        "RMS about 1.5 times. The RMS/AA ratio of the centre 300 ft is right (1.23-1.31 against 1.20-1.32). "
        "The seed's numbers imply that its detrended hard traces did not contain that residual: either "
        "its filter (Reference I, not available) removes a grade break better than Equation 2's filter, "
        "or its data differ from the printed Tables A-7..A-10. In the centre 300 ft, "
        f"wavelengths above 50 ft (Ω < 0.02 cycle/ft) carry {num(hd['low'][0]):.3f}-{num(hd['low'][1]):.3f} ft RMS of "
        f"the {num(hd['tot'][0]):.3f}-{num(hd['tot'][1]):.3f} ft (about the mean), so "
        "the excess is at low frequency and common to all four lanes, not in single digitized values. "
        "Removing more low-frequency content after trimming (filtering the 300 ft again, or a quadratic "
        f"fit) gives {num(hd['extra'][0]):.2f}-{num(hd['extra'][1]):.2f} times the seed's values: consistent with the seed's residual lacking those "
        "wavelengths, but which step (if any) the seed used cannot be told from the text.\n\n"
        + ends["note"])
    return t, res, hd, ends


def end_handling_tests_filter(spread, tol=TOL["rms"]):
    """Whether a Table A-4 row can test the filter: its RMS under the two end handlings the seed's text
    allows (kernel renormalized at the ends; forward-backward recursion started at the first value)
    agrees within the RMS tolerance ``tol``; ``spread`` is the ratio of the two RMS values."""
    return bool(abs(spread - 1.0) <= tol)


def _end_handling_summary(res, t):
    """Ranges of the two end handlings on the 400 ft and centre 300 ft hard rows, and the note."""
    rec = t.records()
    full = [x for (row, _, _), x in zip(res, rec) if row["surface"] == "hard" and not row["trim_ft"]]
    cent = [x for (row, _, _), x in zip(res, rec) if row["surface"] == "hard" and row["trim_ft"]]
    rng = lambda rows, k: (min(x[k] for x in rows), max(x[k] for x in rows))
    out = dict(kernel_400=rng(full, "rms_ratio"), recursion_400=rng(full, "rms_ratio_fwd_bwd_recursion"),
               spread_400=rng(full, "end_handling_spread"), spread_300=rng(cent, "end_handling_spread"),
               n_untestable=sum(not x["tests_filter"] for x in rec),
               untestable_are_400=all((not x["tests_filter"]) == (row["surface"] == "hard" and not row["trim_ft"])
                                      for (row, _, _), x in zip(res, rec)))
    k4, c4, s3 = out["kernel_400"], out["recursion_400"], out["spread_300"]
    between = c4[1] < 1.0 < k4[0]
    out["note"] = (
        "**The 400 ft rows cannot test the filter.** Their RMS is decided by the filter's end handling, which "
        "the seed does not define (\"a special zero phase shift, 6 db per octave digital filter\", Reference I "
        f"not available): the kernel renormalized at the ends (linveh's default) gives {num(k4[0]):.2f}-{num(k4[1]):.2f} × "
        f"the seed's RMS, the forward-backward first-order recursion started at the first value (`cascade`, "
        f"column rms_ratio_fwd_bwd_recursion) {num(c4[0]):.2f}-{num(c4[1]):.2f} ×"
        + (", and the seed's values lie between the two. " if between else ". ")
        + "Both have Equation 2's interior response; on the grade of the hard traces they differ by a factor "
        f"{num(out['spread_400'][0]):.2f}-{num(out['spread_400'][1]):.2f} (end_handling_spread = recursion / kernel RMS) "
        f"over 400 ft, but only {num(100 * (1 - s3[0])):.1f} % or less over the centre 300 ft, where the seed "
        "dropped the contaminated ends. tests_filter: the two end handlings agree within the RMS tolerance "
        f"(±{num(TOL['rms']):.0%}); {out['n_untestable']} rows fail it"
        + (", exactly the five 400 ft rows. " if out["untestable_are_400"] and out["n_untestable"] == len(full)
           else ". ")
        + "So only the centre 300 ft rows (and the soft rows) compare filters; the 400 ft rows' agreement or "
        "disagreement says nothing about the filter.")
    return out


def _table_a2():
    p = T.seed_profile("soft", "center")
    tdes, des = _table_a2_despiked(p)
    t = Table("table_A2", "Table A-2: effect of λ on the estimate of C (soft centre lane, 5 in)",
              ["lambda_m", "lambda_ft", "rms_ft", "seed_rms_ft", "rms_ratio", "aa_ft", "seed_aa_ft",
               "rms_over_aa", "seed_rms_over_aa", "C_ft", "seed_C_ft", "C_ratio",
               "rms_ratio_average_form", "within_tolerance"])
    for m, (lf, rms, aa, rat, C) in S.TABLE_A2.items():
        r = T.roughness(p, lf)
        ra = T.roughness(p, lf, method="average")
        ok = (_within(r.rms_ft, rms, TOL["rms"]) and _within(r.aa_ft, aa, TOL["aa"])
              and _within(r.ratio, rat, abs_=TOL["ratio"]) and _within(r.C_ft, C, TOL["C"]))
        t.add(m, lf, r.rms_ft, rms, ratio(r.rms_ft, rms), r.aa_ft, aa, r.ratio, rat, r.C_ft, C,
              ratio(r.C_ft, C), ratio(ra.rms_ft, rms), ok)
    rec = {r["lambda_m"]: r for r in t.records()}
    mid = [rec[m]["rms_ratio"] - 1 for m in (5, 6, 7, 8)]
    aa = [r["aa_ft"] / r["seed_aa_ft"] - 1 for r in rec.values()]
    t.notes = ("Same tolerances as Table A-4. `rms_ratio_average_form` is the RMS ratio with the "
               "`average` discrete form (investigation only). linveh's RMS excess over the seed grows as λ "
               f"shrinks ({num(100 * (rec[1]['rms_ratio'] - 1)):.0f} % at 1 m, {num(100 * min(mid)):.0f}-{num(100 * max(mid)):.0f} % "
               f"at 5-8 m) and the AA is {num(100 * min(aa)):.0f}-{num(100 * max(aa)):.0f} % high at every λ. "
               "Short-wavelength content adds most at small λ: the digitized 5 in trace has single-point "
               f"spikes (the diagnostic variant below interpolates its {des['n']} isolated ones: RMS "
               f"{num(des['rms'][0]):.2f}-{num(des['rms'][1]):.2f} of the seed's over λ = 1-10 m; not adopted). The "
               "seed's discrete filter form acts in the same direction (the `average` form scales the trace by "
               "(1+e^(−Δ/λ))/2, 0.94 at λ = 1 m).")
    return t, tdes, des


def table_1_lane_check():
    """Table 1's centre-portion column against Table A-4 (both from ``seed_values``), lane by lane.

    Returns ``{lane: (table_1_C_ft, table_A4_C_ft_same_lane, table_A4_C_ft_from_its_rms)}`` for the
    hard centre 300 ft (lanes left, trailer, right; Table 1 calls the trailer lane "center") and
    ``swapped``: True when Table 1's left and right values are Table A-4's right and left ones.
    """
    a4 = {row["lane"]: row for row in S.TABLE_A4 if row["surface"] == "hard" and row["trim_ft"]
          and row["decimate"] == 1}
    t1 = S.TABLE_1["hard_center300"]
    out = {}
    for lane, t1_lane in (("left", "left"), ("trailer", "center"), ("right", "right")):
        row = a4[lane]
        out[lane] = (t1[t1_lane], row["C_ft"], T.C_from_variance(row["rms_ft"] ** 2))
    swapped = (t1["left"] != a4["left"]["C_ft"] and t1["left"] == a4["right"]["C_ft"]
               and t1["right"] == a4["left"]["C_ft"])
    return out, swapped


def _table_1(a4res):
    t = Table("table_1", "Table 1: surface roughness coefficients C (λ = 5 m)",
              ["surface", "lane", "C_ft", "seed_C_ft", "C_ratio", "seed_A4_C_ft_same_lane"])
    look = {(row["surface"], row["lane"], row["trim_ft"], row["decimate"]): r for row, r, _ in a4res}
    a4 = {(row["surface"], row["lane"], row["trim_ft"], row["decimate"]): row for row in S.TABLE_A4}
    for surface, key, trim in (("soft", "soft", 0.0), ("hard", "hard", 0.0), ("hard", "hard_center300", 50.0)):
        vals = []
        for lane in ("left", "center", "right"):
            seed = S.TABLE_1[key][lane]
            # Table 1's "center" is the trailer lane on the hard course (its values equal Table A-4's trailer rows)
            ln = "trailer" if (surface == "hard" and lane == "center") else lane
            r = look[(surface, ln, trim, 1)]
            vals.append(r.C_ft)
            t.add(key, ln, r.C_ft, seed, ratio(r.C_ft, seed), a4[(surface, ln, trim, 1)]["C_ft"])
        avg = float(np.mean(vals))
        t.add(key, "average", avg, S.TABLE_1[key]["average"], ratio(avg, S.TABLE_1[key]["average"]), None)
    chk, swapped = table_1_lane_check()
    lin = {ln: look[("hard", ln, 50.0, 1)].C_ft for ln in ("left", "right")}
    side = "right" if lin["right"] > lin["left"] else "left"
    a4_side = "right" if chk["right"][1] > chk["left"][1] else "left"
    t.notes = (
        "Table 1's hard 'center' column equals Table A-4's trailer-lane rows (.000149), so it is compared with "
        "the trailer lane. "
        + ("**Table 1 swaps left and right in its centre-portion column against Table A-4**: Table 1 prints "
           f"left {num(chk['left'][0]):.6f}, right {num(chk['right'][0]):.6f}; Table A-4 prints left {num(chk['left'][1]):.6f}, "
           f"right {num(chk['right'][1]):.6f} ft (seed_A4_C_ft_same_lane). Table A-4 is consistent with itself: "
           f"Equation 2 on its own RMS column gives left {num(chk['left'][2]):.3g}, right {num(chk['right'][2]):.3g} ft. "
           f"linveh's traces make the {side} lane the rougher one over the centre 300 ft (C left {num(lin['left']):.3g}, "
           f"right {num(lin['right']):.3g} ft), "
           + ("as Table A-4 does, so Table 1's centre-portion left/right labels are the likely error. "
              if side == a4_side else "unlike Table A-4. ")
           + "The comparison here follows Table 1's lane names as printed (its average is unaffected). "
           if swapped else
           "Table 1's centre-portion column agrees lane by lane with Table A-4. ")
        + "The hard values disagree for the reason given under Table A-4.")
    return t


def _table_a5():
    t = Table("table_A5", "Table A-5: correlation coefficients between profile lanes",
              ["surface", "row", "pair", "rho", "seed_rho", "difference", "within_tolerance"])
    for surface in ("hard", "soft"):
        for i, (pair, seed) in enumerate(zip(table_a5_pairs(surface), S.TABLE_A5[surface])):
            rho = correlation(surface, *pair)
            t.add(surface, i + 1, f"{pair[0]}-{pair[1]}", rho, seed, rho - seed, abs(rho - seed) <= TOL["rho"])
    extra = {(s, a, b): correlation(s, a, b) for s, a, b in
             (("hard", "left", "center"), ("hard", "right", "center"))}
    t.notes = (f"Tolerance ±{TOL['rho']}. Pairing (labels lost in the OCR): rows = (left-T, right-T, "
               "left-right) with T the trailer lane (hard) or the centre = trailer lane (soft), the "
               "adjacent pairs in the column order of Tables A-14/A-15; decided before comparing and "
               "not changed. 15 in traces on common positions; hard: centre 300 ft after filtering. "
               "The hard-course left-right value is far above the seed's because the grade-break residual "
               "(see Table A-4) is common to all lanes. The soft right-centre value misses by about "
               f"0.07. For information, the hard 5 in centre lane (decimated) correlates "
               f"{num(extra[('hard', 'left', 'center')]):.3f} with the left and "
               f"{num(extra[('hard', 'right', 'center')]):.3f} with the right lane.")
    return t


def _padded_kernel(p, mode):
    """Diagnostic only: kernel detrend of ``p`` after padding 10λ with numpy.pad ``mode``."""
    npad = int(10 * T.LAMBDA_SEED_FT / p.spacing_ft)
    kw = dict(reflect_type="odd") if mode == "odd" else {}
    zp = np.pad(p.z_ft, npad, mode={"constant": "edge", "even": "reflect", "odd": "reflect"}[mode], **kw)
    return T.detrend_heights(zp, p.spacing_ft, T.LAMBDA_SEED_FT, "kernel")[npad:-npad]


def _table_filter():
    t = Table("table_filter_forms", "Detrending filter: discrete forms, end handling and statistics "
              "against Table A-4 (soft course; RMS ratios linveh/seed)",
              ["trace", "seed_rms_ft", "kernel", "cascade", "average", "pad_constant", "pad_even",
               "pad_odd", "kernel_std_N_minus_1", "average_rms_over_aa", "seed_rms_over_aa", "c_average"])
    for row in S.TABLE_A4:
        if row["surface"] != "soft":
            continue
        p = a4_profile(row)
        rs = {m: T.roughness(p, trim_ft=row["trim_ft"], method=m) for m in ("kernel", "cascade", "average")}
        pads = [float(np.sqrt(np.mean(_padded_kernel(p, m) ** 2))) / row["rms_ft"] for m in ("constant", "even", "odd")]
        yk = T.detrend(p).z_ft
        c = 0.5 * (1 + np.exp(-p.spacing_ft / T.LAMBDA_SEED_FT))
        t.add(_a4_label(row), row["rms_ft"], ratio(rs["kernel"].rms_ft, row["rms_ft"]),
              ratio(rs["cascade"].rms_ft, row["rms_ft"]), ratio(rs["average"].rms_ft, row["rms_ft"]),
              *pads, float(np.std(yk, ddof=1)) / row["rms_ft"], rs["average"].ratio, row["ratio"], c)
    sc = T.seed_profile("soft", "center")
    offs = [T.roughness(sc.decimate(3, offset=o)).rms_ft for o in range(3)]
    sr = T.detrend(T.seed_profile("soft", "right"))
    x = sr.x_ft
    ends = float(np.sum(sr.z_ft[(x < 2 * T.LAMBDA_SEED_FT) | (x > sr.length_ft - 2 * T.LAMBDA_SEED_FT)] ** 2)
                 / np.sum(sr.z_ft ** 2))
    t.notes = (
        "The ~5 % question. `kernel` (default; direct convolution, kernel renormalized over the "
        "available samples) and `cascade` (forward then backward first-order smoother) have the same "
        "interior response, the one Equation 2 assumes; they put the soft RMS 3-5 % above the seed's "
        "(soft right: 0.137 ft against 0.1317 ft) with the RMS/AA ratio right on the 15 in lanes.\n\n"
        "* *Statistics*: RMS about zero (Equation A-1) and the standard deviation with N or N−1 differ by "
        "< 0.3 % (the detrended mean is about −0.002 ft): not the cause.\n"
        "* *End handling*: padding the trace with its end values, an even or an odd reflection instead "
        "of renormalizing the kernel raises the soft RMS by a further 0.5-5 %, never down to the seed's. "
        f"The first and last 2λ hold {num(ends):.0%} of the soft right lane's mean square, mostly a real rise "
        "of the terrain over the last 30 ft (the odd reflection, which preserves trends, raises it).\n"
        "* *Discrete form*: `average` -- the mean of a forward and a backward first-order smoother "
        "f_i = a f_(i−1) + (1−a) z_i, a = e^(−Δ/λ), each started at its end value -- is also zero-phase "
        "and 6 dB/octave per pass, but its discrete kernel counts the centre sample twice, so its "
        "detrended trace is exactly c = (1+a)/2 times the kernel one in the interior: 0.963 at 15 in, "
        "0.987 at 5 in. It brings the soft 15 in lanes to +1 to +2 % with the ratio right, and predicts "
        "part of the seed's drop from the 5 in soft centre lane (.1389) to every 3rd point (.1338): "
        "c₁₅/c₅ = 0.975 against the seed's 0.963 (the kernel form predicts none). This is linveh's "
        "most likely reading of the seed's discrete filter; it is reported, not adopted: with it "
        "Equation 2 underestimates C by c² (7 % at 15 in).\n"
        "* *Data*: the 5 in soft centre trace keeps an excess (AA +6 %, RMS/AA 1.40 against 1.45) that "
        "grows at small λ (Table A-2). Its largest single-point jumps (0.3-0.5 ft within 5 in, at "
        "x ≈ 88.3-88.8, 100.8, 215.4, 230.0 and 283.8-284.2 ft) are literal, unflagged readings; they "
        "also make the every-3rd-point row depend on the starting index: "
        f"{num(offs[0]):.4f} / {num(offs[1]):.4f} / {num(offs[2]):.4f} ft for offsets 0 / 1 / 2 (linveh uses 2, "
        "decided before comparing; the seed: .1338).")
    return t


def _table_random(ctx):
    C, nseed = 2.32e-4, (8 if ctx.quick else 20)
    est = [T.roughness(T.random_profile(C, 2000.0, 0.5, seed=s)).C_ft / C for s in range(nseed)]
    t = Table("table_random_profile", "random_profile: C re-estimated and two-track coherence",
              ["check", "value", "target", "tolerance"])
    t.add(f"mean C_est/C over {nseed} seeds (2000 ft, 0.5 ft spacing)", float(np.mean(est)), 1.0, 0.05)
    t.add("spread of C_est/C (1 std, single 2000 ft trace)", float(np.std(est)), None, None)
    for g in (0.6, -0.4):
        rh = []
        for s in range(nseed):
            a, b = T.random_profile(C, 2000.0, 0.5, seed=s, coherence=g)
            rh.append(T.cross_spectrum(T.detrend(a), T.detrend(b)).rho)
        t.add(f"mean ρ of detrended tracks, coherence {num(g):+.1f}", float(np.mean(rh)), g, 0.05)
    t.notes = "Random walk with σ = π·sqrt(2CΔ) (sampled Brownian motion, P(Ω) = CΩ⁻²); see linveh.terrain.random."
    return t


def _table_iso():
    t = Table("table_iso8608", "ISO 8608 class of the seed's surfaces",
              ["surface", "C_ft", "Gd_n0_m3", "iso8608_class"])
    for name, C in (("soft (Table 1 average)", S.TABLE_1["soft"]["average"]),
                    ("hard, centre 300 ft (Table 1 average)", S.TABLE_1["hard_center300"]["average"]),
                    ("hard, 400 ft (Table 1 average)", S.TABLE_1["hard"]["average"])):
        t.add(name, C, T.C_to_Gd(C), T.iso8608_class(C))
    t.notes = "Gd(n₀) = 0.3048·C_ft / n₀², n₀ = 0.1 cycle/m, w = 2 (linveh.terrain.iso8608)."
    return t


def _figures(ctx, sec):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hc = T.detrend(T.seed_profile("hard", "center")).trim(50.0)
    sc = T.detrend(T.seed_profile("soft", "center"))
    C_soft = T.roughness(T.seed_profile("soft", "center")).C_ft

    for fig_no, window, cap in (("A-2", "hamming", "Hamming window"),
                             ("A-3", "exponential", "exponential spectral window")):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        T.psd(hc, window=window).plot(ax, lw=0.8, label="hard centre lane, centre 300 ft, 5 in")
        for f0 in (0.25, 0.5, 0.75):
            ax.axvline(f0, color="r", ls=":", lw=0.8)
        ax.set_xlabel("spatial frequency Ω (cycle/ft)")
        ax.set_ylabel("PSD (ft²/(cycle/ft))")
        ax.set_title(f"Figure {fig_no}: PSD of the hard surface centre lane ({cap})", fontsize=9)
        ax.legend(fontsize=8)
        decade_labels(ax)
        sec.figure(ctx.savefig(fig, f"figure_{fig_no.replace('-', '')}_psd_hard_center_{window}",
                               f"Figure {fig_no}: PSD of the detrended hard centre lane (centre 300 ft, 5 in "
                               f"spacing, λ = 16.404 ft), {cap}; dotted: 0.25 cycle/ft (4 ft) and its "
                               "harmonics 0.5 and 0.75 cycle/ft."))

    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    sp = T.psd(sc)
    sp.plot(ax, lw=0.8, label="soft centre lane, 300 ft, 5 in")
    f = sp.f[sp.f > 0]
    ax.loglog(f, C_soft / f ** 2, "k--", lw=0.8, label=f"CΩ⁻², C = {num(C_soft):.3g} ft")
    ax.loglog(f, C_soft / f ** 2 * T.highpass_gain(f, T.LAMBDA_SEED_FT) ** 2, "g-", lw=0.8,
              label="CΩ⁻² × |1 − W|² (detrended)")
    ax.set_xlabel("spatial frequency Ω (cycle/ft)")
    ax.set_ylabel("PSD (ft²/(cycle/ft))")
    ax.set_title("Figure A-5: PSD of the soft surface centre lane", fontsize=9)
    ax.legend(fontsize=8)
    decade_labels(ax)
    sec.figure(ctx.savefig(fig, "figure_A5_psd_soft_center",
                           "Figure A-5: PSD of the detrended soft centre lane (Hamming window) with the "
                           "CΩ⁻² line of its C and the filter's low-frequency roll-off."))

    for fig_no, prof, desc in (("A-4", hc, "hard surface, centre lane, centre 300 ft, 5 in"),
                            ("A-6", sc, "soft surface, centre lane, 300 ft, 5 in")):
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        T.apd(prof).plot(ax)
        ax.set_xlabel("level (ft)")
        ax.set_title(f"Figure {fig_no}: amplitude probability distribution, {desc}", fontsize=9)
        sec.figure(ctx.savefig(fig, f"figure_{fig_no.replace('-', '')}_apd",
                               f"Figure {fig_no}: APD of the detrended {desc} on normal-probability axes "
                               "(the Gaussian with the same mean and standard deviation is the straight line)."))


def _findings(sec, a4res, hd, trand, tfilt, ends):
    """Key findings from the Table A-4 results, the hard-course diagnostics and the random-profile table."""
    def count(surface):
        rows = [ok for row, _, ok in a4res if row["surface"] == surface]
        return sum(rows), len(rows)
    (s_ok, s_n), (h_ok, h_n) = count("soft"), count("hard")
    sec.finding(f"Table A-4 (roughness statistics): {s_ok} of {s_n} soft-course rows and {h_ok} of {h_n} "
                f"hard-course rows agree with the seed within tolerance (RMS and AA ±{num(TOL['rms']):.0%}, "
                f"RMS/AA ±{TOL['ratio']}, C ±{num(TOL['C']):.0%}).")
    soft15 = [(r.rms_ft / row["rms_ft"], r.ratio - row["ratio"]) for row, r, _ in a4res
              if row["surface"] == "soft" and row["spacing_in"] == 15 and row["decimate"] == 1]
    if soft15:
        lo, hi = min(q for q, _ in soft15), max(q for q, _ in soft15)
        dr = max(abs(d) for _, d in soft15)
        within = "within" if max(abs(lo - 1), abs(hi - 1)) <= TOL["rms"] else "outside"
        soft_rows = [row for row in S.TABLE_A4 if row["surface"] == "soft"]
        avg = [rec["average"] for row, rec in zip(soft_rows, tfilt.records())
               if row["spacing_in"] == 15 and row["decimate"] == 1]
        sec.finding(f"Soft course, the 15 in lanes (left, right): linveh's RMS differs from the seed's by "
                    f"{num(100 * (lo - 1)):+.1f} to {num(100 * (hi - 1)):+.1f} % ({within} the ±{num(TOL['rms']):.0%} "
                    f"tolerance) with the RMS/AA ratio within {num(dr):.2f} of the seed's. The seed's discrete filter "
                    f"form is the likely cause: the `average` form gives {num(100 * (min(avg) - 1)):+.1f} to {num(100 * (max(avg) - 1)):+.1f} % (filter-forms "
                    "table; reported, not adopted).")
    full = [r.rms_ft / row["rms_ft"] for row, r, _ in a4res if row["surface"] == "hard" and not row["trim_ft"]]
    cent = [r.rms_ft / row["rms_ft"] for row, r, _ in a4res if row["surface"] == "hard" and row["trim_ft"]]
    if full and cent:
        c_ok = [ok for row, _, ok in a4res if row["surface"] == "hard" and row["trim_ft"]]
        verdict = ("**linveh disagrees with the seed**" if not all(c_ok) else "linveh agrees with the seed")
        k4, c4 = ends["kernel_400"], ends["recursion_400"]
        sec.finding(f"Hard course, 400 ft rows: the RMS depends on the filter's end handling, which the seed does "
                    f"not define ({num(k4[0]):.2f}-{num(k4[1]):.2f} × the seed's with the renormalized kernel, "
                    f"{num(c4[0]):.2f}-{num(c4[1]):.2f} × with the forward-backward recursion started at the first value), "
                    "so these rows cannot test the filter.")
        sec.finding(f"Hard course, centre 300 ft: {verdict}: RMS "
                    f"{num(min(cent)):.2f}-{num(max(cent)):.2f} × the seed's (the recursion's RMS within "
                    f"{num(100 * (1 - ends['spread_300'][0])):.1f} % of it). Most likely reason: the hill's "
                    "grade break (x ≈ 150-250 ft) leaves a slow residual that Equation 2's filter cannot remove "
                    f"(50 ft window RMS {num(hd['win_break'][0]):.3f}-{num(hd['win_break'][1]):.3f} ft there, "
                    f"{num(hd['win_other'][0]):.3f}-{num(hd['win_other'][1]):.3f} ft elsewhere); the seed's detrended "
                    "traces evidently lacked it (a different filter or data, not identifiable from the text).")
    rec = {row[0]: row for row in trand.rows}
    mean_row = next(r for k, r in rec.items() if k.startswith("mean C_est/C"))
    std_row = next(r for k, r in rec.items() if k.startswith("spread of C_est/C"))
    ok = abs(mean_row[1] - mean_row[2]) <= mean_row[3]
    sec.finding(f"`random_profile` re-estimated through the seed's own method gives C_est/C = {num(mean_row[1]):.3f} "
                f"on average ({'within' if ok else 'OUTSIDE'} ±{num(mean_row[3]):.0%}), with a spread of {num(std_row[1]):.0%} "
                "for a single 2000 ft trace: one trace's C is itself uncertain by that much.")


def _table_a14_a15():
    """Tables A-14/A-15: linveh's normalized cross spectra of the lane pairs against the seed's."""
    t = Table("table_A14_A15", "Tables A-14/A-15: normalized cross spectral densities of the lane pairs, "
              "linveh against the seed (frequency by frequency, f = k/300 cycle/ft, k = 1..120)",
              ["surface", "seed_table", "pair", "n_co", "n_quad", "median_abs_dco", "median_abs_dquad",
               "frac_co_within_0p1", "frac_quad_within_0p1", "corr_co", "median_abs_dco_below_0p05",
               "mean_co_below_0p05_seed", "mean_co_below_0p05_linveh"])
    cmps = {}
    for surface in ("soft", "hard"):
        cmps[surface] = SC.compare(surface)
        for p, c in cmps[surface].items():
            lo = (c.f_cycles_per_ft < 0.05) & np.isfinite(c.co_seed)
            t.add(surface, SC.SEED_TABLES[surface][0], p, c.n_co, c.n_quad, c.median_abs_dco,
                  c.median_abs_dquad, c.frac_co_within_0p1, c.frac_quad_within_0p1, c.corr_co,
                  float(np.median(np.abs(c.co_linveh - c.co_seed)[lo])), c.low_f_mean_co_seed,
                  c.low_f_mean_co_linveh)
    # record-length check: the whole 241-point soft traces (grid k/301.25) compared bin by bin
    L, R = (T.detrend(T.seed_profile("soft", ln)) for ln in ("left", "right"))
    co241 = T.cross_spectrum(L, R).co[:120]
    sLR = cmps["soft"]["LR"]
    m = np.isfinite(sLR.co_seed)
    d241 = float(np.median(np.abs(co241 - sLR.co_seed)[m]))
    t.notes = ("Traces: detrended (λ = 16.4040 ft) 15 in lanes L (left), R (right), T (soft: the centre "
               "lane = trailer lane, decimated to 15 in from index 0; hard: the 15 in trailer lane), "
               "soft over [0, 300) ft (240 points), hard over the centre [50, 350) ft after filtering "
               "(240 points), as the seed's Section A.3 states; linveh.terrain.cross_spectrum (one "
               "segment, Hamming spectral window). The printed grid is k/300 exactly, so the seed's "
               "record was 240 points × 1.25 ft; the soft traces have 241 points and the first 240 are "
               f"used (the whole 241-point trace, grid k/301.25, gives soft LR median |Δco| {num(d241):.3f} "
               f"instead of {num(sLR.median_abs_dco):.3f}). Sign: the seed's QUD = −(linveh quad) for the same "
               "lane order on every pair, i.e. the seed's cross spectrum is A·conj(B) where linveh's is "
               "conj(A)·B (equivalently all lanes swapped; the data cannot tell which); median_abs_dquad "
               "uses the seed's sign. Unreadable printed values (soft 23, hard 64 of 720; "
               "linveh/data/cross_spectra/PROVENANCE.md) are left out. The soft left-right pair agrees "
               "over the whole band; below 0.05 cycle/ft every pair agrees (median |Δco| ≤ "
               f"{num(max(r[10] for r in t.rows)):.3f}). Above it the pairs with the trailer lane, and the hard "
               "left-right pair, agree only partly: the phase difference seed − linveh of LT and RT "
               "follows the same course on both (a difference of the T trace itself, common to both "
               "pairs), most likely the digitizing damage of the trailer-lane tables (A-12: many "
               "repaired and interpolated points; A-8) and, on the hard course, of A-7 rows 42-46, "
               "where the coherence is low and single misread points move the phase. Using the hard "
               "5 in centre lane as T does not fix it (it is not one of the seed's lanes).")
    return t, cmps


def _figure_a14_a15(ctx, sec, cmps):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True, sharey=True)
    for i, surface in enumerate(("soft", "hard")):
        for j, (p, c) in enumerate(cmps[surface].items()):
            ax = axes[i, j]
            f = c.f_cycles_per_ft
            ax.plot(f, c.co_linveh, "b-", lw=0.8, label="co, linveh")
            ax.plot(f, c.quad_linveh, "r-", lw=0.8, label="quad, linveh (seed's sign)")
            ax.plot(f, c.co_seed, "bo", ms=2.5, label="CO, seed")
            ax.plot(f, c.quad_seed, "r^", ms=2.5, label="QUD, seed")
            ax.axhline(0, color="k", lw=0.4)
            ax.set_title(f"{surface} {p} (Table {SC.SEED_TABLES[surface][0]}): median |Δco| "
                         f"{num(c.median_abs_dco):.2f}", fontsize=8)
            ax.grid(True, alpha=0.3)
            if i == 1:
                ax.set_xlabel("spatial frequency (cycle/ft)")
            if j == 0:
                ax.set_ylabel("normalized cross spectral density (dimensionless)", fontsize=7)
    h, lab = axes[0, 0].get_legend_handles_labels()
    fig.legend(h, lab, loc="upper center", ncol=4, fontsize=8, frameon=False)
    fig.subplots_adjust(top=0.9)
    sec.figure(ctx.savefig(fig, "figure_A14_A15_cross_spectra",
                           "Tables A-14 (soft) and A-15 (hard): normalized co-spectra (blue) and quadrature "
                           "spectra (red) of the lane pairs LR, LT, RT; points: the seed's table values as "
                           "digitized (unreadable ones omitted), lines: linveh's cross_spectrum of the "
                           "detrended traces, quadrature in the seed's sign convention (−1 × linveh's)."))


def _finding_a14_a15(sec, t):
    rec = {(r[0], r[2]): r for r in t.rows}
    s = rec[("soft", "LR")]
    others = [r for k, r in rec.items() if k != ("soft", "LR")]
    sec.finding(f"Tables A-14/A-15 (cross spectra): the soft left-right co-spectrum agrees frequency by "
                f"frequency (median |Δ| {num(s[5]):.3f}, correlation {num(s[9]):.2f}); below 0.05 cycle/ft all six "
                f"pairs agree (median |Δco| ≤ {num(max(r[10] for r in rec.values())):.3f}), above it the other "
                f"five only partly (median |Δco| {num(min(r[5] for r in others)):.2f}-{num(max(r[5] for r in others)):.2f}). "
                "The seed's quadrature has the opposite sign convention (A·conj(B)).")


def build(ctx) -> Section:
    """Build the terrain section (tables A-1, A-4, A-2, 1, A-5, filter forms, random profiles, ISO 8608; Figures A-2..A-6)."""
    sec = Section("Terrain: profiles, roughness and spectra (Appendix A)")
    sec.text("The seven digitized traces (linveh/data/profiles, see PROVENANCE.md) detrended with the "
             "seed's exponential filter, λ = 5 m = 16.4040 ft (linveh.terrain.detrend, kernel renormalized "
             "at the ends), and their statistics (Equations A-1, A-2, 2: RMS and AA about zero with "
             "divisor N, C = 2·RMS²/(π²λ)).")
    ctx.progress("terrain: Table A-1")
    t1 = Table("table_A1", "Table A-1: summary of profile measurements",
               ["surface", "lane", "n_points", "seed_n_points", "spacing_in", "seed_spacing_in",
                "length_ft", "seed_length_ft", "flagged_points"])
    for (s, ln), (L, sp_in, n) in S.TABLE_A1.items():
        p = T.seed_profile(s, ln)
        t1.add(s, ln, p.n, n, p.spacing_ft * 12, sp_in, p.length_ft, L, sum(1 for f in p.flags if f))
    t1.notes = "flagged_points: values marked `repaired` or `interpolated` by the digitization (PROVENANCE.md)."
    sec.table(t1)
    ctx.progress("terrain: Table A-4")
    t4, a4res, hd, ends = _table_a4(ctx)
    sec.table(t4)
    ctx.progress("terrain: Table A-2, Table 1, Table A-5")
    ta2, ta2d, des = _table_a2()
    sec.table(ta2)
    sec.table(ta2d)
    sec.finding(f"Table A-2 (soft centre lane): interpolating its {des['n']} isolated single-point spikes (an "
                "objective rule, linveh.terrain.spikes) brings linveh's RMS from "
                f"{num(des['rms0'][0]):.2f}-{num(des['rms0'][1]):.2f} to {num(des['rms'][0]):.2f}-{num(des['rms'][1]):.2f} × the "
                f"seed's over λ = 1-10 m: the spikes explain {num(100 * des['share'][0]):.0f}-{num(100 * des['share'][1]):.0f} % "
                "of the excess (diagnostic; the shipped trace stays as printed).")
    sec.table(_table_1(a4res))
    sec.table(_table_a5())
    tfilt = sec.table(_table_filter())
    ctx.progress("terrain: random profiles, ISO 8608")
    trand = sec.table(_table_random(ctx))
    sec.table(_table_iso())
    _findings(sec, a4res, hd, trand, tfilt, ends)
    ctx.progress("terrain: Tables A-14/A-15")
    t1415, cmps = _table_a14_a15()
    sec.table(t1415)
    _finding_a14_a15(sec, t1415)
    ctx.progress("terrain: figures A-2..A-6")
    _figures(ctx, sec)
    _figure_a14_a15(ctx, sec, cmps)
    return sec
