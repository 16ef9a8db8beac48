"""``linveh report`` wall time: serial vs parallel sections, and each section's build time.

Usage::

    python benchmarks/bench_report.py                   # full report, serial then parallel (2 full runs)
    python benchmarks/bench_report.py --parallel-only   # one parallel run (the serial time is estimated)
    python benchmarks/bench_report.py --quick --sections terrain models

Each run writes into a temporary folder (removed afterwards) and the times are read from the
report's run log (``.linveh-run.json``): ``section_seconds`` (each section's build time in its
process) and ``seconds_total`` (wall time, from the start of the build to the written index).
Both runs are measured in the same invocation, so their ratio is meaningful on a loaded machine
too; the absolute times are not (the 1-minute load average is printed beside them).
The schedule's lower bound is max(longest section, sum of sections / jobs).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time
from pathlib import Path

from linveh.report import RUN_LOG, SECTIONS, write_report


def run(sections, jobs, quick):
    """One report into a temporary folder; returns its run log (dict) with the wall time measured here."""
    out = Path(tempfile.mkdtemp(prefix="bench-report-"))
    try:
        t0 = time.perf_counter()
        write_report(out / "r", sections=sections, quick=quick, jobs=jobs)
        wall = time.perf_counter() - t0
        log = json.loads((out / "r" / RUN_LOG).read_text())
        log["wall_s"] = wall
        return log
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", nargs="+", choices=SECTIONS, default=None)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--parallel-only", action="store_true", help="skip the serial run")
    a = ap.parse_args(argv)
    names = a.sections or list(SECTIONS)
    print(f"linveh report benchmark: sections {' '.join(names)}, quick={a.quick}, jobs={a.jobs}, "
          f"cpus={os.cpu_count()}, load average {os.getloadavg()[0]:.1f}")
    ser = None if a.parallel_only else run(names, 1, a.quick)
    par = run(names, a.jobs, a.quick)
    print(f"\n{'section':<12}{'serial_s':>10}{'parallel_s':>12}")
    for n in names:
        s = f"{ser['section_seconds'].get(n, float('nan')):10.1f}" if ser else f"{'—':>10}"
        print(f"{n:<12}{s}{par['section_seconds'].get(n, float('nan')):12.1f}")
    secs = par["section_seconds"]
    bound = max(max(secs.values()), sum(secs.values()) / a.jobs)
    print(f"\nparallel ({a.jobs} jobs): {par['wall_s']:.1f} s wall; schedule lower bound {bound:.1f} s "
          f"(longest section {max(secs.values()):.1f} s, sum {sum(secs.values()):.1f} s)")
    if ser:
        print(f"serial: {ser['wall_s']:.1f} s wall; speed-up serial/parallel = {ser['wall_s'] / par['wall_s']:.2f}")
    else:
        print(f"serial estimate (sum of the sections, which ran concurrently): {sum(secs.values()):.1f} s")
    for n, t in par.get("timings", {}).items():
        print(f"  {n} timings: " + ", ".join(f"{k} {v:.1f} s" for k, v in t.items()))
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
