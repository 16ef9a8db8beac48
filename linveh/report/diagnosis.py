"""Report section: the workbench diagnosis (issue 7) on the seed's own measurements and on hidden-effect sets.

The seed compared its models with field RMS values (Table C-1, the "Measured"
rows of Table 4) and named its suspects by hand: suspension friction, the
point-contact tire (no envelopment), left/right profile correlation, tow-arm
bending and hitch motion, soil parameters. This section lets
:func:`linveh.workbench.diagnosis.diagnose` rank those suspects on

* the seed's Table C-1 for each vehicle (``linveh/data/measurements/seed_trailer``
  and ``seed_truck``): 8 (trailer, hard 6 mph bounce is N/A) and 9 (truck) RMS
  values, held out one (surface, speed) condition at a time;
* synthetic sets with a known hidden effect (:func:`linveh.workbench.synthetic.make_set`:
  time-domain truth, independent of the effects' code), where the right answer
  is known, and a null set (noise only).

Caveats stated in the text: fitting few numbers (an effect with one or two
parameters can absorb much of 8–9 errors; the held-out score and the parameter
penalty temper this but do not remove it), RMS values carry no spectral shape,
and linveh's linear truck model itself differs from the seed's Table D-5 (see
the frequency section), which enters every baseline error here.
"""

from __future__ import annotations

import time

import numpy as np

from linveh.numfmt import REL_NOISE
from .core import FIT_DIGITS, Part, Section, Table, num
from linveh.io import seed_measurements
from linveh.data.seed_values import TABLE_D5
from .frequency import lane_consistency_note
from linveh.units import mph_to_ft_s

__all__ = ["build", "build_item", "work_items", "SYNTHETIC_CASES", "ITEM_TYPICAL_S"]

#: Synthetic hidden-effect sets shown (quick mode: the first only).
SYNTHETIC_CASES = [
    dict(vehicle="trailer", effect="suspension_friction", params={"friction_lb": 30.0}, seed=21, noise=0.02,
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
               {"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]},
               {"kind": "shake"}]),
    dict(vehicle="trailer", effect="tire_envelopment", params={"length_in": 7.0}, seed=22, noise=0.01,
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}]),
    dict(vehicle="trailer", effect=None, params={}, seed=23, noise=0.02,
         runs=[{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
               {"kind": "psd", "surface": "hard", "speed_mph": 6.0}]),
]


_SEED_SUSPECTS = {
    "trailer": ("The seed's own reading (Appendix C, Section 6): the measured trailer pitch was derived from "
                "the hitch and c.g. accelerometers, with the tow arm bending, so hitch motion adds pitch that a "
                "fixed-hitch model cannot give (measured hard 6 mph pitch 0.638 rad/s² against 0.23 linear); "
                "the wheel's low measured values point to the tire's footprint (envelopment) and, on the soft "
                "course, to soil. With 8 numbers the held-out score cannot support more than one effect."),
    "truck": ("The seed's own reading: measured truck roll is far below the linear model with uncorrelated "
              "tracks (soft 0.428 against 2.344 rad/s²), which a left/right correlation explains (Tables A-5, "
              "A-6: 0.29–0.57 between the outer lanes; the fit's γ is higher, absorbing other causes); "
              "suspension friction and the soft course's soil are the other named suspects. linveh's linear "
              "truck also departs from Table D-5 in bounce (hard 3 mph 0.033 against 0.110 g), which the "
              "diagnosis cannot distinguish from a missing effect."),
}


def _fitted_text(r):
    """A candidate's fitted parameters as ``name=value, ...``: 4 significant digits, and a value within
    ``REL_NOISE`` of its bound range from 0 written as 0 (the optimizer leaves a parameter pinned at its
    bound 0 at 1e-14..1e-11, a different number on another machine)."""
    from linveh.workbench.fitting import specs_of       # the workbench is imported when the section builds
    specs = specs_of(r.model, list(r.effects)) if r.model is not None else []
    spans = [p.max - p.min for _, p, _ in specs] if len(specs) == len(r.params) else [0.0] * len(r.params)
    return ", ".join(f"{k}={num(v, REL_NOISE * s if np.isfinite(s) else 0.0):.4g}"
                     for (k, v), s in zip(r.params.items(), spans))


