"""The ``linveh`` command line: argparse sub-commands calling linveh's functions, nothing more.

Sub-commands
------------
report    write the reproduction of the seed (Markdown, PNG, CSV) into a folder (default ./reports)
predict   linear random-response RMS (Appendix D) for a roughness C and a speed
modes     modal table of a vehicle model beside the seed's Tables D-2 / D-4
simulate  nonlinear time-domain run (Appendix E) on a random or surveyed profile
diagnose  compare a measurement set with the model and rank the missing physical effects
"""

from __future__ import annotations

import argparse
import json
import sys

from linveh import __version__

_VEHICLES = ("trailer", "truck")


def _positive(name):
    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not v > 0:
            raise argparse.ArgumentTypeError(f"{name} must be > 0, got {text!r}")
        return v
    return conv


def _cmd_report(args):
    from linveh.report import write_report
    write_report(args.out, force=args.force, sections=args.sections, quick=args.quick)
    return 0


def _seed_profiles(arg, option="--profile"):
    """``SURFACE:LANE`` -> a seed Profile; ``SURFACE:LANE,SURFACE:LANE`` -> a (left, right) pair."""
    from linveh.terrain import seed_profile
    out = []
    for item in arg.split(","):
        try:
            surf, lane = item.split(":")
        except ValueError:
            raise SystemExit(f"{option}: expected SURFACE:LANE such as soft:center (or two, comma-separated, "
                             f"left then right), got {arg!r}")
        try:
            out.append(seed_profile(surf, lane))
        except ValueError as err:
            raise SystemExit(f"{option}: {err}")
    if len(out) > 2:
        raise SystemExit(f"{option}: expected one SURFACE:LANE or a left,right pair, got {len(out)}")
    return out[0] if len(out) == 1 else tuple(out)


def _cmd_predict(args):
    from linveh.frequency import predict_rms
    if (args.C is None) == (args.profile is None):
        raise SystemExit("linveh predict: give exactly one of --C (roughness, ft) or --profile SURFACE:LANE")
    road = args.C if args.C is not None else _seed_profiles(args.profile)
    if args.profile is not None and args.coherence != 0.0:
        raise SystemExit("linveh predict: --coherence does not apply to --profile (a pair carries its own)")
    rms = predict_rms(road, args.speed, vehicle=args.vehicle, coherence=args.coherence)
    units = {"bounce": "g", "wheel": "g", "pitch": "rad/s^2", "roll": "rad/s^2"}
    if args.json:
        print(json.dumps({k: float(v) for k, v in rms.items()}))
    else:
        if args.profile is not None:
            print(f"{args.vehicle}, measured profile {args.profile} (its own spectrum), {args.speed:g} mph")
        else:
            print(f"{args.vehicle}, C = {args.C:g} ft, {args.speed:g} mph, coherence {args.coherence:g}")
        for k, v in rms.items():
            print(f"  {k:<7} {float(v):.4f} {units.get(k, '')} RMS")
    return 0


def _cmd_modes(args):
    from linveh.models import modal_table
    print(modal_table(args.vehicle).table())
    return 0


def _cmd_simulate(args):
    from linveh.nonlinear import simulate
    if (args.C is None) == (args.profile is None):
        raise SystemExit("linveh simulate: give exactly one of --C (random profile) or --profile SURFACE:LANE")
    if args.C is not None:
        surface = args.C
    else:
        surface = _seed_profiles(args.profile)
        if isinstance(surface, tuple):
            surface = {"left": surface[0], "right": surface[1]}
    resp = simulate(args.vehicle, args.speed, surface, soil=args.soil, duration_s=args.duration,
                    discard_s=args.discard, seed=args.seed)
    out = {"rms": {k: float(v) for k, v in resp.rms().items()},
           "units": {"bounce": "g", "wheel": "g", "pitch": "rad/s^2", "roll": "rad/s^2"},
           "separation_fraction": {k: float(v) for k, v in resp.separation_fraction.items()}}
    print(json.dumps(out, indent=2))
    return 0


def _cmd_diagnose(args):
    from linveh.diagnosis import run_cli
    run_cli(args.dir, json_out=args.json, report_out=args.report, force=args.force)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="linveh",
        description="Ride dynamics of vehicles on rough and yielding ground (NASA CR-1399 in Python).")
    p.add_argument("--version", action="version", version=f"linveh {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    r = sub.add_parser("report", help="write the reproduction of the seed into a folder")
    r.add_argument("--out", default="reports", help="output folder (default: ./reports)")
    r.add_argument("--force", action="store_true",
                   help="write into a non-empty folder that linveh report did not write")
    r.add_argument("--sections", nargs="+", default=None,
                   help="only these sections (terrain models frequency timedomain shake diagnosis)")
    r.add_argument("--quick", action="store_true", help="shorter simulations (noisier numbers)")
    r.set_defaults(func=_cmd_report)

    q = sub.add_parser("predict", help="linear random-response RMS for roughness C and speed")
    q.add_argument("--vehicle", choices=_VEHICLES, default="trailer")
    q.add_argument("--C", type=_positive("--C"), default=None, help="roughness coefficient C, ft")
    q.add_argument("--profile", default=None,
                   help="surveyed seed profile SURFACE:LANE (its own spectrum), or LEFT,RIGHT for the truck, "
                        "e.g. soft:left,soft:right")
    q.add_argument("--speed", type=_positive("--speed"), required=True, help="speed, mph")
    q.add_argument("--coherence", type=float, default=0.0, help="left/right coherence in [-1, 1] (truck)")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=_cmd_predict)

    m = sub.add_parser("modes", help="modal table beside the seed's Tables D-2 / D-4")
    m.add_argument("--vehicle", choices=_VEHICLES, default="truck")
    m.set_defaults(func=_cmd_modes)

    s = sub.add_parser("simulate", help="nonlinear time-domain run (tire lift-off, soil)")
    s.add_argument("--vehicle", choices=_VEHICLES, default="trailer")
    s.add_argument("--speed", type=_positive("--speed"), required=True, help="speed, mph")
    s.add_argument("--C", type=_positive("--C"), default=None, help="random profile of roughness C, ft")
    s.add_argument("--profile", default=None,
                   help="surveyed seed profile SURFACE:LANE, e.g. soft:center, or LEFT,RIGHT for the truck's tracks")
    s.add_argument("--soil", default=None, help="'seed' for the seed's soft-course soil (default rigid)")
    s.add_argument("--duration", type=_positive("--duration"), default=25.0, help="simulated time, s")
    s.add_argument("--discard", type=float, default=5.0, help="start-up time dropped, s (default 5)")
    s.add_argument("--seed", type=int, default=None, help="random seed")
    s.set_defaults(func=_cmd_simulate)

    d = sub.add_parser("diagnose", help="rank the physical effects a model is missing for a measurement set")
    d.add_argument("dir", help="measurement-set folder (with manifest.json)")
    d.add_argument("--json", default=None, help="write the diagnosis JSON to this file")
    d.add_argument("--report", default=None, help="write a diagnosis report into this folder")
    d.add_argument("--force", action="store_true", help="overwrite existing output files")
    d.set_defaults(func=_cmd_diagnose)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return args.func(args)
    except (ValueError, FileExistsError, FileNotFoundError) as e:
        print(f"linveh {args.command}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
