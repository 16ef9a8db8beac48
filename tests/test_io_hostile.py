"""Hostile measurement sets (issue 11): every loader case of the issue gives a named error or a correct result.

Paths confined to the set folder (an outside file is never opened, never echoed), stated size
limits, one error type (``MeasurementError`` naming file, row/column or JSON key), strict numbers,
UTF-8 with or without BOM, CRLF, repeated rows refused in every kind of file, physical ranges.
"""

import json
import os
import random
import sys

import numpy as np
import pytest

from _fuzz_msets import base_set
from linveh.io import MeasurementError, load_measurements, seed_measurements
from linveh import csvread
from linveh.io import manifest as M
from linveh.shake.result import ShakeResult
from linveh.terrain.profile import parse_profile_csv

SECRET = "SECRET-FIRST-LINE,never-echo"


def _make(tmp_path, vehicle="trailer", edit=None, files=None, raw=None):
    """A valid set in tmp_path/set (see tests/_fuzz_msets.base_set), edited; an outside secret next to it."""
    folder = tmp_path / "set"
    (folder / "profiles").mkdir(parents=True, exist_ok=True)
    (tmp_path / "outside").mkdir(exist_ok=True)
    (tmp_path / "outside" / "secret.csv").write_text(SECRET + "\n1,2\n")
    man, texts = base_set(folder, vehicle, random.Random(0))
    if edit is not None:
        man = edit(man) or man
    texts.update(files or {})
    for name, text in texts.items():
        p = folder / name
        p.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    (folder / "manifest.json").write_bytes(raw if raw is not None else json.dumps(man, indent=1).encode())
    return folder


def _err(folder):
    with pytest.raises(MeasurementError) as ei:
        load_measurements(folder)
    msg = str(ei.value)
    assert SECRET not in msg and "np.float64" not in msg
    return msg


def _set_cell(folder, name, line, cell, text):
    """Replace cell ``cell`` (0-based) of file row ``line`` (1 = header) of ``folder/name``."""
    p = folder / name
    lines = p.read_text().split("\n")
    cells = lines[line - 1].split(",")
    cells[cell] = text
    lines[line - 1] = ",".join(cells)
    p.write_text("\n".join(lines))
    return folder


def _set_run(i, key, value):
    def edit(man):
        man["runs"][i][key] = value
    return edit


class _Opens:
    """Record the files opened (audit event "open") while active."""

    paths = None

    def __init__(self):
        if not getattr(_Opens, "_hooked", False):
            sys.addaudithook(lambda ev, args: _Opens.paths.append(args[0]) if ev == "open"
                             and _Opens.paths is not None and not isinstance(args[0], int) else None)
            _Opens._hooked = True

    def __enter__(self):
        _Opens.paths = []
        return self

    def __exit__(self, *exc):
        self.opened = [os.fsdecode(p) for p in _Opens.paths]
        _Opens.paths = None


# ----------------------------------------------------------------------------- paths
@pytest.mark.parametrize("name, why", [
    ("../outside/secret.csv", "'..'"),
    ("sub/../../outside/secret.csv", "'..'"),
    ("{abs}", "absolute path"),
    ("/etc/passwd", "absolute path"),
    ("C:\\data\\x.csv", "backslash"),
    ("..\\outside\\secret.csv", "backslash"),
    ("a" * 300, "at most 255"),
    ("d/" + "é" * 130 + ".csv", "255 bytes"),
    ("x\x00y.csv", "control character"),
])
@pytest.mark.parametrize("key", ["csv", "profile_csv"])
def test_paths_leaving_the_folder_are_refused_by_key(tmp_path, name, why, key):
    secret = tmp_path / "outside" / "secret.csv"
    name = name.replace("{abs}", str(secret))

    def edit(man):
        if key == "csv":
            man["runs"][3]["csv"] = name
        else:
            man["surfaces"]["course"]["profile_csv"] = name
    folder = _make(tmp_path, edit=edit)
    with _Opens() as rec:
        msg = _err(folder)
    assert f"key '{key}'" in msg and why in msg and "manifest.json" in msg
    assert not any("outside" in p for p in rec.opened)


