"""Benchmark of the workbench path and of import/model-build costs (the timings the tests do not assert).

In one run, on this machine:
1. ``import linveh.models`` in a fresh interpreter (no sympy, no control at import);
2. ``linveh.model("truck")`` (a named control.StateSpace), mean of 20 builds;
3. ``compare`` of a 4-run synthetic trailer set (ride, psd, rms, shake) with the seed model,
   first call and cached calls;
4. ``diagnose`` of that set (issue target: under 60 s).

Run: ``python benchmarks/bench_workbench.py`` (about 30 s).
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


if __name__ == "__main__":
    main()
