"""Conformance of every hypothesis (linveh.workbench.conformance.check_hypothesis).

Every catalog effect, every parameter hypothesis of both vehicles and the user effect of
``examples/custom_effect.py`` pass; deliberately broken effects fail with a message naming
the broken rule.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from linveh.params import Parameter, ParameterSet
from linveh.workbench import hypothesis
from linveh.workbench.conformance import ConformanceError, check_hypothesis
from linveh.workbench.hypothesis import Effect, catalog
from linveh.workbench.parameters import parameter_hypotheses

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "custom_effect.py"
PARAMETER_CASES = [(v, h.parameter) for v in ("trailer", "truck") for h in parameter_hypotheses(v)]


@pytest.mark.parametrize("name", sorted(catalog()))
def test_catalog_effect_conforms(name):
    rep = check_hypothesis(name)
    assert rep.passed and rep.passed_checks, str(rep)
    # every vehicle it applies to was checked: finite predictions and declared kinds on each
    for v in catalog()[name].vehicles:
        assert f"{v}: declared data kinds honoured" in rep.passed_checks, str(rep)


@pytest.mark.parametrize("vehicle,parameter", PARAMETER_CASES, ids=[f"{v}-{p}" for v, p in PARAMETER_CASES])
def test_parameter_hypothesis_conforms(vehicle, parameter):
    from linveh.workbench.parameters import parameter_hypothesis
    rep = check_hypothesis(parameter_hypothesis(vehicle, parameter))
    assert f"{vehicle}: identity at the neutral values" in rep.passed_checks, str(rep)


@pytest.fixture
def user_effect():
    """The example's StiffSuspension class, its registration undone afterwards (no leak into diagnose)."""
    before = dict(hypothesis._REGISTRY)
    spec = importlib.util.spec_from_file_location("_custom_effect_example", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    yield mod.StiffSuspension
    hypothesis._REGISTRY.clear()
    hypothesis._REGISTRY.update(before)


def test_user_effect_of_the_example_conforms(user_effect):
    rep = check_hypothesis(user_effect)
    assert {"trailer: identity at the neutral values", "truck: identity at the neutral values"} <= set(
        rep.passed_checks), str(rep)


# ----------------------------------------------------------------------------- broken effects fail
class _Factor(Effect):
    """Suspension stiffness × factor (a correct base for the broken variants)."""

    name = "test_factor"
    reveals = ("psd", "ride", "rms", "shake")
    vehicles = ("trailer",)

    def params(self):
        return ParameterSet([Parameter("factor", 1.0, "", "test", min=0.5, max=2.0, vary=True)], name=self.name)

    def neutral(self):
        return {"factor": 1.0}

    def modify_structure(self, struct, p):
        from dataclasses import replace
        return replace(struct, k_susp=np.asarray(struct.k_susp, float) * p["factor"])


class _NotIdentity(_Factor):
    def modify_structure(self, struct, p):
        return super().modify_structure(struct, {"factor": p["factor"] * 1.1})


class _UndeclaredShake(_Factor):
    reveals = ("psd", "ride", "rms")          # but the stiffness changes shake gains too


class _Blind(_Factor):
    reveals = ("psd", "ride", "rms", "shake")

    def modify_structure(self, struct, p):
        return struct                       # changes nothing anywhere


class _NaN(_Factor):
    def modify_structure(self, struct, p):
        if p["factor"] >= 2.0:
            from dataclasses import replace
            return replace(struct, k_susp=np.asarray(struct.k_susp, float) * np.nan)
        return super().modify_structure(struct, p)


class _BadDefault(_Factor):
    def params(self):
        return ParameterSet([Parameter("factor", 3.0, "", "test", min=0.5, max=2.0, vary=True)], name=self.name)


class _LaxBounds(_Factor):
    def check_values(self, values):
        return {"factor": float(dict(values).get("factor", 1.0))}      # accepts anything


def test_correct_base_passes():
    assert check_hypothesis(_Factor).passed


@pytest.mark.parametrize("cls,match", [
    (_NotIdentity, "not the identity at the neutral values"),
    (_UndeclaredShake, "changes data it does not declare"),
    (_Blind, "no value in its bounds changes them"),
    (_NaN, "not finite|raised"),
    (_BadDefault, "outside its bounds"),
    (_LaxBounds, "check_values: accepted"),
])
def test_broken_effect_fails_naming_the_rule(cls, match):
    with pytest.raises(ConformanceError, match=match):
        check_hypothesis(cls)
    rep = check_hypothesis(cls, raise_on_fail=False)
    assert not rep.passed


def test_bad_argument_is_named():
    with pytest.raises(ValueError, match="hypothesis"):
        check_hypothesis(42)
    with pytest.raises(ValueError, match="unknown effect"):
        check_hypothesis("no_such_effect")