@pytest.mark.parametrize("link", ["file", "dir", "loop"])
def test_symlinks_leaving_the_folder_are_refused_and_not_opened(tmp_path, link):
    folder = _make(tmp_path)
    target = {"file": tmp_path / "outside" / "secret.csv", "dir": tmp_path / "outside"}.get(link)
    if link == "dir":
        (folder / "data").symlink_to(target, target_is_directory=True)
        name = "data/secret.csv"
    elif link == "file":
        (folder / "rms.csv").unlink()
        (folder / "rms.csv").symlink_to(target)
        name = "rms.csv"
    else:
        (folder / "loop.csv").symlink_to(folder / "loop.csv")
        name = "loop.csv"
    m = json.loads((folder / "manifest.json").read_text())
    m["runs"][3]["csv"] = name
    (folder / "manifest.json").write_text(json.dumps(m))
    with _Opens() as rec:
        msg = _err(folder)
    assert not any("outside" in p for p in rec.opened)
    if link == "loop":
        assert "loop.csv" in msg and "cannot be read" in msg
    else:
        assert "key 'csv'" in msg and "symbolic link" in msg


def test_manifest_link_leaving_the_folder(tmp_path):
    folder = _make(tmp_path)
    (tmp_path / "outside" / "manifest.json").write_text((folder / "manifest.json").read_text())
    (folder / "manifest.json").unlink()
    (folder / "manifest.json").symlink_to(tmp_path / "outside" / "manifest.json")
    msg = _err(folder)
    assert "manifest.json" in msg and "symbolic link leaving the set folder" in msg


def test_link_inside_the_folder_is_followed(tmp_path):
    folder = _make(tmp_path)
    (folder / "same.csv").symlink_to(folder / "rms.csv")
    m = json.loads((folder / "manifest.json").read_text())
    m["runs"][3]["csv"] = "same.csv"
    (folder / "manifest.json").write_text(json.dumps(m))
    assert load_measurements(folder).run("field").data.rows[0] == ("hard", 3.0, "bounce", 0.04)


@pytest.mark.parametrize("kind", ["fifo", "dir"])
def test_not_a_regular_file(tmp_path, kind):
    folder = _make(tmp_path)
    (folder / "rms.csv").unlink()
    os.mkfifo(folder / "rms.csv") if kind == "fifo" else (folder / "rms.csv").mkdir()
    msg = _err(folder)                                   # a FIFO is never opened for reading: no hang
    assert "rms.csv" in msg and "not a regular file" in msg


def test_unusable_path_argument(tmp_path):
    with pytest.raises(MeasurementError, match="cannot be accessed|not a folder"):
        load_measurements(tmp_path / ("n" * 5000))
    with pytest.raises(MeasurementError, match="expected a folder"):
        load_measurements(["a"])


# ----------------------------------------------------------------------------- sizes
def test_size_limits(tmp_path, monkeypatch):
    folder = _make(tmp_path)
    with open(folder / "ride.csv", "r+b") as fh:            # sparse: refused from its size, never read
        fh.truncate(csvread.MAX_FILE_BYTES + 1)
    msg = _err(folder)
    assert "ride.csv" in msg and f"at most {csvread.MAX_FILE_BYTES} bytes" in msg
    folder = _make(tmp_path / "b")
    monkeypatch.setattr(csvread, "MAX_ROWS", 100)
    msg = _err(folder)
    assert "course.csv" in msg and "row 102" in msg and "more than 100 data rows" in msg


def test_manifest_size_depth_and_run_count(tmp_path):
    folder = _make(tmp_path, edit=lambda m: m.update(notes="x" * (M.MAX_MANIFEST_BYTES + 1)))
    assert "manifest.json" in (msg := _err(folder)) and "bytes" in msg
    deep = '{"vehicle": "trailer", "surfaces": {}, "runs": [], "notes": ' + "[" * 100_000 + "]" * 100_000 + "}"
    msg = _err(_make(tmp_path / "d", raw=deep.encode()))       # a RecursionError before the fix
    assert "nested 100001 levels deep" in msg and f"at most {M.MAX_JSON_DEPTH}" in msg
    def nested(k):                             # the manifest object is level 1, notes' lists 2..k+1
        return lambda m: m.update(notes=json.loads("[" * k + "]" * k))
    msg = _err(_make(tmp_path / "e", edit=nested(M.MAX_JSON_DEPTH)))
    assert f"nested {M.MAX_JSON_DEPTH + 1} levels" in msg
    assert load_measurements(_make(tmp_path / "f", edit=nested(M.MAX_JSON_DEPTH - 1))).notes

    def many(man):
        man["runs"] = [dict(man["runs"][2], id=f"r{i}") for i in range(M.MAX_RUNS + 1)]
    msg = _err(_make(tmp_path / "g", edit=many))
    assert "key 'runs'" in msg and f"at most {M.MAX_RUNS}" in msg


