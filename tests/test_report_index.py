"""The report index ("Key findings" after the Contents) and its files: reproducible, parallel, never losing a user's file."""

import json
import sys
import types

import pytest

import linveh.report as rep
from linveh.report.core import Section, Table

from _report_sections import install_sections, snapshot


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


# ----------------------------------------------------------------------------- files: never lose a user's file
_FAKE_SECTION = '''
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from linveh.report.core import Section, Table

def build(ctx):
    if {fail}:
        raise RuntimeError("this section fails")
    ctx.progress("drawing")
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1, 2], [0, {k}, 1])
    ax.set_xlabel("x, ft")
    sec = Section("Fake section {k}")
    sec.figure(ctx.savefig(fig, "fake_{k}", "Figure {k}"))
    t = sec.table(Table("fake_{k}", "Table {k}", ["x_ft", "y_ft"]))
    t.add(1.0, {k} / 3)
    ctx.timing("draw", 0.25)
    sec.finding("Finding {k}.")
    return sec
'''


@pytest.fixture
def fake_sections(tmp_path, monkeypatch):
    """Importable section modules ``fakesec.a``, ``fakesec.b`` (also in spawned workers) and ``fakesec.bad``."""
    names = install_sections(tmp_path, monkeypatch, "fakesec",
                             {name: _FAKE_SECTION.format(k=k, fail=fail)
                              for name, k, fail in (("a", 1, False), ("b", 2, False), ("bad", 3, True))})
    return names[:2]


def test_report_rerun_leaves_the_users_files_byte_identical(tmp_path, fake_sections, capsys):
    from linveh.cli import main
    u = tmp_path / "U"
    (u / "figures").mkdir(parents=True)
    (u / "tables").mkdir()
    user = {"figures/mine.png": b"\x89PNG user", "tables/mine.csv": b"a,b\n1,2\n", "notes.txt": b"mine"}
    for rel, data in user.items():
        (u / rel).write_bytes(data)
    args = ["report", "--out", str(u), "--sections", "fakesec.a", "--jobs", "1"]
    assert main(args) == 2                                 # a folder it did not write
    assert "--force" in capsys.readouterr().err
    assert main(args + ["--force"]) == 0
    assert main(args) == 0                                 # the second, plain run
    err = capsys.readouterr().err
    assert "left alone 3 file(s)" in err
    snap = snapshot(u)
    assert {k: snap[k] for k in user} == user
    assert "figures/fake_1.png" in snap and "tables/fake_1.csv" in snap
    before = snapshot(u)
    assert main(["report", "--out", str(u), "--sections", "nosuch"]) == 2     # bad --sections: nothing touched
    assert main(["report", "--out", str(u), "--sections", "fakesec.bad", "--jobs", "1"]) == 1  # fails running
    err = capsys.readouterr().err
    assert "section fakesec.bad failed: RuntimeError: this section fails" in err
    assert snapshot(u) == before
    assert not [p for p in u.iterdir() if p.name.startswith(".linveh-tmp-")]


def test_report_is_reproducible_serial_or_parallel(tmp_path, fake_sections):
    a, b = tmp_path / "a", tmp_path / "b"
    rep.write_report(a, sections=fake_sections, jobs=2)             # two spawned worker processes
    first = snapshot(a)
    log = json.loads((a / rep.RUN_LOG).read_text())
    rep.write_report(a, sections=fake_sections, jobs=1)             # a re-run: byte-identical files
    assert snapshot(a) == first
    rep.write_report(b, sections=fake_sections, jobs=1)
    assert snapshot(b) == first
    md = first["index.md"].decode()
    assert md.index("## Fake section 1") < md.index("## Fake section 2")       # report order, not finish order
    png = first["figures/fake_1.png"]
    assert png.startswith(b"\x89PNG") and b"Software" not in png and b"matplotlib" not in png
    marker = json.loads(first[rep.MARKER])
    assert set(marker["files"]) == {"index.md", "figures/fake_1.png", "figures/fake_2.png",
                                    "tables/fake_1.csv", "tables/fake_2.csv"}
    assert "seconds" not in first[rep.MARKER].decode()
    assert set(log["section_seconds"]) == set(fake_sections) and log["jobs"] == 2
    assert log["timings"]["fakesec.a"] == {"draw": 0.25}


@pytest.mark.slow
def test_a_failing_worker_leaves_the_previous_report_whole(tmp_path, fake_sections):
    a = tmp_path / "a"
    rep.write_report(a, sections=fake_sections, jobs=1)
    first = snapshot(a)
    with pytest.raises(rep.SectionError, match="section fakesec.bad failed"):
        rep.write_report(a, sections=["fakesec.bad", "fakesec.a"], jobs=2)
    assert snapshot(a) == first
    assert not [p for p in a.iterdir() if p.name.startswith(".linveh-tmp-")]


def test_write_report_checks_arguments_before_touching_the_disk(tmp_path):
    out = tmp_path / "never"
    for kw, msg in ((dict(sections=["nosuch"]), "unknown nosuch"), (dict(sections=["models", "models"]), "twice"),
                    (dict(jobs=0), "--jobs"), (dict(jobs=1.5), "--jobs")):
        with pytest.raises(ValueError, match=msg):
            rep.write_report(out, **kw)
    assert not out.exists()


def test_parallel_schedule_is_longest_first(tmp_path):
    assert rep._schedule(rep.SECTIONS, tmp_path / "absent")[0] == max(rep._TYPICAL_S, key=rep._TYPICAL_S.get)
    (tmp_path / rep.RUN_LOG).write_text(json.dumps({"section_seconds": {"terrain": 30.0, "models": 2.0}}))
    assert rep._schedule(["models", "terrain"], tmp_path) == ["terrain", "models"]
    (tmp_path / rep.RUN_LOG).write_text("not json")
    assert sorted(rep._schedule(["models", "terrain"], tmp_path)) == ["models", "terrain"]
