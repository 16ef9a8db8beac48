"""Your own vehicle, end to end: a description file through every analysis of linveh.

The vehicle is ``examples/vehicles/half_car_seat.toml``: a passenger car in the pitch
plane with a driver's seat (body bounce and pitch, seat, front and rear wheels), written
by hand in linveh's vehicle-description format (parameters with units, bounds and
sources; coordinates, bodies, spring-dampers, tires on a track, output channels). No
package code is edited: linveh derives the equations of motion from the file (sympy, on
first use), caches the generated numpy code in the user cache folder (``LINVEH_CACHE_DIR``,
else ``~/.cache/linveh``) and every analysis takes the file where it takes ``"truck"``:

1. the vehicle: channels, tires, the parameters a diagnosis may vary (and what a mistake in
   the file gives: an error naming the file, the entry, the key and the line);
2. its modes (:func:`linveh.models.modal_table`);
3. RMS accelerations on a random road (:func:`linveh.predict_rms`, the rear wheel's input
   delayed by the wheelbase) and the same from a time-domain simulation
   (:func:`linveh.simulate`, spectral random road);
4. a measurement set of it (:func:`linveh.workbench.synthetic.make_set`: a synthetic truth
   with a seat cushion 30 % stiffer than the description says, written to disk with the
   description beside its manifest), loaded back as a user's set;
5. a diagnosis of that set (:func:`linveh.diagnose`): which parameter or effect explains it.

The same description can be built in Python (:class:`linveh.vehicles.VehicleBuilder`), and
the command line takes it too: ``linveh modes --vehicle examples/vehicles/half_car_seat.toml``.
The shipped ``three_axle_truck`` (``linveh/vehicles/data/three_axle_truck.toml``) is a larger
example of the format. Runs in well under a minute; from any folder::

    python examples/any_vehicle.py
"""

import tempfile
import time
from pathlib import Path

import numpy as np

from linveh.frequency import SEED_BAND_HZ, predict_rms
from linveh.io import load_measurements
from linveh.models import modal_table
from linveh.nonlinear.simulate import simulate
from linveh.vehicles import VehicleDescriptionError, get_vehicle
from linveh.workbench.diagnosis import diagnose
from linveh.workbench.synthetic import make_set

CAR = Path(__file__).resolve().parent / "vehicles" / "half_car_seat.toml"
HARD = 1.4e-5          # roughness C (ft) of the seed's hard course
SPEED = 20.0           # mph


def band_rms(out, band=SEED_BAND_HZ):
    """In-band RMS of each channel of a simulation on the (periodic) spectral road."""
    y = np.atleast_2d(np.asarray(out.outputs))
    f = np.fft.rfftfreq(y.shape[1], out.time[1] - out.time[0])
    p = 2 * np.abs(np.fft.rfft(y, axis=1)) ** 2 / y.shape[1] ** 2
    m = (f >= band[0]) & (f <= band[1])
    return {ch: float(np.sqrt(p[i, m].sum())) for i, ch in enumerate(out.output_labels)}


def main():
    # 1. the vehicle, from its description (validated; named errors point into the file)
    t0 = time.perf_counter()
    car = get_vehicle(CAR)
    st = car.structure()                   # first use of a new description: derived and cached
    print(f"{car.name}: {car.description.title}")
    print(f"  loaded and derived in {time.perf_counter() - t0:.2f} s (cached for later runs)")
    print(f"  channels {car.channels} ({', '.join(car.channel_units[c] for c in car.channels)}), "
          f"tires {car.tires} on track(s) {car.tracks}, wheelbase {st.tire_x_in[-1]:.0f} in")
    print(f"  a diagnosis may vary: {', '.join(car.identifiable)}")
    print(f"  static tire loads {np.round(st.static_tire_load_lb, 1)} lb "
          f"(sum {np.sum(st.static_tire_load_lb):.1f} lb)")

    # ... and a mistake in a copy of the file: the rear tire on a track the file does not have
    with tempfile.TemporaryDirectory() as tmp:
        bad = Path(tmp) / "my_car.toml"
        text = CAR.read_text(encoding="utf-8")
        rear_tire = 'name = "rear"\nbody = "rear_wheels"\ntrack = "center"'
        assert text.count(rear_tire) == 1
        bad.write_text(text.replace(rear_tire, rear_tire.replace("center", "centre")), encoding="utf-8")
        try:
            get_vehicle(bad)
        except VehicleDescriptionError as err:
            print(f"  a misspelled track in a copy: {err}")
        else:
            raise SystemExit("expected a VehicleDescriptionError for the misspelled track")

    # 2. modes
    print("\nmodes")
    print(modal_table(car).table())

    # 3. frequency domain against the time domain on the same road statistics
    pred = predict_rms(HARD, SPEED, car)
    out = simulate(CAR, SPEED, HARD, seed=1, generator="spectral", duration_s=65.0)
    sim = band_rms(out)
    print(f"\nRMS at {SPEED:g} mph on C = {HARD:g} ft, {SEED_BAND_HZ[0]}-{SEED_BAND_HZ[1]} Hz "
          f"(tire separation {max(out.separation_fraction.values()):.0%} of the time):")
    for ch in car.channels:
        print(f"  {ch:<7} predict_rms {pred[ch]:.4f} {car.channel_units[ch]:<8} simulate {sim[ch]:.4f}  "
              f"ratio {sim[ch] / pred[ch]:.4f}")

    # 4. a measurement set of the car: its manifest names the description (copied beside it)
    true_k_seat = 1.3 * car.default_params()["k_seat"].value
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "my_car_set"
        make_set(CAR, true_params={"k_seat": true_k_seat}, noise=0.02, seed=3, duration_s=200.0,
                 runs=[{"kind": "ride", "surface": "hard", "speed_mph": 10.0},
                       {"kind": "psd", "surface": "hard", "speed_mph": 20.0}], path=folder)
        ms = load_measurements(folder)
        print(f"\nmeasurement set {folder.name}: vehicle {ms.vehicle.name!r}, files "
              f"{sorted(p.name for p in folder.iterdir())}")

        # 5. the diagnosis: its parameter hypotheses come from the description's `identify = true`
        t0 = time.perf_counter()
        d = diagnose(ms, progress=False)
        print(f"diagnosed in {time.perf_counter() - t0:.1f} s: selected {d.selected}, verdict {d.verdict!r}")
        fitted = d.final_params()
        if "parameter:k_seat" in fitted:
            print(f"  seat cushion stiffness fitted {fitted['parameter:k_seat']:.1f} lb/in, "
                  f"truth {true_k_seat:.1f} lb/in (the description says "
                  f"{car.default_params()['k_seat'].value:.0f})")
        print()
        print(d.report().split("\n\n")[1])


if __name__ == "__main__":
    main()
