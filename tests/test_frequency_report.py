"""Smoke test of the report section linveh/report/frequency.py (tables, figures, notes)."""

import pytest

from linveh.data.seed_values import TABLE_D5


@pytest.mark.slow
def test_frequency_section_builds(tmp_path):
    from linveh.report.core import Context, Figure, Table
    from linveh.report.frequency import build
    sec = build(Context(outdir=tmp_path))
    tables = {t.name: t for t in sec.items if isinstance(t, Table)}
    figs = [f for f in sec.items if isinstance(f, Figure)]
    assert {"table_D5", "table_D5_consistency", "table_A6", "table_A5_lane_rho",
            "table_truck_lane_correlation"} <= set(tables)
    d5 = tables["table_D5"]
    col = {c: i for i, c in enumerate(d5.columns)}
    assert len(d5.rows) == 18
    for r in d5.rows:
        seed = TABLE_D5[r[col["vehicle"]]][(r[col["surface"]], r[col["speed_mph"]])][r[col["channel"]]]
        assert r[col["seed_D5_rms"]] == seed
        assert r[col["ratio"]] == pytest.approx(r[col["linveh_rms"]] / seed)
    assert "not self-consistent" in tables["table_D5_consistency"].notes
    assert len(figs) == 11 and all((tmp_path / f.path).exists() for f in figs)
    assert any("Figure D-3" in f.caption for f in figs)
