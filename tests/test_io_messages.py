"""Messages and limits of the measurement-set reader that the hostile-input tests do not pin down:
which cell is too long, the ride time column's range, the vehicle a shake error names, and
MeasurementError's location fields."""

import pytest

from linveh.io import MeasurementError, load_measurements
from linveh.io.csvread import MAX_CELL_CHARS, read_bytes, read_table, text_cell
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


def test_a_shake_error_names_the_vehicle_and_the_file_as_given(tmp_path, monkeypatch):
    _set_cell(_make(tmp_path), "shake.csv", 3, 4, "roll")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(MeasurementError) as ei:
        load_measurements("set")                                  # a relative folder: named as given
    assert str(ei.value).startswith("set/shake.csv, row 3"), str(ei.value)
    msg = _err(tmp_path / "set")
    assert "shake.csv, row 3, column channel: 'roll' is not a channel of the trailer; expected one of bounce, " \
           "pitch, wheel" in msg, msg


def test_a_valid_set_loads(tmp_path):
    ms = load_measurements(_make(tmp_path))
    assert [r.id for r in ms.runs] == ["ride-3", "psd-6", "lab", "field"]


def test_read_bytes_reads_up_to_its_limit_and_never_blocks(tmp_path):
    import os
    p = tmp_path / "f.csv"
    p.write_bytes(b"x" * 1000)
    assert read_bytes(p, "f.csv", max_bytes=1000) == b"x" * 1000           # exactly the limit: every byte
    with pytest.raises(MeasurementError, match=r"^f.csv: 1000 bytes; expected at most 999 bytes"):
        read_bytes(p, "f.csv", max_bytes=999)
    with pytest.raises(MeasurementError, match=r"^gone.csv: file not found$"):
        read_bytes(tmp_path / "gone.csv", "gone.csv")
    if hasattr(os, "mkfifo"):                    # opened without blocking (no writer), refused unread
        os.mkfifo(tmp_path / "fifo.csv")
        with pytest.raises(MeasurementError, match=r"^fifo.csv: not a regular file"):
            read_bytes(tmp_path / "fifo.csv", "fifo.csv")


def test_a_wrong_first_column_names_the_file(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("bounce_g,t_s\n1,2\n")
    with pytest.raises(MeasurementError, match=r"^r.csv, row 1 \(header\), column bounce_g: the first column must "
                                               r"be t_s, got 'bounce_g'"):
        read_table(p, required=["t_s", "bounce_g"], first="t_s", label="r.csv")


@pytest.mark.parametrize("edit, expected", [
    (lambda m: m.__setitem__("surfaces", [1]),
     "manifest.json, top level, key 'surfaces': expected an object of surfaces (may be empty), got a list"),
    (lambda m: m["surfaces"].__setitem__("hard", {"notes": "x"}),
     "manifest.json, surfaces.hard, key 'roughness_C_ft/profile_csv/crg': a surface needs exactly one of "
     "roughness_C_ft, profile_csv or crg, got none"),
    (lambda m: m["runs"][2].__setitem__("surface", "hard"),
     "manifest.json, runs[2] (id 'lab'), key 'surface': a shake run takes no surface"),
    (lambda m: m["runs"][3].__setitem__("surface", "hard"),
     "manifest.json, runs[3] (id 'field'), key 'surface': a rms run takes no surface (the rms CSV names surface "
     "and speed per row)"),
    (lambda m: m["runs"][0].__setitem__("id", "x" * 101),
     "manifest.json, runs[0], key 'id': 101 characters; expected a run id of at most 100"),
    (lambda m: m["runs"][0].__setitem__("id", "ride\x073"),
     "manifest.json, runs[0] (id 'ride\\x073'), key 'id': control character U+0007; expected a run id without "
     "control characters"),
])
def test_manifest_errors_word_for_word(tmp_path, edit, expected):
    msg = _err(_make(tmp_path, edit=edit))
    assert msg.endswith(expected) and msg[:-len(expected)] == f"{tmp_path / 'set'}/", msg


def test_file_names_up_to_the_path_limit():
    from linveh.io.manifest import MAX_PATH_CHARS, relative_name_problem
    assert relative_name_problem("a" * MAX_PATH_CHARS) is None
    assert relative_name_problem("a" * (MAX_PATH_CHARS + 1)) == f"{MAX_PATH_CHARS + 1} characters; expected a " \
                                                               f"file name of at most {MAX_PATH_CHARS}"
