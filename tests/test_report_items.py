"""Report sections split into work items (``--jobs``): the same files serially or in parallel, and the
shake and diagnosis sections' pieces join into what a whole run gives."""

import json

import numpy as np
import pytest

import linveh.report as rep
from linveh.report.core import Part

from _report_sections import install_sections, snapshot

_ITEM_SECTION = '''
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from linveh.report.core import Part, Section, Table

ITEM_TYPICAL_S = {{"one": 1.0, "two": 5.0}}


def work_items(quick=False):
    return ["one", "two"] + ([] if quick else ["three"])


def build_item(ctx, key):
    if {fail} and key == "two":
        raise RuntimeError("this item fails")
    part = Part(key)
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [0, len(key)])
    part.figure(ctx.savefig(fig, f"item_{{key}}", f"Figure of {{key}}"))
    t = part.table(Table(f"item_{{key}}", f"Table {{key}}", ["x_ft"]))
    t.add(len(key) / 7)
    part.finding(f"Finding of {{key}}.")
    part.data["n"] = len(key)
    ctx.timing(f"item_{{key}}", 0.5)
    return part


def build(ctx, parts=None):
    keys = work_items(ctx.quick)
    if parts is None:
        parts = {{k: build_item(ctx, k) for k in keys}}
    sec = Section("Items section")
    sec.text("Before the items.")
    for k in keys:
        parts[k].into(sec)
    sec.text(f"Total {{sum(parts[k].data['n'] for k in keys)}}.")
    return sec
'''


@pytest.fixture
def item_sections(tmp_path, monkeypatch):
    """Importable section modules with work items: ``itemsec.ok`` and ``itemsec.bad`` (an item fails)."""
    names = install_sections(tmp_path, monkeypatch, "itemsec",
                             {name: _ITEM_SECTION.format(fail=fail) for name, fail in (("ok", False), ("bad", True))})
    return names[:1]


def test_work_items_serial_and_parallel_write_the_same_files(tmp_path, item_sections):
    a, b = tmp_path / "a", tmp_path / "b"
    rep.write_report(a, sections=item_sections + ["terrain"], jobs=1, quick=True)
    rep.write_report(b, sections=item_sections + ["terrain"], jobs=2, quick=True)
    assert snapshot(a) == snapshot(b)
    md = (b / "index.md").read_text()
    # the parts stand in work-item order inside their section, whatever order they finished in
    assert md.index("Before the items.") < md.index("Table one") < md.index("Table two") < md.index("Total 6.")
    assert "- Finding of one.\n- Finding of two." in md
    log = json.loads((b / rep.RUN_LOG).read_text())
    assert set(log["item_seconds"]) == {"itemsec.ok:one", "itemsec.ok:two"}
    assert log["timings"]["itemsec.ok"] == {"item_one": 0.5, "item_two": 0.5}
    assert "item_seconds" not in json.loads((a / rep.RUN_LOG).read_text())     # serial: no items scheduled


def test_a_failing_work_item_names_section_and_item(tmp_path, item_sections):
    with pytest.raises(rep.SectionError, match="section itemsec.bad failed in two: RuntimeError: this item fails"):
        rep.write_report(tmp_path / "r", sections=["itemsec.bad"], jobs=2, quick=True)
    assert not (tmp_path / "r" / "index.md").exists()


def test_part_into_appends_items_and_findings_in_order():
    from linveh.report.core import Section
    sec = Section("S").text("a")
    p = Part("p").text("b")
    p.finding("f")
    assert p.into(sec) is sec and sec.items == ["a", "b"] and sec.findings == ["f"]


def test_shake_pieces_join_into_the_whole_sequence():
    """Each dwell is simulated on its own: the section's per-(input, level) pieces, joined, are
    run_sequence's result to the last bit (friction model: a nonlinear simulation)."""
    from linveh.report import shake
    from linveh.shake import run_sequence, seed_test_sequence, shake_test
    seq = seed_test_sequence("truck")
    seq = type(seq)(seq.vehicle, seq.inputs, seq.levels, seq.freqs_hz[[3, 12]], seq.note)
    kw = dict(susp_friction_lb=shake.FRICTION_LB["truck"])
    whole = run_sequence(seq, **kw)
    pieces = {f"truck:friction:{inp}:{lev.label}": shake_test(seq.vehicle, seq.freqs_hz, [lev], [inp], **kw)
              for inp in seq.inputs for lev in seq.levels}
    joined = shake._simulated("truck", "friction", seq, pieces)
    for col in ("level", "input", "channel"):
        assert list(getattr(joined, col)) == list(getattr(whole, col))
    for col in ("freq_hz", "input_disp_pp_in", "gain", "phase_deg"):
        assert np.array_equal(getattr(joined, col), getattr(whole, col))
    assert joined.levels() == whole.levels() and joined.meta["lift_off_dwells"] == whole.meta["lift_off_dwells"]


def test_section_work_item_keys():
    from linveh.report import diagnosis, shake
    assert diagnosis.work_items(False) == ["seed_trailer", "seed_truck", "traces", "synthetic_0", "synthetic_1",
                                           "synthetic_2"]
    assert diagnosis.work_items(True)[-1] == "synthetic_0" and len(diagnosis.work_items(True)) == 4
    keys = shake.work_items(False)
    assert len(keys) == 24 and set(keys) == set(shake.ITEM_TYPICAL_S)
    assert "truck:friction:rr:0.3g" in keys and "trailer:bump:tire:1.2in" in keys


def test_unknown_work_item_is_a_named_error(tmp_path):
    from linveh.report import diagnosis, shake
    from linveh.report.core import Context
    ctx = Context(outdir=tmp_path, quick=True)
    with pytest.raises(ValueError, match="diagnosis work item: unknown key 'nosuch'"):
        diagnosis.build_item(ctx, "nosuch")
    with pytest.raises(ValueError, match="shake work item: unknown key 'truck:nosuch'"):
        shake.build_item(ctx, "truck:nosuch")
