"""Batched time-domain runs: simulate_many / run_batch equal the single runs; bad batches refused before work."""

import numpy as np
import pytest

from linveh.data.seed_values import C_SIMULATION
from linveh.models import structure
from linveh.nonlinear import core, simulate, simulate_many, run, run_batch

C = C_SIMULATION["soft"]
COMMON = dict(vehicle="trailer", speed=3.0, surface=C, soil="seed", duration_s=3.0, discard_s=0.5)


@pytest.fixture(params=["compiled", "numpy"])
def path(request, monkeypatch):
    if request.param == "compiled":
        pytest.importorskip("numba")
        monkeypatch.delenv(core.NO_NUMBA_ENV, raising=False)
    else:
        monkeypatch.setenv(core.NO_NUMBA_ENV, "1")
    return request.param


def _same(a, b):
    np.testing.assert_array_equal(a.outputs, b.outputs)
    np.testing.assert_array_equal(a.sim.states, b.sim.states)
    np.testing.assert_array_equal(a.sim.modes, b.sim.modes)
    assert a.sim.n_events == b.sim.n_events and a.sim.n_regimes == b.sim.n_regimes
    assert a.rms() == b.rms()


def test_batch_of_road_seeds_equals_single_runs(path):
    batch = simulate_many([{"seed": s} for s in range(5)], **COMMON)
    kw = {k: v for k, v in COMMON.items() if k not in ("vehicle", "speed", "surface")}
    for s, r in enumerate(batch):
        _same(r, simulate("trailer", 3.0, C, seed=s, **kw))


def test_batch_of_speeds_parameters_and_options_equals_single_runs(path):
    from linveh.models import default_params
    p = default_params("truck")
    stiff = p.replace(k_susp_front=1.2 * p.value("k_susp_front"))
    runs = [dict(speed=3.0), dict(speed=6.0, surface=4 * C, seed=2), dict(speed=4.0, soil={"P": 900.0}),
            dict(speed=3.0, params=stiff), dict(speed=3.0, susp_friction_lb=60.0)]
    kw = dict(vehicle="truck", surface=2 * C, soil="seed", duration_s=2.0, discard_s=0.5, seed=1,
              susp_friction_lb=40.0)
    batch = simulate_many(runs, **kw)
    for r, b in zip(runs, batch):
        a = {**kw, **r}
        _same(b, simulate(a.pop("vehicle"), a.pop("speed"), a.pop("surface"), **a))


def _no_stepping(monkeypatch):
    def fail(*a, **k):
        raise AssertionError("a member was stepped before the batch was checked")
    monkeypatch.setattr(core, "_step_compiled", fail)
    monkeypatch.setattr(core, "_step_numpy", fail)


@pytest.mark.parametrize("bad, message", [
    ({"duration_s": 4.0}, r"runs\[2\]: duration_s = 4 s, but runs\[0\] has duration_s = 3 s"),
    ({"vehicle": "truck"}, r"runs\[2\]: vehicle 'truck', but runs\[0\] has vehicle 'trailer'"),
    ({"dt_out": 0.005}, r"runs\[2\]: dt_out = 0.005 s, but runs\[0\] has dt_out = 0.01 s"),
    ({"soil": None}, r"runs\[2\]: no soil, but runs\[0\] has soil"),
    ({"susp_friction_lb": 30.0}, r"runs\[2\]: options \['susp_friction_lb'\], but runs\[0\] has options none"),
    ({"speed": float("nan")}, r"runs\[2\]: speed: .*nan"),
    ({"surface": float("nan")}, r"runs\[2\]: surface: .*nan"),
    ({"soil": {"P": float("nan")}}, r"runs\[2\]: soil: .*"),
    ({"method": "ivp"}, r"runs\[2\]: method: a batch runs method='fast' only"),
    ({"colour": "red"}, r"runs\[2\]: simulate\(\): unknown keyword argument\(s\) colour"),
])
def test_bad_batch_refused_naming_the_member_before_any_work(bad, message, monkeypatch):
    _no_stepping(monkeypatch)
    with pytest.raises((ValueError, TypeError), match=message):
        simulate_many([{"seed": 0}, {"seed": 1}, {"seed": 2, **bad}], **COMMON)


def test_bad_batch_containers_refused(monkeypatch):
    _no_stepping(monkeypatch)
    with pytest.raises(TypeError, match=r"runs\[1\]: expected a dict"):
        simulate_many([{"seed": 0}, 3], **COMMON)
    with pytest.raises(TypeError, match="runs: expected a sequence"):
        simulate_many({"seed": 0}, **COMMON)
    with pytest.raises(ValueError, match="runs: expected at least one run"):
        simulate_many([], **COMMON)
    with pytest.raises(ValueError, match=r"runs\[0\]: missing surface"):
        simulate_many([{"seed": 0}], vehicle="trailer", speed=3.0)


