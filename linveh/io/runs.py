"""Simulation results into measurement sets: :func:`save_run` and :func:`write_time_history`.

A :func:`linveh.simulate` result becomes a ``ride`` run (a time-history CSV
``t_s`` + the vehicle's channel columns), a :func:`linveh.shake.shake_test`
result a ``shake`` run (the shake CSV), in the format of :mod:`linveh.io.manifest`,
for any vehicle (:func:`linveh.vehicles.get_vehicle`). The CSV columns come from one
place, the vehicle's :meth:`~linveh.vehicles.Vehicle.channel_column` (``bounce`` ->
``bounce_g``, ``seat`` -> ``seat_g``, ...).

The vehicle of a result is its ``vehicle`` (a simulate result) or ``meta["vehicle"]``
(a shake result): a shipped name or a :class:`~linveh.vehicles.Vehicle`. A vehicle that
is neither (a description's name) is taken from the ``vehicle`` argument or from the
existing set when the names agree; a new set of a non-shipped vehicle gets its
description written beside the manifest (``vehicle.json``).

Nothing existing is replaced: an existing run id, run file or profile file is
an error (:class:`RunExistsError`, a ``FileExistsError``). After writing, the set
is read back with :func:`linveh.io.load_measurements`; if that fails the files
written are removed and the manifest restored.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from .csvread import MeasurementError
from .manifest import MeasurementSet, RideData, Run, Surface, _vehicle, load_measurements, set_vehicle
from .writer import _safe_name, _write_columns, save_measurements
from linveh.shake.result import ShakeResult
from linveh._validate import ArgumentError
from linveh.spectral_inputs import tire_tracks
from linveh.terrain.profile import Profile
from linveh.units import mph_to_ft_s

__all__ = ["save_run", "write_time_history", "RunExistsError"]


class RunExistsError(FileExistsError):
    """A run id or a file that :func:`save_run` would write exists already."""


# ----------------------------------------------------------------------------- result kinds
def _is_shake(result):
    return isinstance(result, ShakeResult)


def _result_vehicle(claimed, given, existing=None):
    """The set vehicle of a result: ``given`` (the ``vehicle`` argument), else the result's own
    (``claimed``: a shipped name or a Vehicle), else the existing set's vehicle of that name."""
    if given is not None:
        v = set_vehicle(given)
        if claimed is not None and _name_of(claimed) != _vehicle(v).name:
            raise ValueError(f"vehicle: {_vehicle(v).name!r} given, but the result is of vehicle "
                             f"{_name_of(claimed)!r}")
        return v
    if claimed is None:
        raise ValueError("result: it does not say its vehicle; pass vehicle=")
    try:
        return set_vehicle(claimed)
    except ArgumentError:
        if existing is not None and _vehicle(existing).name == _name_of(claimed):
            return existing
        raise ValueError(f"result: its vehicle {_name_of(claimed)!r} is not a shipped vehicle; pass vehicle= "
                         f"(its description file, VehicleDescription or Vehicle)") from None


def _name_of(v):
    return v if isinstance(v, str) else getattr(v, "name", repr(v))


def _ride_columns(result, vehicle=None, existing=None):
    """(set vehicle, t_s, {channel: samples}) of a simulate result, channels in the vehicle's order."""
    labels = list(getattr(result, "output_labels", None) or [])
    claimed = getattr(result, "vehicle", None)
    if not labels or (claimed is None and vehicle is None) or getattr(result, "time", None) is None:
        raise ValueError("result: expected a linveh.simulate result (control.TimeResponseData with "
                         f"output_labels and vehicle) or a linveh.shake ShakeResult, got {type(result).__name__}")
    veh = _result_vehicle(claimed, vehicle, existing)
    v = _vehicle(veh)
    Y = np.atleast_2d(np.asarray(result.outputs, dtype=float))
    chans = {c: Y[labels.index(c)] for c in v.channels if c in labels}
    if not chans:
        raise ValueError(f"result: none of the {v.name}'s channels {v.channels} among its outputs {labels}")
    return veh, np.asarray(result.time, dtype=float), chans


def _columns(vehicle, chans):
    v = _vehicle(vehicle)
    return ["t_s"] + [v.channel_column(c) for c in chans]


