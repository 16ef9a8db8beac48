"""The CLI under hostile input (issue 11): one line on stderr, exit 2 (usage/input) or 1 (running), no traceback.

Output paths are checked before any long work: the diagnosis below is replaced by a function
that fails the test if it is ever called.
"""
import json
import os
from pathlib import Path

import pytest

from linveh.cli import main
from linveh.io import load_measurements

SEED_TRAILER = Path(__file__).resolve().parents[1] / "linveh" / "data" / "measurements" / "seed_trailer"


def _one_error_line(capsys, *needles):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


@pytest.fixture
def no_diagnosis(monkeypatch):
    """Fail if the diagnosis would run: the output checks must come first."""
    import linveh.workbench.diagnosis_files as df

    def boom(*a, **k):
        raise AssertionError("the diagnosis ran before the output paths were checked")
    monkeypatch.setattr(df, "diagnose", boom)


def test_out_under_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("mine")
    assert main(["report", "--out", str(f / "sub"), "--sections", "models"]) == 2
    _one_error_line(capsys, "--out", "is a file, not a folder")
    assert main(["report", "--out", str(f), "--sections", "models"]) == 2
    _one_error_line(capsys, "--out", "is a file")
    assert main(["report", "--out", str(tmp_path / "no" / "dir")]) == 2
    _one_error_line(capsys, "does not exist")
    assert f.read_text() == "mine"


def test_diagnose_json_paths(tmp_path, capsys, no_diagnosis):
    d = tmp_path / "adir"
    d.mkdir()
    assert main(["diagnose", str(SEED_TRAILER), "--json", str(d), "--force"]) == 2
    _one_error_line(capsys, "--json", "is a folder; give a file name")
    assert main(["diagnose", str(SEED_TRAILER), "--json", str(tmp_path / "nodir" / "x.json")]) == 2
    _one_error_line(capsys, "--json", "nodir does not exist")
    mine = tmp_path / "mine.json"
    mine.write_text('{"mine": true}')
    assert main(["diagnose", str(SEED_TRAILER), "--json", str(mine)]) == 2
    _one_error_line(capsys, "--json", "--force")
    assert mine.read_text() == '{"mine": true}'
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["diagnose", str(SEED_TRAILER), "--report", str(f / "sub")]) == 2
    _one_error_line(capsys, "--report", "is a file, not a folder")
    (d / "notes.txt").write_text("user")
    assert main(["diagnose", str(SEED_TRAILER), "--report", str(d)]) == 2
    _one_error_line(capsys, "--report", "not written by 'linveh diagnose'")


@pytest.mark.slow
def test_diagnose_report_rerun_keeps_the_users_files(tmp_path, monkeypatch, capsys):
    import linveh.workbench.diagnosis_files as df
    once = df.diagnose(SEED_TRAILER, candidates=["input_scale"], progress=False)     # one cheap diagnosis
    monkeypatch.setattr(df, "diagnose", lambda path, candidates=None, progress=True, **kw: once)
    out, js = tmp_path / "diag", tmp_path / "d.json"
    assert main(["diagnose", str(SEED_TRAILER), "--report", str(out), "--json", str(js)]) == 0
    assert json.loads(js.read_text()) == json.loads(once.to_json())
    assert (out / "diagnosis.md").exists() and (out / df.MARKER).exists()
    (out / "mine.png").write_bytes(b"user figure")
    assert main(["diagnose", str(SEED_TRAILER), "--report", str(out), "--json", str(js), "--force"]) == 0
    assert (out / "mine.png").read_bytes() == b"user figure"
    assert "left alone 1 file(s)" in capsys.readouterr().err


def test_simulate_huge_C_and_bad_sections(capsys):
    assert main(["simulate", "--C", "1e300", "--speed", "3"]) == 2
    _one_error_line(capsys, "--C")
    assert main(["report", "--sections", "terrain", "nosuch"]) == 2
    _one_error_line(capsys, "--sections", "invalid choice: 'nosuch'")
    assert main(["predict", "--C", "nan", "--speed", "3"]) == 2
    _one_error_line(capsys, "--C", "finite")
    assert main(["predict", "--C", "1e-5", "--speed", "1e300"]) == 2
    _one_error_line(capsys, "--speed")


def test_debug_shows_the_traceback_and_failures_exit_1(capsys, monkeypatch):
    import linveh.frequency as fr

    def broken(*a, **k):
        raise RuntimeError("broken at 28.22")
    monkeypatch.setattr(fr, "predict_rms", broken)
    assert main(["predict", "--C", "1e-5", "--speed", "3"]) == 1
    line = _one_error_line(capsys, "RuntimeError: broken at 28.22", "--debug")
    assert line.startswith("linveh predict: error:")
    assert main(["--debug", "predict", "--C", "1e-5", "--speed", "3"]) == 1
    assert "Traceback" in capsys.readouterr().err

    def numpy_message(*a, **k):
        import numpy as np
        raise ValueError(f"speed: got {np.float64(28.22)!r}")
    monkeypatch.setattr(fr, "predict_rms", numpy_message)
    assert main(["predict", "--C", "1e-5", "--speed", "3"]) == 2
    assert _one_error_line(capsys).endswith("--speed: got 28.22")


def test_read_only_folder(tmp_path, monkeypatch, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    (ro / "keep.txt").write_text("user")
    ro.chmod(0o555)
    if os.geteuid() == 0:       # root writes anywhere: answer as the kernel answers any other user
        import linveh.outputs as lo
        real = os.access
        monkeypatch.setattr(lo.os, "access", lambda p, mode: False if Path(p) == ro else real(p, mode))
    try:
        for argv, opt in ((["report", "--out", str(ro), "--sections", "models"], "--out"),
                          (["report", "--out", str(ro / "new")], "--out"),
                          (["diagnose", str(SEED_TRAILER), "--json", str(ro / "d.json")], "--json"),
                          (["diagnose", str(SEED_TRAILER), "--report", str(ro)], "--report"),
                          (["simulate", "--C", "1e-5", "--speed", "3", "--out", str(ro / "t.csv")], "--out")):
            assert main(argv) == 2
            _one_error_line(capsys, opt, "not writable")
        assert sorted(p.name for p in ro.iterdir()) == ["keep.txt"]
    finally:
        ro.chmod(0o755)


def test_simulate_into_a_set_and_out_a_time_history(tmp_path, capsys):
    set_dir, csv = tmp_path / "set", tmp_path / "run.csv"
    base = ["simulate", "--speed", "3", "--C", "0.000014", "--duration", "3", "--discard", "1", "--seed", "1"]
    assert main(base + ["--into", str(set_dir)]) == 2
    _one_error_line(capsys, "--surface")
    assert main(base + ["--into", str(set_dir), "--surface", "rough", "--out", str(csv)]) == 0
    out = capsys.readouterr().out
    assert "run rough-3mph added" in out and "time history written" in out
    assert main(base[:-1] + ["2", "--into", str(set_dir), "--surface", "rough", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["run_id"] == "rough-3mph-2"
    ms = load_measurements(set_dir)
    assert [r.id for r in ms.runs] == ["rough-3mph", "rough-3mph-2"] and ms.vehicle == "trailer"
    assert csv.read_text().splitlines()[0] == "t_s,bounce_g,pitch_rad_s2,wheel_g"
    assert main(base + ["--out", str(csv)]) == 2                         # exists: --force needed
    _one_error_line(capsys, "--out", "--force")
    assert main(base + ["--out", str(csv), "--force"]) == 0
