"""VehicleModel.to_json / from_json: the same model, the same predictions; named errors on bad files."""

import json

import numpy as np
import pytest

from linveh import models
from linveh.io import Surface
from linveh.workbench import VehicleModel
from linveh.workbench.model_json import ModelFileError


def _model():
    params = models.default_params("truck").replace(m_body=models.default_params("truck").value("m_body") * 1.1)
    return (VehicleModel("truck", params)
            .with_effect("tire_envelopment", length_in=9.0)
            .with_effect("lane_coherence", gamma=0.4)
            .with_effect("parameter:I_roll")
            .with_effect("channel_gain:roll"))


def test_round_trip_identical_predictions(tmp_path):
    m = _model()
    p = m.to_json(tmp_path / "m.json")
    back = VehicleModel.from_json(p)
    assert repr(back) == repr(m) and back.effect_names == m.effect_names
    assert back.vehicle_params == m.vehicle_params
    hard, soft = Surface("hard", C_ft=1.4e-5), Surface("soft", C_ft=2.32e-4, soil="seed")
    for surface, speed in ((hard, 10.0), (soft, 5.0)):
        a, b = m.predict_rms(surface, speed), back.predict_rms(surface, speed)
        assert a == b
    f = np.linspace(0.5, 20, 50)
    pa, pb = m.predict_psd(hard, 10.0, f), back.predict_psd(hard, 10.0, f)
    for ch in pa:
        np.testing.assert_array_equal(np.asarray(pa[ch]), np.asarray(pb[ch]))
    with pytest.raises(FileExistsError, match="exists"):
        m.to_json(p)
    # the seed's parameters are stored as null
    q = VehicleModel("trailer").with_effect("suspension_friction").to_json(tmp_path / "t.json")
    assert json.loads(q.read_text())["params"] is None


@pytest.mark.parametrize("edit,match", [
    (lambda d: d.update(version=7), "version: this linveh reads version 1"),
    (lambda d: d.update(format="x"), "format: expected 'linveh.VehicleModel'"),
    (lambda d: d.update(colour="red"), r"unknown key\(s\) \['colour'\]"),
    (lambda d: d["effects"].append({"name": "no_such", "values": {}}), r"effects\[4\] \('no_such'\).*unknown effect"),
    (lambda d: d["effects"][0]["values"].update(length_in="long"), r"effects\[0\] \('tire_envelopment'\)"),
    (lambda d: d.update(vehicle="bus"), "vehicle: expected a shipped vehicle .*got 'bus'"),
    (lambda d: d["params"]["parameters"][0].pop("value"), r"params: parameters\[0\] needs"),
])
def test_bad_files_named_errors(tmp_path, edit, match):
    p = _model().to_json(tmp_path / "m.json")
    d = json.loads(p.read_text())
    edit(d)
    p.write_text(json.dumps(d))
    with pytest.raises(ModelFileError, match=match):
        VehicleModel.from_json(p)


def test_not_json_and_missing(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(ModelFileError, match="bad.json: invalid JSON"):
        VehicleModel.from_json(p)
    with pytest.raises(ModelFileError, match="file not found"):
        VehicleModel.from_json(tmp_path / "none.json")