@pytest.mark.parametrize("n", [101, 131_073])                    # the second: _csv.Error before the fix
def test_long_cells(tmp_path, n):
    text = "surface,speed_mph,channel,rms\nhard,3,bounce," + "9" * n + "\n"
    msg = _err(_make(tmp_path, files={"rms.csv": text}))
    assert "rms.csv" in msg and "row 2" in msg and f"at most {csvread.MAX_CELL_CHARS}" in msg


# ----------------------------------------------------------------------------- JSON types and keys
@pytest.mark.parametrize("where, value, key", [
    ("vehicle", ["trailer"], "vehicle"),                      # TypeError: unhashable before the fix
    ("vehicle", {"a": 1}, "vehicle"),
    ("kind", ["ride"], "kind"),
    ("surface", ["hard"], "surface"),
    ("surface", {"hard": 1}, "surface"),
    ("id", ["x"], "id"),
    ("id", 3, "id"),
    ("csv", ["ride.csv"], "csv"),
    ("csv", {"a": "ride.csv"}, "csv"),
    ("speed_mph", "3", "speed_mph"),
    ("speed_mph", True, "speed_mph"),
    ("speed_mph", [3], "speed_mph"),
])
def test_wrong_json_types_are_named(tmp_path, where, value, key):
    if where == "vehicle":
        edit = lambda m: m.update(vehicle=value)          # noqa: E731
    else:
        edit = _set_run(0, where, value)
    msg = _err(_make(tmp_path, edit=edit))
    assert "manifest.json" in msg and f"key '{key}'" in msg


@pytest.mark.parametrize("raw", ["1" + "0" * 400, "-" + "9" * 5000, "1e400", "NaN", "-Infinity"])
@pytest.mark.parametrize("key", ["speed_mph", "roughness_C_ft", "soil.k_lb_in"])
def test_huge_and_non_finite_json_numbers(tmp_path, raw, key):     # OverflowError before the fix
    def edit(man):
        if key == "speed_mph":
            man["runs"][0]["speed_mph"] = "@@"
        elif key == "roughness_C_ft":
            man["surfaces"]["hard"]["roughness_C_ft"] = "@@"
        else:
            man["surfaces"]["soft"]["soil"] = {"k_lb_in": "@@"}
    folder = _make(tmp_path, edit=edit)
    (folder / "manifest.json").write_text((folder / "manifest.json").read_text().replace('"@@"', raw))
    msg = _err(folder)
    assert f"key '{key}'" in msg and ("finite" in msg or "outside the accepted range" in msg)


def test_duplicate_json_keys(tmp_path):
    folder = _make(tmp_path)
    text = (folder / "manifest.json").read_text().replace('"speed_mph": 3.0', '"speed_mph": 3.0, "speed_mph": 30')
    (folder / "manifest.json").write_text(text)
    msg = _err(folder)
    assert "key 'speed_mph'" in msg and "twice" in msg


@pytest.mark.parametrize("soil, key, what", [
    ({"k_lb_inch": 5}, "soil.k_lb_inch", "k_lb_in"),            # the seed soil was used before the fix
    ({"k_lb_in": 800, "P": 700}, "soil.P", "second time"),
    ({"k_lb_in": 1e9}, "soil.k_lb_in", "outside the accepted range"),
    ({"k_lb_in": 0.5}, "soil.k_lb_in", "outside the accepted range"),
    ({"m_e": 0}, "soil.m_e", "outside the accepted range"),
    ({"C_s": -1}, "soil.C_s", "outside the accepted range"),
    ({"C_s": "30"}, "soil.C_s", "expected a number"),
    (["seed"], "soil", "expected \"seed\""),
    ("rigid", "soil", "expected \"seed\""),
])
def test_soil_keys_and_ranges(tmp_path, soil, key, what):
    msg = _err(_make(tmp_path, edit=lambda m: m["surfaces"]["soft"].update(soil=soil)))
    assert "surfaces.soft" in msg and f"key '{key}'" in msg and what in msg


