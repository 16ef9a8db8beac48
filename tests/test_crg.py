"""OpenCRG road surfaces (linveh.terrain.crg): reading against an independent reader and the files'
own comments, named errors, tracks as profiles, writing back, measurement-set surfaces."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from linveh.io import MeasurementError, load_measurements
from linveh.io.manifest import Surface
from linveh.terrain import Profile, random_profile
from linveh.terrain.crg import CrgError, M_PER_FT, RoadSurface, belgian_block, read_crg, write_crg

DATA = Path(__file__).parent / "data" / "opencrg"
PACKAGE = Path(__file__).parent.parent / "linveh" / "data" / "opencrg" / "belgian_block.crg"


@pytest.fixture(scope="module")
def bb():
    return belgian_block()


def hand(name):
    return read_crg(DATA / f"handmade_{name}.crg")


# ----------------------------------------------------------------------------- the Belgian block
@pytest.mark.parametrize("offset_m", [-0.79, 0.0, 0.79])
def test_belgian_block_tracks_equal_pyopencrg(bb, offset_m):
    """Elevations at every cross section of the tracks at -0.79, 0, +0.79 m equal those of pyopencrg
    (an independent pure-Python reader; CrgRoad.uv_to_z evaluates z at (u, v) with the reference line's
    elevation and banking) to 1e-9 m."""
    pyopencrg = pytest.importorskip("pyopencrg")
    ref = pyopencrg.read(str(PACKAGE))
    z_ref = ref.uv_to_z(bb.u_m, np.full(bb.u_m.size, offset_m))
    z = bb.elevation(offset_m)
    assert z.shape == (1001,)
    assert np.array_equal(np.isnan(z), np.isnan(z_ref))
    assert np.nanmax(np.abs(z - z_ref)) < 1e-9
    # the profile of the track holds the same heights (in ft): no NaN on these tracks
    p = bb.profile(offset_m)
    assert p.n == 1001 and "interpolated" not in p.flags
    assert np.max(np.abs(p.z_ft * M_PER_FT - z_ref)) < 1e-9


def test_belgian_block_whole_grid_and_reference_line_equal_pyopencrg(bb):
    pyopencrg = pytest.importorskip("pyopencrg")
    ref = pyopencrg.read(str(PACKAGE))
    assert ref.shape == bb.z_m.shape == (1001, 341)
    uu, vv = np.meshgrid(bb.u_m, bb.v_m, indexing="ij")
    z_ref = ref.uv_to_z(uu, vv)
    z = bb.z_m + bb.ref_z_m[:, None] + bb.bank[:, None] * bb.v_m[None, :]
    assert np.array_equal(np.isnan(z), np.isnan(z_ref))
    assert np.nanmax(np.abs(z - z_ref)) < 1e-9
    # a track between long sections (the truck's ±31 in) is the same linear interpolation
    for v in (0.7874, -0.7874):
        assert np.nanmax(np.abs(bb.elevation(v) - ref.uv_to_z(bb.u_m, np.full(1001, v)))) < 1e-9
    assert np.max(np.hypot(bb.x_m - ref.x, bb.y_m - ref.y)) < 1e-6


def test_belgian_block_header_as_the_file_states(bb):
    """The $ROAD_CRG values, the grid and the border NaN the provenance states."""
    assert bb.fmt == "KRBI"
    assert bb.u_m[0] == 730.0 and bb.u_m[-1] == pytest.approx(740.0, abs=1e-9)
    assert bb.du_m == pytest.approx(0.01) and bb.width_m == pytest.approx(3.4)
    assert bb.phi_rad[0] == bb.header["reference_line_start_phi"]
    assert bb.phi_rad[-1] == pytest.approx(bb.header["reference_line_end_phi"], abs=1e-6)
    assert (bb.x_m[-1], bb.y_m[-1]) == (bb.header["reference_line_end_x"], bb.header["reference_line_end_y"])
    assert np.isnan(bb.z_m[:, 0]).all() and not np.isnan(bb.z_m[:, bb.v_m.size // 2]).any()
    assert any("DaimlerChrysler" in c for c in bb.comments)
    assert bb.sha256 and "SHA-256" in bb.source
    # very rough: a track at 0.79 m has a detrended RMS of about 23 mm (the statement)
    z = bb.elevation(0.79)
    u = bb.u_m - bb.u_m[0]
    resid = z - np.polyval(np.polyfit(u, z, 1), u)
    assert 0.018 < np.std(resid) < 0.028


def test_damaged_file_refused_binary_block_cut():
    with pytest.raises(CrgError) as e:
        read_crg(DATA / "belgian_block_damaged.crg")
    msg = str(e.value)
    assert "belgian_block_damaged.crg" in msg
    assert "binary road data block is cut" in msg
    assert "1369435 bytes" in msg and "expected 1369440 bytes" in msg
    assert isinstance(e.value, MeasurementError) and isinstance(e.value, ValueError)


# ----------------------------------------------------------------------------- the hand-made files
def test_handmade_straight_as_its_comments_say():
    """'width: 3m, length: 22m ... grid of 0.5m x 1.0m'; long sections 1.5 m right to 1.5 m left;
    the *missing* cells are NaN; fixed-width fields read even when a minus sign joins two."""
    s = hand("straight")
    assert s.fmt == "LRFI" and s.straight
    assert s.length_m == 22.0 and s.width_m == 3.0 and s.du_m == 1.0
    assert np.allclose(s.v_m, [-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5])
    assert s.z_m.shape == (23, 7)
    assert s.z_m[1, 3] == 0.0111111 and s.z_m[19, 3] == 0.0333333
    assert s.z_m[13, 6] == -0.0111111 and s.z_m[15, 6] == -0.0333333     # '0.0000000-0.0111111'
    nan = np.argwhere(np.isnan(s.z_m)).tolist()
    assert nan == [[7, 0], [7, 6], [8, 0]]
    assert np.all(s.ref_z_m == 0) and np.all(s.bank == 0)
    assert s.x_m[-1] == 22.0 and s.y_m[-1] == 0.0                          # REFERENCE_LINE_END_X/Y
    assert any("handmade_straight.crg" in c for c in s.comments)


def test_handmade_minimalist_and_ldfi_equal_straight():
    """The minimalist file is 'completely equivalent to its commented version' (its comment); the LDFI
    file holds the same road in double precision, each cross section wrapped over two records."""
    s = hand("straight")
    m = hand("straight_minimalist")
    assert np.array_equal(m.v_m, s.v_m) and np.array_equal(m.u_m, s.u_m)
    assert np.array_equal(m.z_m, s.z_m, equal_nan=True)
    d = hand("straight_double")
    assert d.fmt == "LDFI"
    assert np.array_equal(np.isnan(d.z_m), np.isnan(s.z_m))
    assert np.nanmax(np.abs(d.z_m - s.z_m)) < 2e-7                # 0.0111111 vs 0.01111110000000000


def test_handmade_sloped():
    """'sloped reference line': z = grid + z_ref, z_ref integrated from the slope column
    (z_ref[i+1] = z_ref[i] + slope[i+1]·du); explicit v positions as the comments list them."""
    s = hand("sloped")
    assert np.allclose(s.v_m, [-1.5, -1.25, -1.0, 0.0, 1.0, 1.25, 1.5])
    text = (DATA / "handmade_sloped.crg").read_text(encoding="latin-1").splitlines()
    start = next(i for i, t in enumerate(text) if t.startswith("$$$$")) + 1
    first = [t.split()[0] for t in text[start:] if t.strip()]               # the first column, split by blanks
    assert first[0] == "**unused**"                                          # the first slope is never used
    slope = [0.0] + [float(x) for x in first[1:]]
    assert len(slope) == 23 and slope[1] == 0.0 and slope[11] == 0.11
    assert s.ref_z_m[0] == 0.0
    assert s.ref_z_m[11] == pytest.approx(0.011 * 45 + 0.11, abs=1e-12)     # 0.011·(1+..+9) + 0.11
    assert np.allclose(s.ref_z_m, np.concatenate([[0.0], np.cumsum(slope[1:])]), atol=1e-12)
    # the road at v = 0 and u = 10 m: grid 0.0222222 + z_ref
    assert s.z_m[10, 3] == 0.0222222
    assert s.elevation(0.0)[10] == pytest.approx(0.0222222 + 0.011 * 45, abs=1e-12)


def test_handmade_banked():
    """'banked reference line': z = grid + banking·v (left positive), the banking of each cross section."""
    s = hand("banked")
    assert s.bank[11] == 0.11 and s.bank[0] == 0.0
    z = s.elevation(1.5)
    assert z[11] == pytest.approx(0.0 + 0.11 * 1.5, abs=1e-12)         # grid 0.0000000 at v = 1.5 m, u = 11 m
    assert s.elevation(-1.0)[11] == pytest.approx(0.0222222 - 0.11, abs=1e-12)
    assert np.all(s.ref_z_m == 0)
    # half-way between long sections 1.0 and 1.25 m: linear in v
    assert s.elevation(1.125)[11] == pytest.approx(0.5 * (0.0222222 + 0.0111111) + 0.11 * 1.125, abs=1e-12)


def test_handmade_curved():
    """'curved reference line': the headings of the column; x/y integrated by the C reader's rule
    x[i+1] = x[i] + du·cos(phi[i+1])."""
    s = hand("curved")
    assert not s.straight
    assert s.phi_rad[0] == 0.0 and s.phi_rad[-1] == 0.0                  # START_PHI, END_PHI
    assert s.phi_rad.max() == 0.11
    assert s.x_m[-1] == pytest.approx(np.sum(np.cos(s.phi_rad[1:])), abs=1e-12)
    assert s.y_m[-1] == pytest.approx(np.sum(np.sin(s.phi_rad[1:])), abs=1e-12)
    assert s.mean_curvature_per_m == 0.0                                   # it turns back to 0
    assert s.curvature_per_m.max() == pytest.approx(0.011)


def test_handmade_platform():
    """'un-sloped reference line' with a slope column whose first field is '**unused**' (0, as the C
    reader); elevations alternate 0.9999999 and 1.5 m; the $ROAD_CRG_MODS are kept, not applied."""
    s = hand("platform")
    assert np.all(s.ref_z_m == 0)
    assert np.all(s.z_m[0::2] == 0.9999999) and np.all(s.z_m[1::2] == 1.5)
    assert s.modifiers == {"grid_nan_mode": "2.000000000+e00"}


@pytest.mark.parametrize("name", ["straight", "straight_minimalist", "straight_double", "sloped", "banked",
                                  "curved", "platform"])
def test_handmade_files_equal_pyopencrg(name):
    pyopencrg = pytest.importorskip("pyopencrg")
    s = hand(name)
    with _no_check():
        ref = pyopencrg.read(str(DATA / f"handmade_{name}.crg"))
    uu, vv = np.meshgrid(s.u_m, s.v_m, indexing="ij")
    z_ref = ref.uv_to_z(uu, vv)
    z = s.z_m + s.ref_z_m[:, None] + s.bank[:, None] * s.v_m[None, :]
    assert np.array_equal(np.isnan(z), np.isnan(z_ref))
    assert np.nanmax(np.abs(z - z_ref)) < 1e-9


class _no_check:
    """pyopencrg warns about the platform file's '2.000000000+e00'; the warning is not under test."""

    def __enter__(self):
        import warnings
        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("ignore")

    def __exit__(self, *a):
        return self._w.__exit__(*a)