def _ranking_table(name, title, d, notes=""):
    t = Table(name, title, ["rank", "effect", "params", "error_fit_dB", "error_heldout_dB", "score_dB",
                            "improvement", "identifiable", "not_revealed"], notes=notes, digits=FIT_DIGITS)
    for i, r in enumerate(d.ranking, 1):
        bad = "; ".join(f"{p}: {v['reason']}" for p, v in r.identifiability.items() if not v["identifiable"])
        t.add(i, r.effect, _fitted_text(r), r.error, r.heldout_error,
              r.score, r.improvement, r.identifiable, bad or None)
    return t


def _selection_text(d):
    lines = [" ".join(d.summary_sentences()) + " ",
             f"Baseline discrepancy D = {num(d.baseline_error):.2f} dB ({d.n_cells} cells; {d.heldout_scheme}). "]
    if d.selected:
        lines.append(f"Selected: **{', '.join(d.selected)}**; final D = {num(d.final_error):.2f} dB in-sample, "
                     f"{num(d.final_heldout_error):.2f} dB held-out "
                     f"({num(1 - d.final_heldout_error / d.baseline_error):.0%} of the baseline discrepancy removed, "
                     f"{d.improvement_basis}).")
    else:
        lines.append("Nothing selected: no effect lowered the held-out score by the required margin.")
    for s in d.steps:
        after = "n/a" if s["score_after"] is None else f"{num(s['score_after']):.2f}"
        lines.append(f" Step {s['step']} ({s['action']} {s['candidate']}): {num(s['score_before']):.2f} → {after} dB, "
                     f"{'accepted' if s['accepted'] else 'rejected'} ({s['why']}).")
    return "".join(lines)


def _figures(ctx, d, stem, what):
    figs = d.plots()
    out = []
    for name, fig in figs.items():
        out.append(ctx.savefig(fig, f"{stem}_{name}", f"{what}: {name.replace('_', ' ')}"))
    return out


#: Typical build times (s, a loaded 2-core machine; ordering of the parallel schedule only).
ITEM_TYPICAL_S = {"seed_trailer": 12.0, "seed_truck": 22.0, "traces": 0.5, "synthetic_0": 60.0,
                  "synthetic_1": 15.0, "synthetic_2": 12.0}


def work_items(quick=False) -> list:
    """The section's independent pieces (keys for :func:`build_item`), in report order.

    One per diagnosis: the seed's Table C-1 for each vehicle, Table C-1 on the surveyed traces,
    and each synthetic hidden-effect set (quick: the first only). ``linveh report --jobs N`` builds
    them in parallel; each diagnosis starts from its own clean state, so a part does not depend on
    which process builds it or what was built there before.
    """
    cases = SYNTHETIC_CASES[:1] if quick else SYNTHETIC_CASES
    return ["seed_trailer", "seed_truck", "traces"] + [f"synthetic_{i}" for i in range(len(cases))]


def build_item(ctx, key) -> Part:
    """Build one piece of the section (:func:`work_items`); figures are saved under ``ctx.figdir``."""
    if key.startswith("seed_"):
        return _seed_part(ctx, key[len("seed_"):])
    if key == "traces":
        part = Part("traces")
        _traces_table(ctx, part)
        return part
    if key.startswith("synthetic_"):
        return _synthetic_part(ctx, int(key[len("synthetic_"):]))
    raise ValueError(f"diagnosis work item: unknown key {key!r}; expected one of {work_items(False)}")


