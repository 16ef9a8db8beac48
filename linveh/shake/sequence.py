"""Shake-test levels and the seed's laboratory test sequences (Section 5.2).

A *level* fixes what is held constant as the drive frequency changes:

* ``"0.1in"`` – a constant **peak-to-peak displacement** (in) of the shaker,
  with an acceleration ceiling: once ``(d_pp / 2)·ω²`` reaches the ceiling the
  acceleration is held at the ceiling and the displacement falls as 1/ω²;
* ``"0.3g"`` – a constant **peak-to-peak acceleration** (g).

The seed's 1 g ceiling is read as **1 g peak** (2 g peak to peak). Reason: the
seed says the ceiling was chosen because at that level "the trailer was close
to separating from the shake table"; a body resting on a table separates when
the table's *downward* acceleration exceeds 1 g, i.e. when the peak (not the
peak-to-peak) acceleration reaches 1 g. The truck levels (0.1 g and 0.3 g) are
stated "peak to peak" in the seed and are used as such. Change the ceiling with
``ShakeLevel(..., ceiling_g_peak=...)``.

Input names: each vehicle names its shake inputs (``Vehicle.shake_inputs``, mapped to
tires by ``Vehicle.shake_input_tire``; by default its tire names). The seed's shake CSV
uses ``tire`` for the trailer and ``rf, lf, rr, lr`` for the truck, whose tire names are
``fr, fl, rr, rl``. Both spellings are accepted; results carry the CSV spelling.

Sequences: :func:`seed_test_sequence` (the seed's two), :func:`default_test_sequence`
(any vehicle: every input, documented levels and frequencies), :func:`shake_sequence`
(the seed's where the seed has one, else the default).
"""

from __future__ import annotations

import numbers
import re
from dataclasses import dataclass, field

import numpy as np

from linveh._validate import ArgumentError, fmt, in_range
from linveh.units import G_IN_S2
from linveh.vehicles import get_vehicle
from linveh.data.seed_values import SHAKE_TESTS as st
from linveh.models import structure

__all__ = ["ShakeLevel", "parse_level", "ShakeSequence", "seed_test_sequence", "default_test_sequence",
           "shake_sequence", "DEFAULT_LEVELS_G_PP", "DEFAULT_FREQS_HZ",
           "CSV_TO_TIRE", "TIRE_TO_CSV", "tire_name", "csv_input_name"]

#: shake-CSV input name -> linveh tire name of the seed's vehicles (the legacy map used when no
#: vehicle is given; every vehicle's own map is :attr:`linveh.vehicles.Vehicle.shake_input_tire`).
CSV_TO_TIRE = {"tire": "tire", "rf": "fr", "lf": "fl", "rr": "rr", "lr": "rl"}
#: linveh tire name -> shake-CSV input name (legacy map, as :data:`CSV_TO_TIRE`).
TIRE_TO_CSV = {v: k for k, v in CSV_TO_TIRE.items()}


def _input_maps(vehicle):
    """(input -> tire, tire -> input) of a vehicle (None: the legacy seed map)."""
    if vehicle is None:
        return CSV_TO_TIRE, TIRE_TO_CSV
    v = get_vehicle(vehicle)
    to_tire = dict(v.shake_input_tire)
    return to_tire, {t: i for i, t in to_tire.items()}


def tire_name(name: str, vehicle=None) -> str:
    """Shake-CSV or linveh input name -> linveh tire name (truck: ``rf`` -> ``fr``).

    Parameters
    ----------
    name : str
        A shake input (``Vehicle.shake_inputs``) or a tire name (``Vehicle.tires``).
    vehicle : str, path, Vehicle or VehicleStructure, optional
        Whose names (:func:`linveh.vehicles.get_vehicle`); default the seed vehicles' names.
    """
    to_tire, to_csv = _input_maps(vehicle)
    if isinstance(name, str) and name in to_tire:
        return to_tire[name]
    if isinstance(name, str) and name in to_csv:
        return name
    raise ArgumentError(f"input: expected one of {', '.join(sorted(set(to_tire) | set(to_csv)))}, "
                        f"got {fmt(name)}")


def csv_input_name(name: str, vehicle=None) -> str:
    """linveh tire name or shake input -> the shake-CSV spelling (truck: ``fr`` -> ``rf``)."""
    return _input_maps(vehicle)[1][tire_name(name, vehicle)]