# ----------------------------------------------------------------------------- named errors
_GOOD = """$CT
test file
$
$ROAD_CRG
REFERENCE_LINE_INCREMENT = 1.0
LONG_SECTION_V_INCREMENT = 0.50
$
$KD_DEFINITION
#:LRFI
D:long section 1,m
D:long section 2,m
D:long section 3,m
$
$$$$$$$$$$
 0.0000000 0.0100000 0.0200000
 0.0000000 0.0100000 0.0200000
 0.0000000 0.0100000 0.0200000
 0.0000000 0.0100000 0.0200000
"""


def _write(tmp_path, text, name="bad.crg"):
    p = tmp_path / name
    p.write_bytes(text.encode("latin-1"))
    return p


def test_minimal_text_file_reads(tmp_path):
    s = read_crg(_write(tmp_path, _GOOD))
    assert np.allclose(s.v_m, [-0.5, 0.0, 0.5]) and s.z_m.shape == (4, 3)


@pytest.mark.parametrize("old, new, line, key, words", [
    ("REFERENCE_LINE_INCREMENT = 1.0", "REFERENCE_LINE_INCREMENT = 1.0\nREFERENCE_LINE_INCRMENT = 2", 6,
     "REFERENCE_LINE_INCRMENT", "unknown $ROAD_CRG key"),
    ("REFERENCE_LINE_INCREMENT = 1.0", "REFERENCE_LINE_INCREMENT = 1.0\nreference_line_increment = 2", 6,
     "reference_line_increment", "given twice"),
    ("REFERENCE_LINE_INCREMENT = 1.0", "REFERENCE_LINE_INCREMENT = one", 5, "REFERENCE_LINE_INCREMENT",
     "not a number"),
    ("REFERENCE_LINE_INCREMENT = 1.0\n", "", None, "REFERENCE_LINE_INCREMENT", "missing key"),
    ("#:LRFI", "#:XRFI", 9, "#:", "data format"),
    ("D:long section 2,m", "D:long section 3,m", 11, "D:", "expected 2"),
    ("D:long section 2,m", "D:long section at v = 0.0,m", 10, "D:", "both by number and by position"),
    ("D:long section 2,m", "D:road friction,1", 11, "D:", "expected 'long section N,m'"),
    ("D:long section 2,m", "D:long section 2,ft", 11, "D:", "unit 'ft'"),
    ("$KD_DEFINITION", "$KD_DEFINITIONS", 8, "$KD_DEFINITIONS", "unknown section"),
    (" 0.0000000 0.0100000 0.0200000", " 0.0000000 0.01x0000 0.0200000", 15, "column 11", "is not a number"),
])
def test_malformed_header_named_errors(tmp_path, old, new, line, key, words):
    text = _GOOD.replace(old, new, 1)
    assert text != _GOOD
    with pytest.raises(CrgError) as e:
        read_crg(_write(tmp_path, text))
    msg = str(e.value)
    assert msg.startswith(str(tmp_path / "bad.crg"))
    if line is not None:
        assert f"line {line}" in msg
    assert f"key {key!r}" in msg
    assert words in msg


