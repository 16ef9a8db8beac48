"""The command line: help, version, argument errors, and the report's refusal to overwrite."""
import subprocess
import sys

import pytest

from linveh import __version__
from linveh.cli import main
from linveh.report import write_report, MARKER


def test_version_and_help(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert __version__ in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for cmd in ("report", "predict", "simulate", "diagnose", "modes"):
        assert cmd in out


def test_console_script_runs():
    r = subprocess.run([sys.executable, "-m", "linveh", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and __version__ in r.stdout


def test_bad_numbers_are_named(capsys):
    with pytest.raises(SystemExit):
        main(["predict", "--C", "-1", "--speed", "3"])
    assert "--C must be > 0" in capsys.readouterr().err


def test_report_refuses_foreign_folder(tmp_path):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("user data")
    with pytest.raises(FileExistsError, match="refusing to overwrite"):
        write_report(foreign, sections=[])
    assert (foreign / "notes.txt").read_text() == "user data"
    assert main(["report", "--out", str(foreign), "--sections", "terrain"]) == 2


def test_report_rewrites_its_own_folder(tmp_path):
    out = tmp_path / "rep"
    write_report(out, sections=[])
    assert (out / MARKER).exists() and (out / "index.md").exists()
    write_report(out, sections=[])  # its own folder: allowed without --force


def test_predict_and_simulate_commands(capsys):
    import json
    assert main(["predict", "--vehicle", "trailer", "--C", "0.000232", "--speed", "3", "--json"]) == 0
    rms = json.loads(capsys.readouterr().out)
    assert set(rms) == {"bounce", "pitch", "wheel"} and all(v > 0 for v in rms.values())
    assert main(["simulate", "--vehicle", "trailer", "--speed", "3", "--C", "0.000014",
                 "--duration", "3", "--discard", "1", "--seed", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["rms"]) == {"bounce", "pitch", "wheel"}
    assert 0.0 <= out["separation_fraction"]["tire"] <= 1.0
    with pytest.raises(SystemExit):
        main(["simulate", "--speed", "3"])  # neither --C nor --profile
    assert main(["simulate", "--speed", "3", "--C", "1e-5", "--duration", "3"]) == 2  # 3 s <= 5 s discarded
    assert "discard_s" in capsys.readouterr().err


def test_predict_on_a_measured_profile(capsys):
    import json
    import linveh
    from linveh.terrain import seed_profile
    assert main(["predict", "--profile", "hard:trailer", "--speed", "3", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    want = linveh.predict_rms(seed_profile("hard", "trailer"), 3.0)
    assert got == pytest.approx(want, rel=1e-12)
    assert main(["predict", "--vehicle", "truck", "--profile", "soft:left,soft:right", "--speed", "3"]) == 0
    assert "measured profile soft:left,soft:right" in capsys.readouterr().out
    for bad, msg in ((["--profile", "hard:nolane"], "lane"), (["--profile", "hard"], "SURFACE:LANE"),
                     (["--profile", "hard:left", "--C", "1e-5"], "exactly one"),
                     (["--profile", "soft:left,soft:right", "--coherence", "0.5", "--vehicle", "truck"],
                      "coherence")):
        with pytest.raises(SystemExit, match=msg):
            main(["predict", "--speed", "3"] + bad)
