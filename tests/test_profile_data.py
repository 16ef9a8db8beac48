"""Tests of the digitized profile traces in ``linveh/data/profiles`` (Tables A-7..A-13).

They check the package data against Table A-1 (from ``linveh.data.seed_values``),
the CSV format contract (``index,x_ft,z_ft,flag``), the agreement of the CSV flags
with the repair table of ``PROVENANCE.md``, and that re-running
``_digitize.py`` on the seed text reproduces the files byte for byte.
"""
from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

from linveh.data.seed_values import TABLE_A1

ROOT = Path(__file__).resolve().parents[1]
PROFILES = ROOT / "linveh" / "data" / "profiles"
SEED = Path("/work/shared/seed/000_aa73cd94a4958a08.txt")

#: trace file name -> (surface, lane) key of TABLE_A1
TRACES = {
    "hard_left": ("hard", "left"),
    "hard_trailer": ("hard", "trailer"),
    "hard_right": ("hard", "right"),
    "hard_center": ("hard", "center"),
    "soft_left": ("soft", "left"),
    "soft_center": ("soft", "center"),
    "soft_right": ("soft", "right"),
}
FILES = [f"{n}.csv" for n in TRACES] + ["PROVENANCE.md"]


def read_csv(name):
    with open(PROFILES / f"{name}.csv", newline="", encoding="utf-8") as f:
        rd = csv.reader(f)
        header = next(rd)
        rows = list(rd)
    return header, rows


def provenance_entries():
    """Parse the 'Repairs and interpolated points' table of PROVENANCE.md.

    Returns {trace: [(index, z_ft, flag), ...]}.
    """
    text = (PROFILES / "PROVENANCE.md").read_text(encoding="utf-8").splitlines()
    start = text.index("## Repairs and interpolated points")
    out = {n: [] for n in TRACES}
    header = None
    for line in text[start + 1:]:
        if line.startswith("## "):
            break
        if not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        if header is None:
            header = cells
            continue
        if set(line) <= set("|-"):
            continue
        rec = dict(zip(header, cells))
        out[rec["trace"]].append((int(rec["index"]), float(rec["value used"]), rec["flag"]))
    assert header is not None, "PROVENANCE.md has no repair table"
    return out


@pytest.mark.parametrize("name", list(TRACES))
def test_counts_match_table_a1(name):
    length_ft, spacing_in, n_points = TABLE_A1[TRACES[name]]
    header, rows = read_csv(name)
    assert header == ["index", "x_ft", "z_ft", "flag"]
    assert len(rows) == n_points
    # the trace spans the length of Table A-1 at its spacing
    assert math.isclose((n_points - 1) * spacing_in / 12.0, length_ft, rel_tol=1e-12)


@pytest.mark.parametrize("name", list(TRACES))
def test_csv_parses_uniform_x_no_nan(name):
    _, spacing_in, _ = TABLE_A1[TRACES[name]]
    dx_ft = spacing_in / 12.0
    _, rows = read_csv(name)
    for k, (idx, x, z, flag) in enumerate(rows):
        assert int(idx) == k
        assert abs(float(x) - k * dx_ft) < 1e-6, (name, k, x)
        zf = float(z)
        assert math.isfinite(zf)
        assert len(z.split(".")[1]) == 4  # printed to 4 decimals
        assert flag in ("", "repaired", "interpolated")
    z = [float(r[2]) for r in rows]
    # plausible elevations for the course (ft): hard 6-19.3, soft 0.3-2.5
    lo, hi = (6.0, 19.3) if name.startswith("hard") else (0.3, 2.5)
    assert lo <= min(z) and max(z) <= hi


