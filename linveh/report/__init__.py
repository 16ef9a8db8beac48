"""``linveh report``: the reproduction of the seed, section by section.

Each section is one module of this package exposing ``build(ctx) -> Section``;
:data:`SECTIONS` lists them in report order. A new section is one more module
and one more entry here.
"""

from __future__ import annotations

import datetime
import importlib
import json
import multiprocessing as mp
import os
import platform
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path

from linveh import __version__
from linveh.outputs import RUN_LOG, OwnedFolder

from .core import CSV_DIGITS, FIT_DIGITS, MD_DIGITS, Context, Figure, Table

__all__ = ["write_report", "build_sections", "write_tables", "section_lines", "section_findings_lines",
           "check_sections", "SECTIONS", "MARKER", "RUN_LOG", "SectionError"]

#: Section modules, in report order (module name under linveh.report; a dotted name is imported as given).
SECTIONS = ["terrain", "models", "frequency", "timedomain", "shake", "diagnosis"]

#: File that marks a folder as written by ``linveh report``.
MARKER = ".linveh-report.json"


def _anchor(title: str) -> str:
    """GitHub-style Markdown anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    keep = "".join(c for c in title.lower() if c.isalnum() or c in " -_")
    return keep.replace(" ", "-")


def _findings_lines(built) -> list:
    """Markdown lines of the "Key findings" list: each section's findings under a link to the section."""
    with_f = [sec for sec in built if getattr(sec, "findings", None)]
    lines = ["## Key findings", ""]
    if not with_f:
        return lines + ["No section reported findings.", ""]
    lines += ["What the reproduction found, section by section (numbers computed by this run; details "
              "and reasons in the sections below).", ""]
    for sec in with_f:
        lines += section_findings_lines(sec)
    return lines


def section_findings_lines(sec) -> list:
    """Markdown lines of one section's key findings in ``index.md`` (a link to the section, then the list)."""
    return [f"**[{sec.title}](#{_anchor(sec.title)})**", "", *[f"- {f}" for f in sec.findings], ""]


class SectionError(RuntimeError):
    """A report section failed while building (names the section; the cause is chained)."""


def check_sections(sections) -> list:
    """The section names to build, in report order as given; ``ValueError`` naming unknown ones.

    Parameters
    ----------
    sections : iterable of str or None
        Names from :data:`SECTIONS` (None: all).
    """
    if sections is None:
        return list(SECTIONS)
    if isinstance(sections, str):
        sections = [sections]
    try:
        names = list(sections)
    except TypeError:
        raise ValueError(f"--sections: expected section names, got {sections!r}") from None
    bad = [n for n in names if not isinstance(n, str) or n not in SECTIONS]
    if bad:
        raise ValueError(f"--sections: unknown {', '.join(map(str, bad))}; choose from {' '.join(SECTIONS)}")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"--sections: {', '.join(dup)} given twice")
    return names


def check_jobs(jobs, n_sections) -> int:
    """Number of worker processes: ``jobs`` (int >= 1) or None (the CPU count), capped at ``n_sections``
    (the number of tasks: sections, or their work items for sections that have them)."""
    if jobs is None:
        jobs = os.cpu_count() or 1
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"--jobs: expected a whole number >= 1, got {jobs!r}")
    return max(1, min(jobs, n_sections))


#: Build times (s) of the sections (a parallel run on the 2-core machine, ordering only) that order the
#: parallel schedule, longest first, when no earlier run log exists; in seconds like the sections' own
#: ``ITEM_TYPICAL_S``, so that whole sections and work items are ordered together.
_TYPICAL_S = {"diagnosis": 140.0, "shake": 75.0, "timedomain": 40.0, "frequency": 10.0, "models": 5.0,
              "terrain": 5.0}


#: Whether ``--jobs N`` splits sections with work items into their items (False: whole sections, the
#: schedule before work items; ``benchmarks/bench_report.py --compare-split`` measures both).
_SPLIT_WORK_ITEMS = True


def _last_log(outdir: Path) -> dict:
    """The previous run log of ``outdir`` (empty dict when absent or unreadable)."""
    try:
        log = json.loads((outdir / RUN_LOG).read_text())
        return log if isinstance(log, dict) else {}
    except (OSError, ValueError, TypeError):
        return {}


