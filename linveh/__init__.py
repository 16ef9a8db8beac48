"""linveh: ride dynamics of vehicles on rough and yielding ground.

A Python toolbox built on python-control that reproduces and extends NASA CR-1399
(1969), "Experimental Verification of Surface Vehicle Dynamics": terrain
statistics, sympy-derived linear models of an M37 truck and a single-wheel
trailer, frequency-domain random response, a nonlinear time-domain simulation
with tire lift-off and a dynamic soil model, shake tests, and a workbench that
finds which physical effect a model is missing.

The top-level names are imported lazily so that ``import linveh`` stays fast.
"""

__version__ = "0.1.0"

_LAZY = {
    "model": ("linveh.models", "model"),
    "structure": ("linveh.models", "structure"),
    "default_params": ("linveh.models", "default_params"),
    "modal_table": ("linveh.models", "modal_table"),
    "check_model": ("linveh.models", "check_model"),
    "road_tf": ("linveh.transfer", "road_tf"),
    "elevation_response": ("linveh.transfer", "elevation_response"),
    "predict_psd": ("linveh.frequency", "predict_psd"),
    "predict_rms": ("linveh.frequency", "predict_rms"),
    "simulate": ("linveh.nonlinear", "simulate"),
    "shake_test": ("linveh.shake", "shake_test"),
    "plot_shake": ("linveh.shake", "plot_shake"),
    "load_measurements": ("linveh.io", "load_measurements"),
    "compare": ("linveh.comparison", "compare"),
    "diagnose": ("linveh.diagnosis", "diagnose"),
    "write_report": ("linveh.report", "write_report"),
    "terrain": ("linveh.terrain", None),
}

__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name):
    try:
        mod, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'linveh' has no attribute {name!r}") from None
    import importlib
    m = importlib.import_module(mod)
    value = m if attr is None else getattr(m, attr)
    globals()[name] = value
    return value


def __dir__():
    return __all__
