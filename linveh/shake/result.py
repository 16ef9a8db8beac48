"""Shake-test results and the shake CSV format.

The shake CSV (the workbench's format; linveh reads and writes exactly this) has
the columns ``level,input,freq_hz,input_disp_pp_in,channel,gain`` and optionally
``phase_deg``:

* ``level`` – text label of the test level (e.g. ``0.1in``, ``0.3g``);
* ``input`` – a shake input of the vehicle (``Vehicle.shake_inputs``: ``tire`` for the
  trailer, one of ``rf, lf, rr, lr`` for the truck; by default its tire names);
* ``freq_hz`` – drive frequency, Hz (> 0);
* ``input_disp_pp_in`` – displacement actually applied at that point, in peak to peak (> 0);
* ``channel`` – a channel of the vehicle (``Vehicle.channels``: ``bounce``, ``pitch``,
  ``roll`` or ``wheel`` for the seed's);
* ``gain`` – output acceleration amplitude (g for bounce/wheel, rad/s² for
  pitch/roll) over input acceleration amplitude (g); > 0;
* ``phase_deg`` – phase of the output acceleration relative to the input
  acceleration, degrees (optional; empty cells allowed, read as NaN).

Extra columns are an error (nothing is silently dropped). The file is read by
linveh's one strict CSV reader (:mod:`linveh.csvread`: UTF-8 with or without
BOM, size limits, strict numbers, blank lines refused); values must lie within
the ranges of :data:`linveh.limits.LIMITS` and a (level, input, freq_hz,
channel) must not repeat (:func:`read_shake_csv`).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from linveh.channels import GAIN_UNITS, SEED_CHANNELS
from linveh.csvread import MeasurementError, read_table
from linveh.limits import LIMITS
from linveh.shake.diagnostics import diagnose_amplitude
from linveh.shake.figure import shake_figure
from linveh.shake.sequence import parse_level

__all__ = ["ShakeResult", "read_shake_csv", "CSV_COLUMNS", "CHANNELS", "INPUTS", "CHANNEL_UNITS"]

CSV_COLUMNS = ("level", "input", "freq_hz", "input_disp_pp_in", "channel", "gain")
OPTIONAL_COLUMNS = ("phase_deg",)
CHANNELS = SEED_CHANNELS
INPUTS = ("tire", "rf", "lf", "rr", "lr")
#: Gain unit of each channel (output per input g; the table is :data:`linveh.channels.GAIN_UNITS`).
CHANNEL_UNITS = GAIN_UNITS


@dataclass
class ShakeResult:
    """Sine-test gains, one row per (level, input, frequency, channel).

    Attributes
    ----------
    level, input, channel : numpy.ndarray of str
    freq_hz : numpy.ndarray
        Drive frequency, Hz.
    input_disp_pp_in : numpy.ndarray
        Applied displacement, in peak to peak.
    gain : numpy.ndarray
        Output acceleration amplitude / input acceleration amplitude
        (g/g for bounce and wheel, (rad/s²)/g for pitch and roll).
    phase_deg : numpy.ndarray
        Phase of output relative to input acceleration, degrees (NaN if unknown).
    level_order : tuple of str
        Level labels in increasing amplitude (see :meth:`levels`).
    meta : dict
        Free information (vehicle, model description, method, timings).
    """

    level: np.ndarray
    input: np.ndarray
    freq_hz: np.ndarray
    input_disp_pp_in: np.ndarray
    channel: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    level_order: tuple = ()
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        n = len(self.gain)
        for name in ("level", "input", "channel"):
            setattr(self, name, np.asarray(getattr(self, name), dtype=object))
        for name in ("freq_hz", "input_disp_pp_in", "gain", "phase_deg"):
            setattr(self, name, np.asarray(getattr(self, name), dtype=float))
        for name in ("level", "input", "freq_hz", "input_disp_pp_in", "channel", "phase_deg"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"ShakeResult: column {name} has {len(getattr(self, name))} rows, gain has {n}")
        if not self.level_order:
            self.level_order = tuple(self._order_levels())

    # ------------------------------------------------------------------ access
    def __len__(self):
        return len(self.gain)

    def _order_levels(self):
        """Levels by increasing amplitude: parsed label size when every label of one
        kind parses (``0.1in`` < ``0.25in``, ``0.1g`` < ``0.3g``), else by the median
        applied displacement."""
        labels = list(dict.fromkeys(self.level.tolist()))
        try:
            parsed = [parse_level(lab) for lab in labels]
            if len({p.kind for p in parsed}) == 1:
                return [lab for _, lab in sorted(zip([p.size for p in parsed], labels))]
        except ValueError:
            pass
        med = [float(np.median(self.input_disp_pp_in[self.level == lab])) for lab in labels]
        return [lab for _, lab in sorted(zip(med, labels))]

    def levels(self):
        """Level labels, increasing amplitude."""
        return list(self.level_order)

    def inputs(self):
        """Driven inputs present (CSV names), in order of appearance."""
        return list(dict.fromkeys(self.input.tolist()))

    def channels(self):
        """Channels present: the seed's in the order bounce, pitch, roll, wheel, then any other
        (a vehicle's own channels) in order of appearance."""
        present = list(dict.fromkeys(self.channel.tolist()))
        return [c for c in CHANNELS if c in present] + [c for c in present if c not in CHANNELS]

    def select(self, level=None, input=None, channel=None) -> "ShakeResult":
        """Rows matching the given level / input / channel (None = any), sorted by level (increasing
        amplitude), input, channel, then frequency."""
        m = np.ones(len(self), bool)
        for col, val in (("level", level), ("input", input), ("channel", channel)):
            if val is not None:
                m &= getattr(self, col) == val
        idx = np.nonzero(m)[0]
        lo = {l: i for i, l in enumerate(self.level_order)}
        io = {i: k for k, i in enumerate(self.inputs())}
        co = {c: k for k, c in enumerate(self.channels())}
        idx = np.array(sorted(idx, key=lambda i: (lo.get(self.level[i], len(lo)), io[self.input[i]],
                                                  co[self.channel[i]], self.freq_hz[i])), dtype=int)
        return self._take(idx)

    def _take(self, idx):
        return ShakeResult(self.level[idx], self.input[idx], self.freq_hz[idx], self.input_disp_pp_in[idx],
                           self.channel[idx], self.gain[idx], self.phase_deg[idx],
                           level_order=tuple(l for l in self.level_order if l in set(self.level[idx].tolist())),
                           meta=dict(self.meta))

    @staticmethod
    def concat(results) -> "ShakeResult":
        """Join several results (level order kept from the first that has each level)."""
        results = list(results)
        if not results:
            raise ValueError("results: expected at least one ShakeResult")
        cols = {c: np.concatenate([getattr(r, c) for r in results])
                for c in ("level", "input", "freq_hz", "input_disp_pp_in", "channel", "gain", "phase_deg")}
        order = []
        for r in results:
            order += [l for l in r.level_order if l not in order]
        return ShakeResult(**cols, level_order=tuple(order), meta=dict(results[0].meta))

    # --------------------------------------------------------------------- CSV
    def to_csv(self, path, overwrite: bool = False) -> Path:
        """Write the shake CSV (columns :data:`CSV_COLUMNS` + ``phase_deg``).

        Parameters
        ----------
        path : str or Path
        overwrite : bool
            Refuse (``FileExistsError``) to replace an existing file unless True.
        """
        path = Path(path)
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path}: exists; pass overwrite=True to replace it")
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(CSV_COLUMNS) + ["phase_deg"])
            for i in range(len(self)):
                ph = self.phase_deg[i]
                w.writerow([self.level[i], self.input[i], repr(float(self.freq_hz[i])),
                            repr(float(self.input_disp_pp_in[i])), self.channel[i],
                            repr(float(self.gain[i])), "" if np.isnan(ph) else repr(float(ph))])
        return path

    @classmethod
    def from_csv(cls, path) -> "ShakeResult":
        """Read a shake CSV strictly (see :func:`read_shake_csv`); errors name the file, the row
        (1 = header) and the column."""
        return read_shake_csv(path)

    # ---------------------------------------------------------------- helpers
    def plot(self, model=None, **kw):
        """Plot these points (against ``model`` curves if given); see :func:`linveh.shake.figure.shake_figure`
        (:func:`linveh.shake.plot_shake` without reading a path)."""
        return shake_figure(self, model=model, **kw)

    def diagnose(self, vehicle, **kw):
        """Amplitude diagnostics; see :func:`linveh.shake.diagnose_amplitude`."""
        return diagnose_amplitude(self, vehicle, **kw)

    def __repr__(self):
        return (f"ShakeResult({len(self)} rows, levels={self.levels()}, inputs={self.inputs()}, "
                f"channels={self.channels()})")


