"""Fuzz the measurement-set loader: N mutated sets, counts of every outcome (issue 11).

Usage::

    python benchmarks/fuzz_measurements.py --cases 10000 [--seed 0] [--json out.json]

Case ``i`` uses ``random.Random(seed + i)`` and mutates the file kind ``TARGETS[i % 7]`` (the
manifest's structure, the manifest's bytes, ride, psd, shake, rms, profile CSV) plus 0-2 more
mutations anywhere; the generator and the oracle are those of the property suite
(``tests/_fuzz_msets.py``). Prints the counts -- accepted, refused (``MeasurementError``),
compared, named compare errors, non-finite compare results, raw exceptions, hangs over 10 s,
reads outside the set folder, files changed, outside content echoed -- the wall time and the
slowest case, and a reproducer (seed, target) of every problem. Exit status 1 if any.
"""

from __future__ import annotations

import argparse
import collections
import json
import random
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from _fuzz_msets import CASE_LIMIT_S, TARGETS, problems, run_case, warm_up  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=1000, help="number of mutated sets (default 1000)")
    ap.add_argument("--seed", type=int, default=0, help="seed of case 0 (case i uses seed + i)")
    ap.add_argument("--no-compare", action="store_true", help="load only (no compare on accepted sets)")
    ap.add_argument("--json", help="write the counts and the problems to this file")
    a = ap.parse_args(argv)
    if a.cases < 1:
        ap.error("--cases: expected an integer >= 1")
    counts = collections.Counter()
    bad, nonfinite, named, slow = [], [], [], (0.0, None)
    with tempfile.TemporaryDirectory(prefix="linveh-fuzz-") as tmp:
        root = Path(tmp)
        warm_up(root)
        t0 = time.perf_counter()
        for i in range(a.cases):
            seed, target = a.seed + i, TARGETS[i % len(TARGETS)]
            o = run_case(root / "case", random.Random(seed), target=target, do_compare=not a.no_compare)
            counts["cases"] += 1
            counts["accepted" if o.loaded else "refused"] += 1
            counts["compare named error"] += bool(o.compare_error)
            counts["compare non-finite"] += bool(o.nonfinite)
            counts["raw exceptions"] += bool(o.raw)
            counts[f"hangs > {CASE_LIMIT_S:g} s"] += bool(o.hang or o.seconds > CASE_LIMIT_S)
            counts["reads outside"] += bool(o.outside_reads)
            counts["files changed"] += bool(o.changed)
            counts["outside content echoed"] += bool(o.secret_echoed)
            if o.nonfinite:
                nonfinite.append({"seed": seed, "target": target, "what": o.nonfinite})
            if o.compare_error:
                named.append({"seed": seed, "target": target, "error": o.compare_error[:300]})
            p = problems(o)
            if p:
                bad.append({"seed": seed, "target": target, "problems": p})
                print(f"case seed={seed} target={target}: {p}", flush=True)
            if o.seconds > slow[0]:
                slow = (o.seconds, (seed, target))
            if (i + 1) % 1000 == 0:
                print(f"{i + 1} cases, {time.perf_counter() - t0:.0f} s", flush=True)
        wall = time.perf_counter() - t0
    summary = {**counts, "wall_s": round(wall, 1), "slowest_case_s": round(slow[0], 2),
               "slowest_case": slow[1], "problems": bad, "nonfinite": nonfinite,
               "compare_named_errors": named}
    for k, v in counts.items():
        print(f"{k:>26}: {v}")
    print(f"{'wall time':>26}: {wall:.1f} s ({wall / max(counts['cases'], 1) * 1e3:.0f} ms per case)")
    print(f"{'slowest case':>26}: {slow[0]:.2f} s (seed, target = {slow[1]})")
    if a.json:
        Path(a.json).write_text(json.dumps(summary, indent=1) + "\n")
    return 1 if bad or nonfinite else 0


if __name__ == "__main__":
    sys.exit(main())
