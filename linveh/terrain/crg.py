"""ASAM OpenCRG road surfaces: read, evaluate as tracks (linveh profiles), write.

An OpenCRG file (ASAM OpenCRG 1.2, user manual and C reader ``crgLoader.c`` of
the OpenCRG distribution) holds a *curved regular grid*: elevations z(u, v) on
cross sections every ``REFERENCE_LINE_INCREMENT`` along a reference line (u, its
arc length, m) and long sections at lateral positions v (m, **left positive**).

What :func:`read_crg` reads
---------------------------
* ``$CT`` (the header comments, kept verbatim in :attr:`RoadSurface.comments`);
  ``*`` comment lines anywhere (in :attr:`RoadSurface.notes`); ``!`` inline comments
  are dropped;
* ``$ROAD_CRG`` (reference-line keys of the user manual's table:
  ``REFERENCE_LINE_START_U/END_U/INCREMENT``, ``LONG_SECTION_V_RIGHT/LEFT/INCREMENT``,
  ``REFERENCE_LINE_START_/END_`` ``X, Y, Z, PHI, S, B, LON, LAT, ALT``,
  ``REFERENCE_LINE_OFFSET_X/Y/Z/PHI``; keys in any case; an unknown or repeated key is
  an error). The ``OFFSET_*`` keys are kept in :attr:`RoadSurface.header` and, as in
  the C reader, not applied;
* ``$ROAD_CRG_OPTS``, ``$ROAD_CRG_MODS``, ``$ROAD_CRG_MPRO``: kept as text key/value
  pairs (:attr:`RoadSurface.options`, ``modifiers``, ``projection``), **not applied**:
  linveh reads the surface as stored (NaN cells stay NaN, see below);
* ``$KD_Definition``: the format (``#:LRFI``, ``#:LDFI``, ``#:KRBI`` -- the default --,
  ``#:KDBI``; also the other L/K, R/D, F/B combinations by the C reader's rule), the
  channels ``D:reference line phi,rad`` (heading), ``D:reference line slope,m/m``,
  ``D:reference line banking,m/m``, ``D:long section N,m`` (v from ``LONG_SECTION_V_*``)
  or ``D:long section at v = X,m`` (explicit v, sorted as the C reader does); ``U:``
  virtual channels are ignored; ``$ROAD_CRG_FILE`` (data in another file) and explicit
  x/y/u channels are refused (not supported);
* the road data after the ``$$$$`` separator line: text (10- or 20-character fields,
  8 or 4 per 80-byte record, each cross section starting a new line, so a wide row
  wraps over several lines -- the "two data blocks" of ``handmade_straight_double``;
  a field starting with ``*`` is NaN, ``**unused**`` is 0 as in the C reader) or
  binary (IEEE big-endian float32/float64; ``K`` formats fill 80-byte records
  continuously, the last one padded; ``L`` binary formats pad each cross section).
  A binary block whose length is not a whole number of 80-byte records, or shorter
  than ``REFERENCE_LINE_END_U`` asks for, is **cut**: :class:`CrgError` saying so, with
  the expected and the actual number of bytes.

The surface (as the C reader's ``crgEvalz``)
--------------------------------------------
``z(u_i, v) = grid(u_i, v) + z_ref(u_i) + bank(u_i)·v`` with ``z_ref`` the reference
line's elevation, integrated from the slope (``z_ref[i+1] = z_ref[i] + s[i+1]·du``
from ``REFERENCE_LINE_START_Z``; with ``REFERENCE_LINE_END_Z`` the C reader's
backward/forward blend; a constant ``START_S`` without a slope channel), and the
banking from its channel (each cross section) or the constant ``START_B``.
Between long sections z is linear in v (the C reader's bilinear grid). The
reference line's x/y come from the headings as in the C reader (``phi[0] =
REFERENCE_LINE_START_PHI``, ``x[i+1] = x[i] + du·cos(phi[i+1])``; with both
``END_X``/``END_Y`` the backward/forward blend).

Tracks as profiles (:meth:`RoadSurface.profile`, :meth:`RoadSurface.profiles`)
-------------------------------------------------------------------------------
A track at lateral offset v (m, left positive) is sampled on the grid's cross
sections -- the same u_i for every track, so the tires of an axle, which stand on
one cross section, see the heights of that cross section. Decisions:

* **Distance along a curved reference line.** u is arc length along the reference
  line; a line at offset v is longer by the factor (1 − κ·v) (κ = dφ/du, left turns
  positive). A :class:`~linveh.terrain.Profile` is evenly spaced, so the spacing is the
  *mean* arc length per cross section of the line the vehicle's centre follows,
  ``du·(1 − κ̄·v_c)`` with κ̄ = (φ_last − φ_first)/(u_last − u_first) over the cross sections
  used (φ unwrapped);
  ``profile(v)`` alone takes the track's own line (v_c = v); ``along="reference"``
  keeps du. On the Belgian block (φ from 2.6528 to 2.3053 rad over 10 m, a right
  bend of radius ≈ 29 m) a track at +0.79 m is 2.7 % longer than u. The local
  curvature's deviation from κ̄ is ignored (stated in the profile's source).
* **NaN cells.** Cross sections where the track is NaN at its start or end are cut
  (the profile starts at the first finite height; all tracks of ``profiles`` share
  their common finite range); NaN runs inside are linearly interpolated along u and
  flagged ``"interpolated"`` (their count is in the profile's source), or refused
  with ``nan="error"``.
* **Short records.** ``repeat=k`` tiles a track k times (a periodic extension with the
  period (n − 1)·spacing) after removing the straight line from its first to its last
  height, so that the joints have no step; for simulations and the IRI on records
  shorter than the run (the Belgian block is 10 m).

Writing (:func:`write_crg`)
---------------------------
A :class:`RoadSurface`, a :class:`~linveh.terrain.Profile` or a sequence of profiles
(e.g. :func:`linveh.terrain.random_profile` tracks, with their lateral positions) is
written as KDBI (float64, exact: it reads back equal) or KRBI/LDFI/LRFI.

Units: OpenCRG is in metres; linveh profiles are in feet (converted with 0.3048 m/ft).
"""

from __future__ import annotations

import hashlib
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from linveh._validate import ArgumentError, fmt
from linveh.io.csvread import MeasurementError, read_bytes

from .profile import MIN_POINTS, Profile, periodic_extension

__all__ = ["CrgError", "RoadSurface", "read_crg", "write_crg", "belgian_block", "BELGIAN_BLOCK",
           "MAX_CRG_BYTES", "FORMATS", "M_PER_FT"]

