"""Shake (laboratory sine) tests, Section 5.2 of the seed.

* :func:`shake_test` – simulate a sine test on any model (linear: frequency
  response; nonlinear: steady-state sine simulation), :func:`run_sequence`,
  :func:`seed_test_sequence` (the seed's trailer and truck sequences),
  :func:`shake_sequence` (any vehicle: the seed's or :func:`default_test_sequence`);
* :class:`ShakeResult` – gains and phases, read/written as the shake CSV;
* :func:`plot_shake` – measured points against model curves (Figures 10-18);
* :func:`diagnose_amplitude` – homogeneity, resonance per level, per-level
  linear refit and a plain-words flag (:class:`AmplitudeDiagnosis`).

Submodules: ``sequence`` (levels, sequences), ``simulate``, ``result`` (CSV),
``diagnostics``, ``plot``. Heavy imports (control, scipy, matplotlib) are lazy.
"""

from linveh.shake.sequence import (ShakeLevel, ShakeSequence, parse_level, seed_test_sequence,
                                   default_test_sequence, shake_sequence)
from linveh.shake.result import ShakeResult
import importlib


def __getattr__(name):
    where = {"shake_test": "simulate", "linear_gains": "simulate", "run_sequence": "simulate",
             "steady_sine": "simulate", "plot_shake": "plot", "diagnose_amplitude": "diagnostics",
             "AmplitudeDiagnosis": "diagnostics"}
    if name in where:
        value = getattr(importlib.import_module(f"linveh.shake.{where[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'linveh.shake' has no attribute {name!r}")


__all__ = ["ShakeLevel", "ShakeSequence", "parse_level", "seed_test_sequence", "default_test_sequence",
           "shake_sequence", "ShakeResult", "shake_test",
           "linear_gains", "run_sequence", "steady_sine", "plot_shake", "diagnose_amplitude",
           "AmplitudeDiagnosis"]
