"""The declarative description of a study (:class:`StudySpec`) and its validation.

A study is a set of *cases* (one combination of the varied values) and a list of
*outputs* computed for every case. It is written as a plain dict (or a JSON file):

.. code-block:: json

    {
      "name": "damping x speed",
      "vehicle": "trailer",
      "seed": 2026,
      "sampling": "grid",
      "replicates": 2,
      "vary": {"param.c_susp": [8, 16, 32], "speed_mph": [5, 10, 15]},
      "fixed": {"profile": "soft:center", "soil": "seed"},
      "outputs": [{"kind": "simulate", "duration_s": 25, "discard_s": 5}, "predict_rms"]
    }

Case variables (the keys of ``vary``, ``fixed`` and of each ``cases`` entry):

=========================  ==================================================================
``speed_mph``              speed, mph (> 0); required in every case (except ``diagnose``)
``C_ft``                   roughness coefficient C of a random road, ft (> 0)
``profile``                a surveyed seed profile ``"SURFACE:LANE"`` (or ``"L,R"`` pair)
``soil``                   ``null`` (rigid) or ``"seed"`` (the seed's soft-course soil)
``coherence``              coherence in [-1, 1] between the tracks in the linear predictions
``param.<name>``           a vehicle parameter named as the vehicle's ``default_params()``, within its bounds
``effect.<effect>.<par>``  a workbench effect and one of its parameters (``linveh.effects``)
``set_dir``                a measurement-set folder (the ``diagnose`` output)
``replicate``              the replicate number (made by ``replicates``; not set by hand)
=========================  ==================================================================

A case has at most one of ``C_ft`` and ``profile``; a road output needs one of them.

Sampling (``sampling``):

* ``"grid"`` — every combination of the ``vary`` lists (full factorial);
* ``"list"`` — the explicit ``cases`` (a list of dicts), each merged over ``fixed``;
* ``"lhs"`` — ``n_samples`` Latin-hypercube points of the ``vary`` entries given as
  ranges ``{"low": a, "high": b, "scale": "linear" | "log"}``, crossed with the
  ``vary`` entries given as lists. The sample is drawn from the study seed.

``replicates: n`` crosses every case with the replicate numbers 0 … n-1. How each
case's random seed is derived is described in :mod:`linveh.study.sampling`.

``vehicle`` is a shipped vehicle name or a ``.toml``/``.json`` vehicle description file
(:func:`linveh.vehicles.get_vehicle`); a relative path is taken relative to the spec file's
folder (and must stay inside it), or to the working folder for a spec given as a dict.

Every problem is reported as a :class:`SpecError` naming the key and what was expected.
"""

from __future__ import annotations

import json
import math
import numbers
from dataclasses import dataclass, field
from pathlib import Path
from linveh.vehicles import get_vehicle, shipped_vehicles
from linveh.comfort import WEIGHTINGS

__all__ = ["OUTPUT_KINDS", "SAMPLINGS", "SpecError", "StudySpec", "load_spec"]

#: Output kinds (see :mod:`linveh.study.outputs`).
OUTPUT_KINDS = ("predict_rms", "predict_psd", "simulate", "shake_test", "diagnose")
#: Sampling methods.
SAMPLINGS = ("grid", "list", "lhs")
_TOP_KEYS = {"name", "vehicle", "seed", "sampling", "n_samples", "replicates", "common_random_numbers",
             "vary", "fixed", "cases", "outputs", "batch_size"}
_PLAIN_VARS = ("speed_mph", "C_ft", "profile", "soil", "coherence", "set_dir")
#: Options each output kind accepts (key -> description of the expected value).
OUTPUT_OPTIONS = {
    "predict_rms": {"band_hz": "a pair [lo, hi] of frequencies in Hz"},
    "predict_psd": {"bands_hz": "a list of [lo, hi] bands in Hz",
                    "weighting": "an ISO 2631-1 weighting name (Wk, Wd, ...) or null"},
    "simulate": {"duration_s": "a simulated time in s", "discard_s": "a start-up time dropped in s",
                 "dt_out": "an output sample interval in s",
                 "statistics": "a list among rms, peak, separation, iso2631",
                 "weighting": "an ISO 2631-1 weighting name for iso2631 (default Wk)"},
    "shake_test": {"freqs_hz": "a list of drive frequencies in Hz",
                   "levels": "a list of shake levels such as '0.1in' or '0.3g'",
                   "input": "a driven tire name or list of names", "method": "'auto', 'frequency' or 'simulate'"},
    "diagnose": {"candidates": "a list of effect names or null"},
}
SIM_STATISTICS = ("rms", "peak", "separation", "iso2631")


