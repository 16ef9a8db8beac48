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
    "ArgumentError": ("linveh._validate", "ArgumentError"),
    "road_tf": ("linveh.transfer", "road_tf"),
    "elevation_response": ("linveh.transfer", "elevation_response"),
    "predict_psd": ("linveh.frequency", "predict_psd"),
    "predict_rms": ("linveh.frequency", "predict_rms"),
    "simulate": ("linveh.nonlinear", "simulate"),
    "shake_test": ("linveh.shake", "shake_test"),
    "plot_shake": ("linveh.shake", "plot_shake"),
    "load_measurements": ("linveh.io", "load_measurements"),
    "import_recording": ("linveh.io.recording", "import_recording"),
    "compare": ("linveh.workbench.comparison", "compare"),
    "diagnose": ("linveh.workbench.diagnosis", "diagnose"),
    "write_report": ("linveh.report", "write_report"),
    "run_study": ("linveh.study", "run_study"),
    "diagnose_many": ("linveh.study", "diagnose_many"),
}

#: Submodules reachable as ``linveh.<name>`` after a plain ``import linveh`` (imported on first use).
_SUBMODULES = ("terrain", "comfort", "io", "effects", "shake", "nonlinear", "stats", "report", "workbench",
               "study", "models", "frequency", "transfer", "units", "params", "outputs")

__all__ = sorted(_LAZY) + ["__version__"]
_LAZY.update({name: (f"linveh.{name}", None) for name in _SUBMODULES})


def __getattr__(name):
    try:
        mod, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'linveh' has no attribute {name!r}") from None
    import importlib
    try:
        m = importlib.import_module(mod)
    except ModuleNotFoundError as e:
        if e.name != mod:
            raise
        raise AttributeError(f"module 'linveh' has no attribute {name!r} (no module {mod} in this "
                             f"version)") from None
    value = m if attr is None else getattr(m, attr)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(__all__) | set(_SUBMODULES))
