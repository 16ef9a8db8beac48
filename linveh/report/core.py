"""Building blocks of ``linveh report``: tables, figures and sections.

Every report section module (``linveh/report/<name>.py``) exposes
``build(ctx) -> Section``. A :class:`Section` holds Markdown text, :class:`Table`
objects (written as CSV and rendered as Markdown) and :class:`Figure` objects
(PNG files already saved under ``ctx.figdir``). The index
(:func:`linveh.report.write_report`) assembles them.
"""

from __future__ import annotations

import csv
import numbers
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from linveh.numfmt import column_resolution, format_number, num
from linveh.outputs import PNG_METADATA

__all__ = ["Table", "Figure", "Section", "Part", "Context", "ratio", "fmt", "num", "PNG_METADATA"]


def fmt(x, digits=4, resolution=0.0):
    """Text of a cell: numbers with ``digits`` significant digits through
    :func:`linveh.numfmt.format_number` (``|x| < resolution`` and negative zero as ``0``), None as ``—``,
    booleans as yes/no, ints exactly, other values by ``str``."""
    if x is None:
        return "—"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, numbers.Integral):
        return str(int(x))
    if isinstance(x, numbers.Real):
        return format_number(x, f".{digits}g", resolution)
    return str(x)


#: Significant digits of a table's numbers in its CSV copy unless the table states others: more than
#: the seed prints (2-4) and than every tolerance the report applies (>= 0.1 %) needs, and far fewer
#: than the ~13 that survive another BLAS kernel.
CSV_DIGITS = 6

#: Significant digits in the Markdown rendering of a table (index.md).
MD_DIGITS = 4

#: Significant digits of fitted results in CSV tables (the diagnosis's errors, scores, improvements and
#: diagnosed RMS): the fit stops at ftol 1e-5 on the cost and xtol 1e-3 on the scaled parameters
#: (:mod:`linveh.workbench.fitting`), so more digits would state what the solver does not determine.
FIT_DIGITS = 4


def ratio(a, b):
    """``a / b`` or None when either is missing or b is 0."""
    if a is None or b is None or b == 0:
        return None
    return a / b


@dataclass
class Table:
    """A report table.

    Parameters
    ----------
    name : str
        File stem of the CSV (``<name>.csv``), e.g. ``"table_A4"``.
    title : str
        Caption, naming the seed table it reproduces, e.g. ``"Table A-4 ..."``.
    columns : list of str
        Column names **with units**, e.g. ``"rms_ft"``, ``"seed_rms_ft"``.
    rows : list of list
        Cells; numbers stay numbers (formatted on output).
    notes : str
        Markdown shown under the table (tolerances, disagreements and reasons).
    digits : int or dict
        Significant digits of the numbers in the CSV copy (default :data:`CSV_DIGITS`), or
        ``{column: digits}`` for the columns that need another precision (the others keep the
        default). The Markdown shows :data:`MD_DIGITS` (at most the CSV's).
    resolution : float or dict, optional
        Round-off floor: cells with ``|x| <`` it are written as ``0``. A float applies to every
        column, ``{column: floor}`` to those columns; a column without one gets
        :data:`linveh.numfmt.REL_NOISE` times its largest magnitude.

    Every number goes through :func:`linveh.numfmt.format_number` (CSV and Markdown alike), so the
    written table does not depend on the last bits of a float (another CPU or BLAS kernel): a result
    is written with the digits it is known to, and round-off noise and negative zero as 0.
    """

    name: str
    title: str
    columns: list
    rows: list = field(default_factory=list)
    notes: str = ""
    digits: object = None
    resolution: object = None

    def add(self, *cells):
        if len(cells) != len(self.columns):
            raise ValueError(f"table {self.name}: row has {len(cells)} cells, expected {len(self.columns)}")
        self.rows.append(list(cells))

    def _digits(self, col) -> int:
        d = self.digits.get(col, CSV_DIGITS) if isinstance(self.digits, dict) else self.digits
        return CSV_DIGITS if d is None else int(d)

    def resolutions(self) -> list:
        """The round-off floor of each column (list, in column order; see ``resolution``)."""
        out = []
        for i, col in enumerate(self.columns):
            res = self.resolution.get(col) if isinstance(self.resolution, dict) else self.resolution
            out.append(float(res) if res is not None else column_resolution(r[i] for r in self.rows))
        return out

    def cells(self, markdown=False) -> list:
        """The rows as text, every number rounded through :func:`fmt`: the CSV's cells (the table's
        ``digits``; None empty, booleans ``True``/``False``) or, with ``markdown``, the Markdown's
        (:data:`MD_DIGITS`, capped at the column's; None ``—``, booleans yes/no)."""
        res = self.resolutions()
        d = [min(MD_DIGITS, self._digits(c)) if markdown else self._digits(c) for c in self.columns]

        def cell(c, i):
            if not markdown and (c is None or isinstance(c, (bool, np.bool_))):
                return "" if c is None else str(bool(c))
            return fmt(c, d[i], res[i])
        return [[cell(c, i) for i, c in enumerate(r)] for r in self.rows]

    def write_csv(self, directory) -> Path:
        """Write ``<name>.csv`` into ``directory`` (numbers with the table's ``digits``; empty cells for
        None); returns its path."""
        path = Path(directory) / f"{self.name}.csv"
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(self.columns)
            w.writerows(self.cells())
        return path

    def column(self, name):
        """The cells of column ``name`` (list, in row order); ``ValueError`` for an unknown column."""
        if name not in self.columns:
            raise ValueError(f"table {self.name}: no column {name!r}; columns: {self.columns}")
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def records(self):
        """The rows as dicts keyed by column name (list of dict)."""
        return [dict(zip(self.columns, r)) for r in self.rows]

    def markdown(self) -> str:
        head = "| " + " | ".join(self.columns) + " |"
        sep = "|" + "|".join("---" for _ in self.columns) + "|"
        body = ["| " + " | ".join(r) + " |" for r in self.cells(markdown=True)]
        return "\n".join([head, sep, *body])


