"""Digitize the seven surveyed profile traces of NASA CR-1399 (Tables A-7 to A-13).

Usage::

    python linveh/data/profiles/_digitize.py SEED_TEXT [--out DIR] [--diagnose]

Reads the OCR text of the seed, locates the seven "RAW DATA ELEVATIONS IN FEET"
tables, reads every tab-separated cell row by row (7 values per printed row,
row-major), applies the generic cleanup rules ``GENERIC_RULES`` (which change only
separators and markup, never a digit), then the explicit repair table ``REPAIRS``
keyed by (table, printed row, column), and writes one CSV per trace
(``index,x_ft,z_ft,flag``) and ``PROVENANCE.md`` into DIR (default: the directory
of this script).

Conventions
-----------
* Printed row numbers are 1-based within a table, counting every text line of the
  table that holds a tab (continuation pages continue the count).
* Columns are the 1-based tab-separated cells of that line.
* ``flag`` is ``repaired`` when the value used differs from the literal reading
  (after the generic rules), ``interpolated`` when the value could not be read
  and was interpolated linearly in index from the nearest readable neighbours.
* Every decision is listed in ``REPAIRS`` with the printed text and the reason;
  a cell that the generic rules cannot read and that is not listed raises
  ``ValueError`` (nothing is guessed silently).
* ``DROP_ROWS`` lists the printed lines that are not read as data rows (the two
  5-inch tables print two rows more than their headings and Table A-1).
* Second pass, rule S (``RULE_TEXT``, ``apply_spike_rule``): after the hand repairs and
  before interpolation, every literal reading that is an isolated spike (departure from
  its neighbours' mean above D = 5 sigma of the trace) is repaired only if exactly one
  single-digit OCR confusion (``CONFUSIONS``) of its integer part or first decimal brings
  it within d = 2 sigma of that mean; otherwise the printed value is kept. Every candidate
  and decision is written to ``PROVENANCE.md``. ``FIRST_PASS_WITHDRAWN`` lists the
  first-pass interpolations of cleanly printed values that rule S now judges instead.
* ``--diagnose`` reads leniently (unlisted unreadable cells become interpolated),
  prints the unreadable cells, the count mismatches and the points that stick out
  from their neighbours, and writes nothing; it is the tool used to FIND suspicious
  values, each of which was then decided from the printed text.
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

INTERP = "interp"
LENIENT = False

#: (name, table, heading words that must appear, spacing_in, count of Table A-1)
TRACES = [
    ("hard_left", "A-7", ("LEFT", "HARD", "15"), 15.0, 321),
    ("hard_trailer", "A-8", ("TRAILER", "HARD", "15"), 15.0, 321),
    ("hard_right", "A-9", ("RIGHT", "HARD", "15"), 15.0, 321),
    ("hard_center", "A-10", ("CENTER", "HARD", "5"), 5.0, 961),
    ("soft_left", "A-11", ("LEFT", "SOFT", "15"), 15.0, 241),
    ("soft_center", "A-12", ("CENTER", "5"), 5.0, 721),
    ("soft_right", "A-13", ("RIGHT", "SOFT", "15"), 15.0, 241),
]

GENERIC_RULES = [
    ("G1", "strip markup `<u>`, `</u>`, `<b>`, `</b>`, backslashes and underscores"),
    ("G2", "`,` `•` `-` `+` read as the decimal point (all elevations are positive)"),
    ("G3", "trailing `.` dropped; a leading `.` before a `d.dddd` number dropped (doubled point)"),
    ("G4", "space after a leading point dropped (`. 7400` -> `.7400`); a space between "
           "the integer part and four decimals read as the point (`18 6000` -> `18.6000`)"),
    ("G5", "dropped point: a bare 4-digit cell reads `.dddd`, a bare 5-digit cell `d.dddd`"),
]

# ---------------------------------------------------------------------------
# Repair table: (table, printed row, column) -> (printed text, value used, reason).
# value: a float, INTERP, or a tuple of such (a cell holding more than one value).
# ---------------------------------------------------------------------------
REPAIRS: dict[tuple[str, int, int], tuple[str, object, str]] = {
    ('A-7', 24, 1): ('<u>8</u> •5800', 8.58, 'markup and a bullet for the point; digits 8 5800 (neighbours 8.55, 8.52)'),
    ('A-7', 27, 6): ('<b>7.</b> 7700', 7.77, 'markup splits `7.` and `7700` (neighbours 7.78, 7.71)'),
    ('A-7', 36, 5): ('6850.0.', 6.85, 'point misplaced: digits 6850 read as 6.8500 (neighbours 6.85, 6.85)'),
    ('A-7', 39, 4): ('6./100', 6.71, '`/` for 7 (neighbours 6.70, 6.67)'),
    ('A-7', 41, 2): ('5.5400', 6.64, '`5` for `6` in the integer part and first decimal (issue: `5.5400` among 6.6x values; neighbours 6.66, 6.66)'),
    ('A-7', 42, 1): ('0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0', INTERP, 'garbage `0 0 0 ...`; one lost value in a 7-column row'),
    ('A-7', 42, 2): ('0.0200', 6.62, '`0` for `6` (integer part and first decimal); rows 42-46 print 6 as 0 throughout; neighbours 6.64, 6.61'),
    ('A-7', 42, 3): ('0.0200', 6.62, '`0` for `6` twice, as row 42 column 2'),
    ('A-7', 42, 4): ('0.0000 6.5000', INTERP, 'two overprinted readings (`0.0000`, `6.5000`) in one cell; value not recoverable'),
    ('A-7', 42, 5): ('0.0100', 6.61, '`0` for `6` twice (neighbours 6.61, 6.59)'),
    ('A-7', 43, 1): ('0.2200 6 5200', 6.52, 'overprinted cell; the legible reading `6 5200` (space for the point) is used; neighbours 6.59, 6.57'),
    ('A-7', 43, 2): ('0.00UU 4 5200', INTERP, 'overprinted `0.00UU 4 5200`; value not recoverable'),
    ('A-7', 43, 3): ('6.5/00', 6.57, '`/` for 7'),
    ('A-7', 43, 4): ('0.5200', 6.52, '`0` for `6` in the integer part (all values in this region are 6.xx)'),
    ('A-7', 43, 5): ('0.7500', INTERP, '`0.7500`: 6.75 would be 0.2 ft above both neighbours; digit not recoverable'),
    ('A-7', 43, 6): ('0.5500', 6.55, '`0` for `6` in the integer part'),
    ('A-7', 44, 1): ('6.000', INTERP, '`6.000`: a digit lost'),
    ('A-7', 44, 2): ('6.000', INTERP, '`6.000`: a digit lost'),
    ('A-7', 44, 4): ('6.2000', INTERP, '`6.2000` is 0.2-0.3 ft below both neighbours (6.40, 6.50) in a region that moves 0.05 ft; first decimal not recoverable'),
    ('A-7', 44, 7): ('0.4700', 6.47, '`0` for `6` in the integer part'),
    ('A-7', 45, 1): ('4 2704', INTERP, '`4 2704`: unreadable'),
    ('A-7', 45, 2): ('', INTERP, 'empty cell in a 7-column row: lost value'),
    ('A-7', 45, 3): ('0 1 2 0 U U', INTERP, 'garbage `0 1 2 0 U U`'),
    ('A-7', 45, 4): ('', INTERP, 'empty cell in a 7-column row: lost value'),
    ('A-7', 45, 5): ('2.4100', 6.41, 'integer part misread (`2` for `6`; all values in this region are 6.xx)'),
    ('A-7', 45, 6): ('0.2400', 6.24, '`0` for `6` in the integer part'),
    ('A-7', 45, 7): ('0.3(00', INTERP, '`0.3(00`: one digit unreadable'),
    ('A-7', 46, 1): ('0.0100', INTERP, '`0.0100`: integer part and first decimal misread, first decimal not recoverable (6.61 would be 0.3 ft above neighbours)'),
    ('A-7', 46, 2): ('0.000', INTERP, '`0.000`: digits lost'),
    ('A-7', 46, 3): ('0.000', INTERP, '`0.000`: digits lost'),
    ('A-7', 46, 4): ('0.3100', 6.31, '`0` for `6` in the integer part'),
    ('A-7', 46, 5): ('0.2000', 6.2, '`0` for `6` in the integer part'),
    ('A-7', 46, 6): ('0.2700', 6.27, '`0` for `6` in the integer part'),
    ('A-8', 24, 6): ('.8•3.900', 8.39, 'doubled point and a bullet: digits 8 3900 (neighbours 8.42, 8.33)'),
    ('A-8', 27, 1): ('.8600', 7.86, 'integer part `7` dropped (neighbours 7.87, 7.84)'),
    ('A-8', 42, 7): ('0.5400', 6.54, '`0` for `6` in the integer part (neighbours 6.59, 6.57)'),
    ('A-8', 43, 1): ('6.5/00', 6.57, '`/` for 7'),
    ('A-8', 43, 7): ('5.5100', 6.51, '`5` for `6` in the integer part (neighbours 6.45, 6.52)'),
    ('A-8', 44, 1): ('0.5200', 6.52, '`0` for `6` in the integer part'),
    ('A-8', 44, 4): ('6.4890', 6.48, 'five decimals printed (`6.4890`); every value ends in 00, the trailing `90` is noise; 6.48 kept from the first two decimals'),
    ('A-8', 44, 5): ('0.4000', 6.4, '`0` for `6` in the integer part'),
    ('A-8', 44, 6): ('0.4500', 6.45, '`0` for `6` in the integer part'),
    ('A-8', 44, 7): ('0.4000', 6.4, '`0` for `6` in the integer part'),
    ('A-8', 45, 7): ('0.3600', 6.36, '`0` for `6` in the integer part'),
    ('A-9', 27, 7): ('1.5600', 7.56, '`1` for `7` in the integer part (issue: `1.5600` for 7.5600; neighbours 7.56, 7.51)'),
    ('A-9', 36, 1): ('<b>6</b> ,6500', 6.65, 'markup and a comma for the point'),
    ('A-9', 42, 2): ('_ <b>6.</b> 4200', 6.42, 'markup splits `6.` and `4200`'),
    ('A-9', 45, 1): ('', INTERP, 'empty first cell: the row prints 6 values, one lost'),
    ('A-10', 1, 1): ('10 1400', 19.14, '`10` for `19` (1 for 9) in the integer part; neighbour 19.08'),
    ('A-10', 2, 1): ('19 0800', INTERP, '`19 0800` (19.08) is 0.1 ft above both neighbours (19.00, 18.97); digits not recoverable'),
    ('A-10', 3, 1): ('19 9200', INTERP, '`19 9200`: integer part and first decimal misread (between 18.84 and 18.80)'),
    ('A-10', 3, 3): ('19 7000', INTERP, '`19 7000`: 18.70 would break the trend (18.80, 18.76); digit not recoverable'),
    ('A-10', 3, 4): ('19 7600', 18.76, '`19` for `18` (9 for 8) in the integer part, as in the rest of rows 3-4'),
    ('A-10', 3, 5): ('19 7400', 18.74, '`19` for `18` in the integer part'),
    ('A-10', 3, 6): ('19 7200', 18.72, '`19` for `18` in the integer part'),
    ('A-10', 3, 7): ('19 7000', 18.7, '`19` for `18` in the integer part'),
    ('A-10', 4, 1): ('10 4000', INTERP, '`10 4000`: integer part and first decimal misread'),
    ('A-10', 4, 2): ('10.0000', INTERP, '`10.0000`: integer part and first decimal misread'),
    ('A-10', 4, 3): ('19 6200', 18.62, '`19` for `18` in the integer part'),
    ('A-10', 4, 4): ('18 4100', INTERP, '`18 4100` (18.41) is 0.2 ft below its neighbours; first decimal not recoverable'),
    ('A-10', 4, 5): ('10 5000', INTERP, '`10 5000`: integer part misread and value not recoverable'),
    ('A-10', 4, 6): ('10 6700', INTERP, '`10 6700`: integer part misread and value not recoverable'),
    ('A-10', 4, 7): ('10.7000', INTERP, '`10.7000`: integer part misread and value not recoverable'),
    ('A-10', 6, 1): ('10.3/00', INTERP, '`10.3/00`: integer part misread; 18.37 would be below the following 18.50'),
    ('A-10', 6, 5): ('10.4200', 18.42, '`10` for `18` in the integer part (neighbours 18.40, 18.37)'),
    ('A-10', 6, 7): ('18.5700', INTERP, '`18.5700` is 0.2 ft above both neighbours (18.37, 18.35); a digit misread (3/5), not recoverable'),
    ('A-10', 7, 1): ('18.5000', INTERP, '`18.5000` is 0.15 ft above both neighbours (18.37, 18.35); a digit misread, not recoverable'),
    ('A-10', 7, 4): ('18.5000', INTERP, '`18.5000` is 0.2 ft above both neighbours (18.32, 18.28); not recoverable'),
    ('A-10', 7, 7): ('13.2300', 18.23, '`13` for `18` in the integer part (neighbours 18.28, 18.19)'),
    ('A-10', 107, 2): ('.6.7.900', 6.79, 'doubled points: digits 6 7900 (neighbours 6.77, 6.80)'),
    ('A-10', 122, 1): ('5.5600', 6.56, '`5` for `6` in the integer part (neighbours 6.56, 6.58)'),
    ('A-10', 128, 3): ('<b>6</b> •5500.', 6.55, 'markup, bullet for the point and a trailing point'),
    ('A-10', 140, 1): ('6.1.600', 6.16, 'doubled point: digits 6 1600'),
    ('A-11', 3, 4): ('• <u>7</u> 500', 0.75, 'markup and a bullet for the point: digits 7500'),
    ('A-11', 3, 6): ('•77 <u>0</u> 0', 0.77, 'markup and a bullet for the point: digits 7700'),
    ('A-11', 9, 3): ('.73.0.0', 0.73, 'doubled points: digits 7300 (neighbours .76, .71)'),
    ('A-11', 12, 2): ('', INTERP, 'empty cell in a 7-column row: lost value'),
    ('A-11', 12, 3): ('<b>970</b> 0', 0.97, 'markup splits `970` and `0`; leading point dropped'),
    ('A-11', 13, 1): ('• 990U', 0.99, 'bullet for the point and `U` for `0`'),
    ('A-11', 21, 4): ('1.60.00', 1.6, 'doubled point: digits 1 6000'),
    ('A-11', 33, 7): ('<b>▲9400</b>', 0.94, '`▲` for the point'),
    ('A-12', 1, 4): ('•200', INTERP, '`•200`: a digit lost'),
    ('A-12', 24, 7): ('- 3600', 0.86, '`3` for `8` (neighbours .75, .77)'),
    ('A-12', 26, 6): ('-0100', 0.91, '`0` for `9` in the first decimal (neighbours .89, 1.04)'),
    ('A-12', 27, 7): ('0000', 0.9, '`.0000` impossible (elevations 0.5-2.3 ft); `0` for `9` in the first decimal (neighbours .94, .85)'),
    ('A-12', 30, 3): ('780.0', 0.78, 'point misplaced: digits 7800 (neighbours .99, .75)'),
    ('A-12', 33, 3): ('• 0400 8400', INTERP, 'two overprinted readings (`• 0400`, `8400`) in one cell; not recoverable'),
    ('A-12', 33, 4): ('.0000', 0.9, '`.0000` impossible; `0` for `9` in the first decimal (neighbours .91, .97)'),
    ('A-12', 34, 5): ('0050', 0.805, '`0` for `8` in the first decimal (`.0050`; neighbours .90, .70)'),
    ('A-12', 36, 2): ('0900', INTERP, '`0900`: integer part or first decimal lost (neighbours 1.07, 1.20); not recoverable'),
    ('A-12', 37, 2): ('• 2000', INTERP, '`• 2000` (.20) impossible here (neighbours 1.02, .77); not recoverable'),
    ('A-12', 39, 3): ('• 9000 1 2100', INTERP, 'two overprinted readings (`• 9000`, `1 2100`) in one cell; not recoverable'),
    ('A-12', 39, 6): ('1 2 7 0 0', 1.27, 'spaces between the digits 1 2 7 0 0'),
    ('A-12', 43, 6): ('1 3 3 0 0', 1.33, 'spaces between the digits 1 3 3 0 0'),
    ('A-12', 69, 7): ('1.0900', INTERP, '`1.0900` 0.4 ft below both neighbours (1.51, 1.48); no loop digit for `0` (6, 8, 9) fits; not recoverable'),
    ('A-12', 71, 6): ('1.0000', 1.6, '`0` for `6` in the first decimal (neighbours 1.46, 1.50)'),
    ('A-12', 72, 7): ('1.4/00', 1.47, '`/` for 7'),
    ('A-12', 76, 3): ('0000', 0.9, '`.0000` impossible; `0` for `9` in the first decimal (neighbours .95, 1.00)'),
    ('A-12', 92, 1): ('1 0000', 1.9, '`0` for `9` in the first decimal; rows 92-94 print 9 as 0 (neighbours 1.74, 2.00)'),
    ('A-12', 92, 2): ('1 0200', 1.92, '`0` for `9` in the first decimal'),
    ('A-12', 92, 3): ('1.0000', 1.9, '`0` for `9` in the first decimal'),
    ('A-12', 92, 5): ('1.0900', 1.99, '`0` for `9` in the first decimal'),
    ('A-12', 92, 6): ('1.0000', 1.9, '`0` for `9` in the first decimal'),
    ('A-12', 92, 7): ('1 0700', 1.97, '`0` for `9` in the first decimal'),
    ('A-12', 93, 1): ('1.0000', 1.9, '`0` for `9` in the first decimal (neighbours 1.97, 1.92)'),
    ('A-12', 94, 1): ('1.9990', 1.99, 'five decimals printed (`1.9990`); trailing digit noise, 1.99 from the first two decimals'),
    ('A-12', 94, 4): ('1.0400', 1.94, '`0` for `9` in the first decimal (neighbours 1.91, 2.04)'),
    ('A-12', 94, 5): ('1.0000', 1.9, '`0` for `9` in the first decimal (neighbours 1.91, 2.04)'),
    ('A-12', 98, 5): ('1.0000', 1.8, '`0` for `8` in the first decimal (neighbours 1.76, 1.82)'),
    ('A-12', 98, 6): ('1.0200', 1.82, '`0` for `8` in the first decimal'),
    ('A-12', 98, 7): ('1.0000', 1.8, '`0` for `8` in the first decimal'),
    ('A-12', 99, 5): ('1.0000', 1.6, '`0` for `6` in the first decimal (neighbours 1.74, 1.62)'),
    ('A-12', 100, 1): ('1. 3000', 1.3, 'space after the point'),
    ('A-12', 100, 6): ('1.0000', INTERP, '`1.0000` 0.2-0.5 ft below both neighbours (1.50, 1.20); no loop digit fits; not recoverable'),
    ('A-12', 101, 2): ('1. (200', INTERP, '`1. (200`: one digit unreadable'),
    ('A-12', 102, 4): ('1.0100', 1.61, '`0` for `6` in the first decimal (neighbours 1.50, 1.57)'),
    ('A-12', 102, 5): ('1.0100', 1.61, '`0` for `6` in the first decimal'),
    ('A-12', 103, 7): ('1.000', INTERP, '`1.000`: a digit lost'),
}

#: First-pass interpolations of cleanly printed values withdrawn by the second pass: the
#: printed text reads as a number by the generic rules, lies in the course's range and its
#: row shows no other misprint, and the first pass's only ground was the departure from
#: the neighbours. Under rule S such a value is judged like every literal reading (it is a
#: candidate; no single-digit reading fits, so the printed value is kept).
#: (table, printed row, column) -> (printed text, first-pass decision and reason)
FIRST_PASS_WITHDRAWN: dict[tuple[str, int, int], tuple[str, str]] = {
    ('A-10', 43, 3): ('12 2000', 'interpolated: ' + '`12 2000` (12.20) is 0.1 ft below both neighbours (12.31, 12.27); first decimal not recoverable'),
    ('A-10', 46, 7): ('11.4000', 'interpolated: ' + '`11.4000` is 0.3 ft below both neighbours (11.72, 11.70); first decimal not recoverable'),
    ('A-12', 75, 6): ('1.9100', 'interpolated: ' + '`1.9100` 0.6-0.9 ft above both neighbours (1.04, 1.49); not recoverable'),
}

#: Printed lines that are not data rows: (table, printed row) -> reason. The two 5-inch
#: tables print 14 values (two rows of 7) more than their own headings and Table A-1
#: (A-10: 140 lines = 975 values for 961; A-12: 105 lines = 735 values for 721).
_FOOT = ("last line of a printed page (followed by a continuation header or the next table), "
         "unreadable in most of its cells; read as OCR of the page foot, not a data row. ")
DROP_ROWS: dict[tuple[str, int], str] = {
    ("A-10", 5): ("incomplete line: 5 entries in 7 cells (cells 3-4 empty), only 3 of them "
                  "readable (18.53, 18.37, 18.37); every data row of the table has 7 entries except "
                  "the last (961 = 137 x 7 + 2). Rows 5, 6, 7 were weighed (second pass): row 7 is "
                  "not the surplus (without it row 6 ends at 18.37 and row 8 starts at 18.19, "
                  "0.09 ft per point where the table falls 0.02); rows 5 and 6 cannot both be data "
                  "(row 5 ends at 18.37, row 6 restarts at 18.50). Without row 5, row 6's five readable "
                  "values (18.50 18.48 18.40 18.42 18.37) continue row 4's 18.62 at 0.02 ft per point "
                  "into row 7 (18.35 18.32), and row 6 has all 7 entries; without row 6 instead, "
                  "row 5 would need 0.032 ft per point across its empty cells and sit flat at its end. "
                  "Row 5 is dropped. The two choices differ only at points 28-34 "
                  "(under 0.02 ft at the 15-inch stations 30 and 33)."),
    ("A-10", 50): _FOOT + "With it the trace is flat for 7 points (11.20 -> 11.27) while the rows "
                  "around fall 0.02 ft per point; without it row 49 (11.41) joins row 51 (11.27) on that slope.",
    ("A-12", 49): _FOOT + "Same position and kind of damage as A-10 row 50 (only one cell reads as a number, `10040`).",
    ("A-12", 105): _FOOT + "Last line of the table; only 2 of its 7 cells read as numbers.",
}

_NUM = re.compile(r"\d{0,2}\.\d{4}")


def generic_clean(cell):
    """Apply the generic rules to one printed cell; return (text, rules applied)."""
    rules = []
    t = re.sub(r"</?[ub]>", "", cell)
    t2 = t.replace("\\", "").replace("_", "")
    if t2 != cell:
        rules.append("G1")
    t = t2
    t2 = re.sub(r"[,•\-+]", ".", t)
    if t2 != t:
        rules.append("G2")
    t = t2.strip()
    t2 = t.rstrip(".").strip()
    t2 = re.sub(r"^\.(\d{1,2}\.\d{4})$", r"\1", t2)
    if t2 != t:
        rules.append("G3")
    t = t2
    t2 = re.sub(r"^\.\s+(\d{4})$", r".\1", t)
    t2 = re.sub(r"^(\d{1,2}) (\d{4})$", r"\1.\2", t2)
    if t2 != t:
        rules.append("G4")
    t = t2
    if re.fullmatch(r"\d{4}", t):
        t, _ = "." + t, rules.append("G5")
    elif re.fullmatch(r"\d{5}", t):
        t, _ = t[0] + "." + t[1:], rules.append("G5")
    return t, rules


def find_tables(lines):
    """Return {table: (heading lines, [(line number, text), ...])} for A-7..A-13."""
    points = [i for i, l in enumerate(lines) if re.search(r"^\W*\d+ POINTS\s*$", l)]
    if len(points) != len(TRACES):
        raise ValueError(f"seed text: expected {len(TRACES)} 'N POINTS' lines, found {len(points)}")
    end_all = next(i for i, l in enumerate(lines) if i > points[-1] and "Table A-14" in l)
    out = {}
    for k, (name, table, words, spacing, count) in enumerate(TRACES):
        p = points[k]
        head = [lines[j] for j in range(p - 4, p + 1) if lines[j].strip()]
        htext = " ".join(head).upper()
        if f"{count} POINTS" not in htext:
            raise ValueError(f"seed text line {p + 1}: table {table} heading does not say {count} POINTS")
        missing = [w for w in words if w not in htext]
        if missing:
            raise ValueError(f"seed text line {p + 1}: table {table} heading lacks {missing}: {htext!r}")
        stop = points[k + 1] - 4 if k + 1 < len(points) else end_all
        rows, ignored = [], []
        for j in range(p + 1, stop):
            if "\t" in lines[j]:
                rows.append((j + 1, lines[j]))
            elif lines[j].strip():
                ignored.append((j + 1, lines[j].strip()))
        out[table] = (head, rows, ignored)
    return out


def read_table(table, rows):
    """Read one table; return list of dicts (value, flag, provenance info)."""
    pts, generic, used, dropped = [], [], set(), []
    for r, (lineno, text) in enumerate(rows, start=1):
        if (table, r) in DROP_ROWS:
            dropped.append((r, lineno, text, DROP_ROWS[(table, r)]))
            continue
        cells = text.split("\t")
        while cells and not cells[-1].strip():
            cells.pop()
        for c, cell in enumerate(cells, start=1):
            key = (table, r, c)
            lit, rules = generic_clean(cell)
            literal = float(lit) if _NUM.fullmatch(lit) else None
            if key in REPAIRS:
                used.add(key)
                printed, val, reason = REPAIRS[key]
                if printed != cell.strip():
                    raise ValueError(f"REPAIRS{key}: printed text {printed!r} != seed line {lineno} cell {cell.strip()!r}")
                vals = val if isinstance(val, tuple) else (val,)
                for v in vals:
                    if v == INTERP:
                        flag = "interpolated"
                    else:
                        flag = "" if (len(vals) == 1 and literal is not None and abs(v - literal) < 5e-5) else "repaired"
                    pts.append(dict(z=None if v == INTERP else float(v), flag=flag, row=r, col=c,
                                    printed=cell.strip(), reason=reason, line=lineno))
                continue
            if key in FIRST_PASS_WITHDRAWN:
                used.add(key)
                if key in REPAIRS or FIRST_PASS_WITHDRAWN[key][0] != cell.strip() or literal is None:
                    raise ValueError(f"FIRST_PASS_WITHDRAWN{key}: not a readable unlisted cell "
                                     f"{FIRST_PASS_WITHDRAWN[key][0]!r} (seed line {lineno}: {cell.strip()!r})")
            if literal is None and LENIENT:
                print(f"UNREAD {table} r{r} c{c} line {lineno}: {cell.strip()!r}")
                pts.append(dict(z=None, flag="interpolated", row=r, col=c, printed=cell.strip(), reason="?", line=lineno))
                continue
            if literal is None:
                raise ValueError(f"seed line {lineno} (table {table}, row {r}, column {c}): "
                                 f"cannot read {cell.strip()!r}; add it to REPAIRS")
            if rules:
                generic.append((table, r, c, cell.strip(), lit, "+".join(rules)))
            pts.append(dict(z=literal, flag="", row=r, col=c, printed=cell.strip(), reason="", line=lineno,
                            lit=lit))
    unused = [k for k in list(REPAIRS) + list(FIRST_PASS_WITHDRAWN) if k[0] == table and k not in used]
    if unused:
        raise ValueError(f"REPAIRS entries not matching any cell: {unused}")
    bad = [k for k in DROP_ROWS if k[0] == table and not 1 <= k[1] <= len(rows)]
    if bad:
        raise ValueError(f"DROP_ROWS entries outside table {table}: {bad}")
    return pts, generic, dropped


# ---------------------------------------------------------------------------
# Second pass: a uniform rule for suspicious single values (rule S).
# ---------------------------------------------------------------------------
#: Digit confusions the rule may undo, each seen in a hand repair of these tables
#: (symmetric: a degraded character is read as the other one in either direction).
CONFUSIONS = [
    ("0", "6", "A-7 rows 42-46 (`0.5200` for 6.52), A-12 rows 71, 99, 102 (`1.0000` for 1.60)"),
    ("0", "8", "A-10 rows 4-6 (`10` for `18`), A-12 rows 34, 98 (`1.0000` for 1.80)"),
    ("0", "9", "A-10 row 1 (`10` for `19`), A-12 rows 26, 27, 33, 76, 92-94 (`1.0000` for 1.90)"),
    ("3", "8", "A-12 row 24 column 7 (`.3600` for .86), A-10 row 7 column 7 (`13` for `18`)"),
    ("5", "6", "A-7 row 41, A-8 row 43, A-10 row 122 (`5.5600` for 6.56)"),
    ("1", "7", "A-9 row 27 column 7 (`1.5600` for 7.56)"),
    ("8", "9", "A-10 row 3 (`19` for `18`)"),
    ("2", "6", "A-7 row 45 column 5 (`2.4100` for 6.41)"),
]
_PARTNERS: dict[str, set[str]] = {}
for _a, _b, _ev in CONFUSIONS:
    _PARTNERS.setdefault(_a, set()).add(_b)
    _PARTNERS.setdefault(_b, set()).add(_a)

#: D = SPIKE_K_D * sigma (candidate threshold), d = SPIKE_K_d * sigma (acceptance window)
SPIKE_K_D = 5.0
SPIKE_K_d = 2.0

#: Cells the first pass listed as doubtful; PROVENANCE.md reports the rule's verdict on each.
DOUBTFUL = [("A-9", 1, 7), ("A-8", 10, 5), ("A-10", 49, 3), ("A-10", 49, 4), ("A-10", 49, 5),
            ("A-10", 49, 6), ("A-10", 49, 7), ("A-11", 8, 2), ("A-12", 99, 2), ("A-12", 99, 3)]

RULE_TEXT = (
    "Rule S, decided and written down before any statistic of the traces (RMS, C, PSD, "
    "Table A-4) was computed, and applied by the script identically to all seven traces, "
    "after the hand repairs above and before interpolation. Only literal readings (cells "
    "read by the generic rules and not in the hand repair table) are judged.\n\n"
    "1. Neighbour mean m_i: linear interpolation in index between the nearest values on "
    "either side that are not interpolated (normally the mean of the two neighbours); "
    "departure e_i = z_i - m_i.\n"
    "2. Smoothness scale of the trace, sigma = 1.4826 x median |e_i| over the literal readings "
    "whose two neighbours are literal readings too (the unsuspicious part of the same trace; "
    "the median makes it insensitive to the few misreadings). It is measured per trace, "
    "hence per course and spacing (table below).\n"
    "3. Candidate: a literal reading with |e_i| > D = 5 sigma that is isolated, i.e. |e_i| "
    "is strictly larger than the |e| of both its neighbours (a single-point spike; at a step "
    "or a two-point excursion two neighbours share the largest departure and nothing is a "
    "candidate). 5 sigma is far outside the ordinary point-to-point variation of the trace; "
    "real single-point features do reach it (the soft course is rough), which is why being a "
    "candidate never changes a value by itself.\n"
    "4. Readings: every text obtained from the printed digits by replacing ONE digit of the "
    "integer part or of the first decimal by a confusion partner from the list below (each pair "
    "is seen in a hand repair of these same tables). The second decimal is never changed: such "
    "a misreading moves the value by less than 0.1 ft, the size of real single-point features "
    "(the seed: sharp depressions, cracks about 1 inch wide every 4 ft on the hard course; "
    "sigma = 0.045-0.067 ft on the soft course), so the neighbours cannot tell it from terrain.\n"
    "5. Decision: the candidate is repaired (flag `repaired`) if exactly one reading lies "
    "within d = 2 sigma of m_i (an ordinary point of that trace); if none or several do, the "
    "printed value is kept. (A literal reading is by definition readable, so the case "
    "'printed text also damaged: interpolate' cannot arise here; every damaged cell is in the "
    "hand repair table.)\n"
    "6. Steps 1-5 are repeated on the updated trace until no further repair is made."
)


def _readings(lit):
    """All texts from ``lit`` (e.g. ``1.2000``) with one integer or first-decimal digit
    replaced by a confusion partner; returns [(value, from digit, to digit, position)]."""
    point = lit.index(".")
    positions = [k for k in range(point) if lit[k].isdigit()] + [point + 1]
    out = []
    for k in positions:
        where = "integer part" if k < point else "first decimal"
        for b in sorted(_PARTNERS.get(lit[k], ())):
            t = lit[:k] + b + lit[k + 1:]
            out.append((float(t), lit[k], b, where))
    return out


def _departures(pts):
    """e_i = z_i - m_i for every point with a value and valued points on both sides (else None)."""
    n = len(pts)
    has = [p["z"] is not None for p in pts]
    e, m = [None] * n, [None] * n
    for i in range(1, n - 1):
        if not has[i]:
            continue
        lo = next((k for k in range(i - 1, -1, -1) if has[k]), None)
        hi = next((k for k in range(i + 1, n) if has[k]), None)
        if lo is None or hi is None:
            continue
        m[i] = pts[lo]["z"] + (i - lo) / (hi - lo) * (pts[hi]["z"] - pts[lo]["z"])
        e[i] = round(pts[i]["z"] - m[i], 9)
    return e, m


def apply_spike_rule(pts):
    """Apply rule S (``RULE_TEXT``) in place to one trace (hand repairs applied, not yet
    interpolated). Returns a dict with sigma_ft, D_ft, d_ft and the list of candidates
    (index, printed, value read, m_ft, e_ft, qualifying readings, decision)."""
    lit_ok = [p["reason"] == "" and p["z"] is not None for p in pts]
    e, m = _departures(pts)
    clean = [abs(pts[i]["z"] - 0.5 * (pts[i - 1]["z"] + pts[i + 1]["z"]))
             for i in range(1, len(pts) - 1) if lit_ok[i - 1] and lit_ok[i] and lit_ok[i + 1]]
    clean.sort()
    k = len(clean)
    med = clean[k // 2] if k % 2 else 0.5 * (clean[k // 2 - 1] + clean[k // 2])
    sigma = 1.4826 * med
    D, d = SPIKE_K_D * sigma, SPIKE_K_d * sigma
    decisions = {}
    while True:
        e, m = _departures(pts)
        changed = False
        for i in range(1, len(pts) - 1):
            if not lit_ok[i] or e[i] is None or abs(e[i]) <= D:
                continue
            if any(e[j] is not None and abs(e[j]) >= abs(e[i]) for j in (i - 1, i + 1)):
                continue
            p = pts[i]
            fits = [r for r in _readings(p["lit"]) if abs(r[0] - m[i]) <= d]
            if len(fits) == 1:
                v, a, b, where = fits[0]
                p["reason"] = (f"rule S: `{p['lit']}` departs {e[i]:+.3f} ft from its neighbours' mean "
                               f"{m[i]:.3f} (D = {D:.3f}); the only single-digit reading within "
                               f"d = {d:.3f} ft of it is `{a}`->`{b}` in the {where}")
                decisions[i] = (p["printed"], p["z"], m[i], e[i], fits, f"repaired to {v:.2f}")
                p["z"], p["flag"] = v, "repaired"
                lit_ok[i] = False
                changed = True
            else:
                decisions[i] = (p["printed"], p["z"], m[i], e[i], fits,
                                "kept (no reading fits)" if not fits else f"kept ({len(fits)} readings fit)")
        if not changed:
            break
    # drop decisions about points that stopped being candidates after a neighbour's repair
    e, m = _departures(pts)
    final = []
    for i, dec in sorted(decisions.items()):
        if pts[i]["flag"] == "repaired" or (e[i] is not None and abs(e[i]) > D and not any(
                e[j] is not None and abs(e[j]) >= abs(e[i]) for j in (i - 1, i + 1))):
            final.append((i,) + dec)
    return dict(sigma_ft=sigma, D_ft=D, d_ft=d, n_clean=k, candidates=final, e=e, m=m)


def interpolate(pts):
    """Fill z of interpolated points linearly in index from readable neighbours."""
    known = [i for i, p in enumerate(pts) if p["z"] is not None]
    for i, p in enumerate(pts):
        if p["z"] is None:
            lo = max((k for k in known if k < i), default=None)
            hi = min((k for k in known if k > i), default=None)
            if (lo is None or hi is None) and LENIENT:
                p["z"] = 0.0
                continue
            if lo is None or hi is None:
                raise ValueError(f"cannot interpolate point {i} at the end of the trace")
            w = (i - lo) / (hi - lo)
            p["z"] = round(pts[lo]["z"] + w * (pts[hi]["z"] - pts[lo]["z"]), 4)


def digitize(seed_path):
    """Return {name: (table, heading, spacing_in, pts, generic, ignored, dropped)}."""
    lines = Path(seed_path).read_text(encoding="utf-8").split("\n")
    tables = find_tables(lines)
    result = {}
    for name, table, words, spacing, count in TRACES:
        head, rows, ignored = tables[table]
        pts, generic, dropped = read_table(table, rows)
        if len(pts) != count and LENIENT:
            print(f"COUNT {table}: {len(pts)} vs {count}")
        elif len(pts) != count:
            raise ValueError(f"table {table} ({name}): read {len(pts)} values, Table A-1 says {count}")
        rule = apply_spike_rule(pts)
        interpolate(pts)
        result[name] = (table, head, spacing, pts, generic, ignored, dropped, rule)
    return result


def write_outputs(result, out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name, (table, head, spacing, pts, *_rest) in result.items():
        dx = spacing / 12.0
        with open(out / f"{name}.csv", "w", encoding="utf-8", newline="\n") as f:
            f.write("index,x_ft,z_ft,flag\n")
            for i, p in enumerate(pts):
                f.write(f"{i},{i * dx:.6f},{p['z']:.4f},{p['flag']}\n")
    (out / "PROVENANCE.md").write_text(provenance(result), encoding="utf-8")


def _md(s):
    return str(s).replace("|", "\\|").replace("\t", " ")


def provenance(result):
    L = ["# Provenance of the digitized profile traces", "",
         "Generated by `linveh/data/profiles/_digitize.py` from the seed OCR text "
         "(NASA CR-1399, Appendix A, Tables A-7 to A-13, \"RAW DATA ELEVATIONS IN FEET\"). "
         "Do not edit by hand: edit the repair table in the script and re-run it.", "",
         "## Sources", "",
         "| trace | table | heading as printed (OCR) | spacing (in) | points (Table A-1) |",
         "|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, *_r) in result.items():
        L.append(f"| {name} | {table} | {_md(' / '.join(h.strip('# ').strip() for h in head))} | {spacing:g} | {len(pts)} |")
    L += ["", ASSIGNMENT_NOTE, "", "## Reading rules", "",
          "Values are read row by row, 7 per printed row (row-major); x_ft = index * spacing. "
          "Printed row numbers are 1-based within a table and count every text line of the table "
          "holding a tab (continuation pages continue the count); columns are the tab-separated cells. "
          "Generic rules, which change only separators and markup, never a digit:", ""]
    L += [f"- {k}: {v}" for k, v in GENERIC_RULES]
    L += ["", "Values read by the generic rules are not flagged (they are listed at the end). "
          "Every other value that differs from its literal reading is in the repair table "
          "below (flag `repaired`); every value that could not be read is interpolated linearly "
          "in index between the nearest readable neighbours (flag `interpolated`). Repairs are "
          "justified by the printed text and its neighbours only (digit shape, decimal point, "
          "column count, smooth trend), never by the statistics they produce. Recurring repairs: "
          "(a) rows 42-46 of A-7 and 42-45 of A-8 print the digit 6 as 0 (or 5): every value there "
          "is 6.xx, so a leading `0.`/`5.` is read `6.`; (b) in A-12 a `0` in the first decimal "
          "among larger neighbours is a closed-loop digit (6, 8 or 9) read as 0; the digit used is "
          "the one that brings the value closest to the mean of the nearest values on either side "
          "that are not themselves misread (a tie in A-12 row 92 column 2 is broken by the rest "
          "of that line, which prints 9 as 0); when no such digit comes within 0.15 ft of that "
          "mean, the value is interpolated instead; (c) a cell holding two overprinted readings, "
          "an empty cell inside a 7-column row, or a cell with digits missing is interpolated.", ""]
    L += rule_section(result)
    L += ["## Repairs and interpolated points", "",
          "| trace | index | table | row | column | printed | value used | flag | reason |",
          "|---|---|---|---|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, *_r) in result.items():
        for i, p in enumerate(pts):
            if p["flag"]:
                L.append(f"| {name} | {i} | {table} | {p['row']} | {p['col']} | `{_md(p['printed']) or '(empty)'}` "
                         f"| {p['z']:.4f} | {p['flag']} | {_md(p['reason'])} |")
    L += ["", "## Cells read without change of value but listed in the repair table", "",
          "| trace | table | row | column | printed | value used | reason |", "|---|---|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, *_r) in result.items():
        for p in pts:
            if not p["flag"] and p["reason"]:
                L.append(f"| {name} | {table} | {p['row']} | {p['col']} | `{_md(p['printed'])}` | {p['z']:.4f} | {_md(p['reason'])} |")
    L += ["", "## Printed lines not read as data rows", "",
          "The two 5-inch tables print two rows of 7 values more than their headings and "
          "Table A-1 (A-10: 140 lines, 975 values, for 961 POINTS; its last line holds "
          "961 mod 7 = 2 values, so the surplus rows lie inside the table; A-12: 105 lines, "
          "735 values, for 721 POINTS). No row is duplicated (no two rows share 4 of 7 values). "
          "The lines below are not read. Check made afterwards (not used to choose): with "
          "them dropped, the hard center trace at the 15-inch stations equals the mean of the "
          "hard left and right traces within 0.11 ft (median 0.025 ft; the largest deviations lie in "
          "the repaired last rows of A-7) over the whole 400 ft (the seed: the "
          "seventh trace was midway between the truck traces); with them kept it is offset "
          "by one row (0.15-0.3 ft) after row 5 and by two rows after row 50.", "",
          "| trace | table | row | seed line | printed | reason |", "|---|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, generic, ignored, dropped, *_r) in result.items():
        for (r, ln, text, reason) in dropped:
            L.append(f"| {name} | {table} | {r} | {ln} | `{_md(text)}` | {_md(reason)} |")
    L += ["", "## Ignored non-data lines inside the tables", ""]
    for name, (table, head, spacing, pts, generic, ignored, dropped, *_r) in result.items():
        for ln, t in ignored:
            L.append(f"- {table} seed line {ln}: `{_md(t)}`")
    L += ["", "## Values read by the generic rules", "",
          "| trace | table | row | column | printed | read as | rules |", "|---|---|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, generic, *_r) in result.items():
        for (t, r, c, printed, lit, rules) in generic:
            L.append(f"| {name} | {t} | {r} | {c} | `{_md(printed)}` | {lit} | {rules} |")
    return "\n".join(L) + "\n"


def rule_section(result):
    """PROVENANCE.md lines describing rule S and every decision it made."""
    L = ["## Rule S: suspicious single values (second pass)", "", RULE_TEXT, "",
         "Confusion pairs allowed, with the hand repair where each is seen:", ""]
    L += [f"- `{a}` <-> `{b}`: {ev}" for a, b, ev in CONFUSIONS]
    L += ["", "Scale and thresholds per trace (sigma from the literal readings with literal neighbours):", "",
          "| trace | spacing (in) | points used for sigma | sigma (ft) | D = 5 sigma (ft) | d = 2 sigma (ft) | candidates | repaired |",
          "|---|---|---|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, generic, ignored, dropped, rule) in result.items():
        nrep = sum(c[-1].startswith("repaired") for c in rule["candidates"])
        L.append(f"| {name} | {spacing:g} | {rule['n_clean']} | {rule['sigma_ft']:.4f} | {rule['D_ft']:.3f} "
                 f"| {rule['d_ft']:.3f} | {len(rule['candidates'])} | {nrep} |")
    L += ["", "Every candidate and the decision (readings: single-digit readings within d of the mean):", "",
          "| trace | index | table | row | column | printed | value read | neighbour mean (ft) | departure (ft) | readings within d | decision |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (table, head, spacing, pts, generic, ignored, dropped, rule) in result.items():
        for (i, printed, z, m, e, fits, dec) in rule["candidates"]:
            fr = ", ".join(f"{v:.2f} (`{a}`->`{b}`, {w})" for v, a, b, w in fits) or "none"
            L.append(f"| {name} | {i} | {table} | {pts[i]['row']} | {pts[i]['col']} | `{_md(printed)}` | {z:.4f} "
                     f"| {m:.3f} | {e:+.3f} | {fr} | {dec} |")
    L += ["", "Cells listed as doubtful by the first pass, and the rule's verdict:", "",
          "| table | row | column | printed | value used | departure (ft) | D (ft) | verdict |", "|---|---|---|---|---|---|---|---|"]
    for (t, r, c) in DOUBTFUL:
        name = next(n for n, v in result.items() if v[0] == t)
        pts, rule = result[name][3], result[name][7]
        i = next(k for k, q in enumerate(pts) if q["row"] == r and q["col"] == c)
        cand = {k: dec for (k, *_x, dec) in rule["candidates"]}
        e = rule["e"][i]
        if i in cand:
            verdict = "candidate: " + cand[i]
        elif e is not None and abs(e) > rule["D_ft"]:
            verdict = "not isolated (a neighbour departs as much): kept"
        else:
            verdict = "within D of its neighbours' mean: not a candidate, kept"
        L.append(f"| {t} | {r} | {c} | `{_md(pts[i]['printed'])}` | {pts[i]['z']:.4f} | {e:+.3f} | {rule['D_ft']:.3f} | {verdict} |")
    L += ["", DOUBTFUL_NOTE, "",
          "First-pass interpolations withdrawn (cleanly printed values whose only ground for "
          "interpolation was their departure; rule S keeps a value unless one single-digit reading "
          "fits, and none does for these):", "",
          "| trace | index | table | row | column | printed | value used | first-pass decision |", "|---|---|---|---|---|---|---|---|"]
    for (t, r, c), (printed, old) in FIRST_PASS_WITHDRAWN.items():
        name = next(n for n, v in result.items() if v[0] == t)
        pts = result[name][3]
        i = next(k for k, q in enumerate(pts) if q["row"] == r and q["col"] == c)
        L.append(f"| {name} | {i} | {t} | {r} | {c} | `{_md(printed)}` | {pts[i]['z']:.4f} | {_md(old)} |")
    L += ["", "The other first-pass interpolations of cells that read as numbers stay: their text is "
          "damaged (rows 42-46 of A-7 and 1-7 of A-10 misprint the integer part throughout; in A-12 a "
          "first-decimal `0` among larger neighbours is the closed-loop-digit misprint of note (b)) or "
          "the value is impossible (A-12 `0900`, `• 2000`: 0.09 and 0.20 ft where every other soft-course "
          "reading is above 0.5 ft); rule S finds no single-digit reading for any of them either.", ""]
    return L


DOUBTFUL_NOTE = (
    "A-10 row 49 columns 3-7 (`11 2200 11 2100 11 2200 11 2000 11 2000`, after 11.41 11.39 and "
    "before row 51's 11.27) is a five-point run, not a single value: rule S does not apply to it, "
    "and no digit shape in the printed text singles out a misreading (the five cells are printed "
    "alike and cleanly), so the printed values are kept. A-12 row 99 columns 2-3 (1.34, 1.20 "
    "between 1.82 and 1.74) is a two-point dip: not isolated, kept as printed."
)


ASSIGNMENT_NOTE = (
    "Assignment of tables to traces: the seven tables appear in the seed in the order of "
    "Table A-1 (hard left, trailer, right, center; soft left, center, right). Only A-10 "
    "(continuation pages), A-12 and A-13 carry their table number in the OCR; the script "
    "checks, for every table in order, that its heading states the point count of Table A-1 "
    "and contains the lane/surface/spacing words (OCR variants: `ELELD` for FIELD, `SOET` for "
    "SOFT in the A-12 heading, which is therefore checked for CENTER and 5 only; A-13 says SOIL). "
    "The soft center lane is the trailer lane (Table A-1: \"Center (Trailer)\")."
)


def diagnose(result):
    for name, (table, head, spacing, pts, *_r) in result.items():
        z = [p["z"] for p in pts]
        hard = name.startswith("hard")
        for i in range(1, len(z) - 1):
            nb = sorted(z[max(0, i - 3):i] + z[i + 1:i + 4])
            med = nb[len(nb) // 2]
            d = abs(z[i] - (z[i - 1] + z[i + 1]) / 2)
            if (hard and d > 0.06) or (not hard and (abs(z[i] - med) > 0.35 or z[i] < 0.4)):
                p = pts[i]
                print(f"{name} {table} i={i} row={p['row']} col={p['col']} z={z[i]:.4f} med={med:.4f} "
                      f"printed={p['printed']!r} {p['flag']}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("seed", help="path of the seed OCR text")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent), help="output directory")
    ap.add_argument("--diagnose", action="store_true", help="print suspicious values, write nothing")
    a = ap.parse_args(argv)
    global LENIENT
    LENIENT = a.diagnose
    result = digitize(a.seed)
    if a.diagnose:
        diagnose(result)
        return
    write_outputs(result, a.out)
    for name, (table, head, spacing, pts, *_r) in result.items():
        nrep = sum(p["flag"] == "repaired" for p in pts)
        nint = sum(p["flag"] == "interpolated" for p in pts)
        print(f"{name}: {len(pts)} points, {nrep} repaired, {nint} interpolated", file=sys.stderr)


if __name__ == "__main__":
    main()
