"""Benchmark of linveh.study (issue 13): serial vs 2 local Dask worker processes, in one run.

1. A study of trailer runs (25 s simulated, 5 s discarded, soft course C = 0.000232 ft on
   the seed soil; 5 speeds x 8 suspension dampings x replicates): ``client="serial"`` vs a
   ``LocalCluster(n_workers=2, threads_per_worker=1)`` started beforehand and warmed up
   (speed-up), and vs the default ``client=None`` (cluster started and closed by
   run_study: the start-up included). Per-task overhead of the cluster run:
   (workers x wall − Σ task compute) / tasks, with the task compute timed inside the
   workers (the rows' ``time_s``). The parallel rows are checked identical to the serial ones.
2. A campaign of measurement sets made by the truth generator
   (``linveh.workbench.synthetic.make_set``: ride hard 3 mph, psd hard 6 mph, rms hard 3/6 mph;
   hidden effects input_scale / suspension_friction / none; 30 s records), diagnosed with
   every applicable candidate: ``diagnose_many`` serial vs the 2 workers.
3. From the measured per-run cost and overhead, the workers needed for 100,000 such runs
   in 10 minutes.

Run: ``python benchmarks/bench_study.py [--runs 400] [--sets 20]`` (the issue's sizes are the
defaults: about 10-15 minutes on an idle 2-core machine; fewer with the flags).
"""

import argparse
import logging
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SPEEDS = [3.0, 6.0, 9.0, 12.0, 15.0]
DAMPINGS = [8.0, 12.0, 16.0, 20.0, 24.0, 32.0, 40.0, 48.0]


def trailer_spec(n_runs):
    reps = max(1, round(n_runs / (len(SPEEDS) * len(DAMPINGS))))
    return {"name": "bench trailer", "vehicle": "trailer", "seed": 13, "replicates": reps,
            "vary": {"speed_mph": SPEEDS, "param.c_susp": DAMPINGS},
            "fixed": {"C_ft": 0.000232, "soil": "seed"},
            "outputs": [{"kind": "simulate", "duration_s": 25.0, "discard_s": 5.0}]}


def _warm():
    import linveh
    linveh.simulate("trailer", 5.0, 0.000232, soil="seed", duration_s=0.5, discard_s=0.1, seed=0)
    return os.getpid()


