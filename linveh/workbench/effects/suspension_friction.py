"""Coulomb (inter-leaf) friction in the suspension.

Physics
-------
A leaf spring's leaves rub: a force of magnitude F (lb, per suspension corner)
opposes the suspension's compression rate, ``f = F·sign(ẋ)``. Below the
break-away force the suspension locks and the vehicle rides on its tires, so
small inputs (the hard course) see a stiffer, less damped vehicle than large ones.

* Time domain and shake simulation: the true nonlinearity, through
  ``nonlinear_options`` -> ``susp_friction_lb`` of ``linveh.nonlinear.core.run``.
* Random input (PSDs, RMS): Gaussian statistical linearization (Caughey 1963):
  for a zero-mean Gaussian rate with RMS σ_v the mean-square-optimal viscous
  equivalent is ``c_eq = E[f·ẋ]/E[ẋ²] = F·√(2/π)/σ_v``, with σ_v the predicted
  RMS suspension rate, iterated to a fixed point (``VehicleModel``).
* Sine rows of a shake test: the describing function of the elasto-plastic
  element the time domain simulates (stick spring ``k`` = ``STICK_STIFFNESS_FACTOR``
  × the suspension rate in series with the slider; Caughey 1960, bilinear
  hysteresis with a flat second branch). With X the suspension deflection
  amplitude (in) and ``x_y = F/k`` (in): for ``X <= x_y`` the element sticks,
  ``k_eq = k``, ``c_eq = 0``; otherwise, with ``cos β = 1 - 2 x_y/X``,
  ``k_eq = (k/π)(β - sin 2β / 2)`` and ``c_eq = 4F(1 - x_y/X)/(π·ω·X)`` (the
  energy ``4F(X - x_y)`` dissipated per cycle). For ``X >> x_y`` this is the
  pure Coulomb ``c_eq = 4F/(π·ω·X)``.

Source: the seed names "suspension friction (inter-leaf friction)" as a cause of
the measured-versus-linear gaps (Section 5 conclusions; Appendix C discussion of
the truck's low measured bounce on the hard course) and its MIMIC models carry
none. Equivalent linearization: Roberts & Spanos (1990), ch. 5.

Revealed by: ride/psd/rms data at two or more roughness levels or speeds (the
amplitude dependence), and shake tests at two or more levels.
"""

import math

import numpy as np

from linveh.nonlinear.core import STICK_STIFFNESS_FACTOR
from linveh.params import Parameter, ParameterSet
from linveh.workbench.hypothesis import INTERNAL_PREFIX, Effect, register


def _mask(struct):
    return np.array([not n.startswith(INTERNAL_PREFIX) for n in struct.susp], dtype=float)


def stick_stiffness(struct):
    """Stick spring (lb/in) of the friction element per suspension corner, as the time domain uses."""
    return STICK_STIFFNESS_FACTOR * np.asarray(struct.k_susp, float)


def sine_describing_function(F_lb, k_lb_in, X_in, omega_rad_s, mask=1.0):
    """Equivalent stiffness (lb/in) and damping (lb·s/in) of the elasto-plastic friction element.

    Parameters
    ----------
    F_lb : float, slip force (lb)
    k_lb_in : float or array, stick stiffness (lb/in)
    X_in : array, deflection amplitude across the element (in)
    omega_rad_s : array, drive frequency (rad/s), broadcastable with ``X_in``
    mask : array, 1 where the element exists

    Returns
    -------
    (k_eq, c_eq) : arrays broadcast to ``X_in``
    """
    X = np.maximum(np.asarray(X_in, float), 1e-15)
    k = np.broadcast_to(np.asarray(k_lb_in, float), X.shape)
    xy = F_lb / k
    slip = X > xy
    r = np.where(slip, xy / X, 1.0)
    beta = np.arccos(np.clip(1.0 - 2.0 * r, -1.0, 1.0))
    k_eq = np.where(slip, k / math.pi * (beta - 0.5 * np.sin(2.0 * beta)), k)
    c_eq = np.where(slip, 4.0 * F_lb * (1.0 - r) / (math.pi * np.asarray(omega_rad_s, float) * X), 0.0)
    return k_eq * mask, c_eq * mask


@register
class SuspensionFriction(Effect):
    """Coulomb friction F (lb) at every suspension corner (see the module docstring)."""

    name = "suspension_friction"
    reveals = ("psd", "ride", "rms", "shake")
    summary = "Coulomb friction in the suspension (equivalent viscous damping at the response level)"

    def params(self):
        return ParameterSet([Parameter("friction_lb", 20.0, "lb", "choice: start of fit", min=0.0, max=300.0,
                                       vary=True, description="Coulomb friction force per suspension corner")],
                            name=self.name)

    def neutral(self):
        return {"friction_lb": 0.0}

    def equivalent_linear(self, struct, p, level):
        F = p["friction_lb"]
        if F == 0:
            return None
        m = _mask(struct)
        if level["kind"] == "random":
            dc = F * math.sqrt(2.0 / math.pi) / level["susp_rate_rms_in_s"]
            return 0.0, dc * m
        return sine_describing_function(F, stick_stiffness(struct), level["susp_amp_in"],
                                        level["omega_rad_s"], m)

    def nonlinear_options(self, struct, p):
        return {"susp_friction_lb": p["friction_lb"]}
