"""Benchmark of the compiled time-domain kernel, batches and start-up (issue 21), ratios in one run.

In one run (each number with the machine's load average, ``os.getloadavg``):

1. trailer on the seed soil (soft course, 3 mph), 25 s at 1 ms: one ``linveh.simulate`` with the
   compiled kernel, with the numpy loop (``LINVEH_NO_NUMBA=1``), with today's tree (``--base DIR``,
   a checkout before the kernel, in a subprocess) and ``method="ivp"`` (``control.input_output_response``
   with its defaults); the kernel's RMS and peaks against the numpy loop and the ivp run (%);
2. truck on the seed soil, 25 s: the same without ivp;
3. a batch of 64 trailer runs (road seeds) in one ``simulate_many`` against one run of today's path;
4. how cost grows: trailer runs of 25-400 s simulated; batches of 1-256 runs;
5. the study projection: worker cores for 100,000 trailer runs in 10 minutes at the measured cost;
6. start-up: ``linveh predict --vehicle truck --C 0.000014 --speed 6`` and
   ``import linveh; linveh.predict_rms(...)`` in fresh interpreters (wall and CPU), this tree and ``--base``.

Run: ``python benchmarks/bench_kernel.py [--base DIR] [--quick]`` (a few minutes; ``--quick`` skips the ivp run
and the 400 s / 256-run points). Times are best of a few repeats; on a shared machine compare the ratios.
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
C_SOFT = 0.000232


def load():
    return f"load {os.getloadavg()[0]:.1f}"


def best(f, n=3):
    """(result, best wall s, CPU s of that repeat) over n calls of f."""
    out, tw, tc = None, float("inf"), None
    for _ in range(n):
        c0, t0 = time.process_time(), time.perf_counter()
        out = f()
        dt = time.perf_counter() - t0
        if dt < tw:
            tw, tc = dt, time.process_time() - c0
    return out, tw, tc


def with_numpy_loop(f):
    os.environ["LINVEH_NO_NUMBA"] = "1"
    try:
        return f()
    finally:
        del os.environ["LINVEH_NO_NUMBA"]


def rel_pct(a, b):
    """Largest RMS and peak difference of a against b over the channels, % of b."""
    ra, rb = a.rms(), b.rms()
    rms = max(abs(ra[k] / rb[k] - 1) for k in rb) * 100
    ya, yb = np.asarray(a.outputs), np.asarray(b.outputs)
    peak = float(np.max(np.abs(np.abs(ya).max(axis=-1) / np.abs(yb).max(axis=-1) - 1))) * 100
    return rms, peak


def subprocess_time(code, path, n=3):
    """Best wall and CPU (children) seconds of ``python -c code`` with PYTHONPATH=path."""
    env = dict(os.environ, PYTHONPATH=str(path))
    bw, bc = float("inf"), None
    for _ in range(n):
        r0 = os.times()
        t0 = time.perf_counter()
        # cwd: the tree itself (``python -c`` puts the working directory first on sys.path)
        subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True, cwd=path)
        dt = time.perf_counter() - t0
        r1 = os.times()
        cpu = (r1.children_user - r0.children_user) + (r1.children_system - r0.children_system)
        if dt < bw:
            bw, bc = dt, cpu
    return bw, bc


def base_run_s(base, vehicle):
    """Best wall s of one 25 s simulate with soil in today's tree (a subprocess, warm)."""
    code = (f"import time, linveh\nlinveh.simulate({vehicle!r}, 3.0, {C_SOFT}, soil='seed', duration_s=2, discard_s=1)\n"
            f"b = 1e9\nfor _ in range(3):\n    t0 = time.perf_counter()\n"
            f"    linveh.simulate({vehicle!r}, 3.0, {C_SOFT}, soil='seed', seed=1)\n"
            f"    b = min(b, time.perf_counter() - t0)\nprint(b)\n")
    env = dict(os.environ, PYTHONPATH=str(base))
    env.pop("LINVEH_NO_NUMBA", None)
    r = subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True, text=True, cwd=base)
    return float(r.stdout.split()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, default=None, help="a checkout of linveh before the kernel (today's path)")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    import linveh
    from linveh.nonlinear import core, simulate_many
    assert core.compiled(), "numba is not installed: the benchmark compares the compiled kernel"
    kw = dict(soil="seed", duration_s=25.0, discard_s=5.0, seed=1)
    linveh.simulate("trailer", 3.0, C_SOFT, soil="seed", duration_s=2.0, discard_s=1.0)      # compile / load
    linveh.simulate("truck", 3.0, C_SOFT, soil="seed", duration_s=2.0, discard_s=1.0)
    with_numpy_loop(lambda: linveh.simulate("trailer", 3.0, C_SOFT, soil="seed", duration_s=2.0, discard_s=1.0))
    print("## Compiled time-domain kernel (issue 21)")
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, {os.cpu_count()} CPUs, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}")
    res = {}
    for veh in ("trailer", "truck"):
        fast, t_fast, c_fast = best(lambda: linveh.simulate(veh, 3.0, C_SOFT, **kw), 5)
        l_fast = load()
        npy, t_np, c_np = best(lambda: with_numpy_loop(lambda: linveh.simulate(veh, 3.0, C_SOFT, **kw)), 3)
        l_np = load()
        rms_np, peak_np = rel_pct(fast, npy)
        target = 5e-3 if veh == "trailer" else 15e-3
        print(f"\n### {veh}, seed soil, soft course 3 mph, 25 s at 1 ms ({fast.sim.n_events} mode switches)")
        print(f"- kernel: {t_fast * 1e3:.1f} ms wall, {c_fast * 1e3:.1f} ms CPU per run ({l_fast}); "
              f"target <= {target * 1e3:.0f} ms")
        print(f"- numpy loop (LINVEH_NO_NUMBA=1): {t_np * 1e3:.1f} ms wall, {c_np * 1e3:.1f} ms CPU ({l_np}); "
              f"ratio {t_np / t_fast:.1f}x wall, {c_np / c_fast:.1f}x CPU")
        print(f"- kernel vs numpy loop: RMS within {rms_np:.2e} %, peaks within {peak_np:.2e} %")
        if a.base is not None:
            tb = base_run_s(a.base, veh)
            print(f"- today's tree ({a.base}): {tb * 1e3:.1f} ms wall ({load()}); ratio {tb / t_fast:.1f}x")
            res[veh + "_base"] = tb
        res[veh] = t_fast
        res[veh + "_np"] = t_np
        if veh == "trailer" and not a.quick:
            ivp, t_ivp, c_ivp = best(lambda: linveh.simulate(veh, 3.0, C_SOFT, method="ivp", **kw), 1)
            rms_i, peak_i = rel_pct(fast, ivp)
            print(f"- ivp (control.input_output_response, defaults): {t_ivp:.2f} s wall, {c_ivp:.2f} s CPU "
                  f"({load()}); ratio {t_ivp / t_fast:.0f}x wall, {c_ivp / c_fast:.0f}x CPU (target >= 3000x); "
                  f"kernel vs ivp: RMS within {rms_i:.3f} %, peaks within {peak_i:.3f} %")

    today = res.get("trailer_base", res["trailer_np"])
    what = "today's tree" if "trailer_base" in res else "the numpy loop"
    print("\n### Batch of 64 trailer runs (road seeds 0..63), one simulate_many")
    runs = [{"seed": s} for s in range(64)]
    common = dict(vehicle="trailer", speed=3.0, surface=C_SOFT, soil="seed", duration_s=25.0, discard_s=5.0)
    _, t64, c64 = best(lambda: simulate_many(runs, **common), 2)
    print(f"- {t64:.3f} s wall, {c64:.3f} s CPU ({load()}): {t64 / today:.2f}x one run of {what} "
          f"({today * 1e3:.0f} ms; target <= 4x); {t64 / 64 * 1e3:.1f} ms per run")

    print("\n### How cost grows")
    print("| trailer, simulated s | wall ms | CPU ms | CPU ms per simulated s | load |")
    print("|---|---|---|---|---|")
    for dur in (25, 50, 100, 200) + (() if a.quick else (400,)):
        _, tw, tc = best(lambda: linveh.simulate("trailer", 3.0, C_SOFT, soil="seed", duration_s=float(dur),
                                                 discard_s=5.0, seed=1), 3)
        print(f"| {dur} | {tw * 1e3:.1f} | {tc * 1e3:.1f} | {tc / dur * 1e3:.3f} | {load()} |")
    print("\n| batch of trailer 25 s runs | wall s | wall ms per run | CPU ms per run | load |")
    print("|---|---|---|---|---|")
    per_run, per_run_cpu = {}, {}
    for n in (1, 4, 16, 64) + (() if a.quick else (256,)):
        rr = [{"seed": s} for s in range(n)]
        _, tw, tc = best(lambda: simulate_many(rr, **common), 2 if n <= 64 else 1)
        per_run[n], per_run_cpu[n] = tw / n, tc / n
        print(f"| {n} | {tw:.3f} | {tw / n * 1e3:.2f} | {tc / n * 1e3:.2f} | {load()} |")

    cost = min(per_run.values())
    cost_cpu = min(per_run_cpu.values())
    print(f"\n### Study projection: 100,000 trailer 25 s runs in 10 minutes at {cost * 1e3:.1f} ms wall "
          f"({cost_cpu * 1e3:.1f} ms CPU) per run (best batch): {100_000 * cost / 600:.1f} worker cores by wall "
          f"time, {100_000 * cost_cpu / 600:.1f} by CPU time (today: {100_000 * today / 600:.0f})")

    # the bytecode of the tree compiled first (with PYTHONDONTWRITEBYTECODE set, as in some CI shells,
    # every start would compile linveh's modules from source: ~0.3 s that an installed package never pays)
    import compileall
    compileall.compile_dir(str(ROOT / "linveh"), quiet=1)
    print("\n### Start-up (fresh interpreters, best of 3; bytecode compiled)")
    codes = {"linveh predict --vehicle truck --C 0.000014 --speed 6":
             "from linveh.cli import main; main(['predict', '--vehicle', 'truck', '--C', '0.000014', '--speed', '6'])",
             "import linveh; linveh.predict_rms(0.000014, 6, vehicle='truck')":
             "import linveh; linveh.predict_rms(0.000014, 6, vehicle='truck')",
             "python -c pass": "pass"}
    for name, code in codes.items():
        tw, tc = subprocess_time(code, ROOT)
        line = f"- {name}: {tw:.2f} s wall, {tc:.2f} s CPU ({load()})"
        if a.base is not None:
            bw, bc = subprocess_time(code, a.base)
            line += f"; today's tree {bw:.2f} s wall, {bc:.2f} s CPU"
        print(line + ("; target <= 0.5 s wall" if "predict" in name else ""))


if __name__ == "__main__":
    main()
