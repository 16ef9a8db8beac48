"""The ``linveh`` command line: argparse sub-commands calling linveh's functions, nothing more.

Sub-commands
------------
report    write the reproduction of the seed (Markdown, PNG, CSV) into a folder (default ./reports)
predict   linear random-response RMS (Appendix D) for a roughness C and a speed
modes     modal table of a vehicle model beside the seed's Tables D-2 / D-4
simulate  nonlinear time-domain run (Appendix E) on a random or surveyed profile
road      a road's tracks: IRI, ISO 8608 class and Gd(n0) of an OpenCRG file or a seed trace
diagnose  compare a measurement set with the model and rank the missing physical effects
compare   compare a measurement set with a model (saved, or with effects): D, where it fails, error maps
study     run a study (parameter sweep, Monte Carlo) from a JSON spec, locally or on Dask
campaign  diagnose many measurement sets and summarize the campaign

Conventions (every command)
---------------------------
* One default vehicle, :data:`DEFAULT_VEHICLE`; every ``--help`` shows the defaults.
* A usage or input problem prints one line on stderr naming what is wrong and exits 2;
  a failure while running prints one line and exits 1; ``linveh --debug ...`` shows the
  traceback. Output paths are checked before any long work.
* Numbers print as plain decimals, rounded to the data's precision (4 significant digits).

Adding a command: one ``_cmd_<name>(args) -> int`` and one block in :func:`build_parser`
made with ``_command(sub, "<name>", help=...)``; raise :class:`UsageError` for bad
combinations of arguments, and let linveh's ``ValueError`` / ``OSError`` reach :func:`main`.
"""

from __future__ import annotations

import argparse
import json
import re
import secrets
import sys
import traceback
from collections.abc import Sequence
from decimal import Decimal

from linveh import __version__

#: The default ``--vehicle`` of every command: the trailer, as in the Python API
#: (``linveh.predict_rms(C, speed)`` predicts for the trailer), so that a command line and
#: the call it stands for give the same answer. ``--vehicle`` takes any shipped name or a
#: ``.toml``/``.json`` vehicle description file (:func:`linveh.vehicles.get_vehicle`).
DEFAULT_VEHICLE = "trailer"
_SOILS = {"rigid": None, "seed": "seed"}
_SIG = 4   # significant digits of printed results


class UsageError(ValueError):
    """A bad combination of command-line arguments (exit code 2)."""


# ----------------------------------------------------------------------------- formatting
def plain(x, sig=_SIG) -> str:
    """``x`` rounded to ``sig`` significant digits as a plain decimal (``0.000014``, ``28.22``, never ``1.4e-05``)."""
    x = float(x)
    if x != x or x in (float("inf"), float("-inf")):
        return str(x)
    if x == 0:
        return "0"
    return format(Decimal(f"{x:.{sig}g}"), "f")


def _round(x, sig=_SIG) -> float:
    """``x`` rounded to ``sig`` significant digits (float, for JSON)."""
    return float(f"{float(x):.{sig}g}")


_NP_SCALAR = re.compile(r"np\.(?:float|int|uint|complex|bool_?|str_)\w*\(([^()]*)\)")


def _one_line(err: BaseException) -> str:
    """The message of ``err`` on one line, numpy scalars' reprs as plain numbers."""
    msg = str(err) or type(err).__name__
    if isinstance(err, KeyError) and err.args:
        msg = str(err.args[0])
    msg = _NP_SCALAR.sub(r"\1", msg)
    return " ".join(msg.split())


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows ``(default: X)`` for every option with a real default (not None, False or a flag)."""

    def _get_help_string(self, action):
        text = action.help or ""
        # identity, not ==: a default of 0 or 0.0 equals False but is a real default
        if "%(default)" in text or any(action.default is x for x in (None, False, argparse.SUPPRESS)) \
                or isinstance(action, (argparse._StoreTrueAction, argparse._VersionAction)):
            return text
        return text + " (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (exit 2)."""

    def error(self, message):
        message = _NP_SCALAR.sub(r"\1", message)
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _number(name, positive=False, lo=None, hi=None, unit=""):
    """argparse type: a finite float (``positive``: > 0; ``lo``/``hi``: inclusive bounds)."""
    u = f" {unit}" if unit else ""

    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if v != v or v in (float("inf"), float("-inf")):
            raise argparse.ArgumentTypeError(f"{name} must be a finite number, got {text!r}")
        if positive and not v > 0:
            raise argparse.ArgumentTypeError(f"{name} must be > 0{u}, got {text!r}")
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            raise argparse.ArgumentTypeError(f"{name} must be in [{plain(lo)}, {plain(hi)}]{u}, got {text!r}")
        return v
    return conv


def _positive(name, unit=""):
    return _number(name, positive=True, unit=unit)


def _whole(name, lo=None):
    def conv(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a whole number, got {text!r}") from None
        if lo is not None and v < lo:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lo}, got {text!r}")
        return v
    return conv


# ----------------------------------------------------------------------------- commands
def _cmd_report(args):
    from linveh.report import write_report
    write_report(args.out, force=args.force, sections=args.sections, quick=args.quick, jobs=args.jobs)
    return 0


def _seed_profiles(arg, option="--profile"):
    """``SURFACE:LANE`` -> a seed Profile; ``SURFACE:LANE,SURFACE:LANE`` -> a (left, right) pair."""
    from linveh.terrain import seed_profile
    out = []
    for item in arg.split(","):
        try:
            surf, lane = item.split(":")
        except ValueError:
            raise UsageError(f"{option}: expected SURFACE:LANE such as soft:center (or two, comma-separated, "
                             f"left then right), got {arg!r}") from None
        try:
            out.append(seed_profile(surf, lane))
        except ValueError as err:
            raise UsageError(f"{option}: {_one_line(err)}") from None
    if len(out) > 2:
        raise UsageError(f"{option}: expected one SURFACE:LANE or a left,right pair, got {len(out)}")
    return out[0] if len(out) == 1 else tuple(out)


