"""Cost of a vehicle description: first use (derivation + code generation) vs later uses (cache) vs shipped.

Usage::

    python benchmarks/bench_vehicle_derivation.py [--repeat 3]

Two measurements, printed as times and ratios in one run (the machine's load changes absolute
times; the ratios are the result):

* in one process, for a 2-dof quarter car and a 7-dof copy of the truck under a new name:
  ``derive``: sympy derivation + code generation + compile + write the cache file (sympy
  already imported, its expression cache cleared); ``cache``: read + verify + compile the cache file; ``memory``: the
  compiled function again; then ``structure()`` once the function exists, against the shipped
  truck's ``structure()`` (the committed ``linveh/_generated.py``);
* in fresh processes (what a user waits for): ``import linveh.models`` + the first
  ``structure()`` of the new 7-dof description with an empty cache (imports sympy and
  derives), with the cache filled, and of the shipped truck.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _truck_copy(folder):
    """The shipped truck under another name (a 'new' 7-dof description)."""
    from linveh.vehicles import shipped_description
    from linveh.vehicles.description import VehicleDescription
    d = shipped_description("truck").to_dict()
    d["name"] = "my_truck"
    desc = VehicleDescription.from_dict(d, source="my_truck.toml")
    path = Path(folder) / "my_truck.toml"
    desc.save(path, overwrite=True)
    return desc, path


def _quarter():
    from linveh.vehicles import VehicleBuilder
    return (VehicleBuilder("bench_quarter")
            .parameter("m_body", 1.0, "lb*s^2/in", min=0, positive=True)
            .parameter("m_wheel", 0.1, "lb*s^2/in", min=0, positive=True)
            .parameter("k_susp", 100.0, "lb/in", min=0).parameter("c_susp", 5.0, "lb*s/in", min=0)
            .parameter("k_tire", 1000.0, "lb/in", min=0).parameter("c_tire", 0.5, "lb*s/in", min=0)
            .coordinate("z_b", "in").coordinate("z_w", "in")
            .body("body", mass="m_body", z="z_b").body("wheel", mass="m_wheel", z="z_w")
            .suspension("susp", k="k_susp", c="c_susp", wheel_side="wheel", body_side="body")
            .track("center").tire("tire", body="wheel", track="center", k="k_tire", c="c_tire")
            .output("bounce", "g", coordinate="z_b").build())


def _best(fn, repeat):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return min(ts)


def in_process(repeat):
    from sympy.core.cache import clear_cache   # sympy imported once: its import is measured in the process runs
    import linveh.models as lm
    from linveh.vehicles import derive as vd, get_vehicle
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["LINVEH_CACHE_DIR"] = tmp
        truck_copy, _ = _truck_copy(tmp)
        for desc in (_quarter(), truck_copy):
            path = vd.cache_path(desc)

            def first():
                clear_cache()               # sympy's own cache: every derivation as in a fresh process
                vd.clear_memory()
                if path.exists():
                    path.unlink()
                assert vd.model_function(desc)[1] == "derived"

            def cached():
                vd.clear_memory()
                assert vd.model_function(desc)[1] == "cache"

            t_derive = _best(first, repeat)
            t_cache = _best(cached, max(repeat, 5))
            t_mem = _best(lambda: vd.model_function(desc), 50)
            v = get_vehicle(desc)
            v.structure()
            t_struct = _best(v.structure, 50)
            rows.append((desc.name, len(desc.coordinates), t_derive, t_cache, t_mem, t_struct))
        get_vehicle("truck").structure()
        t_ship = _best(lambda: lm.structure("truck"), 50)
    return rows, t_ship


_PROC = ("import time; t = time.perf_counter(); import linveh.models as lm; s = lm.structure({arg!r}); "
         "print(time.perf_counter() - t)")


def _run(arg, cache, repeat):
    env = dict(os.environ, LINVEH_CACHE_DIR=cache)
    best = None
    for _ in range(repeat):
        out = subprocess.run([sys.executable, "-c", _PROC.format(arg=arg)], env=env, cwd=str(ROOT),
                             capture_output=True, text=True, check=True)
        t = float(out.stdout.strip())
        best = t if best is None else min(best, t)
    return best


def processes(repeat):
    with tempfile.TemporaryDirectory() as tmp:
        desc, path = _truck_copy(tmp)
        cache = os.path.join(tmp, "cache")
        times = []
        for _ in range(repeat):          # empty cache every time
            import shutil
            shutil.rmtree(cache, ignore_errors=True)
            times.append(_run(str(path), cache, 1))
        t_first = min(times)
        t_cached = _run(str(path), cache, repeat)
        t_ship = _run("truck", cache, repeat)
    return t_first, t_cached, t_ship


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="repetitions (the best is kept)")
    args = ap.parse_args(argv)
    print(f"load: {os.getloadavg()[0]:.2f} (1-min average), {os.cpu_count()} cores")
    rows, t_ship = in_process(args.repeat)
    print("\nin one process (sympy imported), seconds:")
    print(f"{'description':<16}{'dofs':>5}{'derive':>10}{'cache':>10}{'memory':>10}{'structure':>11}"
          f"{'derive/cache':>14}")
    for name, n, td, tc, tm, ts in rows:
        print(f"{name:<16}{n:>5}{td:>10.4f}{tc:>10.5f}{tm:>10.2e}{ts:>11.2e}{td / tc:>14.0f}")
    print(f"{'truck (shipped)':<16}{7:>5}{'-':>10}{'-':>10}{'-':>10}{t_ship:>11.2e}")
    print(f"structure() of the new 7-dof description / shipped truck: {rows[-1][5] / t_ship:.2f}")
    t_first, t_cached, t_ship_p = processes(args.repeat)
    print("\nfresh process: import linveh.models + first structure(), seconds:")
    print(f"  new description, empty cache (sympy import + derivation): {t_first:.3f}")
    print(f"  new description, cache filled:                            {t_cached:.3f}")
    print(f"  shipped truck (linveh/_generated.py):                     {t_ship_p:.3f}")
    print(f"  first use / cached use: {t_first / t_cached:.1f}; cached use / shipped: {t_cached / t_ship_p:.2f}")


if __name__ == "__main__":
    main()