@dataclass(frozen=True)
class ShakeLevel:
    """One shake-test level.

    Parameters
    ----------
    kind : {"disp", "accel"}
        ``"disp"``: constant peak-to-peak displacement ``value`` (in) up to the
        acceleration ceiling; ``"accel"``: constant peak-to-peak acceleration
        ``value`` (g).
    value : float
        in (``disp``) or g (``accel``), peak to peak, 1e-6 to 100 (``LEVEL_LIMITS``).
    ceiling_g_peak : float
        ``disp`` only: acceleration ceiling, g **peak**, > 0 (default 1.0, the seed's
        "one g level"; ``inf`` for none).
    label : str
        Text label used in the CSV ``level`` column (default ``"0.1in"`` / ``"0.3g"``).
    """

    kind: str
    value: float
    ceiling_g_peak: float = 1.0
    label: str = ""

    def __post_init__(self):
        if not isinstance(self.kind, str) or self.kind not in ("disp", "accel"):
            raise ArgumentError(f"level: ShakeLevel kind expected 'disp' or 'accel', got {fmt(self.kind)}")
        unit = "in p-p" if self.kind == "disp" else "g p-p"
        object.__setattr__(self, "value", in_range(self.value, "ShakeLevel value", LEVEL_LIMITS, unit))
        c = self.ceiling_g_peak
        if isinstance(c, (bool, str)) or not isinstance(c, numbers.Real) or not c > 0:
            raise ArgumentError(f"ceiling_g_peak: expected a number > 0 g (or inf), got {fmt(c)}")
        if not self.label:
            unit = "in" if self.kind == "disp" else "g"
            object.__setattr__(self, "label", f"{self.value:g}{unit}")

    def amplitude_in(self, f_hz):
        """Displacement amplitude (in, **peak**) of the shaker at ``f_hz`` (Hz), vectorized."""
        w2 = (2 * np.pi * np.asarray(f_hz, float)) ** 2
        if self.kind == "accel":
            return 0.5 * self.value * G_IN_S2 / w2
        a = np.full_like(w2, 0.5 * self.value)
        cap = self.ceiling_g_peak * G_IN_S2 / w2
        return np.minimum(a, cap)

    def accel_g_peak(self, f_hz):
        """Input acceleration amplitude (g, peak) at ``f_hz`` (Hz), vectorized."""
        w2 = (2 * np.pi * np.asarray(f_hz, float)) ** 2
        return self.amplitude_in(f_hz) * w2 / G_IN_S2

    @property
    def size(self) -> float:
        """The level's nominal size (in p-p for ``disp``, g p-p for ``accel``)."""
        return float(self.value)


#: Accepted level sizes: peak-to-peak displacement (in) or acceleration (g).
LEVEL_LIMITS = (1e-6, 100.0)

_LEVEL_RE = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(in|g)\s*(?:pp|p-p)?\s*$", re.ASCII)


def parse_level(level, ceiling_g_peak: float = 1.0) -> ShakeLevel:
    """A :class:`ShakeLevel` from a level or a string.

    Parameters
    ----------
    level : ShakeLevel or str
        ``"0.1in"`` (peak-to-peak displacement, in) or ``"0.3g"`` (peak-to-peak
        acceleration, g); an optional ``pp`` suffix is allowed.
    ceiling_g_peak : float
        Acceleration ceiling (g peak) given to displacement levels parsed from strings.
    """
    if isinstance(level, ShakeLevel):
        return level
    if isinstance(level, str):
        m = _LEVEL_RE.match(level)
        if m:
            kind = "disp" if m.group(2) == "in" else "accel"
            return ShakeLevel(kind, float(m.group(1)), ceiling_g_peak=ceiling_g_peak, label=level.strip())
    raise ArgumentError(f"level: expected a ShakeLevel or a string like '0.1in' (peak-to-peak displacement, in) "
                        f"or '0.3g' (peak-to-peak acceleration, g), got {fmt(level)}")


@dataclass(frozen=True)
class ShakeSequence:
    """A laboratory test sequence: which tires are driven, at which levels and frequencies.

    Attributes
    ----------
    vehicle : str
    inputs : tuple of str
        Driven inputs (shake-CSV names), one at a time.
    levels : tuple of ShakeLevel
    freqs_hz : numpy.ndarray
        Drive frequencies (Hz), the same for every level and input.
    note : str
        Where the sequence comes from.
    """

    vehicle: str
    inputs: tuple
    levels: tuple
    freqs_hz: np.ndarray = field(repr=False)
    note: str = ""

    @property
    def n_points(self) -> int:
        """Number of (input, level, frequency) sine dwells."""
        return len(self.inputs) * len(self.levels) * len(self.freqs_hz)


#: Trailer drive frequencies (Hz), starting at the seed's 0.5 cps. The seed's Figure 9 (the grid of the 90 inputs)
#: is not legible in the OCR text; linveh's choice: 22 frequencies from 0.5 Hz,
#: denser around the body modes (1.5-4 Hz) where friction moves the resonance,
#: up past the wheel mode (8.5 Hz) -> 4 x 22 = 88 dwells ("about 90").
TRAILER_FREQS_HZ = (0.5, 0.7, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.5, 2.8, 3.2, 3.6, 4.0,
                    5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 12.0, 15.0)
#: Truck drive frequencies (Hz): linveh's choice (the seed gives none in the text),
#: body modes 1.4-1.8 Hz and axle modes 7-8.5 Hz covered.
TRUCK_FREQS_HZ = (0.5, 0.7, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.3, 2.6, 3.0, 3.5, 4.0, 5.0,
                  6.0, 7.0, 7.5, 8.0, 9.0, 10.0, 12.0, 15.0)


