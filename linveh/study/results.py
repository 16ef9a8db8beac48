"""The tidy results table of a study: its columns, the streaming file writer, resume, and the result.

One row per (case, output, quantity, channel). Columns, in order:

``case`` (index), ``case_key`` (16 hex digits), ``seed`` (the case's road seed), every
case variable (``speed_mph``, ``param.c_susp``, ...), ``output``, ``quantity``,
``channel``, ``value``, ``unit``, ``error`` (``""`` or ``"Type: message"``),
``time_s`` (wall time of the output, s) and ``case_rows`` (how many rows the case
wrote: a case is complete in a file when all of them are there).

Streaming. Rows are appended as cases finish, one case at a time, and flushed:
a 100,000-case study keeps only its in-flight cases in memory. ``.csv`` files are
written directly; ``.parquet`` files (with pyarrow) are streamed to a CSV journal
``<out>.partial.csv`` and converted in chunks to Parquet when the study completes.

Resume. An existing file (or journal) is read back; its complete cases whose key
and seed match the study are kept (a case cut by an interruption, a half-written
last line included, is dropped and redone), the file is rewritten with them, and
only the other cases run. Rows of cases that are not in the study make it an error.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

__all__ = ["FIXED_COLUMNS", "ResultWriter", "StudyResult", "columns", "read_rows"]

_HEAD = ("case", "case_key", "seed")
_TAIL = ("output", "quantity", "channel", "value", "unit", "error", "time_s", "case_rows")
#: Columns present in every study (variables go between the two groups).
FIXED_COLUMNS = _HEAD + _TAIL
_INT_COLS = ("case", "seed", "case_rows", "replicate")
_FLOAT_COLS = ("value", "time_s", "speed_mph", "C_ft", "coherence")
#: String case variables: an empty cell is a case without the variable (None).
_STR_VARS = ("soil", "profile", "set_dir")


def columns(variables):
    """Table columns for a study with these variables."""
    clash = [v for v in variables if v in FIXED_COLUMNS]
    if clash:
        raise ValueError(f"variables: {clash} clash with the table's own columns")
    return _HEAD + tuple(variables) + _TAIL


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)
    return str(v)


def _parse(col, text):
    if col in _INT_COLS:
        return int(text) if text != "" else None
    if col in _FLOAT_COLS or col.startswith(("param.", "effect.")):
        return float(text) if text != "" else math.nan
    return None if text == "" and col in _STR_VARS else text


def read_rows(path, cols=None):
    """Iterate over the rows of a results CSV as dicts of typed values.

    Parameters
    ----------
    path : path
        A CSV written by :class:`ResultWriter`.
    cols : sequence of str, optional
        Expected header (ValueError naming the file if it differs).

    Yields
    ------
    dict
    """
    with open(path, newline="", encoding="utf-8") as fh:
        rd = csv.reader(fh)
        header = next(rd, None)
        if header is None:
            return
        if cols is not None and tuple(header) != tuple(cols):
            raise ValueError(f"out: {path} has the columns {header}, not those of this study {list(cols)}; "
                             "write to another file or delete it")
        for rec in rd:
            if len(rec) != len(header):
                continue                       # a line cut by an interruption
            try:
                yield {c: _parse(c, t) for c, t in zip(header, rec)}
            except ValueError:
                continue


def _complete_rows(path, cols, known):
    """Rows of the complete cases of ``path`` (grouped by case), checked against ``known`` (key -> seed)."""
    groups = {}
    for r in read_rows(path, cols):
        groups.setdefault(r["case_key"], []).append(r)
    kept = {}
    for key, rows in groups.items():
        if key not in known:
            raise ValueError(f"out: {path} holds case {key} (case {rows[0]['case']}) that is not in this study; "
                             "write to another file or delete it")
        if rows[0]["seed"] != known[key]:
            raise ValueError(f"out: {path} holds case {key} with seed {rows[0]['seed']}, this study gives it "
                             f"seed {known[key]} (another study seed); write to another file or delete it")
        if all(r["case_rows"] == len(rows) for r in rows):
            kept[key] = rows
    return kept


class ResultWriter:
    """Append a study's rows to a CSV (or Parquet) file as cases finish.

    Parameters
    ----------
    path : path
        ``.csv`` or ``.parquet`` (needs pyarrow).
    cols : sequence of str
        The study's columns (:func:`columns`).
    known : dict
        Case key -> seed of every case of the study (to check a file being resumed).
    resume : bool
        Keep the complete cases of an existing file (True) or start it afresh (False).

    Attributes
    ----------
    done : set
        Keys of the complete cases already in the file.
    """

    def __init__(self, path, cols, known, resume=True):
        self.path = Path(path)
        self.cols = tuple(cols)
        self.parquet = self.path.suffix.lower() == ".parquet"
        if self.parquet:
            try:
                import pyarrow  # noqa: F401
            except ImportError:
                raise ValueError(f"out: {self.path} is a Parquet file, which needs pyarrow "
                                 "(pip install pyarrow); or write a .csv file") from None
            self.journal = self.path.with_name(self.path.name + ".partial.csv")
        else:
            suffix = self.path.suffix.lower()
            if suffix not in (".csv", ""):
                raise ValueError(f"out: expected a .csv or .parquet file, got {self.path}")
            self.journal = self.path
        self.path.parent.mkdir(parents=True, exist_ok=True)
        kept = {}
        if resume:
            if self.journal.exists():
                kept = _complete_rows(self.journal, self.cols, known)
            elif self.parquet and self.path.exists():
                kept = self._parquet_rows(known)
        self.done = set(kept)
        tmp = self.journal.with_name(self.journal.name + ".tmp")
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(self.cols)
            for rows in kept.values():
                for r in rows:
                    w.writerow([_cell(r.get(c)) for c in self.cols])
        os.replace(tmp, self.journal)
        self._fh = open(self.journal, "a", newline="", encoding="utf-8")
        self._w = csv.writer(self._fh)

    def _parquet_rows(self, known):
        import pyarrow.csv as pacsv
        import pyarrow.parquet as pq
        tmp = self.journal.with_name(self.journal.name + ".from-parquet")
        pacsv.write_csv(pq.read_table(self.path, columns=list(self.cols)), tmp)
        try:
            return _complete_rows(tmp, self.cols, known)
        finally:
            tmp.unlink()

    def write_case(self, rows):
        """Append one case's rows (dicts with every column) and flush."""
        for r in rows:
            self._w.writerow([_cell(r.get(c)) for c in self.cols])
        self._fh.flush()

    def close(self, complete=True):
        """Close the file; for Parquet, convert the journal when the study is ``complete``."""
        if self._fh.closed:
            return
        self._fh.close()
        if self.parquet and complete:
            self._to_parquet()

    def _to_parquet(self):
        import pyarrow as pa
        import pyarrow.csv as pacsv
        import pyarrow.parquet as pq
        types = {c: pa.string() for c in self.cols}
        types.update({c: pa.float64() for c in self.cols if c in _FLOAT_COLS or c.startswith(("param.", "effect."))})
        types.update({c: pa.int64() for c in self.cols if c in _INT_COLS})
        opts = pacsv.ConvertOptions(column_types=types, strings_can_be_null=False)
        reader = pacsv.open_csv(self.journal, convert_options=opts)
        tmp = self.path.with_name(self.path.name + ".tmp")
        with pq.ParquetWriter(tmp, reader.schema) as w:
            for batch in reader:
                w.write_batch(batch)
        os.replace(tmp, self.path)
        self.journal.unlink()