M_PER_FT = 0.3048
#: Largest CRG file read (bytes): 256 MiB (e.g. 1 km at 1 cm × 4 m at 1 cm in KRBI is 160 MB).
MAX_CRG_BYTES = 256 * 1024 * 1024
#: Largest |elevation| of a grid cell (m): 30,000 ft, the height limit of linveh's profiles.
MAX_ABS_Z_M = 30000 * 0.3048
#: The data formats of the user manual.
FORMATS = ("LRFI", "LDFI", "KRBI", "KDBI")
#: Package-data file of the Belgian-block survey (see ``linveh/data/opencrg/PROVENANCE.md``).
BELGIAN_BLOCK = "belgian_block.crg"
_RECORD = 80

_ROAD_KEYS = tuple(f"reference_line_{p}_{q}" for p in ("start", "end")
                   for q in ("u", "x", "y", "z", "phi", "s", "b", "lon", "lat", "alt")) + (
    "reference_line_increment", "long_section_v_right", "long_section_v_left", "long_section_v_increment",
    "reference_line_offset_x", "reference_line_offset_y", "reference_line_offset_z", "reference_line_offset_phi")
_KV_SECTIONS = {"$ROAD_CRG_OPTS": "options", "$ROAD_CRG_MODS": "modifiers", "$ROAD_CRG_MPRO": "projection"}
_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eEdD][+-]?[0-9]+)?")
_FIELD_OK = re.compile(r"[0-9+\-.eEdD ]*")


def _g(x, sig=6):
    """A number for a message: ``sig`` significant digits (anything else as linveh's ``fmt``)."""
    if isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool):
        return f"{float(x):.{sig}g}"
    return fmt(x)


class CrgError(MeasurementError):
    """A malformed or unsupported OpenCRG file: names the file, the line (or the byte
    range of the binary data) and the key, then what was found and what was expected.

    A :class:`linveh.io.MeasurementError` (a ``ValueError``).
    """

    def __init__(self, message, file=None, line=None, key=None):
        self.line = line
        where = None if line is None else (f"line {line}" if isinstance(line, int) else str(line))
        super().__init__(message, file, where, key=key)


