"""The diagnosis's speed options never change its result: ``n_jobs`` worker processes, and the
warm starts of the equivalent linearization scoped to one diagnosis."""

import importlib.util
from pathlib import Path

import pytest

from linveh.workbench import model as wm
from linveh.workbench.diagnosis import diagnose
from linveh.workbench.synthetic import make_set

_BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_diagnosis.py"
_spec = importlib.util.spec_from_file_location("_bench_diagnosis", _BENCH)
_bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_bench)
#: The diagnosis's JSON without its timings (what must not depend on ``n_jobs``): the benchmark's own check.
_comparable = _bench._comparable


@pytest.fixture(scope="module")
def friction_set():
    """Trailer RMS values at two speeds and a shake run, hidden suspension friction (amplitude dependent:
    warm-started equivalent-linear fixed points and describing functions)."""
    return make_set("trailer", "suspension_friction", params={"friction_lb": 30.0}, seed=31, noise=0.02,
                    runs=[{"kind": "rms", "conditions": [["hard", 3.0], ["hard", 6.0]]},
                          {"kind": "shake", "levels": ["0.1in", "0.5in"]}])


@pytest.mark.slow
def test_n_jobs_gives_the_serial_result(friction_set):
    # every hypothesis (channel gains included: their classes are made at run time and cannot be
    # pickled, the workers send names and values back); the time-domain check runs in this process
    one = diagnose(friction_set, progress=False, n_jobs=1, time_check=False)
    two = diagnose(friction_set, progress=False, n_jobs=2, time_check=False)
    assert "suspension_friction" in one.selected
    assert _comparable(two) == _comparable(one)
    assert two.n_evaluations == one.n_evaluations


def test_a_diagnosis_does_not_depend_on_what_ran_before(friction_set):
    kw = dict(progress=False, candidates=["suspension_friction", "bump_stop"], time_check=False)
    first = _comparable(diagnose(friction_set, **kw))
    # leave warm starts of the same compositions and conditions behind, as another diagnosis would
    for f in (5.0, 80.0):
        m = wm.VehicleModel("trailer").with_effect("suspension_friction", friction_lb=f)
        m.predict_rms(friction_set.surfaces["hard"], 3.0)
    before = dict(wm._WARM)
    again = _comparable(diagnose(friction_set, **kw))
    assert again == first
    # the scope restores the process's store as it was
    assert wm._WARM.keys() == before.keys() and all(wm._WARM[k] is v for k, v in before.items())


def test_fresh_warm_starts_scopes_the_store():
    outer = wm._WARM
    with wm.fresh_warm_starts():
        assert wm._WARM == {} and wm._WARM is not outer and wm._WARM_LIMIT is None
        wm.merge_warm({"k": 1})
        snap = wm.warm_snapshot()
        wm.merge_warm({"j": 2})
        assert wm.warm_entries_since(snap) == {"j": 2}
    assert wm._WARM is outer and "k" not in outer and wm._WARM_LIMIT == 512


def test_n_jobs_is_checked(friction_set):
    for bad in (0, 1.5, True, "2"):
        with pytest.raises(ValueError, match="n_jobs"):
            diagnose(friction_set, progress=False, n_jobs=bad)
