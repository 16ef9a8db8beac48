"""Simulation results into measurement sets: :func:`save_run` and :func:`write_time_history`.

A :func:`linveh.simulate` result becomes a ``ride`` run (a time-history CSV
``t_s`` + the vehicle's channel columns), a :func:`linveh.shake.shake_test`
result a ``shake`` run (the shake CSV), in the format of :mod:`linveh.io.manifest`.
The channel names of the CSV columns come from one place,
:data:`linveh.io.manifest.CHANNEL_COLUMN` (``bounce`` -> ``bounce_g``, ...).

Nothing existing is replaced: an existing run id, run file or profile file is
an error (:class:`RunExistsError`, a ``FileExistsError``). After writing, the set
is read back with :func:`linveh.io.load_measurements`; if that fails the files
written are removed and the manifest restored.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .csvread import MeasurementError
from .manifest import CHANNEL_COLUMN, VEHICLE_CHANNELS, MeasurementSet, RideData, Run, Surface, load_measurements
from .writer import _safe_name, _write_columns, save_measurements

__all__ = ["save_run", "write_time_history", "RunExistsError"]


class RunExistsError(FileExistsError):
    """A run id or a file that :func:`save_run` would write exists already."""


# ----------------------------------------------------------------------------- result kinds
def _is_shake(result):
    from linveh.shake.result import ShakeResult
    return isinstance(result, ShakeResult)


def _ride_columns(result):
    """(vehicle, t_s, {channel: samples}) of a simulate result, channels in the set's order."""
    labels = list(getattr(result, "output_labels", None) or [])
    vehicle = getattr(result, "vehicle", None)
    if not labels or vehicle is None or getattr(result, "time", None) is None:
        raise ValueError("result: expected a linveh.simulate result (control.TimeResponseData with "
                         f"output_labels and vehicle) or a linveh.shake ShakeResult, got {type(result).__name__}")
    if vehicle not in VEHICLE_CHANNELS:
        raise ValueError(f"result: the measurement-set format knows the vehicles {tuple(VEHICLE_CHANNELS)}, "
                         f"got a result of vehicle {vehicle!r}")
    Y = np.atleast_2d(np.asarray(result.outputs, dtype=float))
    chans = {c: Y[labels.index(c)] for c in VEHICLE_CHANNELS[vehicle] if c in labels}
    if not chans:
        raise ValueError(f"result: none of the {vehicle}'s channels {VEHICLE_CHANNELS[vehicle]} among its "
                         f"outputs {labels}")
    return vehicle, np.asarray(result.time, dtype=float), chans


def write_time_history(result, path, overwrite=False) -> Path:
    """Write a :func:`linveh.simulate` result as a ride-run CSV.

    Parameters
    ----------
    result : control.TimeResponseData
        A ``linveh.simulate`` result.
    path : str or Path
        CSV file to write.
    overwrite : bool
        Replace an existing file (default False: :class:`RunExistsError`).

    Returns
    -------
    Path
        The file: header ``t_s`` then the vehicle's channel columns
        (:data:`~linveh.io.manifest.CHANNEL_COLUMN`: ``bounce_g, pitch_rad_s2, wheel_g`` for the
        trailer, ``bounce_g, pitch_rad_s2, roll_rad_s2`` for the truck), 10 significant digits.
    """
    _, t, chans = _ride_columns(result)
    path = Path(path)
    if path.exists() and not overwrite:
        raise RunExistsError(f"{path}: file exists; pass overwrite=True (CLI: choose another name) to replace")
    path.parent.mkdir(parents=True, exist_ok=True)
    _write_columns(path, ["t_s"] + [CHANNEL_COLUMN[c] for c in chans], [t, *chans.values()])
    return path


# ----------------------------------------------------------------------------- surfaces
def _soil_entry(soil, vehicle):
    """SoilParams (or None) -> the manifest's soil value: None, "seed" or an object of values."""
    if soil is None:
        return None
    from linveh.nonlinear.soil import SoilParams
    if vehicle in ("trailer", "truck") and soil == SoilParams.from_seed(vehicle):
        return "seed"
    names = ("m_e", "c_s", "P", "R", "rt_in")
    if all(hasattr(soil, k) for k in names):
        return {k: float(getattr(soil, k)) for k in names}
    raise ValueError(f"result: its soil ({type(soil).__name__}) has no measurement-set spelling; "
                     "expected None, the seed's soil or a SoilParams")


