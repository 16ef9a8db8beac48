"""Compare a measurement set with a model: band errors, the overall discrepancy, where it fails.

:func:`compare` evaluates a model (any object with the three methods of the
workbench contract: ``predict_psd(surface, speed_mph, f_hz, processing=None)``,
``predict_rms(surface, speed_mph, band_hz=...)`` and ``shake_gains(rows)``,
e.g. :class:`linveh.workbench.VehicleModel`) on every run of a
:class:`linveh.io.MeasurementSet` and returns a :class:`Comparison`.

Cells (the unit of error)
-------------------------
* **ride** run, per channel and 1/3-octave band b: the measured series becomes a
  Welch PSD (:func:`linveh.stats.welch_psd`, Hamming window, 50 % overlap, mean
  removed per segment). Segment length: the largest power of two not exceeding
  half the record (at least 2 segments, 3 with the overlap; 100 s at 100 Hz gives
  4096 samples = 41 s, Δf = 0.024 Hz, 4 bins across the lowest band). The
  prediction is evaluated on the same frequency grid. The Welch estimate's
  expectation is the true PSD convolved with the window's spectral kernel (main
  lobe ±2Δf = ±0.05 Hz, side lobes below −43 dB); band powers of 1/3-octave
  bands (width ≥ 0.09 Hz) are insensitive to it, so the prediction is not
  convolved (documented approximation). The band power P_b = ∫_b PSD df
  (trapezoid on the grid, the PSD linearly interpolated at the band edges, as
  :func:`linveh.stats.band_rms`) of each, and
  ``e = 10·log10(P_b,measured / P_b,predicted)`` dB.
  Effects of the model that describe the measurement chain (``process_psd``
  hooks, e.g. constant-Q analysis) are applied to the measured ride PSD as well
  (like with like; see :func:`_chain_processing`).
* **measurement noise floor** (ride and psd runs): a white floor per channel, the
  smallest mean of measured − predicted PSD over four equal parts of the
  frequencies above the analysis bands (from the top band edge, 35.5 Hz, to 0.75 ×
  the grid's last frequency, below an anti-alias roll-off; at least 16 grid
  points, otherwise no floor), clipped at zero, is added to the prediction: a record holds its sensor and recorder noise,
  which no vehicle effect describes, and which otherwise dominates the top bands
  where the response is small (a trace's own band limit, a short tire footprint).
  It is a nuisance fitted in closed form for every model compared (``noise_floor=False``
  turns it off), reported per channel as ``noise_floor_psd``.
* **psd** run: the same on the file's frequency grid (the PSD is band-integrated
  as given; bands the grid does not cover are listed in
  :attr:`Comparison.skipped`, never dropped silently).
* **shake** run: per row ``e = 20·log10(gain_measured / gain_predicted)``; a cell is
  (level, input, channel, 1/3-octave band of freq_hz), its error the mean of its
  rows' dB errors.
* **rms** run: per row ``e = 20·log10(rms_measured / rms_predicted)``
  (prediction over ``band_hz``, the seed's 0.318–31.8 Hz).

Bands: :func:`linveh.stats.third_octave_bands` with centres inside ``band_hz``
(0.398 … 31.6 Hz, edges 0.355 … 35.5 Hz; 16 bands). All errors are power
ratios in dB (10·log10 of a power = 20·log10 of an amplitude), so the groups are
commensurate. A positive error means the model predicts too little.

Overall discrepancy (the one metric)
------------------------------------
With runs r = 1..R and cell errors e_{r,i} (i = 1..n_r within run r):

    D = sqrt( (1/R) · Σ_r (1/n_r) · Σ_i e_{r,i}² )      [dB]

the root of the mean over runs of each run's mean-square cell error: every run
counts equally, whatever its kind or number of channels/bands/rows.
:meth:`Comparison.residuals` returns ``ρ_{r,i} = e_{r,i}·sqrt(M / (R·n_r))``
(M = total number of cells), so that ``D = sqrt(mean(ρ²))`` exactly and a least
squares fit of ρ minimises D.

Also reported per (run, channel): the log-spectral distance
``LSD = sqrt(mean_f (10·log10(S_m(f)/S_p(f)))²)`` dB over the grid points inside
``band_hz`` (ride and psd runs), and the RMS ratio measured/predicted over ``band_hz``.
"""

from __future__ import annotations

import hashlib
import inspect
import math
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from linveh.stats import third_octave_bands, welch_psd
from linveh.workbench.processing import constant_q_smooth

__all__ = ["compare", "ComparisonError", "residual_vector", "Comparison", "ErrorMap", "ride_segment_length", "band_powers", "band_matrix",
           "SEED_BAND_HZ"]

#: The seed's analysis band, ω = 2 to 200 rad/s (Appendix C), Hz.
SEED_BAND_HZ = (0.318, 31.8)