def _seed_part(ctx, veh) -> Part:
    """The diagnosis of the seed's Table C-1 for ``veh``: finding, text, tables, figures."""
    from linveh.workbench.diagnosis import diagnose
    sec = Part(f"seed_{veh}")
    ctx.progress(f"diagnosis: seed Table C-1, {veh}")
    t0 = time.perf_counter()
    d = diagnose(seed_measurements(veh), progress=ctx.progress)
    el = time.perf_counter() - t0
    sec.data["seconds"] = el
    ctx.timing(f"diagnosis_seed_{veh}", el)
    caveat = (f"the verdict tests {d.n_cells} RMS values against a stated RMS uncertainty of "
              f"{num(d.rms_uncertainty_db):g} dB (nine numbers cannot estimate their own scatter); with so few "
              "numbers any selection is suggestive, and a wrong parameter and a missing effect that move the "
              "same RMS values cannot be told apart")
    alt = (f"; about as good: {', '.join(a['hypothesis'] for a in d.alternatives)}" if d.alternatives else "")
    if d.selected:
        sec.finding(f"Seed's Table C-1, {veh} ({d.n_cells} measured RMS values), with parameter hypotheses: "
                    f"verdict **{d.verdict}**; selected **{', '.join(d.selected)}**, the held-out "
                    f"discrepancy falls from {num(d.baseline_error):.2f} to {num(d.final_heldout_error):.2f} dB"
                    f"{alt}. Caveat: {caveat}.")
    else:
        sec.finding(f"Seed's Table C-1, {veh} ({d.n_cells} measured RMS values), with parameter hypotheses: "
                    f"verdict **{d.verdict}**; no hypothesis lowers the held-out discrepancy "
                    f"({num(d.baseline_error):.2f} dB) by the required margin. Caveat: {caveat}.")
    sec.text(f"### Seed Table C-1, {veh}\n\n" + _selection_text(d))
    lc = next((r for r in d.ranking if r.effect == "lane_coherence"), None)
    if "lane_coherence" in d.selected and lc is not None:    # a second conclusion on lane correlation
        note = lane_consistency_note(float(lc.params["gamma"]), d.n_cells)
        if note:
            sec.text(note[0])
            sec.finding(note[1])
    sec.table(_ranking_table(
        f"diagnosis_seed_{veh}", f"Table C-1 ({veh}): candidate effects ranked by held-out score", d,
        notes=("Fitting few numbers: "
               f"{d.n_cells} RMS values, held out one (surface, speed) condition at a time. A 1–2 parameter "
               "effect can absorb a large share of so few errors; the ranking is suggestive, not an "
               "identification. RMS values carry no spectral shape, so effects that reshape the spectrum "
               "(envelopment) are confounded with level changes (input scale, friction). The baseline "
               "itself includes linveh's departures from the seed's Table D-5 linear values "
               "(see the frequency section), e.g. the truck's bounce.")))
    rows = Table(f"diagnosis_seed_{veh}_rms", f"Table C-1 ({veh}): measured, seed linear model, linveh "
                 "baseline and the diagnosed model (RMS, g or rad/s²)",
                 ["surface", "speed_mph", "channel", "seed_measured", "seed_linear_D5", "linveh_baseline",
                  "linveh_diagnosed", "ratio_measured_to_diagnosed"],
                 digits={"linveh_diagnosed": FIT_DIGITS, "ratio_measured_to_diagnosed": FIT_DIGITS})
    fin = {(c["surface"], c["speed_mph"], c["channel"]): c["predicted"] for c in d.final_comparison.cells}
    for c in d.baseline_comparison.cells:
        key = (c["surface"], c["speed_mph"], c["channel"])
        seed_lin = TABLE_D5[veh].get((c["surface"], c["speed_mph"]), {}).get(c["channel"])
        rows.add(c["surface"], c["speed_mph"], c["channel"], c["measured"], seed_lin, c["predicted"],
                 fin.get(key), c["measured"] / fin[key] if fin.get(key) else None)
    sec.table(rows)
    sec.text("Largest remaining gaps after the diagnosis: " + "; ".join(d.final_comparison.worst(3)) + ". "
             + _SEED_SUSPECTS[veh])
    for f in _figures(ctx, d, f"diagnosis_seed_{veh}", f"Table C-1 {veh}"):
        sec.figure(f)
    return sec


