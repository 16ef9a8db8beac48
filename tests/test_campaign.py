"""linveh.diagnose_many and the campaign summary."""
import json

import pytest

import linveh
from linveh.study import Campaign, diagnose_many, summarize


def _d(selected, params, heldout=1.0, vehicle="trailer"):
    return {"vehicle": vehicle, "selected": list(selected), "final_params": dict(params),
            "final_heldout_error": heldout, "baseline_error": 3.0, "final_error": heldout}


def test_summary_counts_spreads_and_finds_the_disagreeing_sets():
    diags = {f"s{i}": _d(["suspension_friction"], {"suspension_friction.friction_lb": v}, 0.5 + 0.01 * i)
             for i, v in enumerate([40.0, 41.0, 39.0, 40.5, 39.5, 40.2])}
    diags["odd_value"] = _d(["suspension_friction"], {"suspension_friction.friction_lb": 90.0}, 0.52)
    diags["odd_choice"] = _d(["tire_envelopment"], {"tire_envelopment.length_in": 8.0}, 0.51)
    diags["bad_fit"] = _d(["suspension_friction"], {"suspension_friction.friction_lb": 40.1}, 4.0)
    sm = summarize(diags)
    assert sm["n_sets"] == 9 and sm["vehicles"] == {"trailer": 9}
    assert sm["selection"] == {"suspension_friction": 8, "tire_envelopment": 1}
    assert sm["modal_selection"] == "suspension_friction"
    fr = sm["parameters"]["suspension_friction.friction_lb"]
    vals = [40.0, 41.0, 39.0, 40.5, 39.5, 40.2, 90.0, 40.1]
    assert fr["n"] == 8 and fr["median"] == pytest.approx(40.15) and fr["max"] == 90.0
    assert fr["mean"] == pytest.approx(sum(vals) / 8)
    lo, hi = fr["mean_ci_95"]
    assert lo < fr["mean"] < hi and hi - lo == pytest.approx(2 * 2.3646 * fr["std"] / 8 ** 0.5, rel=1e-3)
    assert sm["parameters"]["tire_envelopment.length_in"]["n"] == 1
    dis = sm["disagreeing"]
    assert set(dis) == {"odd_value", "odd_choice", "bad_fit"}
    assert "friction_lb = 90" in dis["odd_value"][0]
    assert "selects tire_envelopment" in dis["odd_choice"][0]
    assert "held-out error 4.000 dB" in dis["bad_fit"][0]


def test_summary_of_agreeing_sets_flags_none():
    diags = {f"s{i}": _d([], {}, 0.3 + 0.01 * i) for i in range(4)}
    sm = summarize(diags)
    assert sm["combinations"] == {"none": 4} and sm["disagreeing"] == {} and sm["parameters"] == {}


def _fake_set(path, vehicle="trailer"):
    path.mkdir()
    (path / "manifest.json").write_text(json.dumps({"vehicle": vehicle}))
    return path


def test_diagnose_many_records_failures_and_reports(tmp_path, monkeypatch, capsys):
    sets = [_fake_set(tmp_path / n) for n in ("a", "b", "broken")]

    class _Diag:
        def __init__(self, d):
            self._d = d

        def to_dict(self):
            return self._d

    def fake(path, candidates=None, progress=True):
        if path.endswith("broken"):
            raise ValueError(f"{path}/manifest.json: key 'runs': expected a list of runs")
        return _Diag(_d(["input_scale"], {"input_scale.C_scale": 1.5 if path.endswith("a") else 1.52}))

    monkeypatch.setattr(linveh, "diagnose", fake)
    camp = diagnose_many(sets, client="serial")
    assert isinstance(camp, Campaign) and set(camp.diagnoses) == {str(sets[0]), str(sets[1])}
    assert camp.errors == {str(sets[2]): f"ValueError: {sets[2]}/manifest.json: key 'runs': expected a list of runs"}
    text = camp.report()
    assert "3 sets, 2 diagnosed, 1 failed" in text and "input_scale" in text and "failed sets:" in text
    df = camp.to_frame()
    assert len(df) == 3 and set(df.error) == {"", camp.errors[str(sets[2])]}
    from linveh.cli import main
    out = tmp_path / "c.json"
    assert main(["campaign", *map(str, sets), "--serial", "--json", str(out)]) == 0
    cap = capsys.readouterr()
    assert "selected hypotheses" in cap.out and "3/3 sets" in cap.err
    assert json.loads(out.read_text())["summary"]["selection"] == {"input_scale": 2}
    with pytest.raises(FileNotFoundError, match="no manifest.json"):
        diagnose_many([tmp_path / "nowhere"], client="serial")
    with pytest.raises(ValueError, match="each set once"):
        diagnose_many([sets[0], sets[0]], client="serial")


@pytest.mark.slow
def test_diagnose_many_on_real_sets(tmp_path):
    from linveh.workbench.synthetic import make_set
    runs = [{"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]}]
    dirs = []
    for i, scale in enumerate((1.5, 1.6)):
        make_set("trailer", "input_scale", params={"C_scale": scale}, runs=runs, seed=i, duration_s=20,
                 path=tmp_path / f"set{i}")
        dirs.append(tmp_path / f"set{i}")
    camp = diagnose_many(dirs, client="serial", candidates=["input_scale"])
    assert camp.errors == {}
    assert camp.summary["selection"] == {"input_scale": 2}
    ref = linveh.diagnose(dirs[1], candidates=["input_scale"], progress=False).to_dict()
    got = camp.diagnoses[str(dirs[1])]
    assert got["final_params"] == ref["final_params"] and got["selected"] == ref["selected"]
    st = camp.summary["parameters"]["input_scale.C_scale"]
    assert st["n"] == 2 and st["min"] < st["max"]