class StudyResult:
    """The result of :func:`linveh.study.run_study`: a tidy table (see the module docstring).

    Attributes
    ----------
    spec : StudySpec
    path : Path or None
        The results file (rows are read from it), or None (rows held in memory).
    columns : tuple of str
    n_cases : int
        Cases in the study.
    n_run : int
        Cases computed by this call (the others were resumed from the file).
    n_failed : int
        Cases with at least one error row.
    elapsed_s : float
        Wall time of the call, s.
    where : str
        Where it ran (``"serial"``, ``"local cluster, 2 workers"``, ``"dask <address>"``).
    notes : list of str
    """

    def __init__(self, spec, cols, path=None, rows=None, n_cases=0, n_run=0, n_failed=0, elapsed_s=0.0,
                 where="serial", notes=()):
        self.spec = spec
        self.columns = tuple(cols)
        self.path = None if path is None else Path(path)
        self._rows = rows
        self.n_cases, self.n_run, self.n_failed = n_cases, n_run, n_failed
        self.elapsed_s, self.where, self.notes = elapsed_s, where, list(notes)

    def rows(self):
        """Iterate over the rows (dicts), in case order (file order within a case)."""
        if self._rows is not None:
            yield from sorted(self._rows, key=lambda r: r["case"])
            return
        if self.path.suffix.lower() == ".parquet":
            import pyarrow.parquet as pq
            yield from sorted(pq.read_table(self.path).to_pylist(), key=lambda r: r["case"])
            return
        yield from sorted(read_rows(self.path, self.columns), key=lambda r: r["case"])

    def errors(self):
        """The rows that carry an error."""
        return [r for r in self.rows() if r["error"]]

    def to_frame(self):
        """The table as a ``pandas.DataFrame`` (needs pandas), sorted by case."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_frame needs pandas: pip install \"linveh[dist]\" (or pandas); "
                              "StudyResult.rows() gives the rows without it") from None
        if self._rows is None and self.path.suffix.lower() == ".parquet":
            df = pd.read_parquet(self.path)
        else:
            df = pd.DataFrame(list(self.rows()), columns=list(self.columns))
        df["error"] = df["error"].fillna("")
        return df.sort_values("case", kind="stable").reset_index(drop=True)

    def __len__(self):
        return len(self._rows) if self._rows is not None else sum(1 for _ in self.rows())

    def summary(self) -> str:
        """One paragraph: cases, failures, time and where it ran."""
        lines = [f"study {self.spec.name!r}: {self.n_cases} cases ({self.n_run} run now, "
                 f"{self.n_cases - self.n_run} resumed), {self.n_failed} with errors; "
                 f"{self.elapsed_s:.1f} s on {self.where}"]
        if self.path is not None:
            lines.append(f"results: {self.path}")
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)

    def __repr__(self):
        return f"StudyResult({self.spec.name!r}, cases={self.n_cases}, failed={self.n_failed}, where={self.where!r})"
