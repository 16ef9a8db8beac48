"""The "models" report section builds its tables and one Bode figure per vehicle."""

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
    # one Bode figure per vehicle; the truck's mirror tires are drawn once and the caption says so
    assert [f.path.name for f in figs] == ["bode_truck.png", "bode_trailer.png"]
    assert all((tmp_path / f.path).exists() for f in figs)
    assert "fl = fr" in figs[0].caption and "rl = rr" in figs[0].caption and "symmetry" not in figs[1].caption
    assert "pitch (rad/s²/in)" in figs[0].caption and "^" not in figs[0].caption
    d2 = tables["table_D2_modes"]
    assert len(d2.rows) == 7 and all(r[6] is not None for r in d2.rows)
    assert len(tables["road_transfer_functions"].rows) == 15


def test_ab_swap_check_compares_both_geometries_with_the_seed():
    """The a/b swap table: each row's ratios are linveh/seed for that geometry, the vote is the closer one."""
    import numpy as np
    from linveh.data import seed_values as sv
    from linveh.frequency import predict_rms
    from linveh.models import modal_table, structure
    from linveh.report.models import _ab_swap_table
    tab, votes = _ab_swap_table(modal_table("truck"))
    col = {c: i for i, c in enumerate(tab.columns)}
    rows = {r[col["quantity"]]: r for r in tab.rows}
    assert len(rows) == 2 + 2 * len(sv.TABLE_D5["truck"])
    counted = [r for r in rows.values() if r[col["closer"]] in ("printed", "swapped")]
    assert votes["printed"] + votes["swapped"] == len(counted) == len(rows) - 2   # hard bounce not counted
    for r in counted:
        r0, r1 = r[col["ratio_printed"]], r[col["ratio_swapped"]]
        assert r0 == pytest.approx(r[col["printed_ab"]] / r[col["seed"]])
        assert r[col["closer"]] == ("printed" if abs(np.log(r0)) <= abs(np.log(r1)) else "swapped")
    # the swapped geometry is really the swapped one: it moves the weight forward (the sprung loads
    # swap exactly; the unequal axle masses keep the sum off 1 by under 2 %)
    st = structure("truck")
    sw = structure("truck", {"a": st.params.value("b"), "b": st.params.value("a")})
    f0 = st.static_tire_load_lb[:2].sum() / st.static_tire_load_lb.sum()
    f1 = sw.static_tire_load_lb[:2].sum() / sw.static_tire_load_lb.sum()
    assert f0 < 0.5 < f1 and f0 + f1 == pytest.approx(1.0, abs=0.02)
    r = rows["Table D-5 hard 6 mph pitch"]
    assert r[col["swapped_ab"]] == pytest.approx(
        float(predict_rms(sv.C_LINEAR["hard"], 6.0, vehicle="truck", params=sw.params)["pitch"]), rel=1e-9)