def write_time_history(result, path, overwrite=False, vehicle=None) -> Path:
    """Write a :func:`linveh.simulate` result as a ride-run CSV.

    Parameters
    ----------
    result : control.TimeResponseData
        A ``linveh.simulate`` result.
    path : str or Path
        CSV file to write.
    overwrite : bool
        Replace an existing file (default False: :class:`RunExistsError`).
    vehicle : optional
        The result's vehicle when it is not a shipped one (a description path,
        VehicleDescription or Vehicle; anything :func:`linveh.vehicles.get_vehicle` takes).

    Returns
    -------
    Path
        The file: header ``t_s`` then the vehicle's channel columns
        (:meth:`~linveh.vehicles.Vehicle.channel_column`: ``bounce_g, pitch_rad_s2, wheel_g`` for the
        trailer, ``bounce_g, pitch_rad_s2, roll_rad_s2`` for the truck), 10 significant digits.
    """
    veh, t, chans = _ride_columns(result, vehicle)
    path = Path(path)
    if path.exists() and not overwrite:
        raise RunExistsError(f"{path}: file exists; pass overwrite=True (CLI: choose another name) to replace")
    path.parent.mkdir(parents=True, exist_ok=True)
    _write_columns(path, _columns(veh, chans), [t, *chans.values()])
    return path


# ----------------------------------------------------------------------------- surfaces
def _seed_soil_of(vehicle):
    """The seed soil of the vehicle's tires (SoilParams or one per tire), or None without soil tire data."""
    from linveh.nonlinear import soil as soil_mod
    v = _vehicle(vehicle)
    if v.soil_tire is None:
        return None
    try:
        fn = getattr(soil_mod, "seed_soil", None)
        return fn(v) if fn is not None else soil_mod.SoilParams.from_seed(v)
    except ArgumentError:
        return None


def _soil_entry(soil, vehicle):
    """SoilParams (or None) -> the manifest's soil value: None, "seed" or an object of values (every tire)."""
    if soil is None:
        return None
    if soil == _seed_soil_of(vehicle):
        return "seed"
    per = getattr(soil, "soils", None)
    if isinstance(per, dict) and per:
        first = next(iter(per.values()))
        if all(x == first for x in per.values()):
            soil = first
    names = ("m_e", "c_s", "P", "R", "rt_in")
    if all(hasattr(soil, k) for k in names):
        return {k: float(getattr(soil, k)) for k in names}
    raise ValueError(f"result: its soil ({type(soil).__name__}) has no measurement-set spelling; "
                     "expected None, the seed's soil or a SoilParams (the same under every tire)")


#: Finest spacing of a realized road written by :func:`save_run` (ft): the manifest's lower limit.
_MIN_SPACING_FT = 0.001
#: Most rows of a realized road's profile CSV (a stride keeps it below the CSV reader's limit).
_MAX_ROAD_ROWS = 1_000_000


def _realized_road(result, vehicle):
    """The road a random-road run was driven on, one Profile per track of the vehicle (its track order).

    The elevation each track's lead tire received (``result.road_input``: after the
    generator's 200 rad/s lag for "mimic" and "random_profile", none for "spectral"), on the
    simulation's internal time grid, as a profile in space (x = V·t, ft), over the stretch under
    the wheels while the record was kept: from the record's first time minus the front-to-rear
    delay to its end. The simulation's linear interpolation between these samples is
    :class:`~linveh.terrain.ProfileSpectrum`'s (spacing V·dt_int, ~0.004 ft at 3 mph and 1 ms,
    sinc⁴ droop < 1 % in the analysis band). None when the result carries no road input.
    """
    ri = getattr(result, "road_input", None)
    if not ri:
        return None
    t, zr = np.asarray(ri["t_s"], float), np.atleast_2d(np.asarray(ri["zr_in"], float))
    x_in, track_of = np.asarray(ri["tire_x_in"], float), tire_tracks(ri["tire_y_in"])
    v = _vehicle(vehicle)
    n_tr = int(track_of.max()) + 1
    if n_tr != v.n_tracks:
        raise ValueError(f"result: its road has {n_tr} track(s), the {v.name} {v.n_tracks}")
    V = mph_to_ft_s(float(result.speed_mph))
    h = float(t[1] - t[0])
    span_s = float(x_in.max() - x_in.min()) / (V * 12.0)
    i0 = max(0, int(math.floor((float(result.time[0]) - span_s) / h)))
    stride = max(1, int(math.ceil(_MIN_SPACING_FT / (V * h) - 1e-9)),
                 int(math.ceil((t.size - i0) / _MAX_ROAD_ROWS)))
    sel = slice(i0, None, stride)
    out = []
    for j in range(n_tr):                        # track 0 = the left-most, as the vehicle's track order
        on = np.flatnonzero(track_of == j)
        lead = on[np.argmin(x_in[on])]
        out.append(Profile(zr[lead, sel] / 12.0, spacing_ft=V * h * stride, x0_ft=V * float(t[i0]),
                           name=f"{v.tracks[j]} (realized)"))
    return tuple(out) if len(out) > 1 else out[0]