def _schedule(names, outdir: Path) -> list:
    """``names`` longest first, by the previous run log's section times (else :data:`_TYPICAL_S`)."""
    last = {}
    try:
        last = {k: float(v) for k, v in _last_log(outdir).get("section_seconds", {}).items()}
    except (ValueError, TypeError, AttributeError):
        pass
    return sorted(names, key=lambda n: -last.get(n, _TYPICAL_S.get(n, 1.0)))


def _section_module(name):
    """The module of section ``name`` (None when this version has no such module)."""
    modname = name if "." in name else f"linveh.report.{name}"
    try:
        return importlib.import_module(modname)
    except ModuleNotFoundError as e:
        if e.name == modname:
            return None
        raise


def _work_items(name, quick) -> list:
    """Keys of the independent work items of section ``name`` (its ``work_items(quick)``; [] if none)."""
    mod = _section_module(name)
    fn = getattr(mod, "work_items", None) if mod is not None else None
    return [str(k) for k in fn(quick)] if fn is not None else []


def _build_section(name, outdir, quick, t0, label, parts=None):
    """Build one section into ``outdir``; returns ``(section or None, seconds, timings)``.

    Runs in the parent process (serial) or in a worker process (parallel). ``parts``: the results
    of the section's work items (built beforehand by :func:`_build_item`), passed to its ``build``.
    """
    mod = _section_module(name)
    if mod is None:
        return None, 0.0, {}
    ctx = Context(outdir=Path(outdir), quick=quick, label=label, t0=t0)
    ctx.progress("started" if label else f"section {name} ...")
    t1 = time.time()
    try:
        sec = mod.build(ctx) if parts is None else mod.build(ctx, parts=parts)
    except Exception as e:
        raise SectionError(f"section {name} failed: {type(e).__name__}: {e}") from e
    el = time.time() - t1
    ctx.progress(f"built in {el:.1f} s" if label else f"section {name} built in {el:.1f} s")
    return sec, el, dict(ctx.timings)


def _build_item(name, key, outdir, quick, t0):
    """Build work item ``key`` of section ``name`` (in a worker); returns ``(part, seconds, timings)``."""
    mod = _section_module(name)
    ctx = Context(outdir=Path(outdir), quick=quick, label=f"{name}:{key}", t0=t0)
    ctx.progress("started")
    t1 = time.time()
    try:
        part = mod.build_item(ctx, key)
    except Exception as e:
        raise SectionError(f"section {name} failed in {key}: {type(e).__name__}: {e}") from e
    el = time.time() - t1
    ctx.progress(f"built in {el:.1f} s")
    return part, el, dict(ctx.timings)


def _worker_init():
    """Worker processes draw with Agg. (BLAS threads are left as in a serial run: the same
    numbers to the last digit, whether a section is built here or in the parent.)"""
    os.environ.setdefault("MPLBACKEND", "Agg")