def _print_rms(rms, units, indent="  "):
    width = max([7] + [len(k) for k in rms])
    for k, v in rms.items():
        print(f"{indent}{k:<{width}} {plain(v)} {units.get(k, '')} RMS")


def _get_vehicle(args):
    """The :class:`linveh.vehicles.Vehicle` of ``--vehicle`` (a shipped name or a description file)."""
    from linveh.vehicles import get_vehicle
    try:
        return get_vehicle(args.vehicle)
    except (ValueError, OSError) as err:
        msg = _one_line(err)
        if msg.startswith("vehicle:"):
            raise
        raise UsageError(f"--vehicle: {msg}") from None


def _cmd_predict(args):
    from linveh.frequency import predict_rms
    if sum(a is not None for a in (args.C, args.profile, args.road)) != 1:
        raise UsageError("give exactly one of --C (roughness, ft), --profile SURFACE:LANE or --road FILE.crg")
    veh = _get_vehicle(args)
    if args.coherence != 0.0 and veh.n_tracks == 1:
        raise UsageError(f"--coherence: the {veh.name} runs on one track; coherence between tracks applies to a "
                         f"vehicle with several (e.g. --vehicle truck)")
    if (args.profile is not None or args.road is not None) and args.coherence != 0.0:
        raise UsageError("--coherence does not apply to --profile or --road (a pair of tracks carries its own)")
    if args.road is not None:
        if args.same_trace_both_tracks:
            raise UsageError("--same-trace-both-tracks applies to --profile (--road gives every track its own)")
        if veh.n_tracks > 2:
            raise UsageError(f"--road: the {veh.name} runs on {_tracks_text(veh)}; the prediction on measured tracks "
                             "takes one track or a left/right pair (simulate takes any number)")
        road, road_text = _crg_tracks(args, veh)
        rms = predict_rms(road, args.speed, vehicle=veh)
        if args.json:
            print(json.dumps({k: _round(v) for k, v in rms.items()}))
            return 0
        own = "its own spectrum" if veh.n_tracks == 1 else "their own spectra and coherence"
        print(f"{veh.name}, {road_text} ({own}), {plain(args.speed)} mph")
        _print_rms(rms, veh.channel_units)
        return 0
    _no_road_options(args)
    road, note = _road_of(args, veh)
    rms = predict_rms(road, args.speed, vehicle=veh, coherence=args.coherence)
    if args.json:
        print(json.dumps({k: _round(v) for k, v in rms.items()}))
        return 0
    if args.profile is not None:
        print(f"{veh.name}, measured profile {args.profile} (its own spectrum), {plain(args.speed)} mph")
        if note:
            print(f"  note: {note}")
    else:
        coh = f", coherence {plain(args.coherence)}" if veh.n_tracks > 1 else ""
        print(f"{veh.name}, C = {plain(args.C)} ft, {plain(args.speed)} mph{coh}")
    _print_rms(rms, veh.channel_units)
    return 0


def _tracks_text(veh):
    return "one track" if veh.n_tracks == 1 else f"{veh.n_tracks} tracks ({', '.join(veh.tracks)})"


def _cmd_modes(args):
    from linveh.models import modal_table
    print(modal_table(_get_vehicle(args).structure()).table())
    return 0


def _check_simulate_outputs(args):
    """Output paths of ``simulate`` (``--out``, ``--into``), checked before the simulation runs."""
    from linveh.outputs import check_dir, check_file
    if args.out is not None:
        check_file(args.out, "--out", force=args.force)
    if args.into is not None:
        check_dir(args.into, "--into")
        if args.surface is None:
            raise UsageError("--into: name the run's surface with --surface NAME (e.g. --surface soft)")
    elif args.surface is not None:
        raise UsageError("--surface names the surface of a run written with --into SET_DIR; give --into too")


def _road_of(args, veh):
    """The road of ``predict`` / ``simulate``: ``(surface, note)`` from ``--C`` or ``--profile``.

    ``surface`` is ``--C`` (float), one seed Profile or a (left, right) pair of them; one trace under a
    vehicle with several tracks needs ``--same-trace-both-tracks`` (it has no roll input), and ``note``
    then says so.
    """
    if args.C is not None:
        if args.same_trace_both_tracks:
            raise UsageError("--same-trace-both-tracks applies to --profile (a random road has two tracks)")
        return args.C, None
    surface = _seed_profiles(args.profile)
    if isinstance(surface, tuple):
        if veh.n_tracks != 2:
            raise UsageError(f"--profile: the {veh.name} runs on {_tracks_text(veh)}; give one SURFACE:LANE"
                             + ("" if veh.n_tracks == 1 else " and --same-trace-both-tracks"))
        return surface, None
    if veh.n_tracks > 1:
        if not args.same_trace_both_tracks:
            pair = "a left,right pair (e.g. soft:left,soft:right) or " if veh.n_tracks == 2 else ""
            raise UsageError(f"--profile {args.profile}: the {veh.name} has {_tracks_text(veh)}; give {pair}"
                             "pass --same-trace-both-tracks to run this one trace under every track "
                             "(no roll input)")
        return surface, (f"the same trace under {'both tracks' if veh.n_tracks == 2 else 'every track'}: "
                         "no roll input from the road")
    if args.same_trace_both_tracks:
        raise UsageError(f"--same-trace-both-tracks applies to a vehicle with several tracks (the {veh.name} "
                         "has one track)")
    return surface, None


