"""The time-domain report section's actual-profile spacing check (linveh/report/timedomain.py)."""

import pytest

from linveh.data import seed_values as sv


class _Ctx:
    quick = True

    def progress(self, msg):
        pass


@pytest.mark.slow
def test_spacing_table_ratios_and_short_wave_content():
    from linveh.report.timedomain import _spacing_table, _spacing_sentence
    t, out = _spacing_table(_Ctx())
    col = {c: i for i, c in enumerate(t.columns)}
    assert len(t.rows) == 6 * 2 * 3                       # 6 traces, with/without soil, 3 channels
    for r in t.rows:
        cond = "soft" if r[col["soil"]] == "seed" else "soft-nosoil"
        assert r[col["seed_rms"]] == sv.TABLE_E3_ACTUAL["trailer"][(cond, 3.0)][r[col["channel"]]]
        assert r[col["ratio"]] == pytest.approx(r[col["linveh_rms"]] / r[col["seed_rms"]])
    # keeping every third point removes short-wave content: every channel's RMS falls, for each offset
    for cond in ("soft", "soft-nosoil"):
        full = out[("centre lane, 5 in (linveh's input)", cond)]
        for k in range(3):
            dec = out[(f"centre lane, every 3rd point from {k} (15 in)", cond)]
            assert all(d < f for d, f in zip(dec, full)), (cond, k)
    s = _spacing_sentence(out)
    assert "15 in" in s and s.count("-") >= 2
