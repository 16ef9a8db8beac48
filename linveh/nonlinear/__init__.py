"""Nonlinear time-domain simulation (Appendix E): tire lift-off, dynamic soil, fast PWA integrator.

* :func:`simulate` -- the seed's runs (random or actual profile, rigid or soil);
* :func:`simulate_many` -- many runs (seeds, speeds, parameter sets) stepped together;
* :func:`run` -- the shared piecewise-affine core (exact discretization per regime);
* :class:`SoilParams` -- soil model parameters (Table B-3, Appendix B, Table 2);
* :func:`vehicle_nlsys` -- the same physics as a ``control.nlsys``.
"""

from .core import run, run_batch, SimData, SimulationError
from .soil import SoilParams, table_2_check
from .simulate import simulate, simulate_many
from .nlsys import vehicle_nlsys


def __getattr__(name):
    if name == "vehicle_nlsys":
        return vehicle_nlsys
    raise AttributeError(name)


__all__ = ["simulate", "simulate_many", "run", "run_batch", "SimData", "SimulationError", "SoilParams", "table_2_check",
           "vehicle_nlsys"]