def _road_notes(info, seed):
    """The surface's notes of a realized random road: what made it (generator, C, seed)."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer, list, tuple)):
        seed = None                                  # a Generator or SeedSequence has no JSON spelling
    elif isinstance(seed, (list, tuple)):
        seed = [int(x) for x in seed]
    else:
        seed = int(seed)
    road = {"made_by": "linveh.simulate", "generator": info.get("generator"),
            "roughness_C_ft": float(info["C_ft"]), "seed": seed,
            "profile": "the elevation each track's lead tire was driven by (after the generator's 200 rad/s "
                       "lag for mimic and random_profile), over the stretch under the wheels while the record "
                       "was kept; x_ft from the run's start"}
    if "f_max_hz" in info:
        road["f_max_hz"] = float(info["f_max_hz"])
    return {"road": road}


def _surface_of(result, name, vehicle, profile, realized=True, seed=None):
    """The Surface a ride result ran on (C from the result, or the realized random road; a profile from
    the result or ``profile``)."""
    info = getattr(result, "surface_info", None) or {}
    soil = _soil_entry(getattr(result, "soil", None), vehicle)
    if "C_ft" in info:
        if profile is not None:
            raise ValueError("profile: the result ran on a random road of roughness C; give no profile")
        notes = _road_notes(info, seed) if realized else None
        # "spectral" delivers C·Ω⁻² line by line (one period per record): C is the input it had, and the
        # Welch estimate of its realized trace would only add scatter and low-wavenumber leakage
        road = _realized_road(result, vehicle) if realized and info.get("generator") != "spectral" else None
        if road is not None:
            return Surface(name, profile=road, soil=soil, profile_csv=f"profile_{_safe_name(name)}.csv",
                           notes=notes)
        return Surface(name, C_ft=float(info["C_ft"]), soil=soil, notes=notes)
    pr = profile if profile is not None else getattr(result, "road", None)
    if pr is None:
        raise ValueError("profile: the result ran on a measured profile that it does not carry; "
                         "pass profile=Profile (truck: (left, right))")
    tracks = _vehicle(vehicle).tracks
    if isinstance(pr, dict):
        missing = [t for t in tracks if t not in pr]
        if missing:
            raise ValueError(f"profile: no profile of track(s) {missing}; the vehicle's tracks are {list(tracks)}")
        pr = tuple(pr[t] for t in tracks)
    if isinstance(pr, list):
        pr = tuple(pr)
    if len(tracks) > 1 and not isinstance(pr, tuple):
        pr = (pr,) * len(tracks)
    if isinstance(pr, tuple) and len(tracks) == 1 and len(pr) == 1:
        pr = pr[0]
    if isinstance(pr, tuple) and len(pr) != len(tracks):
        raise ValueError(f"profile: {len(pr)} profiles for the vehicle's {len(tracks)} tracks {list(tracks)}")
    return Surface(name, profile=pr, soil=soil, profile_csv=f"profile_{_safe_name(name)}.csv")


def _same_surface(entry, surface, folder):
    """Why the manifest's surface ``entry`` differs from ``surface`` ('' when it agrees)."""
    if surface.C_ft is not None:
        c = entry.get("roughness_C_ft")
        if c is None or not math.isclose(float(c), surface.C_ft, rel_tol=1e-9):
            have = f"C = {c} ft" if c is not None else f"profile {entry.get('profile_csv')}"
            return f"the set has {have}, the run C = {surface.C_ft:g} ft"
    else:
        if "profile_csv" not in entry and "crg" not in entry:
            return f"the set has C = {entry.get('roughness_C_ft')} ft, the run a measured profile"
        ms = load_measurements(folder)
        have = ms.surfaces[surface.name].profile
        pa = have if isinstance(have, tuple) else (have,)
        pb = surface.profile if isinstance(surface.profile, tuple) else (surface.profile,)
        for a, b in zip(pa, pb):
            za, zb = np.asarray(a.z_ft, float), np.asarray(b.z_ft, float)
            if za.shape != zb.shape or not np.allclose(za, zb, rtol=1e-8, atol=1e-12) or \
                    not math.isclose(a.spacing_ft, b.spacing_ft, rel_tol=1e-8):
                return f"the set's profile {entry.get('profile_csv') or entry.get('crg')} is not the run's profile"
    if surface.C_ft is not None and (entry.get("notes") or {}).get("road", {}).get("generator") != \
            ((surface.notes or {}).get("road") or {}).get("generator"):
        return "the set's surface was made by another random-road generator than the run's"
    if entry.get("soil") != surface.soil:
        return f"the set's soil is {entry.get('soil')!r}, the run's {surface.soil!r}"
    return ""


