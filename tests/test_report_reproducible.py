"""The committed ``reports/`` is what ``linveh report`` writes at this version, on any machine.

A re-run in a fresh clone must leave ``git status`` clean (issues 12 and 18): no timings or dates in
committed files (they go to the ignored run log), PNGs saved with fixed metadata, tables in a fixed order,
and every number written with a stated precision (:mod:`linveh.numfmt`), so that another CPU or BLAS
kernel, which moves results by round-off, writes the same bytes.

Two builds of the sections :data:`CHECKED` (the cheapest deterministic ones: the terrain section reads
every digitized profile, the models section every vehicle's parameters through modal tables, static loads,
transfer functions and the coupled truck-trailer; together ~10 % of the report's work, while frequency,
timedomain, shake and diagnosis would add 30-250 s each on two cores):

1. as they are: every table and figure equals the committed copy, and their text and key findings are
   the committed index.md's;
2. with every input moved by up to 1e-13 relative (:func:`linveh.report.perturb.perturbed_inputs`: 56
   vehicle parameters and the 3127 nonzero profile elevations): every table CSV and the text are still
   byte-identical to the committed copy. The raw (unrounded) cells did move: the test prints the largest
   relative change that the rounding absorbed, and fails if nothing moved (a vacuous perturbation).
   Figures are not compared here: an APD figure bins profile values, and a perturbed value on a bin edge
   moves one pixel (a change of the input data, which another machine does not make).

A section whose code changed without ``linveh report`` being re-run fails here too, which is the point:
the committed report stays true.
"""

import hashlib
import json
import math
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from linveh.report import (MARKER, Table, build_sections, section_findings_lines, section_lines,
                           write_tables)
from linveh.report.perturb import DEFAULT_REL, build_perturbed

REPORTS = Path(__file__).resolve().parents[1] / "reports"
#: The sections rebuilt (see the module docstring).
CHECKED = ["terrain", "models"]


@pytest.fixture(scope="module")
def builds(tmp_path_factory):
    """``{"plain": (folder, sections), "perturbed": (folder, sections, log)}``: the perturbed build runs in
    a fresh process (no cache of unperturbed results) while this one builds the plain sections."""
    if not (REPORTS / MARKER).exists():
        pytest.fail("reports/ has no marker: run `linveh report` and commit reports/")
    plain, moved = tmp_path_factory.mktemp("plain"), tmp_path_factory.mktemp("perturbed")
    with ThreadPoolExecutor(1) as th:
        fut = th.submit(build_perturbed, CHECKED, moved, DEFAULT_REL)
        built = build_sections(CHECKED, plain)
        built_p, log = fut.result()
    write_tables(built, plain)
    write_tables(built_p, moved)
    return {"plain": (plain, built), "perturbed": (moved, built_p, log)}


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _text_differences(built, index_text):
    """Sections whose text (tables' Markdown, notes, paragraphs) or findings are not in ``index_text``."""
    bad = []
    for sec in built:
        if "\n".join(section_lines(sec)) not in index_text:
            bad.append(f"{sec.title}: text")
        if sec.findings and "\n".join(section_findings_lines(sec)) not in index_text:
            bad.append(f"{sec.title}: key findings")
    return bad


@pytest.mark.slow
def test_rerun_reproduces_committed_report_files(builds):
    committed = json.loads((REPORTS / MARKER).read_text())["files"]
    out, built = builds["plain"]
    produced = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert len(produced) >= 10 and any(f.startswith("figures/") for f in produced), produced
    missing = [f for f in produced if f not in committed]
    assert not missing, f"files the report now writes are not in the committed reports/: {missing}"
    changed = [f for f in produced if _sha(out / f) != committed[f]]
    assert not changed, f"a re-run changes these committed files: {changed}"
    index = (REPORTS / "index.md").read_text(encoding="utf-8")
    assert not _text_differences(built, index), _text_differences(built, index)
    # timings and dates never reach the text
    text = "\n".join("\n".join(section_lines(s) + section_findings_lines(s)) for s in built)
    for word in ("seconds", "elapsed", "2026-", "time_s"):
        assert word not in text, word


def _largest_changes(built_a, built_b):
    """(largest relative change of a raw cell written as a nonzero number, ``table.column`` where it is,
    largest |change| / column floor of a cell written as 0 (round-off), number of raw cells that changed),
    over every table."""
    rel, where, noise, n = 0.0, None, 0.0, 0
    for sa, sb in zip(built_a, built_b):
        for ta, tb in zip(sa.items, sb.items):
            if not isinstance(ta, Table):
                continue
            floors = ta.resolutions()
            for ra, rb in zip(ta.rows, tb.rows):
                for x, y, floor, col in zip(ra, rb, floors, ta.columns):
                    if not isinstance(x, float) or not isinstance(y, float) or x == y or math.isnan(x):
                        continue
                    n += 1
                    if max(abs(x), abs(y)) < floor:
                        noise = max(noise, abs(x - y) / floor)
                    elif abs(x - y) / max(abs(x), abs(y)) > rel:
                        rel, where = abs(x - y) / max(abs(x), abs(y)), f"{ta.name}.{col}"
    return rel, where, noise, n


@pytest.mark.slow
def test_inputs_moved_by_ulps_write_the_same_tables_and_text(builds):
    out, built_p, log = builds["perturbed"]
    _, built = builds["plain"]
    # the perturbation reached the inputs and moved the raw results
    assert len(log.parameters) >= 40 and sum(log.profile_points.values()) >= 3000, log
    rel, where, noise, n = _largest_changes(built_p, built)
    print(f"\nperturbed {log.n_values} input values ({len(log.parameters)} vehicle parameters, "
          f"{sum(log.profile_points.values())} profile elevations) by up to {log.rel:g}; {n} raw table cells "
          f"changed, largest relative change absorbed {rel:.2g} ({where}; round-off cells: {noise:.2g} of "
          "their floor)")
    assert n > 0 and rel > 0.0, "the perturbation changed no result: the test would prove nothing"
    # ... and none of it reaches a written table or the text
    tables = sorted((out / "tables").glob("*.csv"))
    assert len(tables) >= 10
    differ = [p.name for p in tables if p.read_bytes() != (REPORTS / "tables" / p.name).read_bytes()]
    assert not differ, f"moving the inputs by {log.rel:g} changes these committed tables: {differ}"
    index = (REPORTS / "index.md").read_text(encoding="utf-8")
    bad = _text_differences(built_p, index)
    assert not bad, f"moving the inputs by {log.rel:g} changes the text of {bad}"
