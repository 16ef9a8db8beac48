"""Benchmark of the workbench path and of import/model-build costs (the timings the tests do not assert).

In one run, on this machine:
1. ``import linveh.models`` in a fresh interpreter (no sympy, no control at import);
2. ``linveh.model("truck")`` (a named control.StateSpace), mean of 20 builds;
3. ``compare`` of a 4-run synthetic trailer set (ride, psd, rms, shake) with the seed model,
   first call and cached calls;
4. ``diagnose`` of that set (issue target: under 60 s);
5. issue 10: ``diagnose`` of a 6-run ride set (trailer, hard road, 2-8 mph, hidden tire envelopment) with
   every hypothesis (effects and parameter hypotheses; target <= 30 s on this 2-core machine), with its
   number of model evaluations and the time of one ``compare`` / one fitter evaluation measured in the
   same run (so the ratio diagnosis / evaluation holds on a loaded machine too);
6. the cost of the time-domain check: one linearization gap (two 35 s simulations) of a bump-stop model.

Run: ``python benchmarks/bench_workbench.py`` (about 2 min on an idle machine).
"""

import statistics
import subprocess
import sys
import time


def main():
    code = "import time; t = time.perf_counter(); import linveh.models; print(time.perf_counter() - t)"
    imp = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                check=True).stdout) for _ in range(3)]
    import linveh
    from linveh.workbench.comparison import compare
    from linveh.workbench.diagnosis import diagnose
    from linveh.workbench import VehicleModel
    from linveh.workbench.synthetic import make_set

    linveh.model("truck")
    t0 = time.perf_counter()
    for _ in range(20):
        linveh.model("truck")
    t_model = (time.perf_counter() - t0) / 20

    t0 = time.perf_counter()
    ms = make_set("trailer", "tire_envelopment", params={"length_in": 7.0}, seed=5)
    t_gen = time.perf_counter() - t0
    m = VehicleModel("trailer")
    t0 = time.perf_counter()
    compare(ms, m)
    t_first = time.perf_counter() - t0
    ts = []
    for _ in range(5):
        t0 = time.perf_counter()
        compare(ms, m)
        ts.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    d = diagnose(ms, progress=False)
    t_diag = time.perf_counter() - t0

    print("## Workbench benchmark")
    print(f"  import linveh.models (fresh interpreter)  median {statistics.median(imp) * 1e3:7.1f} ms")
    print(f"  linveh.model('truck')                     mean   {t_model * 1e3:7.2f} ms")
    print(f"  make_set 4-run trailer set (truth)               {t_gen:7.2f} s")
    print(f"  compare, 4-run set                        first  {t_first:7.3f} s, cached median "
          f"{statistics.median(ts):.3f} s")
    print(f"  diagnose, 4-run set                              {t_diag:7.2f} s (target < 60 s); "
          f"ranked first {d.ranking[0].effect}, selected {d.selected}")
    bench_six_run_ride_set()


def _timed(fn, *args, **kw):
    """``(fn(*args, **kw), seconds)``."""
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t0


def bench_six_run_ride_set():
    """Issue 10: all hypotheses on a 6-run ride set; evaluations, time, and the time-domain check's cost."""
    from linveh.stats import third_octave_bands
    from linveh.workbench import VehicleModel
    from linveh.workbench.comparison import SEED_BAND_HZ, compare, residual_vector
    from linveh.workbench.diagnosis import diagnose
    from linveh.workbench.synthetic import make_set
    from linveh.workbench.timecheck import SIM_S, linearization_gap

    runs = [{"kind": "ride", "surface": "hard", "speed_mph": v} for v in (2.0, 3.0, 4.0, 5.0, 6.0, 8.0)]
    ms, t_gen = _timed(make_set, "trailer", "tire_envelopment", params={"length_in": 7.0}, runs=runs, seed=5)
    m = VehicleModel("trailer").with_effect("tire_envelopment", length_in=6.0)
    compare(ms, m)
    models = [m.with_values({"tire_envelopment.length_in": 6.0 + 0.1 * i}) for i in range(5)]
    ts_c = [_timed(compare, ms, mi)[1] for mi in models]
    ts_r = [_timed(residual_vector, ms, mi)[1] for mi in models]
    d, t_diag = _timed(diagnose, ms, progress=False)
    nfev = d.n_evaluations
    n_hyp = len(d.ranking)
    bands = third_octave_bands(*SEED_BAND_HZ)
    bm = VehicleModel("trailer").with_effect("bump_stop", gap_in=0.4, k_lb_in=2000.0)
    _, t_gap = _timed(linearization_gap, bm, ms.surfaces["hard"], 6.0, bands[:, [0, 2]])
    e_r = statistics.median(ts_r)
    print("## Issue 10: 6-run ride set, every hypothesis")
    print(f"  make_set 6 ride runs (truth)                     {t_gen:7.2f} s")
    print(f"  compare, 6-run set                        median {statistics.median(ts_c):7.3f} s; fitter evaluation "
          f"(residual_vector) {e_r:.3f} s")
    print(f"  diagnose, {n_hyp} hypotheses                       {t_diag:7.2f} s (target <= 30 s) = "
          f"{t_diag / e_r:.0f} fitter evaluations' time; {nfev} model evaluations; "
          f"selected {d.selected}, verdict {d.verdict!r}")
    print(f"  time-domain check, one condition (2 x {SIM_S + 5:g} s simulated)  {t_gap:7.2f} s; "
          f"a check of {len(ms.runs)} conditions simulates at most 3 of them: about {3 * t_gap:.0f} s per model")


if __name__ == "__main__":
    main()
