"""The seed's normalized cross spectral densities (NASA CR-1399 Tables A-14, A-15) and linveh's.

* :func:`seed_cross_spectra` -- the digitized tables (``linveh/data/cross_spectra``,
  see its ``PROVENANCE.md``): co- and quadrature spectra of the lane pairs LR
  (left-right), LT (left-trailer), RT (right-trailer) at f = k/300 cycles/ft,
  k = 1..120; unreadable printed values are NaN.
* :func:`pair_traces` -- the detrended 15 in traces the seed's tables describe
  (Section A.3): soft, the 300 ft record ``[0, 300)`` ft; hard, the centre 300 ft
  ``[50, 350)`` ft after filtering. T is the soft centre lane (the trailer lane),
  decimated to 15 in from index 0, and the hard trailer lane (15 in).
* :func:`compare` -- linveh's :func:`~linveh.terrain.cross_spectrum` of those
  traces beside the seed's table, frequency by frequency.

Conventions found from the data (not imposed on :func:`cross_spectrum`):

* record length: the printed grid is k/300 exactly, i.e. N·Δ = 300 ft = 240 points
  of 1.25 ft. The soft traces hold 241 points (300 ft end to end); the first 240
  (``[0, 300)``, the half-open convention of :meth:`Profile.segment`) are used.
* quadrature sign: the seed's QUD has the opposite sign of linveh's ``quad`` for the
  same lane order (clearly on the three soft pairs and the hard LR and RT pairs; the
  hard LT pair, which agrees poorly either way, does not decide): the seed's cross spectrum is
  ``A·conj(B)`` where linveh's is ``conj(A)·B``. Swapping the lanes of every pair
  gives the same thing (``conj(B)·A``); the data cannot tell the two apart.
  :data:`SEED_QUAD_SIGN` = -1 maps linveh's quad to the seed's.

Units: spatial frequency in cycles/ft; spectra dimensionless (normalized).
"""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field

import numpy as np

from .detrend import LAMBDA_SEED_FT, detrend
from .profile import seed_profile
from .spectra import cross_spectrum
from importlib import resources

__all__ = ["SeedCrossSpectra", "seed_cross_spectra", "pair_traces", "compare", "PAIRS",
           "SEED_QUAD_SIGN", "RECORD_FT", "SEED_TABLES"]

#: lane pair -> (lane a, lane b) by role; T resolved per surface in :func:`pair_traces`
PAIRS = {"LR": ("left", "right"), "LT": ("left", "T"), "RT": ("right", "T")}
#: seed quad = SEED_QUAD_SIGN * linveh quad (same lane order)
SEED_QUAD_SIGN = -1.0
#: surface -> (seed table, CSV file, trailer-lane name in seed_profile)
SEED_TABLES = {"soft": ("A-14", "seed_A14_soft.csv", "center"),
               "hard": ("A-15", "seed_A15_hard.csv", "trailer")}
#: record analysed by the seed: surface -> (start_ft, stop_ft) after filtering
RECORD_FT = {"soft": (0.0, 300.0), "hard": (50.0, 350.0)}

_HEADER = ["freq_cycles_per_ft", "co_LR", "quad_LR", "co_LT", "quad_LT", "co_RT", "quad_RT", "flag"]


@dataclass
class SeedCrossSpectra:
    """One digitized seed table of normalized cross spectral densities.

    Attributes
    ----------
    table : str
        ``"A-14"`` (soft) or ``"A-15"`` (hard).
    surface : str
    f_cycles_per_ft : ndarray
        Spatial frequency k/300, cycles/ft.
    co, quad : dict of str -> ndarray
        Normalized co- and quadrature spectra (dimensionless) per pair ``"LR"``,
        ``"LT"``, ``"RT"``, in the seed's sign convention; NaN where unreadable.
    flags : tuple of str
        Per-frequency flag of the CSV (``"co_LR:unreadable;quad_RT:repaired"``).
    source : str
    """

    table: str
    surface: str
    f_cycles_per_ft: np.ndarray
    co: dict
    quad: dict
    flags: tuple
    source: str = ""

    @property
    def n(self):
        """Number of frequencies."""
        return int(self.f_cycles_per_ft.size)


