"""Speed of the diagnosis engine (issue 10) and of the report's diagnosis work items (issue 12).

In one run, on this machine:

1. the 6-run ride set of issue 10 (trailer, hard road, 2, 3, 4, 5, 6 and 8 mph, hidden tire
   envelopment 7 in; the set of ``bench_workbench.py``) diagnosed with every hypothesis (effects,
   measurement chain and parameters; target <= 30 s on this 2-core machine), once with
   ``n_jobs=1`` and once per further ``--jobs`` value, the results compared (they must be the
   same: ``n_jobs`` changes the time only);
2. the time of one fitter evaluation (``residual_vector`` of the set), measured in the same run,
   so the diagnosis time is also given in evaluations' time (which holds on a loaded machine);
3. with ``--report-items``: each diagnosis work item of ``linveh report``'s diagnosis section
   (seed Table C-1 trailer and truck, the synthetic hidden-effect sets), its diagnosis time and
   model evaluations, and the time-domain check's share where one ran.

Times depend on the load: the 1-minute load average is printed before and after; compare the ratios.

Run::

    python benchmarks/bench_diagnosis.py                    # 6-run set, n_jobs 1 and 2
    python benchmarks/bench_diagnosis.py --jobs 1 2 --report-items
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

from linveh.workbench import VehicleModel
from linveh.workbench.comparison import residual_vector
from linveh.workbench.diagnosis import diagnose
from linveh.workbench.synthetic import make_set

#: The 6-run ride set of issue 10 (as in bench_workbench.py).
SIX_RUNS = [{"kind": "ride", "surface": "hard", "speed_mph": v} for v in (2.0, 3.0, 4.0, 5.0, 6.0, 8.0)]


def _comparable(d):
    """The diagnosis's JSON without its timings (what must not depend on ``n_jobs``)."""
    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k != "time_s"}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x
    return strip(json.loads(d.to_json()))


def _timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0


def bench_six(jobs):
    """Issue 10's 6-run ride set: diagnosis time per ``n_jobs``, in seconds and in evaluations' time."""
    ms = make_set("trailer", "tire_envelopment", params={"length_in": 7.0}, runs=SIX_RUNS, seed=5)
    m = VehicleModel("trailer").with_effect("tire_envelopment", length_in=6.0)
    residual_vector(ms, m)
    models = [m.with_values({"tire_envelopment.length_in": 6.0 + 0.1 * i}) for i in range(7)]
    t_eval = statistics.median(_timed(residual_vector, ms, mi)[1] for mi in models)
    ref, rows = None, []
    for nj in jobs:
        d, t = _timed(diagnose, ms, progress=False, n_jobs=nj)
        same = None if ref is None else _comparable(d) == ref
        ref = _comparable(d) if ref is None else ref
        rows.append((nj, t, d, same))
    print(f"## Issue 10: 6-run ride set, {len(rows[0][2].ranking)} hypotheses (effects, measurement chain, "
          f"parameters); one fitter evaluation {t_eval * 1e3:.1f} ms")
    t1 = rows[0][1]
    for nj, t, d, same in rows:
        tail = "" if same is None else ("; result identical to n_jobs=%d" % jobs[0] if same else
                                        "; RESULT DIFFERS from n_jobs=%d" % jobs[0])
        print(f"  n_jobs={nj}: {t:7.2f} s (target <= 30 s) = {t / t_eval:5.0f} evaluations' time, "
              f"{d.n_evaluations} model evaluations, x{t1 / t:.2f} vs n_jobs={jobs[0]}; "
              f"selected {d.selected}, verdict {d.verdict!r}{tail}")
    return rows


def bench_report_items():
    """The diagnosis section's work items, one after the other in this process (n_jobs=1)."""
    from linveh.io import seed_measurements
    from linveh.report.diagnosis import SYNTHETIC_CASES
    print("## Report diagnosis section: its work items (serial, n_jobs=1)")
    total = 0.0
    items = [(f"seed Table C-1 {v}", lambda v=v: seed_measurements(v)) for v in ("trailer", "truck")]
    items += [(f"synthetic {i} ({c['effect'] or 'null'})",
               lambda c=c: make_set(c["vehicle"], c["effect"], params=c["params"], runs=c["runs"],
                                    noise=c["noise"], seed=c["seed"])) for i, c in enumerate(SYNTHETIC_CASES)]
    for label, get in items:
        ms, t_gen = _timed(get)
        d, t = _timed(diagnose, ms, progress=False)
        tc = (d.time_check or {}).get("time_s")
        total += t_gen + t
        print(f"  {label:<36} set {t_gen:5.1f} s, diagnosis {t:6.1f} s, {d.n_evaluations} evaluations"
              + (f", of which time-domain check {tc:.1f} s" if tc else ""))
    print(f"  sum {total:.1f} s (the section's critical path with --jobs is its longest item)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2], help="n_jobs values (first: reference)")
    ap.add_argument("--report-items", action="store_true", help="also time the report's diagnosis items")
    a = ap.parse_args(argv)
    print(f"cpus {os.cpu_count()}, load average before {os.getloadavg()[0]:.1f}")
    rows = bench_six(a.jobs)
    if a.report_items:
        bench_report_items()
    print(f"load average after {os.getloadavg()[0]:.1f}")
    return 0 if all(same in (None, True) for *_, same in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