# ----------------------------------------------------------------------------- the surface
@dataclass(frozen=True, eq=False)
class RoadSurface:
    """An OpenCRG road surface (metres, v left positive).

    Attributes
    ----------
    u_m : ndarray (nu,)
        Cross-section positions along the reference line, m (``u_start + i·du``).
    v_m : ndarray (nv,)
        Long-section lateral positions, m, increasing (right to left).
    z_m : ndarray (nu, nv)
        Grid elevations relative to the reference line, m; NaN where not surveyed.
    phi_rad : ndarray (nu,)
        Heading of the reference line at each cross section, rad (constant if straight).
    ref_z_m : ndarray (nu,)
        Elevation of the reference line (from the slope), m.
    bank : ndarray (nu,)
        Banking (cross slope), m/m, positive = left side higher.
    x_m, y_m : ndarray (nu,)
        Reference line in the inertial x/y plane, m.
    fmt : str
        Data format of the file (``"KRBI"``, ...).
    header : dict
        ``$ROAD_CRG`` values as read (lower-case keys, floats).
    comments : tuple of str
        The ``$CT`` lines.
    notes : tuple of str
        ``*`` comment lines of the header.
    options, modifiers, projection : dict
        ``$ROAD_CRG_OPTS`` / ``_MODS`` / ``_MPRO`` key -> text value (not applied).
    channels : tuple of str
        The ``D:`` definitions in file order.
    source : str
        Where it came from (file and SHA-256, or the writer).
    name : str
    """

    u_m: np.ndarray
    v_m: np.ndarray
    z_m: np.ndarray
    phi_rad: np.ndarray
    ref_z_m: np.ndarray
    bank: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    fmt: str = "KDBI"
    header: dict = field(default_factory=dict)
    comments: tuple = ()
    notes: tuple = ()
    options: dict = field(default_factory=dict)
    modifiers: dict = field(default_factory=dict)
    projection: dict = field(default_factory=dict)
    channels: tuple = ()
    source: str = ""
    name: str = "road"
    sha256: str | None = None

    # ------------------------------------------------------------------ geometry
    @property
    def du_m(self) -> float:
        """Cross-section spacing along the reference line, m."""
        return float((self.u_m[-1] - self.u_m[0]) / (self.u_m.size - 1))

    @property
    def length_m(self) -> float:
        """Length of the reference line covered, m."""
        return float(self.u_m[-1] - self.u_m[0])

    @property
    def width_m(self) -> float:
        """Width covered by the long sections, m."""
        return float(self.v_m[-1] - self.v_m[0])

    @property
    def curvature_per_m(self) -> np.ndarray:
        """Curvature of the reference line between cross sections, 1/m (dφ/du, left turns positive), nu−1 values."""
        return np.diff(np.unwrap(self.phi_rad)) / self.du_m

    @property
    def mean_curvature_per_m(self) -> float:
        """κ̄ = (φ_last − φ_first)/(u_last − u_first), 1/m (φ unwrapped)."""
        ph = np.unwrap(self.phi_rad)
        return float((ph[-1] - ph[0]) / self.length_m)

    @property
    def straight(self) -> bool:
        """True when the heading never changes."""
        return bool(np.all(self.phi_rad == self.phi_rad[0]))

    def _check_offset(self, v, name="offset_m"):
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise ArgumentError(f"{name}: expected a lateral offset in m (left positive), got {_g(v)}") from None
        if isinstance(v, bool) or not math.isfinite(x):
            raise ArgumentError(f"{name}: expected a finite lateral offset in m (left positive), got {_g(v)}")
        tol = 1e-9 * max(1.0, self.width_m)
        if not self.v_m[0] - tol <= x <= self.v_m[-1] + tol:
            raise ArgumentError(f"{name}: {_g(x)} m is outside the surface {self.name!r}, whose long sections "
                                f"cover v = {_g(self.v_m[0])} to {_g(self.v_m[-1])} m (left positive)")
        return min(max(x, float(self.v_m[0])), float(self.v_m[-1]))

    def elevation(self, offset_m) -> np.ndarray:
        """Elevation z(u_i, v) at every cross section of the line at lateral offset ``offset_m`` (m, left
        positive): grid (linear between long sections) + reference-line elevation + banking·v; NaN where
        the grid is NaN (m)."""
        v = self._check_offset(offset_m)
        j = int(np.searchsorted(self.v_m, v))
        if j < self.v_m.size and abs(self.v_m[j] - v) <= 1e-9 * max(1.0, self.width_m):
            col = self.z_m[:, j]
        elif j > 0 and abs(self.v_m[j - 1] - v) <= 1e-9 * max(1.0, self.width_m):
            col = self.z_m[:, j - 1]
        else:
            j = min(max(j, 1), self.v_m.size - 1)
            t = (v - self.v_m[j - 1]) / (self.v_m[j] - self.v_m[j - 1])
            col = (1.0 - t) * self.z_m[:, j - 1] + t * self.z_m[:, j]
        return col + self.ref_z_m + self.bank * v

    # ------------------------------------------------------------------ tracks
    @staticmethod
    def _finite_range(zs):
        """(first, last) finite index of each track (None when a track has no finite height)."""
        first, last = [], []
        for z in zs:
            ok = np.flatnonzero(np.isfinite(z))
            first.append(int(ok[0]) if ok.size else None)
            last.append(int(ok[-1]) if ok.size else None)
        return first, last

    def _tracks(self, offsets, centre_m, along, nan, repeat, names, label):
        if along not in ("track", "reference"):
            raise ArgumentError(f"along: expected 'track' or 'reference', got {_g(along)}")
        if nan not in ("interpolate", "error"):
            raise ArgumentError(f"nan: expected 'interpolate' or 'error', got {_g(nan)}")
        if isinstance(repeat, bool) or not isinstance(repeat, (int, np.integer)) or repeat < 1:
            raise ArgumentError(f"repeat: expected a whole number >= 1, got {_g(repeat)}")
        zs = [self.elevation(v) for v in offsets]
        first, last = self._finite_range(zs)
        for v, f, z in zip(offsets, first, zs):
            if f is None:
                raise ArgumentError(f"offset_m: the track at v = {_g(v)} m of {self.name!r} has no surveyed "
                                    f"height (every cell NaN)")
            if nan == "error" and not np.all(np.isfinite(z)):
                i = int(np.flatnonzero(~np.isfinite(z))[0])
                raise ArgumentError(f"nan: the track at v = {_g(v)} m of {self.name!r} has "
                                    f"{int(np.sum(~np.isfinite(z)))} NaN cells, the first at u = "
                                    f"{_g(self.u_m[i])} m; expected none (nan='error')")
        i0, i1 = max(first), min(last)
        if i1 - i0 + 1 < MIN_POINTS:
            raise ArgumentError(f"offset_m: the tracks at v = {', '.join(_g(v) for v in offsets)} m share "
                                f"{max(0, i1 - i0 + 1)} finite cross sections; expected at least {MIN_POINTS}")
        c = float(centre_m)
        ph = np.unwrap(self.phi_rad[i0:i1 + 1])
        kbar = float((ph[-1] - ph[0]) / (self.u_m[i1] - self.u_m[i0]))     # over the cross sections used
        kloc = np.diff(ph) / self.du_m
        du_ft = self.du_m / M_PER_FT
        scale = 1.0 if along == "reference" else 1.0 - kbar * c
        if scale <= 0:
            raise ArgumentError(f"offset_m: the line at v = {_g(c)} m lies beyond the centre of curvature "
                                f"(mean radius {_g(1 / abs(kbar))} m)")
        spacing_ft = du_ft * scale
        u = self.u_m[i0:i1 + 1]
        out = []
        for v, z, nm in zip(offsets, zs, names):
            zz = z[i0:i1 + 1].copy()
            bad = ~np.isfinite(zz)
            if bad.any():
                zz[bad] = np.interp(u[bad], u[~bad], zz[~bad])
            flags = tuple("interpolated" if b else "" for b in bad)
            side = "left" if v > 0 else "right" if v < 0 else "on the reference line"
            src = (f"{label}: track at v = {_g(v)} m ({side}), cross sections u = {_g(u[0])} to "
                   f"{_g(u[-1])} m every {_g(self.du_m)} m")
            if along == "track":
                src += (f"; spacing = mean arc length of the line at v = {_g(c)} m ({_g(scale, 6)} × du, "
                        f"mean curvature {_g(kbar, 4)} 1/m"
                        + (f", local curvature {_g(kloc.min(), 3)} to {_g(kloc.max(), 3)} 1/m ignored)"
                           if np.ptp(kloc) > 0 else ")"))
            if bad.any():
                src += f"; {int(bad.sum())} NaN cells interpolated along u"
            z_ft = zz / M_PER_FT
            pr = Profile(z_ft=z_ft, spacing_ft=spacing_ft, surface=self.name, lane=nm, source=src,
                         flags=flags, name=f"{self.name}_{nm}", x0_ft=float(u[0]) / M_PER_FT)
            out.append(periodic_extension(pr, repeat) if repeat > 1 else pr)
        return out

    def profile(self, offset_m=0.0, along="track", nan="interpolate", repeat=1, lane=None) -> Profile:
        """The track at lateral offset ``offset_m`` as a :class:`~linveh.terrain.Profile` (ft).

        Parameters
        ----------
        offset_m : float
            Lateral offset from the reference line, m, left positive, within the long sections.
        along : {"track", "reference"}
            Spacing: the mean arc length of this track's line per cross section (default), or the
            reference line's increment du (see the module docstring).
        nan : {"interpolate", "error"}
            NaN cells: cut at the ends and interpolated inside (flagged), or refused.
        repeat : int
            Tile the track this many times (periodic extension, end-to-end line removed).
        lane : str, optional
            Lane label of the profile (default ``"v+0.79m"`` style).

        Returns
        -------
        Profile
        """
        v = self._check_offset(offset_m)
        nm = lane or f"v{float(offset_m):+g}m"
        return self._tracks([v], v, along, nan, repeat, [nm], self.name)[0]

    def track_offsets(self, vehicle, offset_m=0.0):
        """{track name: lateral offset (m, left positive)} of a vehicle's tracks when its centreline
        runs ``offset_m`` (m, left positive) from the reference line (tire y positions from the vehicle's
        description, in, left positive)."""
        from linveh.vehicles import get_vehicle
        veh = get_vehicle(vehicle)
        s = veh.structure()
        ys = {}
        for tire, y in zip(s.tires, np.asarray(s.tire_y_in, float)):
            ys.setdefault(veh.tire_track[tire], float(y))
        c = self._check_offset(offset_m, "offset_m") if offset_m else 0.0
        return {t: c + ys[t] * 0.0254 for t in veh.tracks}

    def profiles(self, vehicle, offset_m=0.0, along="track", nan="interpolate", repeat=1):
        """The tracks under a vehicle's tires, in its track order (left first).

        Parameters
        ----------
        vehicle : str, path or Vehicle
            Anything :func:`linveh.vehicles.get_vehicle` takes; its tracks' lateral positions come from
            its description (tire ``y`` in inches, left positive).
        offset_m : float
            Lateral offset of the vehicle's centreline from the reference line, m, left positive.
        along, nan, repeat
            As :meth:`profile`; the spacing follows the vehicle's centreline, so the tracks share it.

        Returns
        -------
        Profile or tuple of Profile
            One profile for a one-track vehicle (the trailer), else one per track (the truck: left, right),
            all on the same cross sections.
        """
        offs = self.track_offsets(vehicle, offset_m)
        for t, v in offs.items():
            self._check_offset(v, f"offset_m (track {t!r} at {_g(v, 4)} m)")
        c = float(offset_m)
        prs = self._tracks(list(offs.values()), c, along, nan, repeat, list(offs), self.name)
        return prs[0] if len(prs) == 1 else tuple(prs)

    def __repr__(self):
        return (f"RoadSurface({self.name!r}, {self.u_m.size} x {self.v_m.size}, u = {_g(self.u_m[0])}.."
                f"{_g(self.u_m[-1])} m, v = {_g(self.v_m[0])}..{_g(self.v_m[-1])} m, {self.fmt}, "
                f"{'straight' if self.straight else 'curved'})")

    def plot(self, offsets_m=(), ax=None):
        """Plan view of the grid elevations (u, v) with the given tracks marked; returns the axes."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots(figsize=(8, 3.2))
        extent = (self.u_m[0], self.u_m[-1], self.v_m[0], self.v_m[-1])
        zz = (self.z_m + self.ref_z_m[:, None] + self.bank[:, None] * self.v_m[None, :]) * 1000
        im = ax.imshow(zz.T, origin="lower", aspect="auto", extent=extent, cmap="terrain")
        for v in offsets_m:
            ax.axhline(v, color="k", lw=0.8, ls="--")
        ax.set_xlabel("u along the reference line (m)")
        ax.set_ylabel("v (m, left positive)")
        ax.figure.colorbar(im, ax=ax, label="z (mm)")
        ax.set_title(self.name)
        return ax


# ----------------------------------------------------------------------------- reading
def _num(text, file, line, key):
    t = text.strip()
    if not _NUMBER.fullmatch(t):
        raise CrgError(f"{t[:40]!r} is not a number; expected a decimal number", file, line, key)
    v = float(t.replace("d", "e").replace("D", "e"))
    if not math.isfinite(v):
        raise CrgError(f"{t[:40]!r}: expected a finite number", file, line, key)
    return v


def _strip_inline(s):
    i = s.find("!")
    return s if i < 0 else s[:i]


def _parse_header(text, label):
    sec = None
    out = dict(comments=[], notes=[], road={}, road_lines={}, options={}, modifiers={}, projection={},
               fmt=None, fmt_line=None, defs=[], sections=set())
    for n, raw in enumerate(text.split("\n"), 1):
        line = raw.rstrip("\r")
        if line.startswith("$"):
            kw = _strip_inline(line).strip().upper()
            if kw in ("$", ""):
                sec = None
                continue
            kw = kw.split()[0]
            if kw == "$ROAD_CRG_FILE":
                raise CrgError("a file reference ($ROAD_CRG_FILE: road data in other files) is not supported by "
                               "linveh; expected the road data in this file", label, n, "$ROAD_CRG_FILE")
            if kw not in ("$CT", "$ROAD_CRG", "$KD_DEFINITION") and kw not in _KV_SECTIONS:
                raise CrgError(f"unknown section {kw[:40]!r}; expected $CT, $ROAD_CRG, $ROAD_CRG_OPTS, "
                               f"$ROAD_CRG_MODS, $ROAD_CRG_MPRO or $KD_DEFINITION", label, n, kw[:40])
            sec = kw
            out["sections"].add(kw)
            continue
        if sec == "$CT":
            out["comments"].append(line)
            continue
        if line.startswith("*"):
            out["notes"].append(line)
            continue
        body = _strip_inline(line).strip()
        if not body:
            continue
        if sec is None:
            if body.startswith("%"):
                out["notes"].append(line)
                continue
            raise CrgError(f"{body[:40]!r} outside any section; expected a '$SECTION' line, a '*' comment "
                           f"or the '$$$$' separator", label, n)
        if sec == "$ROAD_CRG" or sec in _KV_SECTIONS:
            if "=" not in body:
                raise CrgError(f"{body[:40]!r}: expected KEY = VALUE", label, n)
            k, val = (s.strip() for s in body.split("=", 1))
            key = k.lower()
            if sec == "$ROAD_CRG":
                if key not in _ROAD_KEYS:
                    raise CrgError(f"unknown $ROAD_CRG key; expected one of the user manual's "
                                   f"(REFERENCE_LINE_START_U, REFERENCE_LINE_INCREMENT, LONG_SECTION_V_RIGHT, ...)",
                                   label, n, k[:60])
                if key in out["road"]:
                    raise CrgError(f"given twice (first at line {out['road_lines'][key]}); expected each key once",
                                   label, n, k[:60])
                out["road"][key] = _num(val, label, n, k[:60])
                out["road_lines"][key] = n
            else:
                out[_KV_SECTIONS[sec]][key] = val
            continue
        if sec == "$KD_DEFINITION":
            if body.startswith("#:"):
                f = body[2:6].upper()
                if not re.fullmatch(r"[LK][RD][FB]I", f):
                    raise CrgError(f"data format {body[2:12]!r}; expected one of {', '.join(FORMATS)}",
                                   label, n, "#:")
                out["fmt"], out["fmt_line"] = f, n
            elif body.upper().startswith("D:"):
                out["defs"].append((n, body[2:].strip()))
            elif body.upper().startswith("U:"):
                out["notes"].append(line)
            else:
                raise CrgError(f"{body[:40]!r}: expected '#:FORMAT', 'D:channel,unit' or 'U:virtual channel'",
                               label, n)
    return out


_LONG_AT = re.compile(r"long\s+section\s+at\s+v\s*=\s*(\S+?)\s*,\s*(\S+)", re.I)
_LONG_N = re.compile(r"long\s+section\s+(\S+?)\s*,\s*(\S+)", re.I)
_REF = re.compile(r"reference\s+line\s+(\w+)\s*,\s*(\S+)", re.I)
_REF_UNITS = {"phi": "rad", "slope": "m/m", "banking": "m/m"}


def _channels(defs, road, label):
    """(kind per channel, v positions of the long sections in channel order)."""
    kinds, vpos, vidx, lines = [], [], [], {}
    for n, d in defs:
        m = _LONG_AT.fullmatch(d)
        if m:
            if m.group(2).lower() != "m":
                raise CrgError(f"unit {m.group(2)!r} of a long section; expected m", label, n, "D:")
            vpos.append((n, _num(m.group(1), label, n, "D:long section at v")))
            kinds.append("z")
            continue
        m = _LONG_N.fullmatch(d)
        if m:
            if m.group(2).lower() != "m":
                raise CrgError(f"unit {m.group(2)!r} of a long section; expected m", label, n, "D:")
            if not re.fullmatch(r"[0-9]{1,7}", m.group(1)):
                raise CrgError(f"long section number {m.group(1)!r}; expected a whole number", label, n, "D:")
            vidx.append((n, int(m.group(1))))
            kinds.append("z")
            continue
        m = _REF.fullmatch(d)
        if m and m.group(1).lower() in _REF_UNITS:
            what, unit = m.group(1).lower(), m.group(2).lower()
            if unit != _REF_UNITS[what]:
                raise CrgError(f"unit {m.group(2)!r} of the reference line {what}; expected {_REF_UNITS[what]}",
                               label, n, "D:")
            if what in lines:
                raise CrgError(f"a second reference line {what} channel (first at line {lines[what]})",
                               label, n, "D:")
            lines[what] = n
            kinds.append(what)
            continue
        if m:
            raise CrgError(f"reference line channel {m.group(1)!r} is not supported by linveh; expected phi, "
                           f"slope or banking (x/y/u are given by the header)", label, n, "D:")
        raise CrgError(f"{d[:50]!r}: expected 'long section N,m', 'long section at v = X,m' or "
                       f"'reference line phi|slope|banking,unit'", label, n, "D:")
    if vpos and vidx:
        raise CrgError("long sections given both by number and by position; expected one way",
                       label, vidx[0][0], "D:")
    nz = len(vpos) + len(vidx)
    if nz < 2:
        raise CrgError(f"{nz} long section(s); expected at least 2 'D:long section' channels", label,
                       defs[-1][0] if defs else None, "$KD_DEFINITION")
    if vidx:
        for k, (n, i) in enumerate(vidx, 1):
            if i != k:
                raise CrgError(f"long section number {i}; expected {k} (numbered 1, 2, ... in order)", label, n,
                               "D:")
        right, left, inc = (road.get(k) for k in ("long_section_v_right", "long_section_v_left",
                                                   "long_section_v_increment"))
        if inc is None:
            if right is None or left is None:
                raise CrgError("numbered long sections need LONG_SECTION_V_INCREMENT (or both LONG_SECTION_V_RIGHT "
                               "and _LEFT)", label, None, "LONG_SECTION_V_INCREMENT")
            inc = (left - right) / (nz - 1)
        if not inc > 0:
            raise CrgError(f"{_g(inc)}: expected a lateral increment > 0 m", label, None,
                           "LONG_SECTION_V_INCREMENT")
        if right is None:
            right = left - (nz - 1) * inc if left is not None else -0.5 * (nz - 1) * inc
        v = right + inc * np.arange(nz)
        if left is not None and abs(v[-1] - left) > 1e-6 * max(1.0, abs(left)):
            raise CrgError(f"{nz} long sections every {_g(inc)} m from {_g(right)} m end at {_g(v[-1])} m; "
                           f"expected LONG_SECTION_V_LEFT = {_g(left)} m", label, None, "LONG_SECTION_V_LEFT")
        order = np.arange(nz)
    else:
        v = np.array([p for _, p in vpos])
        order = np.argsort(v, kind="stable")
        v = v[order]
        if np.any(np.diff(v) <= 1e-6):
            k = int(np.flatnonzero(np.diff(v) <= 1e-6)[0])
            raise CrgError(f"two long sections at v = {_g(v[k])} m; expected distinct positions", label,
                           vpos[order[k + 1]][0], "D:")
    return kinds, v, order


def _read_binary(data, nc, width, long_rows, nu_expected, label, first_byte):
    row_bytes = nc * width
    rec = -(-row_bytes // _RECORD) * _RECORD if long_rows else row_bytes
    size = len(data)
    if nu_expected is not None:
        need = nu_expected * rec
        need_padded = -(-need // _RECORD) * _RECORD
        detail = (f"{nu_expected} cross sections × {nc} channels × {width} bytes = {need} bytes, padded to "
                  f"whole {_RECORD}-byte records = {need_padded} bytes")
    else:
        nu_expected = size // rec
        need = nu_expected * rec
        need_padded = -(-need // _RECORD) * _RECORD
        detail = f"whole cross sections of {nc} channels × {width} bytes, in whole {_RECORD}-byte records"
    where = f"bytes {first_byte}-{first_byte + size}"
    if size % _RECORD or size < need:
        raise CrgError(f"the binary road data block is cut: {size} bytes after the $$$$ separator line, "
                       f"{'not a whole number of ' + str(_RECORD) + '-byte records' if size % _RECORD else 'too few'}"
                       f"; expected {need_padded} bytes ({detail})", label, where, "road data")
    if size - need >= _RECORD:
        raise CrgError(f"{size} bytes of binary road data, {size - need_padded} more than expected; expected "
                       f"{need_padded} bytes ({detail})", label, where, "road data")
    dt = ">f4" if width == 4 else ">f8"
    if long_rows:
        arr = np.frombuffer(data, dtype=np.uint8, count=nu_expected * rec).reshape(nu_expected, rec)
        arr = np.ascontiguousarray(arr[:, :row_bytes]).view(dt).reshape(nu_expected, nc)
    else:
        arr = np.frombuffer(data, dtype=dt, count=nu_expected * nc).reshape(nu_expected, nc)
    return arr.astype(np.float64)


def _read_text_data(text, nc, width, first_line, label):
    per_line = _RECORD // width
    lines_per_row = -(-nc // per_line)
    lines = text.split("\n")
    rows, cur, cur_line = [], [], None
    k = 0
    for i, raw in enumerate(lines):
        line = raw.rstrip("\r")
        n = first_line + i
        if not line.strip():
            if k:
                raise CrgError(f"blank line inside a cross section (it started at line {cur_line}); expected "
                               f"{nc} values in {lines_per_row} line(s)", label, n, "road data")
            continue
        if k == 0:
            cur, cur_line = [], n
        want = min(per_line, nc - k * per_line)
        if len(line) < want * width - 1 or len(line.rstrip()) > want * width:
            raise CrgError(f"{len(line.rstrip())} characters; expected {want} fields of {width} characters "
                           f"({nc} values per cross section, {per_line} per line)", label, n, "road data")
        line = line.ljust(want * width)
        for j in range(want):
            f = line[j * width:(j + 1) * width]
            s = f.strip()
            if f.lstrip().startswith("*"):
                cur.append(0.0 if s == "**unused**" else math.nan)
            elif not _FIELD_OK.fullmatch(f) or not _NUMBER.fullmatch(s):
                raise CrgError(f"field {j + 1} {f!r} is not a number; expected a {width}-character number or a "
                               f"NaN placeholder starting with '*'", label, n, f"column {j * width + 1}")
            else:
                cur.append(float(s.replace("d", "e").replace("D", "e")))
        k += 1
        if k == lines_per_row:
            rows.append(cur)
            k = 0
    if k:
        raise CrgError(f"the last cross section (from line {cur_line}) stops after {len(cur)} of {nc} values",
                       label, first_line + len(lines) - 1, "road data")
    return np.array(rows, dtype=float).reshape(-1, nc)


def _integrate_xy(phi, du, x0, y0, x_end, y_end):
    """The C reader's ``calcRefLine``: forward Euler on phi[i+1], or with both ends the backward/forward blend."""
    n = phi.size
    x = np.empty(n)
    y = np.empty(n)
    if x_end is not None and y_end is not None:
        x[-1], y[-1] = x_end, y_end
        for i in range(n - 1, 0, -1):
            x[i - 1] = x[i] - du * math.cos(phi[i])
            y[i - 1] = y[i] - du * math.sin(phi[i])
        x[0], y[0] = x0, y0
        for i in range(n - 1):
            fr = (i + 1) / (n - 1)
            x[i + 1] = (1 - fr) * (x[i] + du * math.cos(phi[i + 1])) + fr * x[i + 1]
            y[i + 1] = (1 - fr) * (y[i] + du * math.sin(phi[i + 1])) + fr * y[i + 1]
        return x, y
    x[0], y[0] = x0, y0
    x[1:] = x0 + np.cumsum(du * np.cos(phi[1:]))
    y[1:] = y0 + np.cumsum(du * np.sin(phi[1:]))
    return x, y