@dataclass
class Figure:
    """A saved PNG figure, ``path`` relative to the report folder or absolute."""

    path: Path
    caption: str


@dataclass
class Section:
    """One report section: a title, Markdown paragraphs, tables and figures, in order.

    ``findings`` holds short plain-words results (Markdown, 1-2 sentences each) that the
    index lists under "Key findings"; add them with :meth:`finding`, formatting the
    numbers from the section's own results.
    """

    title: str
    items: list = field(default_factory=list)
    findings: list = field(default_factory=list)

    def finding(self, md: str):
        """Add one key finding (Markdown str, 1-2 sentences); returns the section."""
        if not isinstance(md, str) or not md.strip():
            raise ValueError(f"finding: expected a non-empty Markdown string, got {md!r}")
        self.findings.append(md.strip())
        return self

    def text(self, md: str):
        self.items.append(md)
        return self

    def table(self, t: Table):
        self.items.append(t)
        return t

    def figure(self, f: Figure):
        self.items.append(f)
        return f


@dataclass
class Part(Section):
    """What one *work item* of a section returns: its share of the section's items and findings, in order.

    A section whose work splits into independent pieces (e.g. one diagnosis per measurement set)
    exposes ``work_items(quick) -> list of str`` and ``build_item(ctx, key) -> Part``, and its
    ``build(ctx, parts=None)`` assembles the parts in report order (``parts=None``: it builds them
    itself, one after the other). ``linveh report --jobs N`` runs the items of every such section
    in the process pool beside the other sections, then assembles. ``data`` carries picklable
    values the assembly needs besides the items (e.g. a summary table's row).
    """

    data: dict = field(default_factory=dict)

    def into(self, sec: Section) -> Section:
        """Append this part's items and findings to ``sec`` (in order); returns ``sec``."""
        sec.items.extend(self.items)
        sec.findings.extend(self.findings)
        return sec


@dataclass
class Context:
    """What a section builder gets: its output folder, a progress printer, a timing log.

    Parameters
    ----------
    outdir : Path
        Folder the section writes into (figures under ``figdir``); during ``linveh report``
        a staging folder that is moved into place when every section is built.
    quick : bool
        Shorter simulations (tests); noisier numbers.
    label : str, optional
        Shown in progress lines (the section name when sections run in parallel).
    t0 : float
        Start of the run (``time.time()``, s): progress lines show the time since then.

    Timings (s) never go into tables, text or findings (a re-run must reproduce the
    committed files): record them with :meth:`timing`; ``linveh report`` writes them to the
    run log (``.linveh-run.json``, not under version control).
    """

    outdir: Path
    quick: bool = False
    label: str = None
    t0: float = field(default_factory=time.time)
    timings: dict = field(default_factory=dict)

    @property
    def figdir(self) -> Path:
        p = Path(self.outdir) / "figures"
        p.mkdir(parents=True, exist_ok=True)
        return p

    @property
    def tabledir(self) -> Path:
        p = Path(self.outdir) / "tables"
        p.mkdir(parents=True, exist_ok=True)
        return p

    def progress(self, msg: str):
        """Print ``[  12.3 s] msg`` (with the label, if any) on stderr."""
        lab = f"{self.label}: " if self.label and not str(msg).startswith(self.label) else ""
        print(f"[{time.time() - self.t0:7.1f} s] {lab}{msg}", file=sys.stderr, flush=True)

    def timing(self, name: str, seconds: float):
        """Record a timing (``seconds``, s) under ``name`` for the run log; returns ``seconds``."""
        if not isinstance(name, str) or not name:
            raise ValueError(f"timing: expected a non-empty name, got {name!r}")
        self.timings[name] = round(float(seconds), 3)
        return seconds

    def savefig(self, fig, name: str, caption: str) -> Figure:
        """Save a matplotlib figure as ``figures/<name>.png`` (fixed metadata) and close it."""
        import matplotlib.pyplot as plt
        path = self.figdir / f"{name}.png"
        fig.savefig(path, dpi=90, bbox_inches="tight", metadata=PNG_METADATA)
        plt.close(fig)
        return Figure(path=Path("figures") / path.name, caption=caption)
