"""Digitize the seed's normalized cross spectral densities (NASA CR-1399 Tables A-14, A-15).

Usage::

    python linveh/data/cross_spectra/_digitize.py SEED_TEXT [--out DIR] [--check]

Reads the OCR text of the seed, locates Table A-14 (soft surface) and Table A-15
(hard surface), reads every tab-separated line (six values CO-LR, QUD-LR, CO-LT,
QUD-LT, CO-RT, QUD-RT and FREQ), applies the generic rules ``GENERIC_RULES``
(which change only separators, the exponent letter and markup, never a digit),
then the explicit repair table ``REPAIRS`` keyed by (table, seed line, column), and
writes one CSV per table (``freq_cycles_per_ft,co_LR,quad_LR,co_LT,quad_LT,co_RT,
quad_RT,flag``) and ``PROVENANCE.md`` into DIR (default: this script's directory).
``--check`` writes nothing and exits 1 if the files in DIR differ from what the
script would write (:func:`check`).

Conventions
-----------
* Rows are keyed by seed line number (1-based line of the OCR text) and column
  (1-based tab-separated cell); the frequency index k (f = k/300 cycles/ft) is
  assigned in printed order, one per printed row; ``DUPLICATES`` lists the lines
  that are a second OCR reading of a printed row, ``NOT_DATA`` the lines that are
  not data rows, ``MERGED`` the line holding two printed rows side by side.
* A cell is read when every legible reading of it (the line, and its duplicates)
  gives the same number; readings that disagree leave it unread (no choice is
  made between them). A cell no rule reads and not in ``REPAIRS`` is unread.
  Unread values are left empty in the CSV and named in ``flag``
  (``co_LR:unreadable``); values that differ from the literal reading are
  named ``co_LR:repaired``. Nothing is interpolated.
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from linveh.data.profiles._digitize import _md

COLUMNS = ["co_LR", "quad_LR", "co_LT", "quad_LT", "co_RT", "quad_RT"]
HEADER = "freq_cycles_per_ft," + ",".join(COLUMNS) + ",flag"
#: frequency step of the printed grid: FREQ = k / GRID_LENGTH_FT, k = 1..N_FREQ
GRID_LENGTH_FT = 300.0
N_FREQ = 120

#: (table, surface, heading words, CSV name)
TABLES = [("A-14", "soft", "SOFT SURFACE CROSS SPECTRAL DENSITY", "seed_A14_soft.csv"),
          ("A-15", "hard", "HARD SURFACE CROSS SPECTRAL DENSITY", "seed_A15_hard.csv")]

GENERIC_RULES = [
    ("G1", "strip markup `<b>`, `</b>`, `<u>`, `</u>` and a trailing `.`; remove spaces inside a cell "
           "(the OCR splits `5 005-01`, `2.66 2-01`, `- 4 105-01`)"),
    ("G2", "fixed print format `[-]d.ddEsdd`: the character after the two decimals is the exponent "
           "letter E whatever the OCR made of it (`6`, `5`, `F`, `8`, `2`, `0`, `1`, ...)"),
    ("G3", "the mantissa point printed as `,` `-` `•` `+` or lost (`9-08E-01`, `9,76E-02`, `5 005-01`)"),
    ("G4", "exponent sign `=` or `~` read as `-`; `+` read as `-`: the values are normalized "
           "(|value| <= 1) so a printed `E+01`/`E+02` (10-100) is impossible and the sign is the minus"),
]
#: a cell is unreadable (not guessed) when, after the generic rules, it is not
#: [-]d.ddEsdd with a nonzero leading digit, exponent 00..05 and |value| <= 1.
_CELL = re.compile(r"^(-?)([1-9])[.,\-•+]?(\d\d)\S([-=~+])(\d\d)$")
MAX_EXPONENT = 5
UNREAD = None

# ---------------------------------------------------------------------------
# Line structure (decided from the FREQ column, the cell count and the values).
# ---------------------------------------------------------------------------
#: second OCR reading of a printed row -> (line of its first reading, reason)
DUPLICATES: dict[tuple[str, int], tuple[int, str]] = {
    ("A-14", 1120): (1119, "FREQ `.2107` after `2167`; same row (QUD-LR -1.10E-01 in both)"),
    ("A-14", 1134): (1133, "FREQ `2600` twice; same row (QUD-RT in E-04 in both, the only E-04 in the column)"),
    ("A-14", 1150): (1149, "FREQ `3100` twice; the lines from .3033 to .3200 hold one line more than the grid"),
    ("A-14", 1167): (1166, "`2622`, `3667` then `• 2001`, `. 5/00`, `.3133` for .3633-.3733; same row "
                           "(CO-LR -7.22E-01 and QUD-RT -9.73E-01 in both)"),
}
for _a, _b in ((1248, 1247), (1252, 1251), (1256, 1255), (1260, 1259), (1264, 1263), (1268, 1267),
               (1272, 1271), (1276, 1275), (1280, 1279), (1284, 1283), (1305, 1304), (1318, 1317)):
    DUPLICATES[("A-15", _a)] = (_b, "continuation page of A-15: each printed row whose OCR reads the point "
                                    "as a space is followed by a second, degraded reading (FREQ "
                                    "`2001`, `2 3 0 1`, ...)")
DUPLICATES[("A-15", 1301)] = (1300, "`2600` (spaces for points) then `. 3400`; same row (QUD-LR "
                                    "x.x6E-02, CO-RT -2.xE-02, QUD-RT -7.1xE-01 in both)")
DUPLICATES[("A-15", 1314)] = (1313, "two degraded readings of the row .3733 (`2,100`, `. 2 ( 3 3`)")
DUPLICATES[("A-15", 1321)] = (1323, "three readings of the row .3933 before the merged line (`2022`)")
DUPLICATES[("A-15", 1322)] = (1323, "three readings of the row .3933 before the merged line (`**^^ 4,27`)")
DUPLICATES[("A-15", 1324)] = (1323, "merged line (see MERGED): its first values are row .3933, as line 1323")

#: lines that are not read at all -> reason
NOT_DATA: dict[tuple[str, int], str] = {
    ("A-15", 1288): "degraded reading (FREQ `3100`, cells `0,000 01`, `1.000 02`, four empty) between .3067 and .3100; no cell reads",
    ("A-15", 1292): "degraded reading (FREQ `2200`, cells `( 275 01`, `2 005 01`, `2 (75 0)`) between .3167 and .3200; no cell reads",
    ("A-15", 1296): "degraded reading (FREQ `2200`, cells `1 495 01`, `1 005 01`) between .3267 and .3300; no cell reads",
    ("A-15", 1309): "degraded reading (4 cells, `3, 175, 01`, `1 775 01`) between .3600 and .3633; no cell reads",
}

#: a line holding two printed rows side by side -> (first row's cells as printed, reason)
MERGED: dict[tuple[str, int], tuple[list[str], str]] = {
    ("A-15", 1324): (["1.60E-01", "4.22E-01", "5.63E-01", "-1.63E-01", "-2.19E-01", "-7.48E-01"],
                     "FREQ `• 393 3 • 396 7`: rows .3933 and .3967 side by side, cells 2-6 hold two values. "
                     "The first value of each cell equals line 1323 (row .3933) and is read as row .3933; "
                     "the second values belong to row .3967, but its CO-LR is missing and the column each "
                     "second value belongs to (same or previous) cannot be told: row .3967 is unread"),
}
#: rows not printed or not legible: (table, k) -> reason
MISSING_ROWS: dict[tuple[str, int], str] = {
    ("A-15", 119): "row .3967 only in the merged line 1324, column alignment unknown (see MERGED)",
    ("A-15", 120): "row .4000 not in the OCR text (the table ends with the merged line 1324)",
}

# ---------------------------------------------------------------------------
# Repair table: (table, seed line, column) -> (printed text, value used, reason).
# ---------------------------------------------------------------------------
REPAIRS: dict[tuple[str, int, int], tuple[str, object, str]] = {
    ("A-14", 1110, 4): ("Z.32E-01", 0.232, "`Z` for `2` (letter, not a digit confusion)"),
    ("A-14", 1118, 2): ("+5.22E-01", -0.522, "leading `+`: the program prints `-` or nothing; a mark is printed, read as the minus"),
    ("A-14", 1135, 1): ("~2.98E-01", -0.298, "leading `~`: the program prints `-` or nothing; a mark is printed, read as the minus"),
    ("A-14", 1140, 3): ("-1.35E-0l", -0.135, "letter `l` for `1` in the exponent"),
    ("A-15", 1285, 1): ("~8.83E~01", -0.883, "leading `~` read as the minus (the program prints `-` or nothing)"),
    ("A-15", 1295, 1): ("+2.09E-01", -0.209, "leading `+` read as the minus (the program prints `-` or nothing)"),
    ("A-15", 1269, 2): ("8.28E-0I", 0.828, "letter `I` for `1` in the exponent"),
}


def read_cell(cell):
    """Read one printed cell by the generic rules; return (value or None, text, rules)."""
    rules = []
    t = re.sub(r"</?[ub]>", "", cell).strip()
    t2 = t.rstrip(".").replace(" ", "")
    if t2 != t:
        rules.append("G1")
    t = t2
    m = _CELL.fullmatch(t)
    if not m:
        return None, t, rules
    sign, d0, dd, esign, ex = m.groups()
    norm = f"{sign}{d0}.{dd}E-{ex}"
    if t[len(sign) + 1] != "." or len(t) != len(sign) + 8:
        rules.append("G3")
    if t[-4] != "E":
        rules.append("G2")
    if esign != "-":
        rules.append("G4")
    v = float(norm)
    if int(ex) > MAX_EXPONENT or abs(v) > 1.0:
        return None, norm, rules
    return v, norm, rules


def find_table(lines, table, words):
    """Seed line numbers (1-based) and texts of the data lines of one table."""
    head = [i for i, l in enumerate(lines) if f"Table {table}" in l and words in l]
    if len(head) != 1:
        raise ValueError(f"seed text: expected one heading 'Table {table} {words}', found {len(head)}")
    start = head[0] + 1
    stop = next(i for i, l in enumerate(lines) if i > start and
                (re.search(r"Table A-1[56] .*CROSS", l) or "APPENDIX B" in l))
    rows, ignored = [], []
    for j in range(start, stop):
        l = lines[j]
        if "\t" in l and "(Continued)" not in l and not l.lstrip().startswith("CO-"):
            rows.append((j + 1, l))
        elif l.strip():
            ignored.append((j + 1, l.strip()))
    return rows, ignored


def _cells(text):
    c = text.split("\t")
    while c and not c[-1].strip():
        c.pop()
    return c


def freq_text(k):
    """The printed FREQ of grid index k, e.g. ``.0033`` for k = 1."""
    return f"{k / GRID_LENGTH_FT:.4f}"[1:]


def read_table(table, rows):
    """Return (records by k, generic reads, line roles) for one table."""
    text = dict(rows)
    for key in list(DUPLICATES) + list(NOT_DATA) + list(MERGED):
        if key[0] == table and key[1] not in text:
            raise ValueError(f"{key}: seed line {key[1]} is not a data line of table {table}")
    primary = [(ln, t) for ln, t in rows if (table, ln) not in DUPLICATES and (table, ln) not in NOT_DATA]
    recs, generic, used = {}, [], set()
    for k, (ln, t) in enumerate(primary, start=1):
        while (table, k) in MISSING_ROWS:
            k += 1
        readings = [(ln, _cells(t))]
        readings += [(d, _cells(text[d])) for (tb, d), (p, _) in sorted(DUPLICATES.items()) if tb == table and p == ln]
        for i, (rl, cells) in enumerate(readings):
            if (table, rl) in MERGED:
                cells_a, _ = MERGED[(table, rl)]
                for c in cells_a:
                    if c not in text[rl]:
                        raise ValueError(f"MERGED{(table, rl)}: {c!r} not in seed line {rl}")
                readings[i] = (rl, cells_a + [cells[-1]])
        rec = dict(k=k, f=k / GRID_LENGTH_FT, lines=[r[0] for r in readings], printed_freq=_cells(t)[-1].strip(),
                   values=[], flags=[], notes=[])
        for c in range(1, 7):
            vals = []
            for rl, cells in readings:
                cell = cells[c - 1] if c - 1 < len(cells) else ""
                key = (table, rl, c)
                if key in REPAIRS:
                    used.add(key)
                    printed, v, reason = REPAIRS[key]
                    if printed != cell.strip():
                        raise ValueError(f"REPAIRS{key}: printed {printed!r} != seed line {rl} cell {cell.strip()!r}")
                    vals.append((rl, cell.strip(), v, "repaired", reason))
                    continue
                v, norm, rules = read_cell(cell)
                if v is not None:
                    vals.append((rl, cell.strip(), v, "", ""))
                    if rules:
                        generic.append((table, rl, c, cell.strip(), norm, "+".join(rules)))
                elif rl == ln or not readings[1:]:
                    why = (f"read as {norm}, outside exponent 00..0{MAX_EXPONENT} or |value| <= 1"
                           if _CELL.fullmatch(norm) else "not [-]d.ddEsdd with a nonzero leading digit")
                    vals.append((rl, cell.strip(), None, "unreadable", why))
            legible = [x for x in vals if x[2] is not None]
            distinct = sorted({x[2] for x in legible})
            name = COLUMNS[c - 1]
            if len(distinct) == 1:
                rep = [x for x in legible if x[3] == "repaired"]
                rec["values"].append(distinct[0])
                if rep:
                    rec["flags"].append(f"{name}:repaired")
                    rec["notes"].append((c, rep[0][0], rep[0][1], distinct[0], "repaired", rep[0][4]))
            else:
                rec["values"].append(UNREAD)
                rec["flags"].append(f"{name}:unreadable")
                why = ("readings disagree: " + ", ".join(f"line {x[0]} `{x[1]}`" for x in legible)
                       if legible else "no reading is legible: " + ", ".join(
                           f"line {x[0]} `{x[1] or '(empty)'}` ({x[4]})" for x in vals))
                rec["notes"].append((c, ln, cells_text(readings, c), None, "unreadable", why))
        recs[k] = rec
    n = max(recs) if recs else 0
    for (tb, k), why in MISSING_ROWS.items():
        if tb == table:
            recs[k] = dict(k=k, f=k / GRID_LENGTH_FT, lines=[], printed_freq="", values=[UNREAD] * 6,
                           flags=[f"{c}:unreadable" for c in COLUMNS], notes=[(0, 0, "", None, "unreadable", why)])
            n = max(n, k)
    if sorted(recs) != list(range(1, N_FREQ + 1)):
        raise ValueError(f"table {table}: read rows {sorted(recs)[:3]}..{n}, expected k = 1..{N_FREQ}")
    unused = [key for key in REPAIRS if key[0] == table and key not in used]
    if unused:
        raise ValueError(f"REPAIRS entries not matching any cell: {unused}")
    return [recs[k] for k in range(1, N_FREQ + 1)], generic


def cells_text(readings, c):
    return " / ".join((cells[c - 1].strip() if c - 1 < len(cells) else "") or "(empty)" for _, cells in readings)


def digitize(seed_path):
    """Return {table: (surface, csv name, records, generic, ignored, rows)}."""
    lines = Path(seed_path).read_text(encoding="utf-8").split("\n")
    out = {}
    for table, surface, words, fname in TABLES:
        rows, ignored = find_table(lines, table, words)
        recs, generic = read_table(table, rows)
        out[table] = (surface, fname, recs, generic, ignored, rows)
    return out


def _num(v):
    return "" if v is None else f"{v:.2e}"


def csv_text(recs):
    L = [HEADER]
    for r in recs:
        L.append(f"{r['f']:.6f}," + ",".join(_num(v) for v in r["values"]) + "," + ";".join(r["flags"]))
    return "\n".join(L) + "\n"


def outputs(result):
    """{file name: text} of everything the script writes."""
    files = {fname: csv_text(recs) for (_s, fname, recs, *_r) in result.values()}
    files["PROVENANCE.md"] = provenance(result)
    return files


def freq_check(recs):
    """(number of rows whose printed FREQ reads as the grid value k/300, list of the others)."""
    ok, bad = 0, []
    for r in recs:
        digits = re.sub(r"[^0-9]", "", r["printed_freq"].replace("<b>", "").replace("</b>", ""))
        if digits == freq_text(r["k"])[1:]:
            ok += 1
        else:
            bad.append(r)
    return ok, bad


def provenance(result):
    L = ["# Provenance of the digitized cross spectral densities", "",
         "Generated by `linveh/data/cross_spectra/_digitize.py` from the seed OCR text (NASA CR-1399, "
         "Appendix A, Table A-14 \"SOFT SURFACE CROSS SPECTRAL DENSITY\" and Table A-15 \"HARD SURFACE "
         "CROSS SPECTRAL DENSITY\"). Do not edit by hand: edit the tables in the script and re-run it.", "",
         "Columns: normalized co-spectrum (`co_`, printed CO-) and quadrature spectrum (`quad_`, printed "
         "QUD-) of the lane pairs LR (left-right), LT (left-trailer), RT (right-trailer), dimensionless; "
         "`freq_cycles_per_ft` = k/300, k = 1..120. The trailer lane T is the soft course's centre lane "
         "(Table A-1: \"Center (Trailer)\") and the hard course's trailer lane (15 in), not the hard 5 in "
         "centre lane. The seed (Section A.3): the soft table is computed from the detrended soft profiles, "
         "the hard one from the centre 300 ft of the detrended hard profiles.", "",
         "## Frequency grid", ""]
    for table, (surface, fname, recs, generic, ignored, rows) in result.items():
        ok, bad = freq_check(recs)
        L.append(f"- {table} ({surface}): {ok} of {N_FREQ} rows print FREQ as the grid value "
                 f"round(k/300, 4) (four digits, separators aside); the others:")
        for r in bad:
            L.append(f"  - k = {r['k']} ({freq_text(r['k'])}): printed `{_md(r['printed_freq']) or '(no line)'}` "
                     f"(seed line {', '.join(map(str, r['lines'])) or '-'})")
    L += ["", "The step is 1/300 cycle/ft exactly, not the rounded .0033: the printed .4000 (A-14 "
          "k = 120), .3000 (k = 90) and .2000 (k = 60) are k/300, where k x .0033 would give .3960, .2970, "
          ".1980. The grid is assigned in printed order; the printed FREQ is only checked against it.", "",
          "## Reading rules", "",
          "Generic rules, which change only separators, the exponent letter and markup, never a digit:", ""]
    L += [f"- {k}: {v}" for k, v in GENERIC_RULES]
    L += ["", f"A cell is unreadable (left empty, flagged, never guessed) when after these rules it is not "
          f"`[-]d.ddE-dd` with a nonzero leading digit (the print format's mantissa is 1.00-9.99), an "
          f"exponent 00..0{MAX_EXPONENT} and |value| <= 1, unless the repair table below reads it. "
          "A printed row read more than once by the OCR (duplicate lines below) is read cell by cell: "
          "a value is used only when all legible readings agree; when they disagree the cell is unread. "
          "Nothing is interpolated.", "",
          "## Lines that are second readings of a printed row", "",
          "| table | seed line | first reading (line) | printed | reason |", "|---|---|---|---|---|"]
    for (t, ln), (p, why) in sorted(DUPLICATES.items()):
        txt = next(x for tb in result.values() for (l2, x) in tb[5] if l2 == ln and tb is result[t])
        L.append(f"| {t} | {ln} | {p} | `{_md(txt.strip())}` | {_md(why)} |")
    L += ["", "## Lines not read", "", "| table | seed line | printed | reason |", "|---|---|---|---|"]
    for (t, ln), why in sorted(NOT_DATA.items()):
        txt = next(x for (l2, x) in result[t][5] if l2 == ln)
        L.append(f"| {t} | {ln} | `{_md(txt.strip())}` | {_md(why)} |")
    for (t, ln), (cells, why) in MERGED.items():
        L += ["", f"Merged line {t} seed line {ln}: {_md(why)}."]
    for (t, k), why in MISSING_ROWS.items():
        L.append(f"- {t} k = {k} ({freq_text(k)}): {_md(why)}.")
    L += ["", "## Repaired and unreadable values", "",
          "| table | k | freq | column | seed line | printed | value used | flag | reason |",
          "|---|---|---|---|---|---|---|---|---|"]
    n_rep = n_unr = 0
    for table, (surface, fname, recs, *_r) in result.items():
        for r in recs:
            for (c, ln, printed, v, flag, why) in r["notes"]:
                col = COLUMNS[c - 1] if c else "all"
                n_rep += flag == "repaired"
                n_unr += (6 if not c else 1) * (flag == "unreadable")
                L.append(f"| {table} | {r['k']} | {freq_text(r['k'])} | {col} | {ln or '-'} | `{_md(printed) or '-'}` "
                         f"| {_num(v) or '(empty)'} | {flag} | {_md(why)} |")
    L += ["", f"Totals: {n_rep} repaired values, {n_unr} unread values (of {2 * 6 * N_FREQ}).", "",
          "## Ignored non-data lines inside the tables", ""]
    for table, (surface, fname, recs, generic, ignored, rows) in result.items():
        for ln, t in ignored:
            L.append(f"- {table} seed line {ln}: `{_md(t)}`")
    L += ["", "## Values read by the generic rules", "",
          "| table | seed line | column | printed | read as | rules |", "|---|---|---|---|---|---|"]
    for table, (surface, fname, recs, generic, *_r) in result.items():
        for (t, ln, c, printed, norm, rules) in generic:
            L.append(f"| {t} | {ln} | {COLUMNS[c - 1]} | `{_md(printed)}` | {norm} | {rules} |")
    return "\n".join(L) + "\n"


def write_outputs(result, out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name, text in outputs(result).items():
        (out / name).write_bytes(text.encode("utf-8"))


def check(seed_path, out=None):
    """True if the files in ``out`` (default: this directory) equal what the script writes."""
    out = Path(out) if out is not None else Path(__file__).resolve().parent
    for name, text in outputs(digitize(seed_path)).items():
        p = out / name
        if not p.is_file() or p.read_bytes() != text.encode("utf-8"):
            return False
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("seed", help="path of the seed OCR text")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent), help="output directory")
    ap.add_argument("--check", action="store_true", help="write nothing; exit 1 if the files differ")
    a = ap.parse_args(argv)
    if a.check:
        same = check(a.seed, a.out)
        print("unchanged" if same else "DIFFERENT", file=sys.stderr)
        return 0 if same else 1
    result = digitize(a.seed)
    write_outputs(result, a.out)
    for table, (surface, fname, recs, *_r) in result.items():
        nrep = sum(f.endswith(":repaired") for r in recs for f in r["flags"])
        nunr = sum(f.endswith(":unreadable") for r in recs for f in r["flags"])
        print(f"{table} ({surface}): {len(recs)} rows, {nrep} repaired, {nunr} unreadable values", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