def _integrate_z(slope, du, z0, z_end):
    """The C reader's ``calcRefLineZ`` (``slope[i+1]`` for the step from i to i+1)."""
    n = slope.size
    z = np.empty(n)
    if z_end is not None:
        z[-1] = z_end
        for i in range(n - 1, 0, -1):
            z[i - 1] = z[i] - slope[i] * du
        z[0] = z0
        for i in range(n - 2):
            fr = i / (n - 1)
            z[i + 1] = (1 - fr) * (z[i] + slope[i + 1] * du) + fr * z[i + 1]
        return z
    z[0] = z0
    z[1:] = z0 + np.cumsum(slope[1:] * du)
    return z


def read_crg(path, label=None, follow_links=True) -> RoadSurface:
    """Read an OpenCRG file (see the module docstring for what is read and how).

    Parameters
    ----------
    path : str or Path
        The ``.crg`` file (at most :data:`MAX_CRG_BYTES`).
    label : str, optional
        File name used in messages (default: ``path``).
    follow_links : bool
        False: refuse a symbolic link (the measurement-set loader passes resolved paths).

    Returns
    -------
    RoadSurface

    Raises
    ------
    CrgError
        (a :class:`linveh.io.MeasurementError`, a ``ValueError``) naming the file, the line (or the
        binary block's byte range) and the key: unknown section or ``$ROAD_CRG`` key, a key twice, a
        value that is not a number, a bad format or channel definition, inconsistent long sections,
        missing ``REFERENCE_LINE_INCREMENT``, a text field that is not a number, a cross section with
        too few values, a cut binary block (expected and actual bytes), NaN in a reference-line channel.
    """
    label = str(path) if label is None else label
    raw = read_bytes(path, label, MAX_CRG_BYTES, follow_links)
    m = re.search(rb"(?m)^\$\$\$\$[^\n]*\n?", raw)
    head_bytes = raw if m is None else raw[:m.start()]
    head = head_bytes.decode("latin-1")
    if not head.lstrip().upper().startswith("$CT"):
        raise CrgError("does not start with the $CT header section; expected an OpenCRG file", label, 1, "$CT")
    h = _parse_header(head, label)
    if m is None:
        raise CrgError("no '$$$$' separator line before the road data; expected an OpenCRG file with road data",
                       label, head.count("\n") + 1, "$$$$")
    if "$ROAD_CRG" not in h["sections"] or "$KD_DEFINITION" not in h["sections"]:
        miss = "$ROAD_CRG" if "$ROAD_CRG" not in h["sections"] else "$KD_DEFINITION"
        raise CrgError("missing section; a file with road data needs $ROAD_CRG and $KD_DEFINITION", label,
                       None, miss)
    road = h["road"]
    if "reference_line_increment" not in road:
        raise CrgError("missing key; $ROAD_CRG must give the cross-section spacing (m)", label, None,
                       "REFERENCE_LINE_INCREMENT")
    du = road["reference_line_increment"]
    if not du > 0:
        raise CrgError(f"{_g(du)}: expected a spacing > 0 m", label, h["road_lines"]["reference_line_increment"],
                       "REFERENCE_LINE_INCREMENT")
    if not h["defs"]:
        raise CrgError("no 'D:' channel definitions", label, None, "$KD_DEFINITION")
    kinds, v, order = _channels(h["defs"], road, label)
    f = h["fmt"] or "KRBI"
    width = {("F", "R"): 10, ("F", "D"): 20, ("B", "R"): 4, ("B", "D"): 8}[(f[2], f[1])]
    nc = len(kinds)
    u0 = road.get("reference_line_start_u", 0.0)
    nu_end = None
    if "reference_line_end_u" in road:
        span = (road["reference_line_end_u"] - u0) / du
        if not math.isfinite(span) or span > MAX_CRG_BYTES:
            raise CrgError(f"{_g(road['reference_line_end_u'])} m: {_g(span)} increments of {_g(du)} m from "
                           f"START_U {_g(u0)} m; expected at most {MAX_CRG_BYTES} cross sections (what a file of "
                           f"the stated size limit can hold)", label, h["road_lines"]["reference_line_end_u"],
                           "REFERENCE_LINE_END_U")
        nu_end = int(round(span)) + 1
        if nu_end < 2 or abs(span - round(span)) > 1e-6 * max(1.0, abs(span)):
            raise CrgError(f"{_g(road['reference_line_end_u'])} m is not START_U + a whole number (>= 1) of "
                           f"increments of {_g(du)} m from {_g(u0)} m", label,
                           h["road_lines"]["reference_line_end_u"], "REFERENCE_LINE_END_U")
    data = raw[m.end():]
    first_line = head.count("\n") + 2
    if f[2] == "B":
        arr = _read_binary(data, nc, width, f[0] == "L", nu_end, label, m.end())
    else:
        arr = _read_text_data(data.decode("latin-1"), nc, width, first_line, label)
        if nu_end is not None and arr.shape[0] != nu_end:
            raise CrgError(f"{arr.shape[0]} cross sections of road data; expected {nu_end} (from START_U "
                           f"{_g(u0)} to END_U {_g(road['reference_line_end_u'])} m every {_g(du)} m)",
                           label, None, "REFERENCE_LINE_END_U")
    nu = arr.shape[0]
    if nu < 2:
        raise CrgError(f"{nu} cross section(s); expected at least 2", label, None, "road data")
    kinds_a = np.array(kinds)
    zcols = np.flatnonzero(kinds_a == "z")
    z = arr[:, zcols][:, order]
    u = u0 + du * np.arange(nu)
    big = np.abs(np.nan_to_num(z, nan=0.0)) > MAX_ABS_Z_M
    if big.any():
        i, j = (int(x) for x in np.argwhere(big)[0])
        raise CrgError(f"elevation {_g(z[i, j])} m at cross section {i + 1} (u = {_g(u0 + du * i)} m), long section "
                       f"v = {_g(v[j])} m: outside the accepted range ±{_g(MAX_ABS_Z_M)} m (elevations on Earth; "
                       f"linveh's profile height limit)", label, None, "road data")
    for name, a, key in (("cross sections", u, "REFERENCE_LINE_START_U/INCREMENT"),
                         ("long sections", v, "LONG_SECTION_V_RIGHT/LEFT/INCREMENT")):
        if not (np.all(np.isfinite(a)) and np.all(np.diff(a) > 0)):
            raise CrgError(f"the {name}' positions ({_g(a[0])} to {_g(a[-1])} m) are not finite and distinct in "
                           f"double precision; expected increasing positions in m", label, None, key)

    def channel(name):
        idx = np.flatnonzero(kinds_a == name)
        if not idx.size:
            return None
        col = arr[:, idx[0]].copy()
        start = 1 if name in ("phi", "slope") else 0       # the C reader never uses their first row
        bad = np.flatnonzero(~np.isfinite(col[start:]))
        if bad.size:
            raise CrgError(f"NaN in the reference line {name} channel at cross section {bad[0] + start + 1} "
                           f"(u = {_g(u[bad[0] + start])} m); expected a number in every cross section",
                           label, None, f"D:reference line {name}")
        return col

    phi_c, slope_c, bank_c = channel("phi"), channel("slope"), channel("banking")
    phi0 = road.get("reference_line_start_phi", 0.0)
    if phi_c is None:
        phi = np.full(nu, phi0)
    else:
        phi = phi_c
        phi[0] = phi0
    x0, y0 = road.get("reference_line_start_x", 0.0), road.get("reference_line_start_y", 0.0)
    if phi_c is None:
        x = x0 + du * np.arange(nu) * math.cos(phi0)
        y = y0 + du * np.arange(nu) * math.sin(phi0)
    else:
        x, y = _integrate_xy(phi, du, x0, y0, road.get("reference_line_end_x"), road.get("reference_line_end_y"))
    z0 = road.get("reference_line_start_z", 0.0)
    s0 = road.get("reference_line_start_s", 0.0)
    if slope_c is None and s0 == 0.0:
        ref_z = np.full(nu, z0)
    else:
        slope = slope_c if slope_c is not None else np.full(nu, s0)
        ref_z = _integrate_z(slope, du, z0, road.get("reference_line_end_z"))
    bank = bank_c if bank_c is not None else np.full(nu, road.get("reference_line_start_b", 0.0))
    sha = hashlib.sha256(raw).hexdigest()
    for a in (u, v, z, phi, ref_z, bank, x, y):
        a.setflags(write=False)
    return RoadSurface(u_m=u, v_m=v, z_m=z, phi_rad=phi, ref_z_m=ref_z, bank=bank, x_m=x, y_m=y, fmt=f,
                       header=dict(road), comments=tuple(h["comments"]), notes=tuple(h["notes"]),
                       options=h["options"], modifiers=h["modifiers"], projection=h["projection"],
                       channels=tuple(d for _, d in h["defs"]),
                       source=f"OpenCRG file {os.path.basename(label)} (SHA-256 {sha[:16]}...)",
                       name=Path(label).stem, sha256=sha)