def _cmd_simulate(args):
    if sum(a is not None for a in (args.C, args.profile, args.road)) != 1:
        raise UsageError("give exactly one of --C (random profile), --profile SURFACE:LANE or --road FILE.crg")
    veh = _get_vehicle(args)
    if args.road is not None:
        if args.same_trace_both_tracks:
            raise UsageError("--same-trace-both-tracks applies to --profile (--road gives every track its own)")
        drawn, note = False, None
        surface, road = _crg_tracks(args, veh, repeat=args.road_repeat, duration_s=args.duration)
        if isinstance(surface, tuple):
            surface = list(surface)
    else:
        _no_road_options(args)
        surface, note = _road_of(args, veh)
        drawn = args.C is not None and args.seed is None
        if args.C is not None:
            if drawn:                        # a fresh seed, said once the run is done, so that it can be repeated
                args.seed = secrets.randbelow(2 ** 32)
            road = f"random road C = {plain(args.C)} ft ({args.generator}, seed {args.seed})"
        else:
            road = f"measured profile {args.profile}"
            if isinstance(surface, tuple):
                surface = {"left": surface[0], "right": surface[1]}
    vehicle, soil, opts, hidden, ground = veh, _SOILS[args.soil], {}, None, args.soil
    if args.with_:
        vehicle, opts, hidden = _hidden_effects(args, veh)
        if "soil" in opts:                 # an effect's own soil (soil_compliance) is the ground under the tires
            soil, ground = opts.pop("soil"), "the effect's soil"     # in words: "on the effect's soil"
    _check_simulate_outputs(args)
    from linveh.nonlinear import simulate
    resp = simulate(vehicle, args.speed, surface, soil=soil, duration_s=args.duration,
                    discard_s=args.discard, seed=args.seed, generator=args.generator, **opts)
    if drawn:
        print(f"linveh simulate: random road seed {args.seed} (pass --seed {args.seed} to repeat this run)",
              file=sys.stderr)
    rms = resp.rms()
    sep = {k: float(v) for k, v in resp.separation_fraction.items()}
    written = {}
    if args.out is not None:
        from linveh.io.runs import write_time_history
        written["time_history_csv"] = str(write_time_history(resp, args.out, overwrite=args.force))
    if args.into is not None:
        from linveh.io.runs import save_run
        written["run_id"] = save_run(resp, args.into, surface=args.surface, id=args.run_id, seed=args.seed)
        written["set_dir"] = str(args.into)
    if args.json:
        units = veh.channel_units
        out = {"vehicle": veh.name, "speed_mph": args.speed, "surface": road, "soil": ground,
               "duration_s": args.duration, "discard_s": args.discard,
               "rms": {k: _round(v) for k, v in rms.items()}, "units": {k: units.get(k, "") for k in rms},
               "separation_fraction": {k: _round(v) for k, v in sep.items()}}
        if note:
            out["note"] = note
        if hidden:
            out["hidden_effects"] = hidden
        out.update(written)
        print(json.dumps(out, indent=2))
        return 0
    print(f"{veh.name}, {road}, {plain(args.speed)} mph, "
          f"{'on ' + ground if ground not in _SOILS else ground + ' ground'}, "
          f"{plain(args.duration - args.discard)} s analysed")
    if note:
        print(f"  note: {note}")
    if hidden:
        print(f"  with {hidden} (hidden: the set does not record it)")
    _print_rms(rms, veh.channel_units)
    for k, v in sep.items():
        print(f"  {'tire' if k == 'tire' else 'tire ' + k} off the ground {plain(100 * v, 3)} % of the time")
    if "time_history_csv" in written:
        print(f"time history written: {written['time_history_csv']}")
    if "run_id" in written:
        print(f"run {written['run_id']} added to the measurement set {written['set_dir']}")
    return 0


def _no_road_options(args):
    """--road-offset-m / --road-repeat without --road is a usage error."""
    for opt, attr, default in (("--road-offset-m", "road_offset_m", 0.0), ("--road-repeat", "road_repeat", 1)):
        if getattr(args, attr, default) != default:
            raise UsageError(f"{opt} applies to --road FILE.crg")


def _read_road(path, option):
    from linveh.terrain import read_crg
    from linveh.io import MeasurementError
    try:
        return read_crg(path)
    except MeasurementError as err:
        raise UsageError(f"{option}: {_one_line(err)}") from None


