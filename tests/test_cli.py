"""The command line: help with defaults, one default vehicle, one-line errors, rounded output, lazy import."""
import json
import subprocess
import sys

import pytest

from linveh import __version__
from linveh.cli import DEFAULT_VEHICLE, build_parser, main, plain
from linveh.report import write_report, MARKER

COMMANDS = ("report", "predict", "modes", "simulate", "diagnose")


def test_version_and_help(capsys):
    assert main(["--version"]) == 0
    assert __version__ in capsys.readouterr().out
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for cmd in COMMANDS:
        assert cmd in out


def test_console_script_runs():
    r = subprocess.run([sys.executable, "-m", "linveh", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and __version__ in r.stdout


def test_every_help_shows_its_defaults_and_one_default_vehicle(capsys):
    for cmd in COMMANDS:
        assert main([cmd, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        if cmd in ("predict", "modes", "simulate"):
            assert f"vehicle model (default: {DEFAULT_VEHICLE})" in text
        assert "(default: None)" not in text
    sub = build_parser()._subparsers._group_actions[0].choices
    vehicles = {name: p.get_default("vehicle") for name, p in sub.items() if p.get_default("vehicle")}
    assert set(vehicles.values()) == {DEFAULT_VEHICLE} and {"predict", "modes", "simulate"} <= set(vehicles)
    assert main(["simulate", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "(default: 25.0)" in text and "(default: rigid)" in text and "(default: spectral)" in text


def test_plain_numbers():
    assert plain(0.000014) == "0.000014" and plain(28.2249) == "28.22" and plain(1234567) == "1235000"
    assert plain(0.0) == "0" and plain(-0.055123) == "-0.05512"


def test_bad_numbers_are_named_in_one_line(capsys):
    assert main(["predict", "--C", "-1", "--speed", "3"]) == 2
    err = capsys.readouterr().err
    assert "--C must be > 0" in err and err.count("\n") == 1


def test_report_refuses_foreign_folder(tmp_path, capsys):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("user data")
    with pytest.raises(FileExistsError, match="refusing to overwrite"):
        write_report(foreign, sections=[])
    assert (foreign / "notes.txt").read_text() == "user data"
    assert main(["report", "--out", str(foreign), "--sections", "terrain"]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err
    assert (foreign / "notes.txt").read_text() == "user data" and sorted(p.name for p in foreign.iterdir()) == \
        ["notes.txt"]


def test_report_rewrites_its_own_folder(tmp_path):
    out = tmp_path / "rep"
    write_report(out, sections=[])
    assert (out / MARKER).exists() and (out / "index.md").exists()
    write_report(out, sections=[])  # its own folder: allowed without --force


def test_predict_and_simulate_commands(capsys):
    assert main(["predict", "--vehicle", "trailer", "--C", "0.000232", "--speed", "3", "--json"]) == 0
    rms = json.loads(capsys.readouterr().out)
    assert set(rms) == {"bounce", "pitch", "wheel"} and all(v > 0 for v in rms.values())
    assert all(float(f"{v:.4g}") == v for v in rms.values())                    # 4 significant digits
    args = ["simulate", "--vehicle", "trailer", "--speed", "3", "--C", "0.000014", "--duration", "3",
            "--discard", "1", "--seed", "1"]
    assert main(args + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["rms"]) == {"bounce", "pitch", "wheel"}
    assert all(float(f"{v:.4g}") == v for v in out["rms"].values())
    assert 0.0 <= out["separation_fraction"]["tire"] <= 1.0
    assert main(args) == 0                                                     # text: the same rounded numbers
    text = capsys.readouterr().out
    assert f"bounce  {plain(out['rms']['bounce'])} g RMS" in text and "C = 0.000014 ft" in text
    assert main(["simulate", "--speed", "3"]) == 2  # neither --C nor --profile
    assert "exactly one of --C" in capsys.readouterr().err
    assert main(["simulate", "--speed", "3", "--C", "1e-5", "--duration", "3"]) == 2  # 3 s <= 5 s discarded
    assert "discard_s" in capsys.readouterr().err


def test_predict_on_a_measured_profile(capsys):
    import linveh
    from linveh.terrain import seed_profile
    assert main(["predict", "--profile", "hard:trailer", "--speed", "3", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    want = linveh.predict_rms(seed_profile("hard", "trailer"), 3.0)
    assert got == pytest.approx(want, rel=1e-3)
    assert main(["predict", "--vehicle", "truck", "--profile", "soft:left,soft:right", "--speed", "3"]) == 0
    assert "measured profile soft:left,soft:right" in capsys.readouterr().out
    for bad, msg in ((["--profile", "hard:nolane"], "lane"), (["--profile", "hard"], "SURFACE:LANE"),
                     (["--profile", "hard:left", "--C", "1e-5"], "exactly one"),
                     (["--profile", "soft:left,soft:right", "--coherence", "0.5", "--vehicle", "truck"],
                      "coherence"),
                     (["--profile", "soft:left,soft:right"], "the trailer runs on one track")):
        assert main(["predict", "--speed", "3"] + bad) == 2
        err = capsys.readouterr().err
        assert msg in err and err.count("\n") == 1


def test_one_track_and_two_track_rules(capsys):
    assert main(["predict", "--vehicle", "trailer", "--coherence", "0.5", "--C", "1e-5", "--speed", "3"]) == 2
    assert "trailer runs on one track" in capsys.readouterr().err
    assert main(["predict", "--vehicle", "truck", "--coherence", "1.5", "--C", "1e-5", "--speed", "3"]) == 2
    assert "[-1, 1]" in capsys.readouterr().err
    sim = ["simulate", "--vehicle", "truck", "--profile", "soft:center", "--speed", "3", "--duration", "2",
           "--discard", "1"]
    assert main(sim) == 2
    assert "--same-trace-both-tracks" in capsys.readouterr().err
    assert main(sim + ["--same-trace-both-tracks"]) == 0
    assert "note: the same trace under both tracks" in capsys.readouterr().out
    assert main(["simulate", "--soil", "clay", "--C", "1e-5", "--speed", "3"]) == 2
    err = capsys.readouterr().err
    assert "'rigid', 'seed'" in err and "None" not in err and "SoilParams" not in err


def test_import_linveh_is_light_and_reaches_every_documented_submodule():
    code = ("import sys, linveh; heavy = [m for m in ('control', 'sympy', 'matplotlib', 'scipy') if m in "
            "sys.modules]; print(heavy)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]"
    import importlib.util
    import linveh
    documented = ("terrain", "comfort", "io", "effects", "shake", "nonlinear", "stats", "report", "workbench",
                  "study")
    assert set(documented) <= set(linveh._SUBMODULES) and set(documented) <= set(dir(linveh))
    for name in documented:
        if importlib.util.find_spec(f"linveh.{name}") is not None:
            assert getattr(linveh, name).__name__ == f"linveh.{name}"
    with pytest.raises(AttributeError, match="no attribute 'nosuch'"):
        linveh.nosuch


def _options_of_every_command(parser=None, prog="linveh"):
    """(prog, action, parser) of every option of the command line and of each sub-command."""
    import argparse
    parser = parser or build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _options_of_every_command(sub, f"{prog} {name}")
        elif action.option_strings:
            yield prog, action, parser


def test_every_option_with_a_default_says_it_in_its_help(capsys):
    """Each option that takes a value and is not required states its default in ``--help`` (the
    formatter's "(default: X)" or the help text's own words, e.g. --seed's "a new random seed each
    run"): a new option cannot leave its default unsaid."""
    import argparse
    flags = (argparse._HelpAction, argparse._VersionAction, argparse._StoreTrueAction, argparse._StoreFalseAction)
    checked = 0
    for prog, action, parser in _options_of_every_command():
        if isinstance(action, flags) or action.required or action.default is argparse.SUPPRESS:
            continue
        text = " ".join(parser._get_formatter()._expand_help(action).split())
        assert "default" in text and "(default: None)" not in text, (prog, action.option_strings, text)
        checked += 1
    assert checked >= 25, checked
    seed = next(a for prog, a, p in _options_of_every_command() if prog == "linveh simulate" and a.dest == "seed")
    assert "a new random seed each run, printed" in seed.help
    assert main(["predict", "--help"]) == 0
    assert "(default: 0.0)" in " ".join(capsys.readouterr().out.split())      # a default of 0.0 is shown too


def test_simulate_without_seed_draws_one_and_prints_it(capsys):
    args = ["simulate", "--vehicle", "trailer", "--speed", "3", "--C", "0.000014", "--duration", "3",
            "--discard", "1", "--json"]
    assert main(args) == 0
    cap = capsys.readouterr()
    seed = int(cap.err.split("random road seed ")[1].split()[0])
    assert f"pass --seed {seed} to repeat this run" in cap.err
    first = json.loads(cap.out)
    assert f"seed {seed})" in first["surface"]
    assert main(args + ["--seed", str(seed)]) == 0                             # the printed seed repeats it
    cap = capsys.readouterr()
    assert json.loads(cap.out)["rms"] == first["rms"] and "random road seed" not in cap.err
    assert main(["simulate", "--vehicle", "trailer", "--speed", "3", "--profile", "hard:trailer",
                 "--duration", "3", "--discard", "1"]) == 0
    assert "seed" not in capsys.readouterr().err                              # a measured trace draws nothing


def test_predict_refuses_one_trace_under_several_tracks_as_simulate_does(capsys):
    road = ["--vehicle", "truck", "--profile", "soft:left", "--speed", "3"]
    assert main(["predict"] + road) == 2
    err_predict = capsys.readouterr().err
    assert main(["simulate"] + road + ["--duration", "2", "--discard", "1"]) == 2
    err_simulate = capsys.readouterr().err
    assert "pass --same-trace-both-tracks" in err_predict and err_predict.count("\n") == 1
    assert err_predict.split(": error: ")[1] == err_simulate.split(": error: ")[1]       # the same message
    assert main(["predict"] + road + ["--same-trace-both-tracks"]) == 0
    assert "note: the same trace under both tracks: no roll input" in capsys.readouterr().out
    assert main(["predict"] + road + ["--same-trace-both-tracks", "--json"]) == 0
    rms = json.loads(capsys.readouterr().out)
    assert rms["roll"] < 1e-6 * rms["pitch"]                                  # one trace: no roll input
    for bad, msg in ((["--vehicle", "trailer", "--profile", "hard:trailer"], "has one track"),
                     (["--vehicle", "truck", "--C", "1e-5"], "applies to --profile")):
        for cmd in ("predict", "simulate"):
            assert main([cmd, "--speed", "3", "--same-trace-both-tracks"] + bad) == 2
            assert msg in capsys.readouterr().err
