"""Mutation testing of the modules that carry linveh's promises (mutmut 3; not run in CI).

The modules and the fast tests that guard them are in :data:`MODULES`. The script copies the
tracked files of the repository into a work folder (never into the repository: mutmut writes a
``mutants/`` copy beside the code it mutates), writes mutmut's configuration there (``setup.cfg``),
and runs mutmut in three steps:

1. ``prepare``: mutmut generates every mutant and runs the selected tests once with coverage to
   learn which tests reach each mutated function (the ``stats``); mutmut needs one ``run`` for this,
   given a mutant name that matches nothing, so that step ends with mutmut's "nothing matches".
2. ``run``: every mutant (default), or a seeded random sample of ``--sample N`` per module, each
   run against only the tests that reach its function (``mutmut run NAME ...``).
3. ``report``: the kill rate per module with its binomial 95 % interval (Clopper-Pearson; for a
   sample it estimates the rate of the module's whole mutant population), and the diff of every
   surviving mutant (``mutmut show``).

Usage (the machine is shared: run it niced)::

    nice -n 10 python3 tools/mutation.py [--work DIR] [--sample N] [--seed S] [--jobs J]
    python3 tools/mutation.py --work DIR --report-only
    python3 tools/mutation.py --work DIR --rerun NAME [NAME ...]   # after adding tests: tests are re-synced

After tests change, mutmut forgets the results of the mutants whose functions the changed tests
reach (they show as not checked until run again): keep each run's ``--json`` summary, or re-run the
whole sample (``--rerun`` with every name of ``WORK/chosen.json``).

A mutant counts as *killed* when a test fails (or the run times out: an infinite loop is found too);
*survived* when every test passes; a mutant that no selected test reaches counts as survived (the
tests do not guard that code).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: Module (path in the repository) -> the fast test files that guard it.
MODULES = {
    "linveh/outputs.py": ["tests/test_outputs.py"],
    "linveh/io/manifest.py": ["tests/test_io.py", "tests/test_io_hostile.py", "tests/test_io_messages.py",
                              "tests/test_io_writer.py", "tests/test_runs.py"],
    "linveh/io/csvread.py": ["tests/test_io.py", "tests/test_io_hostile.py", "tests/test_io_messages.py",
                             "tests/test_runs.py"],
    "linveh/io/runs.py": ["tests/test_runs.py", "tests/test_runs_details.py", "tests/test_io.py"],
    "linveh/io/writer.py": ["tests/test_io_writer.py", "tests/test_runs.py", "tests/test_io.py"],
    "linveh/workbench/verdict.py": ["tests/test_verdict.py"],
    "linveh/workbench/selection.py": ["tests/test_selection.py"],
    "linveh/vehicles/description.py": ["tests/test_vehicle_description.py",
                                       "tests/test_vehicle_description_errors.py"],
}
#: mutmut's exit-code classes (mutmut.stats.status_by_exit_code) counted as detected.
KILLED = {"killed", "timeout", "segfault", "caught by type check"}
NO_MATCH = "linveh.__no_such_function__mutmut_0"


def _mutmut_config(modules, src) -> str:
    tests = sorted({t for m in modules for t in MODULES[m] if (src / t).exists()})
    # symbolic/ beside the mutated package: a test that derives a user's vehicle imports it, and must not
    # reach another copy through the installed linveh's path
    lines = ["[mutmut]", "source_paths=linveh", "mutants_dir=mutants", "use_git_change_detection=false",
             "also_copy=", "    symbolic", "only_mutate="] + [f"    {m}" for m in modules]
    # no xdist (the pyproject's -n 2 would fork workers per mutant), no slow tests, no cache writes
    lines += ["pytest_add_cli_args=", "    -o", "    addopts=", "    -p", "    no:xdist", "    -p",
              "    no:cacheprovider", "    -m", "    not slow", "    -q"]
    lines += ["pytest_add_cli_args_test_selection="] + [f"    {t}" for t in tests]
    return "\n".join(lines) + "\n"


def _git(*args) -> str:
    return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True, check=True).stdout


def sync(work: Path, modules, tests_from=None):
    """Copy the repository's files (tracked, and :data:`MODULES`' tests) into ``work/src``.

    ``tests_from``: a git revision whose ``tests/`` to copy instead of the working tree's (a test
    file absent there is left out): the kill rate of the current code under older tests.
    """
    src = work / "src"
    files = _git("ls-files").split() + [t for m in modules for t in MODULES[m]]
    old_tests = set(_git("ls-tree", "-r", "--name-only", tests_from, "tests").split()) if tests_from else None
    for rel in sorted(set(files)):
        if rel.startswith("reports/") or not (REPO / rel).is_file():
            continue
        dst = src / rel
        if old_tests is not None and rel.startswith("tests/"):
            if rel not in old_tests:
                dst.unlink(missing_ok=True)
                continue
            data = subprocess.run(["git", "show", f"{tests_from}:{rel}"], cwd=REPO, capture_output=True,
                                  check=True).stdout
        else:
            data = (REPO / rel).read_bytes()
        dst.parent.mkdir(parents=True, exist_ok=True)
        if not dst.exists() or dst.read_bytes() != data:
            dst.write_bytes(data)
    (src / "setup.cfg").write_text(_mutmut_config(modules, src))
    # the mutated package is imported from mutants/: the repository's own tree must not be on the path
    return src


def _env():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.setdefault("MPLBACKEND", "Agg")
    return env


def mutmut(src: Path, *args, check=False):
    cmd = [sys.executable, "-m", "mutmut", *args]
    r = subprocess.run(cmd, cwd=src, env=_env(), capture_output=True, text=True)
    if check and r.returncode != 0:
        sys.exit(f"mutmut {' '.join(args[:3])} failed ({r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return r


def _meta(src: Path, module: str) -> dict:
    p = src / "mutants" / (module + ".meta")
    return json.loads(p.read_text()) if p.exists() else {}


def status_of(code):
    from mutmut.stats import status_by_exit_code
    return status_by_exit_code[code]


def mutants(src: Path, module: str) -> dict:
    """``{mutant name: status}`` of a module (``"not checked"`` before its run)."""
    return {k: status_of(v) for k, v in _meta(src, module).get("exit_code_by_key", {}).items()}


def prepare(src: Path):
    """Generate the mutants and the test-to-function stats (mutmut's run, with a name matching nothing)."""
    r = mutmut(src, "run", "--max-children", "1", NO_MATCH)
    if "nothing matches" not in (r.stdout + r.stderr):
        sys.exit(f"mutmut could not prepare the mutants:\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}")


def choose(src: Path, modules, sample, seed) -> list:
    rng = random.Random(seed)
    names = []
    for m in modules:
        keys = sorted(mutants(src, m))
        names += keys if sample is None or sample >= len(keys) else sorted(rng.sample(keys, sample))
    return names


def run(src: Path, names, jobs):
    """Run the named mutants (in chunks, so that an interruption keeps what is done)."""
    for i in range(0, len(names), 200):
        chunk = names[i:i + 200]
        r = mutmut(src, "run", "--max-children", str(jobs), *chunk)
        if r.returncode != 0:
            sys.exit(f"mutmut run failed ({r.returncode}):\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}")
        print(f"  {min(i + 200, len(names))}/{len(names)} mutants run", file=sys.stderr, flush=True)


def clopper_pearson(k, n, level=0.95):
    from scipy.stats import beta
    a = (1 - level) / 2
    lo = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return lo, hi


def report(src: Path, modules, names=None, show=True) -> dict:
    """Kill rate per module (of ``names`` if given: the sample) and the survivors' diffs."""
    chosen = set(names) if names is not None else None
    out = {"modules": {}, "survivors": {}}
    tot_k = tot_n = 0
    for m in modules:
        st = {k: v for k, v in mutants(src, m).items() if (chosen is None or k in chosen) and v != "not checked"}
        population = len(mutants(src, m))
        k = sum(v in KILLED for v in st.values())
        n = len(st)
        tot_k, tot_n = tot_k + k, tot_n + n
        lo, hi = clopper_pearson(k, n) if n else (float("nan"), float("nan"))
        surv = sorted(x for x, v in st.items() if v not in KILLED)
        out["modules"][m] = {"mutants": population, "checked": n, "killed": k, "kill_rate": k / n if n else None,
                             "ci95": [lo, hi], "survived": len(surv),
                             "by_status": {s: sum(v == s for v in st.values()) for s in sorted(set(st.values()))}}
        for x in surv:
            out["survivors"][x] = {"module": m, "status": st[x],
                                   "diff": mutmut(src, "show", x).stdout if show else ""}
    lo, hi = clopper_pearson(tot_k, tot_n) if tot_n else (float("nan"), float("nan"))
    out["total"] = {"checked": tot_n, "killed": tot_k, "kill_rate": tot_k / tot_n if tot_n else None, "ci95": [lo, hi]}
    return out


def print_report(rep):
    print(f"{'module':34} {'mutants':>7} {'checked':>7} {'killed':>6} {'rate':>6}  95 % interval")
    for m, r in rep["modules"].items():
        rate = "-" if r["kill_rate"] is None else f"{r['kill_rate']:.1%}"
        print(f"{m:34} {r['mutants']:7d} {r['checked']:7d} {r['killed']:6d} {rate:>6}  "
              f"[{r['ci95'][0]:.1%}, {r['ci95'][1]:.1%}]")
    t = rep["total"]
    if t["checked"]:
        print(f"{'all':34} {'':7} {t['checked']:7d} {t['killed']:6d} {t['kill_rate']:6.1%}  "
              f"[{t['ci95'][0]:.1%}, {t['ci95'][1]:.1%}]")
    print(f"{len(rep['survivors'])} survivors (diffs in the JSON summary)")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--work", type=Path, default=Path(tempfile.gettempdir()) / "linveh-mutation",
                    help="work folder (a copy of the repository and mutmut's mutants/)")
    ap.add_argument("--module", nargs="+", choices=sorted(MODULES), default=sorted(MODULES),
                    help="modules to mutate")
    ap.add_argument("--sample", type=int, default=None,
                    help="run a seeded random sample of this many mutants per module (default: every mutant)")
    ap.add_argument("--seed", type=int, default=2026, help="seed of the sample")
    ap.add_argument("--jobs", type=int, default=1, help="mutants run at the same time")
    ap.add_argument("--rerun", nargs="+", default=None, metavar="NAME",
                    help="re-sync the tests and re-run these mutants only")
    ap.add_argument("--report-only", action="store_true", help="summarize the work folder's results")
    ap.add_argument("--tests-from", default=None, metavar="REV",
                    help="take tests/ from this git revision (the kill rate under older tests; default: the "
                         "working tree's)")
    ap.add_argument("--json", type=Path, default=None,
                    help="write the summary (rates, survivors with their diffs) here (default: WORK/summary.json)")
    a = ap.parse_args(argv)
    work = a.work.resolve()
    if REPO == work or REPO in work.parents:
        sys.exit(f"--work {work}: must be outside the repository")
    work.mkdir(parents=True, exist_ok=True)
    src = work / "src"
    names = None
    if a.rerun:
        sync(work, a.module, a.tests_from)
        run(src, a.rerun, a.jobs)
        names = a.rerun
    elif not a.report_only:
        sync(work, a.module, a.tests_from)
        prepare(src)
        names = choose(src, a.module, a.sample, a.seed)
        (work / "chosen.json").write_text(json.dumps(names))
        print(f"{len(names)} mutants chosen of {sum(len(mutants(src, m)) for m in a.module)}", file=sys.stderr)
        run(src, names, a.jobs)
    elif (work / "chosen.json").exists():
        names = json.loads((work / "chosen.json").read_text())
    rep = report(src, a.module, names=json.loads((work / "chosen.json").read_text())
                 if (work / "chosen.json").exists() else names)
    rep["sample"] = a.sample
    (a.json or work / "summary.json").write_text(json.dumps(rep, indent=1))
    print_report(rep)
    if a.rerun:
        for x in a.rerun:
            print(f"  {x}: {mutants(src, next(m for m in MODULES if x.startswith(_prefix(m))))[x]}")


def _prefix(module: str) -> str:
    return module[:-3].replace("/", ".") + "."


if __name__ == "__main__":
    main()
