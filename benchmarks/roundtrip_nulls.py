"""Round-trip false-discovery rate: null sets made by linveh itself, diagnosed (issue 19, must-show 1).

Each set is made one of three ways, with no hidden cause:

* ``simulate-into``: ``linveh simulate ... --into SET --surface rough`` (the CLI, in-process),
  once per run;
* ``save_run``: :func:`linveh.io.save_run` of :func:`linveh.simulate` results;
* ``make_set``: :func:`linveh.workbench.synthetic.make_set` (the truth generator, no effect).

Sets cycle deterministically through vehicles (trailer, truck, three_axle_truck), generators
(spectral, mimic, random_profile; make_set has its own roads), 1 to 4 runs of 30-60 s at 3-6 mph,
and ride or psd runs (psd only where the maker writes them: make_set). A set is a false discovery
when the diagnosis selects anything or its verdict is not "nothing to explain". The rate is
reported with its exact (Clopper-Pearson) 95 % interval, overall and per maker, vehicle,
generator and number of runs.

Usage::

    nice -n 10 python3 benchmarks/roundtrip_nulls.py --sets 100 --out roundtrip.jsonl

Progress on stderr; one JSON line per set appended to ``--out`` (a run can be resumed: sets already
in the file are skipped); the summary table on stdout.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import tempfile
import time
from pathlib import Path

from scipy.stats import binomtest

from linveh.cli import main as cli_main
from linveh.io import load_measurements, save_run
from linveh.nonlinear import simulate
from linveh.workbench.diagnosis import diagnose
from linveh.workbench.synthetic import make_set

MAKERS = ("simulate-into", "save_run", "make_set")
VEHICLES = ("trailer", "truck", "three_axle_truck")
GENERATORS = ("spectral", "mimic", "random_profile")
C_HARD_FT = 1.4e-5


def plan(i):
    """The deterministic recipe of set ``i``."""
    maker = MAKERS[i % 3]
    vehicle = VEHICLES[(i // 3) % 3]
    generator = GENERATORS[(i // 9) % 3] if maker != "make_set" else "make_set"
    n_runs = 1 + (i // 27 + i) % 4
    kind = "psd" if maker == "make_set" and (i // 3) % 2 else "ride"
    runs = [dict(speed_mph=3.0 + 1.5 * ((i + k) % 3), duration_s=30.0 + 10.0 * ((i + 2 * k) % 4))
            for k in range(n_runs)]
    return dict(i=i, maker=maker, vehicle=vehicle, generator=generator, n_runs=n_runs, kind=kind, runs=runs,
                seed=1000 + i)


def build(p, folder):
    """Write set ``p`` into ``folder`` (a new path); returns the folder."""
    if p["maker"] == "make_set":
        runs = [{"kind": p["kind"], "surface": "hard", "speed_mph": r["speed_mph"]} for r in p["runs"]]
        make_set(p["vehicle"], runs=runs, duration_s=max(r["duration_s"] for r in p["runs"]), seed=p["seed"],
                 path=folder)
        return folder
    for k, r in enumerate(p["runs"]):
        seed = p["seed"] * 10 + k
        if p["maker"] == "simulate-into":
            args = ["simulate", "--vehicle", p["vehicle"], "--speed", str(r["speed_mph"]), "--C", str(C_HARD_FT),
                    "--seed", str(seed), "--duration", str(r["duration_s"]), "--generator", p["generator"],
                    "--into", str(folder), "--surface", "rough"]
            with contextlib.redirect_stdout(io.StringIO()):
                rc = cli_main(args)
            if rc != 0:
                raise RuntimeError(f"linveh {' '.join(args)} returned {rc}")
        else:
            res = simulate(p["vehicle"], r["speed_mph"], C_HARD_FT, duration_s=r["duration_s"], seed=seed,
                           generator=p["generator"])
            save_run(res, folder, surface="rough", seed=seed)
    return folder


def one(p, tmp):
    t0 = time.perf_counter()
    folder = build(p, Path(tmp) / f"set{p['i']}")
    t1 = time.perf_counter()
    rep = diagnose(load_measurements(folder), progress=False)
    t2 = time.perf_counter()
    sel = [str(s) for s in rep.selected]
    return dict(p, verdict=rep.verdict, selected=sel, false_discovery=bool(sel) or rep.verdict != "nothing to explain",
                baseline_db=float(rep.baseline_error), make_s=round(t1 - t0, 2), diagnose_s=round(t2 - t1, 2))


def interval(k, n):
    ci = binomtest(k, n).proportion_ci(0.95, method="exact")
    return f"{k}/{n} = {100 * k / n:.1f} % [{100 * ci.low:.1f}, {100 * ci.high:.1f}]"


def summary(rows):
    out = [f"false discoveries (anything selected or a verdict other than 'nothing to explain'), "
           f"exact 95 % interval:", f"  all: {interval(sum(r['false_discovery'] for r in rows), len(rows))}"]
    for key in ("maker", "vehicle", "generator", "kind", "n_runs"):
        for val in sorted({r[key] for r in rows}, key=str):
            sub = [r for r in rows if r[key] == val]
            out.append(f"  {key} = {val}: {interval(sum(r['false_discovery'] for r in sub), len(sub))}")
    bad = [r for r in rows if r["false_discovery"]]
    if bad:
        out.append("false discoveries:")
        for r in bad:
            out.append(f"  set {r['i']}: {r['maker']} {r['vehicle']} {r['generator']} {r['kind']} "
                       f"{r['n_runs']} run(s) {[x['speed_mph'] for x in r['runs']]} mph: {r['verdict']}, "
                       f"selected {r['selected']}")
    return "\n".join(out)


def cli(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", type=int, default=100, help="number of sets (default 100)")
    ap.add_argument("--start", type=int, default=0, help="first set index (default 0)")
    ap.add_argument("--out", type=Path, default=Path("roundtrip_nulls.jsonl"), help="JSON lines, appended")
    ap.add_argument("--summary-only", action="store_true", help="summarize --out, make nothing")
    a = ap.parse_args(argv)
    done = {}
    if a.out.exists():
        for line in a.out.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                done[r["i"]] = r
    if not a.summary_only:
        with tempfile.TemporaryDirectory(prefix="roundtrip-") as tmp:
            for i in range(a.start, a.start + a.sets):
                if i in done:
                    continue
                p = plan(i)
                r = one(p, tmp)
                done[i] = r
                with a.out.open("a") as fh:
                    fh.write(json.dumps(r) + "\n")
                print(f"[{i - a.start + 1}/{a.sets}] set {i} {r['maker']} {r['vehicle']} {r['generator']} "
                      f"{r['kind']} x{r['n_runs']}: {r['verdict']} {r['selected'] or ''} "
                      f"({r['make_s']} s + {r['diagnose_s']} s)", file=sys.stderr, flush=True)
    rows = [done[i] for i in sorted(done)]
    if rows:
        print(summary(rows))
    return 0


if __name__ == "__main__":
    sys.exit(cli())