def _build_all(names, staging: Path, quick, jobs, t0, order, outdir=None):
    """Build the sections (serially, or in ``jobs`` spawned worker processes); results in ``names`` order.

    In parallel, a section with work items (:class:`linveh.report.core.Part`) is split: its items are
    tasks of the pool beside the other sections, and the section is assembled from their parts (a
    task too) once all are done; its ``seconds`` are then the assembly's plus its items'. Tasks are
    submitted longest first: sections in ``order``, items by the previous run log's
    ``item_seconds`` (else the section module's ``ITEM_TYPICAL_S``), an item placed where its
    section's time would be. Serially (``jobs`` 1), each section builds its own items in turn.
    """
    results = {}
    if jobs <= 1:
        for name in names:
            results[name] = _build_section(name, staging, quick, t0, None)
        return results
    last = _last_log(Path(outdir)) if outdir is not None else {}
    last_items = last.get("item_seconds") if isinstance(last.get("item_seconds"), dict) else {}
    last_secs = last.get("section_seconds") if isinstance(last.get("section_seconds"), dict) else {}
    def seconds(x, default):
        try:
            return float(x) if x is not None else float(default)
        except (TypeError, ValueError):
            return float(default)

    tasks, items_of = [], {}
    for rank, name in enumerate(order):
        keys = _work_items(name, quick) if _SPLIT_WORK_ITEMS else []
        if keys:
            items_of[name] = keys
            typical = getattr(_section_module(name), "ITEM_TYPICAL_S", {})
            for k in keys:
                tasks.append((seconds(last_items.get(f"{name}:{k}"), typical.get(k, 1.0)), rank, "item", name, k))
        else:
            tasks.append((seconds(last_secs.get(name), _TYPICAL_S.get(name, 1.0)), rank, "section", name, None))
    tasks.sort(key=lambda t: (-t[0], t[1]))
    item_out = {n: {} for n in items_of}
    item_s = {}
    ctx = mp.get_context("spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_worker_init) as pool:
        futs = {}
        for _, _, kind, name, key in tasks:
            if kind == "item":
                futs[pool.submit(_build_item, name, key, str(staging), quick, t0)] = (kind, name, key)
            else:
                futs[pool.submit(_build_section, name, str(staging), quick, t0, name)] = (kind, name, key)
        try:
            while futs:
                done, _ = wait(list(futs), return_when=FIRST_COMPLETED)
                for fut in done:
                    kind, name, key = futs.pop(fut)
                    out = fut.result()
                    if kind == "item":
                        item_out[name][key] = out
                        item_s[f"{name}:{key}"] = out[1]
                        if len(item_out[name]) == len(items_of[name]):
                            parts = {k: item_out[name][k][0] for k in items_of[name]}
                            futs[pool.submit(_build_section, name, str(staging), quick, t0, name,
                                             parts)] = ("assemble", name, None)
                    elif kind == "assemble":
                        sec, el, tim = out
                        tim = dict(tim)
                        for k in items_of[name]:
                            tim.update(item_out[name][k][2])
                        results[name] = (sec, el + sum(item_out[name][k][1] for k in items_of[name]), tim)
                    else:
                        results[name] = out
        except BaseException:
            # a section failed (or Ctrl-C): stop the others now rather than after their build
            for proc in list(getattr(pool, "_processes", {}).values()):
                proc.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
            raise
    results["_item_seconds"] = item_s
    return results


def section_lines(sec) -> list:
    """Markdown lines of one built section in ``index.md``: its heading, text, tables and figures."""
    lines = [f"## {sec.title}", ""]
    for item in sec.items:
        if isinstance(item, Table):
            lines += [f"**{item.title}** (`tables/{item.name}.csv`)", "", item.markdown(), ""]
            if item.notes:
                lines += [item.notes, ""]
        elif isinstance(item, Figure):
            lines += [f"![{item.caption}]({Path(item.path).as_posix()})", "", f"*{item.caption}*", ""]
        else:
            lines += [str(item), ""]
    return lines


def _index_lines(built) -> list:
    lines = ["# linveh report: reproduction of NASA CR-1399 (1969)", "",
             "Generated by `linveh report`. Each table sets linveh's value beside the seed's "
             "printed value and their ratio; CSV copies are in `tables/`, figures in `figures/`. "
             f"Numbers carry {CSV_DIGITS} significant digits in the CSVs (fitted results of the diagnosis "
             f"{FIT_DIGITS}) and {MD_DIGITS} here, or the decimals the text states; round-off below a column's "
             "resolution (10⁻⁹ of its largest entry unless its notes say otherwise) is written as 0, so the "
             "report does not depend on the last bits of a float.",
             "", "## Contents", ""]
    for i, sec in enumerate(built, 1):
        lines.append(f"{i}. [{sec.title}](#{_anchor(sec.title)})")
    lines.append("")
    lines += _findings_lines(built)
    for sec in built:
        lines += section_lines(sec)
    return lines


def write_tables(built, folder) -> list:
    """Write the CSV of every table of the built sections into ``folder/tables``; returns the paths."""
    paths = []
    for sec in built:
        for item in sec.items:
            if isinstance(item, Table):
                (Path(folder) / "tables").mkdir(exist_ok=True)
                paths.append(item.write_csv(Path(folder) / "tables"))
    return paths


def build_sections(sections=None, outdir=".", quick=False) -> list:
    """Build sections one after the other in this process; returns the built :class:`Section` objects.

    What :func:`write_report` assembles, without the staging folder, the marker, the tables' CSVs
    (:func:`write_tables`) or the index: for tests and tools that inspect the sections' raw values.
    Figures are saved under ``outdir/figures``.

    Parameters
    ----------
    sections : list of str, optional
        Names from :data:`SECTIONS` (default all), in the order to build.
    outdir : path
        Existing folder the sections write their figures into.
    quick : bool
        Shorter simulations (see :func:`write_report`).
    """
    names = check_sections(sections)
    t0 = time.time()
    built = [_build_section(name, Path(outdir), quick, t0, None)[0] for name in names]
    return [sec for sec in built if sec is not None]


def write_report(outdir="reports", force=False, sections=None, quick=False, jobs=1) -> Path:
    """Write the report (Markdown index, PNG figures, CSV tables) into ``outdir``.

    Every argument is checked before the disk is touched. The sections are built into a
    staging folder inside ``outdir`` and moved into place at the end (an interrupted or
    failed run leaves the previous report whole). The marker :data:`MARKER` lists every
    file written with its SHA-256; a later run deletes or overwrites only those files, and
    only while unchanged (:class:`linveh.outputs.OwnedFolder`). Timings, the date and the
    machine go to the run log ``.linveh-run.json`` beside it (keep it out of version control):
    on the same machine and versions a re-run reproduces every other file byte for byte.

    Parameters
    ----------
    outdir : path
        Output folder; its parent must exist. A non-empty folder not written by
        ``linveh report`` is refused unless ``force``.
    force : bool
        Write into a folder that ``linveh report`` did not write, and overwrite files of
        the same name that it did not write (or that changed since). Other files are left
        alone and listed on stderr.
    sections : list of str, optional
        Subset of :data:`SECTIONS` (default all).
    quick : bool
        Shorter simulations (for tests); the numbers are then noisier.
    jobs : int or None
        Worker processes building sections in parallel (spawned; None: the CPU count).
        1 builds in this process.

    Returns
    -------
    Path of ``index.md``.

    Raises
    ------
    ValueError
        Unknown section, bad ``jobs``, or an output path that cannot be written
        (:class:`linveh.outputs.OutputPathError`).
    FileExistsError
        Writing would overwrite a file that ``linveh report`` did not write
        (:class:`linveh.outputs.OwnershipError`).
    SectionError
        A section failed while building (nothing was changed in ``outdir``).
    """
    names = check_sections(sections)
    jobs = check_jobs(jobs, sum(max(1, len(_work_items(n, quick))) if _SPLIT_WORK_ITEMS else 1
                                for n in names))     # one task per section or work item
    outdir = Path(outdir)
    folder = OwnedFolder(outdir, MARKER, "linveh report", force=force, option="--out").check()
    order = _schedule(names, outdir)
    t0 = time.time()
    staging = folder.stage()
    try:
        results = _build_all(names, staging, quick, jobs, t0, order, outdir)
        item_s = results.pop("_item_seconds", {})
        built, absent = [], []
        for name in names:
            sec = results[name][0]
            if sec is None:
                absent.append(name)
                print(f"linveh report: section {name}: not available in this version", file=sys.stderr)
            else:
                built.append(sec)
        write_tables(built, staging)
        (staging / "index.md").write_text("\n".join(_index_lines(built)), encoding="utf-8")
        run_log = {"date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
                   "linveh": __version__, "python": platform.python_version(), "machine": platform.machine(),
                   "cpu_count": os.cpu_count(), "jobs": jobs, "quick": bool(quick),
                   "seconds_total": round(time.time() - t0, 2),
                   "section_seconds": {n: round(results[n][1], 2) for n in names if results[n][0] is not None},
                   "timings": {n: results[n][2] for n in names if results[n][2]}}
        if item_s:
            run_log["item_seconds"] = {k: round(v, 2) for k, v in sorted(item_s.items())}
        folder.commit(info={"sections": [s.title for s in built], "quick": bool(quick)}, run_log=run_log)
    except BaseException:
        folder.abort()
        raise
    index = outdir / "index.md"
    print(f"[{time.time() - t0:7.1f} s] report written: {index}", file=sys.stderr, flush=True)
    return index
