"""Property-based suite of the measurement-set loader (hypothesis; issue 11).

Each example writes a valid set (trailer or truck: C, soil and profile surfaces; ride, psd,
shake and rms runs) beside an ``outside`` folder, mutates it (byte flips, truncation, other
encodings, line ends, hostile cells -- huge, NaN, inf, negative, ``１２``, ``1_000`` --, repeated
rows, header changes, JSON type swaps, huge or non-finite JSON numbers, duplicate keys, deep
nesting, unknown keys, paths escaping the folder, symlinks in and out, FIFOs, folders in place of
files), loads it and, if accepted, compares it with ``VehicleModel(vehicle)``. The properties
(``tests/_fuzz_msets.py``, shared with ``benchmarks/fuzz_measurements.py``):

* the loader accepts or raises ``MeasurementError``, nothing else;
* ``compare`` on an accepted set returns finite numbers or raises a named linveh error;
* no case takes longer than 10 s; no file outside the set folder is opened during the load (an
  audit hook on "open"); no file of the set or outside it changes (SHA-256 before and after);
  an outside file's content never appears in a message.

CI runs a fixed, derandomized budget (:data:`CI_EXAMPLES` per file kind, about 25 s in all).
The 10,000-case run::

    LINVEH_FUZZ_EXAMPLES=1430 python -m pytest tests/test_properties_io.py -q    # 7 kinds x 1430
    python benchmarks/fuzz_measurements.py --cases 10000                         # with counts
"""

import os
import random

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from _fuzz_msets import TARGETS, _mutate_bytes, problems, run_case, warm_up
from linveh.io import MeasurementError
from linveh.terrain.profile import _read_csv, parse_profile_csv

#: Examples per file kind in CI (fixed seed: derandomize).
CI_EXAMPLES = 22
_N = int(os.environ.get("LINVEH_FUZZ_EXAMPLES", CI_EXAMPLES))
_SETTINGS = settings(max_examples=_N, derandomize=True, deadline=None, database=None, print_blob=True,
                     suppress_health_check=list(HealthCheck))


@pytest.fixture(scope="module")
def fuzz_root(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    warm_up(root)
    return root


@pytest.mark.slow
@pytest.mark.parametrize("target", TARGETS)
def test_mutated_sets_give_a_set_or_a_named_error(fuzz_root, target):
    seen = {"loaded": 0, "refused": 0}

    @_SETTINGS
    @given(rng=st.randoms(use_true_random=False))
    def prop(rng):
        o = run_case(fuzz_root / target.replace("/", "_"), rng, target=target)
        assert not problems(o), problems(o)
        seen["loaded" if o.loaded else "refused"] += 1
        assert o.loaded or o.load_error

    prop()
    assert seen["refused"] > 0                    # the mutations do reach the checks


_SEED_PROFILE = _read_csv("hard_left.csv")


@_SETTINGS
@given(rng=st.randoms(use_true_random=False), n=st.integers(1, 3))
def test_mutated_profile_csv_parses_or_names_the_problem(rng, n):
    data = _SEED_PROFILE.encode()
    for _ in range(n):
        data = _mutate_bytes(data, rng)
    text = data.decode("utf-8", "replace") if rng.random() < 0.5 else data.decode("latin-1")
    try:
        x, z, flags = parse_profile_csv(text, "p.csv")
    except MeasurementError as exc:
        assert str(exc).startswith("p.csv")
    else:
        assert x.size == z.size == len(flags) >= 4


def test_the_oracle_catches_a_read_outside(tmp_path):
    """The audit hook does see an outside open (else the property above would prove nothing)."""
    import _fuzz_msets as F
    F._install_hook()
    F._RECORD = []
    try:
        (tmp_path / "x.txt").write_text("x")
        open(tmp_path / "x.txt").close()
        assert str(tmp_path / "x.txt") in F._RECORD
    finally:
        F._RECORD = None
    o = run_case(tmp_path / "c", random.Random(3), target="rms.csv", do_compare=False)
    o.outside_reads.append("/elsewhere")
    assert problems(o) == ["read outside the set: ['/elsewhere']"]
