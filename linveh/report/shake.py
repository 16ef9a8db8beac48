"""Report section: shake tests (seed Section 5.2, Figures 9-18).

The seed shook the trailer on one hydraulic shaker (0.1, 0.25, 0.5 and 1.2 in
peak-to-peak displacement from 0.5 Hz upward, then a constant 1 g once reached)
and the truck on four shakers, one wheel at a time (right front, right rear) at
0.1 g and 0.3 g peak to peak. Its measured transfer functions exist only as
figures (no numbers in the text), so this section shows the seed's test
sequence **simulated** on

* the linear model (Appendix D), by frequency response and by steady-state sine
  simulation (the two must agree: the linear-equality check);
* a model with Coulomb friction in the suspension (elasto-plastic element of
  :mod:`linveh.nonlinear.core`, stick stiffness 100 × k_susp), the effect the
  seed blames for the departure at small amplitude;
* a model with a bump stop (a hardening check of the diagnostics).

The friction forces (trailer 25 lb, about 4 % of its 629 lb static spring load;
truck 100 lb per corner, 7-9 % of 1116-1451 lb) and the bump stops are
**assumed, illustrative** values: the seed gives no friction value and its
measured curves have no numbers, so nothing is fitted to the seed here.

Decisions: the seed's "one g level" is read as 1 g **peak** (separation from
the table happens when the downward table acceleration exceeds 1 g); the
frequency grids are linveh's (Figure 9's grid is not legible);
"Figure 12 equivalent" shows the constant-acceleration (1 g ceiling) part of the
trailer sweeps.
"""

from __future__ import annotations

import numpy as np

from linveh.units import G_IN_S2
from .core import Section, Table, num
from linveh.shake import (ShakeResult, diagnose_amplitude, plot_shake, run_sequence, seed_test_sequence,
                          shake_test)
from linveh.data import seed_values as SV
from linveh.shake.diagnostics import resonances
from linveh import models

__all__ = ["build", "build_item", "work_items", "FRICTION_LB", "BUMP_STOP", "ITEM_TYPICAL_S"]

#: Assumed Coulomb friction force per suspension element, lb (illustrative, see module docstring).
FRICTION_LB = {"trailer": 25.0, "truck": 100.0}
#: Assumed bump stops (gap_in, k_lb_in) for the hardening check.
BUMP_STOP = {"trailer": dict(gap_in=0.3, k_lb_in=1500.0), "truck": dict(gap_in=0.5, k_lb_in=2000.0)}
#: The simulated models of the seed sequences: short name -> (row label, shake_test options).
_SIM_MODELS = {"sim": (None, lambda v: dict(method="simulate")),       # the linear model, tire lift-off on
               "friction": ("friction", lambda v: dict(susp_friction_lb=FRICTION_LB[v])),
               "bump": ("bump stop", lambda v: dict(bump_stop=BUMP_STOP[v]))}
#: Typical build times of the work items (s, a loaded 2-core machine; ordering of the parallel schedule only).
ITEM_TYPICAL_S = {f"{v}:{m}:{i}:{lev}": t for v, m, ins, levs, t in
                  (("truck", "friction", ("rf", "rr"), ("0.1g", "0.3g"), 15.0),
                   ("truck", "bump", ("rf", "rr"), ("0.1g", "0.3g"), 14.0),
                   ("truck", "sim", ("rf", "rr"), ("0.1g", "0.3g"), 2.0),
                   ("trailer", "friction", ("tire",), ("0.1in", "0.25in", "0.5in", "1.2in"), 4.0),
                   ("trailer", "bump", ("tire",), ("0.1in", "0.25in", "0.5in", "1.2in"), 3.0),
                   ("trailer", "sim", ("tire",), ("0.1in", "0.25in", "0.5in", "1.2in"), 2.0))
                  for i in ins for lev in levs}


def _sequence(vehicle, quick):
    """The seed's shake sequence of ``vehicle`` (quick: every other frequency)."""
    seq = seed_test_sequence(vehicle)
    if quick:
        seq = type(seq)(seq.vehicle, seq.inputs, seq.levels, seq.freqs_hz[::2], seq.note)
    return seq