def test_short_cross_section_and_file_reference_refused(tmp_path):
    text = _GOOD.rstrip("\n") + "\n 0.0000000 0.0100000\n"
    with pytest.raises(CrgError, match=r"line 19, key 'road data': 20 characters; expected 3 fields"):
        read_crg(_write(tmp_path, text))
    with pytest.raises(CrgError, match=r"ROAD_CRG_FILE.*not supported"):
        read_crg(_write(tmp_path, _GOOD.replace("$KD_DEFINITION", "$ROAD_CRG_FILE\n$\n$KD_DEFINITION")))
    with pytest.raises(CrgError, match="does not start with the \\$CT"):
        read_crg(_write(tmp_path, "hello\n"))
    with pytest.raises(MeasurementError, match="file not found"):
        read_crg(tmp_path / "absent.crg")


def test_binary_block_too_short_and_too_long(tmp_path):
    road = hand("straight")
    p = write_crg(road, tmp_path / "s.crg", fmt="KRBI")
    raw = p.read_bytes()
    _write(tmp_path, "", "cut.crg").write_bytes(raw[:-80])
    with pytest.raises(CrgError, match=r"cut: 640 bytes .* too few; expected 720 bytes \(23 cross sections × 7 channels × 4 bytes = 644"):
        read_crg(tmp_path / "cut.crg")
    (tmp_path / "long.crg").write_bytes(raw + bytes(80))
    with pytest.raises(CrgError, match="80 more than expected"):
        read_crg(tmp_path / "long.crg")