def _synthetic_part(ctx, i) -> Part:
    """The diagnosis of synthetic set ``i`` of :data:`SYNTHETIC_CASES`: text, ranking, figures, summary row."""
    from linveh.workbench.diagnosis import diagnose
    from linveh.workbench.synthetic import make_set
    case = SYNTHETIC_CASES[i]
    n_cases = 1 if ctx.quick else len(SYNTHETIC_CASES)
    sec = Part(f"synthetic_{i}")
    label = case["effect"] or "none (null set)"
    ctx.progress(f"diagnosis: synthetic set {i + 1}/{n_cases} ({label})")
    ms = make_set(case["vehicle"], case["effect"], params=case["params"], runs=case["runs"],
                  noise=case["noise"], seed=case["seed"])
    t0 = time.perf_counter()
    d = diagnose(ms, progress=ctx.progress)
    el = time.perf_counter() - t0
    top = d.ranking[0]
    mine = next((r for r in d.ranking if r.effect == case["effect"]), None)
    sec.data["hidden_row"] = [
        case["vehicle"], label, ", ".join(f"{k}={num(v):g}" for k, v in case["params"].items()) or None,
        ", ".join(r.kind for r in ms.runs), case["noise"], top.effect if case["effect"] else None,
        _fitted_text(mine) if mine else None,
        mine.improvement if mine else None, ", ".join(d.selected) or "nothing",
        d.baseline_error, d.final_error]
    ctx.timing(f"diagnosis_synthetic_{i}", el)
    sec.text(f"### Synthetic set: {case['vehicle']}, hidden {label}\n\n" + _selection_text(d))
    sec.table(_ranking_table(f"diagnosis_synthetic_{i}", f"Synthetic {case['vehicle']} set, hidden {label}: "
                             "ranking", d))
    for f in _figures(ctx, d, f"diagnosis_synthetic_{i}", f"synthetic {label}"):
        sec.figure(f)
    return sec


def build(ctx, parts=None) -> Section:
    """The section, assembled from its work items' parts (``parts``: {key: Part}; None: built here, in turn)."""
    keys = work_items(ctx.quick)
    if parts is None:
        parts = {k: build_item(ctx, k) for k in keys}
    missing = [k for k in keys if k not in parts]
    if missing:
        raise ValueError(f"diagnosis: parts missing for work items {missing}")
    sec = Section("Diagnosis: which effect is the model missing? (workbench)")
    sec.text(
        "linveh compares a measurement set with the model (overall discrepancy D, dB: root of the mean over runs "
        "of each run's mean-square band/row error), fits each candidate effect's bounded parameters, scores it "
        "on held-out data with a parameter penalty (score = D_heldout·√(1+2k/n)), ranks, and adds effects "
        "greedily while the score falls by ≥ 10 % and by more than the data's own scatter. Ride and psd records "
        "carry sensor noise: each channel's white floor, estimated above the analysis bands for every model "
        "compared, is added to the prediction (linveh.workbench.comparison). The seed did this "
        "by hand (Sections 5–6): its suspects were suspension friction, tire envelopment, left/right profile "
        "correlation, hitch and tow-arm motion, and the soil parameters.")
    sec.text(
        "Hypotheses are the catalog's effects *and* the base model's parameters (`parameter:<name>`: a "
        "stiffness, damping, mass, inertia or geometry of Table D-1/D-3 that may be wrong, bounded ×0.5 … ×2). "
        "Every remaining hypothesis is refitted on top of the selection at every step, with a backward check; "
        "what remains is tested against the data's noise (χ² per run and channel, family-wise 1 %), giving the "
        "verdict: explained, partly explained, not explained, or nothing to explain "
        "(linveh.workbench.verdict).")
    # --- the seed's Table C-1, then Table C-1 on the surveyed traces
    t_total = 0.0
    for veh in ("trailer", "truck"):
        part = parts[f"seed_{veh}"]
        t_total += part.data.get("seconds", 0.0)
        part.into(sec)
    parts["traces"].into(sec)
    # --- synthetic hidden-effect sets
    hid = Table("diagnosis_hidden", "Synthetic sets with a hidden effect (truth: linveh.workbench.synthetic, time domain)",
                ["vehicle", "hidden_effect", "true_params", "runs", "noise", "ranked_first", "fitted_params",
                 "improvement", "selected", "baseline_dB", "final_dB"], digits=FIT_DIGITS,
                notes=("improvement = 1 − score/D (held-out, with the parameter penalty). The truth generator "
                       "simulates the nonlinear vehicle in the time domain on random profiles; the diagnosis "
                       "uses the frequency-domain / equivalent-linear path, so a perfect fit is not expected."))
    for k in keys:
        if k.startswith("synthetic_"):
            hid.add(*parts[k].data["hidden_row"])
            parts[k].into(sec)
    sec.table(hid)
    ctx.timing("diagnosis_seed_total", t_total)   # in the run log (.linveh-run.json), not in the committed report
    hr = hid.records()
    known = [r for r in hr if r["hidden_effect"] != "none (null set)"]
    found = [r for r in known if r["ranked_first"] == r["hidden_effect"]
             and r["hidden_effect"] in r["selected"].split(", ")]
    null = [r for r in hr if r["hidden_effect"] == "none (null set)"]
    txt = (f"Synthetic sets with a known hidden effect: {len(found)} of {len(known)} recovered (ranked first and "
           "selected: " + "; ".join(f"{r['hidden_effect']} true {r['true_params']}, fitted {r['fitted_params']}"
                                   for r in found) + ")" if found else
           f"Synthetic sets with a known hidden effect: 0 of {len(known)} recovered")
    if null:
        txt += f"; the null set (noise only) selects {null[0]['selected']}"
    sec.finding(txt + ".")
    return sec


