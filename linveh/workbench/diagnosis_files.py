"""Files of a diagnosis: ``linveh diagnose DIR --json OUT --report OUTDIR`` (the JSON and a Markdown report folder).

The diagnosis itself (:func:`linveh.workbench.diagnosis.diagnose`) writes nothing; this module owns
what reaches the disk.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from linveh.workbench.diagnosis import Diagnosis, diagnose

__all__ = ["run_cli", "write_markdown"]

def run_cli(path, json_out=None, report_out=None, force=False, progress=True, candidates=None, echo=True):
    """``linveh diagnose DIR [--json OUT] [--report OUTDIR]``.

    Parameters
    ----------
    path : path
        Measurement-set folder.
    json_out : path, optional
        Write the JSON here (refuses to overwrite an existing file unless ``force``).
    report_out : path, optional
        Folder for ``diagnosis.md`` and its PNG figures (refuses a non-empty folder unless ``force``).
    force : bool
        Allow overwriting.
    progress : bool
        Progress on stderr.
    candidates : iterable of str, optional
        Effect names to try (default all applicable).
    echo : bool
        Print the text report on stdout.

    Returns
    -------
    Diagnosis
    """
    if json_out is not None and Path(json_out).exists() and not force:
        raise FileExistsError(f"{json_out} exists; pass force=True (--force) to overwrite it")
    if report_out is not None:
        ro = Path(report_out)
        if ro.exists() and any(ro.iterdir()) and not force:
            raise FileExistsError(f"{ro} exists and is not empty; pass force=True (--force) to overwrite it")
    d = diagnose(path, candidates=candidates, progress=progress)
    if json_out is not None:
        d.to_json(json_out, force=force)
    if report_out is not None:
        write_markdown(d, report_out)
    if echo:
        print(d.report())
    return d


def write_markdown(d: Diagnosis, outdir) -> Path:
    """A small Markdown report with PNG figures in ``outdir``; returns the Markdown path."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    figs = d.plots(outdir)
    lines = [f"# Diagnosis: {d.set_path or d.vehicle}", "", "```", d.report(), "```", ""]
    for name in figs:
        lines += [f"![{name}]({name}.png)", ""]
    p = outdir / "diagnosis.md"
    p.write_text("\n".join(lines))
    for f in figs.values():
        plt.close(f)
    return p