def _realized_surface_name(surf, entries, folder):
    """A realized road's Surface named after ``surf.name``: that name if free, else ``<name>-2``, ``-3``, ...
    when the set's surface of that name is a random road of the same C, generator and soil (another
    stretch of the same kind of road); any other surface of that name is an error."""
    have = entries.get(surf.name)
    if have is not None:
        mine = surf.notes["road"]
        road = (have.get("notes") or {}).get("road") if isinstance(have.get("notes"), dict) else None
        c = have.get("roughness_C_ft", road.get("roughness_C_ft") if isinstance(road, dict) else None)
        same = (c is not None and math.isclose(float(c), mine["roughness_C_ft"], rel_tol=1e-9)
                and have.get("soil") == surf.soil and (not isinstance(road, dict)
                                                       or road.get("generator") == mine["generator"]))
        if not same:
            what = f"C = {c} ft" if c is not None else f"profile {have.get('profile_csv') or have.get('crg')}"
            if isinstance(road, dict) and road.get("generator"):
                what += f" ({road['generator']} road)"
            soils = "" if have.get("soil") == surf.soil else \
                f"; the set's soil is {have.get('soil')!r}, the run's {surf.soil!r}"
            raise ValueError(f"surface: {surf.name!r} differs from the set's surface of that name: the set has "
                             f"{what}, the run C = {mine['roughness_C_ft']:g} ft ({mine['generator']} road){soils}; "
                             "give another surface name")
    name, k = surf.name, 2
    while name in entries or (folder / f"profile_{_safe_name(name)}.csv").exists():
        name, k = f"{surf.name}-{k}", k + 1
    return replace(surf, name=name, profile_csv=f"profile_{_safe_name(name)}.csv")