def _crg_tracks(args, veh, repeat=1, duration_s=None):
    """(the vehicle's tracks on ``--road``, a text naming the file and the tracks' lateral offsets)."""
    road = _read_road(args.road, "--road")
    try:
        offs = road.track_offsets(veh, args.road_offset_m)
        prs = road.profiles(veh, offset_m=args.road_offset_m, repeat=repeat)
    except ValueError as err:
        raise UsageError(f"--road-offset-m: {_one_line(err)}") from None
    first = prs[0] if isinstance(prs, tuple) else prs
    if duration_s is not None:
        from linveh.units import mph_to_ft_s
        s = veh.structure()
        need_ft = mph_to_ft_s(args.speed) * duration_s + float(max(s.tire_x_in) - min(s.tire_x_in)) / 12.0
        if need_ft > first.length_ft:
            period_ft = first.length_ft / repeat
            k = int(need_ft // period_ft) + 1
            raise UsageError(f"--road: {args.road} gives {plain(first.length_ft)} ft of track ({repeat} period(s) of "
                             f"{plain(period_ft)} ft); {plain(duration_s)} s at {plain(args.speed)} mph need "
                             f"{plain(need_ft)} ft: pass --road-repeat {k} (or more) to repeat the record")
    where = ", ".join(f"{t} v = {v:+.4f} m" for t, v in offs.items())
    text = (f"OpenCRG road {args.road} (centreline {args.road_offset_m:+.4g} m from the reference line; tracks {where}"
            + (f"; repeated {repeat} times" if repeat > 1 else "") + ")")
    return prs, text


def _cmd_road(args):
    from linveh.terrain import iri, iso8608_fit
    if args.road.lower().endswith(".crg"):
        road = _read_road(args.road, "ROAD")
        if args.offsets is not None:
            try:
                offs = {f"v{float(x):+g}m": float(x) for x in args.offsets.split(",")}
            except ValueError:
                raise UsageError(f"--offsets: expected comma-separated offsets in m, e.g. -0.79,0,0.79, got "
                                 f"{args.offsets!r}") from None
            if args.road_offset_m != 0.0:
                raise UsageError("--road-offset-m places a vehicle (--vehicle); --offsets gives the tracks directly")
            label = "tracks at the given offsets"
        else:
            veh = _get_vehicle(args)
            try:
                offs = road.track_offsets(veh, args.road_offset_m)
            except ValueError as err:
                raise UsageError(f"--road-offset-m: {_one_line(err)}") from None
            label = f"the {veh.name}'s tracks, centreline {args.road_offset_m:+.4g} m from the reference line"
        try:
            for t, v in offs.items():
                road._check_offset(v, f"offset of track {t}")
            tracks = {t: road.profile(v, lane=t) for t, v in offs.items()}
        except ValueError as err:
            raise UsageError(f"--offsets: {_one_line(err)}" if args.offsets else
                             f"--road-offset-m: {_one_line(err)}") from None
        bend = "straight" if road.straight else (
            f"curved, mean radius {plain(1 / abs(road.mean_curvature_per_m))} m to the "
            f"{'left' if road.mean_curvature_per_m > 0 else 'right'}" if road.mean_curvature_per_m else "curved")
        head = (f"{args.road}: OpenCRG {road.fmt}, {road.u_m.size} x {road.v_m.size} cells, u = {plain(road.u_m[0])} to "
                f"{plain(road.u_m[-1])} m every {plain(road.du_m)} m, v = {plain(road.v_m[0])} to "
                f"{plain(road.v_m[-1])} m (left positive), reference line {bend}; {label}")
    else:
        if args.offsets is not None or args.road_offset_m != 0.0:
            raise UsageError("--offsets and --road-offset-m apply to an OpenCRG file (ROAD ending in .crg)")
        pr = _seed_profiles(args.road, option="ROAD")
        if isinstance(pr, tuple):
            raise UsageError(f"ROAD: expected one SURFACE:LANE or a .crg file, got a pair {args.road!r}")
        offs, tracks = {pr.lane: None}, {pr.lane: pr}
        head = f"{args.road}: {pr.source}"
    rows = []
    for t, pr in tracks.items():
        short = pr.length_ft * 0.3048 <= 11.25
        r = iri(pr, periodic=short)
        f = iso8608_fit(pr)
        rows.append(dict(track=t, offset_m=offs[t], n=pr.n, length_m=pr.length_ft * 0.3048, iri_m_km=r.m_km,
                         iri_periodic=short, iso=f))
    if args.json:
        print(json.dumps(dict(road=args.road, header=head, tracks=[
            dict(track=r["track"], offset_m=r["offset_m"], points=r["n"], length_m=_round(r["length_m"]),
                 iri_m_km=_round(r["iri_m_km"]), iri_periodic=r["iri_periodic"],
                 iso8608={k: (_round(v) if isinstance(v, float) else [_round(x) if isinstance(x, float) else x
                                                                        for x in v] if isinstance(v, list) else v)
                          for k, v in r["iso"].to_dict().items()}) for r in rows]), indent=2))
        return 0
    print(head)
    print(f"  {'track':<10} {'v (m)':>8} {'length (m)':>10} {'IRI (m/km)':>10}  ISO 8608: class, Gd(n0) at w = 2 "
          f"(1e-6 m^3) [95 % interval]; free fit w [95 %]")
    for r in rows:
        f = r["iso"]
        v = "" if r["offset_m"] is None else f"{r['offset_m']:+.4f}"
        rng = f.class_range[0] if f.class_range[0] == f.class_range[1] else "-".join(f.class_range)
        print(f"  {r['track']:<10} {v:>8} {plain(r['length_m']):>10} {plain(r['iri_m_km']):>10}"
              f"{'*' if r['iri_periodic'] else ' '} {f.iso_class} ({rng}), {plain(f.Gd_n0_m3 * 1e6)} "
              f"[{plain(f.Gd_n0_interval_m3[0] * 1e6)}, {plain(f.Gd_n0_interval_m3[1] * 1e6)}]; "
              f"w = {plain(f.w, 3)} [{plain(f.w_interval[0], 3)}, {plain(f.w_interval[1], 3)}]")
    bands = "; ".join(dict.fromkeys(f"{plain(r['iso'].band_cyc_m[0], 3)}-{plain(r['iso'].band_cyc_m[1], 3)} cycle/m "
                                    f"({r['iso'].band_centres_cyc_m.size} 1/3-octave bands)" for r in rows))
    print(f"  band fitted: {bands}; interval: t interval from the bands' scatter about the fitted line")
    if any(r["iso"].extrapolated for r in rows):
        print("  note: n0 = 0.1 cycle/m lies below the band the record resolves: Gd(n0) extrapolates the fitted line")
    if any(r["iri_periodic"] for r in rows):
        print("  * record shorter than the IRI's 11 m: IRI of its periodic extension (end-to-end line removed), "
              "last period")
    return 0


def _cmd_diagnose(args):
    from linveh.workbench.diagnosis_files import run_cli
    if args.save_model is not None:
        from linveh.outputs import check_file
        check_file(args.save_model, "--save-model", force=args.force)
    d = run_cli(args.dir, json_out=args.json, report_out=args.report, force=args.force, n_jobs=args.jobs)
    if args.save_model is not None:
        d.final_model.to_json(args.save_model, overwrite=args.force)
        print(f"final model written: {args.save_model} ({_model_text(d.final_model)})")
    return 0


# ----------------------------------------------------------------------------- compare (and --with)
def _effect_specs(items, option="--with"):
    """``["suspension_friction:friction_lb=30", "channel_gain:bounce:gain=1.2"]`` -> [(name, {param: value})]."""
    out = []
    for text in items or ():
        name, values = text, {}
        head, sep, tail = text.rpartition(":")
        if sep and "=" in tail:
            name = head
            for pair in tail.split(","):
                key, eq, val = pair.partition("=")
                try:
                    if not eq or not key.strip():
                        raise ValueError
                    v = float(val)
                    if v != v or v in (float("inf"), float("-inf")):
                        raise ValueError
                except ValueError:
                    raise UsageError(f"{option} {text}: expected EFFECT[:param=value,...] with finite numbers, "
                                     f"e.g. suspension_friction:friction_lb=30, got {pair!r}") from None
                values[key.strip()] = v
        elif "=" in text:
            raise UsageError(f"{option} {text}: expected EFFECT[:param=value,...], e.g. "
                             "suspension_friction:friction_lb=30")
        out.append((name, values))
    return out


def _compose(model, specs, option="--with"):
    """``model`` with the effects of ``specs`` (:func:`_effect_specs`) added; errors name the option."""
    for name, values in specs:
        try:
            model = model.with_effect(name, **values)
        except ValueError as err:
            msg = _one_line(err).removeprefix("effect: ").removeprefix(f"{name}: ")
            raise UsageError(f"{option} {name}: {msg}") from None
    return model


def _hidden_effects(args, veh):
    """``simulate --with``: (the structure, the nonlinear options, a label) of the vehicle with its effects."""
    from linveh.workbench import VehicleModel, catalog
    from linveh.workbench.timecheck import time_domain_realizable
    model = _compose(VehicleModel(veh), _effect_specs(args.with_))
    for e, _ in model.effects:
        if not time_domain_realizable(e):
            can = sorted(n for n, cls in catalog().items()
                         if cls().applies_to(model.vehicle) and time_domain_realizable(cls()))
            raise UsageError(f"--with {e.name}: simulate cannot realize this effect in the time domain (it acts on "
                             f"the road input or the measurement chain, not on the vehicle); it realizes "
                             f"{', '.join(can)} and parameter:<name> (a vehicle parameter)")
    return model.structure(), dict(model.nonlinear_options()), _effects_text(model)


def _effects_text(model):
    """``"suspension_friction(friction_lb=73.38) + ..."``: a model's effects, values to 4 significant digits."""
    return " + ".join(f"{e.name}({', '.join(f'{k}={plain(v)}' for k, v in vals.items())})"
                      for e, vals in model.effects)


def _model_text(model, changes=()):
    """``"the trailer model + suspension_friction(friction_lb=73.38)"`` (and ``with k_tire=1190`` changes)."""
    eff = _effects_text(model)
    return (f"the {model.spec.name} model" + (f" + {eff}" if eff else " (no effects)")
            + (f" with {', '.join(changes)}" if changes else ""))


def _with_params(model, items):
    """``--param NAME=VALUE``: a vehicle parameter of the base model, or ``<effect>.<param>`` of an effect."""
    from linveh import models
    from linveh.workbench import VehicleModel
    for text in items or ():
        key, eq, val = text.partition("=")
        try:
            v = float(val) if eq and key else None
        except ValueError:
            v = None
        if v is None or v != v or v in (float("inf"), float("-inf")):
            raise UsageError(f"--param {text}: expected NAME=VALUE with a finite number, e.g. k_tire=1190 or "
                             "suspension_friction.friction_lb=30")
        try:
            if "." in key:
                model = model.with_values({key: v})
            else:
                ps = model.vehicle_params if model.vehicle_params is not None else models.default_params(model.vehicle)
                model = VehicleModel(model.vehicle, ps.replace(**{key: v}), model.effects)
        except ValueError as err:
            msg = _one_line(err).removeprefix("replace(): ")
            raise UsageError(f"--param {text}: {msg}") from None
    return model


def _load_set(arg, option="SET"):
    from linveh.io import MeasurementError, load_measurements
    try:
        return load_measurements(arg)
    except MeasurementError as err:
        raise UsageError(f"{option}: {_one_line(err)}") from None


def _cmd_compare(args):
    from linveh.outputs import check_file
    from linveh.workbench import VehicleModel, compare
    from linveh.workbench.compare_files import (comparison_dict, comparison_text, compare_folder,
                                                write_compare_json, write_compare_report)
    from linveh.workbench.model_json import ModelFileError
    if args.json is not None:
        check_file(args.json, "--json", force=args.force)
    folder = compare_folder(args.report, force=args.force) if args.report is not None else None
    mset = _load_set(args.set)
    if args.model is not None:
        try:
            model = VehicleModel.from_json(args.model)
        except ModelFileError as err:
            raise UsageError(f"--model: {_one_line(err)}") from None
        if model.spec.name != mset.vehicle_name:
            raise UsageError(f"--model {args.model}: a model of the {model.spec.name}; the set {args.set} is of the "
                             f"{mset.vehicle_name}")
    else:
        model = VehicleModel(mset.vehicle)
    model = _with_params(_compose(model, _effect_specs(args.with_)), args.param)
    comp = compare(mset, model)
    text = comparison_text(comp, mset, args.set, _model_text(model, args.param or ()))
    print(text)
    if args.json is not None:
        write_compare_json(comparison_dict(comp, mset, args.set, model), args.json)
        print(f"comparison JSON written: {args.json}")
    if folder is not None:
        md = write_compare_report(comp, text, args.report, force=args.force, folder=folder)
        print(f"error map written: {md.parent / 'error_map.png'} (cells: error_map.csv, text: {md.name})")
    return 0


def _where(args):
    """``--serial`` / ``--scheduler ADDR`` / default local worker processes -> a ``client`` of linveh.study."""
    if args.serial and args.scheduler:
        raise UsageError("give at most one of --serial and --scheduler ADDR")
    return "serial" if args.serial else args.scheduler


def _cmd_study(args):
    from pathlib import Path
    from linveh.study import TextProgress, run_study
    out = args.out or f"{Path(args.spec).stem}.results.csv"
    res = run_study(args.spec, client=_where(args), out=out, resume=not args.restart,
                    progress=TextProgress(), n_workers=args.workers)
    print(res.summary())
    for r in res.errors()[:5]:
        print(f"  case {r['case']} {r['output']}: {r['error']}")
    return 0


def _cmd_campaign(args):
    from pathlib import Path
    from linveh.study import TextProgress, diagnose_many
    if args.json and Path(args.json).exists() and not args.force:
        raise UsageError(f"--json: {args.json} exists; pass --force to overwrite it")
    camp = diagnose_many(args.dirs, client=_where(args), progress=TextProgress(unit="sets"),
                         n_workers=args.workers)
    print(camp.report())
    if args.json:
        Path(args.json).write_text(json.dumps(camp.to_dict(), indent=2, default=str) + "\n")
    return 0


def _cmd_import(args):
    from linveh.io.recording import import_recording
    ms = import_recording(args.recording, args.map, args.into, force=args.force)
    prov = ms.provenance or {}
    src = prov.get("source", {})
    print(f"imported {src.get('file')} ({src.get('format')}, SHA-256 {str(src.get('sha256'))[:12]}...) into "
          f"{args.into}: the {ms.vehicle_name}, {len(ms.runs)} ride run(s) at "
          f"{prov.get('resampling', {}).get('to_hz')} Hz")
    for w in prov.get("windows", []):
        print(f"  {w['id']}: {w['start_s']:.6g}-{w['end_s']:.6g} s, {w['samples']} samples, {w['surface']}, "
              f"{w['speed_mph']:.4g} mph")
    return 0


def _cmd_iri(args):
    from linveh.terrain import iri
    pr = _seed_profiles(args.profile, option="PROFILE")
    if isinstance(pr, tuple):
        raise UsageError(f"PROFILE: expected one SURFACE:LANE, got a pair {args.profile!r}")
    r = iri(pr, segment_ft=args.segment)
    if args.json:
        print(json.dumps(dict(profile=args.profile, iri_m_km=float(plain(r.m_km)), iri_in_mi=float(plain(r.in_mi)),
                              interval_mm=round(r.dx_m * 1000, 1), moving_average_mm=round(r.k * r.dx_m * 1000, 1),
                              interval_ok=r.interval_ok, notes=r.notes,
                              segments=[{k: float(plain(v)) for k, v in sg.items()} for sg in r.segments]),
                         indent=2))
        return 0
    print(f"IRI of {args.profile} (ASTM E1926, quarter car at 80 km/h): {plain(r.m_km)} m/km = "
          f"{plain(r.in_mi)} in/mi")
    for sg in r.segments:
        print(f"  {plain(sg['start_ft'])}-{plain(sg['end_ft'])} ft: {plain(sg['m_km'])} m/km "
              f"({plain(sg['in_mi'])} in/mi)")
    for n in r.notes:
        print(f"  note: {n}")
    return 0


# ----------------------------------------------------------------------------- parser
def _command(sub, name, help, description=None):
    """One sub-command parser with the shared formatter and the ``--debug`` flag."""
    c = sub.add_parser(name, help=help, description=description or help, formatter_class=_HelpFormatter)
    c.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show the full traceback of an error")
    return c


def _vehicle(c):
    from linveh.vehicles import shipped_vehicles
    c.add_argument("--vehicle", default=DEFAULT_VEHICLE, metavar="NAME|FILE",
                   help=f"a shipped name ({', '.join(shipped_vehicles())}) or a .toml/.json description "
                        "file of the vehicle model")


def _road_options(c):
    c.add_argument("--road", default=None, metavar="FILE.crg",
                   help="an OpenCRG road surface: the tracks under the vehicle's tires (their own spectra and "
                        "measured coherence) (default: none; give one of --C, --profile or --road)")
    c.add_argument("--road-offset-m", type=_number("--road-offset-m", lo=-100.0, hi=100.0), default=0.0,
                   metavar="M", help="with --road: lateral offset of the vehicle's centreline from the CRG reference "
                                     "line, m, left positive; each track lies at this plus its tire y position "
                                     "(the truck's at +-31 in = +-0.7874 m) (default: %(default)s)")


class _ReportSections(Sequence):
    """The report's section names, imported when first needed (start-up: not for every sub-command)."""

    def _names(self):
        from linveh.report import SECTIONS
        return SECTIONS

    def __getitem__(self, i):
        return self._names()[i]

    def __len__(self):
        return len(self._names())


def _same_trace(c):
    c.add_argument("--same-trace-both-tracks", action="store_true",
                   help="a vehicle with several tracks and one SURFACE:LANE: run that trace under every track "
                        "(no roll input)")


def build_parser() -> argparse.ArgumentParser:
    SECTIONS = _ReportSections()
    p = _Parser(
        prog="linveh", formatter_class=_HelpFormatter,
        description="Ride dynamics of vehicles on rough and yielding ground (NASA CR-1399 in Python).")
    p.add_argument("--version", action="version", version=f"linveh {__version__}")
    p.add_argument("--debug", action="store_true", help="show the full traceback of an error")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    r = _command(sub, "report", help="write the reproduction of the seed into a folder")
    r.add_argument("--out", default="reports", help="output folder (its parent must exist)")
    r.add_argument("--force", action="store_true",
                   help="write into a non-empty folder that linveh report did not write, and overwrite files "
                        "of the same name it did not write; other files are always left alone")
    r.add_argument("--sections", nargs="+", choices=SECTIONS, default=None, metavar="SECTION",
                   help="only these sections, from: %(choices)s (default: all)")
    r.add_argument("--quick", action="store_true", help="shorter simulations (noisier numbers)")
    r.add_argument("--jobs", type=_whole("--jobs", lo=1), default=None,
                   help="worker processes building sections in parallel (default: the CPU count)")
    r.set_defaults(func=_cmd_report)

    q = _command(sub, "predict", help="linear random-response RMS for roughness C and speed")
    _vehicle(q)
    q.add_argument("--C", type=_positive("--C", "ft"), default=None,
                   help="roughness coefficient C, ft (default: none; give one of --C, --profile or --road)")
    q.add_argument("--profile", default=None,
                   help="surveyed seed profile SURFACE:LANE (its own spectrum), or LEFT,RIGHT for a two-track "
                        "vehicle, e.g. soft:left,soft:right (default: none; give one of --C, --profile or --road)")
    _same_trace(q)
    q.add_argument("--speed", type=_positive("--speed", "mph"), required=True, help="speed, mph")
    q.add_argument("--coherence", type=_number("--coherence", lo=-1.0, hi=1.0), default=0.0,
                   help="coherence between the tracks of a random road, in [-1, 1] (vehicles with several "
                        "tracks)")
    _road_options(q)
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=_cmd_predict)

    m = _command(sub, "modes", help="modal table beside the seed's Tables D-2 / D-4")
    _vehicle(m)
    m.set_defaults(func=_cmd_modes)

    s = _command(sub, "simulate", help="nonlinear time-domain run (tire lift-off, soil)")
    _vehicle(s)
    s.add_argument("--speed", type=_positive("--speed", "mph"), required=True, help="speed, mph")
    s.add_argument("--C", type=_positive("--C", "ft"), default=None,
                   help="random profile of roughness C, ft (default: none; give one of --C, --profile or --road)")
    s.add_argument("--profile", default=None,
                   help="surveyed seed profile SURFACE:LANE, e.g. soft:center, or LEFT,RIGHT for a two-track "
                        "vehicle's tracks (default: none; give one of --C, --profile or --road)")
    _road_options(s)
    s.add_argument("--road-repeat", type=_whole("--road-repeat", lo=1), default=1, metavar="N",
                   help="with --road: run on the record repeated N times (a periodic extension, end-to-end line "
                        "removed), for a record shorter than the run")
    _same_trace(s)
    s.add_argument("--soil", choices=tuple(_SOILS), default="rigid",
                   help="ground: rigid, or the seed's soft-course soil")
    s.add_argument("--generator", choices=("mimic", "spectral", "random_profile"), default="spectral",
                   help="random-road generator (--C): C·Ω⁻² through the band (default), or the seed's MIMIC one "
                        "(for the seed's numbers; it loses short waves)")
    s.add_argument("--duration", type=_positive("--duration", "s"), default=25.0, help="simulated time, s")
    s.add_argument("--discard", type=_number("--discard", lo=0.0), default=5.0, help="start-up time dropped, s")
    s.add_argument("--seed", type=_whole("--seed", lo=0), default=None, help="random seed of the random road (default: a new random seed each run, printed on stderr)")
    s.add_argument("--json", action="store_true", help="print JSON")
    s.add_argument("--out", default=None, metavar="CSV", help="write the time history (t_s + channels) to this CSV (default: none, not written)")
    s.add_argument("--into", default=None, metavar="SET_DIR",
                   help="add the run to this measurement set (created with its manifest.json if absent; "
                        "default: none, not added)")
    s.add_argument("--surface", default=None, help="surface name of the run in the set (with --into; default: none, required with --into)")
    s.add_argument("--run-id", default=None, help="run id in the set (with --into; default SURFACE-SPEEDmph)")
    s.add_argument("--force", action="store_true", help="overwrite an existing --out file")
    s.add_argument("--with", dest="with_", action="append", default=None, metavar="EFFECT[:param=value,...]",
                   help="simulate the vehicle with this effect (repeatable; hidden: a set made with --into does not "
                        "record it): suspension_friction, bump_stop, soil_compliance or parameter:<name>, e.g. "
                        "suspension_friction:friction_lb=30 (default: none, the vehicle as described)")
    s.set_defaults(func=_cmd_simulate)

    d = _command(sub, "diagnose", help="rank the physical effects a model is missing for a measurement set")
    d.add_argument("dir", help="measurement-set folder (with manifest.json), or seed:trailer / seed:truck (the "
                               "seed's Table C-1)")
    d.add_argument("--json", default=None, metavar="FILE", help="write the diagnosis JSON to this file (default: none, not written)")
    d.add_argument("--report", default=None, metavar="DIR",
                   help="write a diagnosis report into this folder (default: none, not written)")
    d.add_argument("--force", action="store_true",
                   help="overwrite an existing --json file; write --report into a folder linveh did not write")
    d.add_argument("--jobs", type=_whole("--jobs", lo=1), default=1, metavar="N",
                   help="worker processes for the candidate fits (the result does not depend on it)")
    d.add_argument("--save-model", default=None, metavar="OUT.json",
                   help="write the final model (the selection at its fitted values) as JSON, for compare --model "
                        "and VehicleModel.from_json (default: none, not written)")
    d.set_defaults(func=_cmd_diagnose)

    co = _command(sub, "compare", help="compare a measurement set with a model: where it fails, D per run and "
                                       "channel, the error maps",
                  description="Compare every run of a measurement set with a model (the set's vehicle, or --model "
                              "a saved one, plus --with effects and --param changes): the overall discrepancy D, "
                              "where the model fails in words, and D per run and channel with the sign in words.")
    co.add_argument("set", metavar="SET", help="measurement-set folder (with manifest.json), or seed:trailer / "
                                               "seed:truck (the seed's Table C-1)")
    co.add_argument("--model", default=None, metavar="MODEL.json",
                    help="a saved model (linveh diagnose --save-model, VehicleModel.to_json); default: the set's "
                         "vehicle without effects")
    co.add_argument("--with", dest="with_", action="append", default=None, metavar="EFFECT[:param=value,...]",
                    help="add an effect of the catalog with these values (repeatable), e.g. "
                         "suspension_friction:friction_lb=30 or parameter:k_tire:value=1190 (default: none)")
    co.add_argument("--param", action="append", default=None, metavar="NAME=VALUE",
                    help="change a vehicle parameter of the model (e.g. k_tire=1190) or an effect's value "
                         "(suspension_friction.friction_lb=30); repeatable (default: none)")
    co.add_argument("--report", default=None, metavar="DIR",
                    help="write the error map (PNG, CSV) and the text into this folder (default: none, not written)")
    co.add_argument("--json", default=None, metavar="OUT", help="write the comparison as JSON to this file (default: none, not written)")
    co.add_argument("--force", action="store_true",
                    help="overwrite an existing --json file; write --report into a folder linveh did not write")
    co.set_defaults(func=_cmd_compare)

    st = _command(sub, "study", help="run a study (sweep, Monte Carlo) described in a JSON file",
                  description="Run every case of a study spec (linveh.study.spec) serially, on local worker "
                              "processes (default) or on a Dask cluster; results stream to a CSV and an "
                              "interrupted study resumes from it.")
    st.add_argument("spec", help="study spec, JSON")
    st.add_argument("--out", default=None, metavar="FILE",
                    help="results file, .csv or .parquet (default: SPEC-NAME.results.csv here)")
    st.add_argument("--scheduler", default=None, metavar="ADDR",
                    help="Dask scheduler address, e.g. tcp://host:8786 (default: none, local worker processes)")
    st.add_argument("--serial", action="store_true", help="run in this process")
    st.add_argument("--workers", type=_whole("--workers", lo=1), default=None,
                    help="local worker processes (default: the CPU count)")
    st.add_argument("--restart", action="store_true", help="start the results file afresh instead of resuming it")
    st.set_defaults(func=_cmd_study)

    ca = _command(sub, "campaign", help="diagnose many measurement sets and summarize the campaign")
    ca.add_argument("dirs", nargs="+", metavar="DIR", help="measurement-set folders (with manifest.json)")
    ca.add_argument("--scheduler", default=None, metavar="ADDR",
                    help="Dask scheduler address, e.g. tcp://host:8786 (default: none, local worker processes)")
    ca.add_argument("--serial", action="store_true", help="run in this process")
    ca.add_argument("--workers", type=_whole("--workers", lo=1), default=None,
                    help="local worker processes (default: the CPU count)")
    ca.add_argument("--json", default=None, metavar="FILE", help="write the campaign (summary and diagnoses) as JSON (default: none, not written)")
    ca.add_argument("--force", action="store_true", help="overwrite an existing --json file")
    ca.set_defaults(func=_cmd_campaign)

    rd = _command(sub, "road", help="a road's tracks: IRI (m/km), ISO 8608 class, Gd(n0) and waviness",
                  description="IRI (ASTM E1926) and ISO 8608 (Gd(n0) at n0 = 0.1 cycle/m, waviness w, class, 95 % "
                              "intervals, band fitted) of each track of an OpenCRG file under a vehicle's tires "
                              "(or at --offsets), or of a seed trace SURFACE:LANE.")
    rd.add_argument("road", metavar="FILE.crg|SURFACE:LANE",
                    help="an OpenCRG road surface file, or a seed trace such as soft:center")
    _vehicle(rd)
    rd.add_argument("--road-offset-m", type=_number("--road-offset-m", lo=-100.0, hi=100.0), default=0.0,
                    metavar="M", help="lateral offset of the vehicle's centreline from the CRG reference line, m, "
                                      "left positive; its tracks lie at this plus their tire y positions "
                                      "(default: %(default)s)")
    rd.add_argument("--offsets", default=None, metavar="V,V,...",
                    help="tracks at these lateral offsets from the reference line instead, m, left positive, "
                         "e.g. --offsets=-0.79,0,0.79 (with '=' when the first is negative) (default: the tracks under "
                         "--vehicle's tires)")
    rd.add_argument("--json", action="store_true", help="print JSON")
    rd.set_defaults(func=_cmd_road)

    ir = _command(sub, "iri", help="International Roughness Index (ASTM E1926) of a profile, m/km and in/mi")
    ir.add_argument("profile", metavar="PROFILE", help="surveyed seed profile SURFACE:LANE, e.g. soft:center")
    ir.add_argument("--segment", type=_positive("--segment", "ft"), default=None, metavar="FT",
                    help="also report consecutive segments of this length, ft (default: whole profile only)")
    ir.add_argument("--json", action="store_true", help="print JSON")
    ir.set_defaults(func=_cmd_iri)

    im = _command(sub, "import", help="make a measurement set of a recording (ASAM MDF, CSV, HDF5, Parquet)",
                  description="Convert a test-drive recording into a measurement set: channels, units, sign and "
                              "axis convention, sensor positions, constant-speed windows, surface and rate from "
                              "a TOML mapping (format: linveh.io.recording); the manifest keeps the source "
                              "file's SHA-256, the mapping and the windows.")
    im.add_argument("recording", metavar="RECORDING", help="recording file: .mf4/.mdf, .csv, .h5/.hdf5, .parquet")
    im.add_argument("--map", required=True, metavar="MAP.toml", help="mapping file (TOML)")
    im.add_argument("--into", required=True, metavar="SET", help="measurement-set folder to write")
    im.add_argument("--force", action="store_true",
                    help="write into a folder that 'linveh import' did not write (its other files are left alone)")
    im.set_defaults(func=_cmd_import)
    return p


