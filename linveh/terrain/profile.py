"""Profiles: evenly spaced height traces, and the seven digitized seed traces.

A :class:`Profile` is a 1-D trace of heights ``z_ft`` (ft, positive up) sampled
every ``spacing_ft`` (ft) starting at ``x0_ft``. The seed's seven traces (NASA
CR-1399, Tables A-7 to A-13, summarized in Table A-1) are package data in
``linveh/data/profiles/<surface>_<lane>.csv`` (columns ``index,x_ft,z_ft,flag``;
``flag`` is empty, ``repaired`` or ``interpolated``; see ``PROVENANCE.md`` there)
and are loaded with :func:`seed_profile`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from linveh._validate import finite_1d, positive
from linveh.io.csvread import MAX_FILE_BYTES, MeasurementError, csv_rows, number_cell
from linveh.io.manifest import LIMITS

__all__ = ["Profile", "seed_profile", "seed_profiles", "SEED_LANES", "MIN_POINTS", "periodic_extension"]

#: Fewest points a profile may have (statistics of fewer points are meaningless).
MIN_POINTS = 4

#: The seed's traces: (surface, lane) -> (seed table, description).
SEED_LANES = {
    ("hard", "left"): ("Table A-7", "hard surface, left truck lane, 15 in spacing"),
    ("hard", "trailer"): ("Table A-8", "hard surface, trailer lane (close to the left lane), 15 in spacing"),
    ("hard", "right"): ("Table A-9", "hard surface, right truck lane, 15 in spacing"),
    ("hard", "center"): ("Table A-10", "hard surface, centre lane (midway between the truck lanes), 5 in spacing"),
    ("soft", "left"): ("Table A-11", "soft surface, left truck lane, 15 in spacing"),
    ("soft", "center"): ("Table A-12", "soft surface, centre lane (the trailer lane), 5 in spacing"),
    ("soft", "right"): ("Table A-13", "soft surface, right truck lane, 15 in spacing"),
}

_FLAGS = ("", "repaired", "interpolated")
_INDEX = re.compile(r"[0-9]{1,9}")


@dataclass(frozen=True)
class Profile:
    """An evenly spaced height trace.

    Parameters
    ----------
    z_ft : array_like
        Heights, ft (positive up), finite, at least :data:`MIN_POINTS` of them.
    spacing_ft : float
        Distance between samples, ft, > 0.
    surface : str or None
        ``"hard"`` / ``"soft"`` for the seed traces, or a user label.
    lane : str or None
        ``"left"``, ``"trailer"``, ``"right"``, ``"center"`` for the seed traces.
    source : str
        Where the heights come from (table, file, generator and seed).
    flags : tuple of str
        One flag per point: ``""``, ``"repaired"`` or ``"interpolated"`` (the
        digitization notes of the seed traces); empty tuple = all ``""``.
    name : str
        Short label used in plots and tables.
    x0_ft : float
        Position of the first sample, ft.

    Notes
    -----
    Immutable: the methods return new profiles.
    """

    z_ft: np.ndarray
    spacing_ft: float
    surface: str | None = None
    lane: str | None = None
    source: str = ""
    flags: tuple = ()
    name: str = ""
    x0_ft: float = 0.0

    def __post_init__(self):
        z = finite_1d(self.z_ft, "z_ft", MIN_POINTS, "heights in ft", copy=True)
        z.setflags(write=False)
        object.__setattr__(self, "z_ft", z)
        object.__setattr__(self, "spacing_ft", positive(self.spacing_ft, "spacing_ft", "ft"))
        try:
            x0 = float(self.x0_ft)
        except (TypeError, ValueError):
            raise ValueError(f"x0_ft: expected a finite number (ft), got {self.x0_ft!r}") from None
        if not math.isfinite(x0):
            raise ValueError(f"x0_ft: expected a finite number (ft), got {self.x0_ft!r}")
        object.__setattr__(self, "x0_ft", x0)
        flags = tuple("" if f is None else str(f) for f in self.flags)
        if flags and len(flags) != z.size:
            raise ValueError(f"flags: expected one flag per point ({z.size}), got {len(flags)}")
        for i, f in enumerate(flags):
            if f not in _FLAGS:
                raise ValueError(f"flags: expected one of {_FLAGS}, got {f!r} at index {i}")
        object.__setattr__(self, "flags", flags or ("",) * z.size)
        if not self.name:
            nm = "_".join(s for s in (self.surface, self.lane) if s) or "profile"
            object.__setattr__(self, "name", nm)

    # ------------------------------------------------------------------ geometry
    @property
    def n(self) -> int:
        """Number of points."""
        return int(self.z_ft.size)

    @property
    def x_ft(self) -> np.ndarray:
        """Positions of the samples, ft: ``x0_ft + spacing_ft * arange(n)``."""
        return self.x0_ft + self.spacing_ft * np.arange(self.n)

    @property
    def length_ft(self) -> float:
        """Distance from the first to the last sample, ft (``(n-1) * spacing_ft``)."""
        return (self.n - 1) * self.spacing_ft

    @property
    def fs_per_ft(self) -> float:
        """Sampling rate, samples/ft."""
        return 1.0 / self.spacing_ft

    def with_heights(self, z_ft, name=None, source=None) -> "Profile":
        """Same geometry and metadata with new heights ``z_ft`` (ft, same length)."""
        z = np.asarray(z_ft, dtype=float)
        if z.shape != self.z_ft.shape:
            raise ValueError(f"z_ft: expected shape {self.z_ft.shape}, got {z.shape}")
        return replace(self, z_ft=z, name=self.name if name is None else name,
                       source=self.source if source is None else source)

    def decimate(self, k, offset=0) -> "Profile":
        """Every ``k``-th point, starting at index ``offset``.

        Parameters
        ----------
        k : int
            Keep one point in ``k`` (k >= 1); the spacing becomes ``k * spacing_ft``.
        offset : int
            Index of the first kept point, ``0 <= offset < k``. The seed's "every
            3rd point" rows of Table A-4 have 320 (hard) and 240 (soft) points,
            i.e. ``N // 3`` points: a Fortran ``Y(3*J), J = 1..N/3`` reading,
            ``offset=2`` here (``offset=0`` keeps one more point).
        """
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
            raise ValueError(f"k: expected an integer >= 1, got {k!r}")
        if isinstance(offset, bool) or not isinstance(offset, (int, np.integer)) or not 0 <= offset < k:
            raise ValueError(f"offset: expected an integer in [0, {k}), got {offset!r}")
        idx = np.arange(offset, self.n, k)
        if idx.size < MIN_POINTS:
            raise ValueError(f"k: decimating {self.n} points by {k} leaves {idx.size}, "
                             f"expected at least {MIN_POINTS}")
        sfx = f" every {k}th point" + (f" from index {offset}" if offset else "")
        return replace(self, z_ft=self.z_ft[idx], spacing_ft=self.spacing_ft * k,
                       flags=tuple(self.flags[i] for i in idx), x0_ft=float(self.x_ft[offset]),
                       name=self.name + f"/{k}", source=self.source + sfx)

    def segment(self, start_ft, stop_ft) -> "Profile":
        """The points with ``start_ft <= x < stop_ft`` (half-open, positions in ft).

        Half-open so that a segment of length L holds ``L / spacing_ft`` points:
        the seed's "center 300'" of the 400 ft hard traces has 240 points at
        15 in and 720 at 5 in (Table A-4).
        """
        try:
            a, b = float(start_ft), float(stop_ft)
        except (TypeError, ValueError):
            raise ValueError(f"start_ft/stop_ft: expected numbers (ft), got {start_ft!r}, {stop_ft!r}") from None
        if not (math.isfinite(a) and math.isfinite(b)) or b <= a:
            raise ValueError(f"stop_ft: expected finite start_ft < stop_ft, got {start_ft!r}, {stop_ft!r}")
        tol = 1e-9 * self.spacing_ft
        x = self.x_ft
        m = (x >= a - tol) & (x < b - tol)
        if m.sum() < MIN_POINTS:
            raise ValueError(f"start_ft/stop_ft: [{a:g}, {b:g}) ft holds {int(m.sum())} points of "
                             f"{self.name} (x = {x[0]:g}..{x[-1]:g} ft), expected at least {MIN_POINTS}")
        i0 = int(np.flatnonzero(m)[0])
        return replace(self, z_ft=self.z_ft[m], flags=tuple(f for f, k in zip(self.flags, m) if k),
                       x0_ft=float(x[i0]), name=self.name + f"[{a:g}:{b:g}]",
                       source=self.source + f" x in [{a:g}, {b:g}) ft")

    def trim(self, trim_ft) -> "Profile":
        """Drop ``trim_ft`` (ft) from each end: the half-open segment
        ``[x0 + trim_ft, x0 + length_ft - trim_ft)``.

        With :meth:`segment`'s half-open convention, 50 ft trimmed from the
        400 ft hard traces leaves 300 ft = 240 points at 15 in and 720 at 5 in,
        the point counts of Table A-4's "center 300'" rows.
        """
        try:
            t = float(trim_ft)
        except (TypeError, ValueError):
            raise ValueError(f"trim_ft: expected a number >= 0 (ft), got {trim_ft!r}") from None
        if not math.isfinite(t) or t < 0:
            raise ValueError(f"trim_ft: expected a finite number >= 0 (ft), got {trim_ft!r}")
        if t == 0:
            return self
        L = self.length_ft
        limit = (L - (MIN_POINTS - 1) * self.spacing_ft) / 2
        if t > limit:
            raise ValueError(f"trim_ft: {t:g} ft from each end of {self.name} ({L:g} ft, "
                             f"{self.n} points) leaves fewer than {MIN_POINTS} points; expected "
                             f"trim_ft <= {limit:g} ft")
        return self.segment(self.x0_ft + t, self.x0_ft + L - t)

    def __repr__(self):
        return (f"Profile({self.name!r}, n={self.n}, spacing_ft={self.spacing_ft:g}, "
                f"x0_ft={self.x0_ft:g}, source={self.source!r})")


# ---------------------------------------------------------------------- seed data
def _check_choice(value, name, choices):
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name}: expected one of {sorted(set(choices))}, got {value!r}")


def _read_csv(fname):
    from importlib import resources
    res = resources.files("linveh").joinpath("data").joinpath("profiles").joinpath(fname)
    if not res.is_file():
        raise FileNotFoundError(f"linveh/data/profiles/{fname}: seed profile data file missing")
    return res.read_text(encoding="utf-8")


def _profile_error(fname, row, column, message):
    where = f"{fname}: row {row}" + (f", column {column}" if column else "")
    err = MeasurementError(f"{where}: {message}")
    err.file, err.row, err.column, err.detail = fname, row, column, message
    return err


def parse_profile_csv(text, fname="<csv>"):
    """Parse a profile CSV (``index,x_ft,z_ft,flag``) into (x_ft, z_ft, flags).

    Parameters
    ----------
    text : str
        The CSV text (a leading UTF-8 BOM is dropped; LF, CRLF or CR line ends).
    fname : str
        File name used in messages.

    Returns
    -------
    x_ft, z_ft : ndarray
        Positions and heights (ft).
    flags : tuple of str

    Raises
    ------
    linveh.io.MeasurementError
        A ``ValueError`` naming the file, row and column of the first bad cell.
        Rows must be consecutive indices from 0 with increasing, evenly spaced
        x_ft; numbers are strict decimals (no ``1_000`` or non-ASCII digits),
        finite, within the format's ranges (``x_ft`` and heights, see
        :data:`linveh.io.manifest.LIMITS`); cells, rows and the text are bounded
        as in :mod:`linveh.io.csvread`. Blank lines are skipped.
    """
    if not isinstance(text, str):
        raise MeasurementError(f"{fname}: expected the CSV text (str), got {type(text).__name__}")
    if len(text) > MAX_FILE_BYTES:
        raise MeasurementError(f"{fname}: {len(text)} characters; expected at most {MAX_FILE_BYTES}")
    text = text[1:] if text.startswith("\ufeff") else text
    rows = [(r, c) for r, c in csv_rows(text, fname) if c and any(x.strip() for x in c)]
    if not rows:
        raise MeasurementError(f"{fname}: empty file, expected header index,x_ft,z_ft,flag")
    head = [c.strip() for c in rows[0][1]]
    want = ["index", "x_ft", "z_ft", "flag"]
    if head != want:
        raise _profile_error(fname, rows[0][0], None, f"expected header {','.join(want)}, got "
                                                      f"{','.join(head)[:200]}")
    lim = {"x_ft": LIMITS["x_ft"], "z_ft": LIMITS["height_ft"]}
    xs, zs, flags = [], [], []
    for k, (i, r) in enumerate(rows[1:]):
        if len(r) not in (3, 4):
            raise _profile_error(fname, i, None, f"expected 4 columns, got {len(r)}")
        r = [c.strip() for c in r] + ([""] if len(r) == 3 else [])
        if not _INDEX.fullmatch(r[0]):
            raise _profile_error(fname, i, "index", f"expected an integer, got {r[0]!r}")
        idx = int(r[0])
        if idx != k:
            raise _profile_error(fname, i, "index", f"expected {k}, got {idx}")
        for col, val, out in (("x_ft", r[1], xs), ("z_ft", r[2], zs)):
            try:
                out.append(number_cell(val, fname, i, col, limit=lim[col], unit="ft"))
            except MeasurementError as exc:
                raise _profile_error(fname, i, col, exc.detail) from None
        if r[3] not in _FLAGS:
            raise _profile_error(fname, i, "flag", f"expected one of {_FLAGS}, got {r[3]!r}")
        flags.append(r[3])
    x = np.array(xs)
    if x.size < MIN_POINTS:
        raise MeasurementError(f"{fname}: expected at least {MIN_POINTS} data rows, got {x.size}")
    d = np.diff(x)
    h = float(np.mean(d))
    if h <= 0 or np.max(np.abs(d - h)) > 1e-6 * max(1.0, abs(x[-1])):
        j = int(np.argmax(np.abs(d - h)))
        raise _profile_error(fname, rows[j + 2][0], "x_ft", f"expected evenly increasing x_ft "
                                                           f"(spacing {h:g} ft), got step {d[j]:g} ft")
    return x, np.array(zs), tuple(flags)


def seed_profile(surface, lane) -> Profile:
    """One of the seed's seven digitized profile traces.

    Parameters
    ----------
    surface : {"hard", "soft"}
    lane : str
        Hard: ``"left"``, ``"trailer"``, ``"right"``, ``"center"``; soft:
        ``"left"``, ``"center"`` (the trailer lane), ``"right"``.

    Returns
    -------
    Profile
        Heights in ft as printed in Tables A-7..A-13 (raw rod-and-transit
        elevations, not detrended), spacing 15 in (1.25 ft) or 5 in (5/12 ft),
        with the digitization flags of the CSV.
    """
    _check_choice(surface, "surface", {s for s, _ in SEED_LANES})
    lanes = [ln for s, ln in SEED_LANES if s == surface]
    if lane not in lanes:
        hint = " (the soft trailer lane is 'center')" if (surface, lane) == ("soft", "trailer") else ""
        raise ValueError(f"lane: expected one of {lanes} for surface {surface!r}, got {lane!r}{hint}")
    fname = f"{surface}_{lane}.csv"
    x, z, flags = parse_profile_csv(_read_csv(fname), f"linveh/data/profiles/{fname}")
    table, desc = SEED_LANES[(surface, lane)]
    h = (x[-1] - x[0]) / (x.size - 1)
    return Profile(z_ft=z, spacing_ft=h, surface=surface, lane=lane,
                   source=f"NASA CR-1399 {table} ({desc}); linveh/data/profiles/{fname}",
                   flags=flags, name=f"{surface}_{lane}", x0_ft=float(x[0]))


def seed_profiles():
    """The (surface, lane) pairs accepted by :func:`seed_profile`, in the seed's table order."""
    return list(SEED_LANES)