# ----------------------------------------------------------------------------- tracks
def test_curved_track_spacing_is_the_mean_arc_length(bb):
    kbar = (bb.header["reference_line_end_phi"] - bb.header["reference_line_start_phi"]) / 10.0
    for v in (-0.79, 0.0, 0.79):
        p = bb.profile(v)
        assert p.spacing_ft * M_PER_FT == pytest.approx(0.01 * (1 - kbar * v), rel=1e-6)
        assert bb.profile(v, along="reference").spacing_ft * M_PER_FT == pytest.approx(0.01, rel=1e-12)
    assert bb.profile(0.79).spacing_ft / bb.profile(0.0).spacing_ft == pytest.approx(1.0274, abs=1e-4)


def test_vehicle_tracks_from_its_description(bb):
    left, right = bb.profiles("truck")
    assert (left.lane, right.lane) == ("left", "right")
    assert np.array_equal(left.z_ft * M_PER_FT, bb.elevation(31 * 0.0254))
    assert np.array_equal(right.z_ft * M_PER_FT, bb.elevation(-31 * 0.0254))
    assert left.spacing_ft == right.spacing_ft and left.x0_ft == right.x0_ft
    one = bb.profiles("trailer", offset_m=0.3)
    assert isinstance(one, Profile) and np.array_equal(one.z_ft * M_PER_FT, bb.elevation(0.3))
    l2, r2 = bb.profiles("truck", offset_m=0.5)
    assert np.array_equal(l2.z_ft * M_PER_FT, bb.elevation(0.5 + 0.7874))
    with pytest.raises(ValueError, match=r"offset_m \(track 'left'.*outside the surface"):
        bb.profiles("truck", offset_m=1.0)