class SpecError(ValueError):
    """A study description that cannot be run: names the key and what was expected."""

    def __init__(self, key, expected, got=None, source=None):
        self.key, self.expected, self.got, self.source = key, expected, got, source
        where = f"{source}: " if source else ""
        msg = f"{where}study spec key {key!r}: expected {expected}"
        if got is not None:
            msg += f", got {_show(got)}"
        super().__init__(msg)


def _show(v):
    """Plain text of a value for messages (no numpy reprs)."""
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return repr(v)
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return f"{float(v):g}"
    text = json.dumps(v, default=str) if isinstance(v, (list, dict, tuple)) else repr(v)
    return text if len(text) <= 120 else text[:117] + "..."


def _is_number(v):
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(float(v))


@dataclass(frozen=True)
class Output:
    """One output to compute per case: ``kind`` and its options (see :data:`OUTPUT_OPTIONS`)."""

    kind: str
    options: dict = field(default_factory=dict)

    def to_dict(self):
        return {"kind": self.kind, **self.options}


@dataclass(frozen=True)
class StudySpec:
    """A validated study description (build it with :func:`load_spec`).

    Attributes
    ----------
    vehicle : str
        A shipped vehicle name (``"trailer"``, ``"truck"``, ...) or the absolute path of a
        ``.toml``/``.json`` vehicle description (given relative to the spec file's folder).
    seed : int
        Study seed (>= 0): every random number of the study derives from it.
    sampling : str
        ``"grid"``, ``"list"`` or ``"lhs"``.
    vary : dict
        Variable -> list of values, or (lhs) a range dict ``{"low", "high", "scale"}``.
    fixed : dict
        Variable -> value shared by every case.
    cases : list of dict
        Explicit cases (``sampling="list"``).
    outputs : tuple of Output
    replicates : int
        Seed replicates per case (>= 1).
    n_samples : int
        Latin-hypercube points (``sampling="lhs"``).
    common_random_numbers : bool
        True (default): a case's road seed depends on the study seed and its replicate
        only, so cases that differ in a parameter drive over the same road realization.
    batch_size : int or None
        Cases per task of a parallel run (None: automatic).
    name : str
    """

    vehicle: str
    outputs: tuple
    seed: int = 0
    sampling: str = "grid"
    vary: dict = field(default_factory=dict)
    fixed: dict = field(default_factory=dict)
    cases: tuple = ()
    replicates: int = 1
    n_samples: int = 0
    common_random_numbers: bool = True
    batch_size: int | None = None
    name: str = "study"

    @property
    def variables(self):
        """Names of the per-case columns, in table order (varied first, then fixed)."""
        names = []
        if self.sampling == "list":
            for c in self.cases:
                names += [k for k in c if k not in names]
        else:
            names += list(self.vary)
        names += [k for k in self.fixed if k not in names]
        if self.replicates > 1 or "replicate" in names:
            names = [n for n in names if n != "replicate"] + ["replicate"]
        return tuple(names)

    @property
    def output_kinds(self):
        return tuple(o.kind for o in self.outputs)

    def to_dict(self):
        """The JSON-able description (``load_spec(spec.to_dict())`` gives the same spec)."""
        d = {"name": self.name, "vehicle": self.vehicle, "seed": self.seed, "sampling": self.sampling,
             "replicates": self.replicates, "common_random_numbers": self.common_random_numbers,
             "vary": self.vary, "fixed": self.fixed, "outputs": [o.to_dict() for o in self.outputs]}
        if self.sampling == "list":
            d["cases"] = [dict(c) for c in self.cases]
        if self.sampling == "lhs":
            d["n_samples"] = self.n_samples
        if self.batch_size is not None:
            d["batch_size"] = self.batch_size
        return d