def _traces_table(ctx, sec):
    """Table C-1 against the linear baseline on C·Ω⁻² and on the surveyed traces' own spectra."""
    from linveh.workbench.comparison import compare
    from linveh.workbench import VehicleModel
    from linveh.terrain import seed_profile
    ctx.progress("diagnosis: Table C-1 on the surveyed traces")
    t = Table("table_C1_on_traces", "Table C-1 against linveh's linear model driven by C·Ω⁻² and by the surveyed "
              "traces' own spectra (no added effect)",
              ["vehicle", "surface", "speed_mph", "channel", "seed_measured", "linveh_on_C", "error_on_C_dB",
               "linveh_on_traces", "error_on_traces_dB"],
              notes="error = 20·log10(measured/predicted) (positive: model too low). Traces: Table A-1's lanes "
                    "under the tires (trailer: hard trailer lane, soft centre lane; truck: left and right "
                    "lanes, with their measured coherency), `linveh.io.seed_measurements(vehicle, "
                    "road='traces')`, linear interpolation between the surveyed points. Caveat: the 15 in lanes "
                    "resolve waves down to 30 in only (at 3 mph their Nyquist wavenumber is 1.76 Hz): above "
                    "that the traces hold only the images of the interpolation, far below C·Ω⁻², so on the "
                    "wheel-hop band 'on traces' says that the measured vehicle saw much less short-wave input "
                    "than C·Ω⁻², not how much (a real tire's envelopment acts the same way).")
    D = {}
    for veh in ("trailer", "truck"):
        comps = {"C": compare(seed_measurements(veh), VehicleModel(veh)),
                 "traces": compare(seed_measurements(veh, road="traces"), VehicleModel(veh))}
        tr = {(c["surface"], c["speed_mph"], c["channel"]): c for c in comps["traces"].cells}
        for c in comps["C"].cells:
            k = (c["surface"], c["speed_mph"], c["channel"])
            t.add(veh, *k, c["measured"], c["predicted"], c["error_db"], tr[k]["predicted"], tr[k]["error_db"])
        for road, comp in comps.items():
            for surf in ("hard", "soft"):
                D[(veh, surf, road)] = float(np.sqrt(np.mean([c["error_db"] ** 2 for c in comp.cells
                                                              if c["surface"] == surf])))
    sec.table(t)
    # the trailer's hard-course trace, a 15 in lane: its Nyquist wavenumber at 3 mph
    nyq = mph_to_ft_s(3.0) / (2 * seed_profile("hard", "trailer").spacing_ft)

    def verdict(veh, surf):
        a, b = D[(veh, surf, "traces")], D[(veh, surf, "C")]
        word = "better than" if a < b - 0.3 else ("worse than" if a > b + 0.3 else "no better than")
        return f"{num(a):.1f} dB on the traces, {word} {num(b):.1f} dB on C·Ω⁻²"

    sec.finding(
        "Table C-1 on the surveyed traces (the linear model driven by the traces' own spectra, no added effect): "
        f"hard course, trailer {verdict('trailer', 'hard')}; truck {verdict('truck', 'hard')}; soft course, "
        f"trailer {verdict('trailer', 'soft')}, truck {verdict('truck', 'soft')}. "
        + ("The trailer's hard-course gain is the seed's own Table 5 observation (the actual profile close to "
           "the measurements at 3 mph), obtained without a simulation. "
           if D[("trailer", "hard", "traces")] < D[("trailer", "hard", "C")] - 0.3 else "")
        + "The 15 in traces carry no waves shorter than 30 in (above "
        f"{num(nyq):.2f} Hz at 3 mph), so on the wheel this says only that the measured vehicle saw far less "
        "short-wave input than C·Ω⁻² (the role tire_envelopment takes on Table C-1 with C).")