def _surface_of(result, name, vehicle, profile):
    """The Surface a ride result ran on (C from the result; a profile from the result or ``profile``)."""
    info = getattr(result, "surface_info", None) or {}
    soil = _soil_entry(getattr(result, "soil", None), vehicle)
    if "C_ft" in info:
        if profile is not None:
            raise ValueError("profile: the result ran on a random road of roughness C; give no profile")
        return Surface(name, C_ft=float(info["C_ft"]), soil=soil)
    pr = profile if profile is not None else getattr(result, "road", None)
    if pr is None:
        raise ValueError("profile: the result ran on a measured profile that it does not carry; "
                         "pass profile=Profile (truck: (left, right))")
    if isinstance(pr, dict):
        pr = (pr["left"], pr["right"])
    if vehicle == "truck" and not isinstance(pr, tuple):
        pr = (pr, pr)
    return Surface(name, profile=pr, soil=soil, profile_csv=f"profile_{_safe_name(name)}.csv")


def _same_surface(entry, surface, folder):
    """Why the manifest's surface ``entry`` differs from ``surface`` ('' when it agrees)."""
    if surface.C_ft is not None:
        c = entry.get("roughness_C_ft")
        if c is None or not math.isclose(float(c), surface.C_ft, rel_tol=1e-9):
            have = f"C = {c} ft" if c is not None else f"profile {entry.get('profile_csv')}"
            return f"the set has {have}, the run C = {surface.C_ft:g} ft"
    else:
        if "profile_csv" not in entry:
            return f"the set has C = {entry.get('roughness_C_ft')} ft, the run a measured profile"
        ms = load_measurements(folder)
        have = ms.surfaces[surface.name].profile
        pa = have if isinstance(have, tuple) else (have,)
        pb = surface.profile if isinstance(surface.profile, tuple) else (surface.profile,)
        for a, b in zip(pa, pb):
            za, zb = np.asarray(a.z_ft, float), np.asarray(b.z_ft, float)
            if za.shape != zb.shape or not np.allclose(za, zb, rtol=1e-8, atol=1e-12) or \
                    not math.isclose(a.spacing_ft, b.spacing_ft, rel_tol=1e-8):
                return f"the set's profile {entry['profile_csv']} is not the run's profile"
    if entry.get("soil") != surface.soil:
        return f"the set's soil is {entry.get('soil')!r}, the run's {surface.soil!r}"
    return ""