def belgian_block() -> RoadSurface:
    """The Belgian-block survey shipped with linveh (``linveh/data/opencrg/belgian_block.crg``).

    A photogrammetric survey of the Belgian-block section of the Stuttgart-Untertürkheim test
    track (DaimlerChrysler research, 1997-2000), from the OpenCRG distribution (Apache-2.0; see
    ``NOTICE``, ``LICENSE`` and ``PROVENANCE.md`` beside it): 10 m × 3.4 m on a curved reference line,
    1 cm grid, KRBI, NaN at its borders.
    """
    from importlib import resources
    res = resources.files("linveh").joinpath("data", "opencrg", BELGIAN_BLOCK)
    with resources.as_file(res) as p:
        return read_crg(p, label=f"linveh/data/opencrg/{BELGIAN_BLOCK}")


# ----------------------------------------------------------------------------- writing
def _as_surface(obj, v_m):
    if isinstance(obj, RoadSurface):
        return obj
    prs = (obj,) if isinstance(obj, Profile) else tuple(obj)
    if not prs or not all(isinstance(p, Profile) for p in prs):
        raise ArgumentError("surface_or_profiles: expected a RoadSurface, a Profile or a sequence of Profiles, "
                            f"got {type(obj).__name__}")
    p0 = prs[0]
    for p in prs[1:]:
        if p.n != p0.n or abs(p.spacing_ft - p0.spacing_ft) > 1e-12 * p0.spacing_ft:
            raise ArgumentError("surface_or_profiles: the profiles must share the number of points and the spacing")
    if v_m is None:
        if len(prs) == 1:
            v_m = (-0.5, 0.5)
            zs = [p0.z_ft, p0.z_ft]
        else:
            raise ArgumentError("v_m: give the lateral position (m, left positive) of each profile")
    if len(prs) > 1 or v_m is not None:
        vv = np.asarray(v_m, float).ravel()
        zs = [p.z_ft for p in prs] if len(prs) == vv.size else zs if len(prs) == 1 and vv.size == 2 else None
        if zs is None or not np.all(np.isfinite(vv)) or np.any(np.diff(vv) <= 0):
            raise ArgumentError(f"v_m: expected {len(prs)} increasing lateral positions (m, left positive), got "
                                f"{_g(v_m)}")
    z = np.column_stack(zs) * M_PER_FT
    du = p0.spacing_ft * M_PER_FT
    nu = p0.n
    u = p0.x0_ft * M_PER_FT + du * np.arange(nu)
    zeros = np.zeros(nu)
    return RoadSurface(u_m=u, v_m=vv, z_m=z, phi_rad=zeros, ref_z_m=zeros, bank=zeros, x_m=du * np.arange(nu),
                       y_m=zeros,
                       comments=(f"linveh profiles {', '.join(p.name for p in prs)}",
                                 *(f"{p.name}: {p.source}" for p in prs)), name=p0.name)


