"""Parameter and ParameterSet: values, bounds, copies with changes, JSON round trip, errors."""
import json
import math

import pytest

from linveh.params import Parameter, ParameterSet


def _ps():
    return ParameterSet([Parameter("k", 915.0, "lb/in", "Table D-3", min=0.0),
                         Parameter("c", 0.9, "lb*s/in", "Table D-3", min=0.0, max=10.0, vary=True)],
                        name="demo")


def test_replace_returns_changed_copy():
    ps = _ps()
    ps2 = ps.replace(k=1000.0)
    assert ps2.value("k") == 1000.0 and ps.value("k") == 915.0
    assert ps2["k"].source == "user" and ps2["k"].unit == "lb/in"
    assert ps2.v.c == 0.9


def test_replace_unknown_name_and_out_of_bounds():
    with pytest.raises(ValueError, match="unknown parameter 'kk'"):
        _ps().replace(kk=1.0)
    with pytest.raises(ValueError, match="outside its bounds"):
        _ps().replace(c=20.0)
    with pytest.raises(ValueError, match="must be finite"):
        Parameter("x", math.nan)


def test_json_round_trip(tmp_path):
    ps = _ps()
    path = ps.to_json(tmp_path / "p.json")
    back = ParameterSet.from_json(path)
    assert back == ps
    assert math.isinf(back["k"].max)
    with pytest.raises(FileExistsError):
        ps.to_json(path)
    ps.replace(k=1.0).to_json(path, overwrite=True)
    assert ParameterSet.from_json(path).value("k") == 1.0


def test_json_errors_name_the_file_and_entry(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"parameters": [{"name": "k"}]}))
    with pytest.raises(ValueError, match=r"bad\.json: parameters\[0\]"):
        ParameterSet.from_json(bad)
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not valid JSON"):
        ParameterSet.from_json(bad)


def test_duplicate_names_rejected():
    with pytest.raises(ValueError, match="duplicate"):
        ParameterSet([Parameter("k", 1.0), Parameter("k", 2.0)])
