"""The report index: "Key findings" list after the Contents, grouped under linked section titles."""

import sys
import types

import pytest

import linveh.report as rep
from linveh.report.core import Section, Table


def _fake_module(monkeypatch, name, build):
    mod = types.ModuleType(f"linveh.report.{name}")
    mod.build = build
    monkeypatch.setitem(sys.modules, f"linveh.report.{name}", mod)
    monkeypatch.setattr(rep, "SECTIONS", list(rep.SECTIONS) + [name])


def _with_findings(ctx):
    sec = Section("Fake section: a, b (test)")
    t = sec.table(Table("fake_t", "Fake table", ["x_ft", "ratio"]))
    t.add(1.0, 1.25)
    sec.finding(f"The ratio is {t.column('ratio')[0]:.2f}.")
    sec.finding("  Second finding, *Markdown*.  ")
    return sec


def _without_findings(ctx):
    return Section("Quiet section").text("No findings here.")


def _findings_block(md):
    assert "## Key findings" in md
    start = md.index("## Key findings")
    nxt = md.index("\n## ", start + 1)
    return md[start:nxt]


def test_section_finding_api():
    sec = Section("S")
    assert sec.findings == []
    assert sec.finding("one") is sec
    sec.text("para")
    assert sec.findings == ["one"] and sec.items == ["para"]     # findings are not body items
    with pytest.raises(ValueError, match="finding"):
        sec.finding("   ")
    t = Table("t", "T", ["a_ft", "b_ft"])
    t.add(1.0, 2.0)
    assert t.column("b_ft") == [2.0] and t.records() == [{"a_ft": 1.0, "b_ft": 2.0}]
    with pytest.raises(ValueError, match="no column"):
        t.column("c_ft")


def test_key_findings_under_section_links(tmp_path, monkeypatch):
    _fake_module(monkeypatch, "fake_with", _with_findings)
    _fake_module(monkeypatch, "fake_without", _without_findings)
    md = rep.write_report(tmp_path / "r", sections=["fake_with", "fake_without"]).read_text()
    # Key findings come after the Contents and before the first section body
    assert md.index("## Contents") < md.index("## Key findings") < md.index("## Fake section: a, b (test)")
    block = _findings_block(md)
    link = f"[Fake section: a, b (test)](#{rep._anchor('Fake section: a, b (test)')})"
    assert link in block and "(#fake-section-a-b-test)" in block
    lines = block.splitlines()
    i = next(k for k, ln in enumerate(lines) if link in ln)
    items = [ln for ln in lines[i + 1:] if ln.startswith("- ")]
    assert items == ["- The ratio is 1.25.", "- Second finding, *Markdown*."]
    # the section without findings is listed in the Contents and built, but has no findings heading
    assert "Quiet section" not in block
    assert "[Quiet section](#quiet-section)" in md and "## Quiet section" in md
    assert "No findings here." in md


def test_no_findings_at_all(tmp_path, monkeypatch):
    _fake_module(monkeypatch, "fake_without", _without_findings)
    md = rep.write_report(tmp_path / "r", sections=["fake_without"]).read_text()
    assert "No section reported findings." in _findings_block(md)


@pytest.mark.slow
def test_models_section_findings_in_index(tmp_path):
    md = rep.write_report(tmp_path / "r", sections=["models"], quick=True).read_text()
    block = _findings_block(md)
    assert "[Linear models (Appendix D)](#linear-models-appendix-d)" in block
    items = [ln for ln in block.splitlines() if ln.startswith("- ")]
    assert 2 <= len(items) <= 4
    assert any("Table D-2" in ln for ln in items) and any("Table D-4" in ln for ln in items)
    assert any("Table 3" in ln for ln in items)