def ride_segment_length(n_samples):
    """Welch segment length for a ride record: the largest power of two <= n/2 (>= 8).

    Parameters
    ----------
    n_samples : int
        Record length (samples).

    Returns
    -------
    int
        Segment length (samples).
    """
    n = int(n_samples)
    if n < 16:
        raise ValueError(f"n_samples: a ride record needs at least 16 samples, got {n}")
    return max(8, 1 << int(math.floor(math.log2(n / 2))))


def band_powers(f, P, edges):
    """Integrals of PSDs over bands (vectorized :func:`linveh.stats.band_rms`, squared).

    Parameters
    ----------
    f : (nf,) ndarray
        Frequencies (Hz), strictly increasing.
    P : (..., nf) ndarray
        One-sided PSDs (unit²/Hz).
    edges : (nb, 2) ndarray
        Band (low, high) edges (Hz), inside ``[f[0], f[-1]]``.

    Returns
    -------
    (..., nb) ndarray
        Band powers (unit²): trapezoid rule on the grid, the PSD linearly
        interpolated at the band edges.
    """
    f = np.asarray(f, float)
    P = np.asarray(P, float)
    cum = np.concatenate([np.zeros(P.shape[:-1] + (1,)),
                          np.cumsum(0.5 * (P[..., 1:] + P[..., :-1]) * np.diff(f), axis=-1)], axis=-1)

    def at(e):
        i = np.clip(np.searchsorted(f, e, side="right") - 1, 0, f.size - 2)
        fr = (e - f[i]) / (f[i + 1] - f[i])
        pe = P[..., i] * (1 - fr) + P[..., i + 1] * fr
        return cum[..., i] + 0.5 * (e - f[i]) * (P[..., i] + pe)

    edges = np.asarray(edges, float)
    return at(edges[:, 1]) - at(edges[:, 0])


_BAND_MATRICES: dict = {}


