"""The committed ``reports/`` is what ``linveh report`` writes at this version, byte for byte.

A re-run in a fresh clone must leave ``git status`` clean (issue 12): no timings or dates in
committed files (they go to the ignored run log), PNGs saved with fixed metadata, tables in a
fixed order. This test rebuilds the two cheapest sections (terrain, models) and compares every
table and figure they write with the committed copy; a section whose code changed without
``linveh report`` being re-run fails here too, which is the point: the committed report stays true.
"""

import json
from pathlib import Path

import pytest

from linveh.report import MARKER, write_report

REPORTS = Path(__file__).resolve().parents[1] / "reports"


@pytest.mark.slow
def test_rerun_reproduces_committed_report_files(tmp_path):
    if not (REPORTS / MARKER).exists():
        pytest.fail("reports/ has no marker: run `linveh report` and commit reports/")
    committed = json.loads((REPORTS / MARKER).read_text())["files"]
    out = tmp_path / "r"
    write_report(out, sections=["terrain", "models"], jobs=1)
    fresh = json.loads((out / MARKER).read_text())["files"]
    produced = [f for f in fresh if f.startswith(("tables/", "figures/"))]
    assert len(produced) >= 10, produced
    missing = [f for f in produced if f not in committed]
    assert not missing, f"files the report now writes are not in the committed reports/: {missing}"
    changed = [f for f in produced if fresh[f] != committed[f]]
    assert not changed, f"a re-run changes these committed files: {changed}"
    # timings and dates never reach the marker or the index
    marker_text = (out / MARKER).read_text() + (out / "index.md").read_text()
    for word in ("seconds", "elapsed", "2026-", "time_s"):
        assert word not in marker_text, word
