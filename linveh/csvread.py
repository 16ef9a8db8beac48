"""One strict CSV reader for every kind of measurement file.

Every error is a :class:`MeasurementError` (a ``ValueError``) whose message
starts with the file, then the row and the column, then what was found and what
was expected, e.g.::

    runs/hard-3.csv, row 7, column bounce_g: 'abc' is not a number

Row numbers are **file row numbers counted from 1, the header being row 1** (so
the first data row is row 2; for files without quoted line breaks this is the
line number an editor shows). This is also the convention of
:meth:`linveh.shake.result.ShakeResult.from_csv`.

Rules (nothing is silently skipped or guessed):

* the file is UTF-8 text, with or without a byte-order mark (the BOM that
  spreadsheet programs write is dropped, it never becomes part of the first
  column name); another encoding is refused naming the byte offset of the first
  byte that is not UTF-8. Line ends may be LF, CRLF or CR;
* the file is a regular file of at most :data:`MAX_FILE_BYTES` bytes, with at
  most :data:`MAX_ROWS` data rows and cells of at most :data:`MAX_CELL_CHARS`
  characters; larger inputs are refused before being read further;
* the header must contain the required columns, no duplicates, and no column that
  the caller does not know (an unknown channel is an error, not ignored);
* every data row has exactly as many cells as the header; a completely empty line
  is an error too (it is more often a truncated file than a spacer);
* numeric cells are plain decimal numbers, ``[+-]digits[.digits][e[+-]digits]``
  in ASCII digits (Python's ``float`` would also take ``"1_000"`` and ``"１２"``:
  refused here), finite (``nan``, ``inf`` and empty cells are errors naming the
  cell) and within the column's stated physical range (:class:`Limit`);
* text cells are non-empty and hold no control characters;
* two rows with the same key (the columns that identify a measurement, e.g.
  ``t_s`` or ``surface, speed_mph, channel``) are an error naming both rows --
  one rule for every kind of file.
"""

from __future__ import annotations

import codecs
import csv
import io
import itertools
import math
import os
import re
import stat
from typing import NamedTuple

import numpy as np

from linveh._validate import fmt

__all__ = ["MeasurementError", "Limit", "read_table", "read_bytes", "decode_text", "read_text", "csv_rows",
           "number_cell", "text_cell", "check_increasing", "check_uniform", "UNIFORM_RTOL", "MAX_FILE_BYTES", "MAX_ROWS",
           "MAX_CELL_CHARS", "HEADER_ROW"]

#: Relative tolerance of "uniform sampling": every step must equal the median step
#: within ``UNIFORM_RTOL`` times the median step (0.1 %: a CSV written with 6
#: significant digits of t_s at 100 Hz over 1000 s passes, a dropped or repeated
#: sample does not). The returned step is the mean step (last - first)/(n - 1).
UNIFORM_RTOL = 1e-3
#: Largest CSV file read (bytes): 64 MiB, e.g. 4 channels at 1 kHz for 3 hours.
MAX_FILE_BYTES = 64 * 1024 * 1024
#: Most data rows of one CSV (the public API's sample limit, :data:`linveh._validate.MAX_SAMPLES`).
MAX_ROWS = 2_000_000
#: Longest cell (characters): a number needs at most ~25, a label is short text.
MAX_CELL_CHARS = 100
#: How header problems are located in messages.
HEADER_ROW = "row 1 (header)"

_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f]")


class MeasurementError(ValueError):
    """A problem in a measurement set, located by file, row and column.

    Parameters
    ----------
    message : str
        What was found and what was expected.
    file : str or Path, optional
        The offending file (as given, relative to the set where possible).
    row : int or str, optional
        File row number (header = 1) or, for the manifest, a JSON location such
        as ``runs[2]``.
    column : str, optional
        CSV column.
    key : str, optional
        Manifest (JSON) key, used instead of ``column`` for manifest errors.
    """

    def __init__(self, message, file=None, row=None, column=None, key=None):
        self.file = None if file is None else str(file)
        self.row = row
        self.column = column if key is None else key
        where = []
        if file is not None:
            where.append(str(file))
        if row is not None:
            where.append(f"row {row}" if isinstance(row, (int, np.integer)) else str(row))
        if column is not None:
            where.append(f"column {column}")
        if key is not None:
            where.append(f"key {key!r}")
        self.detail = message
        super().__init__(", ".join(where) + ": " + message if where else message)