def load_spec(spec) -> StudySpec:
    """Validate a study description.

    Parameters
    ----------
    spec : StudySpec, dict, str or Path
        A spec, its dict, or a JSON file of it.

    Returns
    -------
    StudySpec

    Raises
    ------
    SpecError
        Naming the key and what was expected (and the file, for a JSON file).
    FileNotFoundError
        If the file does not exist.
    """
    if isinstance(spec, StudySpec):
        return spec
    source = None
    if isinstance(spec, (str, Path)):
        source = str(spec)
        path = Path(spec)
        if not path.is_file():
            raise FileNotFoundError(f"study spec: no such file {source}")
        try:
            spec = json.loads(path.read_text(encoding="utf-8"))
        except json.JSONDecodeError as e:
            raise SpecError("(file)", f"valid JSON ({e.msg} at line {e.lineno}, column {e.colno})",
                            source=source) from None
    if not isinstance(spec, dict):
        raise SpecError("(top level)", "a JSON object (dict) describing the study", type(spec).__name__, source)
    try:
        return _validate(spec, None if source is None else Path(source).resolve().parent)
    except SpecError as e:
        if source and not e.source:
            raise SpecError(e.key, e.expected, e.got, source) from None
        raise


def _check_vehicle(vehicle, base_dir):
    """The spec's vehicle: a shipped name, or a ``.toml``/``.json`` description path (relative to the
    spec file's folder when the spec is a file), returned as the name or the resolved absolute path."""
    expected = (f"a shipped vehicle name ({', '.join(repr(n) for n in shipped_vehicles())}) or a .toml/.json "
                "vehicle description path (relative to the spec file's folder)")
    if not isinstance(vehicle, str) or not vehicle:
        raise SpecError("vehicle", expected, vehicle)
    if vehicle in shipped_vehicles():
        get_vehicle(vehicle)
        return vehicle
    if not vehicle.lower().endswith((".toml", ".json")):
        raise SpecError("vehicle", expected, vehicle)
    path = Path(vehicle)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    try:
        get_vehicle(str(path) if base_dir is None or Path(vehicle).is_absolute() else vehicle, base_dir=base_dir)
    except (ValueError, OSError) as e:
        raise SpecError("vehicle", f"{expected}; {e}", vehicle) from None
    return str(path.resolve())