def _trailer_members(n=3, n_samp=2001):
    st = structure("trailer")
    t = 1e-3 * np.arange(n_samp)
    out = []
    for i in range(n):
        z = (0.3 + 0.1 * i) * np.sin(2 * np.pi * 2.5 * t)[None, :]
        v = (0.3 + 0.1 * i) * 2 * np.pi * 2.5 * np.cos(2 * np.pi * 2.5 * t)[None, :]
        out.append(dict(struct=st, t_s=t, zr_in=z, vr_in=v, susp_friction_lb=30.0 + 10 * i))
    return out


def test_run_batch_equals_run(path):
    members = _trailer_members()
    for m, b in zip(members, run_batch(members)):
        a = dict(m)
        r = run(a.pop("struct"), a.pop("t_s"), a.pop("zr_in"), a.pop("vr_in"), **a)
        np.testing.assert_array_equal(r.states, b.states)
        assert r.n_events == b.n_events > 0


def test_run_batch_refuses_other_lengths_and_nan_before_work(monkeypatch):
    _no_stepping(monkeypatch)
    members = _trailer_members()
    short = _trailer_members(1, 1501)[0]
    with pytest.raises(ValueError, match=r"members\[1\]: 1501 samples, but members\[0\] has 2001 samples"):
        run_batch([members[0], short, members[2]])
    nan = dict(members[2], zr_in=members[2]["zr_in"].copy())
    nan["zr_in"][0, 7] = np.nan
    with pytest.raises(ValueError, match=r"members\[2\]: zr_in: contains NaN"):
        run_batch([members[0], members[1], nan])
    with pytest.raises(ValueError, match=r"members\[1\]: elements .* but members\[0\] has elements"):
        run_batch([members[0], dict(members[1], susp_friction_lb=None)])
    with pytest.raises(ValueError, match=r"members\[0\]: unknown keys \['colour'\]"):
        run_batch([dict(members[0], colour=1)])


def test_batch_members_share_regimes(monkeypatch):
    pytest.importorskip("numba")
    monkeypatch.delenv(core.NO_NUMBA_ENV, raising=False)
    calls = []
    orig = core.PWASystem.regime

    def counting(self, modes, dt):
        if (tuple(modes), float(dt)) not in self._cache:
            calls.append((id(self), tuple(modes)))
        return orig(self, modes, dt)
    monkeypatch.setattr(core.PWASystem, "regime", counting)
    monkeypatch.setattr(core, "_SYSTEMS", core.OrderedDict())          # no systems kept from other tests
    batch = simulate_many([{"seed": s} for s in range(6)], **COMMON)
    visited = set()
    for r in batch:
        visited |= {tuple(m) for m in r.sim.modes.T}
    assert len(calls) == len(set(calls)) <= len(visited) + 2 * sum(r.sim.n_events for r in batch)
    assert len(calls) < sum(r.sim.n_regimes for r in batch)


def test_systems_are_kept_between_runs_by_value_only(monkeypatch):
    monkeypatch.setattr(core, "_SYSTEMS", core.OrderedDict())
    kw = {k: v for k, v in COMMON.items() if k not in ("vehicle", "speed", "surface")}
    a = simulate("trailer", 3.0, C, seed=1, **kw)
    assert len(core._SYSTEMS) == 1
    b = simulate("trailer", 3.0, C, seed=1, **kw)          # the kept system: same regimes, same result
    np.testing.assert_array_equal(a.sim.states, b.sim.states)
    assert len(core._SYSTEMS) == 1
    simulate("trailer", 4.0, C, seed=1, **kw)              # another speed: another system
    assert len(core._SYSTEMS) == 2
    # another internal step on a kept system: regimes are keyed by the step too
    c = simulate("trailer", 3.0, C, seed=1, dt_int=0.0005, **kw)
    assert len(core._SYSTEMS) == 2 and c.sim.n_regimes >= 1

    class Unhashable:                                      # an argument without a value key: never kept
        __hash__ = None

        def per_tire(self, struct):
            from linveh.nonlinear.soil import seed_soil
            from linveh.vehicles import get_vehicle
            return [seed_soil(get_vehicle("trailer"))] * len(struct.tires)
    st = structure("trailer")
    t = 1e-3 * np.arange(501)
    z = np.zeros((1, t.size))
    run(st, t, z, z, soil=Unhashable(), speed_mph=3.0)
    assert len(core._SYSTEMS) == 2
