"""The cases of a study: full grid, explicit list or Latin hypercube, each with its own seed.

Seeds are derived from the study seed and the case itself, never from the order in
which workers pick cases up, so a study gives the same numbers serially, on local
processes or on any Dask cluster:

* ``common_random_numbers=True`` (default): the road seed of a case is
  ``SeedSequence(study_seed, spawn_key=(replicate,))``. Cases that differ only in a
  vehicle parameter, an effect or the speed drive the same random road realization
  (common random numbers: differences between them are not masked by road-to-road
  scatter), and replicates 0 … n-1 are independent realizations.
* ``common_random_numbers=False``: ``SeedSequence(study_seed, spawn_key=(replicate,
  *h))`` where ``h`` is the SHA-256 of the case's values (four 32-bit words): every
  case gets its own independent road.

The integer passed to :func:`linveh.simulate` is the first 63 bits of that
sequence's state. A case's *key* (16 hex digits of the SHA-256 of its values,
replicate included) names it in the results file; resuming matches keys.

The Latin hypercube (``sampling="lhs"``) is drawn with
``numpy.random.default_rng(SeedSequence(study_seed, spawn_key=(LHS_STREAM,)))``:
for every range, the points ``(π(i) + u_i) / n`` of a random permutation π and
uniform offsets u, mapped linearly (or logarithmically) onto [low, high].
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass

import numpy as np

from .spec import load_spec, SpecError, StudySpec

__all__ = ["LHS_STREAM", "Case", "case_key", "case_seed", "cases"]

#: ``spawn_key`` of the Latin-hypercube stream (distinct from every replicate's).
LHS_STREAM = 2 ** 31 - 1


@dataclass(frozen=True)
class Case:
    """One case of a study.

    Attributes
    ----------
    index : int
        Position in the study's enumeration (0-based).
    key : str
        16 hex digits identifying the case's values (stable across runs and machines).
    values : dict
        Variable -> value (every varied and fixed variable, ``replicate`` when replicated).
    seed : int
        Random seed of the case's random road (see the module docstring).
    """

    index: int
    key: str
    values: dict
    seed: int


def _canonical(values):
    return json.dumps(values, sort_keys=True, separators=(",", ":"), allow_nan=False)


def case_key(values) -> str:
    """16 hex digits of the SHA-256 of the case's values (canonical JSON)."""
    return hashlib.sha256(_canonical(values).encode()).hexdigest()[:16]


def case_seed(study_seed, values, common_random_numbers=True) -> int:
    """The random seed of a case (see the module docstring).

    Parameters
    ----------
    study_seed : int
        The study's seed (>= 0).
    values : dict
        The case's values (``replicate`` defaults to 0).
    common_random_numbers : bool
        Same road for cases that differ only in non-replicate values.

    Returns
    -------
    int
        A seed in [0, 2**63).
    """
    rep = int(values.get("replicate", 0))
    key = (rep,)
    if not common_random_numbers:
        rest = {k: v for k, v in values.items() if k != "replicate"}
        digest = hashlib.sha256(_canonical(rest).encode()).digest()
        key = (rep,) + tuple(int.from_bytes(digest[i:i + 4], "little") for i in range(0, 16, 4))
    state = np.random.SeedSequence(int(study_seed), spawn_key=key).generate_state(2, np.uint32)
    return int((int(state[0]) | (int(state[1]) << 32)) & (2 ** 63 - 1))


def _lhs(spec, ranges):
    """``n_samples`` Latin-hypercube points of the range variables -> list of dicts."""
    rng = np.random.default_rng(np.random.SeedSequence(spec.seed, spawn_key=(LHS_STREAM,)))
    n = spec.n_samples
    cols = {}
    for name, r in ranges.items():
        u = (rng.permutation(n) + rng.random(n)) / n
        lo, hi = r["low"], r["high"]
        x = lo * (hi / lo) ** u if r["scale"] == "log" else lo + (hi - lo) * u
        cols[name] = [float(v) for v in x]
    return [{name: cols[name][i] for name in ranges} for i in range(n)]


def _base_cases(spec):
    if spec.sampling == "list":
        return [dict(c) for c in spec.cases]
    lists = {k: v for k, v in spec.vary.items() if isinstance(v, list)}
    grid = [dict(zip(lists, combo)) for combo in itertools.product(*lists.values())]
    if spec.sampling == "grid":
        return grid
    points = _lhs(spec, {k: v for k, v in spec.vary.items() if isinstance(v, dict)})
    return [{**g, **p} for g in grid for p in points]


def cases(spec) -> list:
    """Enumerate the cases of a study.

    Parameters
    ----------
    spec : StudySpec, dict or path
        The study (validated by :func:`linveh.study.spec.load_spec`).

    Returns
    -------
    list of Case
        In enumeration order: grid in ``vary`` order (last variable fastest), then
        replicates innermost. Values are the case's variables merged over ``fixed``.
    """
    spec = spec if isinstance(spec, StudySpec) else load_spec(spec)
    order = spec.variables
    out = []
    for base in _base_cases(spec):
        for rep in range(spec.replicates):
            vals = {**spec.fixed, **base}
            if spec.replicates > 1:
                vals["replicate"] = rep
            vals = {k: vals[k] for k in order if k in vals}
            out.append(Case(index=len(out), key=case_key(vals), values=vals,
                            seed=case_seed(spec.seed, vals, spec.common_random_numbers)))
    keys = {}
    for c in out:
        if c.key in keys:
            raise SpecError("cases" if spec.sampling == "list" else "vary",
                            "distinct cases (two cases have the same values)",
                            f"cases {keys[c.key]} and {c.index}: {c.values}")
        keys[c.key] = c.index
    return out