class Limit(NamedTuple):
    """A stated physical range of a column or key: ``lo <= value <= hi`` (in ``unit``).

    ``reason`` says in a few words why values beyond it are refused.
    """

    lo: float
    hi: float
    unit: str
    reason: str = ""

    def check(self, v, text, file, row, column=None, key=None):
        """Return ``v`` if inside the range, else raise a :class:`MeasurementError`."""
        if not self.lo <= v <= self.hi:
            why = f" ({self.reason})" if self.reason else ""
            raise MeasurementError(f"{text}: outside the accepted range {fmt(self.lo)} to {fmt(self.hi)} "
                                   f"{self.unit}{why}", file, row, column, key)
        return v


# ----------------------------------------------------------------------------- bytes and text
def read_bytes(path, label, max_bytes=MAX_FILE_BYTES, follow_links=True):
    """The bytes of a regular file of at most ``max_bytes`` bytes.

    Parameters
    ----------
    path : str or Path
        The file.
    label : str
        File name used in messages.
    max_bytes : int
        Size limit (bytes); a larger file is refused without reading it.
    follow_links : bool
        False: refuse a symbolic link as the last path component (the loader
        passes paths it has resolved and confined to the set folder).

    Raises
    ------
    MeasurementError
        Missing file, not a regular file (a folder, a FIFO, a device: opened
        without blocking, never read), too large, unreadable.
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    if not follow_links:
        flags |= getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise MeasurementError("file not found", label) from None
    except OSError as exc:
        raise MeasurementError(f"cannot be opened ({exc.strerror or type(exc).__name__}); "
                               f"expected a readable regular file", label) from None
    except ValueError:                   # embedded NUL
        raise MeasurementError("not a valid file name", label) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise MeasurementError("not a regular file; expected a CSV or JSON file", label)
        if st.st_size > max_bytes:
            raise MeasurementError(f"{st.st_size} bytes; expected at most {max_bytes} bytes (the stated "
                                   f"size limit of one file)", label)
        chunks, n = [], 0
        while n <= max_bytes:
            b = os.read(fd, min(1 << 20, max_bytes + 1 - n))
            if not b:
                break
            chunks.append(b)
            n += len(b)
        if n > max_bytes:
            raise MeasurementError(f"more than {max_bytes} bytes; expected at most {max_bytes} bytes "
                                   f"(the stated size limit of one file)", label)
        return b"".join(chunks)
    except OSError as exc:
        raise MeasurementError(f"cannot be read ({exc.strerror or type(exc).__name__})", label) from None
    finally:
        os.close(fd)


def decode_text(data, label):
    """UTF-8 text of ``data`` (bytes), a leading BOM dropped.

    Raises
    ------
    MeasurementError
        Naming the byte offset (from the start of the file) of the first byte
        that is not UTF-8.
    """
    skip = len(codecs.BOM_UTF8) if data.startswith(codecs.BOM_UTF8) else 0
    try:
        return data[skip:].decode("utf-8")
    except UnicodeDecodeError as exc:
        off = exc.start + skip
        hint = ""
        if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
            hint = " (the file starts with a UTF-16 byte-order mark)"
        raise MeasurementError(f"not UTF-8 text: byte 0x{data[off]:02x} at byte offset {off} "
                               f"({exc.reason}){hint}; expected UTF-8, with or without BOM "
                               f"(save the file as UTF-8)", label) from None


def read_text(path, label, max_bytes=MAX_FILE_BYTES, follow_links=True):
    """:func:`read_bytes` then :func:`decode_text`."""
    return decode_text(read_bytes(path, label, max_bytes, follow_links), label)


def csv_rows(text, label, max_rows=None):
    """Yield ``(row_number, cells)`` of CSV ``text`` (header = row 1); at most ``max_rows`` data rows
    (default :data:`MAX_ROWS`).

    Raises
    ------
    MeasurementError
        A cell longer than :data:`MAX_CELL_CHARS`, malformed quoting, more than
        ``max_rows`` data rows.
    """
    max_rows = MAX_ROWS if max_rows is None else max_rows
    reader = csv.reader(io.StringIO(text, newline=""))
    # per-row checks only when needed: no row can hold more cells than its lines hold characters
    # (a quoted cell spanning lines is bounded by csv's field limit, and refused by the cell rules)
    check_rows = text.count("\n") + text.count("\r") > max_rows
    check_cells = bool(text) and max(map(len, text.splitlines())) > MAX_CELL_CHARS
    r = 0
    try:
        for r, cells in enumerate(reader, 1):
            if check_rows and r > max_rows + 1:
                raise MeasurementError(f"more than {max_rows} data rows; expected at most {max_rows} "
                                       f"(the stated row limit of one file)", label, r)
            if check_cells and cells and max(map(len, cells)) > MAX_CELL_CHARS:
                j = next(j for j, c in enumerate(cells) if len(c) > MAX_CELL_CHARS)
                raise MeasurementError(f"cell {j + 1} has {len(cells[j])} characters; expected at most "
                                       f"{MAX_CELL_CHARS}", label, HEADER_ROW if r == 1 else r)
            yield r, cells
    except csv.Error as exc:
        msg = (f"a cell longer than csv's field limit; expected at most {MAX_CELL_CHARS} characters"
               if "field larger" in str(exc) else f"malformed CSV ({exc})")
        raise MeasurementError(msg, label, r + 1) from None


# ----------------------------------------------------------------------------- cells
def number_cell(text, file, row, column, positive=False, nonnegative=False, limit=None, unit=""):
    """A cell as a finite float (strict decimal syntax), optionally > 0, >= 0 and within ``limit``.

    ``unit`` (e.g. ``"ft"``) is added to the syntax messages.
    """
    s = text.strip(" \t")
    u = f" ({unit})" if unit else ""
    if s == "":
        raise MeasurementError(f"empty cell; expected a number{u}", file, row, column)
    if not _NUMBER.fullmatch(s):
        if _NONFINITE.fullmatch(s):
            raise MeasurementError(f"{s!r}: expected a finite number{u} (NaN and inf are not allowed)",
                                   file, row, column)
        hint = ""
        if "_" in s or any(ch.isdigit() and not ch.isascii() for ch in s):
            hint = " (only ASCII digits 0-9, '.', a sign and an exponent: no '_' separators or other numerals)"
        raise MeasurementError(f"{s!r} is not a number{u}{hint}", file, row, column)
    v = float(s)
    if not math.isfinite(v):
        raise MeasurementError(f"{s!r}: beyond the range of a double; expected a finite number{u}",
                               file, row, column)
    if positive and v <= 0:
        raise MeasurementError(f"{s!r}: expected a number > 0", file, row, column)
    if nonnegative and v < 0:
        raise MeasurementError(f"{s!r}: expected a number >= 0", file, row, column)
    if limit is not None:
        limit.check(v, repr(s), file, row, column)
    return v


def text_cell(text, file, row, column, choices=None, what="text"):
    """A stripped, non-empty text cell without control characters (one of ``choices`` if given)."""
    s = text.strip()
    if s == "":
        raise MeasurementError(f"empty cell; expected {what}", file, row, column)
    m = _CONTROL.search(s)
    if m:
        raise MeasurementError(f"control character U+{ord(m.group()):04X} in a text cell; expected {what}",
                               file, row, column)
    if choices is not None and s not in choices:
        raise MeasurementError(f"{s!r} is not {what}; expected one of {', '.join(choices)}", file, row, column)
    return s


def read_table(path, *, required, optional=(), numeric=(), positive=(), nonnegative=(),
               first=None, label=None, extra_check=None, limits=None, choices=None, blank_ok=(),
               unique=None, max_bytes=MAX_FILE_BYTES, follow_links=True, extra_columns=None):
    """Read a CSV strictly.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    required : sequence of str
        Columns that must be present.
    optional : sequence of str
        Columns that may be present (e.g. the vehicle's channel columns).
    numeric : sequence of str
        Columns whose cells must be finite numbers (returned as float arrays);
        the others are returned as lists of stripped strings.
    positive, nonnegative : sequence of str
        Numeric columns that must be > 0, >= 0.
    first : str, optional
        Column that must be the first of the header (e.g. ``t_s``).
    label : str, optional
        Name of the file used in messages (default: ``str(path)``).
    extra_check : callable, optional
        Per-row check called as ``extra_check(row_number, cells_dict)`` after a
        row is parsed; it raises :class:`MeasurementError` to reject the row.
    limits : dict, optional
        Numeric column -> :class:`Limit` (stated physical range).
    choices : dict, optional
        Text column -> ``(allowed values, what they are)``, e.g.
        ``{"channel": (("bounce", "wheel"), "a channel of the trailer")}``.
    blank_ok : sequence of str
        Numeric columns whose cells may be empty (read as NaN).
    unique : sequence of str, optional
        Columns whose values together identify a row: a repeated key is an error
        naming both rows.
    max_bytes : int
        File size limit (bytes).
    follow_links : bool
        See :func:`read_bytes`.
    extra_columns : callable, optional
        Called as ``extra_columns(column)`` for a header column that is neither required nor
        optional: ``(limit, stands_for)`` accepts it as a numeric column with that stated
        :class:`Limit` (in the column's own unit, e.g. a channel in m/s² instead of g) standing
        for the required or optional column ``stands_for`` (which it then satisfies, ``first``
        included); None leaves it unknown (refused). It may raise :class:`MeasurementError` (a
        column of the wrong kind). Converting the values is the caller's.

    Returns
    -------
    header : list of str
        The columns in file order.
    columns : dict
        Column -> float ndarray (numeric) or list of str.
    rows : ndarray of int
        File row number of each data row (header = 1).

    Raises
    ------
    MeasurementError
        Missing, unreadable or too large file, bad encoding, empty file, bad
        header, ragged row, bad cell, value out of range, repeated key.
    """
    name = label or str(path)
    text = read_text(path, name, max_bytes, follow_links)
    rows_iter = csv_rows(text, name)
    head = next(rows_iter, None)
    if head is None:
        raise MeasurementError("empty file; expected a header row " + ",".join(required), name)
    header = [h.strip() for h in head[1]]
    allowed = list(required) + [c for c in optional if c not in required]
    seen, extra, stands = set(), {}, {}
    for c in header:
        if c == "":
            raise MeasurementError("empty column name in the header", name, HEADER_ROW)
        if c in seen:
            raise MeasurementError(f"column {c!r} appears twice in the header", name, HEADER_ROW, c)
        seen.add(c)
        if c not in allowed and extra_columns is not None:
            hit = extra_columns(c)
            if hit is not None:
                extra[c], stands[c] = hit
                continue
        if c not in allowed:
            raise MeasurementError(f"unknown column {c!r}; expected only {', '.join(allowed)}",
                                   name, HEADER_ROW, c)
    present = set(header) | set(stands.values())
    missing = [c for c in required if c not in present]
    if missing:
        raise MeasurementError(f"missing column(s) {', '.join(missing)}; header is "
                               f"{','.join(header)}", name, HEADER_ROW)
    if first is not None and stands.get(header[0], header[0]) != first:
        raise MeasurementError(f"the first column must be {first}, got {header[0]!r}", name, HEADER_ROW,
                               header[0])
    pos, nonneg, num, blank = set(positive), set(nonnegative), set(numeric) | set(extra), set(blank_ok)
    limits = {**(limits or {}), **extra}
    choices = choices or {}
    # all-numeric files without per-row rules (ride, psd, profile) are checked a block of rows at
    # a time (vectorized); a block that fails is re-read row by row for the exact message
    fast = set(header) <= num and not (blank or unique or extra_check)
    out = {c: [] for c in header}
    keys = {}
    last = 1
    while True:
        block = list(itertools.islice(rows_iter, _BLOCK_ROWS))
        if not block:
            break
        _read_block(block, header, name, out, fast, num, pos, nonneg, blank, limits, choices, unique, keys,
                    extra_check)
        last = block[-1][0]
    if last == 1:
        raise MeasurementError("no data rows after the header", name)
    cols = {c: (np.concatenate(v) if c in num else [x for part in v for x in part]) for c, v in out.items()}
    return header, cols, np.arange(2, last + 1)


_BLOCK_ROWS = 50_000
# a block's column may only hold these characters; numpy then parses exactly the strict syntax
# (it would also take "1_000", "１２", "nan": excluded by the character set)
_NOT_NUMBER_CHAR = re.compile(r"[^0-9eE+\-. \t\n]")


def _fast_block(block, header, num, pos, nonneg, limits):
    """Column arrays of an all-numeric block if every rule holds, else None."""
    _, rows = zip(*block)
    if set(map(len, rows)) != {len(header)}:
        return None
    arrays = []
    for j, cells in enumerate(zip(*rows)):
        c = header[j]
        if _NOT_NUMBER_CHAR.search("\n".join(cells)):
            return None
        try:
            x = np.array(cells, dtype=float)
        except ValueError:
            return None
        if not np.all(np.isfinite(x)) or (c in pos and np.any(x <= 0)) or (c in nonneg and np.any(x < 0)):
            return None
        lim = limits.get(c)
        if lim is not None and (np.any(x < lim.lo) or np.any(x > lim.hi)):
            return None
        arrays.append(x)
    return arrays


def _read_block(block, header, name, out, fast, num, pos, nonneg, blank, limits, choices, unique, keys,
                extra_check):
    if fast:
        arrays = _fast_block(block, header, num, pos, nonneg, limits)
        if arrays is not None:
            for c, x in zip(header, arrays):
                out[c].append(x)
            return
    part = {c: [] for c in header}
    for r, cells in block:
        if len(cells) != len(header):
            if not any(cell.strip() for cell in cells):
                raise MeasurementError("empty row; expected data (remove blank lines)", name, r)
            raise MeasurementError(f"{len(cells)} cells, the header has {len(header)}", name, r)
        for c, cell in zip(header, cells):
            if c in num:
                if c in blank and cell.strip() == "":
                    part[c].append(math.nan)
                else:
                    part[c].append(number_cell(cell, name, r, c, c in pos, c in nonneg, limits.get(c)))
            else:
                vals, what = choices.get(c, (None, "text"))
                part[c].append(text_cell(cell, name, r, c, vals, what))
        if unique:
            k = tuple(part[c][-1] for c in unique if c in part)
            if k in keys:
                desc = ", ".join(f"{c} {fmt(v) if not isinstance(v, str) else v}" for c, v in zip(unique, k))
                raise MeasurementError(f"repeats row {keys[k]} ({desc}); expected one row per "
                                       f"{', '.join(unique)} (repeated rows are refused in every file)",
                                       name, r, unique[-1])
            keys[k] = r
        if extra_check is not None:
            extra_check(r, {c: part[c][-1] for c in header})
    for c, v in part.items():
        out[c].append(np.asarray(v, dtype=float) if c in num else v)


def check_increasing(x, column, file, rows, what="values"):
    """Check that ``x`` strictly increases; a repeated value is reported as a repeated row.

    Parameters
    ----------
    x : ndarray
        Values of the key column (s, ft or Hz).
    column : str
        Column name for messages.
    file : str
        File name for messages.
    rows : ndarray of int
        File row number of each value.
    what : str
        What the values are, for the message ("frequencies").
    """
    d = np.diff(x)
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        if d[i - 1] == 0:
            raise MeasurementError(f"{fmt(x[i])} repeats row {int(rows[i - 1])}; expected strictly increasing "
                                   f"{what} (repeated rows are refused in every file)", file, int(rows[i]), column)
        raise MeasurementError(f"{fmt(x[i])} does not increase from the previous row ({fmt(x[i - 1])}); "
                               f"expected strictly increasing {what}", file, int(rows[i]), column)


def check_uniform(x, column, file, rows, rtol=UNIFORM_RTOL):
    """Check that samples are strictly increasing and evenly spaced.

    Parameters
    ----------
    x : ndarray
        Sample positions (s or ft).
    column : str
        Column name for messages.
    file : str
        File name for messages.
    rows : ndarray of int
        File row number of each sample.
    rtol : float
        Every step must be within ``rtol`` times the median step of the median step.

    Returns
    -------
    float
        The mean step (units of ``x``).
    """
    if x.size < 2:
        raise MeasurementError(f"only {x.size} sample(s); expected at least 2", file, None, column)
    check_increasing(x, column, file, rows)
    d = np.diff(x)
    ref = float(np.median(d))
    bad = np.flatnonzero(np.abs(d - ref) > rtol * ref)
    if bad.size:
        i = int(bad[0]) + 1
        raise MeasurementError(f"step {d[i - 1]:.6g} from the previous row differs from the median step "
                               f"{ref:.6g} by more than {rtol:g} of it; expected uniform sampling",
                               file, int(rows[i]), column)
    return float((x[-1] - x[0]) / (x.size - 1))
