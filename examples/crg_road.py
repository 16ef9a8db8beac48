"""A real road in: the Belgian block of an OpenCRG survey, its tracks, IRI, ISO 8608, and the truck on it.

1. ``linveh.terrain.belgian_block()`` reads the OpenCRG file shipped with linveh (a photogrammetric
   survey of the Belgian-block section of the Stuttgart-Untertürkheim test track, 10 m × 3.4 m on a
   curved reference line, 1 cm grid); ``road.profile(v)`` is the track at lateral offset v (m, left
   positive) as a linveh Profile, ``road.profiles("truck")`` the truck's two tracks (±31 in).
2. Per track: IRI (ASTM E1926, of the periodic extension: the record is shorter than the IRI's 11 m)
   and the ISO 8608 fit (Gd(n0), waviness, class, interval).
3. The truck's ``predict_rms`` on its two tracks (their own spectra and measured coherence) against
   ``simulate`` on the same tracks. A 10 m record is not a random road: the simulation runs on its
   periodic extension (the record repeated, end-to-end line removed), whose input is a line spectrum at
   multiples of V/10 m; the prediction treats the record's Welch spectrum (one Hann segment of 10 m,
   lowest resolved wavenumber 0.1 cycle/m, continued as Ω⁻² below) as the spectrum of a stationary road.
   The second column is ``linveh.periodic.periodic_rms``, the exact linear response to the periodic
   input (its Fourier lines through the vehicle's transfer functions): simulation / periodic-exact
   checks the simulation and the tracks,
   prediction / periodic-exact shows what treating 10 m as a random road costs at each speed.

Run: ``python examples/crg_road.py [OUTDIR]`` (default ``out/crg_road``; writes ``crg_road.png``; about 20 s).
"""
import sys
from pathlib import Path

import matplotlib
import numpy as np
import scipy.signal

from linveh.frequency import predict_rms
from linveh.nonlinear import simulate
from linveh.periodic import periodic_rms
from linveh.terrain import belgian_block, iri, iso8608_fit
from linveh.units import mph_to_ft_s

BAND_HZ = (0.318, 31.8)          # the seed's band of predict_rms (2-200 rad/s)
SPEEDS_MPH = (2.0, 5.0, 10.0)
DURATION_S, DISCARD_S = 60.0, 5.0


def in_band_rms(x, dt_s, band=BAND_HZ):
    """RMS of ``x`` between the band's edges (Hann periodogram of the whole record)."""
    f, p = scipy.signal.periodogram(x, fs=1.0 / dt_s, window="hann", detrend="constant")
    m = (f >= band[0]) & (f <= band[1])
    return float(np.sqrt(np.sum(p[m]) * (f[1] - f[0])))