def work_items(quick=False) -> list:
    """The section's independent simulations (keys for :func:`build_item`): one per vehicle, simulated
    model (``sim`` linear, ``friction``, ``bump``), driven input and level of the seed sequence.

    Each dwell of a sequence is simulated on its own (:func:`linveh.shake.simulate.steady_sine`), so
    the pieces joined in sequence order (:func:`_simulated`) are the whole sequence's result, the same
    numbers whether built in one process or several.
    """
    keys = []
    for vehicle in ("trailer", "truck"):
        seq = _sequence(vehicle, quick)
        for m in _SIM_MODELS:
            keys += [f"{vehicle}:{m}:{inp}:{lev.label}" for inp in seq.inputs for lev in seq.levels]
    return keys


def build_item(ctx, key):
    """Simulate one piece of a sequence (:func:`work_items`); returns its ShakeResult."""
    try:
        vehicle, m, inp, lev_label = key.split(":")
        seq = _sequence(vehicle, ctx.quick)
        lev = next(lv for lv in seq.levels if lv.label == lev_label)
        kw = _SIM_MODELS[m][1](vehicle)
    except (ValueError, KeyError, StopIteration):
        raise ValueError(f"shake work item: unknown key {key!r}; expected one of "
                         f"{work_items(ctx.quick)}") from None
    return shake_test(seq.vehicle, seq.freqs_hz, [lev], [inp], **kw)


def _simulated(vehicle, m, seq, pieces):
    """The sequence's result of model ``m`` joined from its pieces in sequence order (inputs, then levels),
    as :func:`linveh.shake.run_sequence` orders its rows; lift-off dwells joined likewise."""
    parts = [pieces[f"{vehicle}:{m}:{inp}:{lev.label}"] for inp in seq.inputs for lev in seq.levels]
    res = ShakeResult.concat(parts)
    res.meta["lift_off_dwells"] = [x for p in parts for x in p.meta.get("lift_off_dwells", [])]
    res.meta.pop("elapsed_s", None)
    return res


def _ceiling_rows(res, ceiling_g_peak=1.0):
    """Rows of a displacement sweep whose input was held at the acceleration ceiling (1 g peak)."""
    acc = 0.5 * res.input_disp_pp_in * (2 * np.pi * res.freq_hz) ** 2 / G_IN_S2
    idx = np.nonzero(acc >= ceiling_g_peak * (1 - 1e-6))[0]
    sub = res._take(idx)
    sub.level = np.array([f"{l} sweep at 1 g" for l in sub.level], dtype=object)
    sub.level_order = tuple(f"{l} sweep at 1 g" for l in res.level_order if f"{l} sweep at 1 g" in set(sub.level))
    return sub


def _bounce_peaks(d, inp=None):
    """{level: bounce gain-peak frequency (Hz)} of a diagnosis, for one input (the first if None)."""
    rows = [r for r in d.resonance_rows if r["channel"] == "bounce"]
    inp = rows[0]["input"] if (inp is None and rows) else inp
    return {r["level"]: r["peak_freq_hz"] for r in rows if r["input"] == inp}


def _findings(sec, lin_tab, flag_tab, results, f_locked):
    """Key findings from the linear check, the amplitude flags and the friction model's resonance shift."""
    lr = lin_tab.records()
    sec.finding(f"Linear equality: the sine simulation of the seed's shake sequences equals the linear frequency "
                f"response within {num(max(r['max_gain_diff_pct'] for r in lr)):.2g} % in gain and "
                f"{num(max(r['max_phase_diff_deg'] for r in lr)):.2g}° in phase (test tolerance 0.5 %).")
    fl = flag_tab.records()
    sec.finding("Amplitude diagnostics on the simulated sequences: "
                + "; ".join(f"{r['vehicle']} {r['model']} model → *{r['flag']}*" for r in fl)
                + ". The flag rule tells the three model kinds apart; the seed's measured curves have no "
                "numbers, so its vehicles cannot be flagged here.")
    lin_pk = _bounce_peaks(results[("trailer", "linear")][1])
    fr_pk = _bounce_peaks(results[("trailer", "friction")][1])
    if fr_pk and lin_pk:
        levs = list(fr_pk)
        lo, hi = levs[0], levs[-1]
        sec.finding(f"Trailer with {num(FRICTION_LB['trailer']):g} lb suspension friction (an assumed value): the "
                    f"body resonance moves from {num(fr_pk[hi]):.2f} Hz at {hi} p-p to {num(fr_pk[lo]):.2f} Hz at {lo} "
                    f"(linear model {num(lin_pk[lo]):.2f} Hz; suspension locked: {num(f_locked):.2f} Hz), the seed's "
                    "qualitative observation (departure from the linear model at small amplitude).")


