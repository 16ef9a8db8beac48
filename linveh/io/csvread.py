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

* the header must contain the required columns, no duplicates, and no column that
  the caller does not know (an unknown channel is an error, not ignored);
* every data row has exactly as many cells as the header; a completely empty line
  is an error too (it is more often a truncated file than a spacer);
* numeric cells must parse as finite floats: ``nan``, ``inf`` and empty cells are
  errors naming the cell.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

__all__ = ["MeasurementError", "read_table", "check_uniform", "UNIFORM_RTOL"]

#: Relative tolerance of "uniform sampling": every step must equal the median step
#: within ``UNIFORM_RTOL`` times the median step (0.1 %: a CSV written with 6
#: significant digits of t_s at 100 Hz over 1000 s passes, a dropped or repeated
#: sample does not). The returned step is the mean step (last - first)/(n - 1).
UNIFORM_RTOL = 1e-3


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


def _float_cell(text, file, row, column, positive=False, nonnegative=False):
    s = text.strip()
    if s == "":
        raise MeasurementError("empty cell; expected a number", file, row, column)
    try:
        v = float(s)
    except ValueError:
        raise MeasurementError(f"{s!r} is not a number", file, row, column) from None
    if not math.isfinite(v):
        raise MeasurementError(f"{s!r}: expected a finite number (NaN and inf are not allowed)",
                               file, row, column)
    if positive and v <= 0:
        raise MeasurementError(f"{s!r}: expected a number > 0", file, row, column)
    if nonnegative and v < 0:
        raise MeasurementError(f"{s!r}: expected a number >= 0", file, row, column)
    return v


def read_table(path, *, required, optional=(), numeric=(), positive=(), nonnegative=(),
               first=None, label=None, extra_check=None):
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
        Missing file, empty file, bad header, ragged row, bad cell.
    """
    path = Path(path)
    name = label or str(path)
    if not path.is_file():
        raise MeasurementError(f"file not found ({path})", name)
    try:
        with path.open(newline="") as fh:
            lines = list(csv.reader(fh))
    except UnicodeDecodeError as exc:
        raise MeasurementError(f"not a text CSV file ({exc})", name) from None
    if not lines:
        raise MeasurementError("empty file; expected a header row " + ",".join(required), name)
    header = [h.strip() for h in lines[0]]
    allowed = list(required) + [c for c in optional if c not in required]
    seen = set()
    for c in header:
        if c == "":
            raise MeasurementError("empty column name in the header", name, 1)
        if c in seen:
            raise MeasurementError(f"column {c!r} appears twice in the header", name, 1, c)
        seen.add(c)
        if c not in allowed:
            raise MeasurementError(f"unknown column {c!r}; expected only {', '.join(allowed)}",
                                   name, 1, c)
    missing = [c for c in required if c not in header]
    if missing:
        raise MeasurementError(f"missing column(s) {', '.join(missing)}; header is "
                               f"{','.join(header)}", name, 1)
    if first is not None and header[0] != first:
        raise MeasurementError(f"the first column must be {first}, got {header[0]!r}", name, 1, header[0])
    data_lines = lines[1:]
    if not data_lines:
        raise MeasurementError("no data rows after the header", name)
    pos = set(positive)
    nonneg = set(nonnegative)
    num = set(numeric)
    out = {c: [] for c in header}
    for r, cells in enumerate(data_lines, start=2):
        if len(cells) != len(header):
            if not any(cell.strip() for cell in cells):
                raise MeasurementError("empty row; expected data (remove blank lines)", name, r)
            raise MeasurementError(f"{len(cells)} cells, the header has {len(header)}", name, r)
        for c, cell in zip(header, cells):
            if c in num:
                out[c].append(_float_cell(cell, name, r, c, c in pos, c in nonneg))
            else:
                s = cell.strip()
                if s == "":
                    raise MeasurementError("empty cell; expected text", name, r, c)
                out[c].append(s)
        if extra_check is not None:
            extra_check(r, {c: out[c][-1] for c in header})
    cols = {c: (np.asarray(v, dtype=float) if c in num else v) for c, v in out.items()}
    return header, cols, np.arange(2, 2 + len(data_lines))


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
    d = np.diff(x)
    bad = np.flatnonzero(d <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise MeasurementError(f"{x[i]!r} does not increase from the previous row ({x[i - 1]!r}); "
                               f"expected strictly increasing values", file, int(rows[i]), column)
    ref = float(np.median(d))
    bad = np.flatnonzero(np.abs(d - ref) > rtol * ref)
    if bad.size:
        i = int(bad[0]) + 1
        raise MeasurementError(f"step {d[i - 1]:.6g} from the previous row differs from the median step "
                               f"{ref:.6g} by more than {rtol:g} of it; expected uniform sampling",
                               file, int(rows[i]), column)
    return float((x[-1] - x[0]) / (x.size - 1))
