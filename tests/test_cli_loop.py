"""The loop in the shell: ``linveh simulate --with`` -> ``compare`` -> ``diagnose --save-model`` -> ``compare --model``.

* the README's transcript (the ``console`` block after ``<!-- transcript: tests/test_cli_loop.py -->``,
  read and run by ``tools/readme_transcript.py``) is run command by command in a temporary folder: every
  quoted output line (``...`` marks what the README leaves out) must be a line the command really prints,
  and D after the diagnosis must be below D before (``python3 tools/readme_transcript.py`` rewrites the
  quoted lines when a change of linveh legitimately changes the numbers);
* one-line named errors (exit 2) for bad ``compare`` / ``simulate --with`` / ``diagnose --save-model`` arguments;
* named sets (``seed:trailer``) wherever a set path goes; the saved model reads back.
"""
import importlib.util
import json
import re
from pathlib import Path

import pytest

from linveh.cli import main
from linveh.io import load_measurements
from linveh.workbench import VehicleModel

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("readme_transcript", ROOT / "tools" / "readme_transcript.py")
transcript_tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(transcript_tool)


def _D(out):
    return float(re.search(r"overall discrepancy D = ([0-9.]+) dB", out).group(1))


@pytest.mark.slow
def test_readme_transcript_runs_and_matches(tmp_path):
    steps = transcript_tool.transcript()
    cmds = [c for c, _ in steps]
    assert any(c.startswith("linveh simulate") and "--with" in c for c in cmds)
    assert any(c.startswith("linveh diagnose") and "--save-model" in c for c in cmds)
    compares = []
    for cmd, expected in steps:
        r = transcript_tool.run(cmd, tmp_path)
        assert r.returncode == 0, f"{cmd}: {r.stderr[-1500:]}"
        got = [ln.rstrip() for ln in r.stdout.splitlines()]
        missing = [ln for ln in expected if ln not in got]
        assert not missing, f"{cmd}: README lines not printed:\n" + "\n".join(missing) + "\n--- printed:\n" + r.stdout
        if cmd.startswith("linveh compare"):
            compares.append((cmd, _D(r.stdout)))
    (before, d0), (after, d1) = compares[0], compares[-1]
    assert "--model" not in before and "--model" in after
    assert d1 < d0, (d0, d1)
    # the hidden effect is not in the set: its manifest names the vehicle, surfaces and runs only
    man = json.loads((tmp_path / "my-set" / "manifest.json").read_text())
    assert "friction" not in json.dumps(man)
    m = VehicleModel.from_json(tmp_path / "m.json")
    assert "suspension_friction" in m.effect_names


# ----------------------------------------------------------------------------- errors (exit 2, one line)
@pytest.mark.parametrize("argv, words", [
    (["compare", "seed:trailer", "--with", "no_such_effect"], "--with no_such_effect: unknown effect"),
    (["compare", "seed:trailer", "--with", "suspension_friction:friction_lb=abc"], "with finite numbers"),
    (["compare", "seed:trailer", "--with", "suspension_friction:friction_lb"],
     "unknown effect 'suspension_friction:friction_lb'"),
    (["compare", "seed:trailer", "--with", "suspension_friction:friction=3"], "unknown parameter 'friction'"),
    (["compare", "seed:trailer", "--with", "suspension_friction:friction_lb=-3"], "outside its bounds"),
    (["compare", "seed:trailer", "--param", "k_tyre=900"], "--param k_tyre=900: unknown parameter 'k_tyre'"),
    (["compare", "seed:trailer", "--param", "k_tire"], "--param k_tire: expected NAME=VALUE"),
    (["compare", "seed:trailer", "--param", "suspension_friction.friction_lb=3"], "--param suspension_friction"),
    (["compare", "seed:nothing"], "SET: unknown named set 'seed:nothing'; named sets: seed:trailer, seed:truck"),
    (["simulate", "--C", "0.000014", "--speed", "3", "--with", "tire_envelopment:length_in=6"],
     "--with tire_envelopment: simulate cannot realize"),
    (["simulate", "--C", "0.000014", "--speed", "3", "--with", "warp_drive"], "--with warp_drive: unknown effect"),
])
def test_bad_arguments_are_one_named_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err


