"""From a test-drive recording (ASAM MDF 4) on an OpenCRG road to a diagnosis.

1. The road: the shipped OpenCRG survey of the Stuttgart-Untertürkheim Belgian block
   (:func:`linveh.terrain.belgian_block`, 10 m; Apache-2.0, see ``linveh/data/opencrg/NOTICE``),
   tiled 12 times (periodic extension, :meth:`RoadSurface.profile` ``repeat``) into a 120 m course
   and written as an OpenCRG file (:func:`linveh.terrain.write_crg`), its tracks at -0.79, 0 and
   +0.79 m.
2. A "test drive" is made with the truth generator (:mod:`linveh.workbench.synthetic`, time domain):
   the seed's trailer, whose tire has a hidden 8 in footprint (tire envelopment), drives the course's
   centre track at 3 and 6 mph, stopping in between. The DAQ file is written as a DAQ would: an MDF 4
   file with its own channel names, SI units, the body accelerometer 60 in ahead of the c.g. and z
   down (SAE J670), pitch in deg/s², speed in km/h.
3. A mapping (TOML) says which channel is which, and on which road; ``linveh.io.import_recording``
   (the CLI's ``linveh import drive.mf4 --map map.toml --into set``) finds the constant-speed runs
   from the speed channel and writes the measurement set with the file's SHA-256 and the mapping.
4. ``linveh.diagnose`` reads the set and names the footprint.

Run: ``python examples/import_recording.py [OUT]`` (default ``out/import_recording``; the files go to OUT/).
"""
import sys
import time
from pathlib import Path

import numpy as np

import linveh
from linveh import terrain
from linveh.io import import_recording
from linveh.units import G_IN_S2
from linveh.workbench.synthetic import make_set

X_SENSOR_IN = 60.0            # the body accelerometer, ahead of the c.g.
G_M_S2 = G_IN_S2 * 0.0254     # linveh's g (386.09 in/s^2) in m/s^2

MAPPING = """\
vehicle = "trailer"

[channels.bounce]                  # the trailer's bounce, from the body accelerometer
source = "AccZ_body_front"
unit = "m/s^2"
axis = "SAE J670"                  # stored z down
position_in = [60.0, 0.0]          # 60 in ahead of the c.g.

[channels.pitch]
source = "PitchAcc_body"
unit = "deg/s^2"
axis = "ISO 8855"

[channels.wheel]
source = "AccZ_axle"
unit = "m/s^2"
axis = "ISO 8855"

[surfaces.course]                  # the road the drive was made on (OpenCRG)
crg = "belgian_block_x12.crg"
crg_offset_m = 0.0                 # the trailer's centreline on the file's reference line

[speed]                            # constant-speed runs: speed within 0.2 mph for 20 s or more
source = "v_vehicle"
unit = "km/h"
tolerance_mph = 0.2
min_duration_s = 20.0
"""


def drive(out: Path, road):
    """Write the recording (MDF 4) of a drive over ``road``: 3 mph, stop, 6 mph."""
    from asammdf import MDF, Signal
    runs = [{"kind": "ride", "surface": "course", "speed_mph": 3.0, "duration_s": 40.0},
            {"kind": "ride", "surface": "course", "speed_mph": 6.0, "duration_s": 25.0}]
    truth = make_set("trailer", "tire_envelopment", {"length_in": 8.0}, runs=runs,
                     surfaces={"course": {"profile": road}}, seed=20)
    parts = {"bounce": [], "pitch": [], "wheel": [], "speed": []}
    stop = 500                                            # 5 s standing between the runs
    for r in truth.runs:
        n = r.data.t_s.size
        for c in ("bounce", "pitch", "wheel"):
            parts[c] += [r.data.channels[c], np.zeros(stop)]
        parts["speed"] += [np.full(n, r.speed_mph), np.zeros(stop)]
    x = {c: np.concatenate(p) for c, p in parts.items()}
    t = np.arange(x["bounce"].size) / 100.0
    mdf = MDF(version="4.10")
    mdf.append([Signal(-x["bounce"] * (1 - X_SENSOR_IN / 180.0) * G_M_S2, t, name="AccZ_body_front", unit="m/s^2"),
                Signal(np.degrees(x["pitch"]), t, name="PitchAcc_body", unit="deg/s^2"),
                Signal(x["wheel"] * G_M_S2, t, name="AccZ_axle", unit="m/s^2"),
                Signal(x["speed"] * 1.609344, t, name="v_vehicle", unit="km/h")])
    path = out / "drive.mf4"
    mdf.save(str(path), overwrite=True)
    mdf.close()
    return path


def main(out="out/import_recording"):
    t_start = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    bb = terrain.belgian_block()                          # 10 m x 3.4 m, 1 cm grid
    offsets = (-0.79, 0.0, 0.79)
    tracks = [bb.profile(v, along="reference", repeat=12) for v in offsets]   # 120 m, on one grid
    terrain.write_crg(tracks, out / "belgian_block_x12.crg", v_m=offsets, overwrite=True,
                      comments=["belgian_block.crg (OpenCRG, Apache-2.0) tracks tiled 12 times by linveh"])
    road = terrain.read_crg(out / "belgian_block_x12.crg").profiles("trailer")   # the track the trailer sees
    rec = drive(out, road)
    (out / "map.toml").write_text(MAPPING)
    t0 = time.perf_counter()
    print(f"recording {rec} written ({rec.stat().st_size} bytes, {t0 - t_start:.1f} s)")
    ms = import_recording(rec, out / "map.toml", out / "set", force=False)
    t1 = time.perf_counter()
    prov = ms.provenance
    print(f"imported into {out / 'set'} in {t1 - t0:.1f} s: {prov['source']['format']}, "
          f"SHA-256 {prov['source']['sha256'][:16]}...")
    for w in prov["windows"]:
        print(f"  run {w['id']}: {w['start_s']:.2f}-{w['end_s']:.2f} s, {w['speed_mph']:.3g} mph on {w['surface']}")
    d = linveh.diagnose(ms, progress=False)
    t2 = time.perf_counter()
    print(d.report())
    print(f"diagnosis {t2 - t1:.1f} s; recording to diagnosis {t2 - t0:.1f} s, in all {t2 - t_start:.1f} s")
    return d


if __name__ == "__main__":
    main(*sys.argv[1:2])