def _check_surface(surface):
    if surface not in SEED_TABLES:
        raise ValueError(f"surface: expected one of {sorted(SEED_TABLES)}, got {surface!r}")


def _parse(text, fname):
    rows = [r for r in csv.reader(io.StringIO(text)) if r]
    if not rows or rows[0] != _HEADER:
        raise ValueError(f"{fname}: row 1: expected header {','.join(_HEADER)}")
    cols = {c: [] for c in _HEADER[:-1]}
    flags = []
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(_HEADER):
            raise ValueError(f"{fname}: row {i}: expected {len(_HEADER)} columns, got {len(r)}")
        for c, v in zip(_HEADER[:-1], r):
            if v == "":
                if c == "freq_cycles_per_ft":
                    raise ValueError(f"{fname}: row {i}, column {c}: expected a number (cycles/ft), got ''")
                if f"{c}:unreadable" not in r[-1]:
                    raise ValueError(f"{fname}: row {i}, column {c}: empty but not flagged unreadable")
                cols[c].append(math.nan)
                continue
            try:
                x = float(v)
            except ValueError:
                raise ValueError(f"{fname}: row {i}, column {c}: expected a number, got {v!r}") from None
            if not math.isfinite(x) or (c != "freq_cycles_per_ft" and abs(x) > 1.0):
                raise ValueError(f"{fname}: row {i}, column {c}: expected a finite number "
                                 f"{'(cycles/ft)' if c == 'freq_cycles_per_ft' else 'in [-1, 1]'}, got {v!r}")
            cols[c].append(x)
        flags.append(r[-1])
    return {c: np.array(v) for c, v in cols.items()}, tuple(flags)


def seed_cross_spectra(surface) -> SeedCrossSpectra:
    """The seed's normalized cross spectral densities of the profile lanes.

    Parameters
    ----------
    surface : {"soft", "hard"}
        ``"soft"``: Table A-14; ``"hard"``: Table A-15.

    Returns
    -------
    SeedCrossSpectra
        Frequencies in cycles/ft, co/quad dimensionless (seed sign convention).
    """
    _check_surface(surface)
    table, fname, _ = SEED_TABLES[surface]
    res = resources.files("linveh").joinpath("data", "cross_spectra", fname)
    if not res.is_file():
        raise FileNotFoundError(f"linveh/data/cross_spectra/{fname}: seed cross-spectrum data file missing")
    cols, flags = _parse(res.read_text(encoding="utf-8"), f"linveh/data/cross_spectra/{fname}")
    return SeedCrossSpectra(table=table, surface=surface, f_cycles_per_ft=cols["freq_cycles_per_ft"],
                            co={p: cols[f"co_{p}"] for p in PAIRS}, quad={p: cols[f"quad_{p}"] for p in PAIRS},
                            flags=flags, source=f"NASA CR-1399 Table {table}; linveh/data/cross_spectra/{fname}")


def pair_traces(surface, lam_ft=None):
    """Detrended 15 in traces of the lanes L, R, T over the seed's 300 ft record.

    Parameters
    ----------
    surface : {"soft", "hard"}
    lam_ft : float or None
        Filter constant (ft); None: the seed's 16.4040 ft.

    Returns
    -------
    dict of str -> Profile
        ``{"left", "right", "T"}``, 240 points at 1.25 ft each, heights in ft.
    """
    _check_surface(surface)
    lam = LAMBDA_SEED_FT if lam_ft is None else lam_ft
    a, b = RECORD_FT[surface]
    out = {}
    for role, lane in (("left", "left"), ("right", "right"), ("T", SEED_TABLES[surface][2])):
        y = detrend(seed_profile(surface, lane), lam)
        if y.spacing_ft < 1.0:  # the soft 5 in centre lane -> the truck lanes' positions x = 0, 1.25, ...
            y = y.decimate(3, offset=0)
        out[role] = y.segment(a, b)
    return out


