"""``.to_frame()`` on tabular results (pandas when installed, a numpy structured array otherwise)."""

import numpy as np
import pytest

from linveh._frame import have_pandas, to_frame
from linveh.frequency import predict_psd, predict_rms
from linveh.models import modal_table


@pytest.mark.parametrize("use_pandas", [False] + ([True] if have_pandas() else []))
def test_to_frame_helper_both_forms(use_pandas):
    t = to_frame([dict(run="a", rms=1.5, ok=True), dict(run="b", rms=None, ok=False)], pandas=use_pandas)
    assert list(t["run"]) == ["a", "b"]
    assert t["rms"][0] == 1.5 and np.isnan(float(t["rms"][1]))
    if not use_pandas:
        assert t.dtype.names == ("run", "rms", "ok") and t["ok"].dtype == bool
    with pytest.raises(ValueError, match="row 1 has keys"):
        to_frame([dict(a=1), dict(a=2, b=3)], pandas=use_pandas)
    with pytest.raises(ValueError, match="columns of different lengths"):
        to_frame(dict(a=[1, 2], b=[1]), pandas=use_pandas)


def test_result_frames():
    speeds = np.array([5.0, 10.0, 20.0])
    r = predict_rms(1.4e-5, speeds, "truck")
    assert isinstance(r, dict) and set(r) == {"bounce", "pitch", "roll"}
    fr = r.to_frame()
    np.testing.assert_allclose(np.asarray(fr["speed_mph"], float), speeds)
    np.testing.assert_allclose(np.asarray(fr["roll_rms_rad_s2"], float), r["roll"])
    p = predict_psd(1.4e-5, 10.0)
    fp = p.to_frame()
    np.testing.assert_allclose(np.asarray(fp["wheel_g2_hz"], float), p.psd["wheel"])
    mt = modal_table("truck")
    fm = mt.to_frame()
    assert list(fm["mode"]) == [row.mode for row in mt.rows]
    np.testing.assert_allclose(np.asarray(fm["damped_hz"], float), [row.damped_hz for row in mt.rows])
