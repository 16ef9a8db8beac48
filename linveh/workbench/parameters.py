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

Which parameters (:func:`parameter_names`): those the vehicle's description marks
identifiable (:attr:`linveh.vehicles.Vehicle.identifiable`, the parameter flag
``identify = true``) that have a positive finite value in the base model's parameters. No
vehicle is named here: any vehicle of :func:`linveh.vehicles.get_vehicle` has its own list.
For the seed's two vehicles the lists are every stiffness, damping, mass and inertia with a
non-zero value, and the geometry that changes the response:

* trailer: ``m_body, m_wheel, k_susp, c_susp, k_tire, c_tire``. Not ``I_body`` (0: the
  2-dof trailer has no pitch inertia) nor ``hitch_arm`` (it only divides the bounce
  acceleration into the pitch output, so it is indistinguishable from a pitch calibration
  gain, the ``channel_gain`` effect), nor ``g``.
* truck: the masses and inertias, ``k_susp_front/rear``, ``c_susp_front/rear`` (tied left and
  right, as the model ties them), ``k_tire``, ``c_tire`` (one value for the four tires, as in
  the model), the spring spacings ``s_front, s_rear`` and ``tire_half_track`` (roll), and
  ``a``: the c.g. position, with ``b`` tied so that the wheelbase ``a + b`` is unchanged
  (bounded so that ``b`` stays ≥ 10 % of the wheelbase). The same tie holds for any vehicle
  whose parameters are named ``a`` and ``b`` (c.g. behind the front axle, rear axle behind the
  c.g.).

A parameter's words in the report are :data:`WORDS` for the seed's names, else the
description's ``description`` of the parameter, else its name. A fitted value reads in words as "tire stiffness 1,190 lb/in instead of 915 (+30 %)"
(:meth:`ParameterHypothesis.describe`).
"""

from __future__ import annotations

import math

from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import Effect, vehicle_of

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



def is_parameter(name) -> bool:
    """Whether a hypothesis name is a parameter hypothesis (``parameter:<name>``)."""
    return isinstance(name, str) and name.startswith(PREFIX)


def parameter_names(vehicle, params=None):
    """Names of the base-model parameters a measurement can reveal (see the module docstring).

    Parameters
    ----------
    vehicle : str, Path, Vehicle, ...
        Anything :func:`linveh.vehicles.get_vehicle` takes (a shipped name, a description file).
    params : ParameterSet, optional
        The base model's parameters (default the vehicle's ``default_params()``); names
        whose value is not a positive finite number there are left out.

    Returns
    -------
    tuple of str
        In the order of :attr:`linveh.vehicles.Vehicle.identifiable`.
    """
    v = vehicle_of(vehicle)
    ps = params if params is not None else v.default_params()
    out = []
    for n in v.identifiable:
        if n in ps:
            v = ps[n].value
            if math.isfinite(v) and v > 0:
                out.append(n)
    return tuple(out)


class ParameterHypothesis(Effect):
    """"The base model's ``<name>`` is wrong": one fitted value, bounded ×0.5 … ×2 of the model's.

    Parameters
    ----------
    vehicle : str, Path, Vehicle, ...
        Anything :func:`linveh.vehicles.get_vehicle` takes.
    parameter : str
        Name in the vehicle's :class:`~linveh.params.ParameterSet` (``"k_tire"``, ...), one of
        :func:`parameter_names`.
    base : ParameterSet, optional
        The base model's parameters (default the vehicle's ``default_params()``).

    Attributes
    ----------
    vehicle : linveh.vehicles.Vehicle
        The vehicle the hypothesis belongs to (it applies to that vehicle only).
    unit : str
        The parameter's own unit (the fitted ``value`` is in it).
    """

    reveals = ("ride", "psd", "rms", "shake")
    log_params = ("value",)
    fit_grid = 7

    def __init__(self, vehicle, parameter, base=None):
        v = vehicle_of(vehicle)
        names = parameter_names(v, base)
        if parameter not in names:
            raise ValueError(f"parameter hypothesis: {parameter!r} is not a parameter the {v.name} data can "
                             f"reveal; known: {', '.join(names)}")
        ps = base if base is not None else v.default_params()
        p = ps[parameter]
        self.vehicle = v
        self.parameter = parameter
        self.name = PREFIX + parameter
        self.base_value = float(p.value)
        self.unit = p.unit
        self.words = WORDS.get(parameter) or getattr(p, "description", "") or parameter
        lo, hi = FACTOR_RANGE[0] * self.base_value, FACTOR_RANGE[1] * self.base_value
        self._tied = None
        if parameter == "a" and "b" in ps:
            wb = self.base_value + float(ps["b"].value)
            hi = min(hi, 0.9 * wb)
            self._tied = wb
        self.bounds = (lo, hi)
        self.summary = f"the model's {self.words} ({parameter}, {self.base_value:g} {self.unit}) is wrong"

    def applies_to(self, vehicle) -> bool:
        """Only to its own vehicle (same description content)."""
        v = vehicle_of(vehicle)
        return v is self.vehicle or (v.key == self.vehicle.key and v.name == self.vehicle.name)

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
    """The hypothesis ``parameter:<name>`` (the prefix is optional) of ``vehicle`` (any vehicle)."""
    par = name[len(PREFIX):] if is_parameter(name) else name
    return ParameterHypothesis(vehicle, par, base)


def parameter_hypotheses(vehicle, base=None):
    """Every parameter hypothesis of ``vehicle`` (any vehicle; list of :class:`ParameterHypothesis`)."""
    return [ParameterHypothesis(vehicle, n, base) for n in parameter_names(vehicle, base)]