def main(outdir="out/crg_road"):
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    road = belgian_block()
    print(road)
    print(f"  reference line: heading {road.phi_rad[0]:.4f} to {road.phi_rad[-1]:.4f} rad over {road.length_m:.4g} m "
          f"(mean curvature {road.mean_curvature_per_m:.4f} 1/m, radius {1 / abs(road.mean_curvature_per_m):.1f} m "
          f"to the right); NaN cells {int(np.isnan(road.z_m).sum())} (right border)")

    # 2. the tracks: IRI and ISO 8608
    offsets = (-0.79, 0.0, 0.79)
    tracks = {v: road.profile(v) for v in offsets}
    fits = {v: iso8608_fit(p) for v, p in tracks.items()}
    print("\ntrack v (m)  length (m)  detrended RMS (mm)  IRI (m/km)  ISO 8608 class  Gd(n0) w=2 (1e-6 m^3) "
          "[95 %]          w free [95 %]")
    for v, p in tracks.items():
        z = p.z_ft * 0.3048
        x = p.x_ft * 0.3048
        rms = np.std(z - np.polyval(np.polyfit(x, z, 1), x)) * 1000
        f = fits[v]
        print(f"  {v:+.2f}      {p.length_ft * 0.3048:6.3f}       {rms:6.1f}           {iri(p, periodic=True).m_km:6.1f}"
              f"        {f.iso_class} ({'-'.join(dict.fromkeys(f.class_range))})"
              f"      {f.Gd_n0_m3 * 1e6:7.0f} [{f.Gd_n0_interval_m3[0] * 1e6:.0f}, {f.Gd_n0_interval_m3[1] * 1e6:.0f}]"
              f"   {f.w:.2f} [{f.w_interval[0]:.2f}, {f.w_interval[1]:.2f}]")
    f0 = fits[0.0]
    print(f"  band fitted {f0.band_cyc_m[0]:.3g}-{f0.band_cyc_m[1]:.3g} cycle/m: n0 = 0.1 cycle/m is below what 10 m "
          "resolves, Gd(n0) extrapolates the fit; IRI of the periodic extension (last period)")

    # 3. the truck on its two tracks: prediction vs simulation
    pair = road.profiles("truck")
    print(f"\ntruck tracks: {pair[0].lane} v = +0.7874 m, {pair[1].lane} v = -0.7874 m (tire y = ±31 in); "
          f"in-band RMS {BAND_HZ[0]}-{BAND_HZ[1]} Hz")
    print("  speed  channel  predict_rms  periodic-exact  sim linear  sim lift-off  | pred/exact  sim/exact  "
          "sim/pred  sim lift-off/pred")
    for mph in SPEEDS_MPH:
        pred = predict_rms(pair, mph, vehicle="truck", band_hz=BAND_HZ)
        exact = periodic_rms(pair, mph, vehicle="truck", band_hz=BAND_HZ)
        reps = int((mph_to_ft_s(mph) * DURATION_S + 10.0) // pair[0].length_ft) + 2
        rep = road.profiles("truck", repeat=reps)
        sims = {}
        for lo in (False, True):
            r = simulate("truck", mph, list(rep), duration_s=DURATION_S, discard_s=DISCARD_S, lift_off=lo)
            dt = float(r.time[1] - r.time[0])
            y = np.atleast_2d(np.asarray(r.outputs))
            sims[lo] = {ch: in_band_rms(y[i], dt) for i, ch in enumerate(r.output_labels) if ch in pred}
            if lo:
                sep = max(r.separation_fraction.values())
        for ch in pred:
            print(f"  {mph:4.0f}   {ch:7s}  {pred[ch]:10.4f}  {exact[ch]:13.4f}  {sims[False][ch]:10.4f}  "
                  f"{sims[True][ch]:11.4f}  |  {pred[ch] / exact[ch]:8.3f}  {sims[False][ch] / exact[ch]:8.3f}  "
                  f"{sims[False][ch] / pred[ch]:8.3f}  {sims[True][ch] / pred[ch]:8.3f}")
        print(f"         (lines every {mph_to_ft_s(mph) * 0.3048 / (pair[0].length_ft * 0.3048):.3f} Hz; "
              f"a tire off the ground up to {sep:.1%} of the time with lift-off)")

    # 4. one figure: the surface, the tracks and their spectra
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 1, figsize=(9, 10.5), gridspec_kw=dict(height_ratios=[1.1, 1, 1.3]))
    road.plot(offsets_m=offsets, ax=axes[0])
    axes[0].set_title("Belgian block (OpenCRG, 1 cm grid): elevation; dashed: tracks at v = -0.79, 0, +0.79 m")
    for v, p in tracks.items():
        axes[1].plot(p.x_ft * 0.3048 - 730.0, p.z_ft * 304.8, lw=0.7, label=f"v = {v:+.2f} m")
    axes[1].set_xlabel("distance along the track from u = 730 m (m; mean arc length of each track)")
    axes[1].set_ylabel("z (mm)")
    axes[1].legend(fontsize=8)
    axes[1].set_title("the tracks (raw heights)")
    ax = axes[2]
    for i, (v, f) in enumerate(fits.items()):
        ax.loglog(f.n_cyc_m, f.psd_m3, lw=0.6, color=f"C{i}", alpha=0.6)
        ax.loglog(f.band_centres_cyc_m, f.band_psd_m3, "o", ms=3, color=f"C{i}",
                  label=f"v = {v:+.2f} m: class {f.iso_class}, Gd(n0) = {f.Gd_n0_m3 * 1e6:.0f}e-6 m³ (w = 2), "
                        f"free w = {f.w:.2f}")
        nn = np.geomspace(*f.band_cyc_m, 20)
        ax.loglog(nn, f.Gd_n0_m3 * (nn / 0.1) ** -2.0, color=f"C{i}", ls="--", lw=0.8)
    from linveh.terrain.iso8608 import CLASSES
    nn = np.array([0.1, 50.0])
    for c, (lo, _, hi) in CLASSES.items():
        if np.isfinite(hi) and c in "CDEFG":
            ax.loglog(nn, hi * (nn / 0.1) ** -2.0, color="0.8", lw=0.6, zorder=0)
            ax.text(0.105, hi * 0.55, f"{c}|{chr(ord(c) + 1)}", fontsize=7, color="0.5")
    ax.axvspan(*f0.band_cyc_m, color="0.5", alpha=0.07)
    ax.set_xlabel("spatial frequency n (cycle/m)")
    ax.set_ylabel("Gd(n) (m³)")
    ax.set_title("their spectra: Welch (one 10 m Hann segment), 1/3-octave means, ISO 8608 fit (band shaded), "
                 "class limits", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    png = out / "crg_road.png"
    fig.savefig(png, dpi=90)
    print(f"\nwrote {png}")


if __name__ == "__main__":
    main(*sys.argv[1:])
