"""Parameter hypotheses: "the model's value of a physical parameter is wrong".

A measurement that disagrees with the seed's model may reveal a missing physical effect
(:mod:`linveh.workbench.effects`) or simply a wrong number in the model: a tire 30 % stiffer,
a damper 40 % softer, a heavier body. Each physical parameter of the base model that a
measurement could reveal is a hypothesis of its own, named ``parameter:<name>`` with the
:class:`~linveh.params.ParameterSet`'s name (``parameter:k_tire``, ``parameter:c_susp``,
``parameter:k_susp_front``, ...), with one fitted parameter ``value`` in the parameter's own
unit, bounded physically to ×0.5 … ×2 of the model's value (fitted on a log scale, so that
halving and doubling are equally far from the start). It is an
:class:`~linveh.workbench.hypothesis.Effect` whose only hook is ``modify_params``, so it is
fitted, scored, ranked and checked exactly like an effect (a user's own included).

Which parameters (:func:`parameter_names`): every stiffness, damping, mass and inertia of
:func:`linveh.models.default_params` with a non-zero value, and the geometry that changes the
response:

* trailer: ``m_body, m_wheel, k_susp, c_susp, k_tire, c_tire``. Not ``I_body`` (0: the
  2-dof trailer has no pitch inertia) nor ``hitch_arm`` (it only divides the bounce
  acceleration into the pitch output, so it is indistinguishable from a pitch calibration
  gain, the ``channel_gain`` effect), nor ``g``.
* truck: the masses and inertias, ``k_susp_front/rear``, ``c_susp_front/rear`` (tied left and
  right, as the model ties them), ``k_tire``, ``c_tire`` (one value for the four tires, as in
  the model), the spring spacings ``s_front, s_rear`` and ``tire_half_track`` (roll), and
  ``a``: the c.g. position, with ``b`` tied so that the wheelbase ``a + b`` is unchanged
  (bounded so that ``b`` stays ≥ 10 % of the wheelbase).

A fitted value reads in words as "tire stiffness 1,190 lb/in instead of 915 (+30 %)"
(:meth:`ParameterHypothesis.describe`).
"""

from __future__ import annotations

import math

from linveh import models
from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect

__all__ = ["ParameterHypothesis", "parameter_names", "parameter_hypotheses", "parameter_hypothesis",
           "PREFIX", "is_parameter", "WORDS"]

#: Name prefix of a parameter hypothesis.
PREFIX = "parameter:"
#: Physical range of a parameter hypothesis: factors on the model's value.
FACTOR_RANGE = (0.5, 2.0)

#: Plain words of each parameter (for the report text).
WORDS = {
    "m_body": "body mass", "m_wheel": "wheel (axle) mass", "k_susp": "suspension stiffness",
    "c_susp": "suspension damping", "k_tire": "tire stiffness", "c_tire": "tire damping",
    "I_pitch": "body pitch inertia", "I_roll": "body roll inertia", "m_axle_front": "front axle mass",
    "m_axle_rear": "rear axle mass", "I_axle_front": "front axle roll inertia",
    "I_axle_rear": "rear axle roll inertia", "k_susp_front": "front suspension stiffness",
    "k_susp_rear": "rear suspension stiffness", "c_susp_front": "front suspension damping",
    "c_susp_rear": "rear suspension damping", "s_front": "front spring half-spacing",
    "s_rear": "rear spring half-spacing", "a": "c.g. distance behind the front axle",
    "tire_half_track": "tire half-track",
}

_CANDIDATES = {
    "trailer": ("m_body", "m_wheel", "k_susp", "c_susp", "k_tire", "c_tire"),
    "truck": ("m_body", "I_pitch", "I_roll", "m_axle_front", "m_axle_rear", "I_axle_front", "I_axle_rear",
              "k_susp_front", "k_susp_rear", "c_susp_front", "c_susp_rear", "k_tire", "c_tire",
              "s_front", "s_rear", "a", "tire_half_track"),
}


def is_parameter(name) -> bool:
    """Whether a hypothesis name is a parameter hypothesis (``parameter:<name>``)."""
    return isinstance(name, str) and name.startswith(PREFIX)


