"""Regression tests: every public-API case of issue 11 ends in a named error or a correct result.

Each bad argument raises a :class:`linveh._validate.ArgumentError` (a ``ValueError``;
``ArgumentTypeError`` is also a ``TypeError``) whose message names the argument and
prints numbers as plain decimals -- never numpy's ``LinAlgError``, ``ZeroDivisionError``,
``IndexError`` or ``MemoryError``, and never a silent run on a NaN option.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from linveh import models, predict_psd, predict_rms, shake_test, simulate
from linveh._validate import (ArgumentError, ArgumentTypeError, MAX_SAMPLES, SPEED_MPH_LIMITS, fmt, rng)
from linveh.nonlinear.simulate import resolve_soil
from linveh.params import Parameter
from linveh.terrain import random_profile

C = 2.32e-4
SIM = dict(duration_s=0.3, discard_s=0.1)      # refused before running: the duration is irrelevant


def named(exc_info, *words):
    """The error is linveh's (not numpy's LinAlgError) and its message names every word."""
    e = exc_info.value
    assert isinstance(e, ArgumentError), f"{type(e).__name__}: {e}"
    assert not isinstance(e, np.linalg.LinAlgError)
    msg = str(e)
    for w in words:
        assert w in msg, f"{w!r} not in {msg!r}"
    assert "np.float64" not in msg and "np.int64" not in msg
    return msg


# ----------------------------------------------------------------- masses, inertias, stiffnesses
@pytest.mark.parametrize("vehicle, name", [("trailer", "m_body"), ("trailer", "m_wheel"), ("truck", "I_pitch"),
                                           ("truck", "I_roll"), ("truck", "I_axle_rear"), ("truck", "m_body"),
                                           ("trailer", "k_tire"), ("truck", "k_susp_rear"), ("truck", "a")])
def test_zero_mass_inertia_or_stiffness_is_named_before_any_solve(vehicle, name):
    with pytest.raises(ValueError) as ei:
        predict_rms(C, 10.0, vehicle=vehicle, params={name: 0.0})
    msg = named(ei, "params", name, "> 0")
    assert "Singular" not in msg
    with pytest.raises(ValueError) as ei:
        models.structure(vehicle, {name: -1.0})
    named(ei, "params", name)


def test_zero_damping_and_zero_trailer_inertia_remain_allowed():
    assert models.structure("trailer", {"I_body": 0.0}).params.value("I_body") == 0.0
    r = predict_rms(C, 10.0, params={"c_susp": 0.0})          # the tire still damps
    assert all(math.isfinite(v) and v > 0 for v in r.values())


@pytest.mark.parametrize("value, exc", [(math.nan, ArgumentError), (math.inf, ArgumentError),
                                        (True, ArgumentTypeError), ("1.63", ArgumentTypeError),
                                        ("１２", ArgumentTypeError), ("1_000", ArgumentTypeError),
                                        (None, ArgumentTypeError), ([1.0], ArgumentTypeError)])
def test_parameter_values_must_be_finite_real_numbers(value, exc):
    with pytest.raises(exc) as ei:
        models.structure("trailer", {"m_body": value})
    named(ei, "params", "m_body")
    with pytest.raises(exc):
        Parameter("k", value)


def test_unknown_parameter_lists_the_known_ones():
    with pytest.raises(ValueError) as ei:
        predict_rms(C, 10.0, params={"m_bdy": 1.0})
    named(ei, "params", "'m_bdy'", "known: m_body, m_wheel")
    with pytest.raises(ArgumentTypeError) as ei:
        models.structure("trailer", 3.0)
    named(ei, "params")


def test_parameter_bounds_are_checked():
    with pytest.raises(ValueError) as ei:
        models.structure("trailer", {"m_body": {"value": 1.0, "min": 2.0}})
    named(ei, "params", "m_body", "bounds")
    with pytest.raises(ValueError) as ei:
        models.structure("trailer", {"m_body": {"valu": 1.0}})
    named(ei, "params", "valu", "known: value")


def test_ill_conditioned_parameters_are_named():
    with pytest.raises(ValueError) as ei:
        predict_rms(C, 10.0, params={"m_body": 1e300})
    named(ei, "params")


# ----------------------------------------------------------------- speeds, roughness, frequencies
@pytest.mark.parametrize("speed", [5e-324, 1e-9, 0.0, -3.0, math.nan, math.inf, 1e300, 200.1])
@pytest.mark.parametrize("vehicle", ["truck", "trailer"])
def test_speeds_outside_the_limits_are_refused(speed, vehicle):
    with pytest.raises(ArgumentError) as ei:
        predict_rms(C, speed, vehicle=vehicle)
    named(ei, "speed")
    with pytest.raises(ArgumentError) as ei:
        predict_psd(C, speed, vehicle=vehicle)
    named(ei, "speed")


def test_speed_limits_are_inclusive_and_finite():
    for v in SPEED_MPH_LIMITS:
        r = predict_rms(C, v, vehicle="truck")
        assert all(math.isfinite(x) and x > 0 for x in r.values())


@pytest.mark.parametrize("speed", [True, False, "10", None, 1 + 2j])
def test_speed_of_the_wrong_type_is_a_type_error(speed):
    with pytest.raises(TypeError) as ei:
        predict_rms(C, speed)
    named(ei, "speed")
    with pytest.raises(TypeError):
        simulate("trailer", speed, C, **SIM)


def test_simulate_speed_true_does_not_run_at_1_mph():
    with pytest.raises(ArgumentTypeError) as ei:
        simulate("trailer", True, C, **SIM)
    named(ei, "speed", "True")


@pytest.mark.parametrize("Cv", [0.0, -1e-4, math.nan, 1e300, 1e-320, 2.0])
def test_roughness_outside_the_limits_is_refused(Cv):
    with pytest.raises(ArgumentError) as ei:
        predict_rms(Cv, 10.0)
    named(ei, "C")
    with pytest.raises(ArgumentError) as ei:
        simulate("trailer", 10.0, Cv, **SIM)
    named(ei, "surface")


@pytest.mark.parametrize("coh", [2.0, -1.5, math.nan, True, "0.5"])
def test_coherence_outside_minus_one_one_is_refused(coh):
    with pytest.raises(ValueError) as ei:
        predict_rms(C, 10.0, vehicle="truck", coherence=coh)
    named(ei, "coherence")


@pytest.mark.parametrize("f", [[1e300], [1e-300], [0.0, 1.0], [1.0, math.nan], [], [2.0, 1.0], "1"])
def test_frequency_arrays_are_finite_positive_within_limits(f):
    with pytest.raises(ValueError) as ei:
        predict_psd(C, 10.0, f_hz=f)
    named(ei, "f_hz")


def test_band_is_checked_and_memory_sized_grids_refused():
    with pytest.raises(ArgumentError) as ei:
        predict_rms(C, 10.0, band_hz=(1e-300, 1e300))
    named(ei, "band_hz")
    with pytest.raises(ArgumentError) as ei:                  # 0.1 mph truck over 1e-3..1e4 Hz: 1e7 points
        predict_rms(C, 0.1, vehicle="truck", band_hz=(1e-3, 1e4))
    named(ei, "band_hz", f"{MAX_SAMPLES:,}")


def test_messages_print_plain_decimals():
    with pytest.raises(ArgumentError) as ei:
        predict_rms(C, np.float64(-28.22))
    assert "-28.22" in named(ei, "speed")
    assert fmt(np.float64(28.22)) == "28.22" and fmt(np.int64(3)) == "3"
    assert fmt(np.array([1.5, 2.0])) == "[1.5, 2.0]"


# ----------------------------------------------------------------- simulate
def test_dt_int_larger_than_dt_out_is_named():
    with pytest.raises(ArgumentError) as ei:
        simulate("trailer", 10.0, C, dt_int=0.02, **SIM)
    named(ei, "dt_int", "dt_out")


@pytest.mark.parametrize("dt_int", [-1e-3, 0.0, math.nan, 3e-3, "1e-3", True])
def test_dt_int_negative_zero_or_not_dividing_is_named(dt_int):
    with pytest.raises(ValueError) as ei:
        simulate("trailer", 10.0, C, dt_int=dt_int, **SIM)
    named(ei, "dt_int")


def test_dt_int_dividing_dt_out_runs():
    r = simulate("trailer", 10.0, C, dt_int=5e-4, seed=1, **SIM)
    assert all(math.isfinite(v) for v in r.rms().values())


@pytest.mark.parametrize("dt_out", [1e-300, 0.0, 0.2, math.nan])
def test_dt_out_outside_its_limits_is_named(dt_out):
    with pytest.raises(ArgumentError) as ei:
        simulate("trailer", 10.0, C, dt_out=dt_out, **SIM)
    named(ei, "dt_out")


@pytest.mark.parametrize("duration", [1e9, 1e300])
def test_memory_sized_durations_are_refused_before_allocating(duration):
    with pytest.raises(ArgumentError) as ei:
        simulate("trailer", 10.0, C, duration_s=duration)
    named(ei, "duration_s", f"{MAX_SAMPLES:,}")


def test_friction_nan_is_refused_not_a_locked_suspension():
    with pytest.raises(ArgumentError) as ei:
        simulate("trailer", 10.0, C, susp_friction_lb=math.nan, **SIM)
    named(ei, "susp_friction_lb", "nan")
    with pytest.raises(ArgumentError) as ei:
        simulate("truck", 10.0, C, susp_friction_lb=[1.0, 2.0], **SIM)     # 4 elements
    named(ei, "susp_friction_lb", "fl, fr, rl, rr")


@pytest.mark.parametrize("bump, words", [({"gap_in": math.nan, "k_lb_in": 1000.0}, ("bump_stop['gap_in']", "nan")),
                                         ({"gap_in": math.nan}, ("bump_stop", "k_lb_in")),
                                         ({"gap_in": 1.0, "k_lb_in": 1e3, "gap": 2}, ("'gap'", "known: gap_in")),
                                         ({"gap_in": -1.0, "k_lb_in": 1e3}, ("bump_stop['gap_in']",)),
                                         ([1.0, 1e3], ("bump_stop", "dict"))])
def test_bump_stop_nan_missing_or_unknown_keys_are_refused(bump, words):
    with pytest.raises(ValueError) as ei:
        simulate("trailer", 10.0, C, bump_stop=bump, **SIM)
    named(ei, *words)


def test_soil_dict_with_a_typo_is_refused_listing_known_keys():
    with pytest.raises(ArgumentError) as ei:
        simulate("trailer", 10.0, C, soil={"k_lb_inch": 5}, **SIM)
    named(ei, "soil", "'k_lb_inch'", "known: m_e, c_s, P, R, rt_in")
    sp = resolve_soil("trailer", {"P": 800.0})
    assert sp.P == 800.0 and sp.R == resolve_soil("trailer", "seed").R


@pytest.mark.parametrize("seed", ["abc", 1.5, True, -1, [1, "a"]])
def test_seeds_numpy_refuses_are_named(seed):
    with pytest.raises(ArgumentTypeError) as ei:
        simulate("trailer", 10.0, C, seed=seed, **SIM)
    named(ei, "seed")
    with pytest.raises(ArgumentTypeError):
        random_profile(C, 100.0, 0.5, seed=seed)


def test_seeds_numpy_accepts_are_accepted():
    for seed in (None, 0, np.int64(3), [1, 2], np.random.SeedSequence(4), np.random.PCG64(5)):
        assert isinstance(rng(seed), np.random.Generator)
    g = np.random.default_rng(1)
    assert rng(g) is g
    a = random_profile(C, 50.0, 0.5, seed=np.int64(3)).z_ft
    b = random_profile(C, 50.0, 0.5, seed=3).z_ft
    assert np.array_equal(a, b)


def test_unknown_simulate_keyword_lists_the_known_ones():
    with pytest.raises(TypeError) as ei:
        simulate("trailer", 10.0, C, susp_frction_lb=5.0, **SIM)
    named(ei, "susp_frction_lb", "susp_friction_lb")


def test_params_with_a_structure_are_refused():
    with pytest.raises(ArgumentError) as ei:
        simulate(models.structure("trailer"), 10.0, C, params={"k_tire": 1.0}, **SIM)
    named(ei, "params")


# ----------------------------------------------------------------- shake_test
def test_shake_start_bogus_is_refused():
    with pytest.raises(ArgumentError) as ei:
        shake_test("trailer", [2.0], ["0.1in"], start="bogus")
    named(ei, "start", "'bogus'", "'ramp'")


@pytest.mark.parametrize("channels", [[], (), 3, [None]])
def test_shake_empty_or_bad_channels_are_refused(channels):
    with pytest.raises(ValueError) as ei:
        shake_test("trailer", [2.0], ["0.1in"], channels=channels)
    named(ei, "channels")


@pytest.mark.parametrize("kw, word", [(dict(susp_friction_lb=math.nan), "susp_friction_lb"),
                                      (dict(bump_stop={"gap_in": math.nan, "k_lb_in": 1.0}), "bump_stop"),
                                      (dict(lift_off="yes"), "lift_off"), (dict(progress=1), "progress"),
                                      (dict(n_tau=-1.0), "n_tau"), (dict(steps_per_period=2.5), "steps_per_period"),
                                      (dict(n_fit_period=3), "n_fit_period"), (dict(method="fast"), "method"),
                                      (dict(input=[]), "input"), (dict(input=3), "input"),
                                      (dict(params={"m_body": 0.0}), "m_body")])
def test_every_shake_argument_is_checked(kw, word):
    with pytest.raises(ValueError) as ei:
        shake_test("trailer", [2.0], ["0.1in"], **kw)
    named(ei, word)


@pytest.mark.parametrize("freqs, levels, word", [([math.nan], ["0.1in"], "freqs_hz"), ([1e-300], ["0.1in"], "freqs_hz"),
                                                 ([2.0], ["1e300in"], "levels"), ([2.0], [0.1], "levels"),
                                                 ([2.0], ["１in"], "levels")])
def test_shake_frequencies_and_levels_are_checked(freqs, levels, word):
    with pytest.raises(ValueError) as ei:
        shake_test("trailer", freqs, levels)
    named(ei, word)


def test_memory_sized_dwell_is_refused_before_allocating():
    with pytest.raises(ArgumentError) as ei:
        shake_test("trailer", [1e-3], ["0.1in"], method="simulate")
    named(ei, "freqs_hz", f"{MAX_SAMPLES:,}")


# ----------------------------------------------------------------- random_profile
def test_random_profile_refuses_memory_sized_and_bad_arguments():
    with pytest.raises(ArgumentError) as ei:
        random_profile(C, 1e15, 0.5)
    named(ei, "length_ft", f"{MAX_SAMPLES:,}")
    with pytest.raises(ArgumentError) as ei:
        random_profile(C, 1e300, 1e-300)
    named(ei, "length_ft")
    with pytest.raises(ArgumentTypeError) as ei:
        random_profile(C, 100.0, 0.5, coherence=True)
    named(ei, "coherence")


def test_shake_on_soil_passes_the_soil_through_and_refuses_a_bad_one():
    from linveh.nonlinear.soil import SoilParams
    quick = dict(method="simulate", n_fit_periods=1, settle_max_s=0.3, fit_min_s=0.1)
    r = shake_test("trailer", [3.0], ["0.1in"], soil=SoilParams.from_seed("trailer"), **quick)
    assert r.meta["start"] == "ramp" and np.all(np.isfinite(r.gain)) and len(r) == 3
    with pytest.raises(ArgumentTypeError) as ei:
        shake_test("trailer", [3.0], ["0.1in"], soil={"P": 1.0}, **quick)
    named(ei, "soil")


def test_shared_checks_refuse_inf_nan_and_wrong_types():
    from linveh._validate import options, positive, positive_array
    for bad in (math.inf, math.nan, -1.0, 0.0):
        with pytest.raises(ArgumentError, match="^x: "):
            positive_array(bad, "x")
        with pytest.raises(ArgumentError, match="^x: "):
            positive(bad, "x")
    with pytest.raises(ArgumentTypeError, match="^x: "):
        positive_array(np.array(["1"]), "x")
    with pytest.raises(ArgumentError, match="known: a, b"):
        options({"c": 1}, "opt", ("a", "b"))
    assert positive_array(2.0, "x", limits=(0.0, 3.0)) == 2.0