def _validate(d, base_dir=None):
    unknown = sorted(set(d) - _TOP_KEYS)
    if unknown:
        raise SpecError(unknown[0], f"one of the keys {sorted(_TOP_KEYS)}", unknown[0])
    vehicle = _check_vehicle(d.get("vehicle"), base_dir)
    seed = d.get("seed", 0)
    if not isinstance(seed, numbers.Integral) or isinstance(seed, bool) or seed < 0:
        raise SpecError("seed", "an integer >= 0", seed)
    sampling = d.get("sampling", "grid")
    if sampling not in SAMPLINGS:
        raise SpecError("sampling", f"one of {list(SAMPLINGS)}", sampling)
    reps = d.get("replicates", 1)
    if not isinstance(reps, numbers.Integral) or isinstance(reps, bool) or reps < 1:
        raise SpecError("replicates", "an integer >= 1", reps)
    crn = d.get("common_random_numbers", True)
    if not isinstance(crn, bool):
        raise SpecError("common_random_numbers", "true or false", crn)
    batch = d.get("batch_size")
    if batch is not None and (not isinstance(batch, numbers.Integral) or isinstance(batch, bool) or batch < 1):
        raise SpecError("batch_size", "an integer >= 1 or null", batch)
    name = d.get("name", "study")
    if not isinstance(name, str):
        raise SpecError("name", "a string", name)
    fixed = d.get("fixed", {})
    if not isinstance(fixed, dict):
        raise SpecError("fixed", "an object of variable -> value", fixed)
    fixed = {k: _check_value(vehicle, k, v, f"fixed.{k}") for k, v in fixed.items()}
    vary = d.get("vary", {})
    if not isinstance(vary, dict):
        raise SpecError("vary", "an object of variable -> list of values (or a range for lhs)", vary)
    cases = ()
    n_samples = 0
    if sampling == "list":
        if vary:
            raise SpecError("vary", "no 'vary' with sampling 'list' (give the values in 'cases')", vary)
        raw = d.get("cases")
        if not isinstance(raw, list) or not raw:
            raise SpecError("cases", "a non-empty list of cases (objects variable -> value)", raw)
        out = []
        for i, c in enumerate(raw):
            if not isinstance(c, dict):
                raise SpecError(f"cases[{i}]", "an object of variable -> value", c)
            out.append({k: _check_value(vehicle, k, v, f"cases[{i}].{k}") for k, v in c.items()})
        cases = tuple(out)
    else:
        if "cases" in d:
            raise SpecError("cases", f"no 'cases' with sampling {sampling!r} (use sampling 'list')", "cases")
        checked = {}
        for k, v in vary.items():
            key = f"vary.{k}"
            if isinstance(v, dict):
                if sampling != "lhs":
                    raise SpecError(key, "a list of values (ranges {low, high} only with sampling 'lhs')", v)
                checked[k] = _check_range(vehicle, k, v, key)
            elif isinstance(v, list) and v:
                checked[k] = [_check_value(vehicle, k, x, f"{key}[{j}]", key) for j, x in enumerate(v)]
            else:
                raise SpecError(key, "a non-empty list of values", v)
            if k in fixed:
                raise SpecError(key, "a variable either in 'vary' or in 'fixed', not both", k)
        vary = checked
        if sampling == "lhs":
            n_samples = d.get("n_samples")
            if not isinstance(n_samples, numbers.Integral) or isinstance(n_samples, bool) or n_samples < 1:
                raise SpecError("n_samples", "an integer >= 1 (Latin-hypercube points)", n_samples)
            if not any(isinstance(v, dict) for v in vary.values()):
                raise SpecError("vary", "at least one range {low, high} to sample with sampling 'lhs'", vary)
        elif "n_samples" in d:
            raise SpecError("n_samples", "only with sampling 'lhs'", d["n_samples"])
    outputs = _check_outputs(d.get("outputs"))
    spec = StudySpec(vehicle=vehicle, outputs=outputs, seed=int(seed), sampling=sampling, vary=vary,
                     fixed=fixed, cases=cases, replicates=int(reps), n_samples=int(n_samples or 0),
                     common_random_numbers=crn, batch_size=None if batch is None else int(batch), name=name)
    _check_cases_complete(spec)
    return spec


def _check_range(vehicle, name, r, key):
    extra = sorted(set(r) - {"low", "high", "scale"})
    if extra:
        raise SpecError(f"{key}.{extra[0]}", "only 'low', 'high' and 'scale' in a range", extra[0])
    if not _numeric_var(name):
        raise SpecError(key, "a list of values: only numeric variables can be sampled from a range", r)
    lo = _check_value(vehicle, name, r.get("low"), f"{key}.low")
    hi = _check_value(vehicle, name, r.get("high"), f"{key}.high")
    if not lo < hi:
        raise SpecError(f"{key}.high", f"a value > low ({_show(lo)})", hi)
    scale = r.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise SpecError(f"{key}.scale", "'linear' or 'log'", scale)
    if scale == "log" and lo <= 0:
        raise SpecError(f"{key}.low", "a value > 0 for a log scale", lo)
    return {"low": lo, "high": hi, "scale": scale}


def _numeric_var(name):
    return name in ("speed_mph", "C_ft", "coherence") or name.startswith(("param.", "effect."))


