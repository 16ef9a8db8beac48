"""The workbench: compare a model with measurements, see where it fails, find which physical effect is missing.

Modules (one concept each):

====================  ==========================================================================
``hypothesis``        the :class:`Effect` protocol (hooks, bounded parameters) and the catalog registry
``effects/``          the catalog of physical effects, one module each
``parameters``        parameter hypotheses ``parameter:<name>`` (a wrong stiffness, damping, mass ...)
``model``             :class:`VehicleModel`: the seed's model composed with effects, and its prediction
                      engine (frequency domain, equivalent linearization, shake rows)
``comparison``        :func:`compare`: band error maps in dB with each channel's noise floor
``fitting``           bounded least squares of hypotheses on the comparison's residuals; held-out folds
``selection``         stepwise selection: every remaining hypothesis refitted at every step, backward check
``verdict``           per-cell noise, the χ² residual test, the verdict and what remains in words
``ambiguity``         "about as well", and the measurement that separates two fitted models
``uncertainty``       identifiability and 95 % intervals of fitted parameters (Jacobian, profile)
``timecheck``         the time-domain check of amplitude-dependent selections
``diagnosis``         :func:`diagnose`: orchestrates the above; :class:`Diagnosis` (JSON, words-first report)
``diagnosis_files``   what a diagnosis writes to disk (JSON, Markdown report folder)
``synthetic``         the truth generator of hidden-effect sets (time domain, independent of the hypotheses)
====================  ==========================================================================

``linveh.effects`` re-exports the user-facing names for scripts written against earlier versions.
"""

from linveh.workbench.hypothesis import Effect, catalog, get, register, SEED_BAND_HZ
from linveh.workbench.model import VehicleModel, seed_soil, with_series_soil
from linveh.workbench.comparison import Comparison, compare
from linveh.workbench.parameters import ParameterHypothesis, parameter_hypotheses
from linveh.workbench.diagnosis import Diagnosis, diagnose

__all__ = ["Effect", "VehicleModel", "catalog", "get", "register", "SEED_BAND_HZ", "with_series_soil",
           "seed_soil", "compare", "Comparison", "diagnose", "Diagnosis", "ParameterHypothesis",
           "parameter_hypotheses"]
