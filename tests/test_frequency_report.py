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


def test_truck_psd_zoom_band_shows_the_wheelbase_notches():
    """The zoom panel's claim: in 5-12 Hz the truck bounce PSD has one notch per V/wheelbase."""
    import numpy as np
    from linveh.frequency import predict_psd
    from linveh.report import frequency as F
    from linveh.units import mph_to_in_s
    fz = np.linspace(*F._ZOOM_HZ, 1400)
    y = predict_psd(1.4e-5, 3.0, vehicle="truck", f_hz=fz).psd["bounce"]
    i = np.flatnonzero((y[1:-1] < y[:-2]) & (y[1:-1] < y[2:])) + 1
    spacing = mph_to_in_s(3.0) / F._wheelbase_in()
    assert np.median(np.diff(fz[i])) == pytest.approx(spacing, rel=0.03)
    assert len(i) >= int((F._ZOOM_HZ[1] - F._ZOOM_HZ[0]) / spacing) - 1


def test_lane_consistency_note_is_conditioned_on_the_data():
    """The diagnosis's note: present only when the frequency section's verdict disagrees; numbers from it."""
    from linveh.report.frequency import lane_consistency_note
    base = dict(max_change=0.10, roll_rho=(0.47, 0.86), measured_over_linear=0.60, explains=False,
                band_gamma={"hard": -0.02, "soft": -0.04}, rho={"hard": 0.78, "soft": 0.27})
    para, finding = lane_consistency_note(0.78, 9, summary=base)
    assert "Believe the frequency section" in para and "γ = 0.78" in para and "9 RMS values" in para
    assert "above Table A-5's outer-lane ρ (hard 0.574, soft 0.285)" in para
    assert "contradicts" in finding
    para2, _ = lane_consistency_note(0.25, 9, summary=base)        # below both outer-lane ρ
    assert "outer-lane" not in para2 and "above the traces' in-band coherence" in para2
    para3, _ = lane_consistency_note(0.40, 9, summary=base)        # above the soft one only
    assert "outer-lane ρ (soft 0.285)" in para3
    assert lane_consistency_note(0.78, 9, summary=dict(base, explains=True)) is None