def _make_set(i, folder):
    from linveh.workbench.synthetic import make_set
    rng = np.random.default_rng(1000 + i)
    kinds = [("input_scale", {"C_scale": float(rng.uniform(1.2, 1.6))}),
             ("suspension_friction", {"friction_lb": float(rng.uniform(30.0, 60.0))}), (None, None)]
    effect, params = kinds[i % 3]
    runs = [{"kind": "ride", "surface": "hard", "speed_mph": 3.0},
            {"kind": "psd", "surface": "hard", "speed_mph": 6.0},
            {"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]}]
    make_set("trailer", effect, params=params, runs=runs, seed=i, duration_s=30.0, path=folder)
    return str(folder)


def _task_seconds(res):
    df = res.to_frame()
    return df.groupby("case").time_s.first()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=400, help="trailer runs (issue: 400)")
    ap.add_argument("--sets", type=int, default=20, help="campaign sets (issue: 20)")
    args = ap.parse_args(argv)
    import pandas as pd
    from distributed import Client, LocalCluster

    from linveh.study import diagnose_many, run_study
    from linveh.study.sampling import cases

    spec = trailer_spec(args.runs)
    tmp = tempfile.TemporaryDirectory(prefix="bench_study_sets_")     # the sets, removed at the end
    n = len(cases(spec))
    _warm()
    out = {}
    print(f"[bench_study] {n} trailer runs, serial ...", file=sys.stderr, flush=True)
    t0, c0 = time.perf_counter(), time.process_time()
    ser = run_study(spec, client="serial")
    out["serial_s"], out["serial_cpu_s"] = time.perf_counter() - t0, time.process_time() - c0
    t_ser = _task_seconds(ser)

    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        client.run(_warm)
        out["cluster_start_s"] = time.perf_counter() - t0
        print(f"[bench_study] {n} trailer runs, 2 workers ...", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        par = run_study(spec, client=client)
        out["parallel_s"] = time.perf_counter() - t0
        t_par = _task_seconds(par)
        a, b = ser.to_frame().drop(columns="time_s"), par.to_frame().drop(columns="time_s")
        pd.testing.assert_frame_equal(a, b, check_exact=True)
        out["identical"] = True

        sets_dir = Path(tmp.name)
        print(f"[bench_study] making {args.sets} sets in {sets_dir} ...", file=sys.stderr, flush=True)
        futs = [client.submit(_make_set, i, sets_dir / f"set{i:02d}", pure=False) for i in range(args.sets)]
        dirs = client.gather(futs)
        print("[bench_study] campaign, 2 workers ...", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        camp_par = diagnose_many(dirs, client=client)
        out["campaign_parallel_s"] = time.perf_counter() - t0
    finally:
        client.close()
        cluster.close()
    print("[bench_study] campaign, serial ...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    camp_ser = diagnose_many(dirs, client="serial")
    out["campaign_serial_s"] = time.perf_counter() - t0
    same = all(camp_ser.diagnoses[d]["selected"] == camp_par.diagnoses[d]["selected"]
               and camp_ser.diagnoses[d]["final_params"] == camp_par.diagnoses[d]["final_params"]
               for d in camp_ser.diagnoses) and set(camp_ser.diagnoses) == set(camp_par.diagnoses)
    print(f"[bench_study] {n} trailer runs, default client=None (cluster started by run_study) ...",
          file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    run_study(spec)
    out["default_s"] = time.perf_counter() - t0

    per_run_ser = float(t_ser.mean())
    per_run_par = float(t_par.mean())
    overhead = (2 * out["parallel_s"] - float(t_par.sum())) / n
    speedup = out["serial_s"] / out["parallel_s"]
    print(f"\nlinveh.study benchmark ({os.cpu_count()} cores; load average at the end "
          f"{os.getloadavg()[0]:.1f})")
    print(f"{'measure':<58} {'value':>10}")
    rows = [
        ("trailer runs (25 s simulated, soil)", f"{n}"),
        ("serial wall (s)", f"{out['serial_s']:.1f}"),
        ("2 workers wall, cluster already up (s)", f"{out['parallel_s']:.1f}"),
        ("speed-up serial / 2 workers", f"{speedup:.2f}"),
        ("default client=None wall, start-up included (s)", f"{out['default_s']:.1f}"),
        ("speed-up serial / default", f"{out['serial_s'] / out['default_s']:.2f}"),
        ("cluster start + warm-up (s)", f"{out['cluster_start_s']:.1f}"),
        ("per-run compute, serial (s)", f"{per_run_ser:.3f}"),
        ("per-run compute, in a worker (s)", f"{per_run_par:.3f}"),
        ("per-task overhead on the cluster (s)", f"{overhead:.3f}"),
        ("overhead / per-run compute", f"{overhead / per_run_par:.3f}"),
        ("parallel rows identical to serial", str(out["identical"])),
        (f"campaign: {args.sets} sets, serial wall (s)", f"{out['campaign_serial_s']:.1f}"),
        ("campaign: 2 workers wall (s)", f"{out['campaign_parallel_s']:.1f}"),
        ("campaign speed-up", f"{out['campaign_serial_s'] / out['campaign_parallel_s']:.2f}"),
        ("campaign diagnoses identical serial / parallel", str(same)),
        ("campaign: per-set diagnosis, serial mean (s)", f"{out['campaign_serial_s'] / args.sets:.1f}"),
    ]
    for k, v in rows:
        print(f"{k:<58} {v:>10}")
    cost = per_run_ser + max(overhead, 0.0)
    need = 100_000 * cost / 600.0
    print(f"\nprojection: 100,000 runs in 10 minutes need 100000 x ({per_run_ser:.3f} + {max(overhead, 0):.3f}) s "
          f"/ 600 s = {need:.0f} worker cores at this machine's per-core speed "
          f"({int(np.ceil(need / 0.9))} at 90 % efficiency)")
    print("selections in the campaign:", camp_ser.summary["selection"])
    tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