def test_partial_soil_keeps_the_given_values(tmp_path):
    ms = load_measurements(_make(tmp_path, edit=lambda m: m["surfaces"]["soft"].update(soil={"P": 800, "m_e": 0.01})))
    assert ms.surfaces["soft"].soil == {"P": 800.0, "m_e": 0.01}


@pytest.mark.parametrize("path, key", [((), "extra"), (("surfaces", "hard"), "C_ft"), (("runs", 0), "speed")])
def test_unknown_keys_list_the_known_ones(tmp_path, path, key):
    def edit(man):
        o = man
        for p in path:
            o = o[p]
        o[key] = 1
    msg = _err(_make(tmp_path, edit=edit))
    assert f"key '{key}'" in msg and "unknown key; expected only" in msg


# ----------------------------------------------------------------------------- encodings and line ends
@pytest.mark.parametrize("name", ["manifest.json", "ride.csv", "psd.csv", "shake.csv", "rms.csv",
                                  "profiles/course.csv"])
def test_bom_and_crlf_are_read_like_plain_utf8(tmp_path, name):
    ref = load_measurements(_make(tmp_path / "ref"))
    folder = _make(tmp_path / "bom")
    p = folder / name
    p.write_bytes(b"\xef\xbb\xbf" + p.read_bytes().replace(b"\n", b"\r\n"))
    ms = load_measurements(folder)                                  # '\ufefft_s' before the fix
    np.testing.assert_array_equal(ms.run("ride-3").data.channels["wheel"], ref.run("ride-3").data.channels["wheel"])
    np.testing.assert_array_equal(ms.run("lab").data.gain, ref.run("lab").data.gain)
    assert ms.run("field").data.rows == ref.run("field").data.rows
    np.testing.assert_array_equal(ms.surfaces["course"].profile.z_ft, ref.surfaces["course"].profile.z_ft)
    np.testing.assert_array_equal(ms.run("psd-6").data.f_hz, ref.run("psd-6").data.f_hz)


@pytest.mark.parametrize("name", ["manifest.json", "ride.csv", "psd.csv", "shake.csv", "rms.csv",
                                  "profiles/course.csv"])
@pytest.mark.parametrize("enc", ["utf-16", "latin-1"])
def test_other_encodings_name_file_and_byte_offset(tmp_path, name, enc):
    folder = _make(tmp_path)
    p = folder / name
    text = p.read_text()
    if enc == "latin-1":
        text = text[:40] + "é" + text[40:]
    p.write_bytes(text.encode(enc))
    msg = _err(folder)                       # UnicodeDecodeError before the fix (naming no file for shake)
    assert name in msg and "not UTF-8" in msg and "byte offset " + ("0" if enc == "utf-16" else "40") in msg


# ----------------------------------------------------------------------------- numbers and ranges
@pytest.mark.parametrize("token", ["１２", "1_000", "٣", "0x10", "1e5000", "nan", "Infinity", " "])
@pytest.mark.parametrize("name, line, cell", [("ride.csv", 5, 1), ("psd.csv", 5, 1), ("shake.csv", 3, 5),
                                              ("rms.csv", 2, 3), ("profiles/course.csv", 5, 1)])
def test_strict_numbers_in_every_file(tmp_path, token, name, line, cell):
    msg = _err(_set_cell(_make(tmp_path), name, line, cell, token))
    assert name in msg and f"row {line}" in msg


