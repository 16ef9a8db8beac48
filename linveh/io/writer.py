"""Write a :class:`~linveh.io.manifest.MeasurementSet` to a folder in the set format.

Nothing existing is replaced unless ``overwrite=True``: before writing, every
target file (manifest.json, the vehicle description, run CSVs, profile CSVs, CRG files) is checked, and if any exists
a ``FileExistsError`` names it. Numbers are written with 10 significant digits
(``%.10g``): relative rounding ≤ 5e-11, far inside the uniform-sampling
tolerance of the reader.

Columns are the set vehicle's (:class:`linveh.vehicles.Vehicle`: channel columns, profile
columns per track). A set of a shipped vehicle names it in the manifest; a set of any other
vehicle gets its description written into the folder as JSON (``vehicle_file`` when it ends
in ``.json``, else the same name ending in ``.json``; default ``vehicle.json``), and the
manifest's ``vehicle`` names that file.
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np

from linveh.vehicles import get_vehicle

from .names import relative_name_problem

__all__ = ["save_measurements"]

_FMT = "%.10g"


def _safe_name(text):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)


def _write_columns(path, header, columns):
    arr = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    np.savetxt(path, arr, delimiter=",", fmt=_FMT, header=",".join(header), comments="")


def _description_file(mset):
    """File name of a set's vehicle description: ``vehicle_file`` as JSON, default ``vehicle.json``."""
    name = mset.vehicle_file or "vehicle.json"
    if not name.lower().endswith(".json"):
        name = name.rsplit(".", 1)[0] + ".json"
    return name


