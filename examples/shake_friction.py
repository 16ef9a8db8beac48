"""Shake test of the trailer with suspension friction (seed Section 5.2).

Simulates the seed's trailer test sequence (0.1, 0.25, 0.5, 1.2 in peak to peak
from 0.5 Hz upward, 1 g peak ceiling) on a model with 25 lb of Coulomb friction
in the suspension, writes the shake CSV, reads it back as if measured, plots it
against the linear model and prints the amplitude diagnosis.

Run: ``python examples/shake_friction.py [outdir]`` (default ``out/shake_friction/`` under the current
folder; ``out/`` is ignored by git).
"""

import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")

from linveh.shake import ShakeResult, diagnose_amplitude, plot_shake, run_sequence, seed_test_sequence


def main(outdir="out/shake_friction"):
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    seq = seed_test_sequence("trailer")
    print(f"{seq.n_points} sine dwells: levels {[l.label for l in seq.levels]}, "
          f"{seq.freqs_hz[0]}-{seq.freqs_hz[-1]} Hz", file=sys.stderr)
    res = run_sequence(seq, susp_friction_lb=25.0, progress=True)
    csv_path = res.to_csv(out / "trailer_friction_shake.csv", overwrite=True)
    measured = ShakeResult.from_csv(csv_path)          # any user shake CSV reads the same way
    measured.meta["label"] = "friction model"
    fig = plot_shake(measured, model="linear", vehicle="trailer",
                     title="Trailer shake test: 25 lb suspension friction vs linear model")
    fig.savefig(out / "trailer_friction_shake.png", dpi=90)
    diag = diagnose_amplitude(measured, "trailer")
    print(diag.report())
    print(f"wrote {csv_path} and {out / 'trailer_friction_shake.png'}")


if __name__ == "__main__":
    main(*sys.argv[1:])