@pytest.mark.parametrize("name, line, cell, value, what", [
    ("ride.csv", 5, 1, "1e308", "100"),                 # a NaN baseline in diagnose before the fix
    ("ride.csv", 5, 1, "-101", "100"),
    ("ride.csv", 5, 2, "20000", "10000"),
    ("psd.csv", 5, 1, "1e9", "100000000.0"),
    ("psd.csv", 3, 0, "1e-6", "0.001"),
    ("shake.csv", 3, 5, "1e5", "10000"),
    ("shake.csv", 3, 2, "1e-5", "0.001"),
    ("shake.csv", 3, 2, "20000", "10000"),
    ("shake.csv", 3, 3, "101", "100"),
    ("shake.csv", 2, 6, "4000", "3600"),
    ("rms.csv", 2, 3, "101", "100"),
    ("rms.csv", 2, 3, "1e-300", "1e-09"),                 # rms² underflows to 0 in compare
    ("shake.csv", 3, 5, "1e-300", "1e-09"),
    ("rms.csv", 2, 1, "1e-9", "0.1"),                    # speed 1e-9: 23 TiB in compare before the fix
    ("rms.csv", 2, 1, "201", "200"),
    ("profiles/course.csv", 5, 1, "1e6", "30000"),
])
def test_values_outside_the_stated_ranges(tmp_path, name, line, cell, value, what):
    msg = _err(_set_cell(_make(tmp_path), name, line, cell, value))
    assert name in msg and f"row {line}" in msg and "outside the accepted range" in msg and what in msg


@pytest.mark.parametrize("value", [1e-9, 0.0999, 200.5, 1e300])
def test_run_speed_range(tmp_path, value):
    msg = _err(_make(tmp_path, edit=_set_run(0, "speed_mph", value)))
    assert "key 'speed_mph'" in msg and "0.1 to 200.0 mph" in msg


@pytest.mark.parametrize("C", [1e-10, 1.5, 5e-324])
def test_roughness_range(tmp_path, C):
    msg = _err(_make(tmp_path, edit=lambda m: m["surfaces"]["hard"].update(roughness_C_ft=C)))
    assert "key 'roughness_C_ft'" in msg and "1e-09 to 1.0 ft" in msg


def test_sample_rate_and_spacing_ranges(tmp_path):
    ride = "t_s,bounce_g\n" + "".join(f"{i * 2.0},0.01\n" for i in range(20))       # 0.5 Hz
    msg = _err(_make(tmp_path, files={"ride.csv": ride}))
    assert "ride.csv" in msg and "sample rate 0.5 Hz" in msg
    ride = "t_s,bounce_g\n" + "".join(f"{i * 0.01:.2f},0.01\n" for i in range(10))   # 10 samples
    assert "at least 16" in _err(_make(tmp_path / "b", files={"ride.csv": ride}))
    ride = "t_s,bounce_g\n" + "".join(f"{i * 1e-5:.5f},{(-1) ** i}\n" for i in range(64))     # 100 kHz
    assert "sample rate 100000 Hz" in _err(_make(tmp_path / "a", files={"ride.csv": ride}))
    prof = "x_ft,z_ft\n" + "".join(f"{i * 1e-4:.4f},0\n" for i in range(10))
    msg = _err(_make(tmp_path / "c", files={"profiles/course.csv": prof}))
    assert "course.csv" in msg and "spacing 0.0001" in msg


# ----------------------------------------------------------------------------- repeated rows: one rule
@pytest.mark.parametrize("name, line", [("ride.csv", 3), ("psd.csv", 3), ("shake.csv", 3), ("rms.csv", 3),
                                        ("profiles/course.csv", 3)])
def test_repeated_rows_are_refused_in_every_kind(tmp_path, name, line):
    folder = _make(tmp_path)
    p = folder / name
    lines = p.read_text().split("\n")
    lines.insert(line - 1, lines[line - 2])            # duplicate shake rows were accepted before the fix
    p.write_text("\n".join(lines))
    msg = _err(folder)
    assert name in msg and f"row {line}" in msg and f"repeats row {line - 1}" in msg


def test_blank_lines_are_refused_in_shake_files_too(tmp_path):
    text = ("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,bounce,1\n\n"
            "0.1in,tire,2,0.1,bounce,1\n")
    msg = _err(_make(tmp_path, files={"shake.csv": text}))
    assert "shake.csv" in msg and "row 3" in msg and "empty row" in msg


