"""The command line on OpenCRG roads: ``linveh road``, ``--road FILE.crg`` on predict and simulate."""
import json
from pathlib import Path

import pytest

from linveh.cli import main, plain
from linveh.frequency import predict_rms
from linveh.terrain import belgian_block, iri, iso8608_fit

BB = str(Path(__file__).resolve().parents[1] / "linveh" / "data" / "opencrg" / "belgian_block.crg")
DAMAGED = str(Path(__file__).parent / "data" / "opencrg" / "belgian_block_damaged.crg")


def test_road_command_on_the_truck_tracks(capsys):
    assert main(["road", BB, "--vehicle", "truck", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    tr = {t["track"]: t for t in out["tracks"]}
    assert set(tr) == {"left", "right"} and tr["left"]["offset_m"] == pytest.approx(0.7874)
    road = belgian_block()
    left = road.profile(0.7874, lane="left")
    assert tr["left"]["iri_m_km"] == float(f"{iri(left, periodic=True).m_km:.4g}") and tr["left"]["iri_periodic"]
    fit = iso8608_fit(left)
    assert tr["left"]["iso8608"]["iso_class"] == fit.iso_class
    assert tr["left"]["iso8608"]["Gd_n0_m3"] == float(f"{fit.Gd_n0_m3:.4g}")
    assert "mean radius 28.78 m to the right" in out["header"]
    assert main(["road", BB, "--offsets=-0.79,0,0.79"]) == 0
    text = capsys.readouterr().out
    for v in ("-0.7900", "+0.0000", "+0.7900"):
        assert v in text
    assert "IRI (m/km)" in text and "Gd(n0)" in text and "extrapolates" in text


def test_road_command_on_a_seed_trace(capsys):
    assert main(["road", "soft:center"]) == 0
    text = capsys.readouterr().out
    from linveh.terrain import seed_profile
    assert plain(iri(seed_profile("soft", "center")).m_km) in text and "*" not in text.split("\n")[2]


def test_road_command_errors(capsys):
    assert main(["road", DAMAGED]) == 2
    err = capsys.readouterr().err
    assert "binary road data block is cut" in err and err.count("\n") == 1
    assert main(["road", BB, "--offsets=2.5"]) == 2
    assert "outside the surface" in capsys.readouterr().err
    assert main(["road", BB, "--offsets=a,b"]) == 2
    assert "--offsets: expected comma-separated offsets" in capsys.readouterr().err
    assert main(["road", BB, "--vehicle", "truck", "--road-offset-m", "1.2"]) == 2
    assert "--road-offset-m:" in capsys.readouterr().err
    assert main(["road", "soft:center", "--road-offset-m", "0.2"]) == 2
    assert "apply to an OpenCRG file" in capsys.readouterr().err


def test_predict_on_a_crg_road_equals_the_api(capsys):
    assert main(["predict", "--vehicle", "truck", "--road", BB, "--speed", "5", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    want = predict_rms(belgian_block().profiles("truck"), 5.0, vehicle="truck")
    assert got == {k: float(f"{v:.4g}") for k, v in want.items()}
    assert main(["predict", "--vehicle", "truck", "--road", BB, "--speed", "5", "--road-offset-m", "0.3"]) == 0
    text = capsys.readouterr().out
    assert "left v = +1.0874 m, right v = -0.4874 m" in text and "centreline +0.3 m" in text
    assert main(["predict", "--vehicle", "truck", "--road", BB, "--C", "1e-4", "--speed", "5"]) == 2
    assert "exactly one of --C" in capsys.readouterr().err
    assert main(["predict", "--vehicle", "truck", "--road", BB, "--speed", "5", "--coherence", "0.5"]) == 2
    assert "--coherence does not apply" in capsys.readouterr().err
    assert main(["predict", "--vehicle", "truck_trailer", "--road", BB, "--speed", "5"]) == 2
    assert "takes one track or a left/right pair" in capsys.readouterr().err
    assert main(["predict", "--road", BB, "--speed", "5"]) == 0                       # the trailer: one track
    assert "center v = +0.0000 m) (its own spectrum)" in capsys.readouterr().out
    assert main(["predict", "--C", "1e-4", "--speed", "5", "--road-offset-m", "0.3"]) == 2
    assert "--road-offset-m applies to --road" in capsys.readouterr().err


def test_simulate_on_a_crg_road(capsys):
    args = ["simulate", "--vehicle", "truck", "--road", BB, "--speed", "2", "--duration", "12", "--discard", "2"]
    assert main(args) == 2                                      # 10 m at 2 mph is 11 s: too short
    err = capsys.readouterr().err
    assert "pass --road-repeat 2 (or more)" in err
    assert main(args + ["--road-repeat", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert "OpenCRG road" in out["surface"] and "repeated 3 times" in out["surface"]
    assert set(out["rms"]) == {"bounce", "pitch", "roll"} and all(v > 0 for v in out["rms"].values())


def test_help_shows_the_road_options(capsys):
    for cmd in ("predict", "simulate", "road"):
        assert main([cmd, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        assert "--road-offset-m M" in text and "left positive" in text and "(default: 0.0)" in text
    assert main(["road", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--offsets=-0.79,0,0.79" in text and "FILE.crg|SURFACE:LANE" in text
