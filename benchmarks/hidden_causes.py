"""Hidden-cause sets (issue 10): generate each set once, diagnose it, print what was found against the truth.

Each case of :data:`CASES` is a synthetic measurement set made by
:func:`linveh.workbench.synthetic.make_set` (time-domain truth, independent of the
hypotheses' code) hiding one kind of cause the diagnosis must handle honestly:
a masked pair of effects, a wrong stiffness / damping / mass, a sensor low-pass, a
channel's calibration gain, physics outside the catalog (asymmetric damper,
progressive spring), strong bump stops, tire lift-off on the soft course, null sets
at 2 % and 5 % noise (ride and RMS-only), and an RMS-only set where two hypotheses tie.
Sets are cached in a folder (default ``/tmp/team/sets``, ``--folder``); the truth of
each set is written beside it (``<id>.truth.json``), never inside it.

Run::

    python benchmarks/hidden_causes.py                  # every case
    python benchmarks/hidden_causes.py masked-pair k_tire-30pc --folder /tmp/sets --regen

For each case it prints the generation time, the diagnosis time, the selection, each
fitted value against the truth (relative error), the verdict and any stated
alternative with its separating measurement. ``tests/test_hidden_causes.py`` uses the
same cases (:func:`get_set`) and asserts the issue's must-show list.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HARD, SOFT = 1.4e-5, 2.32e-4
RIDE_PSD = [{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
            {"kind": "psd", "surface": "hard", "speed_mph": 6.0}]
SHAKE = {"kind": "shake", "levels": ["0.1in", "0.5in"]}
RMS_ONLY = [{"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0], ["hard", 9.0]]}]

#: The hidden-cause cases: ``make`` = make_set keyword arguments, ``truth`` = fitted-value keys of
#: the diagnosis (``<hypothesis>.<param>`` or ``parameter:<name>``) -> true value, ``expect`` = the
#: must-show rule of issue 10 that applies.
CASES = [
    dict(id="masked-pair", expect="masked_pair",
         make=dict(vehicle="trailer", effects={"tire_envelopment": {"length_in": 8.0},
                                               "suspension_friction": {"friction_lb": 30.0}},
                   runs=RIDE_PSD + [SHAKE], noise=0.02, seed=101),
         truth={"tire_envelopment.length_in": 8.0, "suspension_friction.friction_lb": 30.0}),
    dict(id="k_tire-30pc", expect="parameter",
         make=dict(vehicle="trailer", true_params={"k_tire": 1.3 * 915.0}, runs=RIDE_PSD, noise=0.02, seed=102),
         truth={"parameter:k_tire": 1.3 * 915.0}),
    dict(id="c_susp-40pc-soft", expect="parameter",
         make=dict(vehicle="trailer", true_params={"c_susp": 0.6 * 16.0}, runs=RIDE_PSD, noise=0.02, seed=103),
         truth={"parameter:c_susp": 0.6 * 16.0}),
    dict(id="m_body-25pc", expect="parameter",
         make=dict(vehicle="trailer", true_params={"m_body": 1.25 * 1.63}, runs=RIDE_PSD, noise=0.02, seed=104),
         truth={"parameter:m_body": 1.25 * 1.63}),
    dict(id="sensor-lowpass-8hz", expect="chain",
         make=dict(vehicle="trailer", effects={"sensor_lowpass": {"corner_hz": 8.0, "order": 2}},
                   runs=RIDE_PSD, noise=0.02, seed=105),
         truth={"sensor_lowpass.corner_hz": 8.0, "sensor_lowpass.order": 2.0}),
    dict(id="channel-gain-bounce", expect="chain",
         make=dict(vehicle="trailer", effects={"channel_gain": {"channel": "bounce", "gain": 1.25}},
                   runs=RIDE_PSD, noise=0.02, seed=106),
         truth={"channel_gain:bounce.gain": 1.25}),
    dict(id="asymmetric-damper", expect="outside",
         make=dict(vehicle="trailer", effects={"asymmetric_damper": {"c_compression_lb_s_in": 6.0,
                                                                     "c_rebound_lb_s_in": 26.0}},
                   runs=RIDE_PSD + [SHAKE], noise=0.02, seed=107),
         truth={}),
    dict(id="progressive-spring", expect="outside",
         make=dict(vehicle="trailer", effects={"progressive_spring": {"k3_lb_in3": 3000.0}},
                   runs=RIDE_PSD + [SHAKE], noise=0.02, seed=108),
         truth={}),
    dict(id="bump-stops-strong", expect="bump_stop",
         make=dict(vehicle="trailer", effects={"bump_stop": {"gap_in": 0.08, "k_lb_in": 1500.0}},
                   runs=RIDE_PSD + [{"kind": "shake", "levels": ["0.1in", "0.3in", "0.5in"]}], noise=0.02,
                   seed=109),
         truth={"bump_stop.gap_in": 0.08, "bump_stop.k_lb_in": 1500.0}),
    dict(id="lift-off-soft", expect="outside",
         make=dict(vehicle="trailer", runs=[{"kind": "ride", "surface": "soft", "speed_mph": 6.0},
                                            {"kind": "psd", "surface": "soft", "speed_mph": 9.0}],
                   noise=0.02, seed=110),
         truth={}),
    dict(id="null-ride-2pc", expect="null",
         make=dict(vehicle="trailer", runs=RIDE_PSD, noise=0.02, seed=111), truth={}),
    dict(id="null-ride-5pc", expect="null",
         make=dict(vehicle="trailer", runs=RIDE_PSD, noise=0.05, seed=112), truth={}),
    dict(id="null-rms-2pc", expect="null",
         make=dict(vehicle="trailer", runs=RMS_ONLY, noise=0.02, seed=113), truth={}),
    dict(id="null-rms-5pc", expect="null",
         make=dict(vehicle="trailer", runs=RMS_ONLY, noise=0.05, seed=114), truth={}),
    # one RMS condition: the towing truck's hitch motion and a pitch calibration gain both raise only the
    # pitch RMS, by one number each: a tie that a record's spectrum (or a second speed) separates
    dict(id="tie-rms", expect="tie",
         make=dict(vehicle="trailer", effects={"hitch_coupling": {"transfer": 1.2}},
                   runs=[{"kind": "rms", "conditions": [["hard", 6.0]]}], noise=0.02, seed=115),
         truth={"hitch_coupling.transfer": 1.2}),
]
CASE_BY_ID = {c["id"]: c for c in CASES}


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if hasattr(x, "item"):
        return x.item()
    return x


def get_set(case, folder, regen=False, extra_runs=(), suffix=""):
    """The case's measurement set, generated once and cached in ``folder``.

    Parameters
    ----------
    case : dict
        One of :data:`CASES`.
    folder : str or Path
        Cache folder: the set in ``<folder>/<id><suffix>/``, its truth in ``<folder>/<id><suffix>.truth.json``
        (with the make_set arguments under ``_spec``: a changed case is generated again).
    regen : bool
        Generate again even if cached.
    extra_runs : sequence of dict
        Runs added to the case's own (same truth and seed), e.g. a separating measurement.
    suffix : str
        Appended to the id of the cached folder (for sets with ``extra_runs``).

    Returns
    -------
    (MeasurementSet, dict, float)
        The set (loaded from disk, as a user would), its truth and the generation time (s; 0 if cached).
    """
    from linveh.io import load_measurements
    from linveh.workbench.synthetic import make_set
    folder = Path(folder)
    path = folder / f"{case['id']}{suffix}"
    tpath = folder / f"{case['id']}{suffix}.truth.json"
    t_gen = 0.0
    kw = dict(case["make"])
    kw["runs"] = list(kw["runs"]) + list(extra_runs)
    spec = _jsonable(kw)
    cached = json.loads(tpath.read_text()) if tpath.exists() else None
    if regen or not (path / "manifest.json").exists() or cached is None or cached.get("_spec") != spec:
        t0 = time.perf_counter()
        ms = make_set(path=path, overwrite=True, **kw)
        t_gen = time.perf_counter() - t0
        tpath.write_text(json.dumps(dict(_jsonable(ms.truth), _spec=spec), indent=1))
    return load_measurements(path), json.loads(tpath.read_text()), t_gen


def run_for(measurement, ceiling_g_peak=100.0):
    """A make_set run specification that makes a separating measurement (:mod:`linveh.workbench.ambiguity`).

    Parameters
    ----------
    measurement : dict
        ``kind`` ride | rms | shake with the keys of ``separating_measurement``.
    ceiling_g_peak : float
        Shake ceiling given to the displacement level (high: the dwell has exactly ``level_pp_in``).

    Returns
    -------
    dict
    """
    k = measurement["kind"]
    if k in ("ride", "psd"):
        return {"kind": "ride", "surface": measurement["surface"], "speed_mph": float(measurement["speed_mph"]),
                "id": "separating-ride"}
    if k == "rms":
        return {"kind": "rms", "conditions": [[measurement["surface"], float(measurement["speed_mph"])]],
                "id": "separating-rms"}
    if k == "shake":
        f = float(measurement["freq_hz"])
        freqs = sorted({round(f * r, 3) for r in (0.7, 1.0, 1.4)})
        return {"kind": "shake", "levels": [f"{float(measurement['level_pp_in']):g}in"],
                "inputs": [measurement["input"]], "freqs_hz": freqs, "ceiling_g_peak": ceiling_g_peak,
                "id": "separating-shake"}
    raise ValueError(f"measurement: kind must be ride, psd, rms or shake, got {k!r}")


def fitted(d):
    """The diagnosis's fitted values: ``final_params()`` when the engine has it, else the JSON's."""
    if hasattr(d, "final_params"):
        fp = d.final_params
        return dict(fp() if callable(fp) else fp)
    return dict(d.to_dict().get("final_params", {}))


def summarize(case, d, truth_values, t_gen, t_diag):
    """One case's result as a dict (selection, fitted vs truth, verdict, alternatives, times)."""
    fp = fitted(d)
    rows = []
    for key, true in truth_values.items():
        got = fp.get(key)
        rows.append({"param": key, "true": true, "fitted": got,
                     "rel_error": None if got is None else got / true - 1.0})
    alts = [{k: a.get(k) for k in ("hypothesis", "instead_of", "heldout_error", "separating_measurement")}
            for a in (getattr(d, "alternatives", None) or [])]
    return {"id": case["id"], "expect": case["expect"], "selected": list(d.selected),
            "verdict": getattr(d, "verdict", None), "fitted_vs_truth": rows, "alternatives": alts,
            "baseline_db": getattr(d, "baseline_error", None), "t_generate_s": t_gen, "t_diagnose_s": t_diag}


