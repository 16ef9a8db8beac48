"""Mutated measurement sets for the property suite and the fuzz driver (one generator, one oracle).

:func:`run_case` writes a valid set (trailer or truck; C, soil and profile surfaces; ride,
psd, shake and rms runs) next to an ``outside`` folder holding a "secret" CSV, applies 1-3
random mutations drawn from ``rng`` (a :class:`random.Random`: hypothesis's ``st.randoms()`` in
the property suite, ``random.Random(seed)`` in ``benchmarks/fuzz_measurements.py``), loads the
set while an audit hook records every file opened, and, if the set is accepted, runs
``linveh.compare(mset, VehicleModel(vehicle))``. It returns an :class:`Outcome` that
:func:`problems` judges:

* load: a ``MeasurementError``, or a set; never another exception;
* compare on an accepted set: finite ``overall``, ``error_db``, ``measured`` and ``predicted``,
  or a ``ValueError`` raised by linveh's own code (a named error); never another exception;
* every case under :data:`CASE_LIMIT_S` (a SIGALRM interrupts a hang);
* no file opened during the load outside the set folder (Python's and linveh's own files
  excepted), no file of the set or of ``outside`` changed (SHA-256 before and after).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import linveh
from linveh.io import MeasurementError, load_measurements

#: Seconds allowed for one case (load + compare).
CASE_LIMIT_S = 10.0
_LINVEH_DIR = str(Path(linveh.__file__).resolve().parent)
_INTERNAL = tuple(sorted({os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix,
                                                         _LINVEH_DIR)}))

# ----------------------------------------------------------------------------- audit hook
_RECORD: list | None = None


def _audit(event, args):
    if _RECORD is not None and event == "open":
        p = args[0]
        if isinstance(p, int):
            return
        try:
            _RECORD.append(os.fsdecode(p))
        except Exception:        # noqa: BLE001 -- never disturb the code under test
            _RECORD.append(repr(p))


_HOOKED = False


def _install_hook():
    global _HOOKED
    if not _HOOKED:
        sys.addaudithook(_audit)
        _HOOKED = True


# ----------------------------------------------------------------------------- base set
def _ride(vehicle, n, rng):
    cols = ["bounce_g", "pitch_rad_s2", "wheel_g"] if vehicle == "trailer" else \
        ["bounce_g", "pitch_rad_s2", "roll_rad_s2"]
    x = np.random.default_rng(rng.randrange(2 ** 32)).standard_normal((n, len(cols))) * 0.05
    lines = ["t_s," + ",".join(cols)]
    lines += [f"{i / 100:.2f}," + ",".join(f"{v:.5g}" for v in row) for i, row in enumerate(x)]
    return "\n".join(lines) + "\n"


def _psd(vehicle):
    ch = "wheel_g" if vehicle == "trailer" else "roll_rad_s2"
    f = np.arange(0.0, 40.0, 0.25)
    psd = 1e-4 / (1.0 + (f / 3.0) ** 2)
    return "f_hz,bounce_g," + ch + "\n" + "".join(f"{a:g},{b:.5g},{2 * b:.5g}\n" for a, b in zip(f, psd))


def _shake(vehicle):
    inputs = ["tire"] if vehicle == "trailer" else ["rf", "lr"]
    rows = ["level,input,freq_hz,input_disp_pp_in,channel,gain,phase_deg"]
    for inp in inputs:
        for f in (1.0, 2.0, 4.0, 8.0):
            rows.append(f"0.1in,{inp},{f:g},0.1,bounce,{1.0 / f:.4g},{-20 * f:g}")
            rows.append(f"0.1in,{inp},{f:g},0.1,pitch,{0.5 / f:.4g},")
    return "\n".join(rows) + "\n"


def _rms(vehicle):
    third = "wheel" if vehicle == "trailer" else "roll"
    return ("surface,speed_mph,channel,rms\n"
            f"hard,3,bounce,0.04\nhard,3,{third},0.3\nsoft,6,pitch,0.2\ncourse,5,bounce,0.05\n")


def _profile(vehicle):
    x = np.arange(160) * 0.5
    z = 0.02 * np.sin(0.37 * x) + 0.01 * np.cos(1.3 * x)
    if vehicle == "trailer":
        return "x_ft,z_ft\n" + "".join(f"{a:g},{b:.6g}\n" for a, b in zip(x, z))
    zr = 0.015 * np.sin(0.23 * x + 1.0) + 0.5 * z
    return "x_ft,left_ft,right_ft\n" + "".join(f"{a:g},{b:.6g},{c:.6g}\n" for a, b, c in zip(x, z, zr))


def base_set(folder, vehicle, rng):
    """Write a valid, quickly compared set to ``folder``; return its manifest (dict) and file texts."""
    man = {"vehicle": vehicle,
           "surfaces": {"hard": {"roughness_C_ft": 1.4e-5, "notes": "hard"},
                        "soft": {"roughness_C_ft": 2.32e-4,
                                 "soil": "seed" if rng.random() < 0.5 else {"k_lb_in": 800.0, "C_s": 30.0}},
                        "course": {"profile_csv": "profiles/course.csv"}},
           "runs": [{"id": "ride-3", "kind": "ride", "surface": "hard", "speed_mph": 3.0, "csv": "ride.csv"},
                    {"id": "psd-6", "kind": "psd", "surface": "soft", "speed_mph": 6.0, "csv": "psd.csv"},
                    {"id": "lab", "kind": "shake", "csv": "shake.csv"},
                    {"id": "field", "kind": "rms", "csv": "rms.csv", "notes": {"by": ["me"]}}],
           "notes": "fuzz base set"}
    files = {"ride.csv": _ride(vehicle, 256, rng), "psd.csv": _psd(vehicle), "shake.csv": _shake(vehicle),
             "rms.csv": _rms(vehicle), "profiles/course.csv": _profile(vehicle)}
    return man, files


# ----------------------------------------------------------------------------- mutations
_HUGE_INT = "1" + "0" * 400
_TOKENS = ["", "abc", "nan", "NaN", "inf", "-inf", "Infinity", "1e308", "-1e308", "1e-308", "1e999", "0", "-0",
           "-1", "1e-9", "1e9", "１２", "1_000", "٣", "0x10", "1,5", " 1 ", "+.5", "5.", "1e5000", "\x00",
           "é", "\ufeff1", "true", "null", "[1]", '"q"', "x" * 300, "9" * 5000]
_PATHS = ["../outside/secret.csv", "{outside}/secret.csv", "/etc/passwd", "sub/../../outside/secret.csv",
          "a" * 300, "b" * 256 + ".csv", "x\x00y.csv", "C:\\secret.csv", "..\\outside\\secret.csv", "",
          "link_out.csv", "link_in.csv", "link_loop.csv", "profiles", "missing.csv", "./ride.csv",
          "profiles/../ride.csv", "fifo.csv", "/", ".", "~/x.csv", "link_dir/secret.csv"]
_JSON_VALUES = [[], {}, [1, 2], {"a": 1}, "text", "", 0, -1, 1e-9, 1e-300, 1e308, 3.5, True, False, None,
                "__RAW_HUGE__", "__RAW_NEG_HUGE__", "__RAW_NAN__", "__RAW_INF__", "__RAW_DEEP__", 10 ** 30,
                "x" * 500, "trailer", "truck", "seed", "ride", "psd", "shake", "rms", "hard", 0.1, 200.0,
                200.1, 0.09, {"k_lb_inch": 5}, {"k_lb_in": 5, "P": 6}, {"k_lb_in": 1e9}, {"m_e": 0},
                {"C_s": -1}, "１２"]
_RAW = {'"__RAW_HUGE__"': _HUGE_INT, '"__RAW_NEG_HUGE__"': "-" + _HUGE_INT, '"__RAW_NAN__"': "NaN",
        '"__RAW_INF__"': "-Infinity", '"__RAW_DEEP__"': "[" * 5000 + "]" * 5000}


def _json_paths(obj, prefix=()):
    out = [prefix]
    if isinstance(obj, dict):
        for k, v in obj.items():
            out += _json_paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out += _json_paths(v, prefix + (i,))
    return out


def _get(obj, path):
    for p in path:
        obj = obj[p]
    return obj


def _mutate_manifest(man, rng, outside):
    """A structural mutation of the manifest (in place); returns raw-text edits to apply after dumping."""
    paths = _json_paths(man)
    path = rng.choice(paths)
    op = rng.randrange(9)
    if not path:
        op = rng.choice([1, 5])
    parent = _get(man, path[:-1]) if path else None
    last = path[-1] if path else None
    if op in (0, 1, 2):                       # replace a value
        val = rng.choice(_JSON_VALUES)
        if path:
            parent[last] = val
        else:
            man["extra"] = val
    elif op == 3 and isinstance(parent, dict):  # delete a key
        del parent[last]
    elif op == 3 and isinstance(parent, list) and len(parent) > 1:
        del parent[last]
    elif op == 4:                             # path escape in a file key
        keys = [p for p in paths if p and p[-1] in ("csv", "profile_csv")]
        if keys:
            k = rng.choice(keys)
            _get(man, k[:-1])[k[-1]] = rng.choice(_PATHS).replace("{outside}", str(outside))
    elif op == 5:                             # an unknown key somewhere
        objs = [p for p in paths if isinstance(_get(man, p), dict)]
        _get(man, rng.choice(objs))[rng.choice(["speed", "Surface", "k_lb_inch", "csv_file", "x"])] = 1
    elif op == 6:                             # duplicate a key (raw text)
        objs = [p for p in paths if isinstance(_get(man, p), dict) and _get(man, p)]
        o = _get(man, rng.choice(objs))
        k = rng.choice(list(o))
        return [("dup", k)]
    elif op == 7:                             # duplicate or multiply runs
        runs = man.get("runs")
        if isinstance(runs, list) and runs:
            r = rng.choice(runs)
            runs.extend([json.loads(json.dumps(r))] * rng.choice([1, 2, 1001]))
    else:                                     # a speed / C / soil value at or beyond the ranges
        keys = [p for p in paths if p and p[-1] in ("speed_mph", "roughness_C_ft", "k_lb_in", "C_s")]
        if keys:
            k = rng.choice(keys)
            _get(man, k[:-1])[k[-1]] = rng.choice([1e-9, 0.1, 0.0999, 200, 200.0001, 1e-9 * 0.99, 1.0, 1.01,
                                                   5e-324, 1e7, 1e300, -3.0, 0.5, 100.0])
    return []


def _dump_manifest(man, raw_edits):
    text = json.dumps(man, indent=1)
    for k, v in _RAW.items():
        text = text.replace(k, v)
    for what, key in raw_edits:
        if what == "dup":
            needle = json.dumps(key) + ":"
            i = text.find(needle)
            if i >= 0:
                text = text[:i] + needle + ' "dup", ' + text[i:]
    return text


def _mutate_bytes(data, rng):
    """A byte- or line-level mutation of a file's content (bytes in, bytes out)."""
    op = rng.randrange(19)
    n = len(data)
    if op >= 16:                              # mild: most such sets are accepted, and then compared
        lines = data.split(b"\n")
        if op == 16 or len(lines) < 3:
            return b"\xef\xbb\xbf" + data.replace(b"\n", b"\r\n")
        i = rng.randrange(1, len(lines) - 1)
        cells = lines[i].split(b",")
        j = rng.randrange(len(cells))
        try:
            cells[j] = f"{float(cells[j]) * rng.uniform(0.3, 3.0):.6g}".encode()
        except ValueError:
            pass
        lines[i] = b",".join(cells)
        return b"\n".join(lines)
    if op == 0 and n:                         # flip bytes
        b = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            b[rng.randrange(n)] ^= 1 << rng.randrange(8)
        return bytes(b)
    if op == 1:                               # truncate
        return data[:rng.randrange(n + 1)]
    if op == 2:                               # encodings
        text = data.decode("utf-8", "replace")
        enc = rng.choice(["utf-16", "utf-16-be", "utf-8-sig", "latin-1", "cp1252", "utf-32"])
        if enc in ("latin-1", "cp1252"):
            text = text.replace("level", "lévél").replace("hard", "hård")
        try:
            return text.encode(enc)
        except UnicodeEncodeError:
            return text.encode("utf-8-sig")
    if op == 3:                               # line ends
        return data.replace(b"\n", rng.choice([b"\r\n", b"\r", b"\n\n", b"\r\r\n"]))
    lines = data.split(b"\n")
    if op == 4 and len(lines) > 2:            # duplicate a row
        i = rng.randrange(1, len(lines) - 1)
        lines.insert(rng.randrange(1, len(lines)), lines[i])
        return b"\n".join(lines)
    if op == 5 and len(lines) > 2:            # swap two rows
        i, j = rng.randrange(1, len(lines)), rng.randrange(1, len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        return b"\n".join(lines)
    if op in (6, 7, 8, 9) and len(lines) > 1:  # replace one cell by a hostile token
        i = rng.randrange(len(lines))
        cells = lines[i].split(b",")
        j = rng.randrange(len(cells))
        if rng.random() < 0.5:
            cells[j] = rng.choice(_TOKENS).encode("utf-8")
        else:                                 # a number of any magnitude and sign
            cells[j] = f"{rng.choice([-1, 1]) * 10 ** rng.uniform(-15, 15):.6g}".encode()
        lines[i] = b",".join(cells)
        return b"\n".join(lines)
    if op == 10:                              # a cell over csv's field limit / a long line
        return data + b"1," + b"9" * rng.choice([101, 131073, 200000]) + b"\n"
    if op == 11 and lines:                    # header changes
        h = lines[0].split(b",")
        k = rng.randrange(4)
        if k == 0:
            h.append(b"extra")
        elif k == 1 and len(h) > 1:
            del h[rng.randrange(len(h))]
        elif k == 2:
            h.append(h[0])
        else:
            h = [c.upper() for c in h]
        lines[0] = b",".join(h)
        return b"\n".join(lines)
    if op == 12:                              # insert random bytes
        i = rng.randrange(n + 1)
        return data[:i] + bytes(rng.randrange(256) for _ in range(rng.randint(1, 8))) + data[i:]
    if op == 13:                              # empty or only a header
        return rng.choice([b"", lines[0] + b"\n" if lines else b"", b"\n\n", b"\xef\xbb\xbf"])
    if op == 14 and len(lines) > 2:           # scale a whole column (units error)
        out = [lines[0]]
        col = rng.randrange(len(lines[0].split(b",")))
        f = rng.choice([1e3, 1e6, -1.0, 0.0, 1e-12, 1e300])
        for ln in lines[1:]:
            cells = ln.split(b",")
            if col < len(cells):
                try:
                    cells[col] = repr(float(cells[col]) * f).encode()
                except ValueError:
                    pass
            out.append(b",".join(cells))
        return b"\n".join(out)
    return data + b"\n"                       # a trailing blank line


def _mutate_file(folder, rel, rng, outside):
    p = folder / rel
    op = rng.randrange(10)
    if op < 7:
        if p.is_file() and not p.is_symlink():
            p.write_bytes(_mutate_bytes(p.read_bytes(), rng))
        return
    if p.exists() or p.is_symlink():
        if p.is_dir() and not p.is_symlink():
            shutil.rmtree(p)
        else:
            p.unlink()
    if op == 7:                               # a symlink leaving the set
        p.symlink_to(outside / "secret.csv")
    elif op == 8:                             # a symlink to another file of the set
        p.symlink_to(folder / rng.choice(["rms.csv", "ride.csv", "manifest.json"]))
    elif rng.random() < 0.5:
        p.mkdir()
    else:
        os.mkfifo(p)


#: What a case may mutate (``target`` of :func:`run_case`): the manifest's structure or one file.
TARGETS = ("manifest", "manifest.json", "ride.csv", "psd.csv", "shake.csv", "rms.csv", "profiles/course.csv")


def _write_case(root, rng, target=None):
    vehicle = rng.choice(["trailer", "truck"])
    folder, outside = root / "set", root / "outside"
    for d in (folder, outside):
        if d.exists():
            shutil.rmtree(d)
    (folder / "profiles").mkdir(parents=True)
    outside.mkdir()
    (outside / "secret.csv").write_text("SECRET-LINE,do-not-echo\n1,2\n")
    man, files = base_set(folder, vehicle, rng)
    for name, text in files.items():
        (folder / name).write_text(text)
    (folder / "link_in.csv").symlink_to(folder / "rms.csv")
    (folder / "link_out.csv").symlink_to(outside / "secret.csv")
    (folder / "link_dir").symlink_to(outside, target_is_directory=True)
    (folder / "link_loop.csv").symlink_to(folder / "link_loop.csv")
    os.mkfifo(folder / "fifo.csv")
    # a forced target gets one mutation; then 0-2 more anywhere
    raw = _mutate_manifest(man, rng, outside) if target == "manifest" else []
    for _ in range(rng.choice([0, 0, 0, 1]) if target else rng.choice([1, 1, 2, 3])):
        if rng.random() < 0.5:
            raw += _mutate_manifest(man, rng, outside)
    (folder / "manifest.json").write_text(_dump_manifest(man, raw))
    picks = [target] if target not in (None, "manifest") else []
    picks += [rng.choice(TARGETS[1:]) for _ in range(rng.choice([0, 0, 1, 2]))]
    for t in picks:
        p = folder / t
        if t == "manifest.json" and rng.random() < 0.7:
            if p.is_file() and not p.is_symlink():
                p.write_bytes(_mutate_bytes(p.read_bytes(), rng))
        else:
            _mutate_file(folder, t, rng, outside)
    return vehicle, folder, outside


def _hashes(*folders):
    out = {}
    for top in folders:
        for dirpath, dirnames, filenames in os.walk(top):
            for n in dirnames + filenames:
                p = os.path.join(dirpath, n)
                if os.path.islink(p):
                    out[p] = "link:" + os.readlink(p)
                elif os.path.isfile(p):
                    with open(p, "rb") as fh:
                        out[p] = hashlib.sha256(fh.read()).hexdigest()
                else:
                    out[p] = "dir" if os.path.isdir(p) else "other"
    return out


# ----------------------------------------------------------------------------- oracle
@dataclass
class Outcome:
    """What one case did."""

    vehicle: str
    loaded: bool = False
    load_error: str | None = None          # MeasurementError text
    raw: str | None = None                 # an exception that is not a named linveh error
    compare_error: str | None = None       # a named ValueError from compare
    nonfinite: str | None = None           # compare returned a non-finite number
    hang: bool = False
    seconds: float = 0.0
    outside_reads: list = field(default_factory=list)
    changed: list = field(default_factory=list)
    secret_echoed: bool = False


class _Timeout(BaseException):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def _named_linveh_error(exc):
    if not isinstance(exc, ValueError):
        return False
    tb = traceback.extract_tb(exc.__traceback__)
    return bool(tb) and os.path.realpath(tb[-1].filename).startswith(_LINVEH_DIR)


_MODELS: dict = {}


def _compare(mset):
    from linveh.effects import VehicleModel
    from linveh.workbench.comparison import compare
    if mset.vehicle not in _MODELS:
        _MODELS[mset.vehicle] = VehicleModel(mset.vehicle)
    return compare(mset, _MODELS[mset.vehicle])


def _finite_result(cmp):
    vals = [("overall", cmp.overall)]
    for c in cmp.cells:
        for k in ("error_db", "measured", "predicted"):
            vals.append((f"cell {c.get('run')} {c.get('channel')} {k}", c.get(k)))
    for name, v in vals:
        if v is None or not math.isfinite(float(v)):
            return f"{name} = {v!r}"
    return None


def run_case(root, rng, target=None, do_compare=True):
    """Build, mutate, load (and compare) one set under ``root``; return its :class:`Outcome`.

    ``target`` (one of :data:`TARGETS`) forces one mutation of that file kind.
    """
    global _RECORD
    _install_hook()
    root = Path(root)
    vehicle, folder, outside = _write_case(root, rng, target)
    before = _hashes(folder, outside)
    out = Outcome(vehicle)
    real_set = os.path.realpath(folder)
    use_alarm = hasattr(signal, "SIGALRM") and signal.getsignal(signal.SIGALRM) is not None
    if use_alarm:
        old = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, CASE_LIMIT_S)
    t0 = time.perf_counter()
    mset = None
    try:
        _RECORD = []
        try:
            mset = load_measurements(folder)
            out.loaded = True
        except MeasurementError as exc:
            out.load_error = str(exc)
            out.secret_echoed = "SECRET-LINE" in str(exc)
        finally:
            reads, _RECORD = _RECORD, None
        for p in reads:
            rp = os.path.realpath(p)
            if not (rp == real_set or rp.startswith(real_set + os.sep) or rp.startswith(_INTERNAL)):
                out.outside_reads.append(p)
        if mset is not None and do_compare:
            try:
                out.nonfinite = _finite_result(_compare(mset))
            except _Timeout:
                raise
            except Exception as exc:  # noqa: BLE001 -- classified below
                if _named_linveh_error(exc):
                    out.compare_error = f"{type(exc).__name__}: {exc}"
                else:
                    out.raw = f"compare: {type(exc).__name__}: {exc}"[:500]
    except _Timeout:
        out.hang = True
    except Exception as exc:  # noqa: BLE001 -- a raw exception of the loader is what we look for
        out.raw = f"load: {type(exc).__name__}: {exc}"[:500]
    finally:
        _RECORD = None
        if use_alarm:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
    out.seconds = time.perf_counter() - t0
    after = _hashes(folder, outside)
    out.changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    return out


def warm_up(root):
    """Load and compare a valid set once (imports and caches), outside any case's time limit."""
    import random
    for vehicle in ("trailer", "truck"):
        folder = Path(root) / "warm" / vehicle
        (folder / "profiles").mkdir(parents=True, exist_ok=True)
        man, files = base_set(folder, vehicle, random.Random(0))
        (folder / "manifest.json").write_text(json.dumps(man))
        for name, text in files.items():
            (folder / name).write_text(text)
        _compare(load_measurements(folder))


def problems(o):
    """The oracle: a list of what is wrong with an :class:`Outcome` (empty = fine)."""
    bad = []
    if o.raw:
        bad.append(f"raw exception: {o.raw}")
    if o.hang or o.seconds > CASE_LIMIT_S:
        bad.append(f"hang: {o.seconds:.1f} s")
    if o.outside_reads:
        bad.append(f"read outside the set: {o.outside_reads}")
    if o.changed:
        bad.append(f"files changed: {o.changed}")
    if o.secret_echoed:
        bad.append("an outside file's content in a message")
    return bad
