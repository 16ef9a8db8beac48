"""Does ``linveh report`` write the committed files under another BLAS kernel? (issue 18)

OpenBLAS built with DYNAMIC_ARCH (numpy's and scipy's wheels) picks its kernels by CPU, and
``OPENBLAS_CORETYPE`` overrides the choice: one machine can then compute as another CPU does (the last
digits of matrix products and factorizations change). This script runs ``linveh report`` once per kernel
into a temporary folder and lists every tracked report file that differs from the committed ``reports/``.

Usage::

    python benchmarks/check_blas_kernels.py                          # Haswell and Sandybridge, all sections
    python benchmarks/check_blas_kernels.py --kernels Haswell --sections terrain models frequency

A kernel the CPU cannot run (e.g. SkylakeX without AVX-512) dies with an illegal instruction: choose
older ones. Not a test (a full report per kernel is minutes of work on two cores).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
REPORTS = REPO / "reports"


def run(kernel, sections, jobs):
    """Files of the committed report that a run under ``kernel`` writes differently (list of str)."""
    committed = json.loads((REPORTS / ".linveh-report.json").read_text())["files"]
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "r"
        env = dict(os.environ, OPENBLAS_CORETYPE=kernel, PYTHONPATH=str(REPO))
        cmd = [sys.executable, "-m", "linveh", "report", "--out", str(out), "--jobs", str(jobs)]
        if sections:
            cmd += ["--sections", *sections]
        res = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if res.returncode != 0:
            raise SystemExit(f"{kernel}: linveh report failed (exit {res.returncode}):\n{res.stderr[-2000:]}")
        fresh = json.loads((out / ".linveh-report.json").read_text())["files"]
        changed = sorted(f for f in fresh if f != "index.md" and committed.get(f) != fresh[f])
        if not sections:                      # the whole report: index.md too
            if (out / "index.md").read_bytes() != (REPORTS / "index.md").read_bytes():
                changed.append("index.md")
        else:                                 # a subset: each section's text must be the committed one's
            committed_md = (REPORTS / "index.md").read_text(encoding="utf-8")
            for block in _section_blocks((out / "index.md").read_text(encoding="utf-8")):
                if block not in committed_md:
                    changed.append(f"index.md: {block.splitlines()[0]}")
        return changed


def _section_blocks(md):
    """The ``## <section>`` blocks of an index (without Contents and Key findings), as text."""
    parts = md.split("\n## ")[1:]
    return ["## " + p.rstrip("\n") for p in parts if not p.startswith(("Contents", "Key findings"))]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kernels", nargs="+", default=["Haswell", "Sandybridge"],
                    help="OPENBLAS_CORETYPE values (default: Haswell Sandybridge)")
    ap.add_argument("--sections", nargs="+", default=None, help="report sections (default: all)")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes (default: 2)")
    args = ap.parse_args(argv)
    bad = 0
    for k in args.kernels:
        changed = run(k, args.sections, args.jobs)
        print(f"{k}: {len(changed)} file(s) differ from reports/" + "".join(f"\n  {f}" for f in changed))
        bad += bool(changed)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
