"""Messages and limits of the measurement-set reader that the hostile-input tests do not pin down:
which cell is too long, the ride time column's range, the vehicle a shake error names, and
MeasurementError's location fields."""

import pytest

from linveh.io import MeasurementError, load_measurements
from linveh.io.csvread import MAX_CELL_CHARS, read_table, text_cell
from test_io_hostile import _err, _make, _set_cell


def test_a_too_long_cell_is_named_by_its_position(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("a,b,c\n1,2,3\n4," + "5" * (MAX_CELL_CHARS + 1) + ",6\n")
    with pytest.raises(MeasurementError, match=rf"t.csv, row 3: cell 2 has {MAX_CELL_CHARS + 1} characters; "
                                               rf"expected at most {MAX_CELL_CHARS}"):
        read_table(p, required=["a", "b", "c"], label="t.csv")


def test_text_cell_messages_say_what_was_expected():
    with pytest.raises(MeasurementError, match="^f.csv, row 3, column surface: empty cell; expected text$") as ei:
        text_cell("  ", "f.csv", 3, "surface")
    assert (ei.value.file, ei.value.row, ei.value.column) == ("f.csv", 3, "surface")
    with pytest.raises(MeasurementError, match="empty cell; expected a surface name"):
        text_cell("", "f.csv", 3, "surface", what="a surface name")
    assert text_cell(" hard ", "f.csv", 3, "surface", choices=("hard",)) == "hard"
    err = MeasurementError("something")
    assert err.file is None and err.row is None and str(err) == "something"


def test_ride_time_outside_its_range_is_refused_by_the_limit(tmp_path):
    msg = _err(_set_cell(_make(tmp_path), "ride.csv", 5, 0, "2e10"))
    assert "ride.csv, row 5, column t_s: '2e10': outside the accepted range" in msg


def test_a_shake_error_names_the_vehicle(tmp_path):
    msg = _err(_set_cell(_make(tmp_path), "shake.csv", 3, 4, "roll"))
    assert "shake.csv, row 3, column channel: 'roll' is not a channel of the trailer; expected one of bounce, " \
           "pitch, wheel" in msg, msg


def test_a_valid_set_loads(tmp_path):
    ms = load_measurements(_make(tmp_path))
    assert [r.id for r in ms.runs] == ["ride-3", "psd-6", "lab", "field"]