# ----------------------------------------------------------------------------- main
#: API argument names -> the command-line options that set them (messages name the option).
_OPTION_OF = {"speed": "--speed", "C": "--C", "duration_s": "--duration", "discard_s": "--discard",
              "coherence": "--coherence", "seed": "--seed", "soil": "--soil", "generator": "--generator",
              "vehicle": "--vehicle"}


def _cli_words(msg: str, args) -> str:
    """``"speed: expected ..."`` -> ``"--speed: expected ..."`` (a random road's ``surface`` is ``--C``)."""
    head, sep, rest = msg.partition(":")
    names = dict(_OPTION_OF, surface="--C") if getattr(args, "C", None) is not None else _OPTION_OF
    if sep and head in names:
        return f"{names[head]}: {rest.lstrip()}"
    return msg


def _exit_code(err: BaseException) -> int:
    """2 for a usage or input problem, 1 for a failure while running."""
    from linveh.outputs import OutputPathError, OwnershipError
    if isinstance(err, (UsageError, OutputPathError, OwnershipError, FileNotFoundError, NotADirectoryError,
                        IsADirectoryError)):
        return 2
    if isinstance(err, (ValueError, TypeError, KeyError)) and not isinstance(err, UnicodeError):
        return 2
    return 1


def main(argv=None) -> int:
    """Run the command line; returns the exit code (0 ok, 1 failure while running, 2 usage or input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:          # --help, --version (0) or a usage error already printed (2)
        return e.code if isinstance(e.code, int) else 2
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    debug = bool(getattr(args, "debug", False))
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"linveh {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as err:    # every failure: one line (the traceback with --debug)
        if debug:
            traceback.print_exc()
        code = _exit_code(err)
        kind = "" if code == 2 or isinstance(err, OSError) else f"{type(err).__name__}: "
        hint = "" if debug else " (run 'linveh --debug ...' for the traceback)" if code == 1 else ""
        msg = _one_line(err) if code == 1 else _cli_words(_one_line(err), args)
        print(f"linveh {args.command}: error: {kind}{msg}{hint}", file=sys.stderr)
        return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