def test_nan_cells_cut_at_ends_interpolated_inside(bb):
    s = hand("straight")
    p = s.profile(-1.5)                      # NaN at u = 7 and 8 m
    assert p.n == 23 and p.flags[7] == p.flags[8] == "interpolated" and p.flags.count("interpolated") == 2
    z = s.z_m[:, 0]
    assert p.z_ft[7] * M_PER_FT == pytest.approx(z[6] + (z[9] - z[6]) / 3, abs=1e-12)
    assert "2 NaN cells interpolated" in p.source
    with pytest.raises(ValueError, match=r"nan: the track at v = -1.5 m .* 2 NaN cells, the first at u = 7 m"):
        s.profile(-1.5, nan="error")
    # the Belgian block's right border: NaN runs at the ends are cut
    z = bb.elevation(-1.45)
    ok = np.flatnonzero(np.isfinite(z))
    q = bb.profile(-1.45)
    assert q.n == ok[-1] - ok[0] + 1 and q.x0_ft == pytest.approx(bb.u_m[ok[0]] / M_PER_FT)
    assert np.all(np.isfinite(q.z_ft))
    with pytest.raises(ValueError, match="no surveyed height"):
        bb.profile(-1.7)
    with pytest.raises(ValueError, match=r"offset_m: 2 m is outside the surface"):
        bb.profile(2.0)


def test_repeat_is_a_continuous_periodic_extension(bb):
    p = bb.profile(0.79)
    r = bb.profile(0.79, repeat=3)
    n = p.n - 1
    assert r.n == 3 * n + 1 and r.spacing_ft == p.spacing_ft
    assert np.array_equal(r.z_ft[:n], r.z_ft[n:2 * n]) and r.z_ft[-1] == r.z_ft[0]
    ramp = p.z_ft[0] + (p.z_ft[-1] - p.z_ft[0]) * np.arange(p.n) / n
    assert np.allclose(r.z_ft[:p.n], p.z_ft - ramp, atol=1e-15)
    assert "repeated 3 times" in r.source


# ----------------------------------------------------------------------------- writing
def test_written_random_road_reads_back_equal(tmp_path):
    left, right = random_profile(1e-4, 50.0, 0.25, seed=3, coherence=0.4)
    p = write_crg([right, left], tmp_path / "random.crg", v_m=[-0.8, 0.8])     # right to left
    s = read_crg(p)
    assert s.fmt == "KDBI" and np.array_equal(s.v_m, [-0.8, 0.8])
    assert np.array_equal(s.z_m[:, 0], right.z_ft * M_PER_FT) and np.array_equal(s.z_m[:, 1], left.z_ft * M_PER_FT)
    back = s.profile(0.8, along="reference")
    assert np.allclose(back.z_ft, left.z_ft, rtol=1e-15, atol=1e-18)
    assert back.spacing_ft == pytest.approx(left.spacing_ft, rel=1e-15)
    with pytest.raises(FileExistsError):
        write_crg([left, right], p, v_m=[-0.8, 0.8])


