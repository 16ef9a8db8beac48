"""Benchmark of linveh.frequency: prints its figures.

    python benchmarks/bench_frequency.py

Figures (targets from the issue):

* model build: ``frequency_model("truck")`` from an empty cache (structure + eigen-decomposition);
* one truck ``predict_rms`` after the model is built (target < 20 ms);
* a sweep of 200 speeds (1–30 mph) in one ``predict_rms`` call (speed bands sharing
  grids, per-lag kernels; target < 0.5 s), next to the per-speed loop (200 one-speed
  calls, each on its own default grid) in the same run: ratio and the largest relative
  RMS difference between the two;
* the same single prediction by a naive loop over frequencies calling
  ``control.frequency_response`` at each one (the baseline), and the speed-up.
"""

from __future__ import annotations

import statistics
import time

import numpy as np


def _best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times), out


def naive_rms(C_ft, speed_mph, f_hz, band_hz=(0.318, 31.8)):
    """Truck RMS by a Python loop over frequencies (control.frequency_response per point)."""
    import control
    from linveh import models
    from linveh.units import IN_PER_FT, mph_to_ft_s
    sys = models.model("truck")
    st = models.structure("truck")
    nt = len(st.tires)
    names = list(st.outputs)
    idx = [list(sys.output_labels).index(n) for n in names]
    v_ft_s = mph_to_ft_s(speed_mph)
    tau = st.tire_x_in / (v_ft_s * IN_PER_FT)
    psd = np.zeros((f_hz.size, len(names)))
    for k, f in enumerate(f_hz):
        w = 2 * np.pi * f
        r = np.asarray(control.frequency_response(sys, [w]).complex)[:, :, 0]
        H = r[idx, :nt] + 1j * w * r[idx, nt:]
        e = np.exp(-1j * w * tau)
        Su = np.outer(e, np.conj(e)) * (st.tire_y_in[:, None] == st.tire_y_in[None, :])
        G = C_ft * v_ft_s / f ** 2 * IN_PER_FT ** 2
        psd[k] = np.real(np.einsum("oi,ij,oj->o", H, Su * G, np.conj(H)))
    return dict(zip(names, np.sqrt(np.trapezoid(psd, f_hz, axis=0))))


def main():
    from linveh import frequency, models
    from linveh.data.seed_values import C_LINEAR
    C = C_LINEAR["hard"]

    t0 = time.perf_counter()
    models.structure("truck")
    t_struct = time.perf_counter() - t0
    frequency._CACHE.clear()
    t0 = time.perf_counter()
    fm = frequency.frequency_model("truck")
    t_build = time.perf_counter() - t0

    best1, med1, r1 = _best(lambda: frequency.predict_rms(C, 3.0, vehicle="truck"), 50)
    speeds = np.linspace(1.0, 30.0, 200)
    bestS, medS, rS = _best(lambda: frequency.predict_rms(C, speeds, vehicle="truck"), 20)

    def loop():
        return [frequency.predict_rms(C, float(v), vehicle="truck") for v in speeds]
    bestL, medL, rL = _best(loop, 3)
    diff = max(abs(rS[ch][k] / rL[k][ch] - 1) for k in range(speeds.size) for ch in rS)

    f = frequency.default_grid(3.0, frequency.SEED_BAND_HZ, float(np.ptp(fm.tire_x_in)))
    t0 = time.perf_counter()
    rn = naive_rms(C, 3.0, f)
    t_naive = time.perf_counter() - t0
    agree = max(abs(rn[ch] / r1[ch] - 1) for ch in r1)

    print("linveh.frequency benchmark (truck, C = %.6f ft)" % C)
    print(f"  models.structure('truck')                 {t_struct * 1e3:8.2f} ms")
    print(f"  frequency_model('truck'), cold cache      {t_build * 1e3:8.2f} ms")
    print(f"  predict_rms, 1 speed (3 mph), {f.size} freqs  best {best1 * 1e3:7.2f} ms, "
          f"median {med1 * 1e3:7.2f} ms   (target < 20 ms)")
    print(f"  predict_rms, 200 speeds 1-30 mph, 1 call  best {bestS:7.3f} s,  "
          f"median {medS:7.3f} s    (target < 0.5 s)")
    print(f"  per-speed loop, 200 one-speed calls       best {bestL:7.3f} s,  "
          f"median {medL:7.3f} s    -> array call x{medL / medS:.1f} faster "
          f"(max RMS difference {diff:.1e})")
    print(f"  naive loop, control.frequency_response    {t_naive:8.3f} s  for 1 speed "
          f"-> speed-up x{t_naive / med1:,.0f} (max RMS difference {agree:.1e})")
    _profile_case()


def _profile_case():
    """predict_rms on the seed's soft left/right traces (their own spectrum): first and cached calls,
    against the simulation on the same traces (the time-domain alternative)."""
    import linveh
    from linveh.terrain import seed_profile
    from linveh.terrain import input_spectrum
    pair = (seed_profile("soft", "left"), seed_profile("soft", "right"))
    input_spectrum._CACHE.clear()
    t0 = time.perf_counter()
    linveh.predict_rms(pair, 3.0, vehicle="truck")
    t_first = time.perf_counter() - t0
    ts = []
    for _ in range(20):
        t0 = time.perf_counter()
        linveh.predict_rms(pair, 3.0, vehicle="truck")
        ts.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    linveh.simulate("truck", 3.0, {"left": pair[0], "right": pair[1]}, duration_s=60.0, discard_s=5.0,
                    lift_off=False)
    t_sim = time.perf_counter() - t0
    print(f"  predict_rms on the soft L/R traces (truck)  first {t_first * 1e3:7.2f} ms (Welch spectra), cached "
          f"best {min(ts) * 1e3:7.2f} ms; simulate on the same traces {t_sim:.2f} s -> x{t_sim / min(ts):,.0f}")


if __name__ == "__main__":
    main()