def read_shake_csv(path, label=None, vehicle=None, inputs=INPUTS, channels=CHANNELS, follow_links=True):
    """Read a shake CSV with the one strict reader of linveh (:func:`linveh.csvread.read_table`).

    Parameters
    ----------
    path : str or Path
        The CSV file.
    label : str, optional
        File name used in messages (default ``str(path)``).
    vehicle : str, optional
        Vehicle named in messages about inputs and channels.
    inputs, channels : sequence of str
        Accepted ``input`` and ``channel`` values (default: every vehicle's).
    follow_links : bool
        See :func:`linveh.csvread.read_bytes`.

    Returns
    -------
    ShakeResult

    Raises
    ------
    linveh.io.MeasurementError
        A ``ValueError`` naming file, row (1 = header) and column: encoding, size,
        header, ragged or blank rows, bad or out-of-range numbers (ranges of
        :data:`linveh.limits.LIMITS`: ``freq_hz``, ``input_disp_pp_in``,
        ``gain``, ``phase_deg``), unknown input or channel, a repeated
        (level, input, freq_hz, channel) row.
    """
    name = label or str(path)
    of = f" of the {vehicle}" if vehicle else ""
    limits = {"freq_hz": LIMITS["shake_freq_hz"], "input_disp_pp_in": LIMITS["input_disp_pp_in"],
              "gain": LIMITS["gain"], "phase_deg": LIMITS["phase_deg"]}
    _, d, _ = read_table(path, required=CSV_COLUMNS, optional=OPTIONAL_COLUMNS,
                         numeric=("freq_hz", "input_disp_pp_in", "gain", "phase_deg"),
                         positive=("freq_hz", "input_disp_pp_in", "gain"), blank_ok=("phase_deg",),
                         label=name, limits=limits, follow_links=follow_links,
                         choices={"input": (tuple(inputs), f"an input{of}"),
                                  "channel": (tuple(channels), f"a channel{of}")},
                         unique=("level", "input", "freq_hz", "channel"))
    inp = set(d["input"])
    if tuple(inputs) == INPUTS and "tire" in inp and len(inp) > 1:     # the seed's names of both vehicles
        raise MeasurementError(f"mixes the trailer input 'tire' with truck inputs {sorted(inp - {'tire'})}",
                               name, None, "input")
    n = len(d["gain"])
    phase = d["phase_deg"] if "phase_deg" in d else np.full(n, np.nan)
    try:
        return ShakeResult(np.array(d["level"], object), np.array(d["input"], object), d["freq_hz"],
                           d["input_disp_pp_in"], np.array(d["channel"], object), d["gain"], phase,
                           meta={"source": str(path)})
    except ValueError as exc:
        raise MeasurementError(str(exc), name) from None