# ----------------------------------------------------------------------------- save_run
def save_run(result, set_dir, surface=None, id=None, profile=None, notes=None, vehicle=None, realized_road=True,
             seed=None) -> str:
    """Add a simulation result to a measurement set as one run.

    Parameters
    ----------
    result : control.TimeResponseData or ShakeResult
        A :func:`linveh.simulate` result (written as a ``ride`` run: ``t_s`` and the
        vehicle's channel columns, :meth:`~linveh.vehicles.Vehicle.channel_column`) or a
        :func:`linveh.shake.shake_test` result (a ``shake`` run), of any vehicle.
    set_dir : str or Path
        Measurement-set folder. Created, with ``manifest.json`` (vehicle from the
        result; a non-shipped vehicle's description written as ``vehicle.json``), if it
        has no manifest.
    surface : str
        Ride runs: name of the surface in the set. Added when absent (a random road: the
        road the run was realized on, ``profile_csv`` with the generator, C and seed in the
        surface's ``notes["road"]``, see ``realized_road``; ``profile_csv`` for a measured
        profile; with the result's soil); when present it must agree with the result (same C
        or profile, same soil). A realized random road is a road of its own: when the name is
        taken, the surface is named ``<surface>-2``, ``-3``, ... Shake runs take none.
    id : str, optional
        Run id (default ``<surface>-<speed>mph`` for ride runs, ``shake`` for shake
        runs, with ``-2``, ``-3``, ... appended when taken).
    profile : Profile, tuple of Profile or dict, optional
        The measured profile of a profile run when the result does not carry it (one per
        track of the vehicle, in its track order, or a dict track -> Profile; one profile is
        used on every track).
    notes : object, optional
        The run's ``notes`` (JSON).
    vehicle : optional
        The result's vehicle when it is not a shipped one and the set does not exist yet
        (a description path, VehicleDescription or Vehicle).
    realized_road : bool
        A random-road run (``linveh.simulate`` on a roughness C): write the road it was driven
        on (default True): the generator, C and seed in the surface's ``notes["road"]``; for
        the "mimic" and "random_profile" generators also the realized road as the surface's
        ``profile_csv`` (the elevation under each track's lead tire over the stretch driven
        while the record was kept, after the generator's 200 rad/s input lag), so that the
        comparison uses that road's own spectrum (:class:`linveh.terrain.ProfileSpectrum`) and
        not the idealized C·Ω⁻², which these generators do not deliver (they lose short
        waves); a "spectral" road is C·Ω⁻² line by line and keeps ``roughness_C_ft``. False:
        the surface states only ``roughness_C_ft`` (the run is compared with C·Ω⁻²).
    seed : optional
        The random road's seed, recorded in the surface's notes (JSON: an int or a list of ints).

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
    mfile = folder / "manifest.json"
    mset = load_measurements(folder) if mfile.exists() else None       # validates the existing set
    existing = mset.vehicle if mset is not None else None
    if shake:
        claimed = result.meta.get("vehicle")
        if claimed is None and vehicle is None:
            raise ValueError("result: shake result without a vehicle; set result.meta['vehicle'] or pass vehicle=")
        vehicle = _result_vehicle(claimed, vehicle, existing)
        if surface is not None or profile is not None:
            raise ValueError("surface: a shake run takes no surface or profile")
        base_id = "shake"
    else:
        vehicle, t, chans = _ride_columns(result, vehicle, existing)
        if not isinstance(surface, str) or not surface.strip():
            raise ValueError(f"surface: expected the name of the run's surface (text), got {surface!r}")
        speed = float(result.speed_mph)
        surf = _surface_of(result, surface, vehicle, profile, bool(realized_road), seed)

    if id is not None and (not isinstance(id, str) or not id.strip()):
        raise ValueError(f"id: expected a non-empty text, got {id!r}")

    manifest = None
    if mset is not None:
        manifest = json.loads(mfile.read_text())
        if (_vehicle(mset.vehicle).key, _vehicle(mset.vehicle).name) != (_vehicle(vehicle).key, _vehicle(vehicle).name):
            raise ValueError(f"result: a {_vehicle(vehicle).name} result cannot go into {folder}, a set of the "
                             f"{mset.vehicle_name}")
    if not shake:
        if surf.profile is not None and surf.notes is not None and manifest is not None:   # a realized road
            surf = _realized_surface_name(surf, manifest["surfaces"], folder)
            surface = surf.name
        base_id = f"{surface}-{speed:g}mph"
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
            if surf.notes is not None:
                se["notes"] = surf.notes
            if surf.profile is not None:
                pfile = folder / surf.profile_csv
                if pfile.exists():
                    raise RunExistsError(f"{pfile}: file exists; give another surface name")
                prs = surf.profile if isinstance(surf.profile, tuple) else (surf.profile,)
                header = ["x_ft"] + list(_vehicle(vehicle).profile_columns)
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
            _write_columns(folder / fname, _columns(vehicle, chans), [t, *chans.values()])
        mfile.write_text(json.dumps(manifest, indent=2) + "\n")
        load_measurements(folder)
    except (MeasurementError, ValueError, OSError):
        for p in new_files:
            p.unlink(missing_ok=True)
        mfile.write_text(old_text)
        raise
    return id
