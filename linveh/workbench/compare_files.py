"""``linveh compare SET``: a comparison in words and a table, its error maps in a folder, its JSON.

:func:`comparison_text` says where a model fails for a measurement set in the diagnosis's words
(:func:`linveh.workbench.verdict.describe_failures`: the (run, channel) groups whose χ² test against
the data's noise fails) and tabulates every (run, channel): its D (the RMS of its cell errors, dB)
and its mean error with the sign in words ("measured 1.20 dB above the model"). Numbers are
rounded to the digits printed (0.01 dB).

:func:`write_compare_report` writes the error map (PNG and CSV) and the text into an
:class:`~linveh.outputs.OwnedFolder` (marker :data:`MARKER`), as ``linveh diagnose --report`` does:
a re-run replaces only the files an earlier ``linveh compare --report`` wrote there, unchanged.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from linveh.outputs import PNG_METADATA, OwnedFolder, write_file
from linveh.workbench.model_json import model_to_dict
from linveh.workbench.verdict import ALPHA, cell_sigma, describe_failures, noise_floor_db, residual_tests

__all__ = ["MARKER", "compare_folder", "group_table", "comparison_text", "comparison_dict",
           "write_compare_report", "write_compare_json"]

#: Marker of a folder written by ``linveh compare --report`` (files with their SHA-256).
MARKER = ".linveh-compare.json"
_TOOL = "linveh compare"


def compare_folder(outdir, force=False, option="--report") -> OwnedFolder:
    """The checked :class:`~linveh.outputs.OwnedFolder` of a comparison report (raises before any work)."""
    return OwnedFolder(outdir, MARKER, _TOOL, force=force, option=option).check()


def _sign_words(mean_db):
    """``+1.2`` -> ``"measured 1.20 dB above the model"`` (positive error: the model predicts too little)."""
    if round(abs(mean_db), 2) == 0:
        return "measured as the model (0.00 dB)"
    return f"measured {abs(mean_db):.2f} dB {'above' if mean_db > 0 else 'below'} the model"


def group_table(comp) -> list:
    """One row per (run, channel) of ``comp`` (shake runs also per input), in cell order.

    Returns
    -------
    list of dict
        ``run, kind, channel, cells, d_db`` (RMS of the group's cell errors, dB), ``mean_db`` (their
        mean: positive = measured above the model), ``worst_db`` (the largest |error|, signed).
    """
    groups = {}
    for c in comp.cells:
        ch = c["channel"] if c["kind"] != "shake" else f"{c['channel']} / {c['input']}"
        groups.setdefault((c["run"], c["kind"], ch), []).append(c["error_db"])
    rows = []
    for (run, kind, ch), e in groups.items():
        e = np.asarray(e, float)
        rows.append({"run": run, "kind": kind, "channel": ch, "cells": int(e.size),
                     "d_db": float(np.sqrt(np.mean(e ** 2))), "mean_db": float(e.mean()),
                     "worst_db": float(e[np.argmax(np.abs(e))])})
    return rows


def _verdict(comp, mset):
    sigma = cell_sigma([comp])
    tests = residual_tests(comp, sigma)
    return describe_failures(comp, tests, sigma, mset), noise_floor_db(comp, sigma), tests


def comparison_text(comp, mset, set_name, model_label=None) -> str:
    """The text ``linveh compare`` prints: D, where the model fails (in words), the per-run/channel table.

    Parameters
    ----------
    comp : Comparison
    mset : MeasurementSet
        The set compared (for the words on trends with the input level).
    set_name : str
        How the set is named in the first line (its folder or a named set).
    model_label : str, optional
        How the model is named (default ``comp.model``, its repr).
    """
    fails, nf, tests = _verdict(comp, mset)
    runs = len(comp.run_ids)
    kinds = ", ".join(sorted({r.kind for r in mset.runs}))
    L = [f"{set_name}: the {comp.vehicle}, {runs} run{'s' if runs != 1 else ''} ({kinds}), against {model_label or comp.model}",
         f"overall discrepancy D = {comp.overall:.2f} dB ({len(comp.cells)} cells, every run weighted equally; "
         f"noise floor {nf:.2f} dB)"]
    if fails:
        L.append("where the model fails:")
        L += [f"  {s}" for s in fails]
    else:
        L.append(f"where the model fails: nowhere beyond the noise (every run and channel passes the χ² test "
                 f"at {ALPHA:.0%})")
    rows = group_table(comp)
    w_run = max([3] + [len(str(r["run"])) for r in rows])
    w_ch = max([7] + [len(str(r["channel"])) for r in rows])
    L.append("per run and channel (D: RMS of the band/row errors; mean: sign in words):")
    L.append(f"  {'run':<{w_run}}  {'channel':<{w_ch}}  {'cells':>5}  {'D (dB)':>7}  mean error")
    for r in rows:
        L.append(f"  {r['run']:<{w_run}}  {r['channel']:<{w_ch}}  {r['cells']:>5}  {r['d_db']:>7.2f}  "
                 f"{_sign_words(r['mean_db'])}")
    if comp.skipped:
        L.append(f"not compared: {len(comp.skipped)} band(s) outside a run's data grid (listed in the JSON)")
    return "\n".join(L)


def _r(x, nd=4):
    """``x`` rounded to ``nd`` decimals (None and non-finite kept as None)."""
    if x is None or not math.isfinite(float(x)):
        return None
    return round(float(x), nd)


def comparison_dict(comp, mset, set_name, model) -> dict:
    """The JSON of ``linveh compare --json`` (dB values rounded to 0.0001 dB)."""
    fails, nf, tests = _verdict(comp, mset)
    return {"set": set_name, "vehicle": comp.vehicle, "model": model_to_dict(model), "model_repr": comp.model,
            "overall_db": _r(comp.overall), "noise_floor_db": _r(nf), "n_cells": len(comp.cells),
            "runs_db": {r: _r(v) for r, v in comp.run_rms_db.items()},
            "where_it_fails": fails,
            "groups": [{**r, "d_db": _r(r["d_db"]), "mean_db": _r(r["mean_db"]), "worst_db": _r(r["worst_db"]),
                        "in_words": _sign_words(r["mean_db"])} for r in group_table(comp)],
            "residual_tests": [{"run": t["run"], "kind": t["kind"], "channel": t["channel"], "input": t["input"],
                                "level": t["level"], "n": t["n"], "p_value": _r(t["p_value"], 6),
                                "fails": t["fails"]} for t in tests],
            "skipped": list(comp.skipped)}


def _error_map_csv(comp) -> str:
    m = comp.error_map()
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(m.columns)
    for row in m.rows:
        w.writerow(["" if v is None else (f"{v:.6g}" if isinstance(v, float) else v) for v in row])
    return buf.getvalue()


def write_compare_report(comp, text, outdir, force=False, folder=None) -> Path:
    """Write ``error_map.png``, ``error_map.csv`` and ``compare.md`` (the text and the figure) into ``outdir``.

    Built in a staging folder and moved into place; only files an earlier ``linveh compare --report``
    wrote there (unchanged) are replaced or removed. Returns the Markdown path.

    Parameters
    ----------
    comp : Comparison
    text : str
        The printed text (:func:`comparison_text`).
    outdir : path
        Output folder (its parent must exist).
    force : bool
        Write into a folder that ``linveh compare`` did not write (its other files are left alone).
    folder : OwnedFolder, optional
        The folder as checked by :func:`compare_folder` (checked here when omitted).
    """
    folder = folder if folder is not None else compare_folder(outdir, force=force)
    staging = folder.stage()
    try:
        fig = comp.plot_map()
        fig.savefig(staging / "error_map.png", dpi=90, bbox_inches="tight", metadata=PNG_METADATA)
        (staging / "error_map.csv").write_text(_error_map_csv(comp), encoding="utf-8")
        md = [f"# Comparison: {comp.vehicle} against {comp.model}", "", "```", text, "```", "",
              "![error map](error_map.png)", "",
              "The cells in full: [error_map.csv](error_map.csv) (error_db = 10·log10(measured/predicted); "
              "positive = measured above the model).", ""]
        (staging / "compare.md").write_text("\n".join(md), encoding="utf-8")
        folder.commit(info={"vehicle": comp.vehicle})
    except BaseException:
        folder.abort()
        raise
    return Path(outdir) / "compare.md"


def write_compare_json(d, path):
    """Write :func:`comparison_dict`'s result ``d`` to ``path`` (checked beforehand by the caller)."""
    return write_file(path, json.dumps(d, indent=2, allow_nan=False) + "\n")