@dataclass
class PairComparison:
    """linveh's cross spectrum of one lane pair beside the seed's table.

    Attributes
    ----------
    pair : str
    f_cycles_per_ft : ndarray
        The seed's grid k/300 (cycles/ft); linveh's bins are the same.
    co_seed, quad_seed, co_linveh, quad_linveh : ndarray
        Dimensionless; ``quad_linveh`` already in the seed's sign convention
        (``SEED_QUAD_SIGN`` applied). NaN in the seed's arrays where unreadable.
    n_co, n_quad : int
        Readable seed values compared.
    median_abs_dco, median_abs_dquad : float
        Median over frequency of |linveh - seed|.
    frac_co_within_0p1, frac_quad_within_0p1 : float
        Fraction of compared frequencies with |Δ| <= 0.1.
    corr_co : float
        Pearson correlation of the two co-spectra over frequency.
    low_f_mean_co_seed, low_f_mean_co_linveh : float
        Mean co-spectrum below 0.05 cycles/ft.
    """

    pair: str
    f_cycles_per_ft: np.ndarray
    co_seed: np.ndarray
    quad_seed: np.ndarray
    co_linveh: np.ndarray
    quad_linveh: np.ndarray
    stats: dict = field(default_factory=dict)

    def __getattr__(self, name):
        st = self.__dict__.get("stats", {})
        if name in st:
            return st[name]
        raise AttributeError(name)


def _stats(co_s, q_s, co_l, q_l, f):
    mc, mq = np.isfinite(co_s), np.isfinite(q_s)
    dco, dq = np.abs(co_l - co_s)[mc], np.abs(q_l - q_s)[mq]
    lo = mc & (f < 0.05)
    return dict(n_co=int(mc.sum()), n_quad=int(mq.sum()),
                median_abs_dco=float(np.median(dco)), median_abs_dquad=float(np.median(dq)),
                frac_co_within_0p1=float(np.mean(dco <= 0.1)), frac_quad_within_0p1=float(np.mean(dq <= 0.1)),
                corr_co=float(np.corrcoef(co_l[mc], co_s[mc])[0, 1]),
                low_f_mean_co_seed=float(np.mean(co_s[lo])), low_f_mean_co_linveh=float(np.mean(co_l[lo])))


def compare(surface, lam_ft=None):
    """linveh's normalized cross spectra of the three lane pairs beside the seed's table.

    Parameters
    ----------
    surface : {"soft", "hard"}
    lam_ft : float or None
        Filter constant (ft); None: the seed's 16.4040 ft.

    Returns
    -------
    dict of str -> PairComparison
        Keyed ``"LR"``, ``"LT"``, ``"RT"``.
    """
    seed = seed_cross_spectra(surface)
    tr = pair_traces(surface, lam_ft)
    out = {}
    for p, (a, b) in PAIRS.items():
        cs = cross_spectrum(tr[a], tr[b])
        n = seed.n
        if cs.f.size < n or np.max(np.abs(cs.f[:n] - seed.f_cycles_per_ft)) > 6e-7:  # CSV: 6 decimals
            raise ValueError(f"surface: linveh's frequency grid for {surface!r} does not match the seed's k/300")
        co_l, q_l = cs.co[:n], SEED_QUAD_SIGN * cs.quad[:n]
        out[p] = PairComparison(pair=p, f_cycles_per_ft=seed.f_cycles_per_ft, co_seed=seed.co[p],
                                quad_seed=seed.quad[p], co_linveh=co_l, quad_linveh=q_l,
                                stats=_stats(seed.co[p], seed.quad[p], co_l, q_l, seed.f_cycles_per_ft))
    return out