def test_model_file_that_is_not_a_model(tmp_path, capsys):
    bad = tmp_path / "vehicle.json"
    bad.write_text(json.dumps({"name": "car", "bodies": []}))
    assert main(["compare", "seed:trailer", "--model", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"linveh compare: error: --model: {bad}") and len(err.splitlines()) == 1, err
    (tmp_path / "broken.json").write_text("{not json")
    assert main(["compare", "seed:trailer", "--model", str(tmp_path / "broken.json")]) == 2
    assert "invalid JSON" in capsys.readouterr().err
    assert main(["compare", "seed:trailer", "--model", str(tmp_path / "absent.json")]) == 2
    assert "file not found" in capsys.readouterr().err


def test_model_of_another_vehicle(tmp_path, capsys):
    VehicleModel("truck").to_json(tmp_path / "truck.json")
    assert main(["compare", "seed:trailer", "--model", str(tmp_path / "truck.json")]) == 2
    assert "a model of the truck; the set seed:trailer is of the trailer" in capsys.readouterr().err


def test_simulate_lists_what_it_realizes(capsys):
    assert main(["simulate", "--C", "0.000014", "--speed", "3", "--with", "sensor_lowpass"]) == 2
    err = capsys.readouterr().err
    for name in ("suspension_friction", "bump_stop", "soil_compliance", "parameter:<name>"):
        assert name in err
    assert "tire_envelopment," not in err


# ----------------------------------------------------------------------------- compare on a named set
def test_compare_named_set_words_table_report_json(tmp_path, capsys):
    from linveh.workbench import compare
    rep, js = tmp_path / "rep", tmp_path / "c.json"
    assert main(["compare", "seed:trailer", "--with", "tire_envelopment:length_in=5", "--report", str(rep),
                 "--json", str(js)]) == 0
    out = capsys.readouterr().out
    c = compare(load_measurements("seed:trailer"), VehicleModel("trailer").with_effect("tire_envelopment",
                                                                                         length_in=5.0))
    assert f"overall discrepancy D = {c.overall:.2f} dB ({len(c.cells)} cells" in out
    assert "where the model fails:" in out
    # every channel's row: D = RMS of its cells' errors, the sign in words
    for ch in ("bounce", "pitch", "wheel"):
        e = [x["error_db"] for x in c.cells if x["channel"] == ch]
        d = (sum(v * v for v in e) / len(e)) ** 0.5
        m = sum(e) / len(e)
        words = f"measured {abs(m):.2f} dB {'above' if m > 0 else 'below'} the model"
        assert re.search(rf"table_C1\s+{ch}\s+{len(e)}\s+{d:.2f}\s+{re.escape(words)}", out), (ch, out)
    assert {p.name for p in rep.iterdir()} >= {"error_map.png", "error_map.csv", "compare.md", ".linveh-compare.json"}
    assert (rep / "error_map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len((rep / "error_map.csv").read_text().splitlines()) == len(c.cells) + 1
    d = json.loads(js.read_text())
    assert d["overall_db"] == pytest.approx(c.overall, abs=1e-4)
    assert VehicleModel.from_json  # the JSON's model is the model file format
    assert d["model"]["effects"] == [{"name": "tire_envelopment", "values": {"length_in": 5.0}}]
    # a second run replaces its own files; a folder it did not write is refused without --force
    assert main(["compare", "seed:trailer", "--report", str(rep), "--json", str(js), "--force"]) == 0
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    capsys.readouterr()
    assert main(["compare", "seed:trailer", "--report", str(other)]) == 2
    assert (other / "notes.txt").read_text() == "mine"


def test_param_changes_the_vehicle_parameter(capsys):
    from linveh import models
    from linveh.workbench import compare
    assert main(["compare", "seed:truck", "--param", "k_tire=3000"]) == 0
    out = capsys.readouterr().out
    ps = models.default_params("truck").replace(k_tire=3000.0)
    c = compare(load_measurements("seed:truck"), VehicleModel("truck", ps))
    assert f"overall discrepancy D = {c.overall:.2f} dB" in out
    assert "against the truck model (no effects) with k_tire=3000" in out


def test_named_sets_in_the_api():
    import linveh
    from linveh.io import seed_measurements
    a, b = load_measurements("seed:truck"), seed_measurements("truck")
    assert a.vehicle == b.vehicle and [r.id for r in a.runs] == [r.id for r in b.runs]
    assert a.runs[0].data.rows == b.runs[0].data.rows
    with pytest.raises(ValueError, match="unknown named set 'seed:bus'"):
        linveh.diagnose("seed:bus")


def test_repr_and_print_are_summaries():
    from linveh.workbench import compare
    c = compare(load_measurements("seed:trailer"), VehicleModel("trailer"))
    assert str(c) == c.summary() and len(str(c)) < 1000
    assert repr(c).startswith("<Comparison trailer vs VehicleModel('trailer'): overall discrepancy")
    assert "\n" not in repr(c) and len(repr(c.error_map())) < 300


# ----------------------------------------------------------------------------- diagnose --save-model
def test_diagnose_save_model_reads_back_and_compares(tmp_path, capsys):
    import linveh
    out = tmp_path / "m.json"
    assert main(["diagnose", "seed:trailer", "--save-model", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.startswith("Diagnosis of seed:trailer (trailer,")
    d = linveh.diagnose("seed:trailer", progress=False)
    m = VehicleModel.from_json(out)
    assert m.effect_names == d.final_model.effect_names
    assert m.parameters.values() == pytest.approx(d.final_model.parameters.values(), rel=1e-9)
    assert f"final model written: {out} (the trailer model + " in text
    # compare --model gives the final model's D (a rms set: no time-domain correction)
    assert main(["compare", "seed:trailer", "--model", str(out)]) == 0
    assert f"overall discrepancy D = {d.final_comparison.overall:.2f} dB" in capsys.readouterr().out
    # an existing file is refused before the diagnosis runs, without --force
    assert main(["diagnose", "seed:trailer", "--save-model", str(out)]) == 2
    assert "--save-model" in capsys.readouterr().err


# ----------------------------------------------------------------------------- simulate --with
def test_simulate_with_is_the_nonlinear_run_with_that_element(tmp_path, capsys):
    import linveh
    from linveh import models
    args = ["simulate", "--C", "0.000232", "--speed", "3", "--duration", "6", "--discard", "1", "--seed", "4",
            "--generator", "spectral", "--json"]
    assert main(args + ["--with", "suspension_friction:friction_lb=120", "--with", "parameter:k_tire:value=1190",
                        "--into", str(tmp_path / "s"), "--surface", "soft"]) == 0
    got = json.loads(capsys.readouterr().out)
    ps = models.default_params("trailer").replace(k_tire=1190.0)
    ref = linveh.simulate("trailer", 3.0, 0.000232, duration_s=6, discard_s=1, seed=4, generator="spectral",
                          params=ps, susp_friction_lb=120.0).rms()
    plain_run = linveh.simulate("trailer", 3.0, 0.000232, duration_s=6, discard_s=1, seed=4,
                                generator="spectral").rms()
    for ch, v in ref.items():
        assert got["rms"][ch] == pytest.approx(v, rel=1e-3)          # printed to 4 significant digits
    assert abs(ref["bounce"] / plain_run["bounce"] - 1) > 0.01          # the hidden effects change the response
    assert got["hidden_effects"] == "suspension_friction(friction_lb=120) + parameter:k_tire(value=1190)"
    man = (tmp_path / "s" / "manifest.json").read_text()
    assert "friction" not in man and "1190" not in man