@pytest.mark.parametrize("fmt, tol, tol_line", [("KDBI", 0.0, 1e-12), ("KRBI", 1e-7, 1e-6), ("LDFI", 1e-14, 1e-12),
                                                ("LRFI", 1e-4, 1e-4)])
def test_written_surface_reads_back_equal(tmp_path, fmt, tol, tol_line):
    """KDBI (float64) is exact; KRBI rounds to float32, LDFI to 14 and LRFI to 4 significant digits."""
    for name in ("sloped", "banked", "curved", "straight"):
        s = hand(name)
        back = read_crg(write_crg(s, tmp_path / f"{name}_{fmt}.crg", fmt=fmt))
        assert np.array_equal(back.v_m, s.v_m) and np.array_equal(back.u_m, s.u_m)
        assert np.array_equal(np.isnan(back.z_m), np.isnan(s.z_m))
        assert np.nanmax(np.abs(back.z_m - s.z_m)) <= tol * 1.0001
        for a in ("ref_z_m", "bank", "phi_rad", "x_m", "y_m"):
            assert np.allclose(getattr(back, a), getattr(s, a), rtol=0, atol=tol_line), (name, a)
        assert back.comments[:len(s.comments)] == s.comments


def test_belgian_block_written_back_as_krbi_is_identical(tmp_path, bb):
    back = read_crg(write_crg(bb, tmp_path / "bb.crg", fmt="KRBI"))
    assert np.array_equal(back.z_m, bb.z_m, equal_nan=True)
    for a in ("phi_rad", "x_m", "y_m", "ref_z_m", "bank", "u_m", "v_m"):
        assert np.array_equal(getattr(back, a), getattr(bb, a)), a
    assert back.comments == bb.comments


# ----------------------------------------------------------------------------- measurement sets
def _set(folder, surface, vehicle="truck"):
    folder.mkdir(exist_ok=True)
    t = np.arange(64) * 0.01
    np.savetxt(folder / "r.csv", np.column_stack([t, 0.1 * np.sin(7 * t)]), delimiter=",", header="t_s,bounce_g",
               comments="")
    (folder / "manifest.json").write_text(json.dumps({
        "vehicle": vehicle, "surfaces": {"bb": surface},
        "runs": [{"id": "r", "kind": "ride", "surface": "bb", "speed_mph": 10, "csv": "r.csv"}]}))
    return folder


def test_measurement_set_crg_surface(tmp_path, bb):
    d = _set(tmp_path / "set", {"crg": "roads/bb.crg", "crg_offset_m": 0.2})
    (d / "roads").mkdir()
    (d / "roads" / "bb.crg").write_bytes(PACKAGE.read_bytes())
    m = load_measurements(d)
    s = m.surfaces["bb"]
    assert s.crg == "roads/bb.crg" and s.crg_offset_m == 0.2 and isinstance(s.road, RoadSurface)
    left, right = s.profile
    assert (left.name, right.name) == ("bb_left", "bb_right")
    assert np.array_equal(left.z_ft * M_PER_FT, bb.elevation(0.2 + 0.7874))
    # saved and loaded again: the same tracks, the CRG file written in the set
    m.save(tmp_path / "copy")
    m2 = load_measurements(tmp_path / "copy")
    s2 = m2.surfaces["bb"]
    assert json.loads((tmp_path / "copy" / "manifest.json").read_text())["surfaces"]["bb"] == {
        "crg": "roads/bb.crg", "crg_offset_m": 0.2}
    for a, b in zip(s.profile, s2.profile):
        assert np.array_equal(a.z_ft, b.z_ft) and a.spacing_ft == b.spacing_ft
    # default offset 0; a one-track vehicle gets one profile
    d1 = _set(tmp_path / "one", {"crg": "bb.crg"}, vehicle="trailer")
    (d1 / "bb.crg").write_bytes(PACKAGE.read_bytes())
    one = load_measurements(d1).surfaces["bb"]
    assert one.crg_offset_m == 0.0 and np.array_equal(one.profile.z_ft * M_PER_FT, bb.elevation(0.0))
    # from_crg: what a writer of sets uses
    made = Surface.from_crg("bb", bb, "truck", offset_m=0.2, crg="roads/bb.crg")
    assert all(np.array_equal(a.z_ft, b.z_ft) for a, b in zip(made.profile, s.profile))