def _fmt_field(x, width):
    if not math.isfinite(x):
        return "*missing*".ljust(width, "*")
    s = f"{x:{width}.{width - 7}e}" if width == 20 else f"{x:10.3e}"
    if len(s) > width:
        raise ArgumentError(f"surface_or_profiles: {x!r} does not fit {width} characters")
    return s


def write_crg(surface_or_profiles, path, fmt="KDBI", v_m=None, comments=(), overwrite=False):
    """Write a road surface (or linveh profiles) as an OpenCRG file that :func:`read_crg` reads back.

    Parameters
    ----------
    surface_or_profiles : RoadSurface, Profile or sequence of Profile
        A surface (its grid, headings, slope as the reference-line elevation, banking), or profiles
        (ft; one is written as two identical long sections at v = ±0.5 m; several need ``v_m``) on a
        straight reference line starting at u = x0.
    path : str or Path
        The file to write (refused if it exists, unless ``overwrite``).
    fmt : {"KDBI", "KRBI", "LDFI", "LRFI"}
        KDBI (float64) reads back bit for bit; KRBI rounds to float32 (~7 digits); LDFI writes 13
        significant digits, LRFI 4.
    v_m : sequence of float, optional
        Lateral positions (m, left positive, increasing) of the profiles.
    comments : sequence of str
        Extra ``$CT`` lines.
    overwrite : bool

    Returns
    -------
    Path
    """
    if fmt not in FORMATS:
        raise ArgumentError(f"fmt: expected one of {', '.join(FORMATS)}, got {fmt!r}")
    s = _as_surface(surface_or_profiles, v_m)
    p = Path(path)
    if p.exists() and not overwrite:
        raise FileExistsError(f"{p}: exists; pass overwrite=True to replace it")
    nu, nv = s.z_m.shape
    du = s.du_m
    phi_chan = not s.straight
    ref = np.asarray(s.ref_z_m, float)
    slope_chan = bool(np.any(ref != ref[0]))
    bank_chan = bool(np.any(s.bank != s.bank[0]))
    uniform_v = nv > 2 and np.allclose(np.diff(s.v_m), (s.v_m[-1] - s.v_m[0]) / (nv - 1), rtol=0, atol=1e-12)
    lines = ["$CT"]
    lines += [(" " + c if c.startswith("$") else c).replace("\n", " ")
              for c in (*s.comments, *comments)] or ["linveh road surface"]
    lines += ["$", "$ROAD_CRG"]

    def kv(key, val):
        lines.append(f"{key.upper():<26}= {val!r}")
    kv("reference_line_start_u", float(s.u_m[0]))
    kv("reference_line_end_u", float(s.u_m[-1]))
    kv("reference_line_increment", du)
    kv("reference_line_start_x", float(s.x_m[0]))
    kv("reference_line_start_y", float(s.y_m[0]))
    kv("reference_line_start_phi", float(s.phi_rad[0]))
    kv("reference_line_start_z", float(ref[0]))
    if phi_chan:
        kv("reference_line_end_phi", float(s.phi_rad[-1]))
    if not bank_chan and s.bank[0] != 0:
        kv("reference_line_start_b", float(s.bank[0]))
    slope = np.zeros(nu)
    if slope_chan:
        slope[1:] = np.diff(ref) / du
    if uniform_v:
        kv("long_section_v_right", float(s.v_m[0]))
        kv("long_section_v_left", float(s.v_m[-1]))
        kv("long_section_v_increment", float((s.v_m[-1] - s.v_m[0]) / (nv - 1)))
    # keys that do not change the geometry as read back; END_X/END_Y reproduce the C reader's blend
    passthru = [k for k in s.header if re.fullmatch(r"reference_line_(start|end)_(lon|lat|alt)|"
                                                     r"reference_line_offset_\w+", k)]
    if phi_chan and "reference_line_end_x" in s.header and "reference_line_end_y" in s.header:
        passthru += ["reference_line_end_x", "reference_line_end_y"]
    for k in passthru:
        kv(k, float(s.header[k]))
    for sec, d in (("$ROAD_CRG_OPTS", s.options), ("$ROAD_CRG_MODS", s.modifiers),
                   ("$ROAD_CRG_MPRO", s.projection)):
        if d:
            lines += ["$", sec] + [f"{k} = {val}" for k, val in d.items()]
    lines += ["$", "$KD_DEFINITION", f"#:{fmt}"]
    cols = []
    if phi_chan:
        lines.append("D:reference line phi,rad")
        cols.append(np.asarray(s.phi_rad, float))
    if slope_chan:
        lines.append("D:reference line slope,m/m")
        cols.append(slope)
    if bank_chan:
        lines.append("D:reference line banking,m/m")
        cols.append(np.asarray(s.bank, float))
    for j in range(nv):
        lines.append(f"D:long section {j + 1},m" if uniform_v else f"D:long section at v = {float(s.v_m[j])!r},m")
    lines += ["$", "$" * 72]
    head = ("\n".join(lines) + "\n").encode("latin-1", "replace")
    arr = np.column_stack(cols + [s.z_m[:, j] for j in range(nv)])
    if fmt[2] == "B":
        dt = ">f4" if fmt[1] == "R" else ">f8"
        body = arr.astype(dt).tobytes()
        pad = (-len(body)) % _RECORD
        body += np.full(pad // np.dtype(dt).itemsize, np.nan, dtype=dt).tobytes()
    else:
        width = 10 if fmt[1] == "R" else 20
        per = _RECORD // width
        out = []
        for row in arr:
            fields = [_fmt_field(float(x), width) for x in row]
            out += ["".join(fields[k:k + per]) for k in range(0, len(fields), per)]
        body = ("\n".join(out) + "\n").encode("ascii")
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_bytes(head + body)
    os.replace(tmp, p)
    return p
