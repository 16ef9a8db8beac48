"""A suspension damping x speed study of the trailer on the soft course, seed soil (linveh.study).

Six suspension dampings (the seed's 16 lb*s/in among them) x three speeds, two random
roads each (the soft course's roughness C = 0.000232 ft, MIMIC generator, common random
numbers: every damping drives the same two roads), nonlinear runs of 25 s on the seed's
dynamic soil, beside the linear prediction with the soil as a series spring-damper.
The 36 runs go to this machine's cores (``client=None``: a local Dask cluster started
and closed by ``run_study``; serially with a note if dask is not installed).

Writes ``damping_study.csv`` (the tidy table) and ``damping_study.png`` (bounce RMS
against damping, one line per speed) into an output folder of its own, default ``out/damping_study``
under the current folder (``out/`` is ignored by git).

Run:  python examples/damping_study.py [--out DIR] [--serial]
"""

import argparse
from pathlib import Path

from matplotlib.figure import Figure

from linveh.study import run_study

DAMPINGS_LB_S_IN = [4.0, 8.0, 16.0, 24.0, 32.0, 48.0]
SPEEDS_MPH = [5.0, 10.0, 15.0]

SPEC = {
    "name": "trailer damping x speed, soft course",
    "vehicle": "trailer",
    "seed": 2026,
    "replicates": 2,
    "vary": {"param.c_susp": DAMPINGS_LB_S_IN, "speed_mph": SPEEDS_MPH},
    "fixed": {"C_ft": 0.000232, "soil": "seed"},
    "outputs": [{"kind": "simulate", "duration_s": 25.0, "discard_s": 5.0,
                 "statistics": ["rms", "separation", "iso2631"]},
                "predict_rms"],
}


def main(out="out/damping_study", serial=False):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    res = run_study(SPEC, client="serial" if serial else None, out=out / "damping_study.csv", resume=False)
    print(res.summary())
    df = res.to_frame()
    if res.n_failed:
        print(df[df.error != ""][["case", "output", "error"]].to_string())
    bounce = df[(df.quantity == "rms") & (df.channel == "bounce")]
    sim = bounce[bounce.output == "simulate"].groupby(["speed_mph", "param.c_susp"]).value.mean()
    lin = bounce[bounce.output == "predict_rms"].groupby(["speed_mph", "param.c_susp"]).value.mean()
    sep = df[df.quantity == "separation_fraction"].groupby(["speed_mph", "param.c_susp"]).value.mean()
    wk = df[df.quantity == "weighted_rms_Wk"].groupby(["speed_mph", "param.c_susp"]).value.mean()

    print(f"\n{'speed (mph)':>11} {'c_susp (lb*s/in)':>16} {'bounce RMS sim (g)':>18} "
          f"{'linear (g)':>10} {'a_w Wk (m/s^2)':>14} {'tire off (%)':>12}")
    for (v, c), x in sim.items():
        print(f"{v:>11.0f} {c:>16.0f} {x:>18.3f} {lin[(v, c)]:>10.3f} {wk[(v, c)]:>14.2f} "
              f"{100 * sep[(v, c)]:>12.1f}")

    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.add_subplot()
    for v, color in zip(SPEEDS_MPH, ("C0", "C1", "C2")):
        ax.plot(DAMPINGS_LB_S_IN, sim[v].values, "o-", color=color, label=f"{v:g} mph")
        ax.plot(DAMPINGS_LB_S_IN, lin[v].values, "--", color=color)
    ax.plot([], [], "k-o", label="nonlinear, soil (mean of 2 roads)")
    ax.plot([], [], "k--", label="linear, soil as series element")
    ax.axvline(16.0, color="0.6", lw=0.8)
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.45 * (hi - lo))
    ax.text(16.5, hi, "seed value", fontsize=8, color="0.4")
    ax.set_xlabel("suspension damping c_susp (lb*s/in)")
    ax.set_ylabel("body bounce RMS (g)")
    ax.set_title("Trailer on the soft course (C = 0.000232 ft), seed soil")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper center")
    fig.tight_layout()
    fig.savefig(out / "damping_study.png", dpi=120)
    print(f"\nwrote {out / 'damping_study.csv'} and {out / 'damping_study.png'}")


if __name__ == "__main__":           # the guard is needed: worker processes import this file
    ap = argparse.ArgumentParser(description="trailer damping x speed study (linveh.study)")
    ap.add_argument("--out", default="out/damping_study", help="output folder (default: %(default)s)")
    ap.add_argument("--serial", action="store_true", help="run the cases in this process")
    a = ap.parse_args()
    main(out=a.out, serial=a.serial)