# ----------------------------------------------------------------------------- other readers
def test_shake_reader_outside_a_set(tmp_path):
    p = tmp_path / "s.csv"
    p.write_bytes("\ufefflevel,input,freq_hz,input_disp_pp_in,channel,gain\r\n0.1in,rf,2,0.1,roll,0.5\r\n"
                  .encode("utf-8"))
    assert ShakeResult.from_csv(p).inputs() == ["rf"]
    p.write_bytes("level,input,freq_hz,input_disp_pp_in,channel,gain\n0.1in,tire,1,0.1,bounce,1\n".encode("utf-16"))
    with pytest.raises(MeasurementError, match=r"s\.csv: not UTF-8 text: byte 0xff at byte offset 0"):
        ShakeResult.from_csv(p)


def test_profile_csv_parser_is_strict():
    good = "\ufeffindex,x_ft,z_ft,flag\r\n" + "".join(f"{i},{1.25 * i},{0.1 * i},\r\n" for i in range(6))
    x, z, f = parse_profile_csv(good, "f.csv")
    assert x.size == 6 and z[1] == 0.1
    for bad, where in [(good.replace("2,2.5,0.2,", "2,2.5,1_000,"), "row 4, column z_ft"),
                       (good.replace("2,2.5,0.2,", "2,2.5,１２,"), "row 4, column z_ft"),
                       (good.replace("2,2.5,0.2,", "٢,2.5,0.2,"), "row 4, column index"),
                       (good.replace("2,2.5,0.2,", "2,2.5,1e6,"), "row 4, column z_ft"),
                       (good + "6,7.5," + "1" * 200000 + ",\n", "row 8")]:
        with pytest.raises(MeasurementError, match=where):
            parse_profile_csv(bad, "f.csv")


def test_seed_sets_load():
    for v in ("trailer", "truck"):
        for road in ("C", "traces"):
            assert seed_measurements(v, road=road).runs[0].kind == "rms"


def test_psd_needs_two_positive_frequencies(tmp_path):
    # accepted before, then an IndexError in compare (a DC bin and one frequency)
    msg = _err(_make(tmp_path, files={"psd.csv": "f_hz,bounce_g\n0,1e-4\n10000,1e-4\n"}))
    assert "psd.csv" in msg and "column f_hz" in msg and "at least 2" in msg


@pytest.mark.parametrize("name, text, column", [
    ("ride.csv", "t_s,bounce_g,wheel_g\n" + "".join(f"{i / 100:.2f},0,{(-1) ** i}\n" for i in range(20)), "bounce_g"),
    ("psd.csv", "f_hz,bounce_g\n0,0\n1,0\n2,0\n", "bounce_g"),
    ("profiles/course.csv", "x_ft,z_ft\n" + "".join(f"{i / 2},0.25\n" for i in range(20)), "z_ft"),
])
def test_dead_channels_are_refused(tmp_path, name, text, column):
    msg = _err(_make(tmp_path, files={name: text}))
    assert name in msg and f"column {column}" in msg and "every" in msg


def test_an_error_in_a_later_block_names_its_row(tmp_path, monkeypatch):
    """Large numeric files are checked a block at a time; the message is the row-by-row one."""
    monkeypatch.setattr(csvread, "_BLOCK_ROWS", 50)
    ref = load_measurements(_make(tmp_path / "ref"))
    assert ref.run("ride-3").data.t_s.size == 256                  # 6 blocks, read vectorized
    folder = _make(tmp_path / "bad")
    lines = (folder / "ride.csv").read_text().split("\n")
    lines[199] = lines[199].rsplit(",", 1)[0] + ",1_000"           # file row 200
    (folder / "ride.csv").write_text("\n".join(lines))
    msg = _err(folder)
    assert "ride.csv, row 200, column wheel_g: '1_000' is not a number" in msg


@pytest.mark.parametrize("name", ["../escape.csv", "/tmp/escape.csv", "a\\b.csv"])
def test_save_never_writes_outside_the_folder(tmp_path, name):
    ms = load_measurements(_make(tmp_path))
    ms.run("field").csv = name
    with pytest.raises(ValueError, match="run field: file name"):
        ms.save(tmp_path / "copy")
    assert not (tmp_path / "copy").exists() and not (tmp_path / "escape.csv").exists()
