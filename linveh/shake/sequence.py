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

Input names: the shake CSV uses ``tire`` for the trailer and ``rf, lf, rr, lr``
for the truck; linveh's tire names are ``fr, fl, rr, rl``. Both spellings are
accepted; results carry the CSV spelling.
"""

from __future__ import annotations

import numbers
import re
from dataclasses import dataclass, field

import numpy as np

from linveh._validate import ArgumentError, fmt, in_range
from linveh.units import G_IN_S2

__all__ = ["ShakeLevel", "parse_level", "ShakeSequence", "seed_test_sequence",
           "CSV_TO_TIRE", "TIRE_TO_CSV", "tire_name", "csv_input_name"]

#: shake-CSV input name -> linveh tire name.
CSV_TO_TIRE = {"tire": "tire", "rf": "fr", "lf": "fl", "rr": "rr", "lr": "rl"}
#: linveh tire name -> shake-CSV input name.
TIRE_TO_CSV = {v: k for k, v in CSV_TO_TIRE.items()}


def tire_name(name: str) -> str:
    """Shake-CSV or linveh input name -> linveh tire name (``rf`` -> ``fr``)."""
    if isinstance(name, str) and name in CSV_TO_TIRE:
        return CSV_TO_TIRE[name]
    if isinstance(name, str) and name in TIRE_TO_CSV:
        return name
    raise ArgumentError(f"input: expected one of {', '.join(sorted(set(CSV_TO_TIRE) | set(TIRE_TO_CSV)))}, "
                        f"got {fmt(name)}")


def csv_input_name(name: str) -> str:
    """linveh tire name or CSV name -> the shake-CSV spelling (``fr`` -> ``rf``)."""
    return TIRE_TO_CSV[tire_name(name)]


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


def seed_test_sequence(vehicle: str) -> ShakeSequence:
    """The seed's shake-test sequence (Section 5.2) for ``"trailer"`` or ``"truck"``.

    Trailer: one shaker under the tire, constant 0.1, 0.25, 0.5 and 1.2 in
    peak-to-peak displacement from 0.5 Hz upward, held at 1 g peak once that is
    reached. Truck: one wheel at a time (right front ``rf``, right rear ``rr``;
    the other shakers hold still) at 0.1 g and 0.3 g peak to peak.
    """
    from linveh.data.seed_values import SHAKE_TESTS as st
    if vehicle == "trailer":
        levels = tuple(ShakeLevel("disp", d, st["trailer_ceiling_g"], f"{d:g}in") for d in st["trailer_disp_pp_in"])
        return ShakeSequence("trailer", ("tire",), levels, np.array(TRAILER_FREQS_HZ),
                             "Section 5.2 / Figure 9: four p-p displacements, 1 g peak ceiling; "
                             "frequency grid chosen by linveh (Figure 9 not legible)")
    if vehicle == "truck":
        levels = tuple(ShakeLevel("accel", a, label=f"{a:g}g") for a in st["truck_accel_pp_g"])
        return ShakeSequence("truck", tuple(st["truck_inputs"]), levels, np.array(TRUCK_FREQS_HZ),
                             "Section 5.2: one wheel at a time (rf, rr), 0.1 g and 0.3 g p-p; "
                             "frequency grid chosen by linveh")
    raise ArgumentError(f"vehicle: expected 'trailer' or 'truck' (the seed's shake tests), got {vehicle!r}")
