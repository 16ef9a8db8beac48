"""The compiled stepping kernel (numba) equals the numpy loop of linveh.nonlinear.core in every regime."""

import numpy as np
import pytest

from linveh.data.seed_values import C_SIMULATION
from linveh.models import structure
from linveh.nonlinear import core, simulate, run
from linveh.nonlinear.soil import seed_soil
from linveh.vehicles import get_vehicle

pytest.importorskip("numba")

C = C_SIMULATION["soft"]

#: Each case names the regimes it must visit: (element class, mode) pairs.
CASES = {
    "trailer soil: yield and recovery": (
        dict(vehicle="trailer", speed=3.0, surface=C, soil="seed", seed=1),
        [("SoilElement", 0), ("SoilElement", 1)]),
    "trailer rigid, rough: lift-off": (
        dict(vehicle="trailer", speed=6.0, surface=16 * C, seed=2),
        [("TireContact", 1)]),
    "truck soil: following tires on the delayed memory": (
        dict(vehicle="truck", speed=6.0, surface=8 * C, soil="seed", seed=3),
        [("SoilElement", 1), ("TireContact", 1)]),
    "trailer friction stick/slip and bump stops": (
        dict(vehicle="trailer", speed=6.0, surface=C, seed=4, susp_friction_lb=30.0,
             bump_stop=dict(gap_in=0.15, k_lb_in=3000.0)),
        [("SuspensionFriction", 0), ("SuspensionFriction", 1), ("SuspensionFriction", 2), ("BumpStop", 1),
         ("BumpStop", 2)]),
    "truck soil, friction, bump stops (hundreds of regimes)": (
        dict(vehicle="truck", speed=6.0, surface=2 * C, soil="seed", seed=5, susp_friction_lb=40.0,
             bump_stop=dict(gap_in=0.3, k_lb_in=3000.0)),
        [("SoilElement", 1), ("SuspensionFriction", 1), ("BumpStop", 1)]),
    "trailer soil, internal step below the sample step": (
        dict(vehicle="trailer", speed=6.0, surface=4 * C, soil="seed", seed=6, dt_out=0.004, dt_int=0.0005),
        [("SoilElement", 1)]),
}

#: The simulated quantities compared, each to 1e-12 of its own peak.
CHANNELS = ("q", "qd", "qdd", "tire_force_lb", "susp_defl_in", "soil_sinkage_in", "ymax_in")


def _both(monkeypatch, f):
    """``f()`` with the compiled kernel and with the numpy loop (LINVEH_NO_NUMBA=1)."""
    monkeypatch.delenv(core.NO_NUMBA_ENV, raising=False)
    assert core.compiled()
    fast = f()
    monkeypatch.setenv(core.NO_NUMBA_ENV, "1")
    assert not core.compiled()
    ref = f()
    return fast, ref


def _assert_same(fast, ref):
    assert fast.n_events == ref.n_events and fast.n_regimes == ref.n_regimes
    np.testing.assert_array_equal(fast.modes, ref.modes)
    for name in CHANNELS:
        a, b = getattr(ref, name), getattr(fast, name)
        if a is None:
            assert b is None
            continue
        scale = np.abs(a).max(axis=1, keepdims=True)
        assert np.all(np.abs(b - a) <= 1e-12 * scale), name
    for k, y in ref.outputs.items():
        assert np.abs(fast.outputs[k] - y).max() <= 1e-12 * np.abs(y).max(), k
    # every state, internal ones included (a friction stick deflection of ~1e-3 in is the difference
    # of inch-sized terms): within 1e-12 of the largest state
    X, Y = ref.states, fast.states
    assert np.abs(Y - X).max() <= 1e-12 * np.abs(X).max()


@pytest.mark.parametrize("case", list(CASES))
def test_compiled_kernel_equals_numpy_loop(case, monkeypatch):
    kw, regimes = CASES[case]
    kw = dict(kw, duration_s=3.0, discard_s=0.5)
    args = {k: v for k, v in kw.items() if k not in ("vehicle", "speed", "surface")}
    fast, ref = _both(monkeypatch, lambda: simulate(kw["vehicle"], kw["speed"], kw["surface"], **args).sim)
    _assert_same(fast, ref)
    # the case visits the regimes it is meant to test
    sysw, _ = core.build_system(structure(kw["vehicle"]), soil=None if "soil" not in kw else seed_soil(
        get_vehicle(kw["vehicle"])), speed_mph=kw["speed"], susp_friction_lb=kw.get("susp_friction_lb"),
        bump_stop=kw.get("bump_stop"))
    kinds = [type(e).__name__ for e in sysw.elements]
    for kind, mode in regimes:
        rows = [i for i, k in enumerate(kinds) if k == kind]
        assert np.any(fast.modes[rows] == mode), (kind, mode)
    assert fast.n_events > 0