@pytest.mark.parametrize("surface, key, words", [
    ({"crg": "../bb.crg"}, "crg", "leaves the set folder"),
    ({"crg": "/tmp/bb.crg"}, "crg", "absolute path"),
    ({"crg": "bb.crg", "crg_offset_m": 1.2}, "crg_offset_m", "outside the surface"),
    ({"crg": "bb.crg", "crg_offset_m": "left"}, "crg_offset_m", "expected a number"),
    ({"crg": "bb.crg", "crg_offset_m": 250}, "crg_offset_m", "outside the accepted range"),
    ({"roughness_C_ft": 1e-4, "crg_offset_m": 0.1}, "crg_offset_m", "applies to a crg surface"),
    ({"crg": "bb.crg", "profile_csv": "p.csv"}, "profile_csv/crg", "exactly one of"),
])
def test_measurement_set_crg_errors(tmp_path, surface, key, words):
    d = _set(tmp_path / "set", surface)
    (d / "bb.crg").write_bytes(PACKAGE.read_bytes())
    with pytest.raises(MeasurementError) as e:
        load_measurements(d)
    assert f"key {key!r}" in str(e.value) and words in str(e.value)
    assert str(d / "manifest.json") in str(e.value)


def test_measurement_set_damaged_crg_named(tmp_path):
    d = _set(tmp_path / "set", {"crg": "bb.crg"})
    (d / "bb.crg").write_bytes((DATA / "belgian_block_damaged.crg").read_bytes())
    with pytest.raises(CrgError, match=r"set/bb.crg, bytes .*binary road data block is cut"):
        load_measurements(d)


def test_measurement_set_crg_link_leaving_the_folder_refused(tmp_path):
    d = _set(tmp_path / "set", {"crg": "bb.crg"})
    (d / "bb.crg").symlink_to(PACKAGE)
    with pytest.raises(MeasurementError, match="leaves the set folder through a symbolic link"):
        load_measurements(d)


def test_length_of_the_truck_tracks_on_a_straight_road():
    s = hand("straight")
    left, right = s.profiles("truck")
    assert left.length_ft * M_PER_FT == pytest.approx(22.0) and math.isclose(left.spacing_ft * M_PER_FT, 1.0)


# ----------------------------------------------------------------------------- the truck on the Belgian block
def _in_band_rms(resp, band=(0.318, 31.8)):
    import scipy.signal
    dt = float(resp.time[1] - resp.time[0])
    y = np.atleast_2d(np.asarray(resp.outputs))
    out = {}
    for i, ch in enumerate(resp.output_labels):
        f, p = scipy.signal.periodogram(y[i], fs=1.0 / dt, window="hann")
        m = (f >= band[0]) & (f <= band[1])
        out[ch] = float(np.sqrt(np.sum(p[m]) * (f[1] - f[0])))
    return out


