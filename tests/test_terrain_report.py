"""The terrain report section builds its tables (with seed columns) and figures."""

from linveh.report import terrain
from linveh.report.core import Context, Figure, Table


def test_terrain_section_builds(tmp_path):
    sec = terrain.build(Context(outdir=tmp_path, quick=True))
    tables = {it.name: it for it in sec.items if isinstance(it, Table)}
    for name in ("table_A1", "table_A4", "table_A2", "table_A2_despiked", "table_1", "table_A5",
                 "table_filter_forms", "table_random_profile", "table_iso8608"):
        assert name in tables, name
    assert len(tables["table_A4"].rows) == 13 and len(tables["table_A2"].rows) == 10
    # the 400 ft rows (and only they) cannot test the filter; the note says so with both end handlings
    a4 = tables["table_A4"].records()
    assert [r["tests_filter"] for r in a4] == [not ("hard" in r["trace"] and "300" not in r["trace"]) for r in a4]
    assert "cannot test the filter" in tables["table_A4"].notes and "forward-backward" in tables["table_A4"].notes
    assert "swaps left and right" in tables["table_1"].notes
    des = tables["table_A2_despiked"].records()
    assert len(des) == 10 and all(r["rms_ratio_despiked"] < r["rms_ratio_as_printed"] for r in des)
    assert any("cannot test the filter" in f for f in sec.findings)
    assert any(c.startswith("seed_") for c in tables["table_A4"].columns)
    figs = [it for it in sec.items if isinstance(it, Figure)]
    assert len(figs) == 6
    for f in figs:
        assert (tmp_path / f.path).is_file()