def _check_value(vehicle, name, v, key, name_key=None):
    """Check one value of variable ``name``; returns it normalized (numbers as float).

    A bad variable name is reported at ``name_key`` (default ``key``), a bad value at ``key``.
    """
    nk = key if name_key is None else name_key
    if not isinstance(name, str) or not name:
        raise SpecError(nk, "a variable name", name)
    if name == "replicate":
        raise SpecError(nk, "no 'replicate' variable (it is made by the 'replicates' count)", name)
    if name in ("speed_mph", "C_ft"):
        if not _is_number(v) or v <= 0:
            unit = "mph" if name == "speed_mph" else "ft"
            raise SpecError(key, f"a number > 0 ({unit})", v)
        return float(v)
    if name == "coherence":
        if not _is_number(v) or not -1 <= v <= 1:
            raise SpecError(key, "a number in [-1, 1]", v)
        return float(v)
    if name == "soil":
        if v not in (None, "seed"):
            raise SpecError(key, "null (rigid ground) or 'seed' (the seed's soft-course soil)", v)
        return v
    if name == "profile":
        if not isinstance(v, str) or not v:
            raise SpecError(key, "a seed profile 'SURFACE:LANE' such as 'soft:center' (or 'L,R' pair)", v)
        _check_profile(v, key)
        return v
    if name == "set_dir":
        if not isinstance(v, str) or not v:
            raise SpecError(key, "a measurement-set folder (string path)", v)
        return v
    if name.startswith("param."):
        pname = name[len("param."):]
        veh = get_vehicle(vehicle)
        ps = veh.default_params()
        names = list(ps.keys())
        if pname not in names:
            raise SpecError(nk, f"a {veh.name} parameter named as its default_params: one of {names}", pname)
        if not _is_number(v):
            raise SpecError(key, f"a number ({ps[pname].unit})", v)
        p = ps[pname]
        lo, hi = getattr(p, "min", None), getattr(p, "max", None)
        if (lo is not None and float(v) < lo) or (hi is not None and float(v) > hi):
            raise SpecError(key, f"a value of {pname} within its bounds [{_show(lo)}, {_show(hi)}] {p.unit}", v)
        return float(v)
    if name.startswith("effect."):
        parts = name.split(".")
        if len(parts) != 3 or not all(parts):
            raise SpecError(nk, "'effect.<effect>.<param>', e.g. 'effect.suspension_friction.friction_lb'", name)
        _check_effect_param(vehicle, parts[1], parts[2], nk)
        if not _is_number(v):
            raise SpecError(key, "a number", v)
        return float(v)
    raise SpecError(nk, f"a variable among {list(_PLAIN_VARS)}, 'param.<name>' or "
                         "'effect.<effect>.<param>'", name)


def _check_profile(text, key):
    from linveh.terrain import seed_profile
    items = text.split(",")
    if len(items) > 2:
        raise SpecError(key, "one 'SURFACE:LANE' or a 'LEFT,RIGHT' pair", text)
    for it in items:
        surf, sep, lane = it.partition(":")
        if not sep:
            raise SpecError(key, "'SURFACE:LANE' such as 'soft:center'", text)
        try:
            seed_profile(surf.strip(), lane.strip())
        except ValueError as err:
            raise SpecError(key, f"a seed profile ({err})", text) from None


def _check_effect_param(vehicle, effect, par, key):
    from linveh.effects import catalog
    cat = catalog()
    if effect not in cat:
        raise SpecError(key, f"a workbench effect: one of {sorted(cat)}", effect)
    e = cat[effect]()
    veh = get_vehicle(vehicle)
    if not e.applies_to(veh):
        needs = [*getattr(e, "requires", ()), *(f"channel {c}" for c in getattr(e, "requires_channels", ()))]
        what = f"it needs {', '.join(needs)}" if needs else "it does not apply to this vehicle"
        raise SpecError(key, f"an effect that applies to the {veh.name} ({what})", effect)
    names = list(e.params().keys())
    if par not in names:
        raise SpecError(key, f"a parameter of {effect}: one of {names}", par)


def _check_outputs(raw):
    if isinstance(raw, (str, dict)):
        raw = [raw]
    if not isinstance(raw, list) or not raw:
        raise SpecError("outputs", f"a non-empty list of outputs (kinds {list(OUTPUT_KINDS)})", raw)
    out, seen = [], set()
    for i, o in enumerate(raw):
        key = f"outputs[{i}]"
        if isinstance(o, str):
            o = {"kind": o}
        if not isinstance(o, dict) or "kind" not in o:
            raise SpecError(key, "an output kind or an object {\"kind\": ..., options}", o)
        kind = o["kind"]
        if kind not in OUTPUT_KINDS:
            raise SpecError(f"{key}.kind", f"one of {list(OUTPUT_KINDS)}", kind)
        if kind in seen:
            raise SpecError(f"{key}.kind", "each output kind once", kind)
        seen.add(kind)
        opts = {k: v for k, v in o.items() if k != "kind"}
        for k, v in opts.items():
            if k not in OUTPUT_OPTIONS[kind]:
                raise SpecError(f"{key}.{k}", f"an option of {kind}: one of {sorted(OUTPUT_OPTIONS[kind])}", k)
            _check_option(kind, k, v, f"{key}.{k}")
        out.append(Output(kind, opts))
    return tuple(out)


