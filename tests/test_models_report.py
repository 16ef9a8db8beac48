"""The "models" report section builds its tables and the 15 Bode figures."""

import pytest

from linveh.report.core import Context


@pytest.mark.slow
def test_models_section_builds(tmp_path):
    from linveh.report import models as rm
    sec = rm.build(Context(outdir=tmp_path, quick=True))
    tables = {t.name: t for t in sec.items if hasattr(t, "columns")}
    figs = [f for f in sec.items if hasattr(f, "caption")]
    assert {"table_D1_params", "table_D3_params", "table_D2_modes", "table_D4_modes", "coupling_check",
            "road_transfer_functions", "static_loads", "model_conformance"} <= set(tables)
    assert len(figs) == 15 and all((tmp_path / f.path).exists() for f in figs)
    d2 = tables["table_D2_modes"]
    assert len(d2.rows) == 7 and all(r[6] is not None for r in d2.rows)
    assert len(tables["road_transfer_functions"].rows) == 15
