"""One table helper for every tabular result: ``to_frame(rows_or_columns)``.

pandas is an optional extra (``pip install linveh[pandas]`` or plain pandas): with
it, :func:`to_frame` returns a :class:`pandas.DataFrame`; without it a numpy
structured array with the same column names (``arr["column"]``, ``arr.dtype.names``).
The result classes call it from their ``.to_frame()`` methods, e.g.::

    def to_frame(self):
        from linveh._frame import to_frame
        return to_frame([dict(run=c.run, channel=c.channel, error_db=c.error_db) for c in self.cells])

Column names carry their unit as the CSV columns do (``speed_mph``, ``rms_g``,
``f_hz``); a dict of columns keeps its order, a list of row dicts takes the keys
of the first row (later rows may not add keys).
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["to_frame", "have_pandas"]


def have_pandas() -> bool:
    """Whether pandas can be imported (the optional extra)."""
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


def _columns(data):
    if isinstance(data, dict):
        cols = {str(k): np.asarray(v) for k, v in data.items()}
        cols = {k: (v.reshape(1) if v.ndim == 0 else v) for k, v in cols.items()}
        lengths = {k: v.shape[0] for k, v in cols.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError(f"data: columns of different lengths {lengths}")
        for k, v in cols.items():
            if v.ndim != 1:
                raise ValueError(f"data: column {k!r} is not one-dimensional (shape {v.shape})")
        return cols
    rows = list(data)
    if not rows:
        return {}
    if not all(isinstance(r, dict) for r in rows):
        raise ValueError("data: expected a dict of columns or a list of row dicts")
    keys = list(rows[0])
    for i, r in enumerate(rows):
        extra = set(r) - set(keys)
        if extra:
            raise ValueError(f"data: row {i} has keys {sorted(extra)} that row 0 does not")
    return {k: [r.get(k) for r in rows] for k in keys}


def _numpy_column(values):
    vals = list(values)
    if all(isinstance(v, (bool, np.bool_)) for v in vals):
        return np.asarray(vals, dtype=bool)
    if all(v is None or isinstance(v, numbers.Real) for v in vals):
        return np.asarray([np.nan if v is None else float(v) for v in vals], dtype=float)
    if all(v is None or isinstance(v, str) for v in vals):
        return np.asarray(["" if v is None else v for v in vals], dtype=str)
    return np.asarray(vals, dtype=object)


def to_frame(data, pandas=None):
    """A table of ``data`` as a pandas DataFrame (when installed) or a numpy structured array.

    Parameters
    ----------
    data : dict of columns or list of dict rows
        Column name -> 1-D values, or one dict per row (same keys).
    pandas : bool, optional
        Force (True) or refuse (False) pandas; default: pandas when importable.

    Returns
    -------
    pandas.DataFrame or numpy.ndarray (structured)
        Numbers as float (None -> NaN in the numpy form), text as str, other values as object.
    """
    cols = _columns(data)
    use = have_pandas() if pandas is None else bool(pandas)
    if use:
        import pandas as pd
        return pd.DataFrame({k: list(v) if not isinstance(v, np.ndarray) else v for k, v in cols.items()})
    arrays = {k: _numpy_column(np.asarray(v).tolist() if isinstance(v, np.ndarray) else v)
              for k, v in cols.items()}
    n = len(next(iter(arrays.values()))) if arrays else 0
    out = np.empty(n, dtype=[(k, a.dtype) for k, a in arrays.items()])
    for k, a in arrays.items():
        out[k] = a
    return out