def save_measurements(mset, path, overwrite=False) -> Path:
    """Write ``mset`` as a measurement-set folder.

    Parameters
    ----------
    mset : MeasurementSet
    path : str or Path
        Target folder (created if missing).
    overwrite : bool
        Replace existing files of the same names (default False: refuse).

    Returns
    -------
    Path
        The folder.

    Raises
    ------
    FileExistsError
        If a file to be written exists and ``overwrite`` is False.
    ValueError
        If two runs or profiles would be written to the same file, a file name
        would leave the folder (absolute, ``..``, backslash, too long), a surface
        has not one profile per track of the vehicle, or a non-shipped vehicle has
        no description to write.
    """
    if not all(hasattr(mset, a) for a in ("vehicle", "surfaces", "runs", "vehicle_file")):  # a MeasurementSet
        raise ValueError(f"mset: expected a MeasurementSet, got {type(mset).__name__}")
    folder = Path(path)
    plan = {}          # file name -> writer
    v = get_vehicle(mset.vehicle)

    def claim(name, what, fn):
        problem = relative_name_problem(name)
        if problem:                      # never write outside the target folder
            raise ValueError(f"{what}: file name {problem}")
        if name in plan or name == "manifest.json":
            raise ValueError(f"{what}: file name {name!r} is used twice in the set")
        plan[name] = fn

    surfaces = {}
    for name, s in mset.surfaces.items():
        entry = {}
        if s.C_ft is not None:
            entry["roughness_C_ft"] = s.C_ft
        elif s.crg is not None:
            from linveh.terrain.crg import write_crg
            entry["crg"] = s.crg
            entry["crg_offset_m"] = float(s.crg_offset_m or 0.0)
            # a road read from KRBI holds float32 values: KRBI is exact for it; anything else as KDBI (float64)
            cfmt = "KRBI" if getattr(s.road, "fmt", "") == "KRBI" else "KDBI"
            claim(s.crg, f"surface {name}", lambda fp, r=s.road, f=cfmt: write_crg(r, fp, fmt=f, overwrite=True))
        else:
            fname = s.profile_csv or f"profile_{_safe_name(name)}.csv"
            entry["profile_csv"] = fname
            cols = ["x_ft"] + list(v.profile_columns)
            if v.n_tracks == 1:
                p = s.profile
                if isinstance(p, tuple):
                    raise ValueError(f"surface {name!r}: the {v.name} has one track and takes one profile, "
                                     f"got {len(p)}")
                claim(fname, f"surface {name}", lambda fp, p=p, c=cols: _write_columns(fp, c, [p.x_ft, p.z_ft]))
            else:
                if not (isinstance(s.profile, tuple) and len(s.profile) == v.n_tracks):
                    raise ValueError(f"surface {name!r}: the {v.name} takes one profile per track "
                                     f"({', '.join(v.tracks)})")
                first = s.profile[0]
                if any(p.n != first.n or abs(p.spacing_ft - first.spacing_ft) > 1e-12 * first.spacing_ft
                       for p in s.profile[1:]):
                    raise ValueError(f"surface {name!r}: the profiles of the tracks must share x (same n and "
                                     f"spacing)")
                claim(fname, f"surface {name}", lambda fp, prs=s.profile, c=cols: _write_columns(
                    fp, c, [prs[0].x_ft] + [p.z_ft for p in prs]))
        if s.soil is not None:
            entry["soil"] = s.soil
        if s.notes is not None:
            entry["notes"] = s.notes
        surfaces[name] = entry

    runs = []
    for r in mset.runs:
        fname = r.csv or f"{_safe_name(r.id)}.csv"
        entry = {"id": r.id, "kind": r.kind}
        if r.kind in ("ride", "psd"):
            entry["surface"] = r.surface
            entry["speed_mph"] = r.speed_mph
        entry["csv"] = fname
        if r.notes is not None:
            entry["notes"] = r.notes
        runs.append(entry)
        d = r.data
        if r.kind == "ride":
            ch = list(d.channels)
            claim(fname, f"run {r.id}", lambda fp, d=d, ch=ch: _write_columns(
                fp, ["t_s"] + [v.channel_column(c) for c in ch], [d.t_s] + [d.channels[c] for c in ch]))
        elif r.kind == "psd":
            ch = list(d.channels)
            claim(fname, f"run {r.id}", lambda fp, d=d, ch=ch: _write_columns(
                fp, ["f_hz"] + [v.channel_column(c) for c in ch], [d.f_hz] + [d.channels[c] for c in ch]))
        elif r.kind == "shake":
            claim(fname, f"run {r.id}", lambda fp, d=d: d.to_csv(fp, overwrite=True))
        else:
            def wr(fp, d=d):
                with open(fp, "w", newline="") as fh:
                    w = csv.writer(fh)
                    w.writerow(["surface", "speed_mph", "channel", "rms"])
                    for s, v, c, x in d.rows:
                        w.writerow([s, _FMT % v, c, _FMT % x])
            claim(fname, f"run {r.id}", wr)

    if isinstance(mset.vehicle, str):
        vehicle_entry = mset.vehicle
    else:
        vehicle_entry = _description_file(mset)
        desc = v.description
        if desc is None:
            raise ValueError(f"vehicle: {v.name!r} has no description (built from a structure only); a "
                             f"measurement set needs a shipped vehicle or a description")
        claim(vehicle_entry, "vehicle", lambda fp, d=desc: fp.write_text(
            json.dumps(d.to_dict(), indent=2, allow_nan=False) + "\n"))
    manifest = {"vehicle": vehicle_entry, "surfaces": surfaces, "runs": runs}
    if mset.notes is not None:
        manifest["notes"] = mset.notes
    if getattr(mset, "provenance", None) is not None:
        manifest["provenance"] = mset.provenance
    if not overwrite:
        existing = [n for n in ["manifest.json", *plan] if (folder / n).exists()]
        if existing:
            raise FileExistsError(f"{folder}: would overwrite {', '.join(existing)}; "
                                  f"pass overwrite=True to replace")
    folder.mkdir(parents=True, exist_ok=True)
    for name, fn in plan.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        fn(folder / name)
    (folder / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    return folder
