"""``linveh report`` wall time: serial vs parallel sections, and each section's build time.

Usage::

    python benchmarks/bench_report.py                   # full report, serial then parallel (2 full runs)
    python benchmarks/bench_report.py --parallel-only   # one parallel run (the serial time is estimated)
    python benchmarks/bench_report.py --quick --sections terrain models
    python benchmarks/bench_report.py --parallel-only --compare-split --sections diagnosis shake

Each run writes into a temporary folder (removed afterwards) and the times are read from the
report's run log (``.linveh-run.json``): ``section_seconds`` (each section's build time in its
process) and ``seconds_total`` (wall time, from the start of the build to the written index).
Both runs are measured in the same invocation, so their ratio is meaningful on a loaded machine
too; the absolute times are not (the 1-minute load average is printed beside them).
The schedule's lower bound is max(longest task, sum of sections / jobs), a task being a section or,
for the sections split into work items (diagnosis: one per diagnosed set; shake: one per simulated
model, input and level), one item. ``--compare-split`` also runs the parallel report with whole
sections (the schedule before work items), in the same invocation, and prints both walls and their ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time
from pathlib import Path

import linveh.report as report
from linveh.report import RUN_LOG, SECTIONS, write_report


def run(sections, jobs, quick, split=True):
    """One report into a temporary folder; returns its run log (dict) with the wall time measured here.

    ``split``: sections with work items are split into them (False: whole sections, as before items)."""
    out = Path(tempfile.mkdtemp(prefix="bench-report-"))
    report._SPLIT_WORK_ITEMS = bool(split)
    try:
        t0 = time.perf_counter()
        write_report(out / "r", sections=sections, quick=quick, jobs=jobs)
        wall = time.perf_counter() - t0
        log = json.loads((out / "r" / RUN_LOG).read_text())
        log["wall_s"] = wall
        return log
    finally:
        report._SPLIT_WORK_ITEMS = True
        shutil.rmtree(out, ignore_errors=True)


def lpt_makespan(durations, jobs):
    """Wall time of ``durations`` (s) scheduled longest first on ``jobs`` workers (the report's pool order)."""
    loads = [0.0] * max(int(jobs), 1)
    for d in sorted(durations, reverse=True):
        i = loads.index(min(loads))
        loads[i] += d
    return max(loads)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", nargs="+", choices=SECTIONS, default=None)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--parallel-only", action="store_true", help="skip the serial run")
    ap.add_argument("--compare-split", action="store_true",
                    help="also run in parallel with whole sections (no work items) and compare")
    a = ap.parse_args(argv)
    names = a.sections or list(SECTIONS)
    print(f"linveh report benchmark: sections {' '.join(names)}, quick={a.quick}, jobs={a.jobs}, "
          f"cpus={os.cpu_count()}, load average {os.getloadavg()[0]:.1f}")
    ser = None if a.parallel_only else run(names, 1, a.quick)
    whole = run(names, a.jobs, a.quick, split=False) if a.compare_split else None
    par = run(names, a.jobs, a.quick)
    print(f"\n{'section':<12}{'serial_s':>10}{'parallel_s':>12}")
    for n in names:
        s = f"{ser['section_seconds'].get(n, float('nan')):10.1f}" if ser else f"{'—':>10}"
        print(f"{n:<12}{s}{par['section_seconds'].get(n, float('nan')):12.1f}")
    secs = par["section_seconds"]
    items = par.get("item_seconds", {})
    split = {k.partition(":")[0] for k in items}
    tasks = [v for n, v in secs.items() if n not in split] + list(items.values())
    tasks += [max(secs[n] - sum(v for k, v in items.items() if k.partition(":")[0] == n), 0.0)
              for n in split if n in secs]          # the split sections' assemblies
    bound = max(max(tasks), sum(secs.values()) / a.jobs)
    print(f"\nparallel ({a.jobs} jobs): {par['wall_s']:.1f} s wall; schedule lower bound {bound:.1f} s "
          f"(longest task {max(tasks):.1f} s, sum {sum(secs.values()):.1f} s)")
    if items:
        top = sorted(items.items(), key=lambda kv: -kv[1])[:5]
        print(f"  {len(items)} work items of {', '.join(sorted(split))}; longest: "
              + ", ".join(f"{k} {v:.1f} s" for k, v in top))
    if items:
        # the same task times scheduled both ways: a ratio that other processes' load does not bias
        m_items, m_whole = lpt_makespan(tasks, a.jobs), lpt_makespan(list(secs.values()), a.jobs)
        print(f"  schedule of this run's task times: with work items {m_items:.1f} s, whole sections "
              f"{m_whole:.1f} s (ratio {m_items / m_whole:.2f})")
    if whole:
        print(f"parallel, whole sections (no work items): {whole['wall_s']:.1f} s wall; "
              f"with work items / without = {par['wall_s'] / whole['wall_s']:.2f} (runs one after the "
              "other: a change of the machine's load between them enters this ratio)")
    if ser:
        print(f"serial: {ser['wall_s']:.1f} s wall; speed-up serial/parallel = {ser['wall_s'] / par['wall_s']:.2f}")
    else:
        print(f"serial estimate (sum of the sections, which ran concurrently): {sum(secs.values()):.1f} s")
    for n, t in par.get("timings", {}).items():
        print(f"  {n} timings: " + ", ".join(f"{k} {v:.1f} s" for k, v in t.items()))
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