def parameter_names(vehicle, params=None):
    """Names of the base-model parameters a measurement can reveal (see the module docstring).

    Parameters
    ----------
    vehicle : {"trailer", "truck"}
    params : ParameterSet, optional
        The base model's parameters (default :func:`linveh.models.default_params`); names
        whose value is not a positive finite number there are left out.

    Returns
    -------
    tuple of str
    """
    if vehicle not in _CANDIDATES:
        raise ValueError(f"parameter hypotheses: vehicle must be 'trailer' or 'truck', got {vehicle!r}")
    ps = params if params is not None else models.default_params(vehicle)
    out = []
    for n in _CANDIDATES[vehicle]:
        if n in ps:
            v = ps[n].value
            if math.isfinite(v) and v > 0:
                out.append(n)
    return tuple(out)


class ParameterHypothesis(Effect):
    """"The base model's ``<name>`` is wrong": one fitted value, bounded ×0.5 … ×2 of the model's.

    Parameters
    ----------
    vehicle : {"trailer", "truck"}
    parameter : str
        Name in the vehicle's :class:`~linveh.params.ParameterSet` (``"k_tire"``, ...).
    base : ParameterSet, optional
        The base model's parameters (default :func:`linveh.models.default_params`).
    """

    reveals = ("ride", "psd", "rms", "shake")
    log_params = ("value",)
    fit_grid = 7

    def __init__(self, vehicle, parameter, base=None):
        names = parameter_names(vehicle, base)
        if parameter not in names:
            raise ValueError(f"parameter hypothesis: {parameter!r} is not a parameter the {vehicle} data can "
                             f"reveal; known: {', '.join(names)}")
        ps = base if base is not None else models.default_params(vehicle)
        p = ps[parameter]
        self.parameter = parameter
        self.name = PREFIX + parameter
        self.vehicles = (vehicle,)
        self.base_value = float(p.value)
        self.unit = p.unit
        self.words = WORDS.get(parameter, parameter)
        lo, hi = FACTOR_RANGE[0] * self.base_value, FACTOR_RANGE[1] * self.base_value
        self._tied = None
        if parameter == "a" and "b" in ps:
            wb = self.base_value + float(ps["b"].value)
            hi = min(hi, 0.9 * wb)
            self._tied = wb
        self.bounds = (lo, hi)
        self.summary = f"the model's {self.words} ({parameter}, {self.base_value:g} {self.unit}) is wrong"

    def params(self) -> ParameterSet:
        return ParameterSet([Parameter("value", self.base_value, self.unit,
                                       f"model value {self.base_value:g} {self.unit}", min=self.bounds[0],
                                       max=self.bounds[1], vary=True)], name=self.name)

    def neutral(self):
        return {"value": self.base_value}

    def modify_params(self, params, p):
        changes = {self.parameter: float(p["value"])}
        if self._tied is not None:
            changes["b"] = self._tied - float(p["value"])
        return params.replace(**changes)

    def describe(self, value) -> str:
        """The fitted value in words: "tire stiffness 1,190 lb/in instead of 915 (+30 %)"."""
        return describe_change(self.words, float(value), self.base_value, self.unit)

    def __repr__(self):
        return f"<parameter hypothesis {self.parameter}>"


def describe_change(words, value, base, unit) -> str:
    """``"<words> <value> <unit> instead of <base> (<±x> %)"`` with thousands separators."""
    return f"{words} {_num(value)} {unit} instead of {_num(base)} ({(value / base - 1.0):+.0%})".replace("%", " %")


def _num(x):
    """A plain number with about three significant digits and thousands separators (1,190; 16.2; 0.363)."""
    x = float(x)
    if abs(x) >= 100:
        return f"{x:,.0f}"
    return f"{x:.3g}"


def parameter_hypothesis(vehicle, name, base=None) -> ParameterHypothesis:
    """The hypothesis ``parameter:<name>`` (the prefix is optional) of ``vehicle``."""
    par = name[len(PREFIX):] if is_parameter(name) else name
    return ParameterHypothesis(vehicle, par, base)


def parameter_hypotheses(vehicle, base=None):
    """Every parameter hypothesis of ``vehicle`` (list of :class:`ParameterHypothesis`)."""
    return [ParameterHypothesis(vehicle, n, base) for n in parameter_names(vehicle, base)]