def build(ctx, parts=None) -> Section:
    """The section; ``parts``: {work item key: ShakeResult} (:func:`work_items`; None: simulated here)."""
    import matplotlib
    matplotlib.use("Agg")
    if parts is None:
        parts = {k: build_item(ctx, k) for k in work_items(ctx.quick)}

    sec = Section("Shake tests")
    sec.text(
        "Seed Section 5.2: sinusoidal shake tests of the trailer (one shaker, four peak-to-peak "
        "displacement levels with a 1 g ceiling) and the truck (one wheel at a time, 0.1 g and 0.3 g "
        "peak to peak). The seed's measured transfer functions (Figures 10-18) exist only as figures, so "
        "linveh simulates the seed's test sequence on the linear model, on a model with Coulomb "
        "friction in the suspension (the seed's explanation of the small-amplitude departure) and on a "
        "model with a bump stop. Friction forces (trailer 25 lb, truck 100 lb per corner) and bump stops "
        "are assumed illustrative values, not fitted to the seed. `linveh.plot_shake` draws any user "
        "shake CSV the same way. The seed's 1 g ceiling is read as 1 g peak (a body resting on the table "
        "separates when the table's downward acceleration exceeds 1 g).")
    quick = bool(getattr(ctx, "quick", False))
    lin_tab = Table("shake_linear_check", "Linear equality: sine simulation vs frequency response (seed sequence)",
                    ["vehicle", "input", "channel", "n_dwells", "max_gain_diff_pct", "max_phase_diff_deg"],
                    notes="Sine simulation with `linveh.nonlinear.core.run` (no friction, tire lift-off on), started "
                          "from the linear steady state, fundamental fitted over whole periods; the frequency "
                          "response is `linveh.transfer.elevation_response`. Tolerance of the tests: 0.5 %.")
    flag_tab = Table("shake_flags", "Amplitude diagnostics of the simulated seed sequences",
                     ["vehicle", "model", "flag", "homogeneous", "levels", "bounce_peak_hz_per_level",
                      "lift_off_dwells"],
                     notes="Flag rule (linveh.shake.diagnostics): a refitted suspension damping that falls from "
                           "the smallest to the largest level by > 10 % and > 3 standard errors -> friction-like; "
                           "a stiffness that rises likewise -> bump-stop-like; neither and the gains overlay "
                           "within 5 % -> consistent with linear. The linear row is diagnosed on the frequency-"
                           "response gains (lift_off_dwells from the sine simulation of the linear check). "
                           "lift_off_dwells: dwells in which the tire left the shaker (seed: at 1 g 'the trailer "
                           "was close to separating').")
    refit_tab = Table("shake_refit", "Per-level linear refit (equivalent suspension stiffness and damping, per element)",
                      ["vehicle", "model", "level", "disp_pp_in_median", "quantity", "value", "se_ln",
                       "at_bound", "rms_ln_resid"])
    results = {}
    for vehicle in ("trailer", "truck"):
        seq = _sequence(vehicle, quick)
        ctx.progress(f"shake: {vehicle}: {seq.n_points} dwells per model")
        lin = run_sequence(seq)
        sim = _simulated(vehicle, "sim", seq, parts)        # tire lift-off on, as on the real shaker
        for inp in lin.inputs():
            for ch in lin.channels():
                a, b = lin.select(input=inp, channel=ch), sim.select(input=inp, channel=ch)
                dph = (b.phase_deg - a.phase_deg + 180) % 360 - 180
                lin_tab.add(vehicle, inp, ch, len(a), float(np.max(np.abs(b.gain / a.gain - 1)) * 100),
                            float(np.max(np.abs(dph))))
        lin.meta["lift_off_dwells"] = sim.meta["lift_off_dwells"]
        models_ = {"linear": lin}
        for m in ("friction", "bump"):
            models_[_SIM_MODELS[m][0]] = _simulated(vehicle, m, seq, parts)
        for name, res in models_.items():
            d = diagnose_amplitude(res, vehicle)
            peaks = [f"{r['level']}:{r['input']}:{num(r['peak_freq_hz']):.2f}" for r in d.resonance_rows
                     if r["channel"] == "bounce"]
            flag_tab.add(vehicle, name, d.flag, d.homogeneous, " ".join(res.levels()), " ".join(peaks),
                         len(res.meta.get("lift_off_dwells", [])))
            for r in d.refit_rows:
                for key, val in r.items():
                    if key.startswith(("k_", "c_")):
                        q = key.split("_")[0]
                        gname = key.split("_")[1]
                        refit_tab.add(vehicle, name, r["level"], r["disp_pp_in_median"], key, val,
                                      r[f"se_ln_{q}_{gname}"], r[f"at_bound_{q}_{gname}"], r["rms_ln_resid"])
            results[(vehicle, name)] = (res, d)
    sec.table(lin_tab)
    st = models.structure("trailer")
    dense = shake_test("trailer", np.geomspace(0.5, 15.0, 1500), ["1in"], channels=["bounce", "wheel"])
    pk = {r["channel"]: r for r in resonances(dense)}
    hi = dense._take(np.nonzero((dense.freq_hz >= 4.0) & (dense.channel == "wheel"))[0])
    pk["wheel"] = resonances(hi)[0]            # the wheel-hop peak (above 4 Hz; the global one is the body's)
    f_locked = float(np.sqrt(st.k_tire[0] / (st.M[0, 0] + st.M[1, 1])) / (2 * np.pi))
    modal = models.modal_table("trailer")
    res_tab = Table("shake_trailer_resonance", "Trailer linear model: shake-gain peaks beside Table D-4",
                    ["mode", "linveh_gain_peak_hz", "linveh_damped_hz", "linveh_zeta", "seed_table_D4_hz",
                     "ratio_peak_to_seed", "linveh_peak_gain"],
                    notes="linveh_gain_peak_hz: peak of the acceleration gain (wheel: the local peak above 4 Hz); "
                          "linveh_damped_hz and zeta from `linveh.models.modal_table`. Table D-4 gives resonant "
                          "frequencies; the heavily damped wheel mode (zeta about 0.45) puts the wheel's gain "
                          "peak well below its modal frequency, so the peak is not the quantity Table D-4 "
                          "prints. Suspension locked by friction (body and wheel on the tire alone): "
                          f"{num(f_locked):.2f} Hz, the frequency the friction model's small-level peak moves toward.")
    for mode, ch in (("sprung", "bounce"), ("unsprung", "wheel")):
        mr = modal.row(mode)
        res_tab.add(f"{mode} ({ch})", pk[ch]["peak_freq_hz"], mr.damped_hz, mr.damping_ratio,
                    SV.TABLE_D4[mode], pk[ch]["peak_freq_hz"] / SV.TABLE_D4[mode], pk[ch]["peak_gain"])
    sec.table(res_tab)
    df_tab = Table("shake_df_check", "Friction model: workbench describing function vs sine simulation (bounce)",
                   ["vehicle", "level", "input", "max_gain_diff_pct", "median_gain_diff_pct"],
                   notes="`linveh.effects` VehicleModel with the same suspension_friction force, "
                         "`shake_gains` (describing-function linearization of the elasto-plastic element: stick "
                         "spring in series with the slider, the element the sine simulation runs; see "
                         "linveh/workbench/effects/suspension_friction.py) against the friction simulation of this section. "
                         "The describing function keeps only the fundamental: the largest gaps sit on the sharp, "
                         "lightly damped resonance of the suspension-locked vehicle (truck near 3 Hz), where the "
                         "gain is most sensitive to how much of each cycle the suspension slips; elsewhere the "
                         "two agree within about 1 %.")
    try:
        from linveh.workbench.model import VehicleModel
    except ImportError:  # pragma: no cover - the workbench is optional here
        VehicleModel = None
    if VehicleModel is not None:
        for vehicle in ("trailer", "truck"):
            simf = results[(vehicle, "friction")][0]
            vm = VehicleModel(vehicle).with_effect("suspension_friction", friction_lb=FRICTION_LB[vehicle])
            df = shake_test(vehicle, np.unique(simf.freq_hz), simf.levels(), simf.inputs(), model=vm,
                            channels=["bounce"])
            for lev in simf.levels():
                for inp in simf.inputs():
                    a = df.select(level=lev, input=inp, channel="bounce").gain
                    b = simf.select(level=lev, input=inp, channel="bounce").gain
                    r = np.abs(a / b - 1) * 100
                    df_tab.add(vehicle, lev, inp, float(r.max()), float(np.median(r)))
        sec.table(df_tab)

    # figures: friction model as points, linear model and friction model curves
    tr_f = results[("trailer", "friction")][0]
    tr_f.meta["label"] = "friction model"
    fig = plot_shake(tr_f, model="linear", vehicle="trailer", channels=["bounce"],
                     title="Trailer, tire patch to body bounce, constant displacement levels (Fig. 10 equivalent)")
    sec.figure(ctx.savefig(fig, "shake_fig10_trailer_bounce",
                           "Figure 10 equivalent: trailer tire-patch-to-body gain at 0.1/0.25/0.5/1.2 in p-p "
                           "(1 g peak ceiling), model with 25 lb suspension friction (points) vs the linear model "
                           "(line). Small levels: the resonance moves up toward the suspension-locked tire mode."))
    fig = plot_shake(tr_f, model="linear", vehicle="trailer", channels=["wheel"],
                     title="Trailer, tire patch to wheel (Fig. 11 equivalent)")
    sec.figure(ctx.savefig(fig, "shake_fig11_trailer_wheel",
                           "Figure 11 equivalent: trailer tire-patch-to-wheel gain, same levels and models."))
    ceil = _ceiling_rows(tr_f)
    ceil.meta["label"] = "friction model"
    fig = plot_shake(ceil, model="linear", vehicle="trailer", channels=["bounce"],
                     title="Trailer, tire patch to body at constant 1 g peak input (Fig. 12 equivalent)")
    sec.figure(ctx.savefig(fig, "shake_fig12_trailer_const_accel",
                           "Figure 12 equivalent: the constant-acceleration (1 g peak) part of the four sweeps; "
                           "above each sweep's ceiling frequency the input is the same, so the sweeps coincide."))
    tk_f = results[("truck", "friction")][0]
    tk_f.meta["label"] = "friction model"
    for inp, figs in (("rf", "13-15"), ("rr", "16-18")):
        fig = plot_shake(tk_f, model="linear", vehicle="truck", inputs=[inp],
                         title=f"Truck, {inp} input, 0.1 g and 0.3 g p-p (Figs. {figs} equivalent)")
        sec.figure(ctx.savefig(fig, f"shake_truck_{inp}",
                               f"Figures {figs} equivalent: truck {inp} wheel input to body bounce, pitch and roll, "
                               f"model with 100 lb friction per corner (points) vs the linear model (line)."))
    sec.table(flag_tab)
    sec.table(refit_tab)
    d_tr = results[("trailer", "friction")][1]
    sec.text("Trailer friction model, diagnostics report:\n\n```\n" + d_tr.report() + "\n```")
    _findings(sec, lin_tab, flag_tab, results, f_locked)
    sec.text(
        "Comparison with the seed (qualitative: its figures carry no numbers). The seed's trailer data "
        "depart from the linear model at small displacement and approach it as the displacement grows; "
        "the friction model does the same: its body resonance sits near the linear model's at 1.2 in p-p "
        "and moves toward the suspension-locked tire mode (about 3.4 Hz) at 0.1 in. For the truck the "
        "seed reports that the vehicle vibrated 'pretty much as a rigid body' at 0.1-0.3 g; with 100 lb "
        "friction per leaf spring the model's body resonances indeed move well above the linear model's "
        "and the gains at the two levels differ strongly. Whether the real friction level is close to "
        "the assumed one cannot be checked without the measured numbers.")
    return sec