def periodic_extension(profile, repeat) -> Profile:
    """``profile`` tiled ``repeat`` times end to end: a periodic extension with the period
    ``(n − 1)·spacing_ft``, for runs longer than a short record (an OpenCRG patch of a few metres).

    The straight line from the first to the last height is removed first, so that the last height
    equals the first and the joints have no step (a step would add short-wave content the record
    does not have). The result has ``repeat·(n − 1) + 1`` points; flags are tiled with the heights.

    Parameters
    ----------
    profile : Profile
    repeat : int
        Number of periods, >= 1 (1: the record with its end-to-end line removed).
    """
    if not isinstance(profile, Profile):
        raise ValueError(f"profile: expected a linveh.terrain.Profile, got {type(profile).__name__}")
    if isinstance(repeat, bool) or not isinstance(repeat, (int, np.integer)) or repeat < 1:
        raise ValueError(f"repeat: expected a whole number >= 1, got {repeat!r}")
    z = np.asarray(profile.z_ft, float)
    n = z.size
    base = (z - (z[0] + (z[-1] - z[0]) * np.arange(n) / (n - 1)))[:-1]
    flags = tuple(profile.flags[:-1]) * int(repeat) + tuple(profile.flags[:1])
    return replace(profile, z_ft=np.concatenate([np.tile(base, int(repeat)), base[:1]]), flags=flags,
                   source=profile.source + f"; repeated {int(repeat)} times (periodic extension, period "
                   f"{(n - 1) * profile.spacing_ft:.6g} ft; the end-to-end line, {(z[-1] - z[0]) * 304.8:.4g} mm, "
                   f"removed)")