def main(argv=None):
    from linveh.workbench.diagnosis import diagnose
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cases", nargs="*", help=f"case ids (default all): {', '.join(CASE_BY_ID)}")
    ap.add_argument("--folder", default="/tmp/team/sets", help="cache folder of the sets")
    ap.add_argument("--regen", action="store_true", help="generate the sets again")
    ap.add_argument("--json", help="write the results there (JSON)")
    ap.add_argument("--report", action="store_true", help="print each diagnosis's full report")
    a = ap.parse_args(argv)
    unknown = [c for c in a.cases if c not in CASE_BY_ID]
    if unknown:
        ap.error(f"unknown case(s) {unknown}; known: {', '.join(CASE_BY_ID)}")
    Path(a.folder).mkdir(parents=True, exist_ok=True)
    results = []
    for case in [CASE_BY_ID[c] for c in a.cases] if a.cases else CASES:
        ms, truth, t_gen = get_set(case, a.folder, regen=a.regen)
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            d = diagnose(ms, progress=False)
        except Exception as err:          # report the engine's failure on this case and go on
            print(f"\n== {case['id']}: diagnose raised {type(err).__name__}: {err}")
            results.append({"id": case["id"], "expect": case["expect"], "selected": None,
                            "verdict": f"error: {type(err).__name__}", "t_diagnose_s": time.perf_counter() - t0})
            continue
        t_diag = time.perf_counter() - t0
        r = summarize(case, d, case["truth"], t_gen, t_diag)
        r["cpu_diagnose_s"] = time.process_time() - c0
        results.append(r)
        recs = {k: {kk: (round(vv, 3) if isinstance(vv, float) else vv) for kk, vv in v.items()
                    if kk in ("separation_fraction", "bump_engaged_fraction")}
                for k, v in truth.get("records", {}).items()}
        base = f"; baseline {r['baseline_db']:.2f} dB" if r["baseline_db"] is not None else ""
        print(f"\n== {case['id']} ({case['expect']}): generated {t_gen:.1f} s, diagnosed {t_diag:.1f} s "
              f"({r['cpu_diagnose_s']:.1f} s CPU){base}")
        print(f"   selected: {r['selected'] or 'nothing'}; verdict: {r['verdict']}")
        for row in r["fitted_vs_truth"]:
            got = "not fitted" if row["fitted"] is None else f"{row['fitted']:.4g} ({row['rel_error']:+.1%})"
            print(f"   {row['param']}: true {row['true']:.4g}, fitted {got}")
        for alt in r["alternatives"]:
            print(f"   alternative: {alt['hypothesis']} instead of {alt['instead_of']} "
                  f"(held-out {alt['heldout_error']:.3g} dB); separating: {alt['separating_measurement']}")
        if any(recs.values()):
            print(f"   truth records: {recs}")
        if a.report:
            print(d.report())
    if a.json:
        Path(a.json).write_text(json.dumps(_jsonable(results), indent=1))
    print(f"\n{'case':<22}{'expect':<12}{'verdict':<20}{'t diag s':>9}{'CPU s':>8}  selected")
    for r in results:
        print(f"{r['id']:<22}{r['expect']:<12}{str(r['verdict']):<20}{r['t_diagnose_s']:>9.1f}"
              f"{r.get('cpu_diagnose_s', float('nan')):>8.1f}  {r['selected']}")
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