@pytest.mark.parametrize("what", ["sampled coarser than the internal step", "stationary on soil (shake)",
                                  "given initial state"])
def test_compiled_kernel_equals_numpy_loop_in_run(what, monkeypatch):
    st = structure("trailer")
    t = np.arange(0, 3.0, 0.01)
    zr = 0.5 * np.sin(2 * np.pi * 3 * t)[None, :]
    vr = (0.5 * 2 * np.pi * 3 * np.cos(2 * np.pi * 3 * t))[None, :]
    soil = seed_soil(get_vehicle("trailer"))
    kw = {"sampled coarser than the internal step": dict(soil=soil, speed_mph=4.0),
          "stationary on soil (shake)": dict(soil=soil, speed_mph=0.0, dt_int=0.0025),
          "given initial state": dict(susp_friction_lb=50.0, x0=np.r_[0.3, -0.2, 0.0, 0.0, 0.0])}[what]
    fast, ref = _both(monkeypatch, lambda: run(st, t, zr, vr, **kw))
    _assert_same(fast, ref)


def test_compiled_kernel_reports_divergence_like_the_numpy_loop(monkeypatch):
    import dataclasses
    from linveh.nonlinear.inputs import lag
    unstable = dataclasses.replace(structure("trailer"), c_susp=np.array([-400.0]))
    t = np.arange(0, 3.0, 0.001)
    z = np.zeros((1, t.size))
    z[0, 10:] = 0.5
    zr, vr = lag(t, z)
    msgs = []
    for env in (None, "1"):
        if env is None:
            monkeypatch.delenv(core.NO_NUMBA_ENV, raising=False)
        else:
            monkeypatch.setenv(core.NO_NUMBA_ENV, env)
        with pytest.raises(core.SimulationError, match="hint") as e:
            run(unstable, t, zr, vr, lift_off=False)
        msgs.append(str(e.value))
    assert msgs[0] == msgs[1]


def test_no_numba_switch(monkeypatch):
    monkeypatch.setenv(core.NO_NUMBA_ENV, "0")
    assert core.compiled()
    monkeypatch.setenv(core.NO_NUMBA_ENV, "1")
    assert not core.compiled()


def test_kept_regime_tables_are_grown_by_copy(monkeypatch):
    """A system keeps the kernel's regime tables between runs; a later run entering new regimes grows a
    copy (the kept arrays, read by other runs, are never written) and equals the numpy loop."""
    from collections import OrderedDict
    monkeypatch.setattr(core, "_SYSTEMS", OrderedDict())
    monkeypatch.delenv(core.NO_NUMBA_ENV, raising=False)
    kw = dict(soil="seed", duration_s=2.0, discard_s=0.5)
    first = simulate("trailer", 6.0, C, seed=1, **kw).sim
    (sysw, _), = core._SYSTEMS.values()
    (kept,) = sysw._tables.values()
    before = {k: kept[k].copy() for k in core._RegimeTables.SHARED}
    n_before = len(kept["table"])
    # a rough road on the same system: lift-off, regimes the kept tables do not hold
    fast, ref = _both(monkeypatch, lambda: simulate("trailer", 6.0, 16 * C, seed=2, **kw).sim)
    _assert_same(fast, ref)
    for k, a in before.items():
        np.testing.assert_array_equal(kept[k], a)
    (grown,) = sysw._tables.values()
    assert len(grown["table"]) > n_before
    # the first run again, on the grown tables: the same numbers
    monkeypatch.delenv(core.NO_NUMBA_ENV, raising=False)
    again = simulate("trailer", 6.0, C, seed=1, **kw).sim
    np.testing.assert_array_equal(again.states, first.states)
    np.testing.assert_array_equal(again.modes, first.modes)