def band_matrix(f, edges):
    """The linear map of :func:`band_powers`: ``band_powers(f, P, edges) == P @ band_matrix(f, edges).T``.

    Band integration (trapezoid, linear interpolation at the edges) is linear in the PSD, so
    it is one matrix product; the matrix is cached per (grid, edges) — the diagnosis compares
    the same grids hundreds of times.

    Parameters
    ----------
    f : (nf,) ndarray
        Frequencies (Hz), strictly increasing.
    edges : (nb, 2) ndarray
        Band (low, high) edges (Hz).

    Returns
    -------
    (nb, nf) ndarray
    """
    f = np.ascontiguousarray(f, dtype=float)
    edges = np.ascontiguousarray(edges, dtype=float)
    # the grid's size, ends, first step, middle and sum identify it (hashing 2048 floats each call costs
    # more than the product)
    key = (f.size, float(f[0]), float(f[1]), float(f[f.size // 2]), float(f[-1]), float(f.sum()),
           hashlib.sha1(edges.tobytes()).hexdigest())
    W = _BAND_MATRICES.get(key)
    if W is None:
        W = np.empty((edges.shape[0], f.size))
        step = 256
        for j in range(0, f.size, step):
            eye = np.zeros((min(step, f.size - j), f.size))
            eye[np.arange(eye.shape[0]), j + np.arange(eye.shape[0])] = 1.0
            W[:, j:j + eye.shape[0]] = band_powers(f, eye, edges).T
        if len(_BAND_MATRICES) > 64:
            _BAND_MATRICES.clear()
        _BAND_MATRICES[key] = W
    return W


def _bands(band_hz):
    return third_octave_bands(band_hz[0], band_hz[1])


def _apply_processing(f, psd, processing):
    """The ``processing`` option applied to a measured ride PSD (same as the model's)."""
    if processing is None:
        return psd
    if callable(processing):
        return np.asarray(processing(f, psd), float)
    if isinstance(processing, dict):
        q = processing.get("constant_q", processing.get("q"))
        if q is None:
            return psd
        return constant_q_smooth(f, psd, float(q))
    raise ValueError(f"processing: expected None, a callable (f_hz, psd) -> psd or {{'constant_q': Q}}, "
                     f"got {processing!r}")


_RUN_KIND_OK: dict = {}


def _accepts_run_kind(model) -> bool:
    """Whether ``model.predict_psd`` takes ``run_kind=`` (linveh's VehicleModel does); cached per class."""
    key = type(model)
    if key not in _RUN_KIND_OK:
        try:
            _RUN_KIND_OK[key] = "run_kind" in inspect.signature(model.predict_psd).parameters
        except (TypeError, ValueError):
            _RUN_KIND_OK[key] = False
    return _RUN_KIND_OK[key]


def _chain_processing(model, f, meas):
    """Apply the model's measurement-chain effects (``process_psd`` hooks) to a measured ride PSD.

    An effect's ``process_psd`` describes how the *measurement chain* turned the
    signal into the PSDs of psd runs (e.g. the seed's constant-Q analyser). A ride
    run's PSD is made here, by Welch; so that model and measurement are processed
    alike, the same hooks are applied to it too (for ride runs such an effect is
    then neutral, as it should be: it cannot change what linveh's own analysis
    of the time series gives).
    """
    effs = getattr(model, "effects", ()) or ()
    for e, v in effs:
        hook = getattr(e, "process_psd", None)
        if hook is not None:
            meas = {c: np.asarray(hook(f, p, v), float) for c, p in meas.items()}
    return meas


def _db_power(meas, pred, what):
    meas = np.asarray(meas, float)
    pred = np.asarray(pred, float)
    if np.any(~np.isfinite(pred)) or np.any(pred <= 0):
        raise ValueError(f"{what}: the model predicts a non-positive or non-finite value "
                         f"({[float(x) for x in pred[~(np.isfinite(pred) & (pred > 0))][:3]]}); "
                         "cannot form a dB error")
    if np.any(~np.isfinite(meas)):
        raise ValueError(f"{what}: a measured value is not finite (overflow of a huge input?); "
                         "cannot form a dB error")
    if np.any(meas <= 0):
        raise ValueError(f"{what}: measured value <= 0 ({[float(x) for x in meas[meas <= 0][:3]]}); "
                         "cannot form a dB error")
    e = 10.0 * np.log10(meas / pred)
    if np.any(~np.isfinite(e)):
        raise ValueError(f"{what}: the measured/predicted ratio overflows; cannot form a dB error")
    return e


@dataclass
class ErrorMap:
    """A comparison's cells as a plain table (the analysis layer does not import the report layer).

    Same fields as :class:`linveh.report.core.Table` (``name, title, columns, rows, notes``), so a
    report can turn it into one with ``Table(m.name, m.title, m.columns, m.rows, m.notes)``.
    """

    name: str
    title: str
    columns: list
    rows: list
    notes: str = ""

    def __repr__(self):
        return f"<ErrorMap {self.name!r}: {len(self.rows)} rows x {len(self.columns)} columns ({self.title})>"

    def column(self, name):
        """The cells of column ``name`` (list, in row order); ``ValueError`` for an unknown column."""
        if name not in self.columns:
            raise ValueError(f"error map: no column {name!r}; columns: {self.columns}")
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def to_frame(self):
        """A :class:`pandas.DataFrame` of the rows (pandas is imported here: an optional dependency)."""
        import pandas as pd
        return pd.DataFrame(self.rows, columns=self.columns)


@dataclass
class Comparison:
    """Result of :func:`compare`.

    Attributes
    ----------
    vehicle : str
        The set's vehicle name (:attr:`linveh.io.MeasurementSet.vehicle_name`).
    model : str
        ``repr`` of the model.
    cells : list of dict
        One per cell: ``run, kind, channel, level, input, band_lo_hz, band_hz``
        (centre), ``band_hi_hz, measured, predicted`` (band power in unit² for
        ride/psd, gain for shake, RMS for rms), ``error_db``, ``n_rows`` (shake rows
        in the cell), ``surface, speed_mph``; ride cells also ``scatter_db``, the
        expected sampling scatter 4.34/√(B·T) dB of a band power from a T-second
        record (B the band width; ≈ 1.4 dB in the lowest band at 100 s); psd cells on a
        uniform (Welch) grid too, with T = 2/Δf (Δf the grid step: the shortest record a
        Welch estimate of that resolution comes from, since a psd file does not state its
        length); other grids (analyser scans, log grids) carry no such estimate.
    channels : list of dict
        Per (run, channel) of ride/psd runs: ``lsd_db, rms_measured, rms_predicted, rms_ratio``,
        ``noise_floor_psd`` (the fitted white floor) and, where there is one, ``noise_floor_level_psd``
        and ``noise_floor_part_hz``: the measured mean PSD and the width of the part of the floor region
        that set it (the floor's sampling uncertainty, :mod:`linveh.workbench.verdict`).
    skipped : list of str
        Bands not evaluated and why (e.g. not covered by a psd file's grid).
    band_hz : (float, float)
    overall : float
        The overall discrepancy D (dB), see the module docstring.

    Notes
    -----
    ``print(comparison)`` shows :meth:`summary` (D, per-run errors, the worst cells in words);
    ``repr`` is one line. The cells in full: :meth:`error_map` (``.to_frame()``), :attr:`cells`.
    """

    vehicle: str
    model: str
    cells: list
    channels: list
    skipped: list = field(default_factory=list)
    band_hz: tuple = SEED_BAND_HZ
    timing_s: float = 0.0

    def __post_init__(self):
        if not self.cells:
            raise ValueError("compare: no cell could be evaluated (empty set?)")
        runs = [c["run"] for c in self.cells]
        order = list(dict.fromkeys(runs))
        n_r = {r: runs.count(r) for r in order}
        M, R = len(runs), len(order)
        e = np.array([c["error_db"] for c in self.cells], float)
        w = np.array([math.sqrt(M / (R * n_r[r])) for r in runs])
        for c, wi in zip(self.cells, w):
            c["weight"] = float(wi)
        self._res = e * w
        self.run_ids = order
        self.run_rms_db = {r: float(np.sqrt(np.mean(e[np.array(runs) == r] ** 2))) for r in order}
        self.overall = float(np.sqrt(np.mean(self._res ** 2)))

    # ------------------------------------------------------------------ numbers
    def residuals(self):
        """Weighted cell errors ρ (dB), 1-D, with ``overall == sqrt(mean(ρ²))``."""
        return self._res.copy()

    def errors_db(self):
        """Unweighted cell errors (dB), in :attr:`cells` order."""
        return np.array([c["error_db"] for c in self.cells], float)

    def error_map(self):
        """The error map as an :class:`ErrorMap` (plain data: one row per cell, ``to_frame()``).

        Columns: ``run, kind, channel, level, input, band_lo_hz, band_hz, band_hi_hz,
        measured, predicted, error_db, weight``; band columns are empty for rms cells
        (their band is :attr:`band_hz`), level/input empty except for shake cells.
        """
        cols = ["run", "kind", "channel", "level", "input", "band_lo_hz", "band_hz", "band_hi_hz",
                "measured", "predicted", "error_db", "weight"]
        return ErrorMap("error_map", f"Band error map, {self.vehicle} vs {self.model}", cols,
                        [[c.get(k) for k in cols] for c in self.cells],
                        notes=("error_db = 10·log10(measured/predicted band power) for ride/psd, "
                               "20·log10(measured/predicted) for shake gains and RMS values; "
                               "positive = model too low. measured/predicted: band power (unit²) for "
                               "ride/psd, gain for shake, RMS (g, rad/s²) for rms cells. "
                               f"Overall discrepancy D = {self.overall:.3f} dB (every run weighted equally)."))

    def _label(self, c):
        return (f"{c['run']}/{c['channel']}" + (f"/{c['input']}/{c['level']}" if c["kind"] == "shake" else ""))

    def describe(self, c):
        """One cell in plain words."""
        e = c["error_db"]
        how = "too high" if e < 0 else "too low"
        amount = f"predicted {abs(e):.1f} dB {how}"
        if c["kind"] in ("ride", "psd"):
            return (f"{self.vehicle} {c['channel']}, {c['run']}: {amount} in the "
                    f"{c['band_lo_hz']:.3g}–{c['band_hi_hz']:.3g} Hz band")
        if c["kind"] == "shake":
            return (f"{self.vehicle} {c['channel']} shake gain, {c['run']} level {c['level']}, input "
                    f"{c['input']}: {amount} in the {c['band_lo_hz']:.3g}–{c['band_hi_hz']:.3g} Hz band")
        return (f"{self.vehicle} {c['channel']} RMS, {c['run']} ({c['surface']}, {c['speed_mph']:g} mph): "
                f"{amount} over {self.band_hz[0]:g}–{self.band_hz[1]:g} Hz")

    def worst(self, n=5):
        """The ``n`` cells with the largest |error|, as plain-words sentences.

        Example: ``"trailer wheel, hard-3: predicted 6.1 dB too high in the 7.94–10 Hz band"``.
        """
        order = sorted(range(len(self.cells)), key=lambda i: -abs(self.cells[i]["error_db"]))
        return [self.describe(self.cells[i]) for i in order[:int(n)]]

    def summary(self):
        """A few lines: the overall discrepancy D, each run's RMS cell error and the three worst cells in words.

        This is ``str(comparison)`` (``print(comparison)``); ``repr`` is its first line, in angle brackets. Every number is
        rounded to the digits shown (0.01 dB for D and the runs, 0.1 dB for a cell).

        Returns
        -------
        str
            e.g. ``"trailer vs VehicleModel('trailer'): overall discrepancy 7.27 dB (8 cells, 1 run weighted
            equally)"``, then ``"  run table_C1: 7.27 dB rms"`` and ``"  worst: trailer pitch RMS, ...:
            predicted 9.7 dB too low over 0.318–31.8 Hz"`` lines.
        """
        lines = [self._headline()]
        lines += [f"  run {r}: {v:.2f} dB rms" for r, v in self.run_rms_db.items()]
        lines += ["  worst: " + s for s in self.worst(3)]
        return "\n".join(lines)

    def _headline(self):
        runs = len(self.run_ids)
        return (f"{self.vehicle} vs {self.model}: overall discrepancy {self.overall:.2f} dB "
                f"({len(self.cells)} cells, {runs} run{'s' if runs != 1 else ''} weighted equally)")

    def __str__(self):
        return self.summary()

    def __repr__(self):
        return f"<Comparison {self._headline()}>"

    # ------------------------------------------------------------------ figure
    def plot_map(self, ax=None, vmax_db=None, title=None, caption=None):
        """Heat map of the cell errors: rows run × channel (× input × level for shake), columns bands.

        RMS cells go to last columns, one per (surface, speed) condition. Colour: error in dB, diverging,
        symmetric (red = measured above predicted, i.e. model too low); grey = no cell (noted on the figure
        when there are empty cells). ``caption``: text under the axes (default: what the map shows).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from matplotlib.figure import Figure
        band_cells = [c for c in self.cells if c["kind"] != "rms"]
        centres = sorted({round(c["band_hz"], 6) for c in band_cells})
        def rms_col(c):
            return f"RMS {c.get('surface')} {c.get('speed_mph', 0):g} mph"
        rms_cols = list(dict.fromkeys(rms_col(c) for c in self.cells if c["kind"] == "rms"))
        cols = [f"{fc:.3g}" for fc in centres] + rms_cols
        rows = list(dict.fromkeys(self._label(c) for c in self.cells))
        Z = np.full((len(rows), len(cols)), np.nan)
        for c in self.cells:
            j = (len(centres) + rms_cols.index(rms_col(c)) if c["kind"] == "rms"
                 else centres.index(round(c["band_hz"], 6)))
            Z[rows.index(self._label(c)), j] = c["error_db"]
        v = vmax_db or max(1.0, float(np.nanmax(np.abs(Z))))
        if ax is None:
            fig = Figure(figsize=(max(7.5, 0.45 * len(cols) + 4), max(3.0, 0.3 * len(rows) + 1.5)))
            ax = fig.add_subplot(1, 1, 1)
        else:
            fig = ax.figure
        ax.set_facecolor("0.8")          # grey = no cell (band not measured in that run)
        im = ax.imshow(np.ma.masked_invalid(Z), aspect="auto", cmap="RdBu_r", vmin=-v, vmax=v,
                       interpolation="nearest")
        ax.set_xticks(range(len(cols)))
        ax.set_xticklabels(cols, rotation=90, fontsize=7)
        ax.set_yticks(range(len(rows)))
        ax.set_yticklabels(rows, fontsize=7)
        ax.set_xlabel("1/3-octave band centre (Hz)")
        ax.set_ylabel("run / channel")
        ax.set_title(title or f"{self.vehicle}: error map, D = {self.overall:.2f} dB", fontsize=9)
        cb = fig.colorbar(im, ax=ax)
        cb.set_label("error 10·log10(measured/predicted) (dB)")
        n_empty = int(np.isnan(Z).sum())
        text = caption or ("Rows: run / channel (shake: / input / level); columns: 1/3-octave band centres (Hz) "
                           "and RMS conditions; colour: error in dB, red = model too low.")
        if n_empty:
            text += f" Grey: {n_empty} empty cells (band or condition not measured in that run)."
        fig.tight_layout()
        fig.text(0.01, 0.005, text, fontsize=6, wrap=True, va="bottom")
        return fig


# ----------------------------------------------------------------------------- compare
def _cell(run, kind, channel, lo, fc, hi, meas, pred, e, surface=None, speed=None, level=None,
          inp=None, n_rows=1):
    return dict(run=run, kind=kind, channel=channel, level=level, input=inp, band_lo_hz=lo, band_hz=fc,
                band_hi_hz=hi, measured=meas, predicted=pred, error_db=float(e), n_rows=n_rows,
                surface=surface, speed_mph=speed)


#: Fewest grid points above the analysis bands for a noise-floor estimate.
_FLOOR_MIN_POINTS = 16


def noise_floor_psd(f, meas, pred, edge_hz, n_sub=4):
    """White measurement floor (unit²/Hz) from the grid above the analysis bands.

    The region edge_hz < f < 0.75·f_max is cut into ``n_sub`` equal parts; the floor is
    the smallest of their mean residuals measured − predicted, clipped at 0: white
    noise gives the same residual in every part, a response the model misses (which
    falls or rises with frequency) does not, and the smallest part keeps it out.

    Returns None where the grid has fewer than ``_FLOOR_MIN_POINTS`` points there.
    """
    idx = np.flatnonzero((f > edge_hz) & (f < 0.75 * f[-1]))
    if idx.size < _FLOOR_MIN_POINTS:
        return None
    parts = np.array_split(idx, n_sub)
    return max(0.0, min(float(np.mean(meas[p] - pred[p])) for p in parts))


_FLOOR_MATRICES: dict = {}


def _floor_matrix(f, edge_hz, n_sub=4, f_top=None):
    """Averaging matrix (n_sub, nf) of the parts of :func:`noise_floor_psd` (None: too few points); cached.
    ``f_top``: the last frequency of the full grid (default ``f[-1]``) when ``f`` was cut at 0.75·f_top."""
    f_top = float(f[-1]) if f_top is None else float(f_top)
    key = (f.size, float(f[0]), float(f[1]), float(f[-1]), float(f.sum()), float(edge_hz), n_sub, f_top)
    if key not in _FLOOR_MATRICES:
        idx = np.flatnonzero((f > edge_hz) & (f < 0.75 * f_top))
        A = None
        if idx.size >= _FLOOR_MIN_POINTS:
            A = np.zeros((n_sub, f.size))
            for j, part in enumerate(np.array_split(idx, n_sub)):
                A[j, part] = 1.0 / part.size
        if len(_FLOOR_MATRICES) > 64:
            _FLOOR_MATRICES.clear()
        _FLOOR_MATRICES[key] = A
    return _FLOOR_MATRICES[key]


def _spectral_cells(run, f, meas, pred, bands, band_hz, cells, chans_out, skipped, noise_floor=True, lite=None,
                    f_top=None):
    fmin, fmax = f[0], f[-1]
    chans = list(meas)
    Pm = np.stack([np.asarray(meas[ch], float) for ch in chans])            # (nch, nf)
    Pp = np.stack([np.asarray(pred[ch], float) for ch in chans])            # a copy: the caller's stay
    if not np.all(np.isfinite(Pm)):
        bad = chans[int(np.flatnonzero(~np.all(np.isfinite(Pm), axis=1))[0])]
        raise ValueError(f"run {run.id} channel {bad}: a measured PSD value is not finite (overflow of a huge "
                         "input?); cannot form a dB error")
    if not np.all(np.isfinite(Pp)):
        bad = chans[int(np.flatnonzero(~np.all(np.isfinite(Pp), axis=1))[0])]
        raise ValueError(f"run {run.id} channel {bad}: the model predicts a non-finite PSD")
    floors, floor_parts = {}, {}
    if noise_floor:
        A = _floor_matrix(f, bands[-1, 2], f_top=f_top)
        if A is not None:                   # noise_floor_psd for every channel at once
            parts = (Pm - Pp) @ A.T
            fl = np.maximum(0.0, parts.min(axis=1))
            Pp = Pp + fl[:, None]
            floors = {ch: float(x) for ch, x in zip(chans, fl)}
            if lite is None:                # the part that set each floor: measured level, width (the verdict's
                j = parts.argmin(axis=1)    # floor uncertainty, linveh.workbench.verdict)
                lvl = (Pm @ A.T)[np.arange(len(chans)), j]
                width = np.count_nonzero(A[j] > 0, axis=1) * float(np.median(np.diff(f)))
                floor_parts = {ch: (float(x), float(wd)) for ch, x, wd in zip(chans, lvl, width)}
    ok = (bands[:, 0] >= fmin - 1e-12) & (bands[:, 2] <= fmax + 1e-12)
    for b in bands[~ok]:
        skipped.append(f"run {run.id}: band {b[0]:.3g}–{b[2]:.3g} Hz outside the data grid "
                       f"{fmin:.3g}–{fmax:.3g} Hz")
    use = bands[ok]
    inband = (f >= band_hz[0]) & (f <= band_hz[1])
    br = np.array([[max(band_hz[0], fmin), min(band_hz[1], fmax)]])
    W = band_matrix(f, np.vstack([use[:, [0, 2]], br]))                      # bands + the RMS band
    Bm, Bp = Pm @ W.T, Pp @ W.T
    if lite is not None:                   # residuals only (the fitter): no cell dicts, no LSD
        for i, ch in enumerate(chans):
            lite.append((run.id, _db_power(Bm[i, :-1], Bp[i, :-1], f"run {run.id} channel {ch}")))
        return
    for i, ch in enumerate(chans):
        pm, pp = Bm[i, :-1], Bp[i, :-1]
        e = _db_power(pm, pp, f"run {run.id} channel {ch}")
        for b, a, c, x in zip(use, pm, pp, e):
            cells.append(_cell(run.id, run.kind, ch, b[0], b[1], b[2], float(a), float(c), x,
                               run.surface, run.speed_mph))
        m = inband & (Pm[i] > 0) & (Pp[i] > 0)
        lsd = float(np.sqrt(np.mean((10 * np.log10(Pm[i][m] / Pp[i][m])) ** 2))) if m.any() else None
        rm = float(np.sqrt(max(Bm[i, -1], 0.0)))
        rp = float(np.sqrt(max(Bp[i, -1], 0.0)))
        chans_out.append(dict(run=run.id, kind=run.kind, channel=ch, lsd_db=lsd,
                              lsd_points=int(m.sum()), lsd_points_dropped=int(inband.sum() - m.sum()),
                              rms_measured=rm, rms_predicted=rp, rms_ratio=rm / rp if rp > 0 else None,
                              noise_floor_psd=floors.get(ch),
                              noise_floor_level_psd=floor_parts.get(ch, (None, None))[0],
                              noise_floor_part_hz=floor_parts.get(ch, (None, None))[1]))


def measured_ride_psd(run, processing=None):
    """Welch PSDs of a ride run (the comparison's processing).

    Returns
    -------
    f_hz : ndarray
        Frequencies (Hz), the zero bin removed.
    psd : dict
        Channel -> one-sided PSD (unit²/Hz).
    nperseg : int
    """
    d = run.data
    key = None if callable(processing) else repr(processing)
    cache = d.__dict__.setdefault("_welch_cache", {})
    # cached per (data object, processing): the diagnosis calls compare many times on one set
    sig = (d.t_s.size, tuple((ch, id(x), x.size) for ch, x in d.channels.items()))
    if key is not None and key in cache and cache[key][0] == sig:
        _, f, out, nper = cache[key]
        return f, {c: p.copy() for c, p in out.items()}, nper
    nper = ride_segment_length(d.t_s.size)
    out, f = {}, None
    for ch, x in d.channels.items():
        s = welch_psd(x, d.fs_hz, nperseg=nper, window="hamming")
        f = s.f[1:]
        out[ch] = _apply_processing(f, s.psd[1:], processing)
    if key is not None:
        cache[key] = (sig, f, {c: p.copy() for c, p in out.items()}, nper)
    return f, out, nper


def compare(mset, model, processing=None, band_hz=SEED_BAND_HZ, progress=None, noise_floor=True) -> Comparison:
    """Compare every run of a measurement set with a model.

    Parameters
    ----------
    mset : linveh.io.MeasurementSet
    model : object
        Implements ``predict_psd(surface, speed_mph, f_hz, processing=None) -> dict``,
        ``predict_rms(surface, speed_mph, band_hz=...) -> dict`` and
        ``shake_gains(rows) -> array`` (e.g. :class:`linveh.workbench.VehicleModel`).
    processing : None, callable or dict
        Passed to ``model.predict_psd``; for ride runs also applied to the measured
        Welch PSD (like with like), e.g. ``{"constant_q": 10}`` for the seed's
        constant-Q analyser. psd files are taken as processed already.
    band_hz : (float, float)
        Analysis band (Hz): bands have centres inside it; rms predictions over it.
    progress : callable, optional
        Called with a message per run (e.g. ``ctx.progress``).
    noise_floor : bool
        Add each ride/psd channel's white measurement floor, estimated above the
        analysis bands, to the prediction (see the module docstring); default True.

    Returns
    -------
    Comparison
        See the module docstring for the cells and the overall metric.
    """
    t0 = time.perf_counter()
    cells, chans, skipped = [], [], []
    _evaluate(mset, model, processing, band_hz, progress, noise_floor, cells, chans, skipped, None)
    return Comparison(vehicle=getattr(mset, "vehicle_name", mset.vehicle), model=repr(model), cells=cells, channels=chans,
                      skipped=skipped, band_hz=tuple(band_hz), timing_s=time.perf_counter() - t0)


def residual_vector(mset, model, processing=None, band_hz=SEED_BAND_HZ, noise_floor=True):
    """``compare(mset, model, ...).residuals()`` without building the cells (the fitter's fast path).

    Same numbers as :meth:`Comparison.residuals` (tested): the cell errors of every run in the same
    order, times ``sqrt(M / (R·n_r))``.

    Returns
    -------
    (M,) ndarray
        Weighted cell errors ρ (dB).
    """
    cells, lite = [], []
    _evaluate(mset, model, processing, band_hz, None, noise_floor, cells, [], [], lite)
    if not lite:
        raise ValueError("compare: no cell could be evaluated (empty set?)")
    runs = [r for r, _ in lite]
    e = np.concatenate([np.atleast_1d(x) for _, x in lite])
    sizes = np.array([np.atleast_1d(x).size for _, x in lite])
    order = list(dict.fromkeys(runs))
    n_r = {r: 0 for r in order}
    for r, k in zip(runs, sizes):
        n_r[r] += int(k)
    M, R = int(sizes.sum()), len(order)
    w = np.concatenate([np.full(k, math.sqrt(M / (R * n_r[r]))) for r, k in zip(runs, sizes)])
    return e * w


class ComparisonError(ValueError):
    """A run that cannot be compared with the model: the message names the run (and what failed)."""


@contextmanager
def _named_run(run):
    """Re-raise a ``ValueError`` met while comparing ``run`` as a :class:`ComparisonError` naming the run."""
    try:
        yield
    except ComparisonError:
        raise
    except ValueError as err:
        where = f"run {run.id!r} ({run.kind}, surface {run.surface!r}" + (
            f", {run.speed_mph:g} mph)" if getattr(run, "speed_mph", None) is not None else ")")
        raise ComparisonError(f"{where}: {err}") from err


def _evaluate(mset, model, processing, band_hz, progress, noise_floor, cells, chans, skipped, lite):
    """The loop of :func:`compare`; with ``lite`` (a list), collect ``(run id, errors)`` instead of cells."""
    bands = _bands(band_hz)
    for run in mset.runs:
        with _named_run(run):
            if progress is not None:
                progress(f"compare: run {run.id} ({run.kind})")
            if run.kind == "ride":
                f, meas, _ = measured_ride_psd(run, processing)
                # nothing above 0.75·f_max enters a cell or the noise floor: predict only below it
                f_top = float(f[-1])
                keep = f < 0.75 * f_top
                if keep.sum() >= 16 and f[keep][-1] > bands[-1, 2]:
                    f = f[keep]
                    meas = {c: p[keep] for c, p in meas.items()}
                surf = mset.surfaces[run.surface]
                if _accepts_run_kind(model):
                    # the model leaves out measurement-chain effects that a ride record does not pass through
                    pred = model.predict_psd(surf, run.speed_mph, f, processing=processing, run_kind="ride")
                else:
                    meas = _chain_processing(model, f, meas)
                    pred = model.predict_psd(surf, run.speed_mph, f, processing=processing)
                n0 = len(cells)
                _spectral_cells(run, f, meas, {c: np.asarray(pred[c], float) for c in meas}, bands, band_hz,
                                cells, chans, skipped, noise_floor, lite, f_top)
                T = run.data.duration_s
                for c in cells[n0:]:
                    # sampling scatter of a band power estimated from T seconds: ≈ 4.34/sqrt(B·T) dB
                    c["scatter_db"] = 10 / math.log(10) / math.sqrt((c["band_hi_hz"] - c["band_lo_hz"]) * T)
            elif run.kind == "psd":
                d = run.data
                m = d.f_hz > 0
                f = d.f_hz[m]
                if f.size < 2:
                    raise ValueError(f"psd: needs at least 2 frequencies above 0 Hz, got {int(f.size)}")
                meas = {c: p[m] for c, p in d.channels.items()}
                pred = model.predict_psd(mset.surfaces[run.surface], run.speed_mph, f, processing=processing)
                n0 = len(cells)
                _spectral_cells(run, f, meas, {c: np.asarray(pred[c], float) for c in meas}, bands, band_hz,
                                cells, chans, skipped, noise_floor, lite)
                steps = np.diff(f)
                if steps.size and steps.min() > 0 and steps.max() / steps.min() < 1.01:
                    # a Welch grid (uniform), but a psd file does not state its record length: take the shortest
                    # record an estimate of this resolution comes from (two segments of 1/Δf)
                    for c in cells[n0:]:
                        c["scatter_db"] = 10 / math.log(10) / math.sqrt((c["band_hi_hz"] - c["band_lo_hz"]) * 2.0
                                                                        / float(np.median(steps)))
            elif run.kind == "rms":
                n0 = len(cells)
                groups = {}
                for s, v, c, x in run.data.rows:
                    groups.setdefault((s, v), []).append((c, x))
                for (s, v), items in groups.items():
                    kw = {} if processing is None else {"processing": processing}
                    pred = model.predict_rms(mset.surfaces[s], v, band_hz=band_hz, **kw)
                    for c, x in items:
                        e = _db_power(x ** 2, pred[c] ** 2, f"run {run.id} {s} {v:g} mph channel {c}")
                        cells.append(_cell(run.id, "rms", c, None, None, None, float(x), float(pred[c]), e, s, v))
                if lite is not None:
                    lite.append((run.id, np.array([c["error_db"] for c in cells[n0:]])))
            else:
                n0 = len(cells)
                res = run.data
                g_pred = np.asarray(model.shake_gains(res), float)
                e_row = _db_power(res.gain ** 2, g_pred ** 2, f"run {run.id} (shake gains)")
                fr = np.asarray(res.freq_hz, float)
                # the base-10 1/3-octave band of each row: centre 10**(k/10), k = round(10·log10 f)
                k = np.rint(10.0 * np.log10(fr)).astype(int)
                keys = {}
                for i in range(len(fr)):
                    keys.setdefault((res.level[i], res.input[i], res.channel[i], int(k[i])), []).append(i)
                for (lev, inp, ch, kb), idx in keys.items():
                    fc = 10.0 ** (kb / 10.0)
                    b = (fc * 10 ** -0.05, fc, fc * 10 ** 0.05)
                    cells.append(_cell(run.id, "shake", ch, b[0], b[1], b[2],
                                       float(np.mean(res.gain[idx])), float(np.mean(g_pred[idx])),
                                       float(np.mean(e_row[idx])), level=lev, inp=inp, n_rows=len(idx)))
                if lite is not None:
                    lite.append((run.id, np.array([c["error_db"] for c in cells[n0:]])))
