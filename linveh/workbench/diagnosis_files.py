"""Files of a diagnosis: ``linveh diagnose DIR --json OUT --report OUTDIR`` (the JSON and a Markdown report folder).

The diagnosis itself (:func:`linveh.workbench.diagnosis.diagnose`) writes nothing; this module owns
what reaches the disk. Both outputs are checked before the diagnosis runs
(:mod:`linveh.outputs`): the JSON file's folder must exist, the JSON path must not be a folder,
and an existing file is replaced only with ``force``; the report folder is an
:class:`~linveh.outputs.OwnedFolder` (marker :data:`MARKER`), so a re-run deletes or
overwrites only the files an earlier ``linveh diagnose --report`` wrote there, unchanged.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from linveh.outputs import PNG_METADATA, OwnedFolder, check_file, write_file
from linveh.workbench.diagnosis import Diagnosis, diagnose

__all__ = ["run_cli", "write_markdown", "report_folder", "MARKER"]

#: Marker of a folder written by ``linveh diagnose --report`` (files with their SHA-256).
MARKER = ".linveh-diagnosis.json"
_TOOL = "linveh diagnose"


def report_folder(outdir, force=False, option="--report") -> OwnedFolder:
    """The checked :class:`~linveh.outputs.OwnedFolder` of a diagnosis report (raises before any work)."""
    return OwnedFolder(outdir, MARKER, _TOOL, force=force, option=option).check()


def run_cli(path, json_out=None, report_out=None, force=False, progress=True, candidates=None, echo=True,
            n_jobs=1):
    """``linveh diagnose DIR [--json OUT] [--report OUTDIR]``.

    Parameters
    ----------
    path : path
        Measurement-set folder.
    json_out : path, optional
        Write the JSON here. Its folder must exist; an existing file is replaced only
        with ``force``; a folder is refused (even with ``force``).
    report_out : path, optional
        Folder for ``diagnosis.md`` and its PNG figures (an
        :class:`~linveh.outputs.OwnedFolder`: a non-empty folder not written by
        ``linveh diagnose`` is refused unless ``force``; other files are left alone).
    force : bool
        Allow overwriting (see above).
    progress : bool
        Progress on stderr.
    candidates : iterable of str, optional
        Effect names to try (default all applicable).
    echo : bool
        Print the text report on stdout.
    n_jobs : int
        Worker processes for the candidate fits (:func:`~linveh.workbench.diagnosis.diagnose`; the
        result does not depend on it).

    Returns
    -------
    Diagnosis

    Raises
    ------
    linveh.outputs.OutputPathError, linveh.outputs.OwnershipError
        An output path that cannot or may not be written, before the diagnosis runs.
    """
    if json_out is not None:
        json_out = check_file(json_out, "--json", force=force)
    folder = report_folder(report_out, force=force) if report_out is not None else None
    d = diagnose(path, candidates=candidates, progress=progress, n_jobs=n_jobs)
    if json_out is not None:
        write_file(json_out, d.to_json())
    if folder is not None:
        write_markdown(d, report_out, force=force, folder=folder)
    if echo:
        print(d.report())
    return d


def write_markdown(d: Diagnosis, outdir, force=False, folder=None) -> Path:
    """A small Markdown report (``diagnosis.md``) with PNG figures in ``outdir``; returns the Markdown path.

    The files are built in a staging folder and moved into place; only files an earlier
    ``linveh diagnose --report`` wrote (and that are unchanged) are replaced or removed.

    Parameters
    ----------
    d : Diagnosis
    outdir : path
        Output folder (its parent must exist).
    force : bool
        Write into a folder that ``linveh diagnose`` did not write.
    folder : OwnedFolder, optional
        The folder as checked by :func:`report_folder` (checked here when omitted).
    """
    folder = folder if folder is not None else report_folder(outdir, force=force)
    staging = folder.stage()
    try:
        figs = d.plots()
        try:
            for name, fig in figs.items():
                fig.savefig(staging / f"{name}.png", dpi=90, bbox_inches="tight", metadata=PNG_METADATA)
        finally:
            for f in figs.values():
                plt.close(f)
        lines = [f"# Diagnosis: {d.set_path or d.vehicle}", "", "```", d.report(), "```", ""]
        for name in figs:
            lines += [f"![{name}]({name}.png)", ""]
        (staging / "diagnosis.md").write_text("\n".join(lines), encoding="utf-8")
        folder.commit(info={"vehicle": d.vehicle})
    except BaseException:
        folder.abort()
        raise
    return Path(outdir) / "diagnosis.md"