def rule_candidates():
    """Parse the rule S candidate table of PROVENANCE.md: {trace: {index: decision}}."""
    text = (PROFILES / "PROVENANCE.md").read_text(encoding="utf-8").splitlines()
    start = text.index("Every candidate and the decision (readings: single-digit readings within d of the mean):")
    out = {n: {} for n in TRACES}
    for line in text[start + 1:]:
        if line.startswith("Cells listed as doubtful"):
            break
        if not line.startswith("| ") or line.startswith("| trace"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        out[cells[0]][int(cells[1])] = cells[-1]
    return out


def test_hard_traces_large_isolated_jumps_are_accounted_for():
    """A hard-course point that sticks out from the mean of its neighbours by more than
    0.2 ft (the surveyed hard course moves a few hundredths per point) must be a rule S
    candidate listed in PROVENANCE.md (kept as printed because no single-digit reading
    explains it: the seed reports sharp depressions, cracks, on this course). This is a
    check on the digitizing, not on any statistic the seed prints."""
    cands = rule_candidates()
    for name in ("hard_left", "hard_trailer", "hard_right", "hard_center"):
        z = [float(r[2]) for r in read_csv(name)[1]]
        big = [i for i in range(1, len(z) - 1) if abs(z[i] - 0.5 * (z[i - 1] + z[i + 1])) >= 0.2]
        assert all(i in cands[name] for i in big), (name, big)
        assert len(big) <= 1, (name, big)  # only A-10 row 46 column 7 (`11.4000`)


def _digitize_module():
    import importlib.util
    spec = importlib.util.spec_from_file_location("_digitize", PROFILES / "_digitize.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _pts(values):
    return [dict(z=v, flag="", reason="", printed=f"{v:.4f}", lit=f"{v:.4f}", row=1, col=k + 1)
            for k, v in enumerate(values)]


def test_rule_s_readings_change_one_integer_or_first_decimal_digit():
    D = _digitize_module()
    got = sorted(round(v, 4) for v, *_ in D._readings("1.2000"))
    # 1<->7 in the integer part, 2<->6 in the first decimal; the second decimal is never changed
    assert got == [1.6, 7.2]
    got = sorted(round(v, 4) for v, *_ in D._readings(".8300"))
    assert got == [0.03, 0.33, 0.93]


def test_rule_s_repairs_an_isolated_explainable_spike_only():
    D = _digitize_module()
    base = [1.00, 1.02, 0.98, 1.01, 0.99, 1.03, 1.00, 0.97, 1.01, 1.02, 0.99, 1.00] * 3
    # isolated spike 1.60 (printed) where the terrain is near 1.00: `6`->`0` explains it uniquely
    z = list(base); z[10] = 1.60
    pts = _pts(z)
    rule = D.apply_spike_rule(pts)
    assert pts[10]["flag"] == "repaired" and pts[10]["z"] == pytest.approx(1.00)
    assert [c[0] for c in rule["candidates"]] == [10]
    # a two-point excursion (1.60, 1.60) is not isolated: nothing is touched
    z = list(base); z[10] = z[11] = 1.60
    pts = _pts(z)
    D.apply_spike_rule(pts)
    assert all(p["flag"] == "" for p in pts)
    # an isolated spike no single confusion explains (1.45) is kept as printed
    z = list(base); z[10] = 1.45
    pts = _pts(z)
    rule = D.apply_spike_rule(pts)
    assert pts[10]["z"] == 1.45 and pts[10]["flag"] == ""
    assert rule["candidates"][0][-1].startswith("kept")


def test_rule_s_leaves_nothing_to_repair_in_the_data():
    """Re-applying rule S to the final traces (as read) repairs nothing more."""
    D = _digitize_module()
    if not SEED.exists():
        pytest.skip("seed text not available")
    res = D.digitize(SEED)
    for name, v in res.items():
        pts = v[3]
        before = [(p["z"], p["flag"]) for p in pts]
        again = D.apply_spike_rule(pts)
        assert [(p["z"], p["flag"]) for p in pts] == before, name
        assert all(c[-1].startswith("kept") for c in again["candidates"]), name


@pytest.mark.skipif(not SEED.exists(), reason="seed text not available")
def test_script_reproduces_files_byte_for_byte(tmp_path):
    script = PROFILES / "_digitize.py"
    res = subprocess.run([sys.executable, str(script), str(SEED), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    for fname in FILES:
        assert (tmp_path / fname).read_bytes() == (PROFILES / fname).read_bytes(), fname


def test_script_rejects_unlisted_damage(tmp_path):
    """A cell the generic rules cannot read and that is not in the repair table raises
    ValueError naming the seed line (nothing is guessed silently)."""
    if not SEED.exists():
        pytest.skip("seed text not available")
    text = SEED.read_text(encoding="utf-8").split("\n")
    # damage one clean cell of Table A-13 (first data row)
    i = next(k for k, l in enumerate(text) if l.startswith(".5500\t.6000\t.6200"))
    text[i] = text[i].replace(".6000", ".6O00", 1)
    bad = tmp_path / "seed.txt"
    bad.write_text("\n".join(text), encoding="utf-8")
    res = subprocess.run([sys.executable, str(PROFILES / "_digitize.py"), str(bad), "--out",
                          str(tmp_path / "o")], capture_output=True, text=True, timeout=60)
    assert res.returncode != 0
    assert f"seed line {i + 1}" in res.stderr and "A-13" in res.stderr


def test_hard_center_is_midway_between_left_and_right():
    """The seed (A.1): the 5-inch hard trace was measured midway between the truck's left
    and right traces. At the common 15-inch stations (every third point) it must lie
    close to their mean; a lost or surplus row would offset it by 0.15 ft or more."""
    z = {n: [float(r[2]) for r in read_csv(n)[1]] for n in ("hard_left", "hard_right", "hard_center")}
    dev = [abs(z["hard_center"][3 * j] - 0.5 * (z["hard_left"][j] + z["hard_right"][j]))
           for j in range(len(z["hard_left"]))]
    assert max(dev) < 0.12, max(dev)
