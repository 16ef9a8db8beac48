"""Benchmark of linveh's nonlinear simulation (issue: Appendix E on control.nlsys).

In one run:
1. trailer, soft course (C = .000232 ft, 3 mph) on the seed soil, 25 s simulated:
   method="fast" vs method="ivp" (control.input_output_response with its defaults) -> ratio;
2. truck, same course and soil, 25 s: fast wall time;
3. accuracy of fast (and ivp defaults) against a tight-tolerance reference
   (the same nlsys, LSODA rtol 1e-8, atol 1e-10) on a 3 s run: RMS and peak errors (%);
4. trailer, rigid soft course at 6 mph with 30 lb suspension friction and bump stops
   (0.15 in, 3000 lb/in), 10 s: fast vs ivp defaults -> ratio and RMS difference.

Run: ``python benchmarks/bench_nonlinear.py`` (prints a table; about 1-2 minutes).
"""

import sys
import time

import numpy as np


def _t(f):
    t0 = time.perf_counter()
    c0 = time.process_time()
    r = f()
    _t.cpu = time.process_time() - c0
    return r, time.perf_counter() - t0


def main():
    import control
    import linveh
    from linveh.data.seed_values import C_SIMULATION
    from linveh.models import structure
    from linveh.nonlinear import run, SoilParams
    from linveh.nonlinear.inputs import road_inputs
    from linveh.nonlinear.nlsys import vehicle_nlsys

    C = C_SIMULATION["soft"]
    kw = dict(soil="seed", duration_s=25.0, discard_s=5.0, seed=1)
    linveh.simulate("trailer", 3.0, C, soil="seed", duration_s=0.2, discard_s=0.1)   # warm imports
    fast, t_fast = _t(lambda: linveh.simulate("trailer", 3.0, C, method="fast", **kw))
    c_fast = _t.cpu
    print(f"trailer soft+soil 25 s, fast: {t_fast:.3f} s", file=sys.stderr)
    ivp, t_ivp = _t(lambda: linveh.simulate("trailer", 3.0, C, method="ivp", **kw))
    c_ivp = _t.cpu
    print(f"trailer soft+soil 25 s, ivp (defaults): {t_ivp:.3f} s", file=sys.stderr)
    truck, t_truck = _t(lambda: linveh.simulate("truck", 3.0, C, method="fast", **kw))
    c_truck = _t.cpu
    print(f"truck soft+soil 25 s, fast: {t_truck:.3f} s", file=sys.stderr)

    print("## Nonlinear simulation benchmark")
    print(f"trailer soft+soil 25 s: fast {t_fast:.3f} s, ivp(defaults) {t_ivp:.3f} s, "
          f"ratio {t_ivp / t_fast:.1f}x (target >= 20x); CPU {c_fast:.3f} s vs {c_ivp:.3f} s, "
          f"ratio {c_ivp / c_fast:.1f}x")
    print(f"truck soft+soil 25 s: fast {t_truck:.3f} s wall, {c_truck:.3f} s CPU (target < 2 s)")
    for name, r in (("fast", fast), ("ivp", ivp)):
        print(f"  trailer RMS {name}: " + ", ".join(f"{k}={v:.4f}" for k, v in r.rms().items()))
    print("  truck RMS fast: " + ", ".join(f"{k}={v:.4f}" for k, v in truck.rms().items()))

    for Cx, dur in ((C, 3.0), (4 * C, 2.0)):
        _accuracy(Cx, dur)

    opts = dict(susp_friction_lb=30.0, bump_stop=dict(gap_in=0.15, k_lb_in=3000.0))
    kw2 = dict(duration_s=10.0, discard_s=1.0, seed=3, **opts)
    ff, t_ff = _t(lambda: linveh.simulate("trailer", 6.0, C, method="fast", **kw2))
    fi, t_fi = _t(lambda: linveh.simulate("trailer", 6.0, C, method="ivp", **kw2))
    dr = max(abs(fi.rms()[k] / v - 1) for k, v in ff.rms().items()) * 100
    print(f"trailer rigid 6 mph, friction 30 lb + bump stops, 10 s: fast {t_ff:.3f} s, ivp(defaults) "
          f"{t_fi:.3f} s, ratio {t_fi / t_ff:.1f}x; max RMS difference {dr:.3f} % "
          f"({ff.sim.n_events} mode switches)")


def _accuracy(C, dur):
    import control
    from linveh.models import structure
    from linveh.nonlinear import run, SoilParams
    from linveh.nonlinear.inputs import road_inputs
    from linveh.nonlinear.nlsys import vehicle_nlsys
    st = structure("trailer")
    soil = SoilParams.from_seed("trailer")
    t = np.arange(0, dur + 1e-9, 0.001)
    zr, vr, _ = road_inputs(st, 3.0, t, C, rng=np.random.default_rng(1))
    d = run(st, t, zr, vr, soil=soil, speed_mph=3.0)
    sysn = vehicle_nlsys(st, soil, 3.0)
    U = np.vstack([zr, vr])
    ref, t_ref = _t(lambda: control.input_output_response(
        sysn, t, U, X0=d.states[:, 0], solve_ivp_method="LSODA",
        solve_ivp_kwargs=dict(rtol=1e-8, atol=1e-10)))
    dflt = control.input_output_response(sysn, t, U, X0=d.states[:, 0])
    sel = t >= 0.5
    print(f"accuracy vs LSODA rtol 1e-8 reference (trailer, soil, C = {C:g} ft, {dur:g} s, "
          f"{d.n_events} mode switches, separated {100 * d.separation_fraction[0]:.1f} % of the time; "
          f"reference {t_ref:.1f} s):")
    for i, ch in enumerate(st.outputs):
        rr = ref.outputs[i][sel]
        for name, y in (("fast", d.outputs[ch][sel]), ("ivp-defaults", dflt.outputs[i][sel])):
            e_rms = 100 * (np.sqrt(np.mean(y ** 2)) / np.sqrt(np.mean(rr ** 2)) - 1)
            e_pk = 100 * (np.abs(y).max() / np.abs(rr).max() - 1)
            e_max = np.abs(y - rr).max() / np.sqrt(np.mean(rr ** 2)) * 100
            print(f"  {ch:6s} {name:12s}: RMS {e_rms:+.5f} %, peak {e_pk:+.5f} %, "
                  f"max |error| {e_max:.4f} % of RMS (targets 1 %, 5 %)")


if __name__ == "__main__":
    main()