@pytest.mark.parametrize("mph", [2.0, 10.0])
def test_truck_on_the_belgian_block_simulation_equals_the_periodic_linear_response(bb, mph):
    """simulate on the truck's two tracks, repeated (a periodic road, no lift-off), in the seed's band,
    equals the exact linear response to that periodic road (linveh.periodic: its Fourier lines
    through the transfer functions) within 3 % (measured 0.3-2 %)."""
    from linveh.nonlinear import simulate
    from linveh.periodic import periodic_rms
    from linveh.units import mph_to_ft_s
    pair = bb.profiles("truck")
    reps = int((mph_to_ft_s(mph) * 40.0 + 10.0) // pair[0].length_ft) + 2
    resp = simulate("truck", mph, list(bb.profiles("truck", repeat=reps)), duration_s=40.0, discard_s=5.0,
                    lift_off=False)
    sim = _in_band_rms(resp)
    exact = periodic_rms(pair, mph, vehicle="truck")
    for ch in exact:
        assert sim[ch] == pytest.approx(exact[ch], rel=0.03), ch


def test_truck_prediction_on_the_tracks_approaches_the_periodic_road_at_low_speed(bb):
    """predict_rms on the two tracks (their Welch spectra and measured coherence) vs the periodic road:
    at 2 mph the lines (every 0.09 Hz) are dense against the truck's resonances: within 10 %
    (measured 0.93-1.07); at 10 mph (every 0.45 Hz) they are not: the ratios spread (0.8-1.4)."""
    from linveh.frequency import predict_rms
    from linveh.periodic import periodic_rms
    pair = bb.profiles("truck")
    pred = predict_rms(pair, 2.0, vehicle="truck")
    exact = periodic_rms(pair, 2.0, vehicle="truck")
    for ch in pred:
        assert pred[ch] == pytest.approx(exact[ch], rel=0.10), ch
    with pytest.raises(ValueError, match="expected one Profile per track"):
        periodic_rms(pair[0], 2.0, vehicle="truck")


def test_mutated_files_raise_only_named_errors(tmp_path):
    """3 x 150 random mutations (bytes changed, cut, inserted) of a text, a binary and a hand-made file:
    each reads or raises a MeasurementError (CrgError) -- never another exception."""
    import random
    good_bin = write_crg(hand("sloped"), tmp_path / "g.crg", fmt="KRBI").read_bytes()
    seeds = [_GOOD.encode(), good_bin, (DATA / "handmade_curved.crg").read_bytes()]
    rnd = random.Random(20)
    p = tmp_path / "f.crg"
    for seed in seeds:
        for _ in range(150):
            b = bytearray(seed)
            for _ in range(rnd.randint(1, 6)):
                i = rnd.randrange(len(b)) if b else 0
                op = rnd.random()
                if op < 0.4 and b:
                    b[i] = rnd.randrange(256)
                elif op < 0.6:
                    del b[i:i + rnd.randint(1, 20)]
                elif op < 0.8:
                    b[i:i] = rnd.choice([b"\n", b"$", b"=", b"*", b"!", b"e999", b"-", b"nan", b"1e308", b"\r\n",
                                         b"D:long section 9,m\n", b"#:KDBI\n", b"REFERENCE_LINE_END_U = 1e300\n"])
                else:
                    b = b[:i]
            p.write_bytes(bytes(b))
            try:
                read_crg(p)
            except MeasurementError:
                pass


def test_extreme_header_values_named(tmp_path):
    for extra, key in [("REFERENCE_LINE_START_U = -1e308\nREFERENCE_LINE_END_U = 1e308", "REFERENCE_LINE_END_U"),
                       ("LONG_SECTION_V_RIGHT = 1e308", "LONG_SECTION_V_RIGHT/LEFT/INCREMENT"),
                       ("REFERENCE_LINE_START_U = 1e300", "REFERENCE_LINE_START_U/INCREMENT")]:
        text = _GOOD.replace("REFERENCE_LINE_INCREMENT = 1.0", "REFERENCE_LINE_INCREMENT = 1.0\n" + extra)
        with pytest.raises(CrgError, match=f"key {key!r}"):
            read_crg(_write(tmp_path, text))
    with pytest.raises(CrgError, match=r"elevation 1e\+06 m at cross section 2 .* outside the accepted range"):
        read_crg(_write(tmp_path, _GOOD.replace(" 0.0000000 0.0100000 0.0200000\n 0.0000000",
                                                " 0.0000000 0.0100000 0.0200000\n 1000000.0", 1)))


def test_a_simulated_run_joins_a_set_with_the_crg_surface(tmp_path, bb):
    """save_run adds a run driven on the surface's own tracks to a set whose surface is the CRG file;
    a run on other heights is refused naming the file."""
    from linveh.io import save_run
    from linveh.nonlinear import simulate
    d = _set(tmp_path / "set", {"crg": "bb.crg"}, vehicle="trailer")
    (d / "bb.crg").write_bytes(PACKAGE.read_bytes())
    track = load_measurements(d).surfaces["bb"].profile
    res = simulate("trailer", 2.0, track, duration_s=9.0, discard_s=1.0)
    assert save_run(res, d, surface="bb", id="sim") == "sim"
    assert [r.id for r in load_measurements(d).runs] == ["r", "sim"]
    other = simulate("trailer", 2.0, bb.profile(0.5, along="reference"), duration_s=9.0, discard_s=1.0)
    with pytest.raises(ValueError, match="the set's profile bb.crg is not the run's profile"):
        save_run(other, d, surface="bb", id="sim2")