def _seed_sequences():
    """The seed's Section 5.2 sequences, keyed by the seed vehicle they were run on (seed data)."""
    return {
        "trailer": ShakeSequence(
            "trailer", ("tire",),
            tuple(ShakeLevel("disp", d, st["trailer_ceiling_g"], f"{d:g}in") for d in st["trailer_disp_pp_in"]),
            np.array(TRAILER_FREQS_HZ),
            "Section 5.2 / Figure 9: four p-p displacements, 1 g peak ceiling; "
            "frequency grid chosen by linveh (Figure 9 not legible)"),
        "truck": ShakeSequence(
            "truck", tuple(st["truck_inputs"]),
            tuple(ShakeLevel("accel", a, label=f"{a:g}g") for a in st["truck_accel_pp_g"]),
            np.array(TRUCK_FREQS_HZ),
            "Section 5.2: one wheel at a time (rf, rr), 0.1 g and 0.3 g p-p; frequency grid chosen by linveh"),
    }


def seed_test_sequence(vehicle) -> ShakeSequence:
    """The seed's shake-test sequence (Section 5.2) of one of the seed's vehicles.

    Trailer: one shaker under the tire, constant 0.1, 0.25, 0.5 and 1.2 in
    peak-to-peak displacement from 0.5 Hz upward, held at 1 g peak once that is
    reached. Truck: one wheel at a time (right front ``rf``, right rear ``rr``;
    the other shakers hold still) at 0.1 g and 0.3 g peak to peak.

    Parameters
    ----------
    vehicle : str, path or Vehicle
        A vehicle the seed tested (``"trailer"``, ``"truck"``); any other is refused, named
        (use :func:`shake_sequence` for any vehicle).
    """
    seqs = _seed_sequences()
    name = get_vehicle(vehicle).name if not (isinstance(vehicle, str) and vehicle in seqs) else vehicle
    if name not in seqs:
        raise ArgumentError(f"vehicle: the seed shake-tested {' and '.join(repr(k) for k in seqs)} only, got "
                            f"{fmt(name)}; use linveh.shake.shake_sequence for any vehicle")
    return seqs[name]


#: Levels of :func:`default_test_sequence`: constant peak-to-peak acceleration (g), the seed's truck levels.
DEFAULT_LEVELS_G_PP = (0.1, 0.3)
#: Drive frequencies of :func:`default_test_sequence` (Hz): the truck grid (0.5-15 Hz, dense around the
#: body modes 1-4 Hz and the axle modes 7-9 Hz), extended above 15 Hz when the vehicle's highest
#: undamped mode is above 10 Hz (see :func:`default_test_sequence`).
DEFAULT_FREQS_HZ = TRUCK_FREQS_HZ


def default_test_sequence(vehicle) -> ShakeSequence:
    """A documented shake-test sequence for any vehicle: every shake input, one at a time.

    * inputs: every shake input of the vehicle (``Vehicle.shake_inputs``), one shaker at a
      time, the others held still;
    * levels: constant peak-to-peak acceleration :data:`DEFAULT_LEVELS_G_PP` (0.1 g and 0.3 g,
      the seed's truck levels: a vehicle on its shakers, no table to separate from);
    * frequencies: :data:`DEFAULT_FREQS_HZ` (22 from 0.5 to 15 Hz); when the highest undamped
      mode f_max of the vehicle's default model is above 10 Hz, log-spaced points up to
      1.5·f_max are added (about 10 per octave) so the test passes every mode.

    Parameters
    ----------
    vehicle : str, path, Vehicle or VehicleStructure
    """
    v = get_vehicle(vehicle)
    st = structure(vehicle)
    w2 = np.linalg.eigvals(np.linalg.solve(np.asarray(st.M, float), np.asarray(st.K, float))).real
    f_max = float(np.sqrt(max(w2.max(), 0.0)) / (2 * np.pi))
    f = list(DEFAULT_FREQS_HZ)
    note = "linveh's default sequence: every shake input, 0.1 g and 0.3 g p-p, 0.5-15 Hz"
    if f_max > 10.0:
        hi = 1.5 * f_max
        n = int(np.ceil(10 * np.log2(hi / f[-1])))
        f += [float(x) for x in np.round(np.geomspace(f[-1], hi, n + 1)[1:], 2)]
        note += f", extended to {hi:.3g} Hz (1.5 x the highest mode, {f_max:.3g} Hz)"
    levels = tuple(ShakeLevel("accel", a, label=f"{a:g}g") for a in DEFAULT_LEVELS_G_PP)
    return ShakeSequence(v.name, tuple(v.shake_inputs), levels, np.array(f), note)


def shake_sequence(vehicle) -> ShakeSequence:
    """The shake-test sequence of a vehicle: the seed's for a vehicle the seed tested
    (:func:`seed_test_sequence`), else :func:`default_test_sequence`."""
    name = vehicle if isinstance(vehicle, str) and vehicle in _seed_sequences() else get_vehicle(vehicle).name
    return seed_test_sequence(name) if name in _seed_sequences() else default_test_sequence(vehicle)