# ----------------------------------------------------------------------------- save_run
def save_run(result, set_dir, surface=None, id=None, profile=None, notes=None) -> str:
    """Add a simulation result to a measurement set as one run.

    Parameters
    ----------
    result : control.TimeResponseData or ShakeResult
        A :func:`linveh.simulate` result (written as a ``ride`` run: ``t_s`` and the
        vehicle's channel columns, :data:`~linveh.io.manifest.CHANNEL_COLUMN`) or a
        :func:`linveh.shake.shake_test` result (a ``shake`` run).
    set_dir : str or Path
        Measurement-set folder. Created, with ``manifest.json`` (vehicle from the
        result), if it has no manifest.
    surface : str
        Ride runs: name of the surface in the set. Added when absent (``roughness_C_ft``
        from the result's random road, or ``profile_csv`` for a measured profile, with
        the result's soil); when present it must agree with the result (same C or
        profile, same soil). Shake runs take none.
    id : str, optional
        Run id (default ``<surface>-<speed>mph`` for ride runs, ``shake`` for shake
        runs, with ``-2``, ``-3``, ... appended when taken).
    profile : Profile or (Profile, Profile), optional
        The measured profile of a profile run when the result does not carry it.
    notes : object, optional
        The run's ``notes`` (JSON).

    Returns
    -------
    str
        The run id.

    Raises
    ------
    RunExistsError
        ``id`` is a run of the set already, or a file to be written exists.
    ValueError
        Bad arguments; a result of another vehicle than the set's; a surface that
        disagrees with the set's.
    MeasurementError
        The existing set does not load.
    """
    folder = Path(set_dir)
    shake = _is_shake(result)
    if shake:
        vehicle = result.meta.get("vehicle")
        if vehicle not in VEHICLE_CHANNELS:
            raise ValueError(f"result: shake result of vehicle {vehicle!r}; the measurement-set format "
                             f"knows {tuple(VEHICLE_CHANNELS)} (set result.meta['vehicle'])")
        if surface is not None or profile is not None:
            raise ValueError("surface: a shake run takes no surface or profile")
        base_id = "shake"
    else:
        vehicle, t, chans = _ride_columns(result)
        if not isinstance(surface, str) or not surface.strip():
            raise ValueError(f"surface: expected the name of the run's surface (text), got {surface!r}")
        speed = float(result.speed_mph)
        base_id = f"{surface}-{speed:g}mph"
        surf = _surface_of(result, surface, vehicle, profile)
    if id is not None and (not isinstance(id, str) or not id.strip()):
        raise ValueError(f"id: expected a non-empty text, got {id!r}")

    mfile = folder / "manifest.json"
    manifest = None
    if mfile.exists():
        mset = load_measurements(folder)            # validates the existing set
        manifest = json.loads(mfile.read_text())
        if mset.vehicle != vehicle:
            raise ValueError(f"result: a {vehicle} result cannot go into {folder}, a set of the {mset.vehicle}")
    taken = {r["id"] for r in (manifest or {}).get("runs", [])}
    if id is None:
        id, k = base_id, 2
        while id in taken or (folder / f"{_safe_name(id)}.csv").exists():
            id, k = f"{base_id}-{k}", k + 1
    elif id in taken:
        raise RunExistsError(f"{mfile}: run id {id!r} exists; choose another id")
    fname = f"{_safe_name(id)}.csv"
    if (folder / fname).exists():
        raise RunExistsError(f"{folder / fname}: file exists; choose another run id")

    if shake:
        run = Run(id, "shake", None, None, result, csv=fname, notes=notes)
        surfaces = {}
    else:
        run = Run(id, "ride", surface, speed, RideData(t, chans), csv=fname, notes=notes)
        surfaces = {surface: surf}
    if manifest is None:
        save_measurements(MeasurementSet(vehicle, None, surfaces, [run]), folder)
        return id

    new_files = [folder / fname]
    entry = {"id": id, "kind": run.kind}
    if not shake:
        entry.update(surface=surface, speed_mph=speed)
        have = manifest["surfaces"].get(surface)
        if have is not None:
            why = _same_surface(have, surf, folder)
            if why:
                raise ValueError(f"surface: {surface!r} differs from the set's surface of that name: {why}; "
                                 "give another surface name")
        else:
            se = {"roughness_C_ft": surf.C_ft} if surf.C_ft is not None else {"profile_csv": surf.profile_csv}
            if surf.soil is not None:
                se["soil"] = surf.soil
            if surf.profile is not None:
                pfile = folder / surf.profile_csv
                if pfile.exists():
                    raise RunExistsError(f"{pfile}: file exists; give another surface name")
                prs = surf.profile if isinstance(surf.profile, tuple) else (surf.profile,)
                header = ["x_ft", "z_ft"] if len(prs) == 1 else ["x_ft", "left_ft", "right_ft"]
                _write_columns(pfile, header, [prs[0].x_ft] + [p.z_ft for p in prs])
                new_files.append(pfile)
            manifest["surfaces"][surface] = se
    entry["csv"] = fname
    if notes is not None:
        entry["notes"] = notes
    manifest["runs"].append(entry)
    old_text = mfile.read_text()
    try:
        if shake:
            result.to_csv(folder / fname)
        else:
            _write_columns(folder / fname, ["t_s"] + [CHANNEL_COLUMN[c] for c in chans], [t, *chans.values()])
        mfile.write_text(json.dumps(manifest, indent=2) + "\n")
        load_measurements(folder)
    except (MeasurementError, ValueError, OSError):
        for p in new_files:
            p.unlink(missing_ok=True)
        mfile.write_text(old_text)
        raise
    return id