def _band(v, key):
    if (not isinstance(v, (list, tuple)) or len(v) != 2 or not all(_is_number(x) for x in v)
            or not 0 < v[0] < v[1]):
        raise SpecError(key, "a band [lo, hi] in Hz with 0 < lo < hi", v)
    return [float(v[0]), float(v[1])]


def _check_option(kind, k, v, key):
    what = OUTPUT_OPTIONS[kind][k]
    if k == "band_hz":
        _band(v, key)
    elif k == "bands_hz":
        if not isinstance(v, list) or not v:
            raise SpecError(key, what, v)
        for j, b in enumerate(v):
            _band(b, f"{key}[{j}]")
    elif k == "weighting":
        if not (v is None and kind == "predict_psd") and v not in WEIGHTINGS:
            raise SpecError(key, f"one of {sorted(WEIGHTINGS)}" + (" or null" if kind == "predict_psd" else ""), v)
    elif k in ("duration_s", "dt_out"):
        if not _is_number(v) or v <= 0:
            raise SpecError(key, f"a number > 0 ({what})", v)
    elif k == "discard_s":
        if not _is_number(v) or v < 0:
            raise SpecError(key, "a number >= 0 (s)", v)
    elif k == "statistics":
        if not isinstance(v, list) or not v or any(s not in SIM_STATISTICS for s in v):
            raise SpecError(key, f"a non-empty list among {list(SIM_STATISTICS)}", v)
    elif k == "freqs_hz":
        if not isinstance(v, list) or not v or not all(_is_number(x) and x > 0 for x in v):
            raise SpecError(key, "a non-empty list of frequencies > 0 Hz", v)
    elif k == "levels":
        if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
            raise SpecError(key, "a non-empty list of levels such as '0.1in' or '0.3g'", v)
    elif k == "input":
        if not (isinstance(v, str) or (isinstance(v, list) and v and all(isinstance(x, str) for x in v))):
            raise SpecError(key, what, v)
    elif k == "method":
        if v not in ("auto", "frequency", "simulate"):
            raise SpecError(key, what, v)
    elif k == "candidates":
        if v is not None and not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
            raise SpecError(key, what, v)


_NEEDS_ROAD = ("predict_rms", "predict_psd", "simulate")


def _check_cases_complete(spec):
    """Every case must carry what its outputs need (checked on the variable names, not per value)."""
    kinds = set(spec.output_kinds)
    groups = [set(c) | set(spec.fixed) for c in spec.cases] if spec.sampling == "list" else \
        [set(spec.vary) | set(spec.fixed)]
    for i, names in enumerate(groups):
        where = f"cases[{i}]" if spec.sampling == "list" else "vary/fixed"
        if "C_ft" in names and "profile" in names:
            raise SpecError(where, "at most one of 'C_ft' (random road) and 'profile' (surveyed road)", "both")
        if kinds & set(_NEEDS_ROAD) and not names & {"C_ft", "profile"}:
            raise SpecError(where, f"a road ('C_ft' or 'profile') for the outputs "
                                   f"{sorted(kinds & set(_NEEDS_ROAD))}", sorted(names))
        if kinds & set(_NEEDS_ROAD) and "speed_mph" not in names:
            raise SpecError(where, f"'speed_mph' for the outputs {sorted(kinds & set(_NEEDS_ROAD))}",
                            sorted(names))
        if "diagnose" in kinds and "set_dir" not in names:
            raise SpecError(where, "'set_dir' (a measurement-set folder) for the output 'diagnose'", sorted(names))
