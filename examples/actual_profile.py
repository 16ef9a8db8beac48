"""Predicting on a measured road: the trace's own spectrum instead of C·Ω⁻², and a diagnosis there.

1. The seed's frequency-domain method assumes P(Ω) = C·Ω⁻². On a measured trace,
   ``linveh.predict_rms(profile, speed)`` uses the trace's own spectrum (as the
   vehicle sees it: linearly interpolated between the surveyed points) and, for a
   left/right pair, their measured coherency. It agrees with the time-domain
   simulation on the same trace, at a fraction of the cost.
2. A synthetic measurement set on that trace with a hidden tire footprint: the
   diagnosis finds the footprint from the records alone.

Run: ``python examples/actual_profile.py`` (about 20 s).
"""
import time

import linveh
from linveh import terrain
from linveh.workbench.synthetic import make_set
from linveh.units import mph_to_ft_s


def main():
    hard = terrain.seed_profile("hard", "center")            # 5 in spacing, 400 ft
    C300 = terrain.roughness(hard, trim_ft=50.0).C_ft          # the seed's "center 300'" C (Table A-4)
    print(f"{hard.name}: C from Equation 2 over the centre 300 ft = {C300:.3g} ft")

    # 1. linear prediction on the measured spectrum vs the C·Ω⁻² road of the same C vs simulation
    t0 = time.perf_counter()
    on_trace = linveh.predict_rms(hard, 3.0)
    t_fd = time.perf_counter() - t0
    same_C = linveh.predict_rms(C300, 3.0)
    t0 = time.perf_counter()
    sim = linveh.simulate("trailer", 3.0, hard, duration_s=85.0, discard_s=5.0).rms()
    t_td = time.perf_counter() - t0
    print("trailer, 3 mph, RMS (g, rad/s^2):")
    print(f"  {'channel':8s} {'C·Ω⁻² road':>12s} {'trace spectrum':>15s} {'simulation':>11s}")
    for ch in on_trace:
        print(f"  {ch:8s} {same_C[ch]:12.4f} {on_trace[ch]:15.4f} {sim[ch]:11.4f}")
    print(f"  (frequency domain {t_fd * 1e3:.0f} ms, simulation {t_td:.2f} s; the simulation also has the "
          "200 rad/s input lag, which lowers the wheel slightly)")
    f_nyq = mph_to_ft_s(3.0) / (2 * hard.spacing_ft)
    print(f"  Above {f_nyq:.1f} Hz at 3 mph (the survey's Nyquist wavenumber, 5 in spacing) the trace holds only "
          "the images of its linear interpolation: the wheel's input there is a property of the survey, "
          "which C·Ω⁻² does not know.")

    # the truck on the soft course's measured left/right pair (their coherency included)
    pair = (terrain.seed_profile("soft", "left"), terrain.seed_profile("soft", "right"))
    print("truck, soft course lanes, 3 mph:", {k: round(v, 3) for k, v in
                                               linveh.predict_rms(pair, 3.0, vehicle="truck").items()})

    # 2. a hidden 8 in footprint on the measured trace, found from two ride records
    runs = [{"kind": "ride", "surface": "course", "speed_mph": 3.0, "duration_s": 78.0},
            {"kind": "ride", "surface": "course", "speed_mph": 6.0, "duration_s": 37.0}]
    ms = make_set("trailer", "tire_envelopment", {"length_in": 8.0}, runs=runs,
                  surfaces={"course": {"profile": hard}}, seed=20)
    d = linveh.diagnose(ms, progress=False)
    print(d.report())


if __name__ == "__main__":
    main()
